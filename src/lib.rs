//! # freefall
//!
//! Physically based synthesis of light objects — leaves, petals, paper, confetti, a coin in
//! water — falling the way they really do: fluttering, tumbling, chaotic, helix and spiral
//! descents, spliced by a Markov chain and a motion graph, pushed by a 1/f^β wind field.
//!
//! This facade re-exports [`freefall_core`] (physics and synthesis, no I/O) as [`core`] and
//! [`freefall_db`] (the segment database) as [`db`], so a game adds one dependency, and
//! gathers the types a game touches in [`prelude`].
//!
//! ```
//! use freefall::core::body::{Body, Fluid, Shape};
//! use freefall::core::Regime;
//!
//! // The thesis's 1-yen coin: aluminium disk, 2 cm across, 1.5 mm thick, in water at 25 °C.
//! let coin = Body::new(Shape::Disk { diameter: 0.02 }, 0.0015, 2700.0)?;
//! let numbers = coin.dimensionless(&Fluid::WATER_25C)?;
//! assert!((numbers.descent_speed - 0.158).abs() < 0.002); // m/s, thesis eq 2.15
//! assert!((numbers.reynolds / 3.55e3 - 1.0).abs() < 0.01); // thesis Table 6.2
//! assert_eq!(numbers.regime(), Regime::Fluttering);
//! # Ok::<(), freefall::core::body::BodyError>(())
//! ```
//!
//! ## Another glam
//!
//! Vectors and quaternions are glam 0.34's, re-exported as [`core::glam`]. A game on another
//! glam (Bevy 0.19 brings 0.32) has a type of the same name that is not this one: passing it
//! is error E0308 "expected `freefall::prelude::Vec3`, found `glam::Vec3`". Convert through
//! plain arrays, which every glam version has, bit for bit (the Bevy plugin's
//! `freefall_bevy::convert` does this for Bevy's types):
//!
//! ```
//! use freefall::prelude::*;
//!
//! let mine: [f32; 3] = [1.0, 2.0, 3.0]; // e.g. `game_vec.to_array()`
//! let theirs = Vec3::from_array(mine); // into freefall
//! let back: [f32; 3] = theirs.to_array(); // then `GameVec3::from_array(back)`
//! assert_eq!(back, mine);
//! let q = Quat::from_array(Quat::from_rotation_y(1.0).to_array()); // x, y, z, w
//! assert_eq!(q, Quat::from_rotation_y(1.0));
//! ```
#![forbid(unsafe_code)]

pub use freefall_core as core;
pub use freefall_db as db;

/// The exporter: falls and storms as glTF, CSV and JSON (feature `bake`).
#[cfg(feature = "bake")]
pub use freefall_bake as bake;

/// The GPU records and the update shader, for a backend of your own (feature `gpu`).
#[cfg(feature = "gpu")]
pub use freefall_gpu as gpu;

/// The handful of types a game touches: bodies and fluids, synthesis presets and the
/// synthesizer, the petal field with its emitters, motion library and typed ids, wind, the
/// ground and colliders, the instance record a renderer uploads, the database, the error
/// types, and glam's `Vec3` / `Quat`.
///
/// ```
/// use freefall::prelude::*;
///
/// // A pool of synthesized sakura falls from the built-in database, one emitter 3 m up,
/// // a steady breeze; one second of frames.
/// let synth = Synthesizer::new(Database::builtin().segment_set());
/// let mut motions = MotionLibrary::new(60.0)?;
/// let falls = SynthesizedFalls { count: 4, ..SynthesizedFalls::default() };
/// let petal = motions.add_synthesized(&synth, &Preset::petal(), &falls)?;
/// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
/// let config = FieldConfig::new(42, vec![EmitterConfig::new(area, 100.0, 500, petal)]);
/// let mut field = PetalField::new(config, motions)?
///     .with_wind(UniformWind { velocity: Vec3::new(1.0, 0.0, 0.0) });
/// for _ in 0..60 {
///     field.step(1.0 / 60.0)?;
/// }
/// let instances: &[Instance] = field.instances();
/// assert!(!instances.is_empty());
/// assert!(instances.len() <= 500); // the emitter's budget
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub mod prelude {
    pub use freefall_core::body::{Body, BodyError, Fluid, Shape};
    pub use freefall_core::glam::{Quat, Vec3};
    pub use freefall_core::runtime::{Burst, ColliderHandle, Phase, Removal};
    pub use freefall_core::runtime::{
        EmitterArea, EmitterConfig, FieldConfig, Instance, MotionLibrary, PetalField, RuntimeError,
        SynthesizedFalls,
    };
    pub use freefall_core::runtime::{EmitterId, PetalKindId, SlotId};
    pub use freefall_core::synthesis::{Preset, Release, SynthesisError, Synthesizer, Trajectory};
    pub use freefall_core::wind::{
        StillAir, UniformWind, WindError, WindField, WindFieldConfig, WindSource,
    };
    pub use freefall_core::world::{Collider, FlatGround, Ground, Heightfield, WorldError};
    pub use freefall_db::{Database, DbError};
}

/// The README's library snippet, compiled and run as a doc test so it stays a complete,
/// working program.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
