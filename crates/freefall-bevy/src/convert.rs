//! Bevy's glam (0.32 under Bevy 0.19) to freefall's glam (0.34) and back, through plain
//! arrays: the two crates' vector types are distinct types with the same layout.

use bevy::math::{Quat, Vec3};
use freefall::core::glam as ff;

/// A Bevy vector as freefall's.
pub(crate) fn to_ff(v: Vec3) -> ff::Vec3 {
    ff::Vec3::from_array(v.to_array())
}

/// A freefall vector as Bevy's.
pub(crate) fn from_ff(v: ff::Vec3) -> Vec3 {
    Vec3::from_array(v.to_array())
}

/// A freefall quaternion as Bevy's.
pub(crate) fn quat_from_ff(q: ff::Quat) -> Quat {
    Quat::from_array(q.to_array())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_and_quaternions_round_trip_bit_for_bit() {
        let v = Vec3::new(1.5, -2.25, 1e-7);
        assert_eq!(from_ff(to_ff(v)), v);
        let q = ff::Quat::from_euler(ff::EulerRot::YXZ, 0.3, -1.1, 2.0);
        assert_eq!(quat_from_ff(q).to_array(), q.to_array());
    }
}
