//! Orientation modification (thesis §4.4.2, Fig 4.6): which body axis the planar motions
//! swing and roll about.
//!
//! Stored planar segments rotate the body about the segment's z axis, the normal of the
//! glide plane, with the body's length along x: they rotate about the body's *width axis*
//! (the line through the centre parallel to the width). A pattern re-seats the body before
//! the segment's rotation so that it turns about its length axis or a diagonal instead.
//!
//! The six patterns of Fig 4.6: A fall perpendicular; B flutter in width axis → rotation in
//! width axis → rotation in length axis; C flutter in width axis; D flutter in width axis →
//! rotation in length axis; E irregular; F flutter in diagonal axis → rotation in diagonal axis.
//!
//! # How a pattern is chosen (our reading of Fig 4.6)
//! The figure itself is not in the text; its axes are the body's width and length, and its
//! thresholds are V1 = V2/2, V2 (a Froude number) and V3 (the fluttering/chaotic boundary of
//! the phase diagram). Lengths cannot be compared with a dimensionless Froude number, so we
//! apply the thresholds to dimensionless quantities and keep the thesis's three rules:
//! 1. small bodies (the phase diagram's steady regime) fall perpendicular: **A**;
//! 2. most motion starts fluttering about the width axis;
//! 3. rotation about the length axis is the most stable; a square body rotates about a
//!    diagonal instead.
//!
//! So: main motion steady descent → A; main motion chaotic (beyond V3) → E; otherwise a body
//! whose Froude number is below V2 = Fr_c = 0.67 (Belmonte et al. 1998: strips below Fr_c only
//! flutter) → C; above it (it can tumble): a square-ish plate (its shorter side at least 0.8
//! of its longer, not a disk) → F, an elongated one (L/a ≥ 2) → B, else → D. V1 = V2/2 has no
//! dimensionless counterpart we can justify and is not used. The thesis's paper (8 × 2 cm,
//! Fr ≈ 1.8) comes out as B, the pattern its §6.2 reports.
//!
//! # Which axis the planar motions turn about (physics over the thesis)
//! Read literally, patterns A–D flutter "in the width axis": the body turns about its width
//! axis, so its *length* L sweeps through the plane of motion. But every rate of a planar
//! motion is computed from the chord `a` that sweeps — the tumbling rate `c_T U / a`, the
//! flutter's APW swing in semi-chords `a/2` and its period in `a_s / u_t`, and Re and I*
//! themselves — so a length sweeping at those rates turns L/a times too fast for its size
//! (4× for the thesis's paper, 1.74× for its leaf). Real plates and strips turn about their
//! long, spanwise axis with the short chord sweeping: Belmonte et al.'s strips (their 5.1 cm
//! chord sweeping about a 0.75 cm span, the body's `width` and `length` here), Mahadevan et
//! al.'s cards, Andersen et al.'s plates. So every planar motion (fluttering, chaotic,
//! tumbling) turns about the length axis, with the width `a` sweeping, in every pattern but
//! the square-ish F, whose diagonal is within 20 % of either side; the irregular E draws the
//! length axis or a diagonal. The patterns still set the helix and spiral's axis and the
//! diagonal of F (`docs/physics.md#rotation-axis`).

use glam::Quat;
use rand::{Rng, RngExt};

use super::fall_params::FallParams;
use crate::regime::Regime;

/// V2 of Fig 4.6: the critical Froude number of Belmonte et al. (1998), 0.67 ± 0.05
/// (`docs/physics.md#belmonte-froude`).
pub const V2_FROUDE: f64 = 0.67;

/// V1 = V2 / 2 of Fig 4.6 (documented, not used; see the module docs).
pub const V1_FROUDE: f64 = V2_FROUDE / 2.0;

/// The rotation patterns of Fig 4.6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RotationPattern {
    /// A: fall perpendicular.
    A,
    /// B: flutter in width axis → rotation in width axis → rotation in length axis.
    B,
    /// C: flutter in width axis.
    C,
    /// D: flutter in width axis → rotation in length axis.
    D,
    /// E: irregular.
    E,
    /// F: flutter in diagonal axis → rotation in diagonal axis.
    F,
}

/// The body axis a planar motion turns about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BodyAxis {
    /// The width axis (the stored segments' own convention).
    Width,
    /// The length axis.
    Length,
    /// A diagonal (45° between them).
    Diagonal,
}

impl BodyAxis {
    /// The rotation, in the body's rest frame (about its normal +y), that re-seats the body
    /// so a segment's rotation about z turns it about this axis.
    pub fn reseat(self) -> Quat {
        match self {
            BodyAxis::Width => Quat::IDENTITY,
            BodyAxis::Length => Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
            BodyAxis::Diagonal => Quat::from_rotation_y(std::f32::consts::FRAC_PI_4),
        }
    }
}

