//! Read-only questions a game asks of a field: what is in a slot, which slots an emitter
//! owns, which petal kind each slot shows, where the airborne petals are and which is nearest.

use std::ops::Range;

use glam::Vec3;

use super::PetalField;
use crate::runtime::emitter::EmitterSettings;
use crate::runtime::error::RuntimeError;
use crate::runtime::ids::{EmitterId, PetalKindId, SlotId};
use crate::runtime::kernel::life::Life;
use crate::runtime::rng::seed_key;
use crate::InvalidParameter;

/// Lifecycle phase of a slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// No petal: the slot waits for its emitter; its instance is hidden (zero scale and
    /// alpha).
    Free,
    /// Airborne: playing its motion, carried by the wind.
    Falling,
    /// Landed, lying on the ground or on top of a collider at full opacity.
    Resting,
    /// Fading out where it is (after resting, after `max_flight_time` in the air, or when
    /// killed with a fade); the slot is freed when it has faded.
    Fading,
}

impl Phase {
    /// The phase a slot of the kernel's phase `life` shows ([`Life::Lifted`] lasts only
    /// within a sub-step, and is never seen here).
    fn of(life: Life) -> Phase {
        match life {
            Life::Falling | Life::Lifted => Phase::Falling,
            Life::Resting => Phase::Resting,
            Life::Fading => Phase::Fading,
            Life::Free => Phase::Free,
        }
    }
}

/// What a live slot holds ([`PetalField::petal`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Petal {
    /// Its phase (never [`Phase::Free`]).
    pub phase: Phase,
    /// The emitter that released it (owner of the slot).
    pub emitter: EmitterId,
    /// Its kind (which motions it plays, its size and tint).
    pub kind: PetalKindId,
    /// Seconds since it was released (field time).
    pub age: f64,
    /// World position of its centre, metres (y up).
    pub position: Vec3,
}

impl PetalField {
    /// Phase of `slot`.
    pub fn phase(&self, slot: SlotId) -> Result<Phase, RuntimeError> {
        Ok(Phase::of(self.phases[self.check_slot(slot)?]))
    }

    /// The petal in `slot`, or `None` when the slot is free.
    pub fn petal(&self, slot: SlotId) -> Result<Option<Petal>, RuntimeError> {
        let phase = self.phase(slot)?;
        if phase == Phase::Free {
            return Ok(None);
        }
        let emitter = self.emitter_of(slot)?;
        let i = slot.index();
        Ok(Some(Petal {
            phase,
            emitter,
            kind: PetalKindId::new(self.slot_kinds[i] as usize),
            age: self.clock.time() - self.born[i],
            position: Vec3::from_array(self.instances[i].position),
        }))
    }

    /// The emitter that owns `slot`.
    pub fn emitter_of(&self, slot: SlotId) -> Result<EmitterId, RuntimeError> {
        let slot = self.check_slot(slot)?;
        // Ranges are contiguous and in emitter order: the last one starting at or before it.
        Ok(EmitterId::new(
            self.emitters
                .partition_point(|e| e.start as usize <= slot)
                .saturating_sub(1),
        ))
    }

    /// The slots emitter `emitter` owns: a contiguous range of [`PetalField::instances`].
    /// Emitters own consecutive ranges in config order (emitter 0 first), each as long as
    /// its budget. The range is of slot indices, to slice the per-slot arrays with; name one
    /// slot of it as `SlotId::new(i)`.
    pub fn emitter_slots(&self, emitter: EmitterId) -> Result<Range<usize>, RuntimeError> {
        let e = self.emitter_state(emitter)?;
        Ok(e.start as usize..(e.start + e.count) as usize)
    }

    /// Number of emitters.
    pub fn emitter_count(&self) -> usize {
        self.emitters.len()
    }

    /// The ids of the emitters, in slot order (emitter 0 first).
    pub fn emitter_ids(&self) -> impl ExactSizeIterator<Item = EmitterId> {
        (0..self.emitters.len()).map(EmitterId::new)
    }

    /// Emitter `emitter` as it stands now (spawn rate, area, soft cap and budget changes
    /// applied): what a backend that spawns the petals elsewhere reproduces.
    ///
    /// # Errors
    /// [`RuntimeError::UnknownEmitter`] for an id past [`PetalField::emitter_count`].
    pub fn emitter_settings(&self, emitter: EmitterId) -> Result<EmitterSettings, RuntimeError> {
        self.emitter_state(emitter).map(|e| e.settings())
    }

    /// The seed's part of every spawn's random-stream key (a SplitMix64 finaliser of the
    /// field's seed and a fixed salt). Each spawn of slot `s` for the `n`-th time draws from
    /// the stream keyed by this word, `s` and `n`, so a backend that spawns elsewhere and
    /// holds this word draws the same numbers.
    pub fn spawn_seed_key(&self) -> u64 {
        seed_key(self.config.seed)
    }

    /// Whether the field is as [`PetalField::new`] or [`PetalField::reset`] left it: time 0,
    /// nothing pending, every slot free and never used. A backend that starts from an empty
    /// field checks this instead of dropping state it cannot carry over.
    pub fn is_pristine(&self) -> bool {
        let clock = &self.clock;
        clock.time() == 0.0
            && clock.pending_time() == 0.0
            && clock.substeps() == 0
            && self.kicks.is_empty()
            && self.spawn_counts.iter().all(|&c| c == 0)
    }

    /// Kind of every slot, parallel to [`PetalField::instances`]: a renderer that draws
    /// each kind with its own mesh (leaves and petals, of different
    /// [`crate::runtime::PetalKind::aspect`]) reads record `i` of both. For a free slot it is the kind
    /// of the slot's previous petal (0 if it never had one); its instance is hidden anyway.
    pub fn slot_kinds(&self) -> &[u32] {
        &self.slot_kinds
    }

    /// The airborne petals as `(slot, position)`, in slot order (position: world, metres).
    /// Walks every slot: O(capacity).
    pub fn airborne_petals(&self) -> impl Iterator<Item = (SlotId, Vec3)> + '_ {
        self.phases
            .iter()
            .zip(&self.instances)
            .enumerate()
            .filter(|(_, (&p, _))| p == Life::Falling)
            .map(|(i, (_, inst))| (SlotId::new(i), Vec3::from_array(inst.position)))
    }

    /// The airborne petal nearest to `point` within `radius` metres (inclusive), as
    /// `(slot, position)`, or `None` if there is none; of two at the same distance the lower
    /// slot wins. `point` must be finite and `radius` finite and ≥ 0. Walks every slot:
    /// O(capacity), no allocation (≈ 0.1 ms for 100 000 slots).
    pub fn nearest_airborne(
        &self,
        point: Vec3,
        radius: f32,
    ) -> Result<Option<(SlotId, Vec3)>, RuntimeError> {
        if !point.is_finite() {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "point",
                point,
                "finite metres",
            )));
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "radius",
                radius,
                "finite and >= 0 m",
            )));
        }
        let mut best: Option<(SlotId, Vec3)> = None;
        let mut best_d2 = radius * radius;
        for (slot, position) in self.airborne_petals() {
            let d2 = position.distance_squared(point);
            if d2 < best_d2 || (d2 == best_d2 && best.is_none()) {
                best_d2 = d2;
                best = Some((slot, position));
            }
        }
        Ok(best)
    }
}
