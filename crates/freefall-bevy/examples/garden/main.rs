//! A small garden game: a cherry tree on a cart rolling over hills sheds sakura petals,
//! leaves and camellia petals that settle on the hills, a table and a ball. Space shakes
//! the tree, G sends a gust from the west, C catches the petal nearest the net (below the
//! crown, in front of the tree), P pauses.
//!
//! ```sh
//! cargo run --release --manifest-path crates/freefall-bevy/Cargo.toml --example garden
//! ```
//!
//! The game itself is `game.rs` ([`game::GardenPlugin`]), shared with the headless test
//! `tests/garden.rs`, which plays it with scripted actions; this file adds the window, the
//! camera and the keys.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use freefall_bevy::FreefallPlugin;

mod game;
use game::{GardenAction, GardenPlugin};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    App::new()
        .add_plugins((DefaultPlugins, FreefallPlugin::default(), GardenPlugin))
        .insert_resource(game::storm()?)
        .insert_resource(ClearColor(Color::srgb(0.6, 0.75, 0.92)))
        .insert_resource(GlobalAmbientLight {
            brightness: 1200.0,
            ..default()
        })
        .add_systems(Startup, spawn_camera)
        .add_systems(Update, keys.before(game::GardenSystems))
        .run();
    Ok(())
}

fn spawn_camera(mut commands: Commands) {
    commands.spawn((
        Camera3d::default(),
        Tonemapping::AcesFitted,
        Transform::from_xyz(0.5, 2.4, 5.5).looking_at(Vec3::new(0.0, 1.0, 0.0), Vec3::Y),
    ));
}

/// The keys, as the game's actions.
fn keys(input: Res<ButtonInput<KeyCode>>, mut actions: MessageWriter<GardenAction>) {
    for (key, action) in [
        (KeyCode::Space, GardenAction::Shake),
        (KeyCode::KeyG, GardenAction::Gust),
        (KeyCode::KeyC, GardenAction::Catch),
        (KeyCode::KeyP, GardenAction::TogglePause),
    ] {
        if input.just_pressed(key) {
            actions.write(action);
        }
    }
}
