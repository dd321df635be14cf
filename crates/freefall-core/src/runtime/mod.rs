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
//!   petal) and snapshots (`Clone`). Its code is the `field` module; the per-petal update of
//!   a sub-step is the `kernel` module, which knows nothing of the field: a scalar
//!   specification, one petal per call, and the fast lane-group kernel every field runs,
//!   held to the same bits by the tests.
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

mod collider_handle;
mod config;
mod emitter;
mod error;
mod field;
mod ids;
mod instance;
mod kernel;
mod motion_library;
mod petal_mesh;
mod rng;
mod synthesized;

pub use collider_handle::ColliderHandle;
pub use config::{FieldConfig, OrientationNoise, TimeStepping};
pub use emitter::{EmitterArea, EmitterConfig, EmitterSettings};
pub use error::RuntimeError;
pub use field::burst::Burst;
pub use field::clock::{SubStepClock, SubSteps};
pub use field::control::Removal;
pub use field::query::{Petal, Phase};
pub use field::{PetalField, MAX_TOTAL_BUDGET, SPAWN_PROBE};
pub use ids::{EmitterId, PetalKindId, SlotId};
pub use instance::{Instance, InstanceTransform};
pub use motion_library::{
    MotionClip, MotionLibrary, PetalKind, MAX_LIBRARY_SAMPLES, MAX_MOTION_INTERVALS,
};
pub use petal_mesh::{MeshOutline, PetalMesh, PetalVertex, REST_CLEARANCE};
pub use synthesized::{SynthesizedFalls, LANDING_TRIM};
