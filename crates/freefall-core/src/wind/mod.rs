//! Wind (thesis chapter 5): 1/f^β turbulence synthesized by FFT, the logarithmic wind
//! profile, terrain roughness, and the wind–object interaction.
//!
//! - [`SpectralSynthesis`], [`InverseRealFft`] on a [`GridShape`]: spectral synthesis of fBm
//!   on periodic 1D/2D/3D grids (eq. 5.5), optionally projected divergence-free (Stam &
//!   Fiume 1993).
//! - [`LogProfile`]: log law (eq. 5.6), height scaling (eq. 5.10), amplitudes (eqs. 5.8–5.9).
//! - [`Terrain`]: roughness presets (Table 5.1, Davenport–Wieringa).
//! - [`WindField`], [`WindFieldConfig`], [`WindSeries`]: planes, volumes and time series;
//!   Taylor advection; sampling ([`PeriodicGrid`]: periodic bilinear / trilinear
//!   interpolation).
//! - [`WindSource`], [`WindSample`]: the boundary the runtime samples every frame, with
//!   [`StillAir`], [`UniformWind`], [`SineGusts`] and [`WindField`] (its f32 fast path) as
//!   implementations. Nothing here depends on the runtime. [`WindDescription`]: a source as
//!   its model and parameters, for a backend that reproduces it ([`WindSource::describe`]).
//! - Directable wind: [`GustEnvelope`] / [`Gusty`] (calm and gust spells over any source,
//!   deterministic by seed), [`LocalWind`] with the [`LocalSource`]s [`RadialBlast`],
//!   [`DustDevil`] and [`MovingWake`] (movable every frame), and [`FluidWind`] (one source
//!   per [`Medium`]: the air's wind does not blow in water).
//! - [`WindCoupling`], [`displacement_in_wind`], [`orientation_perturbation`]: displacement
//!   and orientation perturbation of falling objects (§5.3).
//! - [`WindField::with_turbulence_intensity`]: gusts rescaled to a turbulence intensity σ_u / U.
//!
//! The derivations behind each part (normalisation of the spectra, the divergence-free
//! projection, the axes convention, the reading of eq. 5.11) are written at the top of the
//! source file that implements it (`wind/spectrum.rs`, `wind/divergence.rs`, `wind/field.rs`,
//! `wind/interaction.rs`); `cargo doc --document-private-items` renders them.
//!
//! Axes: y is up; u runs along the mean wind, v horizontally across it, w up, a right-handed
//! frame with e_v = e_w × e_u (the mean wind's direction is [`WindFieldConfig::downwind_xz`]).
//!
//! ```
//! use freefall_core::glam::Vec3;
//! use freefall_core::wind::{WindFieldConfig, Terrain, WindField};
//! let field = WindField::generate(&WindFieldConfig {
//!     size: 64,
//!     mean_speed: 3.0,
//!     reference_height: 2.0,
//!     roughness: Terrain::Grass.roughness(),
//!     ..WindFieldConfig::default()
//! })?;
//! let wind = field.sample_precise(Vec3::new(10.0, 1.0, 5.0), 2.0)?.velocity;
//! assert!(wind.is_finite());
//! # Ok::<(), freefall_core::wind::WindError>(())
//! ```

mod description;
mod divergence;
mod error;
mod fast_ln;
mod field;
mod field_source;
mod grid;
mod gust;
mod intensity;
mod interaction;
mod local;
mod medium;
mod profile;
mod sample;
mod source;
mod spectrum;
mod terrain;
mod wind_sample;

#[cfg(test)]
mod psd_fit;

pub use description::WindDescription;
pub use divergence::project_divergence_free;
pub use error::WindError;
pub use field::{
    FieldLayout, SeriesConfig, WindField, WindFieldConfig, WindSeries, MAX_WIND_SPEED,
};
pub use grid::GridShape;
pub use gust::{GustConfig, GustEnvelope, GustState, GustStrength, Gusty};
pub use interaction::{
    displacement_in_wind, orientation_perturbation, tilt_angle, WindCoupling, WindStep,
};
pub use local::{
    DustDevil, LocalSource, LocalWind, MovingWake, RadialBlast, LAMB_OSEEN_PEAK_RADIUS,
    LAMB_OSEEN_PEAK_SPEED, MAX_LIFT, MIN_SOURCE_SIZE,
};
pub use medium::{FluidWind, Medium};
pub use profile::{LogProfile, COMPONENT_RATIOS, KARMAN, KOLMOGOROV_C_U};
pub use sample::PeriodicGrid;
pub use source::{SineGusts, StillAir, UniformWind, WindSource};
pub use spectrum::{marginal_factor, InverseRealFft, SpectralSynthesis, KOLMOGOROV_BETA};
pub use terrain::Terrain;
pub use wind_sample::WindSample;
