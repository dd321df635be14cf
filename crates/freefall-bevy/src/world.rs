//! The ground petals land on and the colliders they rest on, in Bevy's types.

use std::sync::Arc;

use bevy::ecs::component::Component;
use bevy::math::{Vec2, Vec3};
use bevy::transform::components::GlobalTransform;
use freefall::core::glam as ff;
use freefall::core::world::{Collider, FlatGround, Ground, Heightfield, SlopedGround};

use crate::convert::to_ff;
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

/// A solid shape that petals rest on or slide off but never enter, posed by its entity's
/// `GlobalTransform` every frame: spawn it on a table, a roof or a character and petals
/// settle on it and are pushed aside when it moves.
///
/// The shape is centred on the entity's translation and turned by its rotation; its scale
/// multiplies the sizes (a box's half extents per axis; a sphere's radius by the largest
/// scale factor; a capsule's half length by the y scale and its radius by the larger of
/// the x and z scales). A removed component or despawned entity removes the collider.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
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
