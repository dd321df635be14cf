//! The per-frame kernel: advance every petal of a chunk by one sub-step.
//!
//! Each petal is updated from its own state, its own slot index and the wind at its own
//! position only, so the result does not depend on how petals are split into chunks or
//! threads.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec3;

use super::contact::{self, ContactRules};
use super::fluid;
use super::instance::Instance;
use super::motion_library::MotionLibrary;
use super::state::{phase, Cursor, Placement, WindHold, HIDDEN};
use super::tilt::{gust_tilt, tilt_quat};
use crate::wind::{WindSample, WindSource};

/// Petals per wind-sampling batch (stack buffers of positions and samples, ~9 KiB).
pub(crate) const BATCH: usize = 256;

/// Everything the kernel needs that is the same for every petal in a sub-step.
pub(crate) struct SubStep<'a> {
    pub(crate) library: &'a MotionLibrary,
    pub(crate) wind: &'a dyn WindSource,
    /// The water's current, for the petals of water kinds; `None` if the library has none.
    pub(crate) current: Option<&'a dyn WindSource>,
    /// Ground, colliders, rest slope and pick-up speed.
    pub(crate) contact: ContactRules<'a>,
    /// Field time at the start of the sub-step, seconds.
    pub(crate) time: f64,
    /// Sub-step length, seconds (> 0, finite).
    pub(crate) h: f32,
    /// Index of this sub-step since creation or reset (staggers the wind refresh).
    pub(crate) substep: u64,
    /// A petal re-samples the wind every this many sub-steps (≥ 1).
    pub(crate) wind_refresh: u32,
    pub(crate) rest_duration: f32,
    pub(crate) fade_duration: f32,
    pub(crate) max_flight_time: f32,
    /// W of eq 5.11, radians.
    pub(crate) noise_max_angle: f32,
    /// Reference gust speed of the noise, m/s.
    pub(crate) noise_reference_speed: f32,
    /// Count of non-finite wind samples seen (treated as still air).
    pub(crate) nonfinite_wind: &'a AtomicU64,
}

/// The mutable streams of one chunk (all slices the same length), starting at slot `first`.
pub(crate) struct Chunk<'a> {
    pub(crate) first: usize,
    pub(crate) cursors: &'a mut [Cursor],
    pub(crate) placements: &'a mut [Placement],
    pub(crate) phases: &'a mut [u8],
    pub(crate) holds: &'a mut [WindHold],
    pub(crate) instances: &'a mut [Instance],
}

/// Advances one chunk of petals by `step.h`, in batches of [`BATCH`].
pub(crate) fn advance_chunk(step: &SubStep<'_>, chunk: Chunk<'_>) {
    let len = chunk.phases.len();
    let mut start = 0;
    while start < len {
        let end = (start + BATCH).min(len);
        advance_batch(
            step,
            Chunk {
                first: chunk.first + start,
                cursors: &mut chunk.cursors[start..end],
                placements: &mut chunk.placements[start..end],
                phases: &mut chunk.phases[start..end],
                holds: &mut chunk.holds[start..end],
                instances: &mut chunk.instances[start..end],
            },
        );
        start = end;
    }
}

/// Which slots re-sample the wind in this sub-step: slot i when (i + substep) is a
/// multiple of the refresh interval (staggered, so each sub-step samples an even share), or
/// at once when its hold is stale (just spawned). Walks the slots of a batch in order
/// without a division per petal.
#[derive(Clone, Copy)]
pub(crate) struct RefreshClock {
    phase: u32,
    interval: u32,
}

impl RefreshClock {
    pub(crate) fn new(step: &SubStep<'_>, first: usize) -> Self {
        let interval = step.wind_refresh;
        RefreshClock {
            phase: ((first as u64 + step.substep) % interval as u64) as u32,
            interval,
        }
    }

    /// Whether the current slot is due, then moves to the next slot.
    #[inline]
    pub(crate) fn tick(&mut self, hold: &WindHold) -> bool {
        let due = self.phase == 0 || hold.is_stale();
        self.phase += 1;
        if self.phase == self.interval {
            self.phase = 0;
        }
        due
    }
}

