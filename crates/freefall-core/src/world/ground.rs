//! The [`Ground`] trait and the two analytic grounds: [`FlatGround`] and [`SlopedGround`].

use glam::{Vec2, Vec3};

use super::error::WorldError;
use crate::InvalidParameter;

/// A ground surface y = h(x, z): a height and an upward unit normal at every horizontal
/// position `(x, z)` (metres; a [`Vec2`] holds x in `.x` and z in `.y`).
///
/// Implementations must be pure functions of the position (the runtime asks in parallel
/// chunks whose split depends on the thread count) and return finite values for finite
/// positions. The bounds [`Ground::max_height`] and [`Ground::min_height`] let a caller skip
/// the query for points that cannot touch the ground.
pub trait Ground: Send + Sync {
    /// The ground's height at `xz`, metres.
    fn height(&self, xz: Vec2) -> f32;

    /// The upward unit normal of the surface at `xz` (y component > 0).
    fn normal(&self, xz: Vec2) -> Vec3;

    /// Heights and normals at each of `xz` (all three slices the same length).
    fn sample(&self, xz: &[Vec2], heights: &mut [f32], normals: &mut [Vec3]) {
        for ((p, h), n) in xz.iter().zip(heights.iter_mut()).zip(normals.iter_mut()) {
            *h = self.height(*p);
            *n = self.normal(*p);
        }
    }

    /// An upper bound of the height over every position (`f32::INFINITY` if unbounded).
    fn max_height(&self) -> f32;

    /// An upper bound of the height over the rectangle of corners `min` and `max` (x, z;
    /// `min ≤ max`): what an emitter's area must lie above. Defaults to
    /// [`Ground::max_height`].
    fn max_height_over(&self, min: Vec2, max: Vec2) -> f32 {
        let _ = (min, max);
        self.max_height()
    }

    /// A lower bound of the height over every position (`f32::NEG_INFINITY` if unbounded).
    fn min_height(&self) -> f32;

    /// `Some(h)` if the ground is the level plane y = h everywhere (lets a caller, such as a
    /// GPU path, take a cheaper route); `None` otherwise.
    fn flat_height(&self) -> Option<f32> {
        None
    }
}

/// A level ground y = `height` everywhere (the default ground of a
/// [`crate::runtime::PetalField`] is [`FlatGround::ZERO`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatGround {
    height: f32,
}

impl FlatGround {
    /// The plane y = 0.
    pub const ZERO: FlatGround = FlatGround { height: 0.0 };

    /// The plane y = `height` (metres, finite).
    pub fn new(height: f32) -> Result<Self, WorldError> {
        if !height.is_finite() {
            return Err(InvalidParameter::new("height", height, "finite m").into());
        }
        Ok(FlatGround { height })
    }

    /// Its height, metres.
    pub fn height(&self) -> f32 {
        self.height
    }
}

impl Default for FlatGround {
    fn default() -> Self {
        FlatGround::ZERO
    }
}

impl Ground for FlatGround {
    fn height(&self, _xz: Vec2) -> f32 {
        self.height
    }

    fn normal(&self, _xz: Vec2) -> Vec3 {
        Vec3::Y
    }

    fn max_height(&self) -> f32 {
        self.height
    }

    fn min_height(&self) -> f32 {
        self.height
    }

    fn flat_height(&self) -> Option<f32> {
        Some(self.height)
    }
}

/// A tilted plane through `point` with upward unit normal `normal`: a hillside of constant
/// slope. Unbounded, so its height bounds are infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopedGround {
    point: Vec3,
    normal: Vec3,
}

impl SlopedGround {
    /// The steepest plane accepted: its normal's y component is at least this (a slope of
    /// about 89.4°); a steeper one would have no well-defined height h(x, z).
    pub const MIN_NORMAL_Y: f32 = 0.01;

    /// The plane through `point` (metres, finite) with normal along `normal` (finite,
    /// normalised here, y component ≥ [`SlopedGround::MIN_NORMAL_Y`] after that).
    pub fn new(point: Vec3, normal: Vec3) -> Result<Self, WorldError> {
        if !point.is_finite() {
            return Err(InvalidParameter::new("point", point, "finite m").into());
        }
        let n = normal.normalize_or_zero();
        if !(n.is_finite() && n.y >= Self::MIN_NORMAL_Y) {
            return Err(InvalidParameter::new(
                "normal",
                normal,
                "finite, non-zero, pointing up (y >= 0.01 once normalised)",
            )
            .into());
        }
        Ok(SlopedGround { point, normal: n })
    }

