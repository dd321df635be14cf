//! What a wind source is, as data: [`WindDescription`], returned by
//! [`WindSource::describe`](super::WindSource::describe) for the sources another backend can
//! reproduce exactly (a compute shader, a network peer, a file). The description names the
//! model and lends its parameters; turning it into a backend's own records (e.g. padded GPU
//! uniform blocks) is that backend's business, so nothing here knows of any graphics API.

use glam::Vec3;

use super::field::WindField;

/// A wind source as its model and parameters.
///
/// Only sources that are pure functions of these parameters describe themselves: still
/// air, a uniform wind and the spectral [`WindField`] (plane or volume). Sources built from
/// others at run time ([`super::Gusty`], [`super::LocalWind`], [`super::FluidWind`], a
/// game's own [`super::WindSource`]) return `None` from `describe`, and a backend that
/// cannot sample them must refuse them rather than guess.
///
/// ```
/// use freefall_core::glam::Vec3;
/// use freefall_core::wind::{SineGusts, UniformWind, WindDescription, WindSource};
/// let wind = UniformWind { velocity: Vec3::new(2.0, 0.0, 0.0) };
/// assert!(matches!(
///     wind.describe(),
///     Some(WindDescription::Uniform { velocity }) if velocity == Vec3::new(2.0, 0.0, 0.0)
/// ));
/// let gusts = SineGusts { mean: Vec3::X, amplitude: 0.5, wavelength: 3.0 };
/// assert!(gusts.describe().is_none());
/// ```
#[derive(Clone, Copy)]
#[non_exhaustive]
pub enum WindDescription<'a> {
    /// No wind anywhere ([`super::StillAir`]).
    Still,
    /// One velocity everywhere, no gust ([`super::UniformWind`]).
    Uniform {
        /// The wind velocity, m/s, world frame.
        velocity: Vec3,
    },
    /// The spectral field: its grid, profile and Taylor advection are read through the
    /// field's own accessors ([`WindField::nodes`], [`WindField::basis`],
    /// [`WindField::profile`], …).
    Spectral(&'a WindField),
}

impl std::fmt::Debug for WindDescription<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WindDescription::Still => f.write_str("Still"),
            WindDescription::Uniform { velocity } => f
                .debug_struct("Uniform")
                .field("velocity", velocity)
                .finish(),
            // The field's nodes are thousands of numbers: name its shape instead.
            WindDescription::Spectral(field) => f
                .debug_struct("Spectral")
                .field("layout", &field.layout())
                .field("sizes", &field.shape().sizes())
                .field("spacing", &field.spacing())
                .finish(),
        }
    }
}
