//! The petal mesh: a unit-length, slightly cupped sheet drawn once per instance.
//!
//! Rest frame as in [`super::Instance`]: length along +x (from −0.5 to 0.5), width along +z,
//! the sheet's normal along +y. The sheet is cupped: its height rises towards the rim as a
//! paraboloid, so that it catches light like a real petal instead of a flat card. Plain data,
//! no GPU: the viewer uploads it as a vertex buffer, the exporter writes it into glTF, and a
//! game can do either.
//!
//! The cup's lowest point, its centre, is [`REST_CLEARANCE`] above the rest frame's origin,
//! and the rest of the sheet rises from there. A petal lies at rest with its origin on the
//! surface and its +y along the surface's normal (`docs/physics.md#ground-and-colliders`),
//! as a cupped petal lies on its convex side touching at its middle: so the whole sheet
//! stays above the ground, a hill or a table top in every renderer that draws this mesh at
//! the runtime's pose, with no lift of its own. (The mesh used to be centred on its mean height, and the
//! middle of a resting petal sank 0.0225 lengths into what it lay on: a 4 cm petal showed as
//! a hollow ring.) The sheet's centroid is about 0.03 lengths above the origin (0.4 mm for a
//! 1.3 cm petal), which does not show on a petal in the air.

use bytemuck::{Pod, Zeroable};

use crate::body::Shape;

/// The outline of a petal mesh in plan view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshOutline {
    /// A round disk (the aspect ratio is ignored: always as wide as long).
    Disk,
    /// A rectangle, its corners kept square.
    Rectangle,
    /// An ellipse with axes length × width.
    Ellipse,
}

impl MeshOutline {
    /// The outline of a body's plan-view shape.
    pub fn of(shape: &Shape) -> MeshOutline {
        match shape {
            Shape::Disk { .. } => MeshOutline::Disk,
            Shape::Rectangle { .. } => MeshOutline::Rectangle,
            Shape::Ellipse { .. } => MeshOutline::Ellipse,
        }
    }
}

/// One vertex of the petal mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct PetalVertex {
    /// Rest-frame position, in object lengths.
    pub position: [f32; 3],
    /// Unit normal of the upper (+y) side.
    pub normal: [f32; 3],
    /// Position across the sheet, both in −1..1 (used for veins and rim shading).
    pub uv: [f32; 2],
}

/// A triangle mesh: vertices and a 16-bit index list.
#[derive(Clone, Debug)]
pub struct PetalMesh {
    /// Vertices.
    pub vertices: Vec<PetalVertex>,
    /// Triangle list indices.
    pub indices: Vec<u16>,
}

/// Grid resolution along each side of the sheet: 4 × 4 quads (32 triangles) keep the cup
/// visibly curved; lavapipe is bound by vertex work, so finer grids cost frame time.
const GRID: u16 = 4;
/// Rise of a rectangle's corners above the centre, in object lengths (a disk's rim rises
/// half as much).
const CUP: f32 = 0.09;

/// Height of the sheet's lowest point (its centre) above the rest frame's origin, in object
/// lengths (module docs): 0.005, 65 µm for a 1.3 cm petal, 0.4 mm for a 7.3 cm leaf, so a
/// resting petal's middle does not share its depth with the surface under it.
pub const REST_CLEARANCE: f32 = 0.005;

impl PetalMesh {
    /// Builds the mesh for an outline with this width over length (`aspect`, 0 < aspect ≤ 1
    /// for the presets; a disk ignores it). An aspect that is not finite and positive is
    /// taken as 1 (a square sheet) rather than producing NaN vertices.
    pub fn build(shape: MeshOutline, aspect: f32) -> PetalMesh {
        let aspect = if shape == MeshOutline::Disk || !(aspect.is_finite() && aspect > 0.0) {
            1.0
        } else {
            aspect
        };
        let n = GRID;
        let mut vertices = Vec::with_capacity(usize::from((n + 1) * (n + 1)));
        for j in 0..=n {
            for i in 0..=n {
                let s = 2.0 * f32::from(i) / f32::from(n) - 1.0;
                let t = 2.0 * f32::from(j) / f32::from(n) - 1.0;
                // Square to outline: rectangles keep the square, disks and ellipses map it
                // onto the unit disk (an area-spreading map without a pole).
                let (a, b) = match shape {
                    MeshOutline::Rectangle => (s, t),
                    MeshOutline::Disk | MeshOutline::Ellipse => (
                        s * (1.0 - 0.5 * t * t).sqrt(),
                        t * (1.0 - 0.5 * s * s).sqrt(),
                    ),
                };
                let x = 0.5 * a;
                let z = 0.5 * aspect * b;
                // Cup: height = CUP · (a² + b²)/2, so the rim of a disk rises by CUP/2 and the corners
                // of a rectangle by CUP.
                let y = 0.5 * CUP * (a * a + b * b);
                // Normal of y = f(x, z): (−∂f/∂x, 1, −∂f/∂z).
                let dfdx = CUP * a * 2.0; // ∂f/∂a = CUP·a, ∂a/∂x = 2
                let dfdz = CUP * b * 2.0 / aspect;
                let len = (dfdx * dfdx + 1.0 + dfdz * dfdz).sqrt();
                vertices.push(PetalVertex {
                    position: [x, y + REST_CLEARANCE, z],
                    normal: [-dfdx / len, 1.0 / len, -dfdz / len],
                    uv: [s, t],
                });
            }
        }
        let mut indices = Vec::with_capacity(usize::from(n * n * 6));
        for j in 0..n {
            for i in 0..n {
                let v = j * (n + 1) + i;
                indices.extend_from_slice(&[v, v + n + 1, v + 1, v + 1, v + n + 1, v + n + 2]);
            }
        }
        PetalMesh { vertices, indices }
    }

