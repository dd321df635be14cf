//! A falling petal's world pose from its motion's pose and its own frame:
//!
//! position = base + R_ψ(s · offset(t)),  rotation = tilt · R_ψ · normalise(q(t)),
//!
//! with R_ψ the petal's yaw about +y (given as sin ψ/2 and cos ψ/2), s its size factor and
//! tilt its eq 5.11 orientation noise `[x, 0, z, w]`. Written once over [`Real`], so the
//! scalar kernel (`f32`) and the fast one (a lane group) compute every petal with the same
//! operations in the same order: the same bits.
//!
//! The quaternion products are written out for the zero components of a yaw (0, s, 0, c)
//! and of a tilt (a, 0, b, d); multiplying by those zeros would change no value but the sign
//! of a zero.

use super::lanes::Real;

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
