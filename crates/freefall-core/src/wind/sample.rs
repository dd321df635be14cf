//! Bilinear and trilinear interpolation on a periodic grid of velocity triples, with
//! wrap-around on every axis (thesis §5.3 interpolates between the four nodes around a point).

use glam::{Vec3, Vec4};

use super::grid::GridShape;

/// Position of `x` (in grid units, any real number) on a periodic axis of `n` nodes:
/// the two bracketing nodes and the fraction of the way from the first to the second.
#[inline]
fn bracket(x: f64, n: usize) -> (usize, usize, f32) {
    // One floor and an integer remainder (cheaper than a float `rem_euclid`); the cast
    // saturates for |x| beyond 2⁶³ grid cells, which callers never reach with finite input.
    let floor = x.floor();
    let frac = (x - floor) as f32;
    let i0 = (floor as i64).rem_euclid(n as i64) as usize;
    let i1 = if i0 + 1 == n { 0 } else { i0 + 1 };
    (i0, i1, frac)
}

#[inline]
fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// A borrowed periodic grid of `[f32; 3]` nodes in the layout of [`GridShape`]
/// (node (i, j, k) at `i + n0 * (j + n1 * k)`).
#[derive(Clone, Copy, Debug)]
pub struct PeriodicGrid<'a> {
    pub(crate) nodes: &'a [[f32; 3]],
    pub(crate) n: [usize; 3],
}

impl<'a> PeriodicGrid<'a> {
    /// Wraps `nodes`; `None` if their number does not match `shape`.
    pub fn new(nodes: &'a [[f32; 3]], shape: GridShape) -> Option<Self> {
        (nodes.len() == shape.points()).then_some(Self {
            nodes,
            n: shape.sizes(),
        })
    }

    /// The node at integer indices (each taken modulo its axis size).
    #[inline]
    pub fn node(&self, i: usize, j: usize, k: usize) -> [f32; 3] {
        let [n0, n1, n2] = self.n;
        self.nodes[i % n0 + n0 * (j % n1 + n1 * (k % n2))]
    }

    /// Bilinear interpolation in the plane k = 0 at grid coordinates (x, y), wrapping.
    #[inline]
    pub fn bilinear(&self, x: f64, y: f64) -> [f32; 3] {
        let [n0, n1, _] = self.n;
        let (i0, i1, fx) = bracket(x, n0);
        let (j0, j1, fy) = bracket(y, n1);
        let r0 = j0 * n0;
        let r1 = j1 * n0;
        let a = lerp3(self.nodes[r0 + i0], self.nodes[r0 + i1], fx);
        let b = lerp3(self.nodes[r1 + i0], self.nodes[r1 + i1], fx);
        lerp3(a, b, fy)
    }

    /// Trilinear interpolation at grid coordinates (x, y, z), wrapping.
    #[inline]
    pub fn trilinear(&self, x: f64, y: f64, z: f64) -> [f32; 3] {
        let [n0, n1, n2] = self.n;
        let (i0, i1, fx) = bracket(x, n0);
        let (j0, j1, fy) = bracket(y, n1);
        let (k0, k1, fz) = bracket(z, n2);
        let at = |j: usize, k: usize| n0 * (j + n1 * k);
        let plane = |k: usize| {
            let a = lerp3(self.nodes[at(j0, k) + i0], self.nodes[at(j0, k) + i1], fx);
            let b = lerp3(self.nodes[at(j1, k) + i0], self.nodes[at(j1, k) + i1], fx);
            lerp3(a, b, fy)
        };
        lerp3(plane(k0), plane(k1), fz)
    }
}

/// Integer wrap of cell indices on one periodic axis of `n` nodes: a bit mask when `n` is a
/// power of two, a Euclidean remainder otherwise. Part of the f32 sampling path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisWrap {
    n: i32,
    /// `n − 1` when `n` is a power of two, −1 otherwise.
    mask: i32,
}

impl AxisWrap {
    /// The wrap of an axis of `n` nodes (1 ≤ n ≤ 2³⁰; grids are far smaller).
    pub(crate) fn new(n: usize) -> Self {
        let n = n.clamp(1, 1 << 30) as i32;
        let mask = if n.count_ones() == 1 { n - 1 } else { -1 };
        AxisWrap { n, mask }
    }

    /// The bit mask of a power-of-two axis.
    fn mask(self) -> Option<u32> {
        (self.mask >= 0).then_some(self.mask as u32)
    }

    /// Node index of cell `i` (any integer), in [0, n).
    #[inline(always)]
    fn wrap(self, i: i32) -> u32 {
        if self.mask >= 0 {
            (i & self.mask) as u32
        } else {
            i.rem_euclid(self.n) as u32
        }
    }
}