fn advance_batch(step: &SubStep<'_>, b: Chunk<'_>) {
    // Gather the positions of airborne petals due a wind refresh; sample them in one call.
    let mut positions = [Vec3::ZERO; BATCH];
    let mut due = 0;
    let mut clock = RefreshClock::new(step, b.first);
    // Branch-free compaction: every position is read and written at the end of the list,
    // which only advances for a due petal. The dense, in-order reads let the hardware
    // prefetcher stream the instance buffer (a sparse read of every 4th one stalled on it).
    for ((&life, hold), inst) in b.phases.iter().zip(b.holds.iter()).zip(b.instances.iter()) {
        let take = clock.tick(hold) & contact::wants_wind(step, life);
        positions[due.min(BATCH - 1)] = Vec3::from_array(inst.position);
        due += take as usize;
    }
    let mut wind = [WindSample::default(); BATCH];
    if due > 0 {
        fluid::sample_batch(step, &b, &positions[..due], &mut wind[..due]);
    }

    let mut next_wind = 0;
    let mut nonfinite = 0u64;
    let mut clock = RefreshClock::new(step, b.first);
    for ((((cursor, placement), life), hold), inst) in b
        .cursors
        .iter_mut()
        .zip(b.placements.iter_mut())
        .zip(b.phases.iter_mut())
        .zip(b.holds.iter_mut())
        .zip(b.instances.iter_mut())
    {
        let refresh_due = clock.tick(hold);
        match *life {
            phase::FALLING => {
                if refresh_due {
                    let mut sample = wind[next_wind];
                    next_wind += 1;
                    if !(sample.velocity.is_finite() && sample.gust.is_finite()) {
                        nonfinite += 1;
                        sample = WindSample::default();
                    }
                    *hold = refresh(step, sample);
                }
                fly(step, cursor, placement, life, hold, inst);
            }
            phase::RESTING => {
                let gust = (refresh_due && step.contact.pickup()).then(|| {
                    next_wind += 1;
                    wind[next_wind - 1]
                });
                if contact::unsettle(step, gust, cursor, placement, life, hold, inst) {
                    continue;
                }
                placement.timer += step.h;
                if placement.timer >= step.rest_duration {
                    *life = phase::FADING;
                    placement.timer -= step.rest_duration;
                }
            }
            phase::FADING => {
                contact::keep_out(step, inst);
                placement.timer += step.h;
                if placement.timer >= step.fade_duration {
                    *life = phase::DEAD;
                    placement.timer = 0.0;
                    *inst = HIDDEN;
                } else {
                    let kind = step.library.clips[cursor.clip as usize].kind as usize;
                    let alpha = step.library.kinds()[kind].tint[3];
                    inst.tint[3] = alpha * (1.0 - placement.timer / step.fade_duration);
                }
            }
            _ => {}
        }
    }
    if nonfinite > 0 {
        step.nonfinite_wind.fetch_add(nonfinite, Ordering::Relaxed);
    }
}

/// The wind a petal holds until its next refresh: the velocity it is carried with and the
/// eq 5.11 tilt (W·tanh(|u′|/u_ref) about up × u′, as [`crate::wind::orientation_perturbation`]
/// defines it; computed with the short forms of [`super::tilt`]).
#[inline]
fn refresh(step: &SubStep<'_>, sample: WindSample) -> WindHold {
    let tilt = if step.noise_max_angle > 0.0 {
        gust_tilt(
            sample.gust,
            step.noise_reference_speed,
            step.noise_max_angle,
        )
    } else {
        [0.0, 0.0, 1.0]
    };
    WindHold {
        velocity: sample.velocity,
        tilt,
    }
}

/// One airborne petal: wind displacement (thesis §5.3), motion playback, orientation noise,
/// landing and the flight-time limit.
#[inline]
fn fly(
    step: &SubStep<'_>,
    cursor: &mut Cursor,
    placement: &mut Placement,
    life: &mut u8,
    hold: &WindHold,
    inst: &mut Instance,
) {
    let h = step.h;
    // p₁ − p₀ = u(p₀, t₀) δt + (f(t₀ + δt) − f(t₀)): explicit in the wind, exact in f.
    placement.base += hold.velocity * h;

    let clip = &step.library.clips[cursor.clip as usize];
    cursor.t += h * cursor.rate;
    if cursor.t >= clip.duration {
        // Past the end of the clip: keep playing it from the start, moved on by its net
        // displacement so the position stays continuous.
        let loops = (cursor.t / clip.duration).floor();
        cursor.t -= loops * clip.duration;
        if !(cursor.t >= 0.0 && cursor.t < clip.duration) {
            cursor.t = 0.0; // f32 rounding at the boundary
        }
        placement.base += placement.yaw_rotate(clip.loop_offset * (cursor.size * loops));
    }
    let (offset, motion_rotation) = step.library.pose(clip, cursor.t);
    let mut position = placement.base + placement.yaw_rotate(offset * cursor.size);
    let yaw = placement.yaw();
    let mut rotation = tilt_quat(hold.tilt) * (yaw * motion_rotation);

    placement.timer += h;
    if let Some(rest) = contact::land(&step.contact, &mut position, &mut placement.base, yaw) {
        // Landed: lie along the surface (rest frame is flat by definition), keeping the yaw.
        rotation = rest;
        *life = phase::RESTING;
        placement.timer = 0.0;
    } else if placement.timer >= step.max_flight_time {
        *life = phase::FADING;
        placement.timer = 0.0;
    }
    inst.position = position.to_array();
    inst.rotation = rotation.to_array();
}
