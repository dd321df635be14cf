//! The many-petal runtime: a structure-of-arrays field of falling objects updated once per
//! frame, producing a contiguous slice of [`Instance`] records for a renderer.
//!
//! - [`MotionLibrary`]: the pool of pre-synthesized motions, resampled into fixed-rate pose
//!   tables (from the synthesizer's trajectories, or any `t ↦ (position, rotation)`).
//! - [`FieldConfig`], [`EmitterConfig`], [`EmitterArea`]: budget, emitters, timings.
//! - [`crate::wind::WindSource`]: the wind boundary, owned by [`crate::wind`]
//!   ([`crate::wind::StillAir`], [`crate::wind::UniformWind`], [`crate::wind::SineGusts`],
//!   or the spectral [`crate::wind::WindField`]).
//! - [`PetalField`]: `new`, `step(dt)`, `instances()`; per-petal control ([`Burst`],
//!   [`PetalField::kill`], emitter setters), queries ([`Phase`], [`Petal`], nearest airborne
//!   petal) and snapshots (`Clone`).
//! - For a backend that advances the petals elsewhere (the `freefall-gpu` crate's compute
//!   shader): read-only views of the field's tables ([`MotionLibrary::clip`],
//!   [`PetalField::emitter_settings`], [`PetalField::spawn_seed_key`],
//!   [`PetalField::is_pristine`]) and the frame-time slicing on its own, [`SubStepClock`].
//! - [`PetalMesh`]: the unit-length cupped sheet each [`Instance`] draws, and
//!   [`Instance::to_transform`] for engines that want a node transform.
//!
//! - The world the petals meet: a [`crate::world::Ground`] ([`PetalField::set_ground`];
//!   the level y = 0 by default) and [`crate::world::Collider`]s ([`PetalField::add_collider`],
//!   moved through [`ColliderHandle`]s); wind per medium ([`PetalKind::medium`],
//!   [`PetalField::set_current`]).
//!
//! World frame everywhere: right-handed, y up; SI units (metres, seconds, m/s, radians).

mod burst;
mod clock;
mod config;
mod contact;
mod control;
mod emitter;
mod error;
mod field;
mod fluid;
mod instance;
mod motion_library;
mod petal_mesh;
mod query;
mod rng;
mod snapshot;
mod state;
mod step;
#[cfg(test)]
mod step_reference;
mod surroundings;
mod synthesized;
mod tilt;

pub use burst::Burst;
pub use clock::{SubStepClock, SubSteps};
pub use config::{FieldConfig, OrientationNoise, TimeStepping};
pub use control::Removal;
pub use emitter::{EmitterArea, EmitterConfig, EmitterSettings};
pub use error::RuntimeError;
pub use field::{PetalField, MAX_TOTAL_BUDGET, SPAWN_PROBE};
pub use instance::{Instance, InstanceTransform};
pub use motion_library::{
    MotionClip, MotionLibrary, PetalKind, PetalKindId, MAX_LIBRARY_SAMPLES, MAX_MOTION_INTERVALS,
};
pub use petal_mesh::{MeshOutline, PetalMesh, PetalVertex, REST_CLEARANCE};
pub use query::{Petal, Phase};
pub use surroundings::ColliderHandle;
pub use synthesized::{SynthesizedFalls, LANDING_TRIM};