/// The nodes of a periodic grid laid out for the f32 fast path ([`FastGrid`]): every axis
/// of more than one node extended by a copy of its first node, so that the far corners of
/// any cell sit at fixed offsets from its first (only the cell itself wraps), each node a
/// [`Vec4`] (u′, v′, w′, 0), so that a node and the next along axis 0 are two aligned
/// loads.
#[derive(Clone, Debug)]
pub(crate) struct WrappedNodes {
    nodes: Vec<Vec4>,
    /// Node counts of the grid itself (not extended).
    n: [usize; 3],
}

impl WrappedNodes {
    /// The extended copy of `grid`.
    pub(crate) fn new(grid: PeriodicGrid<'_>) -> Self {
        let n = grid.n;
        let e = n.map(|n| if n > 1 { n + 1 } else { 1 });
        let mut nodes = Vec::with_capacity(e[0] * e[1] * e[2]);
        for k in 0..e[2] {
            for j in 0..e[1] {
                for i in 0..e[0] {
                    nodes.push(Vec3::from(grid.node(i, j, k)).extend(0.0));
                }
            }
        }
        WrappedNodes { nodes, n }
    }

    /// The sampler over these nodes.
    pub(crate) fn grid(&self) -> FastGrid<'_> {
        let e = self.n.map(|n| if n > 1 { n + 1 } else { 1 });
        let wrap = self.n.map(AxisWrap::new);
        FastGrid {
            nodes: &self.nodes,
            wrap,
            masks: wrap[0]
                .mask()
                .zip(wrap[1].mask())
                .zip(wrap[2].mask())
                .map(|((i, j), k)| [i, j, k]),
            stride: [e[0], e[0] * e[1]].map(|s| s as u32),
        }
    }
}

/// The f32 fast path of [`PeriodicGrid::bilinear`] and [`PeriodicGrid::trilinear`]: same
/// interpolation (same operations in the same order, so the same bits for the same grid
/// coordinates), with coordinates already in f32 grid units, four points at a time, over
/// [`WrappedNodes`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct FastGrid<'a> {
    nodes: &'a [Vec4],
    wrap: [AxisWrap; 3],
    /// The bit masks of the axes when all are powers of two.
    masks: Option<[u32; 3]>,
    /// Index strides of axes 1 and 2 in the extended layout. Indices are u32: a grid has
    /// at most 2²⁶ points ([`GridShape::MAX_POINTS`]), at most 1.5³ times as many extended,
    /// so every index is below 3.375 · 2²⁶ < 2²⁸.
    stride: [u32; 2],
}

/// a + (b − a)·t in each lane, as [`lerp3`].
#[inline(always)]
fn lerp4(a: Vec4, b: Vec4, t: f32) -> Vec4 {
    a + (b - a) * t
}

/// Four (u′, v′, w′, ·) rows as three lane-wide columns.
#[inline(always)]
fn columns(r: [Vec4; 4]) -> [Vec4; 3] {
    [
        Vec4::new(r[0].x, r[1].x, r[2].x, r[3].x),
        Vec4::new(r[0].y, r[1].y, r[2].y, r[3].y),
        Vec4::new(r[0].z, r[1].z, r[2].z, r[3].z),
    ]
}

