//! Snapshots for rollback and replays: a [`PetalField`] clones into an independent field
//! that shares the read-only parts (the motion library and the wind source, behind `Arc`s)
//! and copies the rest.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use super::PetalField;

/// A clone is a snapshot: stepping the clone and the original with the same `dt`s gives
/// bit-identical instances, and `restore.clone_from(&snapshot)` rewinds a field to the
/// snapshot. The motion library and the wind are shared, not copied (a wind source must be
/// a pure function of position and time, so sharing it cannot make the two diverge), so a
/// snapshot costs the per-slot state only, about 150 bytes a slot. `clone_from` between
/// fields of the same capacity reuses the target's per-slot buffers (only the few emitter
/// and config records are allocated anew).
impl Clone for PetalField {
    fn clone(&self) -> Self {
        let mut kicks = Vec::with_capacity(self.capacity());
        kicks.extend_from_slice(&self.kicks);
        PetalField {
            config: self.config.clone(),
            library: Arc::clone(&self.library),
            wind: self.wind.clone(),
            world: self.world.clone(),
            emitters: self.emitters.clone(),
            clock: self.clock.clone(),
            petals: self.petals.clone(),
            phases: self.phases.clone(),
            spawn_counts: self.spawn_counts.clone(),
            instances: self.instances.clone(),
            born: self.born.clone(),
            slot_kinds: self.slot_kinds.clone(),
            kicks,
            nonfinite_wind: AtomicU64::new(self.nonfinite_wind.load(Ordering::Relaxed)),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.config.clone_from(&source.config);
        self.library = Arc::clone(&source.library);
        self.wind = source.wind.clone();
        self.world.clone_from(&source.world);
        self.emitters.clone_from(&source.emitters);
        self.clock.clone_from(&source.clock);
        self.petals.clone_from(&source.petals);
        self.phases.clone_from(&source.phases);
        self.spawn_counts.clone_from(&source.spawn_counts);
        self.instances.clone_from(&source.instances);
        self.born.clone_from(&source.born);
        self.slot_kinds.clone_from(&source.slot_kinds);
        self.kicks.clear();
        self.kicks.reserve_exact(source.capacity());
        self.kicks.extend_from_slice(&source.kicks);
        self.nonfinite_wind.store(
            source.nonfinite_wind.load(Ordering::Relaxed),
            Ordering::Relaxed,
        );
    }
}
