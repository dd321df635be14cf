//! The demo's world: the hilly ground and the table or sphere of [`WorldSettings`], as the
//! core's [`Heightfield`] and [`Collider`]s the storm runs on, and as the lit triangle
//! meshes the scene draws of them (`shaders/world.wgsl`).
//!
//! The meshes are built once per storm, on the thread that builds it, from the same core
//! objects the petals collide with, so what is drawn is what the petals meet.

use crate::settings::{ColliderKind, GroundKind, WorldSettings};
use bytemuck::{Pod, Zeroable};
use freefall_core::glam::{Quat, Vec2, Vec3};
use freefall_core::world::{Collider, Ground, Heightfield};

/// Samples per side of the hills' grid.
pub const HILLS_SAMPLES: usize = 97;
/// Distance between the hills' samples, m (the grid spans 72 m, centred on the scene).
pub const HILLS_SPACING: f32 = 0.75;
/// Height of the hills around the scene, m (the floor under the storm rolls by 0.3 m).
pub const HILLS_HEIGHT: f32 = 2.5;

/// Height of the table top above the ground, m.
pub const TABLE_HEIGHT: f32 = 0.75;
/// Half the table top's size: 2 m × 1.2 m, 6 cm thick.
pub const TABLE_HALF_EXTENTS: Vec3 = Vec3::new(1.0, 0.03, 0.6);
/// The table's turn about the vertical, radians.
pub const TABLE_YAW: f32 = 0.35;
/// Where the table and the sphere stand (x, z), m: under the storm, a little off centre.
pub const PROP_XZ: Vec2 = Vec2::new(0.3, 0.4);
/// Radius of the sphere, m.
pub const SPHERE_RADIUS: f32 = 0.6;

/// Colour of the table, linear RGB (a wood brown).
const TABLE_COLOR: [f32; 3] = [0.36, 0.20, 0.09];
/// Colour of the sphere, linear RGB (a stone grey).
const SPHERE_COLOR: [f32; 3] = [0.45, 0.45, 0.50];

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Height of the hills at (x, z), m: a rolling floor of 0.3 m under the storm and, beyond
/// 7 m from the centre, hills up to [`HILLS_HEIGHT`] from three sines, all tapered to 0 at
/// the grid's edge so the level ground beyond continues it. Never negative.
pub fn hills_height(x: f32, z: f32) -> f32 {
    let edge = 1.0 - smoothstep(28.0, 35.0, x.abs().max(z.abs()));
    let floor = 0.15 * (1.0 + (0.8 * x + 0.3).sin() * (0.6 * z).sin());
    let ring = smoothstep(7.0, 16.0, (x * x + z * z).sqrt());
    let rolls = 0.55 + 0.25 * (0.31 * x + 0.9).sin() + 0.2 * (0.23 * z - 0.4).sin();
    edge * (floor + HILLS_HEIGHT * ring * rolls)
}

/// The hills as the core's heightfield: [`HILLS_SAMPLES`]² samples of [`hills_height`],
/// [`HILLS_SPACING`] apart, centred on the scene.
pub fn hills() -> Heightfield {
    let n = HILLS_SAMPLES;
    let half = 0.5 * (n - 1) as f32 * HILLS_SPACING;
    let origin = Vec2::splat(-half);
    let heights: Vec<f32> = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            hills_height(
                origin.x + i as f32 * HILLS_SPACING,
                origin.y + j as f32 * HILLS_SPACING,
            )
        })
        .collect();
    Heightfield::new(origin, HILLS_SPACING, n, n, &heights).expect("a fixed grid of finite heights")
}

/// The colliders of `kind` standing on `ground`: a table (its top and four legs, boxes
/// turned by [`TABLE_YAW`]) or a sphere, both at [`PROP_XZ`].
pub fn scene_colliders(kind: ColliderKind, ground: &dyn Ground) -> Vec<Collider> {
    let base = Vec3::new(PROP_XZ.x, ground.height(PROP_XZ), PROP_XZ.y);
    match kind {
        ColliderKind::None => Vec::new(),
        ColliderKind::Sphere => vec![Collider::Sphere {
            center: base + Vec3::Y * SPHERE_RADIUS,
            radius: SPHERE_RADIUS,
        }],
        ColliderKind::Table => {
            let rotation = Quat::from_rotation_y(TABLE_YAW);
            let top = base + Vec3::Y * (TABLE_HEIGHT - TABLE_HALF_EXTENTS.y);
            let mut out = vec![Collider::Cuboid {
                center: top,
                half_extents: TABLE_HALF_EXTENTS,
                rotation,
            }];
            // Legs reach 10 cm into the ground so a rolling floor leaves no gap.
            let leg_top = TABLE_HEIGHT - 2.0 * TABLE_HALF_EXTENTS.y;
            let leg_half = Vec3::new(0.03, 0.5 * (leg_top + 0.1), 0.03);
            for (sx, sz) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                let corner = Vec3::new(
                    sx * (TABLE_HALF_EXTENTS.x - 0.08),
                    0.0,
                    sz * (TABLE_HALF_EXTENTS.z - 0.08),
                );
                out.push(Collider::Cuboid {
                    center: base + rotation * corner + Vec3::Y * (leg_top - leg_half.y),
                    half_extents: leg_half,
                    rotation,
                });
            }
            out
        }
    }
}

