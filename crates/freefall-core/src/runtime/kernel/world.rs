//! What a field's petals meet, as the kernel reads it every sub-step: the ground and the
//! colliders, with the bounds that let most petals skip them. A game sets them through
//! `PetalField`'s methods; the per-petal contact rules are in [`super::contact`].

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use glam::{Vec2, Vec3};

use crate::runtime::collider_handle::ColliderHandle;
use crate::runtime::error::RuntimeError;
use crate::world::{Collider, FlatGround, Ground};

/// The ground and colliders of a field, with what the kernel reads of them every sub-step.
pub(crate) struct Surroundings {
    pub(crate) ground: Arc<dyn Ground>,
    /// `ground.max_height()`: petals above it cannot touch the ground.
    pub(crate) top: f32,
    /// `ground.min_height()`: where a box emitter's sampling starts.
    pub(crate) floor: f32,
    /// `ground.flat_height()`: the cheap path for a level ground.
    pub(crate) flat: Option<f32>,
    pub(crate) colliders: Vec<(ColliderHandle, Collider)>,
    /// The highest point of any collider's bounding sphere (−∞ without colliders): petals
    /// above it skip the collider tests.
    pub(crate) colliders_top: f32,
    next: u64,
    /// The ground or a collider changed since the last sub-step: resting and fading petals
    /// are checked against them once.
    pub(crate) changed: bool,
    /// Petals the kernel lifted in the current sub-step (so the field looks for them only
    /// when there are some).
    pub(crate) lifted: AtomicU64,
}

impl Clone for Surroundings {
    fn clone(&self) -> Self {
        Surroundings {
            ground: Arc::clone(&self.ground),
            top: self.top,
            floor: self.floor,
            flat: self.flat,
            colliders: self.colliders.clone(),
            colliders_top: self.colliders_top,
            next: self.next,
            changed: self.changed,
            lifted: AtomicU64::new(self.lifted.load(Ordering::Relaxed)),
        }
    }
}

impl Surroundings {
    /// The level ground y = 0 and no colliders.
    pub(crate) fn new() -> Self {
        Surroundings {
            ground: Arc::new(FlatGround::ZERO),
            top: 0.0,
            floor: 0.0,
            flat: Some(0.0),
            colliders: Vec::new(),
            colliders_top: f32::NEG_INFINITY,
            next: 0,
            changed: false,
            lifted: AtomicU64::new(0),
        }
    }

    /// The ground's height under each of `positions`, into `out` (equal lengths): what the
    /// wind's height above the ground is measured from
    /// ([`crate::wind::WindSource::sample_over_ground`]).
    #[inline]
    pub(crate) fn ground_heights(&self, positions: &[Vec3], out: &mut [f32]) {
        match self.flat {
            Some(h) => out.fill(h),
            None => {
                for (p, o) in positions.iter().zip(out.iter_mut()) {
                    *o = self.ground.height(Vec2::new(p.x, p.z));
                }
            }
        }
    }

    /// Replaces the ground (no check of the emitters: the field does that first).
    pub(crate) fn set_ground(&mut self, ground: Arc<dyn Ground>) {
        self.top = ground.max_height();
        self.floor = ground.min_height();
        self.flat = ground.flat_height();
        self.ground = ground;
        self.changed = true;
    }

    /// Adds `collider` (already validated) under a new handle.
    pub(crate) fn add(&mut self, collider: Collider) -> ColliderHandle {
        let handle = ColliderHandle::from_count(self.next);
        self.next += 1;
        self.colliders.push((handle, collider));
        self.colliders_changed();
        handle
    }

    /// Marks the colliders changed and recomputes their common top.
    pub(crate) fn colliders_changed(&mut self) {
        self.changed = true;
        self.colliders_top = self
            .colliders
            .iter()
            .map(|(_, c)| {
                let (centre, radius) = c.bounding_sphere();
                centre.y + radius
            })
            .fold(f32::NEG_INFINITY, f32::max);
    }

    /// The position of `handle` in the collider list.
    pub(crate) fn index(&self, handle: ColliderHandle) -> Result<usize, RuntimeError> {
        self.colliders
            .iter()
            .position(|(h, _)| *h == handle)
            .ok_or(RuntimeError::UnknownCollider(handle))
    }
}
