//! The kernel's specification: one sub-step of one petal, in plain sequential code.
//!
//! Per slot, given its phase:
//!
//! - **wind**: a petal that samples the wind (airborne, or resting when pick-up is on)
//!   does so when its refresh is due by the staggered clock ([`SubStep::refresh_due`]) or
//!   its hold is stale (just spawned or dropped); it samples its own medium's source
//!   ([`fluid::source_of`]) at its position, the height measured from the ground under it
//!   ([`fluid::wind_floor`]). A sample that is not finite counts as still air (and is
//!   counted).
//! - **falling** ([`fall`]): the new sample, if any, becomes its hold (velocity and eq 5.11
//!   tilt); the held wind carries its base, p₁ − p₀ = u(p₀, t₀) δt + (f(t₀ + δt) − f(t₀))
//!   (explicit in the wind, exact in the motion f); the motion clock runs at 1/√s and loops
//!   ([`loop_clip`]); the pose is looked up ([`pose_lerp`]) and turned into
//!   the world pose ([`super::pose`]); a petal low enough to touch anything is handed to
//!   [`contact::land`] ([`land_near`]), and a flight longer than `max_flight_time` starts
//!   fading ([`time_out`]).
//! - **resting** ([`rest`]): lifted by its sample, pushed or dropped by a changed world
//!   ([`contact::unsettle`]), else its rest clock runs and may start the fade.
//! - **fading** ([`fade`]): kept out of colliders, its alpha ramped down, freed at the end.
//!
//! The fast kernel ([`super::fast`]) computes the same thing a lane group at a time (the
//! hold of [`hold_from`] and the pose of [`fall`] lane-wide, with the same formulas) and
//! calls the rare-path functions here ([`rest`], [`fade`], [`land_near`], [`time_out`],
//! [`loop_clip`]) as they are; the tests hold the two to the same bits.

use std::sync::atomic::Ordering;

use glam::Vec3;

use super::contact;
use super::fluid;
use super::lanes::LANES;
use super::life::Life;
use super::pose::{pose_lerp, world_position, world_rotation};
use super::state::{Cursor, Placement, WindHold, HIDDEN};
use super::tilt::gust_tilt;
use super::{Chunk, SubStep};
use crate::runtime::instance::Instance;
use crate::runtime::motion_library::Clip;
use crate::wind::WindSample;

/// Advances one chunk of petals by `step.h`, one petal at a time.
pub(crate) fn advance_chunk(step: &SubStep<'_>, chunk: Chunk<'_>) {
    let mut nonfinite = 0u64;
    let each = chunk.phases.iter_mut().zip(chunk.instances.iter_mut());
    for (i, (life, inst)) in each.enumerate() {
        let (quad, j) = (&mut chunk.quads[i / LANES], i % LANES);
        let (mut cursor, mut placement, mut hold) =
            (quad.cursor(j), quad.placement(j), quad.hold(j));
        let slot = chunk.first + i;
        let petal = (&mut cursor, &mut placement, &mut hold);
        nonfinite += advance_petal(step, slot, life, petal, inst) as u64;
        quad.set_cursor(j, &cursor);
        quad.set_placement(j, &placement);
        quad.set_hold(j, &hold);
    }
    if nonfinite > 0 {
        step.nonfinite_wind.fetch_add(nonfinite, Ordering::Relaxed);
    }
}

/// One sub-step of the petal in slot `slot`: phase `life`, state `(cursor, placement,
/// hold)`, instance `inst`. Returns whether its wind sample was not finite.
pub(crate) fn advance_petal(
    step: &SubStep<'_>,
    slot: usize,
    life: &mut Life,
    (cursor, placement, hold): (&mut Cursor, &mut Placement, &mut WindHold),
    inst: &mut Instance,
) -> bool {
    let samples = contact::wants_wind(contact::wind_phases(step), *life);
    let due = samples && (step.refresh_due(slot) || hold.is_stale());
    let (sample, nonfinite) = if due {
        let (s, bad) = sample_wind(step, *life, cursor.clip, inst);
        (Some(s), bad)
    } else {
        (None, false)
    };
    match *life {
        Life::Falling => {
            if let Some(s) = sample {
                *hold = hold_from(step, s);
            }
            fall(step, cursor, placement, life, hold, inst);
        }
        Life::Resting => rest(step, sample, cursor, placement, life, hold, inst),
        Life::Fading => fade(step, cursor, placement, life, inst),
        Life::Free | Life::Lifted => {}
    }
    nonfinite
}

/// The wind at the petal shown by `inst` (phase `life`, playing clip `clip`), from its
/// medium's source, and whether the source gave a non-finite sample (replaced by still
/// air).
fn sample_wind(step: &SubStep<'_>, life: Life, clip: u32, inst: &Instance) -> (WindSample, bool) {
    let position = [Vec3::from_array(inst.position)];
    let mut ground = [0.0f32];
    step.contact.world.ground_heights(&position, &mut ground);
    let floor = [fluid::wind_floor(step, life, inst.scale, ground[0])];
    let mut out = [WindSample::default()];
    fluid::source_of(step, clip).sample_over_ground(&position, &floor, step.time, &mut out);
    let s = out[0];
    if s.velocity.is_finite() && s.gust.is_finite() {
        (s, false)
    } else {
        (WindSample::default(), true)
    }
}

