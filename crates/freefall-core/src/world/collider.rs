//! [`Collider`]s: solid spheres, capsules and oriented boxes, and the [`Contact`] that
//! pushes a point inside one back to its surface.

use glam::{Quat, Vec3};

use super::error::WorldError;
use super::{within_extent, MAX_EXTENT};
use crate::InvalidParameter;

/// A solid shape petals cannot enter. World frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Collider {
    /// A ball.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius (finite, > 0).
        radius: f32,
    },
    /// All points within `radius` of the segment from `a` to `b` (a pill; `a == b` is a
    /// sphere).
    Capsule {
        /// One end of the axis.
        a: Vec3,
        /// The other end of the axis.
        b: Vec3,
        /// Radius (finite, > 0).
        radius: f32,
    },
    /// A box of half extents `half_extents` along its own axes, turned by `rotation` about
    /// its centre (a table top, a roof, a crate).
    Cuboid {
        /// Centre.
        center: Vec3,
        /// Half the size along the box's local x, y, z (each finite, > 0).
        half_extents: Vec3,
        /// Orientation of the box's local axes in the world (a unit quaternion).
        rotation: Quat,
    },
}

/// Where a point inside a collider leaves it by the shortest way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// The nearest point of the surface, metres.
    pub point: Vec3,
    /// Outward unit normal of the surface there.
    pub normal: Vec3,
    /// How deep the point was, metres (≥ 0): its distance to `point`.
    pub depth: f32,
}

impl Collider {
    /// An axis-aligned box.
    pub fn cuboid(center: Vec3, half_extents: Vec3) -> Self {
        Collider::Cuboid {
            center,
            half_extents,
            rotation: Quat::IDENTITY,
        }
    }

    /// Checks that every coordinate is finite and within ±[`MAX_EXTENT`] (10⁶ m), radii and
    /// half extents are > 0 and at most [`MAX_EXTENT`], and a box's rotation is a unit
    /// quaternion (within 1e-4). Within these bounds every distance and contact is finite.
    pub fn validate(&self) -> Result<(), WorldError> {
        let bad = |name, value: &dyn std::fmt::Debug, expected| {
            Err(InvalidParameter::new(name, value, expected).into())
        };
        let size = |r: f32| r.is_finite() && r > 0.0 && r <= MAX_EXTENT;
        match *self {
            Collider::Sphere { center, radius } => {
                if !within_extent(center) {
                    return bad(
                        "sphere center",
                        &center,
                        "finite and within ±1e6 m (MAX_EXTENT)",
                    );
                }
                if !size(radius) {
                    return bad("sphere radius", &radius, "finite, > 0 and at most 1e6 m");
                }
            }
            Collider::Capsule { a, b, radius } => {
                if !(within_extent(a) && within_extent(b)) {
                    return bad(
                        "capsule ends",
                        &[a, b],
                        "finite and within ±1e6 m (MAX_EXTENT)",
                    );
                }
                if !size(radius) {
                    return bad("capsule radius", &radius, "finite, > 0 and at most 1e6 m");
                }
            }
            Collider::Cuboid {
                center,
                half_extents,
                rotation,
            } => {
                if !within_extent(center) {
                    return bad(
                        "box center",
                        &center,
                        "finite and within ±1e6 m (MAX_EXTENT)",
                    );
                }
                if !(half_extents.min_element() > 0.0 && within_extent(half_extents)) {
                    return bad(
                        "box half extents",
                        &half_extents,
                        "finite, > 0 and at most 1e6 m on every axis",
                    );
                }
                if !(rotation.is_finite() && (rotation.length() - 1.0).abs() <= 1e-4) {
                    return bad("box rotation", &rotation, "a finite unit quaternion");
                }
            }
        }
        Ok(())
    }

