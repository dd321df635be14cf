//! The lane width of the fast kernel and the bit tricks it uses to work on a group of
//! petals at once, each as a named function with the exact contract the kernel relies on.
//!
//! A lane group is [`LANES`] petals, one [`Lanes`] register per quantity (glam's `Vec4`:
//! an SSE2 register on x86-64, a plain array where glam has no SIMD; no `unsafe`). Everything that
//! assumes the width is here or spelled with [`LANES`], so a wider group is one change of
//! this file and of the `Quad` layout.
//!
//! [`Real`] is the arithmetic that the per-petal formulas are written in, so one formula
//! serves one petal (`f32`, the scalar kernel) and a lane group (`Lanes`, the fast kernel)
//! with the same IEEE operations in the same order, that is, the same bits per lane.

use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::{BVec4A, Vec4};

use super::life::Life;

/// Petals per lane group (a `Quad` of the hot state).
pub(crate) const LANES: usize = 4;

/// One f32 quantity of a lane group: lane j for petal j of the group.
pub(crate) type Lanes = Vec4;

/// A per-lane condition, as the comparisons of [`Lanes`] give it.
pub(crate) type LaneMask = BVec4A;

/// The lane bits of a group: bit j for lane j.
pub(crate) const ALL_LANES: u32 = (1 << LANES) - 1;

/// The arithmetic of the kernel's formulas: one value (`f32`) or one lane group
/// ([`Lanes`]). Each operation is the same IEEE operation per lane.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f32, Output = Self>
    + Mul<f32, Output = Self>
{
    /// Clamped to [lo, hi]; for finite values (the two forms differ on NaN).
    fn clamp_to(self, lo: f32, hi: f32) -> Self;
    /// The square root (correctly rounded, as IEEE requires).
    fn sqrt(self) -> Self;
    /// 1 / self.
    fn recip(self) -> Self;
}

impl Real for f32 {
    #[inline]
    fn clamp_to(self, lo: f32, hi: f32) -> f32 {
        self.clamp(lo, hi)
    }
    #[inline]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline]
    fn recip(self) -> f32 {
        1.0 / self
    }
}

impl Real for Lanes {
    #[inline]
    fn clamp_to(self, lo: f32, hi: f32) -> Lanes {
        self.max(Vec4::splat(lo)).min(Vec4::splat(hi))
    }
    #[inline]
    fn sqrt(self) -> Lanes {
        Vec4::sqrt(self)
    }
    #[inline]
    fn recip(self) -> Lanes {
        Vec4::ONE / self
    }
}

/// The lanes whose phase in `life` is `phase`, as lane bits.
///
/// The four phase bytes are read as one little-endian word, XORed with `phase` in every
/// byte, and the zero bytes found by [`zero_bytes`]: two integer operations for the whole
/// group instead of four compares.
#[inline(always)]
pub(crate) fn phase_lanes(life: [Life; LANES], phase: Life) -> u32 {
    zero_bytes(phase_word(life) ^ splat_byte(phase as u8))
}

/// The lanes resting or fading, as lane bits: clearing the lowest bit of every phase byte
/// maps `Fading` onto `Resting` (they differ in that bit only, and no other phase maps
/// onto `Resting`), so the test is [`phase_lanes`]'s with one extra mask.
#[inline(always)]
pub(crate) fn settled_lanes(life: [Life; LANES]) -> u32 {
    const _: () = assert!(Life::Resting as u8 ^ 1 == Life::Fading as u8);
    const _: () = assert!(Life::Resting as u8 & 1 == 0);
    const LOW_BIT_CLEAR: u32 = 0xFEFE_FEFE;
    zero_bytes((phase_word(life) & LOW_BIT_CLEAR) ^ splat_byte(Life::Resting as u8))
}

/// The phase bytes of a group as one word, lane j in byte j (little-endian).
#[inline(always)]
fn phase_word(life: [Life; LANES]) -> u32 {
    u32::from_le_bytes(life.map(|l| l as u8))
}

/// `byte` in every byte of a word.
#[inline(always)]
const fn splat_byte(byte: u8) -> u32 {
    u32::from_le_bytes([byte; LANES])
}

