//! The storm's wind, configured in Bevy's types.

use freefall::core::InvalidParameter;
use std::sync::Arc;

use bevy::math::Vec3;
use freefall::core::wind::{
    GustConfig, GustEnvelope, SineGusts, StillAir, UniformWind, WindField, WindFieldConfig,
    WindSource,
};

use crate::convert::to_ff;
use crate::error::StormError;

/// The wind a [`crate::PetalStorm`] carries its petals in (world frame, y up, m/s).
#[derive(Clone, Debug, PartialEq)]
pub enum Wind {
    /// No wind: every petal plays its own fall.
    Still,
    /// The same velocity everywhere, always.
    Uniform {
        /// Wind velocity, m/s.
        velocity: Vec3,
    },
    /// A mean wind with a travelling sine gust along it (cheap, for tests and toys).
    Sine {
        /// Mean velocity, m/s.
        mean: Vec3,
        /// Gust amplitude per component, m/s (finite, ≥ 0).
        amplitude: f32,
        /// Gust wavelength, m.
        wavelength: f32,
    },
    /// A turbulent field with a Kolmogorov-like spectrum over a log-law mean profile
    /// ([`WindField::generate`]), optionally under a calm/gust envelope ([`GustEnvelope`]).
    Spectral {
        /// The field's grid, mean speed, roughness, spectrum and seed.
        field: WindFieldConfig,
        /// Calm spells and gusts over the field; `None` leaves it steady.
        gusts: Option<GustConfig>,
    },
    /// A game's own wind: any [`WindSource`] (freefall's glam vectors, world frame; it must
    /// be a pure function of position and time, see the trait).
    Custom(CustomWind),
}

/// A game's own [`WindSource`] for [`Wind::Custom`], shared (two `CustomWind`s are equal
/// when they share the source).
#[derive(Clone)]
pub struct CustomWind {
    /// The source.
    pub source: Arc<dyn WindSource>,
    /// Its typical gust magnitude, m/s, which scales the petals' orientation noise (0: the
    /// runtime's default).
    pub gust_rms: f32,
}

impl CustomWind {
    /// `source` with the runtime's default orientation noise.
    pub fn new(source: impl WindSource + 'static) -> Self {
        CustomWind {
            source: Arc::new(source),
            gust_rms: 0.0,
        }
    }
}

impl std::fmt::Debug for CustomWind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CustomWind")
            .field("gust_rms", &self.gust_rms)
            .finish_non_exhaustive()
    }
}

impl PartialEq for CustomWind {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.source, &other.source) && self.gust_rms == other.gust_rms
    }
}

impl Default for Wind {
    /// [`Wind::Still`].
    fn default() -> Self {
        Wind::Still
    }
}

/// A built wind: the source the field samples and its typical gust magnitude (m/s), which
/// the petals' orientation noise is scaled by (0: keep the runtime's default).
pub(crate) struct BuiltWind {
    pub(crate) source: Arc<dyn WindSource>,
    pub(crate) gust_rms: f32,
}

impl Wind {
    /// Builds the source (for [`Wind::Spectral`], synthesizes the field: milliseconds for
    /// the default 128² plane).
    pub(crate) fn build(&self) -> Result<BuiltWind, StormError> {
        let finite = |name, v: Vec3| {
            if v.is_finite() {
                Ok(to_ff(v))
            } else {
                Err(StormError::from(InvalidParameter::new(
                    name,
                    v,
                    "a finite velocity, m/s",
                )))
            }
        };
        Ok(match self {
            Wind::Still => BuiltWind {
                source: Arc::new(StillAir),
                gust_rms: 0.0,
            },
            Wind::Uniform { velocity } => BuiltWind {
                source: Arc::new(UniformWind {
                    velocity: finite("velocity", *velocity)?,
                }),
                gust_rms: 0.0,
            },
            Wind::Sine {
                mean,
                amplitude,
                wavelength,
            } => {
                if !(amplitude.is_finite() && *amplitude >= 0.0) {
                    return Err(StormError::from(InvalidParameter::new(
                        "amplitude",
                        *amplitude,
                        "finite and >= 0",
                    )));
                }
                if !(wavelength.is_finite() && *wavelength > 0.0) {
                    return Err(StormError::from(InvalidParameter::new(
                        "wavelength",
                        *wavelength,
                        "finite and > 0 m",
                    )));
                }
                BuiltWind {
                    source: Arc::new(SineGusts {
                        mean: finite("mean", *mean)?,
                        amplitude: *amplitude,
                        wavelength: *wavelength,
                    }),
                    // RMS magnitude of the gust vector: components of amplitude a, a/2
                    // and a, each a sine, so √(a²/2 + a²/8 + a²/2).
                    gust_rms: amplitude * 1.125f32.sqrt(),
                }
            }
            Wind::Custom(custom) => {
                if !(custom.gust_rms.is_finite() && custom.gust_rms >= 0.0) {
                    return Err(StormError::from(InvalidParameter::new(
                        "gust_rms",
                        custom.gust_rms,
                        "finite and >= 0 m/s",
                    )));
                }
                BuiltWind {
                    source: custom.source.clone(),
                    gust_rms: custom.gust_rms,
                }
            }
            Wind::Spectral { field, gusts } => {
                let wind = WindField::generate(field)?;
                let gust_rms = wind.gust_rms() as f32;
                let source: Arc<dyn WindSource> = match gusts {
                    Some(g) => Arc::new(GustEnvelope::new(*g)?.over(wind)),
                    None => Arc::new(wind),
                };
                BuiltWind { source, gust_rms }
            }
        })
    }
}
