//! The ground petals land on and the colliders they rest on, in Bevy's types.

use freefall::core::InvalidParameter;
use std::sync::Arc;

use bevy::asset::RenderAssetUsages;
use bevy::ecs::component::Component;
use bevy::ecs::reflect::ReflectComponent;
use bevy::math::{UVec2, Vec2, Vec3};
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};
use bevy::reflect::Reflect;
use bevy::transform::components::GlobalTransform;
use freefall::core::glam as ff;
use freefall::core::world::{Collider, FlatGround, Ground, Heightfield, SlopedGround};

use crate::convert::{from_ff, to_ff, ToFreefall};
use crate::error::StormError;

/// The ground of a [`crate::PetalStorm`] ([`crate::StormBuilder::ground`]): where falling
/// petals land, rest and fade. World frame, y up, metres. Every emitter's area must lie
/// above it.
#[derive(Clone, Debug, PartialEq)]
pub enum PetalGround {
    /// The level plane y = `height` (the default is y = 0).
    Flat {
        /// Height of the plane, m (finite).
        height: f32,
    },
    /// A tilted plane through `point` with upward normal `normal` (a hillside, a roof).
    Sloped {
        /// A point of the plane, m (finite).
        point: Vec3,
        /// Its normal (finite, non-zero, pointing up: y ≥ 0.01 once normalised).
        normal: Vec3,
    },
    /// Terrain: a grid of `nx` × `nz` heights `spacing` metres apart, its first sample at
    /// the horizontal position `origin` (x in `.x`, z in `.y`), interpolated bilinearly.
    /// Outside the grid the edge heights continue.
    Heightfield {
        /// World x and z of sample (0, 0), m.
        origin: Vec2,
        /// Distance between neighbouring samples, m (finite, > 0).
        spacing: f32,
        /// Samples along x (≥ 2).
        nx: usize,
        /// Samples along z (≥ 2).
        nz: usize,
        /// `nx · nz` finite heights, m, row by row: x fastest, then z.
        heights: Vec<f32>,
    },
}

impl Default for PetalGround {
    /// The plane y = 0.
    fn default() -> Self {
        PetalGround::Flat { height: 0.0 }
    }
}

impl PetalGround {
    /// The height of the ground at the horizontal position `xz` (x in `.x`, z in `.y`), m:
    /// the surface petals land on, from freefall's own `Ground` (a heightfield bilinear in
    /// each cell, its edge heights continued outside).
    ///
    /// Checks and builds the ground on each call (for a heightfield, a copy of its heights):
    /// for many queries a frame ask the storm, [`crate::PetalStorm::height_at`].
    ///
    /// ```
    /// use bevy::prelude::*;
    /// use freefall_bevy::PetalGround;
    ///
    /// // A 2 × 2 grid 1 m apart: a ramp rising 1 m along x.
    /// let ramp = PetalGround::Heightfield {
    ///     origin: Vec2::ZERO, spacing: 1.0, nx: 2, nz: 2, heights: vec![0.0, 1.0, 0.0, 1.0],
    /// };
    /// assert_eq!(ramp.height_at(Vec2::new(0.25, 0.5))?, 0.25);
    /// let up = ramp.normal_at(Vec2::new(0.25, 0.5))?;
    /// assert!((up - Vec3::new(-1.0, 1.0, 0.0).normalize()).length() < 1e-6);
    /// # Ok::<(), freefall_bevy::StormError>(())
    /// ```
    ///
    /// # Errors
    /// [`StormError::World`] for an invalid ground (as [`crate::StormBuilder::build`]).
    pub fn height_at(&self, xz: Vec2) -> Result<f32, StormError> {
        Ok(self.build()?.height(xz.to_freefall()))
    }

    /// The ground's upward unit normal at the horizontal position `xz`: that of the surface
    /// petals lie along (for a heightfield, of the bilinear cell holding `xz`; it jumps
    /// across cell edges). Checks and builds the ground on each call, as
    /// [`PetalGround::height_at`].
    ///
    /// # Errors
    /// [`StormError::World`] for an invalid ground.
    pub fn normal_at(&self, xz: Vec2) -> Result<Vec3, StormError> {
        Ok(from_ff(self.build()?.normal(xz.to_freefall())))
    }

