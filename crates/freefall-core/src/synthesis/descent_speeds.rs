//! How fast each primitive motion descends (`docs/physics.md#descent-speeds`).
//!
//! The APW model (Andersen, Pesavento & Wang 2005; the project's [`crate::ode::Apw`]) descends
//! at different mean speeds in different motions: 0.21–0.42 U while fluttering (I* 0.3–1.1),
//! 0.23–0.69 U while tumbling periodically (I* 1.25–1.4), about 0.43 U in its chaotic window
//! and 0.81 U in steady broadside descent, with U the terminal-velocity scale of thesis
//! eq 2.15 (the model's velocity unit, `sqrt((ρs/ρf − 1) g b_s)` with the semi-thickness, is
//! `U / √2`). Its absolute level is that of a two-dimensional quasi-steady plate with hand-
//! fitted coefficients; eq 2.15's U is what measured falls of real bodies average (the sakura
//! petal from 1.2 m: 0.784 m/s measured, U = 0.783 m/s; `docs/validation.md`). So a fall keeps
//! U as its mean descent speed and its pieces share it out in the model's proportions:
//! piece `j` of a fall descends at `U c_j / c̄`, `c_j` the model's speed of its motion at the
//! body's I* ([`model_descent`]), `c̄` the mean that makes the whole fall take `h / U`
//! ([`piece_descent_speeds`]). A steady descent then falls about 2–4 times faster than a
//! flutter in the same fall, as in the model.

use crate::regime::Regime;

/// Mean descent speed of steady broadside descent over U: the model's fixed point
/// `v = −sqrt(π / (A + B))` (A = 1.4, B = 1.0) in units of `U / √2`.
pub const BROADSIDE_DESCENT: f64 = 0.809;

/// The APW model's mean descent speed over U while fluttering periodically, `(I*, v/U)`
/// (paper coefficients, released at rest 0.3 rad from horizontal, the last 200 of 400 time
/// units, RK4 with dt = 0.005, as [`super::APW_FLUTTER`]); held at the end rows outside.
pub const APW_FLUTTER_DESCENT: [(f64, f64); 5] = [
    (0.3, 0.207),
    (0.5, 0.213),
    (0.8, 0.230),
    (1.0, 0.320),
    (1.1, 0.415),
];

/// The APW model's mean descent speed over U while tumbling periodically, `(I*, v/U)`,
/// measured as [`APW_FLUTTER_DESCENT`]; the model tumbles periodically only in
/// I* ≈ 1.25–1.42 (`docs/physics.md#apw-windows`), so the end rows hold outside.
pub const APW_TUMBLING_DESCENT: [(f64, f64); 4] =
    [(1.25, 0.685), (1.3, 0.410), (1.35, 0.282), (1.4, 0.233)];

/// The APW model's mean descent speed over U in its chaotic window (I* ≈ 1.8–2.8): 0.413 at
/// I* = 2.0 and 0.453 at 2.5, measured as [`APW_FLUTTER_DESCENT`]; their mean.
pub const APW_CHAOTIC_DESCENT: f64 = 0.433;

/// `rows` (sorted by their first column) at `x`, linear between rows and held at the end
/// rows outside them.
pub(super) fn held_lerp(rows: &[(f64, f64)], x: f64) -> f64 {
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let k = rows
        .windows(2)
        .position(|r| x <= r[1].0)
        .unwrap_or(rows.len() - 2);
    let (lo, hi) = (rows[k], rows[k + 1]);
    lo.1 + (x - lo.0) / (hi.0 - lo.0) * (hi.1 - lo.1)
}

/// The model's mean descent speed over U of `regime` for a body of the model's `inertia`
/// (I*). Helix and spiral have no planar counterpart: they grow out of the fluttering zigzag
/// whose plane starts to turn (Zhong, Chen & Lee 2011) and take fluttering's speed.
pub fn model_descent(regime: Regime, inertia: f64) -> f64 {
    match regime {
        Regime::SteadyDescent => BROADSIDE_DESCENT,
        Regime::Fluttering | Regime::Helix | Regime::Spiral => {
            held_lerp(&APW_FLUTTER_DESCENT, inertia)
        }
        Regime::Chaotic => APW_CHAOTIC_DESCENT,
        Regime::Tumbling => held_lerp(&APW_TUMBLING_DESCENT, inertia),
    }
}