/// Bit j set where byte j (little-endian) of `x` is zero.
///
/// The exact per-byte test of "Bit Twiddling Hacks" (no carries between bytes:
/// `(b & 0x7F) + 0x7F` sets the top bit of a byte for any nonzero low seven bits, the OR
/// with `b` for a set top bit), then the four top bits gathered into bits 0–3 by one
/// multiplication: bits 7, 15, 23, 31 shifted to 0, 8, 16, 24 and multiplied by
/// 2²¹ + 2¹⁴ + 2⁷ + 1 land on bits 21–24 with no two partial products meeting there.
#[inline(always)]
fn zero_bytes(x: u32) -> u32 {
    let nonzero = (((x & 0x7F7F_7F7F) + 0x7F7F_7F7F) | x) & 0x8080_8080;
    let zero = (!nonzero & 0x8080_8080) >> 7;
    (zero.wrapping_mul(0x0020_4081) >> 21) & ALL_LANES
}

/// For each lane bit set m, lane j is 1.0 where bit j of m is set, else 0.0.
const LANE_BLEND: [[f32; LANES]; 1 << LANES] = {
    let mut table = [[0.0; LANES]; 1 << LANES];
    let mut m = 0;
    while m < 1 << LANES {
        let mut j = 0;
        while j < LANES {
            table[m][j] = ((m >> j) & 1) as f32;
            j += 1;
        }
        m += 1;
    }
    table
};

/// The lane bits `bits` as a lane mask (for [`Vec4::select`]): one table load and one
/// compare, instead of building the mask lane by lane.
#[inline(always)]
pub(crate) fn lane_mask(bits: u32) -> LaneMask {
    Vec4::from_array(LANE_BLEND[(bits & ALL_LANES) as usize]).cmpeq(Vec4::ONE)
}

/// The lane bits of a lane mask.
#[inline(always)]
pub(crate) fn lane_bits(mask: LaneMask) -> u32 {
    mask.bitmask()
}

/// 2²³: adding it to a whole number in [0, 2²³) puts that number in the low 23 mantissa
/// bits of the sum (the exponent is then fixed).
const TWO_23: f32 = 8_388_608.0;

/// Each lane of `whole` (a whole number in [0, 2²³), as f32) as an integer: read from the
/// mantissa bits of `whole + 2²³`. The same value as `whole as u32`, without a saturating
/// float-to-integer conversion per lane.
#[inline(always)]
pub(crate) fn small_whole_to_u32(whole: Lanes) -> [u32; LANES] {
    (whole + Vec4::splat(TWO_23))
        .to_array()
        .map(|b| b.to_bits() & ((1 << 23) - 1))
}

/// The lanes where every one of `values` is finite: x · 0 is ±0 for a finite x and NaN
/// for an infinite or NaN one, so the sum of the products is (±)0 exactly where all are
/// finite, and a NaN wherever one is not. One multiply-add chain, one compare.
#[inline(always)]
pub(crate) fn finite_lanes<const N: usize>(values: [Lanes; N]) -> LaneMask {
    let zero = Vec4::ZERO;
    values
        .iter()
        .fold(zero, |sum, &v| sum + v * zero)
        .cmpeq(zero)
}

/// Whether a wind hold whose tilt has w-component `w` is stale (a petal just spawned or
/// unsettled, to sample the wind at its next sub-step): w = +0.0 marks it. A real tilt
/// never has w = 0 (w = cos(θ/2) ≥ cos(π/4) for tilts up to π/2) and no hold is given
/// w = −0.0, so a float compare with zero is the test.
#[inline(always)]
pub(crate) fn is_stale(w: f32) -> bool {
    w == 0.0
}

