//! Acting on a running field without rebuilding it: removing one petal, moving an emitter,
//! capping it, growing its budget, adding emitters. Live petals, time and spawn counters
//! are kept.

use super::emitter::{check_soft_cap, EmitterArea, EmitterConfig, EmitterState};
use super::error::RuntimeError;
use super::field::{PetalField, MAX_TOTAL_BUDGET};
use super::state::{phase, HIDDEN};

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
    pub fn kill(&mut self, slot: usize, how: Removal) -> Result<bool, RuntimeError> {
        self.check_slot(slot)?;
        let life = self.phases[slot];
        if life == phase::DEAD {
            return Ok(false);
        }
        match how {
            Removal::Immediate => {
                self.phases[slot] = phase::DEAD;
                self.petals.update_placement(slot, |p| p.timer = 0.0);
                self.instances[slot] = HIDDEN;
            }
            Removal::Fade => {
                if life != phase::FADING {
                    self.phases[slot] = phase::FADING;
                    self.petals.update_placement(slot, |p| p.timer = 0.0);
                }
            }
        }
        Ok(true)
    }

    /// Moves emitter `emitter`'s release area; petals already released stay where they are.
    pub fn set_area(&mut self, emitter: usize, area: EmitterArea) -> Result<(), RuntimeError> {
        let state = self
            .emitters
            .get_mut(emitter)
            .ok_or(RuntimeError::UnknownEmitter(emitter))?;
        area.validate(emitter)?;
        area.check_ground(emitter, &*self.world.ground)?;
        state.area = area;
        self.config.emitters[emitter].area = area;
        Ok(())
    }

    /// Sets emitter `emitter`'s soft cap: its steady spawning stops while `cap` of its petals
    /// are alive (`cap` in [1, budget]; `None` lifts the cap). Petals above a lowered cap are
    /// not removed: they live out their lives. Bursts ignore the cap.
    pub fn set_soft_cap(&mut self, emitter: usize, cap: Option<usize>) -> Result<(), RuntimeError> {
        let state = self
            .emitters
            .get_mut(emitter)
            .ok_or(RuntimeError::UnknownEmitter(emitter))?;
        check_soft_cap(emitter, cap, state.count as usize)?;
        state.soft_cap = cap.map(|c| c as u32);
        self.config.emitters[emitter].soft_cap = cap;
        Ok(())
    }

    /// Grows emitter `emitter` to `budget` slots, keeping every live petal. The new slots
    /// are inserted right after the emitter's range, so the slots of the emitters after it
    /// move up by the growth (their petals keep their state and later draws stay
    /// deterministic, keyed by the new slot numbers). Reallocates the per-slot arrays, so the
    /// instance slice moves: call between frames, not inside a zero-allocation loop. Errors:
    /// an unknown emitter, a smaller budget, a total over [`MAX_TOTAL_BUDGET`], or
    /// [`RuntimeError::OutOfMemory`], each leaving the field as it was.
    pub fn grow_budget(&mut self, emitter: usize, budget: usize) -> Result<(), RuntimeError> {
        let state = self
            .emitters
            .get(emitter)
            .ok_or(RuntimeError::UnknownEmitter(emitter))?;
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
        for later in &mut self.emitters[emitter + 1..] {
            later.start += extra as u32;
        }
        let state = &mut self.emitters[emitter];
        state.count = budget as u32;
        self.config.emitters[emitter].budget = budget;
        Ok(())
    }

    /// Adds an emitter after the existing ones, with its own new slots (the last
    /// `config.budget` of the field), and returns its index. Existing petals and slots are
    /// untouched. Reallocates like [`PetalField::grow_budget`].
    pub fn add_emitter(&mut self, config: EmitterConfig) -> Result<usize, RuntimeError> {
        let index = self.emitters.len();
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
        insert(&mut self.phases, at, extra, phase::DEAD);
        insert(&mut self.spawn_counts, at, extra, 0);
        insert(&mut self.instances, at, extra, HIDDEN);
        insert(&mut self.born, at, extra, 0.0);
        insert(&mut self.slot_kinds, at, extra, 0);
        for k in &mut self.kicks {
            k.shift_from(at as u32, extra as u32);
        }
        Ok(())
    }

    /// `Err(UnknownSlot)` unless `slot` is a slot of the field.
    pub(super) fn check_slot(&self, slot: usize) -> Result<(), RuntimeError> {
        if slot < self.capacity() {
            Ok(())
        } else {
            Err(RuntimeError::UnknownSlot {
                slot,
                capacity: self.capacity(),
            })
        }
    }
}
