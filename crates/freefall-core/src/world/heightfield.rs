//! [`Heightfield`]: a ground given as a regular grid of heights, interpolated bilinearly.

use glam::{Vec2, Vec3};

use super::error::WorldError;
use super::ground::Ground;
use super::MAX_EXTENT;
use crate::InvalidParameter;

/// A ground from an `nx × nz` grid of heights `spacing` metres apart, sample (i, j) at
/// `(origin.x + i·spacing, origin.y + j·spacing)` in (x, z), interpolated bilinearly within
/// each cell. Outside the grid the edge heights continue level (the position is clamped to
/// the grid), so the ground is defined everywhere and stays continuous.
///
/// The normal is that of the bilinear surface, n ∝ (−∂h/∂x, 1, −∂h/∂z); it is continuous
/// inside a cell and jumps across cell edges (the surface has creases there, as any
/// bilinear patchwork does).
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    origin: Vec2,
    spacing: f32,
    nx: usize,
    nz: usize,
    heights: Vec<f32>,
    max: f32,
    min: f32,
}

impl Heightfield {
    /// Finest sample spacing accepted, metres: 1 µm. With heights within ±[`MAX_EXTENT`] the
    /// slopes stay below 2·10¹², so the normal is always finite.
    pub const MIN_SPACING: f32 = 1.0e-6;

    /// A heightfield of `nx × nz` samples (each ≥ 2) from `heights` in row-major order,
    /// x fastest (`heights[i + nx·j]` is sample (i, j)); `origin` is the (x, z) of sample
    /// (0, 0) and `spacing` the distance between samples, metres (in
    /// [[`Heightfield::MIN_SPACING`], [`MAX_EXTENT`]]). Heights and the whole grid lie within
    /// ±[`MAX_EXTENT`].
    ///
    /// # Errors
    /// [`WorldError::GridTooSmall`], [`WorldError::HeightCount`] for a slice of another
    /// length than nx · nz, [`WorldError::NonFiniteHeight`],
    /// [`WorldError::HeightOutOfRange`], and [`WorldError::InvalidParameter`] for a bad
    /// origin, spacing or a grid reaching beyond [`MAX_EXTENT`].
    pub fn new(
        origin: Vec2,
        spacing: f32,
        nx: usize,
        nz: usize,
        heights: &[f32],
    ) -> Result<Self, WorldError> {
        if nx < 2 || nz < 2 {
            return Err(WorldError::GridTooSmall { nx, nz });
        }
        let expected = nx
            .checked_mul(nz)
            .ok_or(WorldError::GridTooSmall { nx, nz })?;
        if heights.len() != expected {
            return Err(WorldError::HeightCount {
                nx,
                nz,
                expected,
                got: heights.len(),
            });
        }
        if let Some((index, &value)) = heights.iter().enumerate().find(|(_, h)| !h.is_finite()) {
            return Err(WorldError::NonFiniteHeight { index, value });
        }
        if let Some((index, &value)) = heights
            .iter()
            .enumerate()
            .find(|(_, h)| h.abs() > MAX_EXTENT)
        {
            return Err(WorldError::HeightOutOfRange { index, value });
        }
        if !(origin.is_finite() && origin.abs().max_element() <= MAX_EXTENT) {
            return Err(InvalidParameter::new(
                "origin",
                origin,
                "finite and within ±1e6 m (MAX_EXTENT)",
            )
            .into());
        }
        if !(spacing.is_finite() && (Self::MIN_SPACING..=MAX_EXTENT).contains(&spacing)) {
            return Err(
                InvalidParameter::new("spacing", spacing, "finite and in [1e-6, 1e6] m").into(),
            );
        }
        let far = origin + Vec2::new((nx - 1) as f32, (nz - 1) as f32) * spacing;
        if !(far.is_finite() && far.abs().max_element() <= MAX_EXTENT) {
            return Err(InvalidParameter::new(
                "grid extent",
                far,
                "origin + (n - 1) * spacing within ±1e6 m (MAX_EXTENT)",
            )
            .into());
        }
        let max = heights.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        let min = heights.iter().copied().fold(f32::INFINITY, f32::min);
        Ok(Heightfield {
            origin,
            spacing,
            nx,
            nz,
            heights: heights.to_vec(),
            max,
            min,
        })
    }