/// The ground of `settings` as the core sees it; `None` for the level ground y = 0 (the
/// field's default).
pub fn scene_ground(settings: &WorldSettings) -> Option<Heightfield> {
    match settings.ground {
        GroundKind::Flat => None,
        GroundKind::Hills => Some(hills()),
    }
}

/// One vertex of a world mesh, laid out as `shaders/world.wgsl` reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct WorldVertex {
    /// World position, m.
    pub position: [f32; 3],
    /// Outward unit normal.
    pub normal: [f32; 3],
    /// Linear RGB; alpha 1 asks for the ground's meadow colour and pattern instead.
    pub color: [f32; 4],
}

/// An indexed triangle list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldMesh {
    /// Vertices.
    pub vertices: Vec<WorldVertex>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl WorldMesh {
    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    fn vertex(&mut self, position: Vec3, normal: Vec3, color: [f32; 4]) -> u32 {
        self.vertices.push(WorldVertex {
            position: position.to_array(),
            normal: normal.to_array(),
            color,
        });
        (self.vertices.len() - 1) as u32
    }

    /// Adds the heightfield as a grid of quads (two triangles each), one vertex per sample
    /// with the normal of the sampled surface, in the ground's colour.
    pub fn add_heightfield(&mut self, ground: &Heightfield) {
        let (nx, nz) = ground.size();
        let (origin, d) = (ground.origin(), ground.spacing());
        let first = self.vertices.len() as u32;
        // Vertex normals from central differences of the samples (the bilinear normal jumps
        // across cell edges; a shaded mesh wants one normal per vertex).
        let h = ground.heights();
        for k in 0..nx * nz {
            let (i, j) = (k % nx, k / nx);
            let p = origin + Vec2::new(i as f32, j as f32) * d;
            let at = |i: usize, j: usize| h[i + nx * j];
            let dx = (at((i + 1).min(nx - 1), j) - at(i.saturating_sub(1), j))
                / (((i + 1).min(nx - 1) - i.saturating_sub(1)) as f32 * d);
            let dz = (at(i, (j + 1).min(nz - 1)) - at(i, j.saturating_sub(1)))
                / (((j + 1).min(nz - 1) - j.saturating_sub(1)) as f32 * d);
            let n = Vec3::new(-dx, 1.0, -dz).normalize();
            self.vertex(Vec3::new(p.x, h[k], p.y), n, [0.0, 0.0, 0.0, 1.0]);
        }
        for j in 0..nz - 1 {
            for i in 0..nx - 1 {
                let a = first + (i + nx * j) as u32;
                let b = a + 1;
                let c = a + nx as u32;
                let e = c + 1;
                self.indices.extend_from_slice(&[a, c, b, b, c, e]);
            }
        }
    }

    /// Adds a collider: a box as six flat faces, a sphere as a UV sphere, a capsule as the
    /// spheres of its two ends only (the demo has no capsule).
    pub fn add_collider(&mut self, collider: &Collider, color: [f32; 3]) {
        let color = [color[0], color[1], color[2], 0.0];
        match *collider {
            Collider::Cuboid {
                center,
                half_extents,
                rotation,
            } => {
                for axis in 0..3 {
                    for sign in [-1.0f32, 1.0] {
                        let mut n = Vec3::ZERO;
                        n[axis] = sign;
                        // (u, v, n) right-handed, so the quads wind counter-clockwise seen
                        // from outside.
                        let u = Vec3::ZERO.with_axis((axis + 1) % 3);
                        let v = Vec3::ZERO.with_axis((axis + 2) % 3) * sign;
                        let first = self.vertices.len() as u32;
                        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                            let local = (n + u * su + v * sv) * half_extents;
                            self.vertex(center + rotation * local, rotation * n, color);
                        }
                        self.indices.extend_from_slice(&[
                            first,
                            first + 1,
                            first + 2,
                            first,
                            first + 2,
                            first + 3,
                        ]);
                    }
                }
            }
            Collider::Sphere { center, radius } => self.add_sphere(center, radius, color),
            Collider::Capsule { a, b, radius } => {
                self.add_sphere(a, radius, color);
                self.add_sphere(b, radius, color);
            }
        }
    }

    fn add_sphere(&mut self, center: Vec3, radius: f32, color: [f32; 4]) {
        const RINGS: u32 = 16;
        const SEGMENTS: u32 = 32;
        let first = self.vertices.len() as u32;
        for r in 0..=RINGS {
            let theta = std::f32::consts::PI * r as f32 / RINGS as f32;
            for s in 0..=SEGMENTS {
                let phi = std::f32::consts::TAU * s as f32 / SEGMENTS as f32;
                let n = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                self.vertex(center + n * radius, n, color);
            }
        }
        let row = SEGMENTS + 1;
        for r in 0..RINGS {
            for s in 0..SEGMENTS {
                let a = first + r * row + s;
                let c = a + row;
                self.indices
                    .extend_from_slice(&[a, a + 1, c, a + 1, c + 1, c]);
            }
        }
    }
}

