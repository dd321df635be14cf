//! [`PetalField`]: N petals, structure of arrays, updated once per frame in parallel.
//!
//! Every method of the field is in this module, and only this module sees its state, so
//! the invariants between its arrays (one entry per slot, the emitters' contiguous slot
//! ranges, a kick per thrown petal) are kept here: construction, stepping and spawning in
//! this file; bursts and kicks (`burst`), emitter and slot control (`control`), read-only
//! queries (`query`), the ground and colliders (`surroundings`), snapshots (`snapshot`) and
//! the frame-time slicing (`clock`). A sub-step's per-petal update is the kernel's
//! (`runtime::kernel`), which the field hands its slots in chunks.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use glam::Vec3;
use rayon::prelude::*;

use super::config::FieldConfig;
use super::emitter::{EmitterArea, EmitterState};
use super::error::RuntimeError;
use super::ids::{EmitterId, PetalKindId};
use super::instance::Instance;
use super::kernel::contact::ContactRules;
use super::kernel::lanes::LANES;
use super::kernel::life::Life;
use super::kernel::state::{Cursor, Petals, Placement, WindHold, HIDDEN};
use super::kernel::world::Surroundings;
use super::kernel::{Chunk, Kernel, SubStep, BATCH};
use super::motion_library::MotionLibrary;
use super::rng::SpawnRng;
use crate::wind::{FluidWind, Medium, StillAir, WindSource};
use crate::world::FlatGround;
use crate::InvalidParameter;
use burst::Kick;
use clock::SubStepClock;

pub(crate) mod burst;
pub(crate) mod clock;
pub(crate) mod control;
#[cfg(test)]
mod kernel_tests;
pub(crate) mod query;
mod snapshot;
pub(crate) mod surroundings;

/// Most petals per parallel task: small enough to balance 1M petals over many cores.
const MAX_CHUNK: usize = 4096;
/// Fewest petals per parallel task: rayon's per-task cost (~1 µs) stays under a tenth of
/// the work (~1024 × 14 ns).
const MIN_CHUNK: usize = 1024;
const _: () = assert!(
    MIN_CHUNK % BATCH == 0 && MAX_CHUNK % BATCH == 0,
    "a chunk is whole batches (so whole quads)"
);

/// Petals per parallel task for `slots` slots on `threads` threads: about four tasks per
/// thread, so that work stealing evens out a thread that starts late or shares its core,
/// within `MIN_CHUNK..=MAX_CHUNK`, a whole number of batches. With one fixed size of
/// 4096, 10 000 petals made three tasks (4096, 4096 and 1808 slots) for two threads, so one
/// thread did 59 % of the work. Only the speed depends on this: a petal's update does not
/// depend on its chunk.
fn chunk_len(slots: usize, threads: usize) -> usize {
    let per_task = slots.div_ceil(4 * threads.max(1));
    per_task.next_multiple_of(BATCH).clamp(MIN_CHUNK, MAX_CHUNK)
}

/// How many slots past the emitter's round-robin cursor a spawn looks for a free one (part
/// of the spawn rule a backend that spawns elsewhere must follow).
pub const SPAWN_PROBE: u32 = 64;

