//! # freefall-core
//!
//! Physics and synthesis of light objects falling through a fluid, after Xie (2012),
//! *Realistic Motion Synthesis of Free Falling Behaviours* ("the thesis"), corrected where
//! physics disagrees with it. No GPU and no file I/O: the segment database is handed in as a
//! borrowed [`segment_set::SegmentSet`] by `freefall-db`.
//!
//! Units are SI throughout (metres, seconds, kilograms, radians) and y is up, unless a
//! type says it works in a model's nondimensional units.
//!
//! Pipeline, stage by stage (see `ARCHITECTURE.md`):
//! 1. [`body`] and [`dimensionless`]: an object and a fluid give U, Re, I*, Fr.
//! 2. [`phase_diagram`]: (Re, I*) gives the object's primitive motion, a [`Regime`].
//! 3. [`integrate`], [`ode`], [`harmonic`], [`segmentation`]: the models that generate
//!    primitive motions and cut them into turning-point segments (used off-line by the db).
//! 4. [`segment_set`]: the read-only view of the pre-computed segments.
//! 5. [`synthesis`]: Markov chain + motion graph splice segments into one trajectory.
//! 6. [`wind`]: 1/f^β turbulence by FFT, log wind profile, wind–object interaction.
//! 7. [`runtime`]: the many-petal per-frame update that feeds a renderer.
//! 8. [`world`]: the ground petals land on and the colliders they rest on or slide off.
//!
//! Every item has one path: each module re-exports the items of its private submodules
//! (`freefall_core::synthesis::Synthesizer`, `freefall_core::wind::WindSource`), and
//! [`Regime`] lives at the crate root.
//!
//! # Precision
//!
//! Two sides, and each public type belongs to one of them:
//!
//! - **Off-line, `f64`**: bodies and fluids, the dimensionless numbers, the ODE and harmonic
//!   models, segmentation, synthesis inputs ([`synthesis::Release`], [`synthesis::Preset`],
//!   [`synthesis::FallParams`]) and wind generation ([`wind::WindFieldConfig`],
//!   [`wind::LogProfile`]). These run once per body or per field, where accuracy is cheap.
//! - **Per frame, `f32`**: what is sampled or uploaded every frame — the stored segments
//!   ([`segment_set`]), a synthesized [`synthesis::Trajectory`]'s poses, the [`runtime`]
//!   ([`runtime::FieldConfig`], [`runtime::EmitterConfig`], [`runtime::MotionLibrary`],
//!   [`runtime::Instance`]) and wind sampling through [`wind::WindSource`] (positions and
//!   velocities as `glam::Vec3`).
//!
//! One exception on the per-frame side: clocks are `f64` seconds ([`runtime::PetalField::time`],
//! the `time` of [`wind::WindSource::sample`]), so that hours of play do not round a frame's
//! `dt` away. The grids of a [`wind::WindField`] are `f32` too: they are generated from `f64`
//! parameters but read per frame.

pub mod body;
pub mod dimensionless;
pub mod harmonic;
pub mod integrate;
mod invalid_parameter;
pub mod ode;
pub mod phase_diagram;
mod regime;
pub mod runtime;
mod seeded_rng;
pub mod segment_set;
pub mod segmentation;
pub mod synthesis;
#[cfg(any(test, feature = "test-support"))]
pub mod test_support;
pub mod wind;
pub mod world;

pub use bytemuck;
pub use glam;
pub use invalid_parameter::InvalidParameter;
pub use regime::{ParseRegimeError, Regime};
pub use seeded_rng::{seeded_rng, SeededRng};