    /// A mesh of a heightfield ground over its whole grid, to draw the terrain the petals
    /// land on: each grid cell cut into `subdivisions` × `subdivisions` squares of two
    /// triangles, positions on the ground's own surface ([`PetalGround::height_at`], the
    /// sample heights exactly at the samples), smooth upward unit normals (freefall's
    /// `Heightfield` normal, averaged over the cells that meet at a cell edge), UVs from
    /// (0, 0) at the grid's origin to (1, 1) at its far corner (u along x, v along z),
    /// `u32` indices, triangles facing up. Give it any material:
    /// `commands.spawn((Mesh3d(meshes.add(mesh)), MeshMaterial3d(grass)))`.
    ///
    /// The triangles are flat where the bilinear cells are not: a cell whose corner heights
    /// are twisted by t = h₀₀ − h₁₀ − h₀₁ + h₁₁ departs from its triangles by up to
    /// |t| / (4 · subdivisions²), so a resting petal may look that far above or below the
    /// drawn ground there (nothing on planar cells).
    ///
    /// ```
    /// use bevy::prelude::*;
    /// use freefall_bevy::PetalGround;
    ///
    /// let hills = PetalGround::Heightfield {
    ///     origin: Vec2::new(-1.0, -1.0), spacing: 1.0, nx: 3, nz: 3,
    ///     heights: vec![0.0, 0.2, 0.0, 0.2, 0.6, 0.2, 0.0, 0.2, 0.0],
    /// };
    /// let mesh = hills.mesh(2)?; // 2 × 2 cells, each cut in 2 × 2: 5 × 5 vertices
    /// assert_eq!(mesh.count_vertices(), 25);
    /// assert_eq!(mesh.indices().map(|i| i.len()), Some(4 * 4 * 6));
    /// # Ok::<(), freefall_bevy::StormError>(())
    /// ```
    ///
    /// # Errors
    /// [`StormError::World`] for an invalid heightfield; [`StormError::InvalidParameter`]
    /// for `subdivisions` = 0, a grid of more than 2³² vertices, or a plane (it has no
    /// extent: [`PetalGround::mesh_over`] draws any ground over a rectangle).
    pub fn mesh(&self, subdivisions: u32) -> Result<Mesh, StormError> {
        let PetalGround::Heightfield {
            origin,
            spacing,
            nx,
            nz,
            ..
        } = self
        else {
            return Err(StormError::from(InvalidParameter::new(
                "ground",
                "not a heightfield",
                "a PetalGround::Heightfield (PetalGround::mesh_over draws a plane)",
            )));
        };
        if subdivisions == 0 {
            return Err(StormError::from(InvalidParameter::new(
                "subdivisions",
                subdivisions,
                "at least 1 square per grid cell",
            )));
        }
        let cells = |n: usize| {
            u32::try_from(n - 1)
                .ok()
                .and_then(|c| c.checked_mul(subdivisions))
        };
        let ground = self.build()?;
        let (Some(cx), Some(cz)) = (cells(*nx), cells(*nz)) else {
            return Err(too_many_vertices(
                (*nx as f64 - 1.0) * f64::from(subdivisions),
            ));
        };
        let far = *origin + Vec2::new((*nx - 1) as f32, (*nz - 1) as f32) * *spacing;
        let grid = Grid {
            origin: *origin,
            spacing: *spacing,
            subdivisions,
            far,
        };
        grid_mesh(
            ground.as_ref(),
            *origin,
            far,
            UVec2::new(cx, cz),
            Some(&grid),
            self,
        )
    }