/// A field of falling petals: a fixed budget of slots shared out among emitters, each slot
/// playing a pre-synthesized motion from a [`MotionLibrary`], carried by a [`WindSource`],
/// landing, resting, fading and being recycled by its emitter.
///
/// Per petal, at spawn (all random draws keyed by (seed, slot, spawn count)):
/// a release point uniform in its emitter's area, a kind from the emitter's mix, a motion
/// from that kind's pool, a size factor s, a yaw ψ about +y and a start time in the motion.
/// Per sub-step: position = origin + R_ψ(s·offset(t)) + ∫u dt, rotation =
/// tilt(u′) · R_ψ · q(t), with the motion clock advancing at 1/√s. That is Froude
/// similarity: scaling a body's lengths by s at the same density scales its descent speed
/// U ∝ √(g·thickness) by √s, so lengths go as s and times as √s. (Re changes too, which
/// similarity ignores; keep size jitter modest.)
///
/// Lifecycle: airborne until it meets the ground ([`PetalField::set_ground`], y = 0 by
/// default) or the top of a collider ([`PetalField::add_collider`]), then it lies along the
/// surface (rest pose with its yaw) for
/// `rest_duration`, fades over `fade_duration` and the slot is freed; its emitter reuses
/// free slots round-robin at `spawn_rate`. Free slots render as [`Instance`]s of zero scale
/// and zero alpha, so [`PetalField::instances`] always has exactly
/// [`PetalField::capacity`] records.
///
/// Frame and units: world space, right-handed, y up;
/// metres, seconds, m/s, radians. Field time starts at 0 at creation and at
/// [`PetalField::reset`].
///
/// Slots: slot `i` is record `i` of [`PetalField::instances`] (and of
/// [`PetalField::slot_kinds`]). Each emitter owns one contiguous range of slots, in
/// config order ([`PetalField::emitter_slots`]): emitter 0 has `0..budget₀`, emitter 1 the
/// next `budget₁`, and so on. A slot holds at most one petal at a time and is reused by its
/// emitter once its petal has faded or was killed, so a slot index names a petal only until
/// then ([`PetalField::petal`] tells its age). Slots move only when
/// [`PetalField::grow_budget`] grows an emitter before others.
///
/// ```
/// use freefall_core::glam::Vec3;
/// use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
/// use freefall_core::wind::UniformWind;
///
/// let motions = MotionLibrary::demo(8, 1); // analytic "petal" (kind 0) and "confetti" (1)
/// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
/// let emitter = EmitterConfig::new(area, 200.0, 1000, MotionLibrary::DEMO_PETAL);
/// let mut field = PetalField::new(FieldConfig::new(42, vec![emitter]), motions)?
///     .with_wind(UniformWind { velocity: Vec3::new(1.5, 0.0, 0.0) });
/// for _ in 0..120 {
///     field.step(1.0 / 60.0)?; // one frame
/// }
/// let instances = field.instances(); // upload as one buffer: bytemuck::cast_slice(instances)
/// assert_eq!(instances.len(), 1000);
/// assert!(field.alive() > 300 && field.alive() <= 1000);
/// assert!(instances.iter().all(|i| i.position.iter().all(|x| x.is_finite())));
/// # Ok::<(), freefall_core::runtime::RuntimeError>(())
/// ```
pub struct PetalField {
    config: FieldConfig,
    library: Arc<MotionLibrary>,
    wind: FluidWind,
    world: Surroundings,
    emitters: Vec<EmitterState>,
    /// Field time, the frame time not yet simulated and the sub-step count.
    clock: SubStepClock,
    /// Hot state of every slot (cursor, placement, wind hold), a lane group to a quad.
    petals: Petals,
    phases: Vec<Life>,
    spawn_counts: Vec<u32>,
    instances: Vec<Instance>,
    /// Field time of each slot's latest spawn, seconds (cold; never read by the kernel).
    born: Vec<f64>,
    /// Kind of each slot's latest petal (cold, parallel to `instances`).
    slot_kinds: Vec<u32>,
    /// Thrown petals still carrying excess velocity; capacity reserved for every slot.
    kicks: Vec<Kick>,
    nonfinite_wind: AtomicU64,
}

/// Largest total petal budget of a [`PetalField`]: 2²⁴ ≈ 16.8 million petals (about 3 GiB
/// of per-petal arrays, all allocated by [`PetalField::new`]).
pub const MAX_TOTAL_BUDGET: u32 = 1 << 24;

/// An empty vector with room for `n` elements, or an error instead of an allocation abort.
fn reserved<T>(n: usize) -> Result<Vec<T>, RuntimeError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| RuntimeError::OutOfMemory("the petal arrays"))?;
    Ok(v)
}

/// `v` (with room reserved) filled with `n` copies of `value`.
fn filled<T: Clone>(mut v: Vec<T>, value: T, n: usize) -> Vec<T> {
    v.resize(n, value);
    v
}

