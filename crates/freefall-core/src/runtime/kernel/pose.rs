//! A falling petal's world pose from its motion's pose and its own frame:
//!
//! position = base + R_ψ(s · offset(t)),  rotation = tilt · R_ψ · normalise(q(t)),
//!
//! with R_ψ the petal's yaw about +y (given as sin ψ/2 and cos ψ/2), s its size factor and
//! tilt its eq 5.11 orientation noise `[x, 0, z, w]`. Written once over [`Real`], so the
//! scalar kernel (`f32`) and the fast one (a lane group) compute every petal with the same
//! operations in the same order: the same bits.
//!
//! The motion's pose comes from its table: [`pose_lerp`] for one petal, [`pose_lerp4`] for a
//! lane group, the same lookup and the same bits.
//!
//! The quaternion products are written out for the zero components of a yaw (0, s, 0, c)
//! and of a tilt (a, 0, b, d); multiplying by those zeros would change no value but the sign
//! of a zero.

use glam::Vec4;

use super::lanes::{small_whole_to_u32, Lanes, Real, LANES};
use crate::runtime::motion_library::{Clip, MotionLibrary};

/// One petal's pose lookup: the linear interpolations of offset and rotation of clip
/// `clip` at local time `t` in [0, duration), the rotation not yet normalised
/// ([`world_rotation`] does that), from the interval record of
/// `MotionLibrary`'s table: the bits of `MotionLibrary::pose`'s lerps.
#[inline]
pub(crate) fn pose_lerp(library: &MotionLibrary, clip: &Clip, t: f32) -> (Vec4, Vec4) {
    let f = t * library.sample_rate();
    // As in `pose`, through i32 (intervals < 2²⁶; f ≥ 0): a cheaper conversion on x86-64
    // than to u32, the same value.
    let i = (f as i32).min(clip.intervals as i32 - 1);
    let a = f - i as f32;
    library.span((clip.first as i32 + i) as usize).lerp(a)
}

/// [`pose_lerp`] for a lane group, lane j playing `clips[j]` at local time lane j of `t`
/// (≥ 0): the interpolated offsets and rotations, bit for bit what `pose_lerp` gives each
/// lane. The index arithmetic runs lane-wide: the truncation and the clamp to the last
/// interval in f32 (exact: an index is below 2²³, see
/// [`crate::runtime::MAX_MOTION_INTERVALS`]), the integer index read by
/// [`small_whole_to_u32`].
#[inline(always)]
pub(crate) fn pose_lerp4(
    library: &MotionLibrary,
    clips: &[&Clip; LANES],
    t: Lanes,
) -> ([Vec4; LANES], [Vec4; LANES]) {
    let f = t * library.sample_rate();
    let last = Lanes::from_array(clips.map(|c| c.last_interval));
    let i = f.trunc().min(last);
    let a = (f - i).to_array();
    let index = small_whole_to_u32(i);
    let lane = |j: usize| {
        library
            .span((index[j] + clips[j].first) as usize)
            .lerp(a[j])
    };
    let lanes: [(Vec4, Vec4); LANES] = std::array::from_fn(lane);
    (lanes.map(|l| l.0), lanes.map(|l| l.1))
}

/// Rotates `(x, z)` about +y by the yaw ψ given as `s` = sin ψ/2 and `c` = cos ψ/2.
#[inline(always)]
pub(crate) fn yaw_rotate_xz<T: Real>(s: T, c: T, x: T, z: T) -> (T, T) {
    let cos = c * c - s * s;
    // sin ψ = 2 s c; s + s is 2 s exactly.
    let sin = (s + s) * c;
    (cos * x + sin * z, -sin * x + cos * z)
}

/// base + R_ψ(size · offset), for the yaw (`s`, `c`) as in [`yaw_rotate_xz`].
#[inline(always)]
pub(crate) fn world_position<T: Real>(
    base: [T; 3],
    offset: [T; 3],
    size: T,
    (s, c): (T, T),
) -> [T; 3] {
    let (px, py, pz) = (offset[0] * size, offset[1] * size, offset[2] * size);
    let (wx, wz) = yaw_rotate_xz(s, c, px, pz);
    [base[0] + wx, base[1] + py, base[2] + wz]
}