/// The lanes of a group whose holds are stale ([`is_stale`] per lane), as lane bits.
#[inline(always)]
pub(crate) fn stale_lanes(w: Lanes) -> u32 {
    lane_bits(w.cmpeq(Vec4::ZERO))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PHASES: [Life; 5] = [
        Life::Free,
        Life::Falling,
        Life::Resting,
        Life::Fading,
        Life::Lifted,
    ];

    #[test]
    fn zero_bytes_finds_exactly_the_zero_bytes() {
        // Every byte value in every position, next to nonzero and zero neighbours.
        for v in 0..=255u8 {
            for neighbour in [0u8, 7, 0x80, 0xFF] {
                for j in 0..LANES {
                    let mut bytes = [neighbour; LANES];
                    bytes[j] = v;
                    let expect: u32 = (0..LANES).map(|k| ((bytes[k] == 0) as u32) << k).sum();
                    assert_eq!(zero_bytes(u32::from_le_bytes(bytes)), expect, "{bytes:?}");
                }
            }
        }
    }

    /// Every group of four phases.
    fn groups() -> impl Iterator<Item = [Life; LANES]> {
        (0..5u32.pow(LANES as u32)).map(|k| {
            let mut g = [Life::Free; LANES];
            for (j, l) in g.iter_mut().enumerate() {
                *l = PHASES[(k / 5u32.pow(j as u32) % 5) as usize];
            }
            g
        })
    }

    fn bits(g: [Life; LANES], f: impl Fn(Life) -> bool) -> u32 {
        (0..LANES).map(|j| (f(g[j]) as u32) << j).sum()
    }

    #[test]
    fn phase_lanes_and_settled_lanes_name_the_lanes_of_each_phase() {
        for g in groups() {
            for p in PHASES {
                assert_eq!(phase_lanes(g, p), bits(g, |l| l == p), "{g:?} {p:?}");
            }
            let settled = bits(g, |l| matches!(l, Life::Resting | Life::Fading));
            assert_eq!(settled_lanes(g), settled, "{g:?}");
        }
    }

    #[test]
    fn a_lane_mask_holds_its_bits() {
        for m in 0..=ALL_LANES {
            let mask = lane_mask(m);
            assert_eq!(lane_bits(mask), m);
            let picked = Vec4::select(mask, Vec4::ONE, Vec4::ZERO).to_array();
            for (j, v) in picked.iter().enumerate() {
                assert_eq!(*v, ((m >> j) & 1) as f32);
            }
        }
    }

    #[test]
    fn small_whole_numbers_are_read_from_their_float_bits() {
        let wholes = [0u32, 1, 2, 3, 255, 4096, 1 << 22, (1 << 23) - 1];
        for w in wholes.chunks_exact(LANES) {
            let lanes = Vec4::from_array([w[0] as f32, w[1] as f32, w[2] as f32, w[3] as f32]);
            assert_eq!(small_whole_to_u32(lanes), [w[0], w[1], w[2], w[3]]);
        }
    }

    #[test]
    fn finite_lanes_is_is_finite_of_every_value() {
        let specials = [
            0.0f32,
            -0.0,
            1.5,
            -3e38,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for (k, &a) in specials.iter().enumerate() {
            for &b in &specials {
                let x = Vec4::new(a, b, 1.0, -2.0);
                let y = Vec4::new(b, 0.0, a, specials[(k + 3) % specials.len()]);
                let got = lane_bits(finite_lanes([x, y]));
                let (xa, ya) = (x.to_array(), y.to_array());
                let expect: u32 = (0..LANES)
                    .map(|j| ((xa[j].is_finite() && ya[j].is_finite()) as u32) << j)
                    .sum();
                assert_eq!(got, expect, "{x} {y}");
            }
        }
    }

    #[test]
    fn a_stale_hold_is_w_zero_and_no_real_tilt_is() {
        assert!(is_stale(0.0));
        assert!(!is_stale(std::f32::consts::FRAC_PI_4.cos()));
        assert!(!is_stale(1.0));
        let w = Vec4::new(0.0, 1.0, 0.0, 0.9);
        assert_eq!(stale_lanes(w), 0b0101);
        // Every tilt the kernel makes, up to W = π/2, has w ≥ cos(π/4) > 0.
        for k in 0..=100 {
            let gust = glam::Vec3::new(k as f32, 0.3, -0.5 * k as f32);
            let [_, _, w] = super::super::tilt::gust_tilt(gust, 1.0, std::f32::consts::FRAC_PI_2);
            assert!(
                !is_stale(w) && w >= std::f32::consts::FRAC_PI_4.cos() - 1e-6,
                "{w}"
            );
        }
    }
}
