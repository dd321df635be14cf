//! Acting on a running field without rebuilding it: removing one petal, moving an emitter,
//! capping it, growing its budget, adding and removing emitters. Live petals, time and spawn
//! counters are kept.

use super::{PetalField, MAX_TOTAL_BUDGET};
use crate::runtime::emitter::{check_soft_cap, EmitterArea, EmitterConfig, EmitterState};
use crate::runtime::error::RuntimeError;
use crate::runtime::ids::{EmitterId, SlotId};
use crate::runtime::kernel::life::Life;
use crate::runtime::kernel::state::HIDDEN;

/// How [`PetalField::kill`] removes a petal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Removal {
    /// Gone at once: the slot is free and its instance hidden immediately.
    #[default]
    Immediate,
    /// Fades out where it is over the config's `fade_duration`, then frees the slot (as a
    /// petal does after resting). An airborne petal stops moving while it fades, as it does
    /// when it reaches `max_flight_time`.
    Fade,
}

impl PetalField {
    /// Removes the petal in `slot` (caught by the player, burnt). Returns whether there was
    /// a live petal there; a free slot, or one already fading under [`Removal::Fade`], is
    /// left as it is. Allocates nothing; the slot is free for its emitter from the next
    /// sub-step on ([`Removal::Immediate`]) or once faded.
    pub fn kill(&mut self, slot: SlotId, how: Removal) -> Result<bool, RuntimeError> {
        let slot = self.check_slot(slot)?;
        let life = self.phases[slot];
        if life == Life::Free {
            return Ok(false);
        }
        match how {
            Removal::Immediate => {
                self.phases[slot] = Life::Free;
                self.petals.update_placement(slot, |p| p.timer = 0.0);
                self.instances[slot] = HIDDEN;
            }
            Removal::Fade => {
                if life != Life::Fading {
                    self.phases[slot] = Life::Fading;
                    self.petals.update_placement(slot, |p| p.timer = 0.0);
                }
            }
        }
        Ok(true)
    }

    /// Moves emitter `emitter`'s release area; petals already released stay where they are.
    pub fn set_area(&mut self, emitter: EmitterId, area: EmitterArea) -> Result<(), RuntimeError> {
        self.emitter_state(emitter)?;
        area.validate(emitter)?;
        area.check_ground(emitter, &*self.world.ground)?;
        self.emitters[emitter.index()].area = area;
        self.config.emitters[emitter.index()].area = area;
        Ok(())
    }

    /// Sets emitter `emitter`'s soft cap: its steady spawning stops while `cap` of its petals
    /// are alive (`cap` in [1, budget]; `None` lifts the cap). Petals above a lowered cap are
    /// not removed: they live out their lives. Bursts ignore the cap.
    pub fn set_soft_cap(
        &mut self,
        emitter: EmitterId,
        cap: Option<usize>,
    ) -> Result<(), RuntimeError> {
        let state = self.emitter_state_mut(emitter)?;
        check_soft_cap(emitter, cap, state.count as usize)?;
        state.soft_cap = cap.map(|c| c as u32);
        self.config.emitters[emitter.index()].soft_cap = cap;
        Ok(())
    }

    /// Grows emitter `emitter` to `budget` slots, keeping every live petal. The new slots
    /// are inserted right after the emitter's range, so the slots of the emitters after it
    /// move up by the growth (their petals keep their state and later draws stay
    /// deterministic, keyed by the new slot numbers). Reallocates the per-slot arrays, so the
    /// instance slice moves: call between frames, not inside a zero-allocation loop. Errors:
    /// an unknown emitter, a smaller budget, a total over [`MAX_TOTAL_BUDGET`], or
    /// [`RuntimeError::OutOfMemory`], each leaving the field as it was.
    pub fn grow_budget(&mut self, emitter: EmitterId, budget: usize) -> Result<(), RuntimeError> {
        let state = self.emitter_state(emitter)?;
        let current = state.count as usize;
        if budget < current {
            return Err(RuntimeError::BudgetShrink {
                emitter,
                current,
                requested: budget,
            });
        }
        let extra = budget - current;
        let total = self.capacity() as u64 + extra as u64;
        if total > MAX_TOTAL_BUDGET as u64 {
            return Err(RuntimeError::BudgetTooLarge(total));
        }
        if extra == 0 {
            return Ok(());
        }
        let at = (state.start + state.count) as usize;
        self.insert_slots(at, extra)?;
        for later in &mut self.emitters[emitter.index() + 1..] {
            later.start += extra as u32;
        }
        self.emitters[emitter.index()].count = budget as u32;
        self.config.emitters[emitter.index()].budget = budget;
        Ok(())
    }