    /// Signed distance from `p` to the surface, metres: negative inside, positive outside.
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        match *self {
            Collider::Sphere { center, radius } => (p - center).length() - radius,
            Collider::Capsule { a, b, radius } => {
                (p - closest_on_segment(a, b, p)).length() - radius
            }
            Collider::Cuboid {
                center,
                half_extents,
                rotation,
            } => {
                let q = (rotation.inverse() * (p - center)).abs() - half_extents;
                q.max(Vec3::ZERO).length() + q.max_element().min(0.0)
            }
        }
    }

    /// If `p` is inside the collider or on its surface, the nearest surface point and the
    /// outward normal there; `None` outside.
    pub fn contact(&self, p: Vec3) -> Option<Contact> {
        match *self {
            Collider::Sphere { center, radius } => ball_contact(center, radius, p, Vec3::Y),
            Collider::Capsule { a, b, radius } => {
                // A point on the axis leaves across it: upwards as far as the axis allows.
                let axis = (b - a).normalize_or_zero();
                let across = (Vec3::Y - axis * axis.y).normalize_or(Vec3::X);
                ball_contact(closest_on_segment(a, b, p), radius, p, across)
            }
            Collider::Cuboid {
                center,
                half_extents,
                rotation,
            } => {
                let local = rotation.inverse() * (p - center);
                let gap = half_extents - local.abs();
                if gap.min_element() < 0.0 {
                    return None;
                }
                // Leave through the nearest face.
                let axis = if gap.x <= gap.y && gap.x <= gap.z {
                    0
                } else if gap.y <= gap.z {
                    1
                } else {
                    2
                };
                let sign = if local[axis] < 0.0 { -1.0 } else { 1.0 };
                let mut out = local;
                out[axis] = sign * half_extents[axis];
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                Some(Contact {
                    point: center + rotation * out,
                    normal: (rotation * n).normalize(),
                    depth: gap[axis],
                })
            }
        }
    }

    /// A sphere around the whole collider: (centre, radius).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        match *self {
            Collider::Sphere { center, radius } => (center, radius),
            Collider::Capsule { a, b, radius } => (0.5 * (a + b), 0.5 * (b - a).length() + radius),
            Collider::Cuboid {
                center,
                half_extents,
                ..
            } => (center, half_extents.length()),
        }
    }
}

/// The point of the segment a–b nearest to `p`.
#[inline]
fn closest_on_segment(a: Vec3, b: Vec3, p: Vec3) -> Vec3 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
}

