//! The ground and colliders of a [`PetalField`]: the methods a game sets them with, and
//! the launch of the petals the wind picked up from them. What the kernel reads of them is
//! [`Surroundings`]; the per-petal contact rules are in the kernel's `contact`.

use std::sync::atomic::Ordering;
use std::sync::Arc;

use super::burst::Kick;
use super::PetalField;
use crate::runtime::collider_handle::ColliderHandle;
use crate::runtime::error::RuntimeError;
use crate::runtime::ids::EmitterId;
use crate::runtime::kernel::life::Life;
use crate::runtime::kernel::state::WindHold;
use crate::world::{Collider, Ground};

impl PetalField {
    /// The same field on `ground` instead of the level ground y = 0.
    ///
    /// # Errors
    /// As [`PetalField::set_ground`].
    pub fn with_ground(mut self, ground: impl Ground + 'static) -> Result<Self, RuntimeError> {
        self.set_ground(ground)?;
        Ok(self)
    }

    /// Replaces the ground petals land on (takes effect at the next step: resting petals
    /// are moved onto the new surface there, or fall if it dropped away beneath them).
    ///
    /// # Errors
    /// [`RuntimeError::EmitterBelowGround`] if an emitter's release area is not above the
    /// new ground; the field keeps its old ground then.
    pub fn set_ground(&mut self, ground: impl Ground + 'static) -> Result<(), RuntimeError> {
        self.set_shared_ground(Arc::new(ground))
    }

    /// [`PetalField::set_ground`] with a ground shared with the game (e.g. the terrain it
    /// draws).
    ///
    /// # Errors
    /// As [`PetalField::set_ground`].
    pub fn set_shared_ground(&mut self, ground: Arc<dyn Ground>) -> Result<(), RuntimeError> {
        for (i, e) in self.emitters.iter().enumerate() {
            e.area.check_ground(EmitterId::new(i), &*ground)?;
        }
        self.world.set_ground(ground);
        Ok(())
    }

    /// The ground petals land on (a GPU path can ask [`Ground::flat_height`] whether it is
    /// the level ground it supports).
    pub fn ground(&self) -> &Arc<dyn Ground> {
        &self.world.ground
    }

    /// Adds a collider and returns its handle. Petals inside it at the next step are pushed
    /// out to its surface. May allocate (the collider list grows).
    ///
    /// # Errors
    /// [`RuntimeError::World`] for a collider that fails [`Collider::validate`].
    pub fn add_collider(&mut self, collider: Collider) -> Result<ColliderHandle, RuntimeError> {
        collider.validate()?;
        Ok(self.world.add(collider))
    }

    /// Moves or reshapes a collider (e.g. every frame for a moving one; allocation-free).
    /// At the next step petals it now overlaps are pushed out to its surface, those left
    /// resting in the air fall again.
    ///
    /// # Errors
    /// [`RuntimeError::UnknownCollider`], [`RuntimeError::World`] for an invalid shape; the
    /// collider is unchanged then.
    pub fn set_collider(
        &mut self,
        handle: ColliderHandle,
        collider: Collider,
    ) -> Result<(), RuntimeError> {
        let i = self.world.index(handle)?;
        collider.validate()?;
        self.world.colliders[i].1 = collider;
        self.world.colliders_changed();
        Ok(())
    }

    /// Removes a collider and returns it; petals resting on it fall at the next step.
    ///
    /// # Errors
    /// [`RuntimeError::UnknownCollider`].
    pub fn remove_collider(&mut self, handle: ColliderHandle) -> Result<Collider, RuntimeError> {
        let i = self.world.index(handle)?;
        let removed = self.world.colliders.remove(i).1;
        self.world.colliders_changed();
        Ok(removed)
    }

    /// Turns the petals the kernel lifted in the last sub-step into thrown ones: each is
    /// kicked with the launch velocity its hold carries (the excess wind speed along the
    /// surface normal), which then decays over its drag time like a burst's
    /// ([`crate::runtime::Burst::with_velocity`]), and samples the wind afresh. In slot order, so the
    /// same on any thread count.
    pub(super) fn launch_lifted(&mut self) {
        let mut left = self.world.lifted.swap(0, Ordering::Relaxed);
        let mut from = 0;
        while left > 0 {
            let Some(k) = self.phases[from..].iter().position(|&p| p == Life::Lifted) else {
                break;
            };
            left -= 1;
            let i = from + k;
            from = i + 1;
            self.phases[i] = Life::Falling;
            let velocity = self.petals.hold(i).velocity;
            self.petals.set_hold(i, &WindHold::STALE);
            let cursor = self.petals.cursor(i);
            let clip = &self.library.clips[cursor.clip as usize];
            // Mean descent speed of its motion (as at spawn): the kick's drag time is U/g.
            let descent = -clip.loop_offset.y * cursor.size * cursor.rate / clip.duration;
            let generation = self.spawn_counts[i];
            self.push_kick(Kick::new(i as u32, generation, velocity, descent));
        }
    }

    /// The colliders, in the order they were added, with their handles.
    pub fn colliders(&self) -> &[(ColliderHandle, Collider)] {
        &self.world.colliders
    }
}