    /// A mesh of any ground over the horizontal rectangle from `min` to `max` (x in `.x`,
    /// z in `.y`), `cells.x` × `cells.y` squares of two triangles: positions on the
    /// ground's surface ([`PetalGround::height_at`]), its upward unit normals
    /// ([`PetalGround::normal_at`]), UVs from (0, 0) at `min` to (1, 1) at `max`, `u32`
    /// indices, triangles facing up. For a heightfield, [`PetalGround::mesh`] puts the
    /// vertices on its samples.
    ///
    /// # Errors
    /// [`StormError::World`] for an invalid ground; [`StormError::InvalidParameter`] for a
    /// rectangle that is not finite with `min` < `max`, a zero cell count or more than 2³²
    /// vertices.
    pub fn mesh_over(&self, min: Vec2, max: Vec2, cells: UVec2) -> Result<Mesh, StormError> {
        let ground = self.build()?;
        if !(min.is_finite() && max.is_finite() && min.cmplt(max).all()) {
            return Err(StormError::from(InvalidParameter::new(
                "max",
                (max - min).min_element(),
                "a finite rectangle with min < max on both axes",
            )));
        }
        if cells.min_element() == 0 {
            return Err(StormError::from(InvalidParameter::new(
                "cells",
                cells.min_element(),
                "at least one cell along x and along z",
            )));
        }
        grid_mesh(ground.as_ref(), min, max, cells, None, self)
    }

    /// The runtime's ground.
    pub(crate) fn build(&self) -> Result<Arc<dyn Ground>, StormError> {
        Ok(match self {
            PetalGround::Flat { height } => Arc::new(FlatGround::new(*height)?),
            PetalGround::Sloped { point, normal } => {
                Arc::new(SlopedGround::new(to_ff(*point), to_ff(*normal))?)
            }
            PetalGround::Heightfield {
                origin,
                spacing,
                nx,
                nz,
                heights,
            } => Arc::new(Heightfield::new(
                ff::Vec2::from_array(origin.to_array()),
                *spacing,
                *nx,
                *nz,
                heights,
            )?),
        })
    }
}

/// A heightfield's grid, for [`grid_mesh`]: its samples and the cells meeting at them.
struct Grid {
    origin: Vec2,
    spacing: f32,
    subdivisions: u32,
    /// The (x, z) of the last sample.
    far: Vec2,
}

impl Grid {
    /// The sample height at mesh vertex (i, j), if it lies on a sample.
    fn sample(&self, ground: &PetalGround, i: u32, j: u32) -> Option<f32> {
        let PetalGround::Heightfield { nx, heights, .. } = ground else {
            return None;
        };
        let s = self.subdivisions;
        (i.is_multiple_of(s) && j.is_multiple_of(s))
            .then(|| heights[(i / s) as usize + nx * (j / s) as usize])
    }

    /// The normal at `xz`: freefall's, averaged over the cells around it (one inside a
    /// cell, two on a cell edge, four at an inner sample), so the shading is smooth across
    /// the creases of the bilinear surface.
    fn normal(&self, ground: &dyn Ground, xz: Vec2) -> ff::Vec3 {
        let d = 1e-3 * self.spacing / self.subdivisions as f32;
        let mut sum = ff::Vec3::ZERO;
        for offset in [
            Vec2::new(-d, -d),
            Vec2::new(d, -d),
            Vec2::new(-d, d),
            Vec2::new(d, d),
        ] {
            let p = xz + offset;
            if p.cmpgt(self.origin).all() && p.cmplt(self.far).all() {
                sum += ground.normal(p.to_freefall());
            }
        }
        sum.try_normalize()
            .unwrap_or_else(|| ground.normal(xz.to_freefall()))
    }
}

fn too_many_vertices(value: f64) -> StormError {
    StormError::from(InvalidParameter::new(
        "cells",
        value,
        "at most 2^32 mesh vertices",
    ))
}