    /// Samples along x and along z.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.nz)
    }

    /// The (x, z) of sample (0, 0), metres.
    pub fn origin(&self) -> Vec2 {
        self.origin
    }

    /// Distance between neighbouring samples, metres.
    pub fn spacing(&self) -> f32 {
        self.spacing
    }

    /// The heights, row-major, x fastest.
    pub fn heights(&self) -> &[f32] {
        &self.heights
    }

    /// The cell holding `xz` and the fractions (u, v) ∈ [0, 1]² across it, plus whether the
    /// position was clamped on each axis (the slope along a clamped axis is zero).
    #[inline]
    fn locate(&self, xz: Vec2) -> (usize, usize, f32, f32, bool, bool) {
        let f = (xz - self.origin) / self.spacing;
        let axis = |f: f32, n: usize| {
            let last = (n - 1) as f32;
            // A NaN position maps to the first sample.
            if f.is_nan() || f <= 0.0 {
                (0, 0.0, true)
            } else if f >= last {
                (n - 2, 1.0, true)
            } else {
                let i = (f as usize).min(n - 2);
                (i, f - i as f32, false)
            }
        };
        let (i, u, cx) = axis(f.x, self.nx);
        let (j, v, cz) = axis(f.y, self.nz);
        (i, j, u, v, cx, cz)
    }

    /// The four corner heights of cell (i, j): (h00, h10, h01, h11).
    #[inline]
    fn corners(&self, i: usize, j: usize) -> (f32, f32, f32, f32) {
        let k = i + self.nx * j;
        let h = &self.heights;
        (h[k], h[k + 1], h[k + self.nx], h[k + self.nx + 1])
    }
}

impl Ground for Heightfield {
    fn height(&self, xz: Vec2) -> f32 {
        let (i, j, u, v, _, _) = self.locate(xz);
        let (h00, h10, h01, h11) = self.corners(i, j);
        let near = h00 + u * (h10 - h00);
        let far = h01 + u * (h11 - h01);
        near + v * (far - near)
    }

    fn normal(&self, xz: Vec2) -> Vec3 {
        let (i, j, u, v, cx, cz) = self.locate(xz);
        let (h00, h10, h01, h11) = self.corners(i, j);
        let dx = if cx {
            0.0
        } else {
            ((1.0 - v) * (h10 - h00) + v * (h11 - h01)) / self.spacing
        };
        let dz = if cz {
            0.0
        } else {
            ((1.0 - u) * (h01 - h00) + u * (h11 - h10)) / self.spacing
        };
        Vec3::new(-dx, 1.0, -dz).normalize()
    }

    fn max_height(&self) -> f32 {
        self.max
    }

    fn max_height_over(&self, min: Vec2, max: Vec2) -> f32 {
        // The bilinear surface never rises above the corners of its cells: take the
        // highest sample of the cells the rectangle touches.
        let (i0, j0, ..) = self.locate(min);
        let (i1, j1, ..) = self.locate(max);
        let mut top = f32::NEG_INFINITY;
        for j in j0..=(j1 + 1).min(self.nz - 1) {
            for i in i0..=(i1 + 1).min(self.nx - 1) {
                top = top.max(self.heights[i + self.nx * j]);
            }
        }
        top
    }

    fn min_height(&self) -> f32 {
        self.min
    }