/// Contact with the ball of `radius` about `center`; a point at the very centre leaves
/// along `fallback` (a unit vector).
#[inline]
fn ball_contact(center: Vec3, radius: f32, p: Vec3, fallback: Vec3) -> Option<Contact> {
    let d = p - center;
    let len2 = d.length_squared();
    if len2 > radius * radius {
        return None;
    }
    let len = len2.sqrt();
    let normal = if len > 0.0 { d / len } else { fallback };
    Some(Contact {
        point: center + normal * radius,
        normal,
        depth: radius - len,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    fn shapes() -> [Collider; 3] {
        [
            Collider::Sphere {
                center: Vec3::new(1.0, 2.0, 3.0),
                radius: 0.7,
            },
            Collider::Capsule {
                a: Vec3::new(-1.0, 1.0, 0.0),
                b: Vec3::new(1.0, 1.5, 0.5),
                radius: 0.3,
            },
            Collider::Cuboid {
                center: Vec3::new(0.0, 1.0, 0.0),
                half_extents: Vec3::new(1.0, 0.2, 0.5),
                rotation: Quat::from_rotation_z(0.4) * Quat::from_rotation_y(0.9),
            },
        ]
    }

    #[test]
    fn colliders_beyond_the_world_extent_are_refused() {
        // A capsule from -3e38 x to 3e38 x would make every contact with it NaN (b - a
        // overflows to infinity).
        let x = Vec3::X;
        for c in [
            Collider::Capsule {
                a: -3e38 * x,
                b: 3e38 * x,
                radius: 1.0,
            },
            Collider::Sphere {
                center: 2e6 * x,
                radius: 1.0,
            },
            Collider::Sphere {
                center: Vec3::ZERO,
                radius: 3e38,
            },
            Collider::cuboid(Vec3::ZERO, Vec3::splat(3e38)),
        ] {
            assert!(
                matches!(c.validate(), Err(WorldError::InvalidParameter(_))),
                "{c:?}"
            );
        }
        // At the bound every distance and contact stays finite.
        let c = Collider::Capsule {
            a: -MAX_EXTENT * x,
            b: MAX_EXTENT * Vec3::ONE,
            radius: MAX_EXTENT,
        };
        c.validate().unwrap();
        for p in [
            Vec3::ZERO,
            -MAX_EXTENT * Vec3::ONE,
            Vec3::new(1e6, -1e6, 1e6),
        ] {
            assert!(c.signed_distance(p).is_finite());
            if let Some(k) = c.contact(p) {
                assert!(k.point.is_finite() && k.normal.is_finite() && k.depth.is_finite());
            }
        }
        assert!(c.contact(Vec3::ZERO).is_some());
    }

    #[test]
    fn a_contact_lies_on_the_surface_along_the_normal() {
        for shape in shapes() {
            shape.validate().unwrap();
            let (c, r) = shape.bounding_sphere();
            let mut inside = 0;
            for k in 0..2000 {
                // A deterministic scatter through the bounding sphere.
                let t = k as f32;
                let dir = Vec3::new((t * 0.37).sin(), (t * 0.61).cos(), (t * 0.83).sin());
                let p = c + r * (t * 0.618_034).fract() * dir;
                let sd = shape.signed_distance(p);
                match shape.contact(p) {
                    Some(hit) => {
                        inside += 1;
                        assert!(sd <= 1e-5, "{shape:?} {p}");
                        assert_close!(hit.normal.length(), 1.0, abs = 1e-5);
                        assert_close!(shape.signed_distance(hit.point), 0.0, abs = 1e-5);
                        assert_close!(hit.depth, -sd, abs = 1e-5);
                        assert_close!((hit.point - p).length(), hit.depth, abs = 1e-5);
                        // Just outside along the normal is outside.
                        assert!(shape.signed_distance(hit.point + 1e-3 * hit.normal) > 0.0);
                    }
                    None => assert!(sd > -1e-5, "{shape:?} {p}"),
                }
            }
            assert!(inside > 50, "{shape:?}: {inside}");
        }
    }

    #[test]
    fn a_point_on_a_capsule_axis_leaves_across_it() {
        let log = Collider::Capsule {
            a: Vec3::new(-1.0, 1.0, 0.0),
            b: Vec3::new(1.0, 1.5, 0.5),
            radius: 0.3,
        };
        let hit = log.contact(Vec3::new(0.0, 1.25, 0.25)).unwrap();
        assert_close!(log.signed_distance(hit.point), 0.0, abs = 1e-6);
        assert!(hit.normal.y > 0.9);
    }

    #[test]
    fn a_table_top_pushes_up_and_its_side_pushes_sideways() {
        let table = Collider::cuboid(Vec3::new(0.0, 0.75, 0.0), Vec3::new(0.6, 0.02, 0.4));
        let hit = table.contact(Vec3::new(0.1, 0.76, 0.2)).unwrap();
        assert_eq!(hit.normal, Vec3::Y);
        assert_close!(hit.point.y, 0.77, abs = 1e-6);
        let hit = table.contact(Vec3::new(0.595, 0.75, 0.0)).unwrap();
        assert_eq!(hit.normal, Vec3::X);
        assert!(table.contact(Vec3::new(0.0, 0.8, 0.0)).is_none());
    }

    #[test]
    fn bad_shapes_are_refused() {
        for bad in [
            Collider::Sphere {
                center: Vec3::ZERO,
                radius: 0.0,
            },
            Collider::Sphere {
                center: Vec3::NAN,
                radius: 1.0,
            },
            Collider::Capsule {
                a: Vec3::ZERO,
                b: Vec3::INFINITY,
                radius: 1.0,
            },
            Collider::cuboid(Vec3::ZERO, Vec3::new(1.0, -1.0, 1.0)),
            Collider::Cuboid {
                center: Vec3::ZERO,
                half_extents: Vec3::ONE,
                rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 2.0),
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
