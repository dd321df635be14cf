//! Orientation of harmonic segments, interpolated from ODE solutions (thesis §3.3).
//!
//! The harmonic models (eq 3.3, 3.4) give positions only. For the planar motions the pitch
//! angle θ (the chord's angle from +x, counter-clockwise seen from +z) is taken from
//! solutions of the Andersen–Pesavento–Wang model (`freefall_core::ode::Apw`,
//! `docs/physics.md#apw`):
//!
//! - **Reference glides.** Each reference is one half-period of a fluttering APW solution,
//!   turning point to turning point (ẋ = 0, eq 3.2), gliding towards +x, after the release
//!   transient has died out. Its pitch is tabulated against the horizontal progress
//!   s = (x − x₀)/(x₁ − x₀) ∈ [0, 1], which is monotonic between turning points. Its feature
//!   vector V* = P₁ − P₀ has the descent angle φ* = atan(|ΔY| / |ΔX|).
//! - **Angle matching.** A harmonic segment S_k with descent angle φ_k takes the reference
//!   whose φ* is the smallest one not below φ_k (the thesis's "angle of V_k ≤ angle of V*"
//!   case), and its pitch at each frame is the reference pitch at the same horizontal
//!   progress, by linear interpolation ("comparing positions using linear interpolation").
//! - **Steeper than every reference.** The thesis splits such a segment into parts whose
//!   angles do not exceed φ* and interpolates each part. Physics disagrees: a fluttering
//!   plate swings once between two turning points, and splitting would make it swing several
//!   times inside one glide. So a segment steeper than every reference takes the steepest
//!   reference whole. The APW limit cycles are shallow glides (φ* ≈ 0.39–0.41 rad for
//!   I* = 0.3 … 1.0, 0.54 rad at 1.1 next to the transition), while eq 3.3 at the thesis's
//!   own Fig 3.6 ratios descends at φ = atan(π U / (2 A_x)) ≈ 0.29–0.62 rad; with the default
//!   sweep (U/A_x ∈ [0.1, 0.6]) a little under half of the fluttering segments are steeper
//!   than every reference and take the steepest one.
//! - **Which I*.** Glides come from the APW model's symmetric periodic flutter
//!   (I* = 0.3–1.1: the glides to either side mirror each other within 2 % and consecutive
//!   periods agree); the tumble from its periodic tumbling window (I* = 1.35; 1.3 and 1.4 as
//!   fall-backs), checked to turn one way with consecutive revolutions alike. The model's
//!   small-I* flutter is lopsided and drifts, and at I* ≈ 1.8–2.8 its revolutions are chaotic
//!   (at I* = 2 successive revolutions take 6.3, 24.8, 5.6, 15.9 time units), so neither is
//!   used.
//! - **Tumbling.** The reference is one full revolution of a tumbling APW solution, starting
//!   with the plate flat, tabulated against the fraction of the revolution's duration. Its
//!   sense of rotation relative to its drift is kept: a segment drifting towards +x turns the
//!   way the ODE turns when it drifts towards +x — counter-clockwise seen from +z for the APW
//!   coefficients, i.e. backspin, whose rotational (Magnus-like) lift ω × v pushes the plate
//!   along its drift and up.
//!
//! **Rotation axis.** Planar segments rotate about z, the normal of their x–y glide plane:
//! q = rotation_z(θ). Left glides mirror x → −x, which maps θ → −θ. 3D segments (helix,
//! spiral) point the body's length along the horizontal velocity and bank it into the turn:
//! the body normal tilts from +y towards the axis of the turn by a bank angle that is a
//! parameter of the sweep. Steady descent is flat (the identity rotation).
//!
//! If the ODE does not produce a usable reference (it should; the builder's tests check),
//! an analytic stand-in θ(s) = −0.6 cos(π s) is used for flutter and a uniform rate for
//! tumbling, and the metadata's `orientation_source` says so.

use std::f64::consts::PI;

use freefall_core::ode::{simulate, Apw, PlanarSample, PlanarState};

/// A pitch angle tabulated against a parameter in [0, 1] (horizontal progress for glides,
/// time fraction for tumbles).
#[derive(Clone, Debug, PartialEq)]
pub struct PitchProfile {
    param: Vec<f64>,
    theta: Vec<f64>,
    /// Descent angle φ* of the reference's feature vector (rad, 0 = horizontal).
    pub descent_angle: f64,
}