impl PetalField {
    /// Builds an empty field (every slot free) in still air. The capacity is the sum of the
    /// emitters' budgets. Nothing is allocated after this by stepping, bursts, kills or
    /// queries; only [`PetalField::grow_budget`] and [`PetalField::add_emitter`] reallocate.
    pub fn new(config: FieldConfig, motions: MotionLibrary) -> Result<Self, RuntimeError> {
        config.validate()?;
        motions.validate()?;
        let mut emitters = Vec::with_capacity(config.emitters.len());
        let mut total: u64 = 0;
        for (i, e) in config.emitters.iter().enumerate() {
            if total + e.budget as u64 > MAX_TOTAL_BUDGET as u64 {
                return Err(RuntimeError::BudgetTooLarge(total + e.budget as u64));
            }
            let id = EmitterId::new(i);
            emitters.push(EmitterState::new(e, id, total as u32, &motions)?);
            e.area.check_ground(id, &FlatGround::ZERO)?;
            total += e.budget as u64;
        }
        let n = total as usize;
        let petals = Petals::try_new(n).ok_or(RuntimeError::OutOfMemory("the petal arrays"))?;
        let arrays = (
            reserved(n)?,
            reserved(n)?,
            reserved(n)?,
            reserved(n)?,
            reserved(n)?,
            reserved(n)?,
        );
        Ok(PetalField {
            clock: SubStepClock::new(&config),
            config,
            library: Arc::new(motions),
            wind: FluidWind::new(StillAir),
            world: Surroundings::new(),
            emitters,
            petals,
            phases: filled(arrays.0, Life::Free, n),
            spawn_counts: filled(arrays.1, 0, n),
            instances: filled(arrays.2, HIDDEN, n),
            born: filled(arrays.3, 0.0, n),
            slot_kinds: filled(arrays.4, 0, n),
            kicks: arrays.5,
            nonfinite_wind: AtomicU64::new(0),
        })
    }

    /// The same field with `wind` as its wind source.
    pub fn with_wind(mut self, wind: impl WindSource + 'static) -> Self {
        self.wind.set_air(wind);
        self
    }

    /// Replaces the wind source (takes effect at the next step; petals keep their drift).
    pub fn set_wind(&mut self, wind: impl WindSource + 'static) {
        self.wind.set_air(wind);
    }

    /// Replaces the wind source with a shared one (the same `Arc` a debug view or another
    /// field samples).
    pub fn set_shared_wind(&mut self, wind: Arc<dyn WindSource>) {
        self.wind.set_shared_air(wind);
    }

    /// The same field with `current` as the water's current: petals of kinds whose
    /// [`super::PetalKind::medium`] is water are carried by it, not by the air's wind
    /// (still water by default).
    pub fn with_current(mut self, current: impl WindSource + 'static) -> Self {
        self.wind.set_water(current);
        self
    }

    /// Replaces the water's current (see [`PetalField::with_current`]).
    pub fn set_current(&mut self, current: impl WindSource + 'static) {
        self.wind.set_water(current);
    }

    /// The water's current the water kinds are carried by.
    pub fn current(&self) -> &Arc<dyn WindSource> {
        self.wind.water()
    }

    /// The wind source the field samples, e.g. to sample the same wind for other effects
    /// (`field.wind().sample(&positions, field.time(), &mut out)`). Clones of the field share
    /// it.
    pub fn wind(&self) -> &Arc<dyn WindSource> {
        self.wind.air()
    }

    /// Changes an emitter's spawn rate (petals per second, finite, ≥ 0).
    pub fn set_spawn_rate(&mut self, emitter: EmitterId, rate: f32) -> Result<(), RuntimeError> {
        if !(rate.is_finite() && rate >= 0.0) {
            return Err(RuntimeError::InvalidSpawnRate { emitter, rate });
        }
        self.emitter_state_mut(emitter)?.spawn_rate = rate;
        self.config.emitters[emitter.index()].spawn_rate = rate;
        Ok(())
    }

    /// Frees every slot and rewinds time and spawn counters to zero: the field then replays
    /// exactly what it did after [`PetalField::new`] (given the same wind and steps).
    /// Emitter settings changed since (spawn rates, areas, soft caps, budgets) are kept.
    pub fn reset(&mut self) {
        self.clock.reset();
        self.born.fill(0.0);
        self.slot_kinds.fill(0);
        self.kicks.clear();
        self.petals.clear();
        self.phases.fill(Life::Free);
        self.spawn_counts.fill(0);
        self.instances.fill(HIDDEN);
        for e in &mut self.emitters {
            e.cursor = 0;
            e.owed = 0.0;
        }
        self.nonfinite_wind.store(0, Ordering::Relaxed);
    }

