//! The plugin: messages, system sets and the systems that drive a [`PetalStorm`].

use bevy::app::{App, Plugin, PostUpdate};
use bevy::ecs::change_detection::{DetectChanges, Ref};
use bevy::ecs::entity::Entity;
use bevy::ecs::lifecycle::RemovedComponents;
use bevy::ecs::message::{Message, MessageReader, MessageWriter};
use bevy::ecs::schedule::common_conditions::resource_exists;
use bevy::ecs::schedule::{IntoScheduleConfigs, SystemSet};
use bevy::ecs::system::{Query, Res, ResMut};
use bevy::math::Vec3;
use bevy::time::Time;
use bevy::transform::components::GlobalTransform;
use bevy::transform::helper::TransformHelper;
use bevy::transform::TransformSystems;
use freefall::core::runtime::{PetalKindId, Removal};

use crate::emitter::{EmitterShape, PetalEmitter};
use crate::error::StormError;
use crate::local_wind::LocalWindSource;
use crate::render::{self, PetalRendering};
use crate::storm::PetalStorm;
use crate::world::PetalCollider;

/// Adds the systems that drive a [`PetalStorm`] resource, in `PostUpdate` before transform
/// propagation, in the order of [`FreefallSystems`]. They run only while the resource
/// exists (`run_if(resource_exists::<PetalStorm>)`); messages sent meanwhile expire as
/// Bevy's messages do. Registers the components for reflection (`app.register_type`) and
/// the messages [`BurstPetals`], [`KillPetal`], [`PetalLanded`] and [`StormFailed`].
///
/// [`FreefallPlugin::default`] also draws the petals with Bevy's PBR renderer, the
/// default way of [`PetalRendering`]; [`FreefallPlugin::rendered`] picks the way;
/// [`FreefallPlugin::simulation_only`] only simulates (servers, tests).
#[derive(Clone, Debug, PartialEq)]
pub struct FreefallPlugin {
    /// How the petals are drawn; `None`: not at all (no meshes, materials, entities or
    /// render-world systems).
    pub rendering: Option<PetalRendering>,
    /// Whether the petals cast shadows (they always receive them).
    pub cast_shadows: bool,
}

impl Default for FreefallPlugin {
    /// Rendering the default way ([`PetalRendering::default`]), petals cast shadows.
    fn default() -> Self {
        FreefallPlugin::rendered(PetalRendering::default())
    }
}

impl FreefallPlugin {
    /// Simulation, emitters and messages only: no meshes, materials or petal entities.
    pub fn simulation_only() -> Self {
        FreefallPlugin {
            rendering: None,
            cast_shadows: false,
        }
    }

    /// Petals drawn `rendering`'s way, casting shadows.
    pub fn rendered(rendering: PetalRendering) -> Self {
        FreefallPlugin {
            rendering: Some(rendering),
            cast_shadows: true,
        }
    }
}

/// The plugin's systems, in the order they run in `PostUpdate` (all before
/// `TransformSystems::Propagate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FreefallSystems {
    /// Adds new [`PetalEmitter`]s to the field, moves the areas, applies changes; then adds,
    /// poses and removes the [`PetalCollider`]s.
    Emitters,
    /// Applies [`KillPetal`] and [`BurstPetals`], then steps the field by the frame's dt.
    Step,
    /// Creates the kinds' meshes and materials; with [`PetalRendering::Entities`] spawns and
    /// moves the petal entities (when rendering).
    Render,
}

/// Releases `count` petals at once from an emitter (a tree is shaken), over an area of
/// their own (default: the point `center`), thrown with `velocity`.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct BurstPetals {
    /// The emitter entity whose slots, kind mix and size spread the petals use.
    pub emitter: Entity,
    /// Centre of the release area, world frame, m (above the ground).
    pub center: Vec3,
    /// Release area around `center`.
    pub shape: EmitterShape,
    /// Number of petals (at most the emitter's free slots are filled).
    pub count: usize,
    /// Extra initial velocity, m/s (it relaxes within about a tenth of a second).
    pub velocity: Vec3,
    /// Every petal of this kind; `None` draws from the emitter's mix.
    pub kind: Option<PetalKindId>,
}