impl PitchProfile {
    fn new(param: Vec<f64>, theta: Vec<f64>, descent_angle: f64) -> Option<Self> {
        // Keep a strictly increasing parameter (drop repeats at the ends).
        let mut p = Vec::with_capacity(param.len());
        let mut t = Vec::with_capacity(param.len());
        for (a, b) in param.into_iter().zip(theta) {
            if !(a.is_finite() && b.is_finite()) {
                return None;
            }
            if p.last().is_none_or(|&last| a > last) {
                p.push(a);
                t.push(b);
            }
        }
        (p.len() >= 2 && descent_angle.is_finite()).then_some(PitchProfile {
            param: p,
            theta: t,
            descent_angle,
        })
    }

    /// Pitch at parameter `s` (linear interpolation; the end values outside the table).
    pub fn at(&self, s: f64) -> f64 {
        let n = self.param.len();
        if s <= self.param[0] {
            return self.theta[0];
        }
        if s >= self.param[n - 1] {
            return self.theta[n - 1];
        }
        let i = self.param.partition_point(|&p| p <= s).clamp(1, n - 1);
        let (p0, p1) = (self.param[i - 1], self.param[i]);
        let f = (s - p0) / (p1 - p0);
        self.theta[i - 1] + f * (self.theta[i] - self.theta[i - 1])
    }

    /// Largest |θ| in the table.
    pub fn peak(&self) -> f64 {
        self.theta.iter().fold(0.0f64, |m, t| m.max(t.abs()))
    }
}

/// The vertical motion of a reference glide: its vertical velocity over the glide, from one
/// turning point (s = 0) to the next (s = 1), fitted by its mean and the harmonic at twice
/// the swing frequency, `v_y(s) = v̄ (1 + amplitude · sin(2π s + phase))` with `v̄ < 0`.
/// Where `amplitude · sin(..) < −1` the plate climbs: Pesavento & Wang (2004) saw it rise
/// near the end of each swing, and the APW model's glides do (at I* = 0.3 it climbs at up
/// to 0.16 U at about two thirds of the glide).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerticalSwing {
    /// The model's I* the glide was integrated at.
    pub inertia: f64,
    /// Size of the twice-per-glide oscillation of the vertical velocity over its mean.
    pub amplitude: f64,
    /// Its phase at the start turning point, rad.
    pub phase: f64,
}

/// The orientation references of a build.
#[derive(Clone, Debug)]
pub struct References {
    /// Reference glides, sorted by descent angle (ascending).
    pub glides: Vec<PitchProfile>,
    /// The vertical motion of the same glides, sorted by I* (ascending).
    pub swings: Vec<VerticalSwing>,
    /// One tumbling revolution for a +x drift: θ from 0 to ±2π against time fraction.
    pub tumble: PitchProfile,
    /// Where they came from (stored in the database metadata).
    pub source: String,
}

/// APW I* values tried for reference glides: the model's symmetric periodic flutter,
/// I* ≈ 0.3–1.2 (below the transition at I*_C = 1.2191, APW 2005 part 2). At smaller I*
/// the APW flutter is lopsided — its glides to the left and right differ (at I* = 0.05 they
/// last 0.92 and 1.52 time units, at 0.2 still 1.98 and 1.92) and it drifts sideways — so it
/// is not the fluttering the database's symmetric eq 3.3 glides stand for.
const GLIDE_INERTIAS: [f64; 5] = [0.3, 0.5, 0.8, 1.0, 1.1];
/// APW I* values tried, in order, for the tumbling reference: inside the model's periodic
/// tumbling window (about 1.25–1.42; APW 2005 report tumbling periods 17.5 and 13.3 at
/// I* = 1.3 and 1.4). Above it the model tumbles with period two (1.45), mixes (1.6), turns
/// chaotic (about 1.8–2.8) and flutters about broadside near 3; the first reference that
/// passes [`tumble_reference`]'s periodicity check is used.
const TUMBLE_INERTIAS: [f64; 3] = [1.35, 1.3, 1.4];
const TUMBLE_DURATION: f64 = 200.0;
const DT: f64 = 0.005;
const DURATION: f64 = 200.0;
/// Consecutive periods of a reference must agree this closely (relative) in duration and
/// displacement, and a glide to the left must mirror the glide to the right.
const PERIODIC_TOLERANCE: f64 = 0.02;