/// The mean descent speed (m/s) of each piece of a fall of `sequence` from `height` in which
/// every piece but the last descends `transients[j]` metres (the last runs to the ground),
/// for a body of descent-speed scale `u` (eq 2.15) and model `inertia`: `u c_j / c̄` with
/// `c̄ = h / Σ h_j / c_j`, so that the pieces together take `h / u` (see the module docs).
/// The synthesizer's plumbing: `transients` holds one height fewer than `sequence` has
/// motions, all positive and together below `height`.
pub(crate) fn piece_descent_speeds(
    sequence: &[Regime],
    transients: &[f64],
    height: f64,
    u: f64,
    inertia: f64,
) -> Vec<f64> {
    let last = height - transients.iter().sum::<f64>();
    let heights = transients.iter().copied().chain(std::iter::once(last));
    let c: Vec<f64> = sequence
        .iter()
        .map(|&r| model_descent(r, inertia))
        .collect();
    let time: f64 = heights.zip(&c).map(|(h, c)| h / c).sum();
    let mean = height / time;
    c.iter().map(|c| u * c / mean).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::Apw;
    use crate::test_support::assert_close;

    /// Mean descent speed over U of the APW model at `inertia`, measured as the tables say.
    fn apw_descent(inertia: f64) -> f64 {
        let (a, b) = crate::ode::apw_settled_span(inertia);
        -(b.y - a.y) / (b.t - a.t) / std::f64::consts::SQRT_2
    }

    #[test]
    fn the_tables_are_what_the_model_does() {
        assert_close!(
            BROADSIDE_DESCENT,
            -Apw::new(1.0).unwrap().broadside_descent_speed() / std::f64::consts::SQRT_2,
            abs = 1e-3
        );
        for (inertia, v) in [APW_FLUTTER_DESCENT[0], APW_FLUTTER_DESCENT[4]] {
            assert_close!(
                apw_descent(inertia),
                v,
                abs = 0.005,
                "flutter at I* {inertia}"
            );
        }
        for (inertia, v) in [APW_TUMBLING_DESCENT[1], APW_TUMBLING_DESCENT[3]] {
            assert_close!(
                apw_descent(inertia),
                v,
                abs = 0.005,
                "tumble at I* {inertia}"
            );
        }
        // Fluttering stays within the model's 0.21–0.42 U over I* 0.3–1.1.
        assert!(APW_FLUTTER_DESCENT
            .iter()
            .all(|r| (0.2..=0.42).contains(&r.1)));
        assert_close!(apw_descent(2.0), 0.413, abs = 0.005);
    }

    #[test]
    fn a_fall_keeps_its_mean_descent_and_shares_it_in_the_models_proportions() {
        // A paper-like body (I* above the tables: held rows) that starts in steady descent
        // and tumbles: steady descent falls 0.809 / 0.233 = 3.5 times faster.
        let seq = [Regime::SteadyDescent, Regime::Tumbling];
        let v = piece_descent_speeds(&seq, &[0.3], 1.25, 1.0, 3.3);
        assert_close!(v[0] / v[1], BROADSIDE_DESCENT / 0.233, rel = 1e-12);
        assert_close!(0.3 / v[0] + 0.95 / v[1], 1.25, rel = 1e-12);
        // A single motion descends at U.
        let v = piece_descent_speeds(&[Regime::Fluttering], &[], 0.5, 0.158, 0.2);
        assert_close!(v[0], 0.158, rel = 1e-12);
        // Between rows the speed is interpolated.
        assert_close!(model_descent(Regime::Fluttering, 0.9), 0.275, abs = 1e-12);
    }
}