    /// Advances the field by `dt` seconds (one frame).
    ///
    /// `dt` = 0 does nothing (a paused game or a zero time scale); a `dt` that is negative,
    /// NaN or infinite is [`RuntimeError::InvalidTimeStep`] and leaves the field untouched.
    ///
    /// With [`TimeStepping::Fixed`](super::TimeStepping::Fixed) (the default) the field runs
    /// in sub-steps of exactly `max_substep` seconds (1/60 s by default) from an
    /// accumulator: `dt` is added to the pending time, each whole sub-step in it is run and
    /// the remainder waits for the next call ([`PetalField::pending_time`]). Contract: as long as no call has more than
    /// `max_substeps` whole sub-steps pending, the state after a sequence of calls depends
    /// only on the number of sub-steps run, ⌊Σ dt / max_substep⌋ (summed in f64), so 600
    /// frames of 1/60 s and 300 of 1/30 s end bit-identical, whatever the thread count.
    /// The instances then lag the sum of the `dt`s by less than one sub-step.
    ///
    /// With [`TimeStepping::PerFrame`](super::TimeStepping::PerFrame) a frame is split into
    /// ⌈dt / max_substep⌉ equal sub-steps instead and nothing stays pending.
    ///
    /// Stalls: a call owing more than `max_substeps` sub-steps (a window drag, a breakpoint)
    /// runs `max_substeps` equal, longer sub-steps covering all the time owed, so a stall
    /// costs at most `max_substeps` kernel passes and never replays as a burst of catch-up
    /// frames. Long sub-steps cannot blow up because nothing in the update is a feedback
    /// integration: the motion is a table lookup (exact at any step), the wind displacement
    /// is the explicit integral of a bounded velocity that does not depend on the petal's own
    /// velocity, and landing clamps y to the ground. What a long sub-step loses is accuracy:
    /// the wind path and the landing instant are resolved at the sub-step. Time is never
    /// dropped (no clamping of dt).
    pub fn step(&mut self, dt: f32) -> Result<(), RuntimeError> {
        self.step_with(dt, Kernel::Fast)
    }

    /// [`PetalField::step`] with the kernel `kernel` (the tests run the scalar one beside
    /// the fast one).
    pub(crate) fn step_with(&mut self, dt: f32, kernel: Kernel) -> Result<(), RuntimeError> {
        let steps = self.clock.advance(dt)?;
        for k in 0..steps.count {
            let (now, index) = (steps.time(k), steps.start_index + k as u64);
            self.spawn(steps.h, now);
            self.apply_kicks(steps.h);
            self.advance(kernel, steps.h, now, index);
            if self.config.pickup_speed.is_some() {
                self.launch_lifted();
            }
        }
        Ok(())
    }

    /// Runs the field for at least `duration` seconds before it is first shown, so that the
    /// air and the ground are already full (a storm prewarmed through one
    /// [`FieldConfig::petal_lifetime`] is in its steady state from the first frame).
    ///
    /// The contract: this is exactly ⌈duration / frame⌉ calls of
    /// [`PetalField::step`]`(frame)`, so the instances are bit-identical to a caller's own
    /// loop of those steps (and, like any step, independent of the thread count). The frame
    /// length is the cost/accuracy dial: each frame costs at most `max_substeps` kernel
    /// passes, so frames longer than `max_substep · max_substeps` (8/60 s by default) make a
    /// long prewarm cheaper at the price of coarser sub-steps (see [`PetalField::step`] for
    /// why that stays stable). Returns the number of frames run; 0 for a zero duration.
    ///
    /// # Errors
    /// [`RuntimeError::InvalidParameter`] for a negative or non-finite `duration` or one that
    /// needs more than `u32::MAX` frames, [`RuntimeError::InvalidTimeStep`] for a `frame`
    /// that is not finite and > 0. On an error the field is untouched.
    pub fn prewarm(&mut self, duration: f32, frame: f32) -> Result<u32, RuntimeError> {
        let frames = PetalField::prewarm_frames(duration, frame)?;
        for _ in 0..frames {
            self.step(frame)?;
        }
        Ok(frames)
    }