impl References {
    /// Solves the APW model and extracts the references (falls back per reference).
    pub fn from_ode() -> References {
        let mut glides: Vec<PitchProfile> = Vec::new();
        let mut swings: Vec<VerticalSwing> = Vec::new();
        let mut used = Vec::new();
        for &inertia in &GLIDE_INERTIAS {
            if let Some((g, swing)) = Apw::new(inertia)
                .ok()
                .and_then(|m| simulate(&m, PlanarState::at_rest(0.3), DT, DURATION).ok())
                .and_then(|s| glide_reference(&s))
            {
                glides.push(g);
                swings.push(VerticalSwing { inertia, ..swing });
                used.push(format!("{inertia}"));
            }
        }
        let mut source = if used.is_empty() {
            glides.push(analytic_glide());
            swings.push(ANALYTIC_SWING);
            "analytic glide pitch -0.6 cos(pi s), vertical swing 1.9 sin(2 pi s + 0.8)".to_string()
        } else {
            format!("APW 2005 glides at I* = {}", used.join(", "))
        };
        glides.sort_by(|a, b| a.descent_angle.total_cmp(&b.descent_angle));
        let tumble = TUMBLE_INERTIAS.iter().find_map(|&inertia| {
            Apw::new(inertia)
                .ok()
                .and_then(|m| simulate(&m, PlanarState::at_rest(0.3), DT, TUMBLE_DURATION).ok())
                .and_then(|s| tumble_reference(&s))
                .map(|t| (inertia, t))
        });
        let tumble = match tumble {
            Some((inertia, t)) => {
                source.push_str(&format!("; APW tumble at I* = {inertia}"));
                t
            }
            None => {
                source.push_str("; uniform-rate tumble");
                analytic_tumble()
            }
        };
        References {
            glides,
            swings,
            tumble,
            source,
        }
    }

    /// The vertical swing a fraction `f` ∈ [0, 1] of the way through the references' I*
    /// range (linear between neighbouring references), so that a sweep over `f` spans the
    /// model's glides.
    pub fn swing_at(&self, f: f64) -> VerticalSwing {
        let n = self.swings.len();
        let x = f.clamp(0.0, 1.0) * (n - 1) as f64;
        let k = (x.floor() as usize).min(n.saturating_sub(2));
        let (lo, hi) = (self.swings[k], self.swings[(k + 1).min(n - 1)]);
        let w = x - k as f64;
        VerticalSwing {
            inertia: lo.inertia + w * (hi.inertia - lo.inertia),
            amplitude: lo.amplitude + w * (hi.amplitude - lo.amplitude),
            phase: lo.phase + w * (hi.phase - lo.phase),
        }
    }

    /// The reference glide for a segment of descent angle `phi` (see the module docs).
    pub fn glide_for(&self, phi: f64) -> &PitchProfile {
        self.glides
            .iter()
            .find(|g| g.descent_angle >= phi)
            .unwrap_or_else(|| &self.glides[self.glides.len() - 1])
    }
}

/// Pitch folded into (−π/2, π/2]: a thin plate looks the same turned by π.
fn fold_half_turn(theta: f64) -> f64 {
    theta - PI * (theta / PI).round()
}

/// Whether `a` and `b` agree within [`PERIODIC_TOLERANCE`] of the larger.
fn alike(a: f64, b: f64) -> bool {
    (a - b).abs() <= PERIODIC_TOLERANCE * a.abs().max(b.abs())
}

/// One +x half-period of a fluttering solution, from the second half of the run, and its
/// vertical swing; `None` unless the flutter is periodic and symmetric (the glides to either
/// side mirror each other and two consecutive periods agree).
fn glide_reference(s: &[PlanarSample]) -> Option<(PitchProfile, VerticalSwing)> {
    let late = &s[s.len() / 2..];
    let range = late
        .iter()
        .map(|p| p.theta)
        .fold((f64::MAX, f64::MIN), |(a, b), t| (a.min(t), b.max(t)));
    if range.1 - range.0 >= PI {
        return None; // it turns over: not a flutter
    }
    let turns: Vec<usize> = (1..late.len())
        .filter(|&i| (late[i - 1].u > 0.0) != (late[i].u > 0.0))
        .collect();
    let k = (0..turns.len().saturating_sub(1)).find(|&k| {
        let (a, b) = (turns[k], turns[k + 1]);
        late[(a + b) / 2].u > 0.0
    })?;
    // This +x glide, the −x glide after it and the next +x glide: four turning points.
    let t = turns.get(k..k + 4)?;
    let glide = |a: usize, b: usize| {
        (
            late[b].t - late[a].t,
            late[b].x - late[a].x,
            late[b].y - late[a].y,
        )
    };
    let (right, left, next) = (glide(t[0], t[1]), glide(t[1], t[2]), glide(t[2], t[3]));
    let symmetric = alike(right.0, left.0) && alike(right.1, -left.1) && alike(right.2, left.2);
    let periodic = alike(right.0, next.0) && alike(right.1, next.1) && alike(right.2, next.2);
    if !(symmetric && periodic) {
        return None;
    }
    let (i0, i1) = (t[0], t[1]);
    let (x0, y0) = (late[i0].x, late[i0].y);
    let (dx, dy) = (late[i1].x - x0, late[i1].y - y0);
    if dx <= 0.0 || dy >= 0.0 {
        return None;
    }
    let part = &late[i0..=i1];
    let param = part.iter().map(|p| (p.x - x0) / dx).collect();
    let theta = part.iter().map(|p| fold_half_turn(p.theta)).collect();
    let pitch = PitchProfile::new(param, theta, (-dy).atan2(dx))?;
    Some((pitch, vertical_swing(&late[i0..i1])?))
}