/// Chooses the pattern of a body (see the module docs).
pub fn choose_pattern(params: &FallParams) -> RotationPattern {
    match params.main_regime {
        Regime::SteadyDescent => return RotationPattern::A,
        Regime::Chaotic => return RotationPattern::E,
        _ => {}
    }
    if params.froude < V2_FROUDE {
        return RotationPattern::C;
    }
    let aspect = params.width.min(params.length) / params.width.max(params.length);
    if !params.is_disk && aspect >= 0.8 {
        RotationPattern::F
    } else if params.elongation() >= 2.0 {
        RotationPattern::B
    } else {
        RotationPattern::D
    }
}

impl RotationPattern {
    /// The axis `regime` turns about under this pattern. Irregular (E) draws one per piece.
    /// A planar motion turns about the length axis, its width sweeping, except under F's
    /// diagonal (see the module docs).
    pub fn axis_for<R: Rng + ?Sized>(self, regime: Regime, rng: &mut R) -> BodyAxis {
        use RotationPattern::*;
        let planar = regime.is_planar();
        match self {
            F => BodyAxis::Diagonal,
            E if planar => {
                if rng.random::<bool>() {
                    BodyAxis::Length
                } else {
                    BodyAxis::Diagonal
                }
            }
            E => match rng.random_range(0..3u8) {
                0 => BodyAxis::Width,
                1 => BodyAxis::Length,
                _ => BodyAxis::Diagonal,
            },
            _ if planar => BodyAxis::Length,
            A | C => BodyAxis::Width,
            B | D => {
                if regime == Regime::SteadyDescent {
                    BodyAxis::Width
                } else {
                    BodyAxis::Length
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeded_rng;
    use glam::Vec3;

    fn params(length: f64, width: f64, froude: f64, main: Regime, disk: bool) -> FallParams {
        FallParams {
            length,
            width,
            is_disk: disk,
            descent_speed: 1.0,
            froude,
            apw_inertia: 1.0,
            main_regime: main,
            regime_mix: None,
        }
    }

    #[test]
    fn the_thesis_paper_is_pattern_b() {
        // §6.2: "the falling object fits type B" (8 × 2 cm ellipse paper).
        let p = params(0.08, 0.02, 1.8, Regime::Tumbling, false);
        assert_eq!(choose_pattern(&p), RotationPattern::B);
    }

    #[test]
    fn rules_of_fig_4_6() {
        assert_eq!(
            choose_pattern(&params(0.001, 0.001, 1.0, Regime::SteadyDescent, false)),
            RotationPattern::A
        );
        assert_eq!(
            choose_pattern(&params(0.02, 0.02, 1.5, Regime::Tumbling, false)),
            RotationPattern::F
        );
        assert_eq!(
            choose_pattern(&params(0.02, 0.02, 0.3, Regime::Fluttering, true)),
            RotationPattern::C
        );
        assert_eq!(
            choose_pattern(&params(0.03, 0.02, 1.0, Regime::Chaotic, false)),
            RotationPattern::E
        );
    }

    #[test]
    fn length_axis_reseat_puts_the_length_on_the_glide_normal() {
        let q = BodyAxis::Length.reseat();
        let length_dir = q * Vec3::X;
        assert!(length_dir.z.abs() > 0.999);
        let mut rng = seeded_rng(0);
        assert_eq!(
            RotationPattern::B.axis_for(Regime::Tumbling, &mut rng),
            BodyAxis::Length
        );
        // The width sweeps in every planar motion, the fluttering that the thesis puts "in
        // the width axis" included: its rates are the width's.
        for pattern in [RotationPattern::A, RotationPattern::B, RotationPattern::C] {
            for regime in [Regime::Fluttering, Regime::Chaotic, Regime::Tumbling] {
                assert_eq!(pattern.axis_for(regime, &mut rng), BodyAxis::Length);
            }
        }
        for _ in 0..20 {
            let axis = RotationPattern::E.axis_for(Regime::Fluttering, &mut rng);
            assert_ne!(axis, BodyAxis::Width);
        }
    }

    #[test]
    fn a_strip_whose_chord_is_its_long_side_is_not_square() {
        // Belmonte's strip (a): 0.75 cm span (`length`), 5.1 cm chord (`width`).
        let strip = params(0.0075, 0.051, 1.0, Regime::Tumbling, false);
        assert_ne!(choose_pattern(&strip), RotationPattern::F);
    }
}
