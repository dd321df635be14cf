//! The smallest Bevy app with a petal storm: the README's "Use it from Bevy" program.
//!
//! ```sh
//! cargo run --release --manifest-path crates/freefall-bevy/Cargo.toml --example minimal
//! ```

use bevy::prelude::*;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::{FreefallPlugin, PetalEmitter, PetalKindSpec, StormBuilder, Wind};

fn main() -> Result<(), freefall_bevy::StormError> {
    let mut storm = StormBuilder::new(42);
    let pink = Color::srgb(1.0, 0.7, 0.8);
    let petal = storm.add_kind(&PetalKindSpec::new(Preset::petal(), pink))?;
    let breeze = Vec3::new(1.5, 0.0, 0.0);
    let storm = storm.wind(Wind::Uniform { velocity: breeze }).build()?;
    App::new()
        .add_plugins((DefaultPlugins, FreefallPlugin::default()))
        .insert_resource(storm)
        .add_systems(Startup, move |mut commands: Commands| {
            // 60 petals a second from a 2 m disk 4 m up; the area follows the entity.
            commands.spawn((
                PetalEmitter::disk(2.0, 60.0, 2000, petal),
                Transform::from_xyz(0.0, 4.0, 0.0),
            ));
            commands.spawn((
                DirectionalLight::default(),
                Transform::from_xyz(1.0, 3.0, 2.0),
            ));
            commands.spawn((
                Camera3d::default(),
                Transform::from_xyz(0.0, 2.0, 9.0).looking_at(Vec3::new(0.0, 2.0, 0.0), Vec3::Y),
            ));
        })
        .run();
    Ok(())
}
