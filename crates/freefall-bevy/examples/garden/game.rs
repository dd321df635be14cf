//! The garden game's logic, without window, camera or keyboard: the scene, the storm and
//! what each [`GardenAction`] does. `main.rs` adds a window and keys; the crate's
//! `tests/garden.rs` includes this file and plays it headless with scripted actions.

use bevy::prelude::*;
use bevy::transform::helper::TransformHelper;
use freefall_bevy::freefall::core::body::{Body, Fluid, Shape};
use freefall_bevy::freefall::core::runtime::Removal;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::freefall::prelude::PetalKindId;
use freefall_bevy::{
    BurstPetals, EmitterShape, LocalWindSource, PetalCollider, PetalEmitter, PetalGround,
    PetalKindSpec, PetalStorm, StormBuilder, Wind,
};

/// Height of the tree's crown above the cart, m.
pub const CROWN: f32 = 2.6;
/// The cart's path: along x, this far either side of x = 0, m.
pub const CART_SWING: f32 = 1.2;
/// The cart's angular frequency along its path, rad/s (a return trip in about 21 s).
pub const CART_OMEGA: f32 = 0.3;
/// The net's reach: it catches the airborne petal nearest to it within this distance, m.
pub const NET_REACH: f32 = 1.5;
/// Petals a shake of the tree releases at once.
pub const SHAKE_COUNT: usize = 300;
/// The table top's centre and half size, m.
pub const TABLE_TOP: Vec3 = Vec3::new(0.7, 0.78, 0.55);
/// Half the table top's size, m (4 cm thick).
pub const TABLE_HALF: Vec3 = Vec3::new(0.6, 0.02, 0.4);
/// The ball's centre and radius, m.
pub const BALL: (Vec3, f32) = (Vec3::new(-1.1, 0.55, 0.7), 0.35);

/// What the player does: main.rs maps keys to these, the test writes them directly.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GardenAction {
    /// Shake the tree: [`SHAKE_COUNT`] petals at once.
    Shake,
    /// A gust from the west of the tree: a radial blast that blows for about a second.
    Gust,
    /// Catch the airborne petal nearest the net.
    Catch,
    /// Pause or resume the clock (`Time<Virtual>`).
    TogglePause,
}

/// The game's entities and what happened so far.
#[derive(Resource, Debug)]
pub struct Garden {
    /// The cart the tree stands on (it rolls along x over the hills).
    pub cart: Entity,
    /// The tree's crown: the emitter.
    pub tree: Entity,
    /// The net (a child of the cart, below the crown).
    pub net: Entity,
    /// The petals caught so far: slot and where it was caught.
    pub caught: Vec<(usize, Vec3)>,
    /// The gusts blown so far (their entities, despawned when they are spent).
    pub gusts: Vec<Entity>,
}

/// A gust's entity: despawned after `left` seconds of virtual time.
#[derive(Component)]
pub struct Gust {
    left: f32,
}

/// The game: the scene at start-up, then the cart, the actions and the gusts every frame
/// (in `Update`, in [`GardenSystems`]). Needs [`freefall_bevy::FreefallPlugin`] and the
/// storm ([`storm`]) as a resource.
pub struct GardenPlugin;

/// The game's per-frame systems (send [`GardenAction`]s before them to act this frame).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GardenSystems;

impl Plugin for GardenPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<GardenAction>()
            .add_systems(Startup, spawn_scene)
            .add_systems(
                Update,
                (roll_cart, act, spend_gusts).chain().in_set(GardenSystems),
            );
    }
}

/// The garden's hills: 17 × 17 heights 0.5 m apart around the origin, a rise to the
/// north-east and a dip to the south-west, 0 to 0.45 m.
pub fn hills() -> PetalGround {
    let n = 17;
    let heights = (0..n * n)
        .map(|i| {
            let (x, z) = ((i % n) as f32 * 0.5 - 4.0, (i / n) as f32 * 0.5 - 4.0);
            0.2 + 0.15 * (0.6 * x).sin() * (0.5 * z).cos() + 0.1 * (0.3 * (x + z)).sin()
        })
        .collect();
    PetalGround::Heightfield {
        origin: Vec2::new(-4.0, -4.0),
        spacing: 0.5,
        nx: n,
        nz: n,
        heights,
    }
}

