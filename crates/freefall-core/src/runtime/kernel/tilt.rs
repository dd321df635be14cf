//! The eq 5.11 orientation noise as the per-frame kernel computes it: the same tilt as
//! [`crate::wind::orientation_perturbation`] (W·tanh(|u′|/u_ref) about up × u′), with the two
//! libm calls replaced by short rational/polynomial forms whose error is far below what a
//! renderer can show:
//!
//! - [`tanh_approx`]: a truncated Lambert continued fraction, |error| < 1·10⁻⁵;
//! - [`half_angle_sin_cos`]: Taylor polynomials of sin and cos for half-angles up to π/4
//!   (tilts up to W ≤ π/2, which the config enforces), |error| < 1·10⁻⁷.
//!
//! Together the tilt quaternion's components differ from the libm version's by less than
//! 1·10⁻⁵, i.e. the rotations by less than 2·10⁻⁵ rad (`matches_the_wind_module`).
//!
//! The forms are generic over [`Real`], so the kernel evaluates them four gusts at a time
//! ([`gust_tilt4`], one lane group per quantity) with the same operations in the same
//! order as the one-gust [`gust_tilt`]: the same bits per lane.

use std::ops::{Add, Sub};

use glam::Vec4;

use super::lanes::Real;

/// Largest argument the rational form is evaluated at: it reaches 1 at x ≈ 6.298, and
/// tanh(6.3) = 1 − 6.7·10⁻⁶, so everything beyond is 1.
const TANH_CLAMP: f32 = 6.3;

/// tanh(x) from the 8th convergent of Lambert's continued fraction
/// tanh x = x / (1 + x²/(3 + x²/(5 + x²/(7 + …)))), written out as the [9/8] Padé form
/// x·P(x²)/Q(x²), argument clamped to ±6.3 and result to ±1.
///
/// Maximum absolute error over the real line: 6.8·10⁻⁶ in exact arithmetic (at the clamp),
/// < 1·10⁻⁵ in f32 (tested). Odd, monotone up to f32 rounding (dips < 5·10⁻⁷), |result| ≤ 1, so
/// W stays the largest tilt. One division, no exponential.
#[inline]
pub(crate) fn tanh_approx<T: Real>(x: T) -> T
where
    f32: Add<T, Output = T>,
{
    let x = x.clamp_to(-TANH_CLAMP, TANH_CLAMP);
    let y = x * x;
    let p = 34_459_425.0 + y * (4_729_725.0 + y * (135_135.0 + y * (990.0 + y)));
    let q = 34_459_425.0 + y * (16_216_200.0 + y * (945_945.0 + y * (13_860.0 + y * 45.0)));
    (x * p / q).clamp_to(-1.0, 1.0)
}

/// (sin a, cos a) for |a| ≤ π/4 from their Taylor series to a¹¹ and a¹² (truncation error
/// below 2·10⁻⁹ there), in nested Horner form.
#[inline]
pub(crate) fn half_angle_sin_cos<T: Real>(a: T) -> (T, T)
where
    f32: Sub<T, Output = T>,
{
    let y = a * a;
    // Reciprocals folded at compile time: a division by 6.0 is not the same operation as a
    // multiplication by 1/6, so the compiler would otherwise keep six divisions.
    const S: [f32; 5] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0, 1.0 / 110.0];
    const C: [f32; 5] = [1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0, 1.0 / 90.0];
    let sin = a
        * (1.0
            - y * S[0] * (1.0 - y * S[1] * (1.0 - y * S[2] * (1.0 - y * S[3] * (1.0 - y * S[4])))));
    let cos =
        1.0 - y * C[0] * (1.0 - y * C[1] * (1.0 - y * C[2] * (1.0 - y * C[3] * (1.0 - y * C[4]))));
    (sin, cos)
}

/// The eq 5.11 tilt for gust `gust`: rotation by W·tanh(|gust|/reference_speed) about
/// up × gust (`max_angle` = W in [0, π/2], `reference_speed` > 0). Identity when the gust
/// has no horizontal part. Returned as `[x, z, w]`: a rotation about a horizontal axis has
/// no y component. The scalar kernel uses this, the fast one [`gust_tilt4`].
#[inline]
pub(crate) fn gust_tilt(gust: glam::Vec3, reference_speed: f32, max_angle: f32) -> [f32; 3] {
    let horizontal = (gust.x * gust.x + gust.z * gust.z).sqrt();
    if horizontal <= 1e-12 {
        return [0.0, 0.0, 1.0];
    }
    let angle = max_angle * tanh_approx(gust.length() / reference_speed);
    let (s, c) = half_angle_sin_cos(0.5 * angle);
    // Axis up × gust = (g_z, 0, −g_x), normalised by the horizontal gust.
    let k = s / horizontal;
    [gust.z * k, -gust.x * k, c]
}