    fn flat_height(&self) -> Option<f32> {
        (self.max == self.min).then_some(self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    fn grid() -> Heightfield {
        // 3 × 3 samples 2 m apart from (−2, −2): a ridge along z = 0 in the middle row.
        #[rustfmt::skip]
        let h = [
            0.0, 0.0, 0.0,
            1.0, 2.0, 1.0,
            0.0, 0.5, 0.0,
        ];
        Heightfield::new(Vec2::new(-2.0, -2.0), 2.0, 3, 3, &h).unwrap()
    }

    #[test]
    fn heights_and_grids_beyond_the_world_extent_are_refused() {
        // Heights of ±3e38 would make height() and normal() NaN.
        let h = [3e38, -3e38, 3e38, -3e38];
        assert!(matches!(
            Heightfield::new(Vec2::ZERO, 1.0, 2, 2, &h),
            Err(WorldError::HeightOutOfRange { index: 0, .. })
        ));
        for (origin, spacing) in [
            (Vec2::splat(2e6), 1.0),
            (Vec2::ZERO, 1e-30),
            (Vec2::ZERO, 3e38),
            (Vec2::splat(9e5), 2e5),
        ] {
            assert!(
                matches!(
                    Heightfield::new(origin, spacing, 2, 2, &[0.0; 4]),
                    Err(WorldError::InvalidParameter(_))
                ),
                "{origin} {spacing}"
            );
        }
        // At the bounds, the steepest grid has finite heights and normals everywhere.
        let e = MAX_EXTENT;
        let g =
            Heightfield::new(Vec2::ZERO, Heightfield::MIN_SPACING, 2, 2, &[e, -e, -e, e]).unwrap();
        for xz in [
            Vec2::ZERO,
            Vec2::splat(5e-7),
            Vec2::new(1e-6, 0.0),
            Vec2::splat(-1.0),
        ] {
            assert!(g.height(xz).is_finite(), "{xz}");
            let n = g.normal(xz);
            assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-3, "{xz} {n}");
        }
    }

    #[test]
    fn samples_are_exact_and_cells_are_bilinear() {
        let g = grid();
        assert_eq!(g.height(Vec2::new(0.0, 0.0)), 2.0);
        assert_eq!(g.height(Vec2::new(-2.0, 0.0)), 1.0);
        // Cell (1, 0): h00 = 0 at (0, −2), h10 = 0, h01 = 2 at (0, 0), h11 = 1 at (2, 0).
        // At u = 0.25, v = 0.5: ½(0) + ½(2 + 0.25·(1 − 2)) = 0.875.
        assert_close!(g.height(Vec2::new(0.5, -1.0)), 0.875, abs = 1e-6);
        // Beyond the edges the edge heights continue level.
        assert_eq!(g.height(Vec2::new(50.0, 0.0)), 1.0);
        assert_eq!(g.height(Vec2::new(0.0, -9.0)), 0.0);
        assert_eq!(g.height(Vec2::new(f32::NAN, 0.0)), 1.0);
        assert_eq!((g.max_height(), g.min_height()), (2.0, 0.0));
        assert_eq!(g.flat_height(), None);
    }

    #[test]
    fn the_normal_is_the_gradient_of_the_bilinear_surface() {
        let g = grid();
        let e = 1e-3;
        for p in [
            Vec2::new(0.5, -1.0),
            Vec2::new(-1.3, 0.7),
            Vec2::new(1.9, 1.1),
        ] {
            let dx = (g.height(p + Vec2::X * e) - g.height(p - Vec2::X * e)) / (2.0 * e);
            let dz = (g.height(p + Vec2::Y * e) - g.height(p - Vec2::Y * e)) / (2.0 * e);
            let expect = Vec3::new(-dx, 1.0, -dz).normalize();
            assert!(g.normal(p).angle_between(expect) < 1e-3, "{p}");
        }
        // Outside the grid, level along the clamped axis.
        assert_eq!(g.normal(Vec2::new(9.0, 9.0)), Vec3::Y);
    }

    #[test]
    fn bad_grids_are_refused() {
        let o = Vec2::ZERO;
        assert_eq!(
            Heightfield::new(o, 1.0, 1, 4, &[0.0; 4]),
            Err(WorldError::GridTooSmall { nx: 1, nz: 4 })
        );
        assert_eq!(
            Heightfield::new(o, 1.0, 2, 2, &[0.0; 3]),
            Err(WorldError::HeightCount {
                nx: 2,
                nz: 2,
                expected: 4,
                got: 3
            })
        );
        assert!(matches!(
            Heightfield::new(o, 1.0, 2, 2, &[0.0, 1.0, f32::NAN, 0.0]),
            Err(WorldError::NonFiniteHeight { index: 2, .. })
        ));
        assert!(Heightfield::new(o, 0.0, 2, 2, &[0.0; 4]).is_err());
        assert!(Heightfield::new(o, f32::INFINITY, 2, 2, &[0.0; 4]).is_err());
        assert!(Heightfield::new(Vec2::NAN, 1.0, 2, 2, &[0.0; 4]).is_err());
        assert!(Heightfield::new(o, 1.0, usize::MAX, 2, &[0.0; 4]).is_err());
    }
}