    /// The mesh of a body: its outline and its width over length.
    ///
    /// ```
    /// use freefall_core::body::{Body, Shape};
    /// use freefall_core::runtime::PetalMesh;
    /// let leaf = Body::new(Shape::Ellipse { length: 0.073, width: 0.042 }, 0.0003, 700.0)?;
    /// let mesh = PetalMesh::for_shape(&leaf.shape());
    /// assert_eq!(mesh.indices.len(), 96); // 4 × 4 quads, two triangles each
    /// # Ok::<(), freefall_core::body::BodyError>(())
    /// ```
    pub fn for_shape(shape: &Shape) -> PetalMesh {
        PetalMesh::build(
            MeshOutline::of(shape),
            (shape.width() / shape.length()) as f32,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::test_support::assert_close;

    #[test]
    fn mesh_is_one_length_long_cupped_and_has_unit_normals() {
        for shape in [
            MeshOutline::Disk,
            MeshOutline::Rectangle,
            MeshOutline::Ellipse,
        ] {
            let m = PetalMesh::build(shape, 0.6);
            let xs = m.vertices.iter().map(|v| v.position[0]);
            let (lo, hi) = xs.fold((f32::MAX, f32::MIN), |(l, h), x| (l.min(x), h.max(x)));
            assert_close!(hi - lo, 1.0, abs = 1e-5, "{shape:?} length {}", hi - lo);
            let ys = m.vertices.iter().map(|v| v.position[1]);
            let (ylo, yhi) = ys.fold((f32::MAX, f32::MIN), |(l, h), y| (l.min(y), h.max(y)));
            assert!(yhi - ylo > 0.03, "{shape:?} is flat");
            // The lowest point is the centre, just above the origin: a petal lying on a
            // surface at its pose has its whole sheet above it.
            assert_close!(ylo, REST_CLEARANCE, abs = 1e-7, "{shape:?} lowest point");
            for v in &m.vertices {
                let n = glam::Vec3::from_array(v.normal);
                assert_close!(n.length(), 1.0, abs = 1e-5);
                assert!(n.y > 0.0);
            }
            assert!(m.indices.iter().all(|&i| usize::from(i) < m.vertices.len()));
        }
    }

    #[test]
    fn width_runs_along_z_at_the_aspect() {
        let m = PetalMesh::build(MeshOutline::Rectangle, 0.25);
        let zs = m.vertices.iter().map(|v| v.position[2]);
        let (lo, hi) = zs.fold((f32::MAX, f32::MIN), |(l, h), z| (l.min(z), h.max(z)));
        assert!((hi - lo - 0.25).abs() < 1e-6, "width {}", hi - lo);
        // A bad aspect gives a square sheet, never NaN.
        let m = PetalMesh::build(MeshOutline::Ellipse, f32::NAN);
        assert!(m
            .vertices
            .iter()
            .all(|v| v.position.iter().all(|c| c.is_finite())));
    }

    #[test]
    fn triangles_face_up() {
        let m = PetalMesh::build(MeshOutline::Rectangle, 1.0);
        for tri in m.indices.chunks(3) {
            let p = |k: usize| glam::Vec3::from_array(m.vertices[usize::from(tri[k])].position);
            let n = (p(1) - p(0)).cross(p(2) - p(0));
            assert!(n.y > 0.0, "triangle {tri:?} winds downwards");
        }
    }
}