/// tilt · yaw · normalise(q) for the interpolated (not yet unit) motion rotation `q`
/// `[x, y, z, w]`, the yaw (`s`, `c`) = (sin ψ/2, cos ψ/2) and the tilt `[a, b, d]` (the
/// quaternion (a, 0, b, d)).
#[inline(always)]
pub(crate) fn world_rotation<T: Real>(q: [T; 4], (s, c): (T, T), [a, b, d]: [T; 3]) -> [T; 4] {
    let [x, y, z, w] = q;
    // nlerp: normalise the interpolated rotation.
    let inv = (x * x + y * y + z * z + w * w).sqrt().recip();
    let (x, y, z, w) = (x * inv, y * inv, z * inv, w * inv);
    // yaw · q with yaw = (0, s, 0, c).
    let rx = c * x + s * z;
    let ry = c * y + s * w;
    let rz = c * z - s * x;
    let rw = c * w - s * y;
    // tilt · (yaw · q) with tilt = (a, 0, b, d).
    [
        d * rx + a * rw - b * ry,
        d * ry - a * rz + b * rx,
        d * rz + a * ry + b * rw,
        d * rw - a * rx - b * rz,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};

    /// The lane group's lookup is the one petal's to the bit, at every clip's start, end
    /// and in between, and past the end (a lane that is not airborne).
    #[test]
    fn four_lane_lookup_is_the_one_lane_lookup_to_the_bit() {
        let lib = MotionLibrary::demo(4, 9);
        let clips: Vec<&Clip> = lib.clips.iter().collect();
        let mut k = 0u32;
        for step in 0..2000 {
            // Times across each clip, at its end and past it (a lane that is not airborne
            // may be past its clip), and very large ones.
            let ts = [0usize, 1, 2, 3].map(|j| {
                k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                let clip = clips[(step + j) % clips.len()];
                match k % 5 {
                    0 => clip.duration * (k >> 8) as f32 / (1 << 24) as f32,
                    1 => clip.duration,
                    2 => clip.duration * (1.0 - f32::EPSILON),
                    3 => clip.duration * 1.5,
                    _ => 3.0e9,
                }
            });
            let four = [0usize, 1, 2, 3].map(|j| clips[(step + j) % clips.len()]);
            let (o, r) = pose_lerp4(&lib, &four, Vec4::from_array(ts));
            for j in 0..4 {
                let (eo, er) = pose_lerp(&lib, four[j], ts[j]);
                assert_eq!(
                    o[j].to_array().map(f32::to_bits),
                    eo.to_array().map(f32::to_bits)
                );
                assert_eq!(
                    r[j].to_array().map(f32::to_bits),
                    er.to_array().map(f32::to_bits)
                );
            }
        }
    }

    #[test]
    fn the_lookup_is_the_lerp_between_the_two_samples_to_the_bit() {
        let lib = MotionLibrary::demo(4, 9);
        for clip in &lib.clips {
            for k in 0..=400 {
                let t =
                    (clip.duration * k as f32 / 400.0).min(clip.duration * (1.0 - f32::EPSILON));
                let f = t * lib.sample_rate();
                let i = (f as u32).min(clip.intervals - 1);
                let a = f - i as f32;
                let (s0, s1) = (lib.sample(clip.first + i), lib.sample(clip.first + i + 1));
                let o = |s: ([f32; 3], [f32; 4])| Vec3::from_array(s.0).extend(0.0);
                let q = |s: ([f32; 3], [f32; 4])| Vec4::from_array(s.1);
                let expect = (o(s0) + (o(s1) - o(s0)) * a, q(s0) + (q(s1) - q(s0)) * a);
                let got = pose_lerp(&lib, clip, t);
                assert_eq!(
                    got.0.to_array().map(f32::to_bits),
                    expect.0.to_array().map(f32::to_bits)
                );
                assert_eq!(
                    got.1.to_array().map(f32::to_bits),
                    expect.1.to_array().map(f32::to_bits)
                );
            }
        }
    }

    #[test]
    fn the_pose_is_the_quaternion_products_it_stands_for() {
        for k in 0..64 {
            let f = k as f32;
            let psi = 0.37 * f - 5.0;
            let (s, c) = (0.5 * psi).sin_cos();
            let yaw = Quat::from_rotation_y(psi);
            let tilt = Quat::from_axis_angle(Vec3::new(0.6, 0.0, -0.8), 0.02 * f);
            let motion = Quat::from_euler(glam::EulerRot::XYZ, 0.1 * f, -0.2 * f, 0.05 * f);
            // Scaled by 1.3: the rotation is normalised on the way.
            let q = (motion * 1.3).to_array();
            let r = world_rotation(q, (s, c), [tilt.x, tilt.z, tilt.w]);
            let expect = tilt * yaw * motion;
            let got = Quat::from_array(r);
            assert!(got.dot(expect).abs() > 1.0 - 1e-6, "{got} {expect}");
            let (base, offset, size) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.2, -f, 0.7), 1.1);
            let p = world_position(base.to_array(), offset.to_array(), size, (s, c));
            let expect = base + yaw * (offset * size);
            assert!(
                (Vec3::from_array(p) - expect).length() < 1e-4,
                "{p:?} {expect}"
            );
        }
    }
}