/// The hold made from a (finite) wind sample: the velocity the petal is carried with and
/// the eq 5.11 tilt (W·tanh(|u′|/u_ref) about up × u′, as
/// [`crate::wind::orientation_perturbation`] defines it, in the short forms of
/// [`super::tilt`]); no tilt when the noise is off.
#[inline]
pub(crate) fn hold_from(step: &SubStep<'_>, sample: WindSample) -> WindHold {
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

/// An airborne petal's sub-step: carried by its held wind, its motion played on, its
/// world pose written to `inst`; landed on whatever it reached, or timed out.
fn fall(
    step: &SubStep<'_>,
    cursor: &mut Cursor,
    placement: &mut Placement,
    life: &mut Life,
    hold: &WindHold,
    inst: &mut Instance,
) {
    let h = step.h;
    let clip = &step.library.clips[cursor.clip as usize];
    cursor.t += h * cursor.rate;
    placement.timer += h;
    placement.base += hold.velocity * h;
    if cursor.t >= clip.duration {
        loop_clip(clip, cursor, placement);
    }
    let (offset, rotation) = pose_lerp(step.library, clip, cursor.t);
    let yaw = (placement.yaw_sin_half, placement.yaw_cos_half);
    let [ox, oy, oz, _] = offset.to_array();
    let position = world_position(placement.base.to_array(), [ox, oy, oz], cursor.size, yaw);
    let rotation = world_rotation(rotation.to_array(), yaw, hold.tilt);
    let position = Vec3::from_array(position);
    if position.y > step.contact.clear_height() {
        inst.position = position.to_array();
        inst.rotation = rotation;
        time_out(step, &mut placement.timer, life);
    } else {
        land_near(step, placement, life, inst, position, rotation);
    }
}

/// A petal whose clock `cursor.t` reached the end of `clip`: it keeps playing the clip
/// from the start, moved on by the clip's net displacement per play so that its position
/// stays continuous.
#[inline(never)]
pub(crate) fn loop_clip(clip: &Clip, cursor: &mut Cursor, placement: &mut Placement) {
    let loops = (cursor.t / clip.duration).floor();
    cursor.t -= loops * clip.duration;
    if !(cursor.t >= 0.0 && cursor.t < clip.duration) {
        cursor.t = 0.0; // f32 rounding at the boundary
    }
    placement.base += placement.yaw_rotate(clip.loop_offset * (cursor.size * loops));
}

/// A falling petal that may touch the ground or a collider (out of line in the fast
/// kernel: most petals are high above both), at `position` with `rotation` after this
/// sub-step's motion: landed (lying along the surface, the rest frame flat by definition,
/// keeping its yaw) or pushed out of a collider by [`contact::land`], else checked against
/// the flight-time limit; its pose written to `inst`.
#[inline(never)]
pub(crate) fn land_near(
    step: &SubStep<'_>,
    placement: &mut Placement,
    life: &mut Life,
    inst: &mut Instance,
    mut position: Vec3,
    rotation: [f32; 4],
) {
    let yaw = placement.yaw();
    // The instance still holds the pose of the last sub-step: where the petal came from.
    let from = Vec3::from_array(inst.position);
    let rotation = match contact::land(&step.contact, from, &mut position, &mut placement.base, yaw)
    {
        Some(rest) => {
            *life = Life::Resting;
            placement.timer = 0.0;
            rest.to_array()
        }
        None => {
            time_out(step, &mut placement.timer, life);
            rotation
        }
    };
    inst.position = position.to_array();
    inst.rotation = rotation;
}

/// The flight-time limit: a petal airborne for `max_flight_time` starts fading.
#[inline]
pub(crate) fn time_out(step: &SubStep<'_>, timer: &mut f32, life: &mut Life) {
    if *timer >= step.max_flight_time {
        *life = Life::Fading;
        *timer = 0.0;
    }
}

/// A resting petal's sub-step, with its wind `gust` if it sampled one (pick-up on and its
/// refresh due): lifted, pushed or left to fall by [`contact::unsettle`], else its rest
/// clock runs and may start the fade. Out of line in the fast kernel (rare next to the
/// falling petals; inlined it took the hot loop's registers).
#[inline(never)]
pub(crate) fn rest(
    step: &SubStep<'_>,
    gust: Option<WindSample>,
    cursor: &Cursor,
    placement: &mut Placement,
    life: &mut Life,
    hold: &mut WindHold,
    inst: &mut Instance,
) {
    if contact::unsettle(step, gust, cursor, placement, life, hold, inst) {
        return;
    }
    placement.timer += step.h;
    if placement.timer >= step.rest_duration {
        *life = Life::Fading;
        placement.timer -= step.rest_duration;
    }
}

/// A fading petal's sub-step (out of line like [`rest`]): kept out of colliders, its
/// alpha ramped down, hidden and freed at the end.
#[inline(never)]
pub(crate) fn fade(
    step: &SubStep<'_>,
    cursor: &Cursor,
    placement: &mut Placement,
    life: &mut Life,
    inst: &mut Instance,
) {
    contact::keep_out(step, inst);
    placement.timer += step.h;
    if placement.timer >= step.fade_duration {
        *life = Life::Free;
        placement.timer = 0.0;
        *inst = HIDDEN;
    } else {
        let library = step.library;
        let kind = library.clips[cursor.clip as usize].kind as usize;
        let alpha = library.kinds()[kind].tint[3];
        inst.tint[3] = alpha * (1.0 - placement.timer / step.fade_duration);
    }
}