/// The [`VerticalSwing`] of one glide's evenly spaced samples (the end turning point left
/// out, so the samples cover one period of the 2π s harmonic once).
fn vertical_swing(glide: &[PlanarSample]) -> Option<VerticalSwing> {
    let n = glide.len() as f64;
    let mean = glide.iter().map(|p| p.v).sum::<f64>() / n;
    if mean.is_nan() || mean >= 0.0 || glide.len() < 16 {
        return None;
    }
    let (t0, span) = (glide[0].t, glide[glide.len() - 1].t - glide[0].t);
    let period = span * n / (n - 1.0);
    // v/v̄ − 1 = A sin(2π s + δ) = A cos δ · sin 2π s + A sin δ · cos 2π s.
    let (mut sin, mut cos) = (0.0, 0.0);
    for p in glide {
        let phase = std::f64::consts::TAU * (p.t - t0) / period;
        let r = p.v / mean - 1.0;
        sin += r * phase.sin();
        cos += r * phase.cos();
    }
    let (sin, cos) = (2.0 * sin / n, 2.0 * cos / n);
    Some(VerticalSwing {
        inertia: 0.0,
        amplitude: sin.hypot(cos),
        phase: cos.atan2(sin),
    })
}

/// The stand-in vertical swing when the model yields no glide: the fit of the APW glide at
/// I* = 0.3 rounded (amplitude 1.9, phase 0.8 rad).
const ANALYTIC_SWING: VerticalSwing = VerticalSwing {
    inertia: 0.3,
    amplitude: 1.9,
    phase: 0.8,
};

/// One revolution of a tumbling solution for a +x drift, starting flat; `None` unless the
/// tumble is periodic: the angle turns one way throughout, and the revolution after it
/// (a net rotation of 2π too) takes the same time and covers the same displacement.
fn tumble_reference(s: &[PlanarSample]) -> Option<PitchProfile> {
    let late = &s[s.len() / 2..];
    let sense = late[0].omega.signum();
    if !late.iter().all(|p| p.omega * sense > 0.0) {
        return None; // it rocks back at least once: not a periodic tumble
    }
    // Start where the plate is flat: θ crosses a multiple of π.
    let start = (1..late.len())
        .find(|&i| (late[i - 1].theta / PI).floor() != (late[i].theta / PI).floor())?;
    let t0 = late[start].theta;
    let turned = |by: f64| (start..late.len()).find(|&i| (late[i].theta - t0).abs() >= by);
    let (end, after) = (turned(2.0 * PI)?, turned(4.0 * PI)?);
    let span = |a: usize, b: usize| {
        (
            late[b].t - late[a].t,
            late[b].x - late[a].x,
            late[b].y - late[a].y,
        )
    };
    let (one, two) = (span(start, end), span(end, after));
    if !(alike(one.0, two.0) && alike(one.1, two.1) && alike(one.2, two.2)) {
        return None;
    }
    let part = &late[start..=end];
    let dx = part[part.len() - 1].x - part[0].x;
    let dy = part[part.len() - 1].y - part[0].y;
    if dx == 0.0 || dy >= 0.0 {
        return None;
    }
    let mirror = dx.signum(); // drift towards −x: mirror to +x, which flips θ
    let (ta, tb) = (part[0].t, part[part.len() - 1].t);
    let param = part.iter().map(|p| (p.t - ta) / (tb - ta)).collect();
    let theta = part.iter().map(|p| mirror * (p.theta - t0)).collect();
    PitchProfile::new(param, theta, (-dy).atan2(dx.abs()))
}

fn analytic_glide() -> PitchProfile {
    let param: Vec<f64> = (0..=64).map(|i| i as f64 / 64.0).collect();
    let theta = param.iter().map(|s| -0.6 * (PI * s).cos()).collect();
    PitchProfile {
        param,
        theta,
        descent_angle: 0.5,
    }
}