/// The storm: sakura petals (drawn at twice their 1.3 cm to be seen from a few metres), oak
/// leaves and a custom 4 cm camellia petal, in still air over the hills, resting 20 s
/// before they fade; a resting petal is lifted again by wind above 2.5 m/s.
pub fn storm() -> Result<PetalStorm, Box<dyn std::error::Error>> {
    let mut builder = StormBuilder::new(2026);
    let spec = |preset, color, seed| PetalKindSpec {
        falls: 4,
        release_height: 4.0,
        seed,
        ..PetalKindSpec::new(preset, color)
    };
    builder.add_kind(&PetalKindSpec {
        drawn_scale: 2.0,
        ..spec(Preset::petal(), Color::srgb(1.0, 0.72, 0.8), 1)
    })?;
    builder.add_kind(&spec(Preset::leaf(), Color::srgb(0.5, 0.62, 0.2), 20))?;
    builder.add_kind(&spec(camellia()?, Color::srgb(0.85, 0.12, 0.2), 40))?;
    Ok(builder
        .wind(Wind::Still)
        .ground(hills())
        .pickup_speed(Some(2.5))
        .ground_timings(20.0, 1.0)
        .build()?)
}

/// A camellia petal: a 4 × 3.5 cm ellipse, 0.3 mm thick, 600 kg/m³, in air, from 4 m.
fn camellia() -> Result<Preset, Box<dyn std::error::Error>> {
    let shape = Shape::Ellipse {
        length: 0.04,
        width: 0.035,
    };
    let body = Body::new(shape, 0.0003, 600.0)?;
    Ok(Preset::custom(body, Fluid::AIR_20C, 4.0)?)
}

/// Where the cart stands at virtual time `t`: on the hills, rolling along x.
pub fn cart_position(storm: &PetalStorm, t: f32) -> Vec3 {
    let x = CART_SWING * (CART_OMEGA * t).sin();
    let z = -0.4;
    Vec3::new(x, storm.height_at(Vec2::new(x, z)), z)
}