    /// Adds an emitter after the existing ones, with its own new slots (the last
    /// `config.budget` of the field), and returns its id. Existing petals and slots are
    /// untouched. Reallocates like [`PetalField::grow_budget`].
    pub fn add_emitter(&mut self, config: EmitterConfig) -> Result<EmitterId, RuntimeError> {
        let index = EmitterId::new(self.emitters.len());
        let start = self.capacity() as u64;
        let total = start + config.budget as u64;
        if total > MAX_TOTAL_BUDGET as u64 {
            return Err(RuntimeError::BudgetTooLarge(total));
        }
        let state = EmitterState::new(&config, index, start as u32, &self.library)?;
        config.area.check_ground(index, &*self.world.ground)?;
        self.emitters
            .try_reserve(1)
            .and_then(|()| self.config.emitters.try_reserve(1))
            .map_err(|_| RuntimeError::OutOfMemory("the emitters"))?;
        self.insert_slots(start as usize, config.budget)?;
        self.emitters.push(state);
        self.config.emitters.push(config);
        Ok(index)
    }

    /// Removes emitter `emitter` and its slots, with the petals in them, and returns the
    /// slots it had (before the removal). The field's capacity shrinks by its budget: later
    /// emitters' indices go down by one and their slots move down by its budget, their live
    /// petals with them, unchanged. (Their later spawns draw from the random streams of
    /// their new slot numbers: the same calls give the same scene, but not the scene they
    /// would have given without the removal. The emitters before it are not touched at
    /// all.) Allocates nothing; the arrays keep their allocation for emitters added later,
    /// so adding and removing emitters over and over runs in constant memory.
    ///
    /// # Errors
    /// [`RuntimeError::UnknownEmitter`] for an id that is not an emitter of the field.
    ///
    /// ```
    /// use freefall_core::glam::Vec3;
    /// use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
    /// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
    /// let petal = MotionLibrary::DEMO_PETAL;
    /// let mut field = PetalField::new(
    ///     FieldConfig::new(1, vec![EmitterConfig::new(area, 50.0, 100, petal)]),
    ///     MotionLibrary::demo(2, 1),
    /// )?;
    /// let tree = field.add_emitter(EmitterConfig::new(area, 50.0, 400, petal))?;
    /// field.step(1.0 / 60.0)?;
    /// assert_eq!(field.remove_emitter(tree)?, 100..500);
    /// assert_eq!((field.capacity(), field.emitter_count()), (100, 1));
    /// # Ok::<(), freefall_core::runtime::RuntimeError>(())
    /// ```
    pub fn remove_emitter(
        &mut self,
        emitter: EmitterId,
    ) -> Result<std::ops::Range<usize>, RuntimeError> {
        let state = self.emitter_state(emitter)?;
        let (at, n) = (state.start as usize, state.count as usize);
        let len = self.instances.len();
        self.petals.remove(len, at, n);
        self.phases.drain(at..at + n);
        self.spawn_counts.drain(at..at + n);
        self.instances.drain(at..at + n);
        self.born.drain(at..at + n);
        self.slot_kinds.drain(at..at + n);
        self.kicks.retain_mut(|k| k.shift_out(at as u32, n as u32));
        self.emitters.remove(emitter.index());
        self.config.emitters.remove(emitter.index());
        for later in &mut self.emitters[emitter.index()..] {
            later.start -= n as u32;
        }
        Ok(at..at + n)
    }

    /// Inserts `extra` free slots before slot `at` in every per-slot array. All the memory
    /// is reserved first, so running out of it is an error that leaves the field as it was.
    fn insert_slots(&mut self, at: usize, extra: usize) -> Result<(), RuntimeError> {
        let capacity = self.instances.len() + extra;
        let oom = |_| RuntimeError::OutOfMemory("the petal arrays");
        self.phases.try_reserve_exact(extra).map_err(oom)?;
        self.spawn_counts.try_reserve_exact(extra).map_err(oom)?;
        self.instances.try_reserve_exact(extra).map_err(oom)?;
        self.born.try_reserve_exact(extra).map_err(oom)?;
        self.slot_kinds.try_reserve_exact(extra).map_err(oom)?;
        let kicks = capacity.saturating_sub(self.kicks.len());
        self.kicks.try_reserve_exact(kicks).map_err(oom)?;
        fn insert<T: Clone>(v: &mut Vec<T>, at: usize, extra: usize, value: T) {
            v.splice(at..at, std::iter::repeat_n(value, extra));
        }
        // Last of the reservations (nothing has moved yet if it fails); then the rest.
        let len = self.instances.len();
        self.petals
            .try_insert(len, at, extra)
            .ok_or(RuntimeError::OutOfMemory("the petal arrays"))?;
        insert(&mut self.phases, at, extra, Life::Free);
        insert(&mut self.spawn_counts, at, extra, 0);
        insert(&mut self.instances, at, extra, HIDDEN);
        insert(&mut self.born, at, extra, 0.0);
        insert(&mut self.slot_kinds, at, extra, 0);
        for k in &mut self.kicks {
            k.shift_from(at as u32, extra as u32);
        }
        Ok(())
    }

    /// The index of `slot`, or `Err(UnknownSlot)` unless it is a slot of the field.
    pub(super) fn check_slot(&self, slot: SlotId) -> Result<usize, RuntimeError> {
        if slot.index() < self.capacity() {
            Ok(slot.index())
        } else {
            Err(RuntimeError::UnknownSlot {
                slot,
                capacity: self.capacity(),
            })
        }
    }

