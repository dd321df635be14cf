//! Errors of the many-petal runtime.

use thiserror::Error;

use super::ids::{EmitterId, SlotId};
use crate::InvalidParameter;

/// Everything that can go wrong when building or stepping a [`super::PetalField`] or a
/// [`super::MotionLibrary`]. Bad input is reported, never clamped or turned into NaN.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RuntimeError {
    /// `step` was given a time step that is NaN, infinite or negative (zero is a pause).
    #[error("time step must be finite and >= 0 s, got {0:?} s")]
    InvalidTimeStep(f32),
    /// A field needs at least one emitter.
    #[error("a petal field needs at least one emitter")]
    NoEmitters,
    /// An emitter's petal budget is zero.
    #[error("emitter {emitter}: budget must be at least 1 petal")]
    EmptyBudget {
        /// Index of the emitter in the config.
        emitter: EmitterId,
    },
    /// The budgets add up to more petals than [`super::MAX_TOTAL_BUDGET`] (each
    /// petal costs about 200 bytes of arrays, allocated up front).
    #[error("total petal budget {0} exceeds the supported maximum of {max}", max = super::MAX_TOTAL_BUDGET)]
    BudgetTooLarge(u64),
    /// A spawn rate is negative or not finite.
    #[error("emitter {emitter}: spawn rate must be finite and >= 0 petals/s, got {rate:?}")]
    InvalidSpawnRate {
        /// Index of the emitter in the config.
        emitter: EmitterId,
        /// The rejected rate.
        rate: f32,
    },
    /// An emitter area is degenerate or not finite.
    #[error("emitter {emitter}: invalid area: {reason}")]
    InvalidArea {
        /// Index of the emitter in the config.
        emitter: EmitterId,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// An emitter's kind mix is empty, names an unknown kind or has bad weights.
    #[error("emitter {emitter}: invalid kind mix: {reason}")]
    InvalidMix {
        /// Index of the emitter in the config.
        emitter: EmitterId,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The relative size jitter is outside [0, 1).
    #[error("emitter {emitter}: size jitter must be in [0, 1), got {jitter:?}")]
    InvalidSizeJitter {
        /// Index of the emitter in the config.
        emitter: EmitterId,
        /// The rejected jitter.
        jitter: f32,
    },
    /// A duration, rate, angle or other parameter is not a value it accepts.
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    /// A kind referenced by index does not exist in the motion library.
    #[error("motion library has no kind {0}")]
    UnknownKind(super::PetalKindId),
    /// The motion library has no kinds at all, so a field has nothing to spawn.
    #[error("the motion library has no petal kinds")]
    EmptyLibrary,
    /// A kind in the motion library has no motions.
    #[error("kind `{0}` has no motions")]
    KindWithoutMotions(String),
    /// A motion sample returned by a motion source is NaN or infinite, or a rotation is not
    /// a unit quaternion.
    #[error("motion {motion} of kind `{kind}`: non-finite or non-unit pose at t = {time:?} s")]
    BadMotionSample {
        /// Name of the petal kind.
        kind: String,
        /// Index of the motion within its kind.
        motion: usize,
        /// Sample time, seconds.
        time: f32,
    },
    /// A motion does not descend over its duration, so a petal playing it would never land.
    #[error("motion {motion} of kind `{kind}` does not descend (net drop {drop:?} m)")]
    NonDescendingMotion {
        /// Name of the petal kind.
        kind: String,
        /// Index of the motion within its kind.
        motion: usize,
        /// Net height lost over one play of the motion, metres (must be > 0).
        drop: f32,
    },
    /// The motion table would exceed [`super::MAX_LIBRARY_SAMPLES`] pose
    /// samples (64 bytes each: the sample and its interval to the next).
    #[error("motion library exceeds {max} pose samples", max = super::MAX_LIBRARY_SAMPLES)]
    LibraryTooLarge,
    /// The memory for the arrays could not be reserved.
    #[error("cannot allocate memory for {0}")]
    OutOfMemory(&'static str),
    /// The synthesizer failed to make a motion for the pool.
    #[error("synthesis of a pool motion failed: {0}")]
    Synthesis(#[from] crate::synthesis::SynthesisError),
    /// Emitter index out of range in a setter.
    #[error("no emitter {0}")]
    UnknownEmitter(EmitterId),
    /// Slot index out of range.
    #[error("no slot {slot}: the field has {capacity} slots")]
    UnknownSlot {
        /// The rejected slot.
        slot: SlotId,
        /// Number of slots of the field.
        capacity: usize,
    },
    /// `grow_budget` was asked to shrink an emitter.
    #[error("emitter {emitter}: budget can only grow, from {current} (asked for {requested})")]
    BudgetShrink {
        /// Index of the emitter.
        emitter: EmitterId,
        /// Its budget now.
        current: usize,
        /// The rejected budget.
        requested: usize,
    },
    /// A soft cap is zero or above the emitter's budget.
    #[error("emitter {emitter}: soft cap must be in [1, {budget}], got {cap}")]
    InvalidSoftCap {
        /// Index of the emitter.
        emitter: EmitterId,
        /// The rejected cap.
        cap: usize,
        /// The emitter's budget.
        budget: usize,
    },
    /// An emitter's release area is not above the ground (or a burst's area, or an area or
    /// ground set later): release points must lie above the surface petals land on.
    #[error("emitter {emitter}: release area (top at y = {y:?} m) is not above the ground, which rises to {ground:?} m under it")]
    EmitterBelowGround {
        /// Index of the emitter.
        emitter: EmitterId,
        /// Height of the area's top, metres.
        y: f32,
        /// Highest ground under the area, metres.
        ground: f32,
    },
    /// A collider handle that names no collider of this field (removed, or from another
    /// field).
    #[error("no collider {0:?} in this field")]
    UnknownCollider(super::ColliderHandle),
    /// A collider or ground is not valid.
    #[error("invalid world geometry: {0}")]
    World(#[from] crate::world::WorldError),
}