    /// The number of frames [`PetalField::prewarm`] runs for `duration` in frames of
    /// `frame` seconds, ⌈duration / frame⌉, for other steppers of the same field (the GPU
    /// update) to prewarm through exactly the same frames.
    ///
    /// # Errors
    /// As [`PetalField::prewarm`]: [`RuntimeError::InvalidTimeStep`] for a `frame` that is
    /// not finite and > 0, [`RuntimeError::InvalidParameter`] for a negative or non-finite
    /// `duration` or one that needs more than `u32::MAX` frames.
    pub fn prewarm_frames(duration: f32, frame: f32) -> Result<u32, RuntimeError> {
        if !(frame.is_finite() && frame > 0.0) {
            return Err(RuntimeError::InvalidTimeStep(frame));
        }
        let frames = (f64::from(duration) / f64::from(frame)).ceil();
        if !(duration.is_finite() && duration >= 0.0 && frames <= f64::from(u32::MAX)) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "prewarm duration",
                duration,
                "finite, >= 0 s and at most u32::MAX frames",
            )));
        }
        Ok(frames as u32)
    }

    /// Releases the petals owed by each emitter for a sub-step of `h` seconds starting at
    /// field time `now`.
    fn spawn(&mut self, h: f32, now: f64) {
        for e in 0..self.emitters.len() {
            let state = &mut self.emitters[e];
            state.owed += state.spawn_rate as f64 * h as f64;
            if state.owed < 1.0 {
                continue;
            }
            // Room under the soft cap (counted once per sub-step, only when a cap is set).
            let mut room = match state.soft_cap {
                None => u32::MAX,
                Some(cap) => {
                    let range = state.start as usize..(state.start + state.count) as usize;
                    let alive = self.phases[range]
                        .iter()
                        .filter(|&&p| p != Life::Free)
                        .count() as u32;
                    cap.saturating_sub(alive)
                }
            };
            while self.emitters[e].owed >= 1.0 {
                let state = &self.emitters[e];
                let free = if room == 0 {
                    None
                } else {
                    (0..SPAWN_PROBE.min(state.count)).find_map(|k| {
                        let rel = (state.cursor + k) % state.count;
                        let slot = (state.start + rel) as usize;
                        (self.phases[slot] == Life::Free).then_some(rel)
                    })
                };
                let Some(rel) = free else {
                    // Budget or soft cap full (near the cursor): drop what is owed beyond
                    // one petal so a long blockage never turns into a burst.
                    let state = &mut self.emitters[e];
                    state.owed = state.owed.min(1.0);
                    break;
                };
                let slot = self.emitters[e].start + rel;
                let area = self.emitters[e].area;
                self.spawn_one(e, slot, &area, None, Vec3::ZERO, now);
                room -= 1;
                let state = &mut self.emitters[e];
                state.cursor = (rel + 1) % state.count;
                state.owed -= 1.0;
            }
        }
    }

    /// Initialises free slot `slot` as a new petal of emitter `e`, released in `area` at
    /// field time `now`, of `kind` (or one drawn from the emitter's mix), thrown with
    /// `velocity` (m/s).
    fn spawn_one(
        &mut self,
        e: usize,
        slot: u32,
        area: &EmitterArea,
        kind: Option<PetalKindId>,
        velocity: Vec3,
        now: f64,
    ) {
        let i = slot as usize;
        let count = self.spawn_counts[i];
        self.spawn_counts[i] = count.wrapping_add(1);
        let mut rng = SpawnRng::new(self.config.seed, slot, count);
        let emitter = &self.emitters[e];
        let release = area.sample(&mut rng, self.world.floor);
        let drawn = emitter.pick_kind(rng.unit());
        let kind_id = kind.unwrap_or(drawn);
        let kind = &self.library.kinds()[kind_id.index()];
        let pick = ((rng.unit() * kind.clip_count as f32) as u32).min(kind.clip_count - 1);
        let clip_index = kind.first_clip + pick;
        let size = 1.0 + emitter.size_jitter * (2.0 * rng.unit() - 1.0);
        let (yaw_sin_half, yaw_cos_half) = (std::f32::consts::PI * rng.unit()).sin_cos();
        let clip = &self.library.clips[clip_index as usize];
        // Start offset: anywhere in the clip if one play descends less than the release
        // height (the clip will loop anyway); otherwise early enough that the rest of the
        // clip still covers the release height (assuming a roughly steady descent), so a
        // trajectory that ends in a landing is not cut at its loop seam.
        let drop = -clip.loop_offset.y * size;
        let span = if drop > release.y {
            clip.duration * (1.0 - release.y / drop)
        } else {
            clip.duration
        };
        let t0 = (rng.unit() * span).min(clip.duration * (1.0 - f32::EPSILON));
        let (offset, rotation) = self.library.pose(clip, t0);
        let mut placement = Placement {
            base: glam::Vec3::ZERO,
            yaw_sin_half,
            yaw_cos_half,
            timer: 0.0,
        };
        placement.base = release - placement.yaw_rotate(offset * size);
        let rate = 1.0 / size.sqrt();
        // Mean descent speed of this petal's motion: lengths scale by s, times by √s.
        let descent = drop * rate / clip.duration;
        self.petals.set_cursor(
            i,
            &Cursor {
                clip: clip_index,
                t: t0,
                rate,
                size,
            },
        );
        self.instances[i] = Instance {
            position: release.to_array(),
            scale: kind.length * size,
            rotation: (placement.yaw() * rotation).to_array(),
            tint: kind.tint,
        };
        self.petals.set_placement(i, &placement);
        self.petals.set_hold(i, &WindHold::STALE);
        self.phases[i] = Life::Falling;
        self.born[i] = now;
        self.slot_kinds[i] = kind_id.index() as u32;
        if velocity != Vec3::ZERO {
            self.push_kick(Kick::new(slot, count.wrapping_add(1), velocity, descent));
        }
    }

    /// Runs `kernel` over all petals for the sub-step of `h` seconds from field time `time`,
    /// the `substep`-th, in parallel chunks on the current rayon pool.
    fn advance(&mut self, kernel: Kernel, h: f32, time: f64, substep: u64) {
        let noise = self.config.orientation_noise;
        let step = SubStep {
            library: &self.library,
            wind: self.wind.get(Medium::Air),
            current: (self
                .library
                .kinds()
                .iter()
                .any(|k| k.medium == Medium::Water))
            .then(|| self.wind.get(Medium::Water)),
            contact: ContactRules {
                world: &self.world,
                rest_cos: self.config.max_rest_slope.cos(),
                pickup_speed2: self.config.pickup_speed.map_or(f32::INFINITY, |u| u * u),
            },
            time,
            h,
            substep,
            wind_refresh: self.config.wind_refresh_interval,
            rest_duration: self.config.rest_duration,
            fade_duration: self.config.fade_duration,
            max_flight_time: self.config.max_flight_time,
            noise_max_angle: noise.max_angle,
            noise_reference_speed: noise.reference_speed,
            nonfinite_wind: &self.nonfinite_wind,
        };
        // The chunk length is whole quads: chunk k's slots are exactly its quads' lanes (the
        // last quad of the last chunk padded with lanes past the field).
        let len = chunk_len(self.phases.len(), rayon::current_num_threads());
        self.petals
            .quads_mut()
            .par_chunks_mut(len / LANES)
            .zip(self.phases.par_chunks_mut(len))
            .zip(self.instances.par_chunks_mut(len))
            .enumerate()
            .for_each(|(k, ((quads, phases), instances))| {
                let chunk = Chunk {
                    first: k * len,
                    quads,
                    phases,
                    instances,
                };
                kernel.advance_chunk(&step, chunk)
            });
        self.world.changed = false;
    }

    /// One record per slot, contiguous, ready to upload as an instance buffer.
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// Number of slots (the sum of the emitters' budgets).
    pub fn capacity(&self) -> usize {
        self.instances.len()
    }

    /// Number of petals alive (airborne, resting or fading). Counts over all slots: O(N).
    pub fn alive(&self) -> usize {
        self.phases.iter().filter(|&&p| p != Life::Free).count()
    }

    /// Number of petals airborne. Counts over all slots: O(N).
    pub fn airborne(&self) -> usize {
        self.phases.iter().filter(|&&p| p == Life::Falling).count()
    }

    /// Total spawns so far over all slots (including the first spawn of each).
    pub fn spawned(&self) -> u64 {
        self.spawn_counts.iter().map(|&c| c as u64).sum()
    }

    /// Field time, seconds since creation or the last [`PetalField::reset`]: the time the
    /// instances show (the sum of the `dt`s given to [`PetalField::step`], less
    /// [`PetalField::pending_time`]).
    pub fn time(&self) -> f64 {
        self.clock.time()
    }

    /// Frame time received but not simulated yet, seconds: under
    /// [`TimeStepping::Fixed`](super::TimeStepping::Fixed), less than one sub-step; 0 under
    /// [`TimeStepping::PerFrame`](super::TimeStepping::PerFrame).
    pub fn pending_time(&self) -> f64 {
        self.clock.pending_time()
    }

    /// How many wind samples were NaN or infinite and were treated as still air (0 for a
    /// well-behaved wind source).
    pub fn nonfinite_wind_samples(&self) -> u64 {
        self.nonfinite_wind.load(Ordering::Relaxed)
    }

    /// The config as it stands: the one the field was built from with every later change
    /// (spawn rates, areas, soft caps, budgets, added emitters) applied.
    pub fn config(&self) -> &FieldConfig {
        &self.config
    }

    /// The motion library the petals play.
    pub fn motions(&self) -> &MotionLibrary {
        &self.library
    }
}