fn spawn_scene(
    mut commands: Commands,
    storm: Res<PetalStorm>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let mut material = |color: Color| materials.add(color);
    if let Ok(mesh) = hills().mesh(2) {
        commands.spawn((
            Mesh3d(meshes.add(mesh)),
            MeshMaterial3d(material(Color::srgb(0.4, 0.55, 0.3))),
        ));
    }
    commands.spawn((
        PetalCollider::Cuboid {
            half_extents: TABLE_HALF,
        },
        Mesh3d(meshes.add(Cuboid::from_size(2.0 * TABLE_HALF))),
        MeshMaterial3d(material(Color::srgb(0.55, 0.4, 0.28))),
        Transform::from_translation(TABLE_TOP),
    ));
    commands.spawn((
        PetalCollider::Sphere { radius: BALL.1 },
        Mesh3d(meshes.add(Sphere::new(BALL.1))),
        MeshMaterial3d(material(Color::srgb(0.3, 0.35, 0.75))),
        Transform::from_translation(BALL.0),
    ));
    let trunk = meshes.add(Cylinder::new(0.08, CROWN));
    let cart = commands
        .spawn((
            Mesh3d(meshes.add(Cuboid::new(0.8, 0.2, 0.5))),
            MeshMaterial3d(material(Color::srgb(0.45, 0.3, 0.2))),
            Transform::from_translation(cart_position(&storm, 0.0) + Vec3::Y * 0.1),
        ))
        .id();
    commands.spawn((
        Mesh3d(trunk),
        MeshMaterial3d(material(Color::srgb(0.35, 0.25, 0.18))),
        Transform::from_xyz(0.0, 0.5 * CROWN, 0.0),
        ChildOf(cart),
    ));
    // Sakura mostly, some leaves and camellia petals, from a crown a metre across.
    let tree = commands
        .spawn((
            PetalEmitter::disk(0.9, 60.0, 2500, PetalKindId::new(0)).with_mix(vec![
                (PetalKindId::new(0), 4.0),
                (PetalKindId::new(1), 1.0),
                (PetalKindId::new(2), 1.0),
            ]),
            Transform::from_xyz(0.0, CROWN, 0.0),
            ChildOf(cart),
        ))
        .id();
    let net = commands
        .spawn((Transform::from_xyz(0.0, CROWN - 1.2, 0.6), ChildOf(cart)))
        .id();
    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(3.0, 8.0, 4.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(Garden {
        cart,
        tree,
        net,
        caught: Vec::new(),
        gusts: Vec::new(),
    });
}

/// Rolls the cart along its path with the virtual clock (it stops while paused).
fn roll_cart(
    time: Res<Time<Virtual>>,
    storm: Res<PetalStorm>,
    garden: Res<Garden>,
    mut transforms: Query<&mut Transform>,
) {
    let at = cart_position(&storm, time.elapsed_secs()) + Vec3::Y * 0.1;
    if let Ok(mut cart) = transforms.get_mut(garden.cart) {
        // Only when it moved: a paused cart's transform stays unchanged.
        if cart.translation != at {
            cart.translation = at;
        }
    }
}

/// Does what the player asked.
fn act(
    mut commands: Commands,
    mut actions: MessageReader<GardenAction>,
    mut garden: ResMut<Garden>,
    mut storm: ResMut<PetalStorm>,
    mut time: ResMut<Time<Virtual>>,
    mut bursts: MessageWriter<BurstPetals>,
    transforms: TransformHelper,
) {
    for action in actions.read() {
        // This frame's poses (the cart moved since the last propagation).
        let at = |entity| {
            transforms
                .compute_global_transform(entity)
                .map(|t| t.translation())
                .unwrap_or_default()
        };
        match action {
            GardenAction::Shake => {
                bursts.write(BurstPetals {
                    shape: EmitterShape::Disk { radius: 0.7 },
                    velocity: Vec3::new(0.0, 1.0, 0.0),
                    ..BurstPetals::at(garden.tree, at(garden.tree), SHAKE_COUNT)
                });
            }
            GardenAction::Gust => {
                let from = at(garden.tree) + Vec3::new(-1.5, -1.0, 0.0);
                let gust = commands
                    .spawn((
                        LocalWindSource::RadialBlast {
                            flux: 80.0,
                            core_radius: 0.5,
                            decay_time: 1.0,
                        },
                        Transform::from_translation(from),
                        Gust { left: 3.0 },
                    ))
                    .id();
                garden.gusts.push(gust);
            }
            GardenAction::Catch => {
                // `kill` at once, so a second catch in this frame gets another petal.
                let net = at(garden.net);
                if let Ok(Some((slot, p))) = storm.nearest_airborne(net, NET_REACH) {
                    if matches!(storm.kill(slot, Removal::Immediate), Ok(true)) {
                        garden.caught.push((slot, p));
                    }
                }
            }
            GardenAction::TogglePause => {
                if time.is_paused() {
                    time.unpause();
                } else {
                    time.pause();
                }
            }
        }
    }
}

/// Despawns the gusts that have blown themselves out.
fn spend_gusts(
    mut commands: Commands,
    time: Res<Time<Virtual>>,
    mut gusts: Query<(Entity, &mut Gust)>,
) {
    for (entity, mut gust) in &mut gusts {
        gust.left -= time.delta_secs();
        if gust.left <= 0.0 {
            commands.entity(entity).despawn();
        }
    }
}
