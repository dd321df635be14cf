//! The numbers of a body in a fluid that synthesis needs, taken from [`crate::body`].

use crate::body::{Body, Fluid, Shape};
use crate::phase_diagram::RegimeMix;
use crate::regime::Regime;

use super::error::SynthesisError;

/// What the synthesizer needs to know about a body falling in a fluid. SI units.
///
/// Usually made by [`FallParams::from_body`]; building one by hand lets a caller override
/// the phase diagram's main motion or the descent speed (validated by [`FallParams::check`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FallParams {
    /// Length `L`, m (diameter for a disk).
    pub length: f64,
    /// Width `a`, the chord, m (diameter for a disk).
    pub width: f64,
    /// True for a disk (all in-plane axes equivalent; keeps the phase diagram's level).
    pub is_disk: bool,
    /// Mean descent speed `U`, m/s (eq 2.15).
    pub descent_speed: f64,
    /// Froude number of Belmonte et al. (1998) (see [`crate::dimensionless::froude_number`]);
    /// it also places a plate's tumbling glide ([`super::amplitude::plate_tumbling_glide`]).
    pub froude: f64,
    /// Andersen, Pesavento & Wang's (2005) `I* = ρs b / (ρf a)`
    /// ([`crate::dimensionless::Dimensionless::inertia_apw`]): it sets the size and period of
    /// the fluttering swing ([`super::amplitude::flutter_swing`]) and how fast each motion
    /// descends relative to the others ([`super::descent_speeds::model_descent`]).
    pub apw_inertia: f64,
    /// The main motion on the body's own phase diagram (§2.4.3;
    /// [`crate::dimensionless::Dimensionless::regime`]).
    pub main_regime: Regime,
    /// The motions the body's place on its phase diagram allows, the diagram's edges read as
    /// bands ([`crate::dimensionless::Dimensionless::regime_mix`]). The synthesizer tilts the
    /// Markov chain from the body the chain was counted on towards this body by it (see
    /// [`super::Synthesizer`]); `None` (or the chain's own reference mix) leaves the chain as
    /// it is.
    pub regime_mix: Option<RegimeMix>,
}

impl FallParams {
    /// Computes U, Fr and the main motion of `body` in `fluid`.
    pub fn from_body(body: &Body, fluid: &Fluid) -> Result<FallParams, SynthesisError> {
        let d = body.dimensionless(fluid)?;
        let regime_mix = d.regime_mix().map_err(|e| SynthesisError::BadParameter {
            name: "phase-diagram point",
            value: if e.reynolds.is_finite() {
                e.second
            } else {
                e.reynolds
            },
        })?;
        let p = FallParams {
            length: body.length(),
            width: body.width(),
            is_disk: matches!(body.shape(), Shape::Disk { .. }),
            descent_speed: d.descent_speed,
            froude: d.froude,
            apw_inertia: d.inertia_apw,
            main_regime: d.regime(),
            regime_mix: Some(regime_mix),
        };
        p.check()?;
        Ok(p)
    }

    /// Checks that every number is positive and finite (a [`RegimeMix`] is valid by
    /// construction).
    pub fn check(&self) -> Result<(), SynthesisError> {
        for (name, value) in [
            ("length", self.length),
            ("width", self.width),
            ("descent speed", self.descent_speed),
            ("froude number", self.froude),
            ("APW moment of inertia", self.apw_inertia),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SynthesisError::BadParameter { name, value });
            }
        }
        Ok(())
    }

    /// Length over width, `L / a` (1 for a disk).
    pub fn elongation(&self) -> f64 {
        self.length / self.width
    }

    /// The highest level of motion this body may reach ([`super::max_level`] of the main
    /// motion and of every motion its mix gives at least [`MIN_MIX_SHARE`]).
    pub fn max_level(&self) -> u8 {
        let main = super::max_level(self.main_regime, self.is_disk);
        self.regime_mix.map_or(main, |mix| {
            Regime::ALL
                .iter()
                .filter(|r| mix.share(**r) >= MIN_MIX_SHARE)
                .map(|&r| super::max_level(r, self.is_disk))
                .fold(main, u8::max)
        })
    }
}

/// The least share of a motion in a body's [`RegimeMix`] that lets the body reach its level
/// ([`FallParams::max_level`]): the share a motion has one edge width
/// ([`crate::phase_diagram::Blur`]) beyond its region. A disk half a decade below the
/// steady-descent edge (Re ≈ 30, 1 mm in air) keeps 13 % of tumbling and may tumble; the
/// thesis's coin, 0.18 decade of I* below the chaotic band (the band's width), keeps 9.7 %
/// of chaotic motion and does not reach it.
pub const MIN_MIX_SHARE: f64 = 0.1;
