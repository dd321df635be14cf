//! A tree shedding petals and leaves in a gusty spectral wind, a petal storm blowing in
//! from upwind, lit by the sun with shadows, and an orbiting camera. Petals settle on a
//! garden table and slide off the trunk (both `PetalCollider`s).
//!
//! ```sh
//! cargo run --release --manifest-path crates/freefall-bevy/Cargo.toml --example storm
//! ```
//!
//! Keys: Space shakes the tree (a burst of 400 petals thrown up and out), P pauses the
//! clock (the petals stand still), Left / Right turn the camera, Up / Down zoom.
//! `-- --entities` draws the petals as entities (`PetalRendering::Entities`) instead of
//! the default instanced draw.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::freefall::core::wind::{GustConfig, WindFieldConfig};
use freefall_bevy::freefall::prelude::PetalKindId;
use freefall_bevy::{
    BurstPetals, FreefallPlugin, PetalCollider, PetalEmitter, PetalKindSpec, PetalRendering,
    PetalStorm, StormBuilder, StormError, Wind,
};

/// Height of the tree's crown centre, m.
const CROWN: f32 = 3.4;

/// The tree's emitter, for the shake key.
#[derive(Resource)]
struct Tree(Entity);

/// The camera's orbit: angle about the tree (rad), distance (m).
#[derive(Resource)]
struct Orbit {
    angle: f32,
    distance: f32,
}

/// The storm's petal kinds.
#[derive(Resource)]
struct Kinds {
    petal: PetalKindId,
    leaf: PetalKindId,
}

fn storm() -> Result<(PetalStorm, Kinds), StormError> {
    let mut builder = StormBuilder::new(42);
    let petal = builder.add_kind(&PetalKindSpec {
        falls: 10,
        release_height: 8.0,
        ..PetalKindSpec::new(Preset::petal(), Color::srgb(1.0, 0.72, 0.80))
    })?;
    let leaf = builder.add_kind(&PetalKindSpec {
        falls: 6,
        release_height: 8.0,
        seed: 50,
        ..PetalKindSpec::new(Preset::leaf(), Color::srgb(0.45, 0.62, 0.22))
    })?;
    let wind = Wind::Spectral {
        field: WindFieldConfig {
            mean_speed: 2.5,
            seed: 5,
            ..WindFieldConfig::default()
        },
        gusts: Some(GustConfig::default()),
    };
    Ok((builder.wind(wind).build()?, Kinds { petal, leaf }))
}

fn main() -> AppExit {
    let (storm, kinds) = match storm() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return AppExit::error();
        }
    };
    let rendering = if std::env::args().any(|a| a == "--entities") {
        PetalRendering::Entities
    } else {
        PetalRendering::Instanced
    };
    App::new()
        .add_plugins((
            DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window {
                    title: "freefall in Bevy: storm".into(),
                    ..default()
                }),
                ..default()
            }),
            FreefallPlugin::rendered(rendering),
        ))
        .insert_resource(storm)
        .insert_resource(Orbit {
            angle: 0.6,
            distance: 16.0,
        })
        .insert_resource(GlobalAmbientLight {
            brightness: 400.0,
            ..default()
        })
        .insert_resource(ClearColor(Color::srgb(0.62, 0.76, 0.92)))
        .insert_resource(kinds)
        .add_systems(Startup, setup)
        .add_systems(Update, (orbit_camera, keys))
        .run()
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    kinds: Res<Kinds>,
) {
    // Ground, trunk and crown from primitives.
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(60.0, 60.0))),
        MeshMaterial3d(materials.add(Color::srgb(0.36, 0.52, 0.28))),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Cylinder::new(0.22, CROWN))),
        MeshMaterial3d(materials.add(Color::srgb(0.35, 0.24, 0.16))),
        Transform::from_xyz(0.0, CROWN / 2.0, 0.0),
        PetalCollider::Capsule {
            half_length: CROWN / 2.0,
            radius: 0.22,
        },
    ));
    // A garden table downwind of the tree: petals collect on its top.
    let top = Vec3::new(0.8, 0.04, 0.5);
    commands.spawn((
        Mesh3d(meshes.add(Cuboid::from_size(2.0 * top))),
        MeshMaterial3d(materials.add(Color::srgb(0.55, 0.4, 0.28))),
        Transform::from_xyz(2.6, 0.75, 0.8),
        PetalCollider::Cuboid { half_extents: top },
    ));
    commands.spawn((
        Mesh3d(meshes.add(Sphere::new(1.0).mesh().uv(24, 16))),
        MeshMaterial3d(materials.add(Color::srgb(0.93, 0.62, 0.72))),
        Transform::from_xyz(0.0, CROWN + 0.6, 0.0).with_scale(Vec3::new(2.0, 1.3, 2.0)),
    ));

    // The tree sheds petals and a few leaves from under its crown.
    let tree = commands
        .spawn((
            PetalEmitter::disk(1.8, 60.0, 3000, kinds.petal)
                .with_mix(vec![(kinds.petal, 3.0), (kinds.leaf, 1.0)])
                .with_soft_cap(1200),
            Transform::from_xyz(0.0, CROWN, 0.0),
        ))
        .id();
    commands.insert_resource(Tree(tree));
    // A storm of petals released high up, upwind; the wind carries it over the tree.
    commands.spawn((
        PetalEmitter::cuboid(Vec3::new(12.0, 1.0, 12.0), 1200.0, 12000, kinds.petal),
        Transform::from_xyz(-8.0, 7.0, 0.0),
    ));

    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(4.0, 10.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Camera3d::default(),
        Tonemapping::AcesFitted,
        Transform::default(),
    ));
}

fn orbit_camera(
    time: Res<Time<Real>>,
    keys: Res<ButtonInput<KeyCode>>,
    mut orbit: ResMut<Orbit>,
    mut camera: Query<&mut Transform, With<Camera3d>>,
) {
    let dt = time.delta_secs();
    let mut turn = 0.12;
    if keys.pressed(KeyCode::ArrowLeft) {
        turn -= 1.0;
    }
    if keys.pressed(KeyCode::ArrowRight) {
        turn += 1.0;
    }
    if keys.pressed(KeyCode::ArrowUp) {
        orbit.distance = (orbit.distance - 6.0 * dt).max(4.0);
    }
    if keys.pressed(KeyCode::ArrowDown) {
        orbit.distance = (orbit.distance + 6.0 * dt).min(40.0);
    }
    orbit.angle += turn * dt;
    let (s, c) = orbit.angle.sin_cos();
    for mut t in &mut camera {
        *t = Transform::from_xyz(orbit.distance * s, 4.0, orbit.distance * c)
            .looking_at(Vec3::new(0.0, 2.2, 0.0), Vec3::Y);
    }
}

fn keys(
    keys: Res<ButtonInput<KeyCode>>,
    tree: Res<Tree>,
    mut time: ResMut<Time<Virtual>>,
    mut bursts: MessageWriter<BurstPetals>,
) {
    if keys.just_pressed(KeyCode::Space) {
        bursts.write(BurstPetals {
            shape: freefall_bevy::EmitterShape::Disk { radius: 1.6 },
            velocity: Vec3::new(1.5, 2.5, 0.0),
            ..BurstPetals::at(tree.0, Vec3::new(0.0, CROWN, 0.0), 400)
        });
    }
    if keys.just_pressed(KeyCode::KeyP) {
        if time.is_paused() {
            time.unpause();
        } else {
            time.pause();
        }
    }
}