/// [`gust_tilt`] for four gusts at once, given by their components (`gx`, `gy`, `gz`,
/// finite): the `[x, z, w]` of each lane's tilt, bit for bit what [`gust_tilt`] gives for
/// that gust.
#[inline]
pub(crate) fn gust_tilt4(
    [gx, gy, gz]: [Vec4; 3],
    reference_speed: f32,
    max_angle: f32,
) -> [Vec4; 3] {
    let horizontal = (gx * gx + gz * gz).sqrt();
    // Vec3::length's order: x² + y² + z², then the root.
    let length = (gx * gx + gy * gy + gz * gz).sqrt();
    let angle = max_angle * tanh_approx(length / reference_speed);
    let (s, c) = half_angle_sin_cos(0.5 * angle);
    let k = s / horizontal;
    // The identity where the gust has no horizontal part (k is not finite there).
    let flat = horizontal.cmple(Vec4::splat(1e-12));
    [
        Vec4::select(flat, Vec4::ZERO, gz * k),
        Vec4::select(flat, Vec4::ZERO, -gx * k),
        Vec4::select(flat, Vec4::ONE, c),
    ]
}

/// The quaternion of a `[x, z, w]` tilt from [`gust_tilt`] (for the tests; the kernels
/// multiply by the three components directly).
#[inline]
#[cfg(test)]
pub(crate) fn tilt_quat(tilt: [f32; 3]) -> glam::Quat {
    glam::Quat::from_xyzw(tilt[0], 0.0, tilt[1], tilt[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;
    use crate::wind::orientation_perturbation;
    use glam::Vec3;

    #[test]
    fn tanh_approx_is_within_ten_micro_of_tanh_odd_and_bounded() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = i as f32 * 1e-4; // 0 … 20
            let approx = tanh_approx(x);
            worst = worst.max((approx as f64 - (x as f64).tanh()).abs());
            assert!(approx <= 1.0);
            assert_eq!(tanh_approx(-x), -approx);
        }
        assert!(worst < 1e-5, "worst {worst}");
        // Non-decreasing (the tilt grows with the gust) up to f32 rounding of P and Q (~1e8):
        // dips of a few ulps (measured 4.2e-7).
        let mut last = 0.0f32;
        let mut dip = 0.0f32;
        for i in 0..=70_000 {
            let v = tanh_approx(i as f32 * 1e-4);
            dip = dip.max(last - v);
            last = last.max(v);
        }
        assert!(dip <= 4.0 * f32::EPSILON, "dip {dip}");
        assert_eq!(tanh_approx(1e30), 1.0);
        assert_eq!(tanh_approx(f32::INFINITY), 1.0);
    }

    #[test]
    fn half_angle_sin_cos_matches_libm_up_to_a_quarter_turn() {
        for i in 0..=10_000 {
            let a = i as f32 / 10_000.0 * std::f32::consts::FRAC_PI_4;
            let (s, c) = half_angle_sin_cos(a);
            assert_close!(s as f64, (a as f64).sin(), abs = 1e-7, "sin {a}");
            assert_close!(c as f64, (a as f64).cos(), abs = 1e-7, "cos {a}");
        }
    }

    #[test]
    fn matches_the_wind_module() {
        for w in [0.1f32, 0.6, std::f32::consts::FRAC_PI_2] {
            for i in 0..2000 {
                let u = i as f32 * 0.01;
                let gust = Vec3::new(
                    3.0 * (1.7 * u).sin(),
                    2.0 * (0.9 * u).cos(),
                    4.0 * (2.3 * u).sin() * u / 20.0,
                );
                let exact = orientation_perturbation(gust, 1.5, w);
                let fast = tilt_quat(gust_tilt(gust, 1.5, w));
                assert_close!(fast.length(), 1.0, abs = 1e-6);
                // Components within 1e-5: rotations within 2e-5 rad of each other.
                assert!(
                    (fast - exact).length() < 1e-5,
                    "{gust} {w}: {fast} vs {exact}"
                );
            }
        }
        assert_eq!(gust_tilt(Vec3::ZERO, 1.0, 0.5), [0.0, 0.0, 1.0]);
        assert_eq!(gust_tilt(Vec3::Y * 3.0, 1.0, 0.5), [0.0, 0.0, 1.0]);
    }

    #[test]
    fn four_wide_tilt_has_the_bits_of_the_scalar_one() {
        let gusts: Vec<Vec3> = (0..4000)
            .map(|i| {
                let u = i as f32 * 0.013;
                let scale = [1e-14, 1e-3, 1.0, 30.0, 1e30][i % 5];
                let g = Vec3::new((1.7 * u).sin(), (0.9 * u).cos(), (2.3 * u).sin() * u);
                let g = g * scale;
                // Some with no horizontal part, some with one component zero.
                match i % 7 {
                    0 => Vec3::new(0.0, g.y, 0.0),
                    1 => Vec3::new(g.x, g.y, 0.0),
                    _ => g,
                }
            })
            .collect();
        for w in [0.1f32, 0.6, std::f32::consts::FRAC_PI_2] {
            for four in gusts.chunks_exact(4) {
                let lanes = |f: fn(&Vec3) -> f32| {
                    Vec4::from_array([f(&four[0]), f(&four[1]), f(&four[2]), f(&four[3])])
                };
                let [x, z, c] =
                    gust_tilt4([lanes(|g| g.x), lanes(|g| g.y), lanes(|g| g.z)], 1.5, w);
                for (j, g) in four.iter().enumerate() {
                    let scalar = gust_tilt(*g, 1.5, w);
                    let wide = [x.to_array()[j], z.to_array()[j], c.to_array()[j]];
                    assert_eq!(scalar.map(f32::to_bits), wide.map(f32::to_bits), "{g} {w}");
                }
            }
        }
        assert_eq!(gust_tilt(Vec3::Y * 3.0, 1.0, 0.5), [0.0, 0.0, 1.0]);
    }
}