    /// The plane rising along the horizontal `direction` (x, z; non-zero, finite) at `slope`
    /// radians (in [0, 89°]) through `point`.
    pub fn rising(point: Vec3, direction: Vec2, slope: f32) -> Result<Self, WorldError> {
        let d = direction.normalize_or_zero();
        if !(d.is_finite() && d != Vec2::ZERO && (0.0..=89f32.to_radians()).contains(&slope)) {
            return Err(InvalidParameter::new(
                "direction / slope",
                (direction, slope),
                "a finite non-zero direction and a slope in [0, 89] degrees",
            )
            .into());
        }
        let (s, c) = slope.sin_cos();
        SlopedGround::new(point, Vec3::new(-s * d.x, c, -s * d.y))
    }
}

impl Ground for SlopedGround {
    fn height(&self, xz: Vec2) -> f32 {
        let n = self.normal;
        self.point.y - (n.x * (xz.x - self.point.x) + n.z * (xz.y - self.point.z)) / n.y
    }

    fn normal(&self, _xz: Vec2) -> Vec3 {
        self.normal
    }

    fn max_height_over(&self, min: Vec2, max: Vec2) -> f32 {
        // A plane's highest point over a rectangle is at one of its corners.
        [min, max, Vec2::new(min.x, max.y), Vec2::new(max.x, min.y)]
            .into_iter()
            .map(|c| self.height(c))
            .fold(f32::NEG_INFINITY, f32::max)
    }

    fn max_height(&self) -> f32 {
        if self.normal.y == 1.0 {
            self.point.y
        } else {
            f32::INFINITY
        }
    }

    fn min_height(&self) -> f32 {
        if self.normal.y == 1.0 {
            self.point.y
        } else {
            f32::NEG_INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    #[test]
    fn a_flat_ground_is_level_at_its_height() {
        let g = FlatGround::new(-2.5).unwrap();
        let mut h = [0.0; 2];
        let mut n = [Vec3::ZERO; 2];
        g.sample(
            &[Vec2::new(1.0, 2.0), Vec2::new(-40.0, 9.0)],
            &mut h,
            &mut n,
        );
        assert_eq!(h, [-2.5, -2.5]);
        assert_eq!(n, [Vec3::Y, Vec3::Y]);
        assert_eq!(g.flat_height(), Some(-2.5));
        assert!(FlatGround::new(f32::NAN).is_err());
        assert!(FlatGround::new(f32::INFINITY).is_err());
    }

    #[test]
    fn a_sloped_plane_rises_at_its_slope_and_contains_its_point() {
        let slope = 20f32.to_radians();
        let p = Vec3::new(1.0, 2.0, -1.0);
        let g = SlopedGround::rising(p, Vec2::new(1.0, 0.0), slope).unwrap();
        assert_close!(g.height(Vec2::new(1.0, -1.0)), 2.0, abs = 1e-6);
        // One metre along +x rises tan(20°); across the slope (z) nothing changes.
        assert_close!(
            g.height(Vec2::new(2.0, -1.0)),
            2.0 + slope.tan(),
            abs = 1e-5
        );
        assert_close!(g.height(Vec2::new(1.0, 7.0)), 2.0, abs = 1e-5);
        let n = g.normal(Vec2::ZERO);
        assert_close!(n.length(), 1.0, abs = 1e-6);
        assert_close!(n.angle_between(Vec3::Y), slope, abs = 1e-5);
        // The normal is perpendicular to a step along the surface.
        let a = Vec3::new(0.0, g.height(Vec2::new(0.0, 0.0)), 0.0);
        let b = Vec3::new(3.0, g.height(Vec2::new(3.0, 2.0)), 2.0);
        assert_close!(n.dot(b - a), 0.0, abs = 1e-5);
        assert_eq!(g.max_height(), f32::INFINITY);
        assert!(SlopedGround::new(p, Vec3::X).is_err());
        assert!(SlopedGround::new(p, Vec3::ZERO).is_err());
        assert!(SlopedGround::new(Vec3::NAN, Vec3::Y).is_err());
        assert!(SlopedGround::rising(p, Vec2::ZERO, 0.1).is_err());
        assert!(SlopedGround::rising(p, Vec2::X, 1.6).is_err());
    }
}
