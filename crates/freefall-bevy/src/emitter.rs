//! Emitters as components: an area that follows its entity.

use bevy::ecs::component::Component;
use bevy::ecs::reflect::ReflectComponent;
use bevy::math::Vec3;
use bevy::reflect::Reflect;
use bevy::transform::components::Transform;
use freefall::core::runtime::{EmitterArea, EmitterConfig, PetalKindId};
use freefall::core::InvalidParameter;

use crate::error::StormError;

use crate::convert::to_ff;

/// Where an emitter releases petals, relative to its entity's translation (metres).
///
/// The runtime's areas are horizontal disks and axis-aligned boxes, so the entity's rotation
/// and scale are not applied; only its world translation moves the area.
#[derive(Clone, Copy, Debug, PartialEq, Reflect)]
pub enum EmitterShape {
    /// A horizontal disk of this radius (≥ 0) centred on the entity.
    Disk {
        /// Radius, m.
        radius: f32,
    },
    /// An axis-aligned box centred on the entity.
    Box {
        /// Half the box's size along x, y and z, m (≥ 0).
        half_extents: Vec3,
    },
}

impl EmitterShape {
    /// The world-space area for an entity at `at`.
    pub(crate) fn area_at(&self, at: Vec3) -> EmitterArea {
        match *self {
            EmitterShape::Disk { radius } => EmitterArea::Disk {
                center: to_ff(at),
                radius,
            },
            EmitterShape::Box { half_extents } => EmitterArea::Box {
                min: to_ff(at - half_extents),
                max: to_ff(at + half_extents),
            },
        }
    }
}

/// A petal emitter: spawn it on an entity with a `Transform` and the plugin adds it to the
/// [`crate::PetalStorm`] in the same frame (its slots are added to the field, its petals get
/// entities; its pose then comes from its own and its parents' `Transform`s, as its
/// `GlobalTransform` is not propagated yet), then moves its area with the entity's
/// `GlobalTransform` every frame (the transform of the previous frame's propagation: one
/// frame behind a parent that moves).
///
/// Changing `spawn_rate`, `soft_cap` or raising `budget` takes effect at the next frame;
/// `mix` and `size_jitter` are read when the emitter is added. Despawning the entity (or
/// removing the component) removes the emitter from the field with its slots and the petals
/// in them, so a game can spawn and despawn emitters for ever in constant memory; the later
/// emitters' slots move down (`PetalStorm::emitter_index` follows).
#[derive(Component, Clone, Debug, PartialEq, Reflect)]
#[reflect(Component)]
#[require(Transform)]
pub struct PetalEmitter {
    /// Release area around the entity.
    pub shape: EmitterShape,
    /// New petals per second (finite, ≥ 0).
    pub spawn_rate: f32,
    /// Most petals of this emitter alive at once: its slots in the field (≥ 1).
    pub budget: usize,
    /// `(kind, weight)` pairs: each petal's kind is drawn with probability proportional to
    /// its weight (kinds from [`crate::StormBuilder::add_kind`]). Not reflected: a kind id is
    /// the core's type, which does not implement Bevy's `Reflect` (an inspector shows the
    /// other fields).
    #[reflect(ignore)]
    pub mix: Vec<(PetalKindId, f32)>,
    /// Relative size spread j: each petal's size factor is uniform in [1 − j, 1 + j].
    pub size_jitter: f32,
    /// Steady spawning pauses while this many of its petals are alive; bursts may go past
    /// it up to the budget. `None`: the whole budget.
    pub soft_cap: Option<usize>,
}

impl PetalEmitter {
    /// An emitter of one kind over a horizontal disk, ±15 % size spread, no soft cap.
    pub fn disk(radius: f32, spawn_rate: f32, budget: usize, kind: PetalKindId) -> Self {
        PetalEmitter {
            shape: EmitterShape::Disk { radius },
            spawn_rate,
            budget,
            mix: vec![(kind, 1.0)],
            size_jitter: 0.15,
            soft_cap: None,
        }
    }

    /// An emitter of one kind over an axis-aligned box (`half_extents`, m).
    pub fn cuboid(half_extents: Vec3, spawn_rate: f32, budget: usize, kind: PetalKindId) -> Self {
        PetalEmitter {
            shape: EmitterShape::Box { half_extents },
            ..PetalEmitter::disk(0.0, spawn_rate, budget, kind)
        }
    }

    /// The same emitter drawing its kinds from `mix` (`(kind, weight)` pairs).
    pub fn with_mix(mut self, mix: Vec<(PetalKindId, f32)>) -> Self {
        self.mix = mix;
        self
    }

    /// The same emitter with a soft cap.
    pub fn with_soft_cap(mut self, cap: usize) -> Self {
        self.soft_cap = Some(cap);
        self
    }

    /// The runtime's emitter config for an entity at `at` (world translation).
    ///
    /// # Errors
    /// [`StormError::InvalidParameter`] for an empty `mix`.
    pub(crate) fn config_at(&self, at: Vec3) -> Result<EmitterConfig, StormError> {
        let Some(&(kind, _)) = self.mix.first() else {
            return Err(
                InvalidParameter::new("mix", &self.mix, "at least one (kind, weight)").into(),
            );
        };
        // Struct update from `new`, so fields the runtime adds later keep their defaults.
        Ok(EmitterConfig {
            mix: self.mix.clone(),
            size_jitter: self.size_jitter,
            soft_cap: self.soft_cap,
            ..EmitterConfig::new(self.shape.area_at(at), self.spawn_rate, self.budget, kind)
        })
    }
}