/// A unit vector along axis `i` (0 x, 1 y, 2 z).
trait WithAxis {
    fn with_axis(self, i: usize) -> Vec3;
}

impl WithAxis for Vec3 {
    fn with_axis(mut self, i: usize) -> Vec3 {
        self[i] = 1.0;
        self
    }
}

/// The mesh of everything `settings` puts in the scene besides the level ground: the hills
/// and the colliders (empty for the default scene, which draws nothing extra).
pub fn scene_mesh(
    ground: Option<&Heightfield>,
    colliders: &[Collider],
    kind: ColliderKind,
) -> WorldMesh {
    let mut mesh = WorldMesh::default();
    if let Some(g) = ground {
        mesh.add_heightfield(g);
    }
    let color = match kind {
        ColliderKind::Sphere => SPHERE_COLOR,
        _ => TABLE_COLOR,
    };
    for c in colliders {
        mesh.add_collider(c, color);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::test_support::assert_close;
    use freefall_core::world::FlatGround;

    #[test]
    fn the_hills_are_a_few_metres_high_low_under_the_storm_and_level_at_the_edge() {
        let g = hills();
        let h = g.heights();
        let max = h.iter().copied().fold(0.0f32, f32::max);
        assert!(h.iter().all(|&v| v >= 0.0));
        assert!((1.5..=3.0).contains(&max), "highest hill {max} m");
        // Under the storm (within 5 m) the floor rolls by at most 0.3 m.
        for p in [Vec2::ZERO, Vec2::new(4.0, 0.0), Vec2::new(0.0, -4.0)] {
            assert!(g.height(p) <= 0.31, "{p}: {} m", g.height(p));
        }
        // The edge is level with the flat ground beyond.
        assert_close!(hills_height(36.0, 3.0), 0.0, abs = 1e-6);
    }

    #[test]
    fn the_table_top_stands_at_table_height_on_the_ground() {
        let g = hills();
        let colliders = scene_colliders(ColliderKind::Table, &g);
        assert_eq!(colliders.len(), 5);
        let top = Vec3::new(PROP_XZ.x, g.height(PROP_XZ) + TABLE_HEIGHT, PROP_XZ.y);
        assert_close!(colliders[0].signed_distance(top), 0.0, abs = 1e-5);
        for c in &colliders {
            c.validate().unwrap();
        }
        let flat = FlatGround::default();
        let Collider::Sphere { center, radius } = scene_colliders(ColliderKind::Sphere, &flat)[0]
        else {
            panic!("a sphere")
        };
        assert_close!(center.y - radius, 0.0, abs = 1e-6);
        assert!(scene_colliders(ColliderKind::None, &flat).is_empty());
    }

    #[test]
    fn meshes_lie_on_the_shapes_they_draw() {
        let g = hills();
        let colliders = scene_colliders(ColliderKind::Table, &g);
        let mut mesh = WorldMesh::default();
        mesh.add_heightfield(&g);
        let ground_vertices = mesh.vertices.len();
        assert_eq!(ground_vertices, HILLS_SAMPLES * HILLS_SAMPLES);
        for c in &colliders {
            mesh.add_collider(c, TABLE_COLOR);
        }
        assert_eq!(mesh.vertices.len() - ground_vertices, 5 * 24);
        assert!(mesh
            .indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertices.len()));
        assert_eq!(mesh.indices.len() % 3, 0);
        for v in &mesh.vertices[ground_vertices..] {
            let p = Vec3::from_array(v.position);
            let d = colliders
                .iter()
                .map(|c| c.signed_distance(p).abs())
                .fold(f32::MAX, f32::min);
            assert!(d < 1e-5, "{p} is {d} m off every box");
            assert_close!(Vec3::from_array(v.normal).length(), 1.0, abs = 1e-5);
        }
        // Box faces wind counter-clockwise seen from outside: the triangle's normal points
        // along the vertex normal.
        let v = |i: u32| Vec3::from_array(mesh.vertices[i as usize].position);
        let tri = &mesh.indices[mesh.indices.len() - 6..mesh.indices.len() - 3];
        let n = (v(tri[1]) - v(tri[0])).cross(v(tri[2]) - v(tri[0]));
        assert!(n.dot(Vec3::from_array(mesh.vertices[tri[0] as usize].normal)) > 0.0);
        let mut sphere = WorldMesh::default();
        sphere.add_collider(
            &Collider::Sphere {
                center: Vec3::ONE,
                radius: 0.5,
            },
            SPHERE_COLOR,
        );
        for v in &sphere.vertices {
            assert_close!(
                Vec3::from_array(v.position).distance(Vec3::ONE),
                0.5,
                abs = 1e-5
            );
        }
        assert!(scene_mesh(None, &[], ColliderKind::None).is_empty());
    }
}