    /// The state of `emitter`, or `Err(UnknownEmitter)`.
    pub(super) fn emitter_state(&self, emitter: EmitterId) -> Result<&EmitterState, RuntimeError> {
        self.emitters
            .get(emitter.index())
            .ok_or(RuntimeError::UnknownEmitter(emitter))
    }

    /// [`PetalField::emitter_state`], to change.
    pub(super) fn emitter_state_mut(
        &mut self,
        emitter: EmitterId,
    ) -> Result<&mut EmitterState, RuntimeError> {
        self.emitters
            .get_mut(emitter.index())
            .ok_or(RuntimeError::UnknownEmitter(emitter))
    }
}

#[cfg(test)]
mod tests {
    use crate::runtime::EmitterId;
    use crate::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
    use glam::Vec3;

    fn area(x: f32) -> EmitterArea {
        EmitterArea::Disk {
            center: Vec3::new(x, 2.5, 0.0),
            radius: 1.0,
        }
    }

    fn field() -> PetalField {
        let cfg = FieldConfig::new(
            5,
            vec![EmitterConfig::new(
                area(0.0),
                120.0,
                300,
                MotionLibrary::DEMO_PETAL,
            )],
        );
        PetalField::new(cfg, MotionLibrary::demo(4, 2)).unwrap()
    }

    /// A removed emitter gives its slots back (setting its rate to 0 would keep them).
    /// A thousand add/step/remove cycles leave the field at its first capacity, its arrays
    /// at the allocation of the first cycle, and the first emitter's petals exactly as in a
    /// field that never had the extra emitter.
    #[test]
    fn emitters_added_and_removed_a_thousand_times_leave_the_rest_untouched() {
        let (mut cycled, mut plain) = (field(), field());
        let mut allocated = None;
        for cycle in 0..1000 {
            let tree = cycled
                .add_emitter(EmitterConfig::new(
                    area(3.0),
                    600.0,
                    200 + cycle % 7,
                    MotionLibrary::DEMO_PETAL,
                ))
                .unwrap();
            assert_eq!(tree, EmitterId::new(1));
            // Petals from the extra emitter, some of them thrown (kicks to drop).
            let thrown = crate::runtime::Burst::in_area(area(3.0), 20).with_velocity(Vec3::X);
            cycled.burst(tree, &thrown).unwrap();
            cycled.step(1.0 / 60.0).unwrap();
            plain.step(1.0 / 60.0).unwrap();
            assert_eq!(cycled.remove_emitter(tree).unwrap(), 300..500 + cycle % 7);
            assert_eq!(cycled.capacity(), 300);
            assert_eq!(cycled.emitter_count(), 1);
            let sizes = (
                cycled.instances.capacity(),
                cycled.phases.capacity(),
                cycled.kicks.capacity(),
                cycled.petals.allocated_quads(),
            );
            // Constant memory: the arrays grow to the largest extra emitter (cycle 6) and
            // stay there.
            if cycle == 6 {
                allocated = Some(sizes);
            } else if cycle > 6 {
                assert_eq!(Some(sizes), allocated, "cycle {cycle}");
            }
            assert!(cycled.kicks.iter().all(|k| k.slot() < 300));
            assert_eq!(cycled.instances(), plain.instances(), "cycle {cycle}");
            assert_eq!(cycled.phases, plain.phases, "cycle {cycle}");
        }
        assert!(plain.alive() > 100, "{} alive", plain.alive());
        assert_eq!(
            cycled.remove_emitter(EmitterId::new(1)),
            Err(super::super::RuntimeError::UnknownEmitter(EmitterId::new(
                1
            )))
        );
    }

    /// Removing an emitter in the middle moves the later emitter's petals down, intact.
    #[test]
    fn a_later_emitter_keeps_its_petals_when_an_earlier_one_goes() {
        let mut f = field();
        let middle = f
            .add_emitter(EmitterConfig::new(
                area(2.0),
                200.0,
                50,
                MotionLibrary::DEMO_PETAL,
            ))
            .unwrap();
        let last = f
            .add_emitter(EmitterConfig::new(
                area(-2.0),
                200.0,
                70,
                MotionLibrary::DEMO_PETAL,
            ))
            .unwrap();
        for _ in 0..30 {
            f.step(1.0 / 60.0).unwrap();
        }
        let before = f.instances()[350..420].to_vec();
        let phases = f.phases[350..420].to_vec();
        assert_eq!(f.remove_emitter(middle).unwrap(), 300..350);
        assert_eq!(f.instances()[300..370], before[..]);
        assert_eq!(f.phases[300..370], phases[..]);
        assert_eq!(
            f.emitter_slots(EmitterId::new(last.index() - 1)).unwrap(),
            300..370
        );
        f.step(1.0 / 60.0).unwrap();
        assert!(f.instances()[300..370]
            .iter()
            .all(|i| i.position.iter().all(|x| x.is_finite())));
    }
}