impl BurstPetals {
    /// `count` petals released at the point `center`, at rest.
    pub fn at(emitter: Entity, center: Vec3, count: usize) -> Self {
        BurstPetals {
            emitter,
            center,
            shape: EmitterShape::Disk { radius: 0.0 },
            count,
            velocity: Vec3::ZERO,
            kind: None,
        }
    }
}

/// Removes one petal (caught by the player, burnt), by slot ([`PetalStorm::nearest_airborne`]
/// or [`crate::PetalSlot`] tell which). Applied in `PostUpdate`, before the step: queries
/// earlier in the frame still see the petal. For a removal that takes effect at once, call
/// [`PetalStorm::kill`].
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct KillPetal {
    /// The petal's slot.
    pub slot: usize,
    /// At once ([`Removal::Immediate`], the default) or faded out where it is
    /// ([`Removal::Fade`]).
    pub removal: Removal,
}

impl KillPetal {
    /// Removes the petal in `slot` at once.
    pub fn immediate(slot: usize) -> Self {
        KillPetal {
            slot,
            removal: Removal::Immediate,
        }
    }
}

/// An operation of the plugin's systems was refused: a burst from an entity that is no
/// emitter, a kill of a slot the storm lacks, an emitter below the ground, a collider or
/// local wind source with a bad shape. Written once per refusal (every one, in the order
/// they happened), also in a `MinimalPlugins` app; the refusal is logged as a warning too
/// (when a log plugin is installed). Read it with a `MessageReader<StormFailed>`.
#[derive(Message, Debug)]
pub struct StormFailed {
    /// The emitter, collider or wind source entity whose component or message was refused;
    /// `None` for a kill or the step itself.
    pub entity: Option<Entity>,
    /// Why.
    pub error: StormError,
}

/// A petal came to rest this frame, on the ground or on a collider: written by the plugin
/// after each step, once per landing (a petal lifted by the wind and landing again is
/// reported again). Read it with a `MessageReader<PetalLanded>` for gameplay (a leaf landed
/// in the pond, on the table).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct PetalLanded {
    /// The petal's slot.
    pub slot: usize,
    /// Where it rests, world metres.
    pub position: Vec3,
    /// What it rests on.
    pub on: crate::LandedOn,
}

impl Plugin for FreefallPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<BurstPetals>()
            .add_message::<KillPetal>()
            .add_message::<PetalLanded>()
            .add_message::<StormFailed>()
            .register_type::<PetalEmitter>()
            .register_type::<PetalCollider>()
            .register_type::<LocalWindSource>()
            .configure_sets(
                PostUpdate,
                (
                    FreefallSystems::Emitters,
                    FreefallSystems::Step,
                    FreefallSystems::Render,
                )
                    .chain()
                    .before(TransformSystems::Propagate),
            )
            .add_systems(
                PostUpdate,
                (
                    (sync_emitters, sync_colliders, sync_local_winds)
                        .chain()
                        .in_set(FreefallSystems::Emitters),
                    step_storm.in_set(FreefallSystems::Step),
                )
                    .run_if(resource_exists::<PetalStorm>),
            );
        if let Some(rendering) = self.rendering {
            render::build(app, rendering, self.cast_shadows);
        }
    }
}

/// Records a refused operation: counted and logged by the storm, written as a
/// [`StormFailed`] message for the game.
fn report(
    storm: &mut PetalStorm,
    failures: &mut MessageWriter<StormFailed>,
    entity: Option<Entity>,
    error: StormError,
) {
    storm.report(&error);
    failures.write(StormFailed { entity, error });
}