impl std::fmt::Debug for PetalField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PetalField")
            .field("capacity", &self.capacity())
            .field("time", &self.clock.time())
            .field("emitters", &self.emitters.len())
            .field("motions", &self.library.motion_count())
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::emitter::{EmitterArea, EmitterConfig};
    use glam::Vec3;

    #[test]
    fn chunks_are_whole_batches_about_four_per_thread() {
        for slots in [1, 100, 1000, 10_000, 21_000, 100_000, 1_000_000] {
            for threads in [0, 1, 2, 3, 8, 64] {
                let len = chunk_len(slots, threads);
                assert!((MIN_CHUNK..=MAX_CHUNK).contains(&len), "{slots} {threads}");
                assert_eq!(len % BATCH, 0);
                let (tasks, wanted) = (slots.div_ceil(len), 4 * threads.max(1));
                // Four tasks per thread unless a bound holds (the smallest chunk gives fewer,
                // the largest more); rounding up to whole batches (≤ 1/8 of a chunk) can
                // only lose a few.
                if len > MIN_CHUNK && len < MAX_CHUNK {
                    assert!(
                        tasks <= wanted && 9 * tasks >= 8 * wanted,
                        "{slots} {threads}"
                    );
                }
            }
        }
        // 10 000 petals on two threads: eight tasks (three with one fixed 4096-slot size).
        assert_eq!(10_000usize.div_ceil(chunk_len(10_000, 2)), 8);
        assert_eq!(chunk_len(1_000_000, 2), MAX_CHUNK);
    }

    #[test]
    fn a_library_without_kinds_is_its_own_error_not_an_unknown_kind() {
        let area = EmitterArea::Disk {
            center: Vec3::new(0.0, HEIGHT, 0.0),
            radius: 1.0,
        };
        let config = FieldConfig::new(
            0,
            vec![EmitterConfig::new(area, 1.0, 10, MotionLibrary::DEMO_PETAL)],
        );
        let err = PetalField::new(config, MotionLibrary::new(60.0).unwrap()).unwrap_err();
        assert_eq!(err, RuntimeError::EmptyLibrary);
        assert_eq!(err.to_string(), "the motion library has no petal kinds");
    }

    /// Release height of the test storms, m.
    const HEIGHT: f32 = 3.0;
    /// Mean descent speed of the demo library's "petal" preset (0.8–1.2 m/s), m/s.
    const DEMO_DESCENT: f32 = 1.0;
    /// Budget of the test storms.
    const BUDGET: usize = 2000;
    /// Frames per second of the test loops.
    const FPS: f32 = 30.0;

    /// The longest fall of the demo petal from [`HEIGHT`]: its slowest motion (0.8 m/s) at
    /// the smallest size factor (1 − 0.15), whose descent speed goes as √s (Froude
    /// similarity, see [`PetalField`]).
    fn longest_fall() -> f32 {
        HEIGHT / (0.8 * (1.0f32 - 0.15).sqrt())
    }

    fn default_timings() -> FieldConfig {
        FieldConfig::new(0, Vec::new())
    }

    fn storm(rate: f32, seed: u64) -> PetalField {
        let area = EmitterArea::Disk {
            center: Vec3::new(0.0, HEIGHT, 0.0),
            radius: 2.0,
        };
        let emitter = EmitterConfig::new(area, rate, BUDGET, MotionLibrary::DEMO_PETAL);
        PetalField::new(
            FieldConfig::new(seed, vec![emitter]),
            MotionLibrary::demo(16, 5),
        )
        .unwrap()
    }

    /// Steps `seconds` in frames of 1/FPS and returns the mean live count, checking that it
    /// never exceeds the budget.
    fn mean_alive(field: &mut PetalField, seconds: f32) -> f64 {
        let frames = (seconds * FPS) as usize;
        let mut sum = 0;
        for _ in 0..frames {
            field.step(1.0 / FPS).unwrap();
            assert!(field.alive() <= field.capacity());
            sum += field.alive();
        }
        sum as f64 / frames as f64
    }

    #[test]
    fn spawn_rates_from_lifetimes_fill_the_budget_as_littles_law_says() {
        let config = default_timings();
        let mean_lifetime = config.petal_lifetime(HEIGHT / DEMO_DESCENT).unwrap();
        let longest_lifetime = config.petal_lifetime(longest_fall()).unwrap();
        let at_mean = config
            .steady_spawn_rate(BUDGET, HEIGHT / DEMO_DESCENT)
            .unwrap();
        let at_longest = config.steady_spawn_rate(BUDGET, longest_fall()).unwrap();
        assert!((at_mean - BUDGET as f32 / 6.0).abs() < 1e-3, "{at_mean}");
        for rate in [0.5 * at_mean, at_longest, at_mean, 2.0 * at_mean] {
            let mut field = storm(rate, 9);
            // Three lifetimes to settle, then the mean over one more.
            mean_alive(&mut field, 3.0 * longest_lifetime);
            let spawned = field.spawned();
            let alive = mean_alive(&mut field, longest_lifetime);
            if rate <= at_longest {
                // Every slot is free again when the round-robin comes back to it: no spawn
                // is dropped, and petals alive = rate × mean lifetime.
                let expected_spawns = f64::from(rate * longest_lifetime);
                let spawns = (field.spawned() - spawned) as f64;
                assert!((spawns - expected_spawns).abs() < 2.0, "{spawns} spawns");
                let expected = f64::from(rate * mean_lifetime);
                assert!(
                    (alive - expected).abs() < 0.05 * expected,
                    "rate {rate}: {alive} alive, {expected} expected"
                );
            } else {
                // Above it the budget caps the storm.
                assert!(alive <= BUDGET as f64, "rate {rate}: {alive}");
            }
        }
    }

    #[test]
    fn a_lifetime_is_fall_rest_and_fade_and_a_long_flight_is_cut() {
        let mut config = default_timings();
        config.max_flight_time = 10.0;
        assert_eq!(config.petal_lifetime(4.0), Ok(7.0));
        assert_eq!(config.petal_lifetime(0.0), Ok(3.0));
        // Faded out in the air at 10 s, no rest.
        assert_eq!(config.petal_lifetime(25.0), Ok(11.0));
        for bad in [-1.0, f32::NAN, f32::INFINITY] {
            assert!(config.petal_lifetime(bad).is_err());
        }
        config.fade_duration = 0.0;
        assert!(config.steady_spawn_rate(10, 1.0).is_err());
    }

    #[test]
    fn a_prewarm_is_its_steps_and_leaves_a_steady_storm() {
        let config = default_timings();
        let rate = config.steady_spawn_rate(BUDGET, longest_fall()).unwrap();
        let lifetime = config.petal_lifetime(longest_fall()).unwrap();
        let mut warm = storm(rate, 4);
        let frames = warm.prewarm(lifetime, 0.5).unwrap();
        assert_eq!(frames, (lifetime / 0.5).ceil() as u32);
        let mut looped = storm(rate, 4);
        for _ in 0..frames {
            looped.step(0.5).unwrap();
        }
        assert_eq!(warm.instances(), looped.instances());
        assert_eq!(warm.time(), looped.time());
        // Steady from the first frame: every petal of the first frames has gone, so the live
        // count right after the prewarm is within a few per cent of the mean that follows.
        let first = warm.alive() as f64;
        let later = mean_alive(&mut warm, lifetime);
        assert!((first - later).abs() < 0.05 * later, "{first} then {later}");
    }

    #[test]
    fn a_bad_prewarm_is_an_error_and_changes_nothing() {
        let mut field = storm(50.0, 1);
        assert_eq!(field.prewarm(0.0, 0.5), Ok(0));
        for (duration, frame) in [
            (-1.0, 0.5),
            (f32::NAN, 0.5),
            (f32::INFINITY, 0.5),
            (1.0, 0.0),
            (1.0, f32::NAN),
            (1.0e30, 1.0e-30),
        ] {
            assert!(field.prewarm(duration, frame).is_err());
        }
        assert_eq!(field.time(), 0.0);
        assert_eq!(field.alive(), 0);
    }
}