/// The mesh of `ground` over `min`..`max` in `cells` squares (see [`PetalGround::mesh`]).
fn grid_mesh(
    ground: &dyn Ground,
    min: Vec2,
    max: Vec2,
    cells: UVec2,
    grid: Option<&Grid>,
    spec: &PetalGround,
) -> Result<Mesh, StormError> {
    let (vx, vz) = (cells.x as usize + 1, cells.y as usize + 1);
    let count = vx
        .checked_mul(vz)
        .filter(|&n| u32::try_from(n).is_ok())
        .ok_or_else(|| too_many_vertices(vx as f64 * vz as f64))?;
    let (mut positions, mut normals, mut uvs) = (
        Vec::with_capacity(count),
        Vec::with_capacity(count),
        Vec::with_capacity(count),
    );
    let step = (max - min) / cells.as_vec2();
    for j in 0..=cells.y {
        for i in 0..=cells.x {
            let uv = Vec2::new(i as f32 / cells.x as f32, j as f32 / cells.y as f32);
            // The last column and row end on `max` exactly.
            let pick = |k: u32, n: u32, lo: f32, hi: f32, d: f32| {
                if k == n {
                    hi
                } else {
                    lo + k as f32 * d
                }
            };
            let xz = Vec2::new(
                pick(i, cells.x, min.x, max.x, step.x),
                pick(j, cells.y, min.y, max.y, step.y),
            );
            let height = grid
                .and_then(|g| g.sample(spec, i, j))
                .unwrap_or_else(|| ground.height(xz.to_freefall()));
            let normal = match grid {
                Some(g) => g.normal(ground, xz),
                None => ground.normal(xz.to_freefall()),
            };
            positions.push([xz.x, height, xz.y]);
            normals.push(normal.to_array());
            uvs.push(uv.to_array());
        }
    }
    let mut indices = Vec::with_capacity(cells.x as usize * cells.y as usize * 6);
    let vx = cells.x + 1;
    for j in 0..cells.y {
        for i in 0..cells.x {
            let k = i + vx * j;
            // Counter-clockwise seen from above: (i, j), (i, j+1), (i+1, j) and
            // (i+1, j), (i, j+1), (i+1, j+1).
            indices.extend_from_slice(&[k, k + vx, k + 1, k + 1, k + vx, k + vx + 1]);
        }
    }
    Ok(Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_attribute(Mesh::ATTRIBUTE_UV_0, uvs)
    .with_inserted_indices(Indices::U32(indices)))
}

/// A solid shape that petals rest on or slide off but never enter, posed by its entity's
/// `GlobalTransform` every frame: spawn it on a table, a roof or a character and petals
/// settle on it and are pushed aside when it moves.
///
/// The shape is centred on the entity's translation and turned by its rotation; its scale
/// multiplies the sizes (a box's half extents per axis; a sphere's radius by the largest
/// scale factor; a capsule's half length by the y scale and its radius by the larger of
/// the x and z scales). A removed component or despawned entity removes the collider.
#[derive(Component, Clone, Copy, Debug, PartialEq, Reflect)]
#[reflect(Component)]
pub enum PetalCollider {
    /// A ball.
    Sphere {
        /// Radius, m (finite, > 0).
        radius: f32,
    },
    /// A pill along the entity's local y axis: all points within `radius` of the segment
    /// from −`half_length` to +`half_length` on that axis.
    Capsule {
        /// Half the length of the axis segment, m (finite, ≥ 0).
        half_length: f32,
        /// Radius, m (finite, > 0).
        radius: f32,
    },
    /// A box of these half extents along the entity's local axes.
    Cuboid {
        /// Half the box's size along local x, y and z, m (each finite, > 0).
        half_extents: Vec3,
    },
}

impl PetalCollider {
    /// The runtime's collider for an entity posed by `at`.
    pub(crate) fn posed(&self, at: &GlobalTransform) -> Collider {
        let (scale, rotation, translation) = at.to_scale_rotation_translation();
        let scale = scale.abs();
        let center = to_ff(translation);
        match *self {
            PetalCollider::Sphere { radius } => Collider::Sphere {
                center,
                radius: radius * scale.max_element(),
            },
            PetalCollider::Capsule {
                half_length,
                radius,
            } => {
                let axis = rotation * Vec3::Y * (half_length * scale.y);
                Collider::Capsule {
                    a: to_ff(translation - axis),
                    b: to_ff(translation + axis),
                    radius: radius * scale.x.max(scale.z),
                }
            }
            PetalCollider::Cuboid { half_extents } => Collider::Cuboid {
                center,
                half_extents: to_ff(half_extents * scale),
                rotation: ff::Quat::from_array(rotation.normalize().to_array()),
            },
        }
    }
}
