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
//! - [`PetalMesh`]: the unit-length cupped sheet each [`Instance`] draws, and
//!   [`Instance::to_transform`] for engines that want a node transform.
//!
//! World frame everywhere: right-handed, y up, the ground at y = 0; SI units (metres,
//! seconds, m/s, radians).

mod burst;
mod config;
mod control;
mod emitter;
mod error;
mod field;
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
mod synthesized;
mod tilt;

pub use burst::Burst;
pub use config::{FieldConfig, OrientationNoise, TimeStepping};
pub use control::Removal;
pub use emitter::{EmitterArea, EmitterConfig};
pub use error::RuntimeError;
pub use field::{PetalField, MAX_TOTAL_BUDGET};
pub use instance::{Instance, InstanceTransform};
pub use motion_library::{MotionLibrary, PetalKind, PetalKindId, MAX_LIBRARY_SAMPLES};
pub use petal_mesh::{MeshOutline, PetalMesh, PetalVertex};
pub use query::{Petal, Phase};
pub use synthesized::{SynthesizedFalls, LANDING_TRIM};