/// Where an entity is in the world now. The `GlobalTransform` of an entity spawned this
/// frame is still the identity (propagation runs after the plugin's systems), so its pose
/// is computed from its own and its ancestors' `Transform`s: an emitter, collider or wind
/// source works from the frame it is spawned in.
fn world_pose(
    entity: Entity,
    at: &Ref<GlobalTransform>,
    transforms: &TransformHelper,
) -> GlobalTransform {
    if at.is_added() {
        transforms.compute_global_transform(entity).unwrap_or(**at)
    } else {
        **at
    }
}

fn sync_emitters(
    mut storm: ResMut<PetalStorm>,
    emitters: Query<(Entity, Ref<PetalEmitter>, Ref<GlobalTransform>)>,
    transforms: TransformHelper,
    mut removed: RemovedComponents<PetalEmitter>,
    mut failures: MessageWriter<StormFailed>,
) {
    for entity in removed.read() {
        if let Err(e) = storm.retire_emitter(entity) {
            report(&mut storm, &mut failures, Some(entity), e);
        }
    }
    for (entity, emitter, at) in &emitters {
        let at_world = world_pose(entity, &at, &transforms).translation();
        let result = match storm.emitter_index(entity) {
            None => storm.add_emitter(entity, &emitter, at_world).map(|_| ()),
            Some(index) if emitter.is_changed() => storm.update_emitter(index, &emitter, at_world),
            Some(index) if at.is_changed() => storm.move_emitter(index, &emitter.shape, at_world),
            Some(_) => Ok(()),
        };
        if let Err(e) = result {
            report(&mut storm, &mut failures, Some(entity), e);
        }
    }
}

fn sync_colliders(
    mut storm: ResMut<PetalStorm>,
    colliders: Query<(Entity, Ref<PetalCollider>, Ref<GlobalTransform>)>,
    transforms: TransformHelper,
    mut removed: RemovedComponents<PetalCollider>,
    mut failures: MessageWriter<StormFailed>,
) {
    for entity in removed.read() {
        if let Err(e) = storm.remove_collider(entity) {
            report(&mut storm, &mut failures, Some(entity), e);
        }
    }
    for (entity, collider, at) in &colliders {
        let changed = collider.is_changed() || at.is_changed();
        let pose = world_pose(entity, &at, &transforms);
        if let Err(e) = storm.sync_collider(entity, &collider, &pose, changed) {
            report(&mut storm, &mut failures, Some(entity), e);
        }
    }
}

fn sync_local_winds(
    mut storm: ResMut<PetalStorm>,
    time: Res<Time>,
    sources: Query<(Entity, Ref<LocalWindSource>, Ref<GlobalTransform>)>,
    transforms: TransformHelper,
    mut removed: RemovedComponents<LocalWindSource>,
    mut failures: MessageWriter<StormFailed>,
) {
    for entity in removed.read() {
        storm.remove_local_wind(entity);
    }
    for (entity, source, at) in &sources {
        let result = storm.sync_local_wind(
            entity,
            &source,
            world_pose(entity, &at, &transforms).translation(),
            source.is_changed(),
            time.delta_secs(),
        );
        if let Err(e) = result {
            report(&mut storm, &mut failures, Some(entity), e);
        }
    }
}

fn step_storm(
    mut storm: ResMut<PetalStorm>,
    time: Res<Time>,
    mut bursts: MessageReader<BurstPetals>,
    mut kills: MessageReader<KillPetal>,
    mut landings: MessageWriter<PetalLanded>,
    mut failures: MessageWriter<StormFailed>,
) {
    for kill in kills.read() {
        if let Err(e) = storm.kill(kill.slot, kill.removal) {
            report(&mut storm, &mut failures, None, e);
        }
    }
    for burst in bursts.read() {
        if let Err(e) = storm.burst(burst.emitter, burst) {
            report(&mut storm, &mut failures, Some(burst.emitter), e);
        }
    }
    // Bevy's default `Time` here is the virtual clock: 0 while paused, scaled by its speed.
    if let Err(e) = storm.step(time.delta_secs()) {
        report(&mut storm, &mut failures, None, e);
    }
    for (slot, position, on) in storm.take_landings() {
        landings.write(PetalLanded { slot, position, on });
    }
}