impl FastGrid<'_> {
    /// Node `o` and the one after it along axis 0, as (u′, v′, w′, 0).
    #[inline(always)]
    fn pair(&self, o: u32) -> (Vec4, Vec4) {
        // Indices come from wrapped cells, so the read is in the extended grid (and, being
        // u32, `o + 2` cannot overflow: one bounds check).
        let o = o as usize;
        let r: &[Vec4; 2] = self.nodes[o..o + 2].try_into().unwrap();
        (r[0], r[1])
    }

    /// Extended-grid index of the first node of each of four cells (any integers, each
    /// axis wrapped): one `and` per axis when all are powers of two (one branch for the
    /// four lanes), a remainder per axis otherwise.
    #[inline(always)]
    fn index4(&self, [i, j, k]: [[i32; 4]; 3]) -> [u32; 4] {
        let [row, plane] = self.stride;
        if let Some([mi, mj, mk]) = self.masks {
            let at = |l: usize| {
                (i[l] as u32 & mi) + row * (j[l] as u32 & mj) + plane * (k[l] as u32 & mk)
            };
            [at(0), at(1), at(2), at(3)]
        } else {
            let [wi, wj, wk] = self.wrap;
            let at = |l: usize| wi.wrap(i[l]) + row * wj.wrap(j[l]) + plane * wk.wrap(k[l]);
            [at(0), at(1), at(2), at(3)]
        }
    }

    /// Bilinear interpolation in the plane k = 0 at four finite grid coordinates (the lanes
    /// of x and y): the cells and fractions four-wide ([`cells4`]), one cell per lane on
    /// [`Vec4`] nodes, then the columns (u′, v′, w′) of the four lanes.
    #[inline]
    pub(crate) fn bilinear4(&self, x: Vec4, y: Vec4) -> [Vec4; 3] {
        let ((i, fx), (j, fy)) = (cells4(x), cells4(y));
        let first = self.index4([i, j, [0; 4]]);
        let row = self.stride[0];
        let cell = |k: usize| {
            let o = first[k];
            let ((n00, n10), (n01, n11)) = (self.pair(o), self.pair(o.wrapping_add(row)));
            let a = lerp4(n00, n10, fx[k]);
            let b = lerp4(n01, n11, fx[k]);
            lerp4(a, b, fy[k])
        };
        columns([cell(0), cell(1), cell(2), cell(3)])
    }

    /// Trilinear interpolation at four finite grid coordinates, as [`FastGrid::bilinear4`].
    #[inline]
    pub(crate) fn trilinear4(&self, x: Vec4, y: Vec4, z: Vec4) -> [Vec4; 3] {
        let ((i, fx), (j, fy), (k, fz)) = (cells4(x), cells4(y), cells4(z));
        let first = self.index4([i, j, k]);
        let [row, plane] = self.stride;
        let cell = |l: usize| {
            let o = first[l];
            let o1 = o.wrapping_add(plane);
            let (r00, r10) = (self.pair(o), self.pair(o.wrapping_add(row)));
            let (r01, r11) = (self.pair(o1), self.pair(o1.wrapping_add(row)));
            let a0 = lerp4(r00.0, r00.1, fx[l]);
            let b0 = lerp4(r10.0, r10.1, fx[l]);
            let a1 = lerp4(r01.0, r01.1, fx[l]);
            let b1 = lerp4(r11.0, r11.1, fx[l]);
            lerp4(lerp4(a0, b0, fy[l]), lerp4(a1, b1, fy[l]), fz[l])
        };
        columns([cell(0), cell(1), cell(2), cell(3)])
    }
}

