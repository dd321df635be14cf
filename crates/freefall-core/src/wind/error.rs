//! The error type of the wind module.

use thiserror::Error;

use crate::InvalidParameter;

/// Everything that can go wrong when building or sampling a wind field.
///
/// Bad input is always reported, never clamped and never turned into NaN.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WindError {
    /// A value a parameter does not accept (a source moved out of the world, a NaN time).
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    /// A parameter was NaN or infinite.
    #[error("{name} must be finite, got {value:?}")]
    NonFinite {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be strictly positive was zero or negative.
    #[error("{name} must be > 0, got {value:?}")]
    NotPositive {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A speed was negative (direction is given separately, speeds are magnitudes).
    #[error("{name} must be >= 0 m/s, got {value:?}")]
    NegativeSpeed {
        /// Which speed.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The log law (thesis eq. 5.6) only holds above the roughness length.
    #[error("height {height:?} m must be above the roughness length z0 = {roughness:?} m")]
    HeightNotAboveRoughness {
        /// The height asked for, metres.
        height: f64,
        /// The roughness length, metres.
        roughness: f64,
    },
    /// A grid axis has fewer than two points.
    #[error("grid size along axis {axis} must be at least 2, got {size}")]
    SizeTooSmall {
        /// Axis index (0 = along the mean wind).
        axis: usize,
        /// The size given.
        size: usize,
    },
    /// A mean wind speed, or a local source's peak speed, above [`super::MAX_WIND_SPEED`].
    #[error("{name} must be at most {max} m/s, got {} m/s", Sig(*value))]
    SpeedTooHigh {
        /// Which speed.
        name: &'static str,
        /// The value given, m/s.
        value: f64,
        /// The bound, m/s.
        max: f64,
    },
    /// A local source's size or position outside the range its f32 arithmetic stays finite
    /// in ([`super::MIN_SOURCE_SIZE`], [`crate::world::MAX_EXTENT`]).
    #[error("{name} must lie in [{}, {}], got {}", Sig(*min), Sig(*max), Sig(*value))]
    OutOfRange {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The smallest accepted.
        min: f64,
        /// The largest accepted.
        max: f64,
    },
    /// The grid would hold more points than [`super::GridShape::MAX_POINTS`].
    #[error("grid of {points} points is larger than the limit of {max}")]
    TooLarge {
        /// Points asked for (saturating).
        points: usize,
        /// The limit.
        max: usize,
    },
    /// Only 1, 2 or 3 dimensions exist.
    #[error("dimensions must be 1, 2 or 3, got {0}")]
    BadDimensions(usize),
    /// The spectral exponent is outside the range the thesis allows (§5.1: 1 ≤ β ≤ 3).
    #[error("spectral exponent beta must lie in [1, 3], got {0:?}")]
    BetaOutOfRange(f64),
    /// The mean-wind direction was the zero vector.
    #[error("mean-wind direction (x, z) must be a non-zero horizontal vector, got ({x:?}, {z:?})")]
    ZeroDirection {
        /// x component given.
        x: f64,
        /// z component given.
        z: f64,
    },
    /// Two slices handed to a batch function differ in length.
    #[error("{name} has {found} elements, expected {expected}")]
    LengthMismatch {
        /// Which slice.
        name: &'static str,
        /// Elements expected.
        expected: usize,
        /// Elements found.
        found: usize,
    },
    /// A position handed to a sampler was NaN or infinite.
    #[error("position {index} is not finite")]
    NonFinitePosition {
        /// Index of the position in the batch (0 for a single sample).
        index: usize,
    },
    /// The maximum tilt angle W of eq. 5.11 must lie in [0, π].
    #[error("maximum tilt angle must lie in [0, pi] radians, got {0:?}")]
    MaxAngleOutOfRange(f64),
    /// A terrain name that is not one of the presets.
    #[error("unknown terrain {name:?}; known: {known}")]
    UnknownTerrain {
        /// The name given.
        name: String,
        /// The known names, comma separated.
        known: String,
    },
    /// A turbulence intensity σ_u / U that cannot be applied to the field.
    #[error("turbulence intensity {value} cannot be applied: {reason}")]
    InvalidIntensity {
        /// The intensity asked for.
        value: f64,
        /// Why not.
        reason: &'static str,
    },
    /// A mean gust or calm spell shorter than [`super::GustEnvelope::MIN_SPELL`].
    #[error("{name} must be at least {min} s, got {value:?} s")]
    SpellTooShort {
        /// Which duration.
        name: &'static str,
        /// The value given, seconds.
        value: f64,
        /// The shortest accepted, seconds.
        min: f64,
    },
    /// A gust ramp spanning more candidate switches than
    /// [`super::GustEnvelope::MAX_EVENTS_PER_RAMP`]: every one would be evaluated at each
    /// sample.
    #[error(
        "a {} s ramp spans {} candidate gust switches on average, at most {max} are \
         allowed: make the spells longer or the ramp shorter",
        Sig(*ramp),
        Sig(*events)
    )]
    RampTooLong {
        /// The ramp, seconds.
        ramp: f64,
        /// Candidate events per ramp, (1/T_calm + 1/T_gust)·R.
        events: f64,
        /// The bound.
        max: f64,
    },
    /// The FFT library refused a buffer (a bug in this module if it ever shows).
    #[error("FFT failed: {0}")]
    Fft(String),
}

/// A number shown with four significant digits at most (plain between 10⁻³ and 10⁶,
/// scientific outside), so a message never holds a hundred-digit number.
pub(crate) struct Sig(pub f64);

impl std::fmt::Display for Sig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        let a = v.abs();
        if !v.is_finite() || a == 0.0 {
            write!(f, "{v:?}")
        } else if (1e-3..1e6).contains(&a) {
            let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
            let s = format!("{v:.decimals$}");
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.')
            } else {
                &s
            };
            f.write_str(s)
        } else {
            let s = format!("{v:.3e}");
            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
            let m = m.trim_end_matches('0').trim_end_matches('.');
            write!(f, "{m}e{e}")
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, WindError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(WindError::NonFinite { name, value })
    }
}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, WindError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(WindError::NotPositive { name, value })
    }
}

/// Checks that a speed is finite and >= 0.
pub(crate) fn speed(name: &'static str, value: f64) -> Result<f64, WindError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(WindError::NegativeSpeed { name, value })
    }
}