fn analytic_tumble() -> PitchProfile {
    let param: Vec<f64> = (0..=64).map(|i| i as f64 / 64.0).collect();
    let theta = param.iter().map(|s| 2.0 * PI * s).collect();
    PitchProfile {
        param,
        theta,
        descent_angle: 0.6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::test_support::assert_close;

    #[test]
    fn profile_interpolates_linearly_and_holds_ends() {
        let p = PitchProfile::new(vec![0.0, 0.5, 1.0], vec![-1.0, 0.0, 2.0], 0.3).unwrap();
        assert_eq!(p.at(0.25), -0.5);
        assert_eq!(p.at(0.75), 1.0);
        assert_eq!(p.at(-3.0), -1.0);
        assert_eq!(p.at(3.0), 2.0);
        assert_eq!(p.peak(), 2.0);
        assert!(PitchProfile::new(vec![0.0], vec![0.0], 0.1).is_none());
    }

    fn apw(inertia: f64, duration: f64) -> Vec<PlanarSample> {
        let m = Apw::new(inertia).unwrap();
        simulate(&m, PlanarState::at_rest(0.3), DT, duration).unwrap()
    }

    /// APW 2005: low I* flutters (a swing of less than π that reverses sign between the two
    /// turning points), I* in the periodic tumbling window tumbles (a full turn with steady
    /// drift). The references come from the windows where the model does what they stand
    /// for: every glide inertia gives a symmetric periodic flutter, and the tumble is taken
    /// from the first tumbling inertia, I* = 1.35.
    #[test]
    fn ode_references_are_a_flutter_swing_and_a_full_tumble() {
        let r = References::from_ode();
        assert!(r.source.starts_with("APW"), "{}", r.source);
        assert!(
            r.source.ends_with("; APW tumble at I* = 1.35"),
            "{}",
            r.source
        );
        assert_eq!(r.glides.len(), GLIDE_INERTIAS.len(), "{}", r.source);
        for g in &r.glides {
            assert!(g.peak() < PI / 2.0 + 1e-9);
            assert!(g.at(0.0) * g.at(1.0) < 0.0, "pitch reverses across a glide");
            assert!(g.descent_angle > 0.0 && g.descent_angle < PI / 2.0);
        }
        let full = r.tumble.at(1.0);
        assert_close!(full.abs(), 2.0 * PI, abs = 0.05, "one revolution: {full}");
        assert_eq!(r.tumble.at(0.0), 0.0);
        assert!(
            full > 0.0,
            "backspin: counter-clockwise about +z for a +x drift"
        );
        // The pitch advances monotonically through the revolution.
        let steps: Vec<f64> = (0..=100)
            .map(|i| r.tumble.at(f64::from(i) / 100.0))
            .collect();
        assert!(steps.windows(2).all(|w| w[1] >= w[0]), "monotonic");
    }

    /// The periodicity checks reject what the references must not be: the lopsided,
    /// drifting flutter of small I* (0.05: its glides to the two sides last 0.92 and 1.52
    /// time units) and the chaotic revolutions at I* = 2 (APW 2005, Fig. 3: chaotic about
    /// 1.8–2.8), which the database used to take as its tumbling reference.
    #[test]
    fn lopsided_flutter_and_chaotic_tumbling_are_rejected() {
        assert!(glide_reference(&apw(0.05, DURATION)).is_none());
        assert!(tumble_reference(&apw(2.0, TUMBLE_DURATION)).is_none());
        assert!(glide_reference(&apw(0.3, DURATION)).is_some());
        assert!(tumble_reference(&apw(1.35, TUMBLE_DURATION)).is_some());
    }

    /// Pesavento & Wang (2004) saw a fluttering plate climb near the end of each swing; the
    /// APW model's glides do too (at I* = 0.3 up to +0.16 U, at about two thirds of the
    /// glide). Every reference's fitted vertical swing must climb (amplitude above 1) and
    /// climb fastest in the second half of the glide, before the next turning point.
    #[test]
    fn every_reference_glide_climbs_before_its_turning_point() {
        let r = References::from_ode();
        assert_eq!(r.swings.len(), GLIDE_INERTIAS.len());
        for s in &r.swings {
            assert!(s.amplitude > 1.0, "I* {}: {s:?}", s.inertia);
            // v/v̄ is least where sin(2π s + δ) = −1.
            let climb = (0.75 - s.phase / std::f64::consts::TAU).rem_euclid(1.0);
            assert!(
                (0.5..0.85).contains(&climb),
                "I* {}: climbs at {climb}",
                s.inertia
            );
        }
        // The sweep spans the references and interpolates between them.
        assert_eq!(r.swing_at(0.0), r.swings[0]);
        assert_eq!(r.swing_at(1.0), r.swings[r.swings.len() - 1]);
    }
}