/// Four grid coordinates' cells ⌊x⌋ and fractions x − ⌊x⌋ in [0, 1], four-wide: x rounded to
/// the nearest whole number by adding and taking away 1.5·2²³ (whose last place is a unit),
/// one taken off where that went above x, and the cell index from the bits of ⌊x⌋ + 1.5·2²³
/// (its mantissa holds ⌊x⌋ around the constant's own bits). Exact for |x| < 2²² cells
/// (4 000 km at a 1 m spacing); farther out the cell is some integer (wrapped into the grid
/// by the caller) and the fraction stays in [0, 1], so the interpolation is still finite.
#[inline]
fn cells4(x: Vec4) -> ([i32; 4], [f32; 4]) {
    const MAGIC: f32 = 12_582_912.0;
    let magic = Vec4::splat(MAGIC);
    let nearest = (x + magic) - magic;
    let below = nearest - Vec4::select(nearest.cmpgt(x), Vec4::ONE, Vec4::ZERO);
    // In [0, 1] already for |x| < 2²²; max/min (SSE2: NaN gives the second operand) also
    // bound it farther out and make a weight of a NaN coordinate.
    let fraction = (x - below).max(Vec4::ZERO).min(Vec4::ONE);
    let cell = (below + magic)
        .to_array()
        .map(|v| v.to_bits().wrapping_sub(MAGIC.to_bits()) as i32);
    (cell, fraction.to_array())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    fn grid(n: [usize; 3]) -> (Vec<[f32; 3]>, GridShape) {
        let shape = GridShape::new(&n[..if n[2] > 1 { 3 } else { 2 }]).unwrap();
        let nodes = (0..shape.points())
            .map(|i| [i as f32, (i * i % 7) as f32, -(i as f32)])
            .collect();
        (nodes, shape)
    }

    #[test]
    fn interpolation_hits_nodes_and_wraps_seamlessly() {
        let (nodes, shape) = grid([5, 4, 1]);
        let g = PeriodicGrid::new(&nodes, shape).unwrap();
        assert_eq!(g.bilinear(2.0, 3.0), g.node(2, 3, 0));
        // One period away is the same point.
        assert_eq!(g.bilinear(2.0 + 5.0, 3.0 - 8.0), g.node(2, 3, 0));
        // Between the last node and the first: the average of the two (the seam).
        let mid = g.bilinear(4.5, 1.0);
        let (a, b) = (g.node(4, 1, 0), g.node(0, 1, 0));
        for c in 0..3 {
            assert_close!(mid[c], 0.5 * (a[c] + b[c]), abs = 1e-5);
        }
        // Continuity across the seam from both sides.
        let left = g.bilinear(5.0 - 1e-4, 2.3);
        let right = g.bilinear(1e-4, 2.3);
        for c in 0..3 {
            assert_close!(left[c], right[c], abs = 1e-2);
        }
    }

    #[test]
    fn trilinear_matches_nodes_and_period() {
        let (nodes, shape) = grid([3, 4, 5]);
        let g = PeriodicGrid::new(&nodes, shape).unwrap();
        assert_eq!(g.trilinear(1.0, 2.0, 4.0), g.node(1, 2, 4));
        assert_eq!(g.trilinear(-2.0, 6.0, -1.0), g.node(1, 2, 4));
        let mid = g.trilinear(2.5, 3.5, 4.5);
        let mut avg = [0.0f32; 3];
        for (i, j, k) in [
            (2, 3, 4),
            (0, 3, 4),
            (2, 0, 4),
            (0, 0, 4),
            (2, 3, 0),
            (0, 3, 0),
            (2, 0, 0),
            (0, 0, 0),
        ] {
            let n = g.node(i, j, k);
            for c in 0..3 {
                avg[c] += n[c] / 8.0;
            }
        }
        for c in 0..3 {
            assert_close!(mid[c], avg[c], abs = 1e-4);
        }
        assert!(PeriodicGrid::new(&nodes[1..], shape).is_none());
    }

    #[test]
    fn fast_grid_matches_the_f64_interpolation() {
        // Power-of-two axes (bit-mask wrap) and odd ones (remainder wrap), negative and
        // positive coordinates several periods out.
        for n in [[4, 8, 16], [3, 5, 7]] {
            let (nodes, shape) = grid(n);
            let g = PeriodicGrid::new(&nodes, shape).unwrap();
            let wrapped = WrappedNodes::new(g);
            let fast = wrapped.grid();
            for s in 0..500 {
                let x = (s as f32 * 0.737).sin() * 40.0;
                let y = (s as f32 * 1.311).cos() * 33.0;
                let z = s as f32 * 0.0917 - 20.0;
                let exact = g.trilinear(x as f64, y as f64, z as f64);
                let flat = g.bilinear(x as f64, y as f64);
                // The point in lane s % 4 among other points: lanes are independent.
                let mut xs = [3.7, -51.2, 0.5, 12.0];
                let mut ys = [-0.25, 9.9, 63.0, -7.5];
                (xs[s % 4], ys[s % 4]) = (x, y);
                let four = fast.bilinear4(Vec4::from_array(xs), Vec4::from_array(ys));
                let mut zs = [1.5, -3.0, 8.25, 0.0];
                zs[s % 4] = z;
                let xyz = [xs, ys, zs].map(Vec4::from_array);
                let t = fast.trilinear4(xyz[0], xyz[1], xyz[2]).map(|c| c[s % 4]);
                let b = four.map(|c| c[s % 4]);
                for c in 0..3 {
                    // Node values up to ~300: a few f32 ulps of the lerps.
                    assert_close!(t[c], exact[c], abs = 1e-3, "{n:?} {x} {y} {z}");
                    assert_close!(b[c], flat[c], abs = 1e-3, "{n:?} {x} {y}");
                }
            }
            let node = fast.trilinear4(Vec4::splat(1.0), Vec4::splat(2.0), Vec4::splat(4.0));
            assert_eq!(node.map(|c| c[3]), g.node(1, 2, 4));
        }
    }

    #[test]
    fn cells_are_floors_and_stay_finite_far_out() {
        let xs = [-2.5f32, -2.0, -0.25, 0.0, 0.75, 3.0, 4e6 + 0.5, -4e6 - 0.5];
        for x in xs {
            let (i, f) = cells4(Vec4::new(7.5, x, -1.25, 2.0));
            assert_eq!(i[1] as f32, x.floor(), "{x}");
            assert_eq!(f[1], x - x.floor());
            assert_eq!((i[0], i[2], i[3]), (7, -2, 2));
        }
        let (_, f) = cells4(Vec4::new(1e20, -1e20, f32::MAX, f32::INFINITY));
        assert!(f.iter().all(|f| (0.0..=1.0).contains(f)), "{f:?}");
    }
}
