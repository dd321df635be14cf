//! The kernel [`super::scalar`] specifies, a lane group of petals at a time: what every
//! field's step runs.
//!
//! Each petal is updated from its own state, its own slot index and the wind at its own
//! position only, so the result does not depend on how petals are split into chunks or
//! threads.
//!
//! The hot state is stored a lane group to a [`Quad`], one array per quantity, so the
//! kernel loads and stores a quantity of [`LANES`] petals as one [`Lanes`] register. A
//! batch of [`BATCH`] slots goes through three passes:
//!
//! 1. [`gather_due`]: which petals are due a wind refresh (airborne ones, and resting ones
//!    when pick-up is on): every `wind_refresh`-th slot by the staggered clock, then those
//!    with a stale hold (just spawned), found a lane group at a time; their positions go to
//!    one wind call ([`fluid::sample_batch`]), then [`refresh`] turns the samples into
//!    holds, a lane group at a time, stored straight into the airborne petals' quads;
//! 2. [`fall`], per quad with any airborne petal, all lanes at once whatever their phase
//!    (the results are kept for the airborne lanes only): the wind carry and the motion
//!    clock, the pose-table lookup ([`super::pose::pose_lerp4`]), the world pose
//!    ([`super::pose`]); then per airborne lane [`scalar::land_near`] for a petal low enough
//!    to touch anything, the flight-time limit, and the instance write;
//! 3. the resting and fading lanes of the same quad, a few per cent, one at a time through
//!    [`scalar::rest`] and [`scalar::fade`].
//!
//! Every formula is the scalar kernel's, evaluated per lane with the same operations in the
//! same order, so the output does not depend on where a petal falls in a quad, on the
//! other lanes' phases, or on the batch, chunk or thread, and it is the scalar kernel's to
//! the bit.

use std::sync::atomic::Ordering;

use glam::{Mat4, Vec3, Vec4};

use super::contact;
use super::fluid;
use super::lanes::{
    finite_lanes, lane_bits, lane_mask, phase_lanes, settled_lanes, stale_lanes, Lanes, ALL_LANES,
    LANES,
};
use super::life::Life;
use super::pose::{pose_lerp4, world_position, world_rotation};
use super::scalar;
use super::state::{Quad, WindHold};
use super::tilt::gust_tilt4;
use super::{Chunk, SubStep, BATCH};
use crate::runtime::instance::Instance;
use crate::runtime::motion_library::Clip;
use crate::wind::WindSample;

/// Advances one chunk of petals by `step.h`, in batches of [`BATCH`].
pub(crate) fn advance_chunk(step: &SubStep<'_>, chunk: Chunk<'_>) {
    // Zeroed once per chunk, reused by every batch.
    let mut scratch = Scratch {
        positions: [Vec3::ZERO; BATCH],
        due_slots: [0; BATCH],
        sample_of: [NO_SAMPLE; BATCH],
        wind: [WindSample::default(); BATCH],
    };
    let len = chunk.phases.len();
    let mut start = 0;
    while start < len {
        let end = (start + BATCH).min(len);
        advance_batch(
            step,
            Chunk {
                first: chunk.first + start,
                quads: &mut chunk.quads[start / 4..end.div_ceil(4)],
                phases: &mut chunk.phases[start..end],
                instances: &mut chunk.instances[start..end],
            },
            &mut scratch,
        );
        start = end;
    }
}

/// Per-batch working arrays, reused across the batches of a chunk.
struct Scratch {
    /// Positions of the petals due a wind sample (pass 1).
    positions: [Vec3; BATCH],
    /// Their slots in the batch.
    due_slots: [u8; BATCH],
    /// Per slot of the batch: for a resting petal that takes a sample (pick-up on), which
    /// one; [`NO_SAMPLE`] for every other slot (pass 3 puts it back after use).
    sample_of: [u8; BATCH],
    /// Their samples.
    wind: [WindSample; BATCH],
}

/// [`Scratch::sample_of`] of a slot without a sample.
const NO_SAMPLE: u8 = u8::MAX;
const _: () = assert!(
    BATCH <= NO_SAMPLE as usize,
    "a sample index is below NO_SAMPLE"
);

/// The first slot of a batch starting at slot `first` that re-samples the wind in this
/// sub-step by the refresh clock: slot i re-samples when (i + substep) is a multiple of the
/// refresh interval (staggered, so each sub-step samples an even share), and so does every
/// `wind_refresh`-th slot after it. A petal with a stale hold (just spawned) samples at
/// once, whatever the clock says.
fn first_due(step: &SubStep<'_>, first: usize) -> usize {
    let interval = step.wind_refresh as u64;
    let phase = (first as u64 + step.substep) % interval;
    ((interval - phase) % interval) as usize
}

/// Pass 1: the slots of batch `b` that sample the wind now (of the phases in `wanted`), and
/// their positions, at the front of `due_slots` and `positions`; returns how many. First
/// those the refresh clock picks (every `wind_refresh`-th slot from [`first_due`], written
/// branch-free: the list only advances for a wanted phase), then those with a stale hold
/// that the clock did not pick (a spawn; found a lane group at a time). The samples do not
/// depend on their order in the list (a wind source samples each point on its own).
#[inline(never)]
fn gather_due(
    step: &SubStep<'_>,
    wanted: u8,
    b: &Chunk<'_>,
    positions: &mut [Vec3; BATCH],
    due_slots: &mut [u8; BATCH],
) -> usize {
    let len = b.phases.len().min(BATCH);
    let (phases, instances) = (&b.phases[..len], &b.instances[..len]);
    let interval = step.wind_refresh as usize;
    let start = first_due(step, b.first);
    let mut due = 0;
    for i in (start..len).step_by(interval) {
        // due ≤ i < BATCH here, so the mask changes nothing; it spares a bounds check.
        positions[due & (BATCH - 1)] = Vec3::from_array(instances[i].position);
        due_slots[due & (BATCH - 1)] = i as u8;
        due += contact::wants_wind(wanted, phases[i]) as usize;
    }
    for (g, quad) in b.quads.iter().enumerate().take(len.div_ceil(LANES)) {
        let mut stale = stale_lanes(Lanes::from_array(quad.tilt[2]));
        while stale != 0 {
            let i = LANES * g + stale.trailing_zeros() as usize;
            stale &= stale - 1;
            let by_clock = i >= start && (i - start) % interval == 0;
            if i < len && !by_clock && contact::wants_wind(wanted, phases[i]) {
                positions[due & (BATCH - 1)] = Vec3::from_array(instances[i].position);
                due_slots[due & (BATCH - 1)] = i as u8;
                due += 1;
            }
        }
    }
    due
}

fn advance_batch(step: &SubStep<'_>, mut b: Chunk<'_>, scratch: &mut Scratch) {
    let Scratch {
        positions,
        due_slots,
        sample_of,
        wind,
    } = scratch;
    // Pass 1: gather the positions of the petals due a wind refresh; sample them in one
    // call; the airborne ones get their new holds.
    let due = gather_due(step, contact::wind_phases(step), &b, positions, due_slots);
    let nonfinite = if due > 0 {
        fluid::sample_batch(
            step,
            &b,
            &due_slots[..due],
            &positions[..due],
            &mut wind[..due],
        );
        refresh(step, &mut b, &due_slots[..due], &mut wind[..due], sample_of)
    } else {
        0
    };
    // Passes 2 and 3, quad by quad: the whole quads through fixed-size views (no bounds
    // checks), then the last, short one of a field whose size is not a multiple of a quad.
    let len = b.phases.len().min(BATCH);
    let whole = len / LANES;
    let (phases, rest_phases) = b.phases[..len].split_at_mut(LANES * whole);
    let (instances, rest_instances) = b.instances[..len].split_at_mut(LANES * whole);
    let (quads, rest_quads) = b.quads.split_at_mut(whole);
    let each = quads
        .iter_mut()
        .zip(phases.chunks_exact_mut(LANES))
        .zip(instances.chunks_exact_mut(LANES));
    for (g, ((quad, phases), instances)) in each.enumerate() {
        let mut life = [Life::Free; LANES];
        life.copy_from_slice(phases);
        let at = &mut sample_of[(LANES * g) & (BATCH - 1)..];
        advance_quad(step, quad, life, phases, instances, at, wind);
    }
    if let Some(quad) = rest_quads.first_mut() {
        let mut life = [Life::Free; LANES];
        life[..rest_phases.len()].copy_from_slice(rest_phases);
        let at = &mut sample_of[(LANES * whole) & (BATCH - 1)..];
        advance_quad(step, quad, life, rest_phases, rest_instances, at, wind);
    }
    if nonfinite > 0 {
        step.nonfinite_wind.fetch_add(nonfinite, Ordering::Relaxed);
    }
}

/// Passes 2 and 3 for one quad whose lanes' phases are `life` (a lane past the end of the
/// field is `Free`; `phases` and `instances` hold only the lanes in the field), with
/// `sample_of` from the quad's first slot on.
#[inline(always)]
fn advance_quad(
    step: &SubStep<'_>,
    quad: &mut Quad,
    life: [Life; LANES],
    phases: &mut [Life],
    instances: &mut [Instance],
    sample_of: &mut [u8],
    wind: &[WindSample; BATCH],
) {
    let airborne = phase_lanes(life, Life::Falling);
    let mut others = settled_lanes(life);
    if airborne != 0 {
        fall(step, quad, airborne, phases, instances);
    }
    while others != 0 {
        let j = others.trailing_zeros() as usize;
        others &= others - 1;
        let (Some(life), Some(inst)) = (phases.get_mut(j), instances.get_mut(j)) else {
            break;
        };
        if *life == Life::Resting {
            // A sample for a resting petal means pick-up is on and its wind is due.
            let gust = sample_of.get_mut(j).and_then(|k| {
                let sample = wind.get(*k as usize).copied();
                *k = NO_SAMPLE;
                sample
            });
            let (cursor, mut placement, mut hold) =
                (quad.cursor(j), quad.placement(j), quad.hold(j));
            scalar::rest(step, gust, &cursor, &mut placement, life, &mut hold, inst);
            quad.set_placement(j, &placement);
            quad.set_hold(j, &hold);
        } else {
            let mut placement = quad.placement(j);
            scalar::fade(step, &quad.cursor(j), &mut placement, life, inst);
            quad.set_placement(j, &placement);
        }
    }
}

/// Pass 2 for one quad: the airborne lanes (lane bits `airborne`) carried by their held
/// wind, their clocks advanced and looped, their poses looked up and turned into the world
/// pose, then landed or timed out and written to `instances` (lane j is `instances[j]`;
/// there are fewer than a quad's at the end of a field). The other lanes are computed too,
/// a lane group at a time, and their results dropped: their state is stored back as it was.
#[inline(always)]
fn fall(
    step: &SubStep<'_>,
    q: &mut Quad,
    airborne: u32,
    phases: &mut [Life],
    instances: &mut [Instance],
) {
    let library = step.library;
    // Every lane's clip index is a valid one (a free slot keeps its last, or 0).
    let clips: [&Clip; LANES] = q.clip.map(|c| &library.clips[c as usize]);
    // The state, stored back at once (the later stages read it from the quad, so few
    // registers stay live across the lookup).
    advance_clock(step, q, &clips, airborne);
    // The pose-table lookup per lane (for a lane that is not airborne, its t may be past its
    // clip: the lookup clamps the index, and the result is dropped).
    let ([o0, o1, o2, o3], [r0, r1, r2, r3]) = pose_lerp4(library, &clips, Lanes::from_array(q.t));
    let om = Mat4::from_cols(o0, o1, o2, o3).transpose();
    let yaw = (
        Lanes::from_array(q.yaw_sin_half),
        Lanes::from_array(q.yaw_cos_half),
    );
    let base = q.base.map(Lanes::from_array);
    let offset = [om.x_axis, om.y_axis, om.z_axis];
    let [x, y, z] = world_position(base, offset, Lanes::from_array(q.size), yaw);
    let position = Mat4::from_cols(x, y, z, Vec4::ZERO).transpose();
    // A petal above `clear_height` cannot touch anything: it skips `contact::land`.
    let high = lane_bits(y.cmpgt(Vec4::splat(step.contact.clear_height())));
    let qm = Mat4::from_cols(r0, r1, r2, r3).transpose();
    let motion = [qm.x_axis, qm.y_axis, qm.z_axis, qm.w_axis];
    let [rx, ry, rz, rw] = world_rotation(motion, yaw, q.tilt.map(Lanes::from_array));
    let rotation = Mat4::from_cols(rx, ry, rz, rw).transpose();
    let rows = [
        (position.x_axis, rotation.x_axis),
        (position.y_axis, rotation.y_axis),
        (position.z_axis, rotation.z_axis),
        (position.w_axis, rotation.w_axis),
    ];
    // Landing, the flight-time limit, and the instance write, per airborne lane.
    let timed_out =
        lane_bits(Lanes::from_array(q.timer).cmpge(Vec4::splat(step.max_flight_time))) & airborne;
    if airborne & high == ALL_LANES && timed_out == 0 {
        // The common case: a whole quad in the air, none near anything, none timed out.
        if let Ok(four) = <&mut [Instance; LANES]>::try_from(&mut *instances) {
            for (inst, (p, r)) in four.iter_mut().zip(rows) {
                inst.position = [p.x, p.y, p.z];
                inst.rotation = r.to_array();
            }
            return;
        }
    }
    for (j, (life, inst)) in phases.iter_mut().zip(instances.iter_mut()).enumerate() {
        if airborne & (1 << j) == 0 {
            continue;
        }
        let (p, r) = rows[j];
        if high & (1 << j) != 0 {
            inst.position = [p.x, p.y, p.z];
            inst.rotation = r.to_array();
            scalar::time_out(step, &mut q.timer[j], life);
        } else {
            let mut placement = q.placement(j);
            scalar::land_near(step, &mut placement, life, inst, p.truncate(), r.to_array());
            q.set_placement(j, &placement);
        }
    }
}

/// The first stage of [`fall`]: the airborne lanes (lane bits `airborne`) carried by their
/// held wind and their motion clocks advanced and looped, stored back into `q`; the other
/// lanes are computed too and stored back unchanged.
#[inline(always)]
fn advance_clock(step: &SubStep<'_>, q: &mut Quad, clips: &[&Clip; LANES], airborne: u32) {
    let h = Vec4::splat(step.h);
    let t = Lanes::from_array(q.t) + h * Lanes::from_array(q.rate);
    let timer = Lanes::from_array(q.timer) + h;
    // p₁ − p₀ = u(p₀, t₀) δt + (f(t₀ + δt) − f(t₀)): explicit in the wind, exact in f.
    let base = [0, 1, 2].map(|k| Lanes::from_array(q.base[k]) + Lanes::from_array(q.wind[k]) * h);
    if airborne == ALL_LANES {
        q.t = t.to_array();
        q.timer = timer.to_array();
        q.base = base.map(|l| l.to_array());
    } else {
        let keep = lane_mask(airborne);
        let blend = |new: Lanes, old: &mut [f32; LANES]| {
            *old = Vec4::select(keep, new, Lanes::from_array(*old)).to_array();
        };
        blend(t, &mut q.t);
        blend(timer, &mut q.timer);
        for (new, old) in base.into_iter().zip(&mut q.base) {
            blend(new, old);
        }
    }
    let duration = Lanes::from_array(clips.map(|c| c.duration));
    let over = lane_bits(t.cmpge(duration)) & airborne;
    if over != 0 {
        loop_clips(q, clips, over);
    }
}

/// The airborne lanes past the end of their clip (lane bits `over`; rare, out of line):
/// [`scalar::loop_clip`] for each.
#[inline(never)]
fn loop_clips(q: &mut Quad, clips: &[&Clip; LANES], over: u32) {
    for j in (0..LANES).filter(|&j| over & (1 << j) != 0) {
        let (mut cursor, mut placement) = (q.cursor(j), q.placement(j));
        scalar::loop_clip(clips[j], &mut cursor, &mut placement);
        q.set_cursor(j, &cursor);
        q.set_placement(j, &placement);
    }
}

/// The holds made from the `wind` samples of the due petals (at the batch's slots
/// `due_slots`), stored into the quads of the airborne ones: [`scalar::hold_from`] a lane
/// group at a time (the tilt by [`gust_tilt4`], the bits of [`super::tilt::gust_tilt`]).
/// For a resting one (pick-up on), which sample is its own goes into `sample_of`. A sample
/// that is not finite counts as still air (and is replaced by it in `wind`); returns how
/// many there were.
fn refresh(
    step: &SubStep<'_>,
    b: &mut Chunk<'_>,
    due_slots: &[u8],
    wind: &mut [WindSample],
    sample_of: &mut [u8; BATCH],
) -> u64 {
    let due = wind.len().min(due_slots.len()).min(BATCH);
    let mut nonfinite = 0;
    let noise = step.noise_max_angle > 0.0;
    for (k0, group) in (0..due).step_by(LANES).zip(wind[..due].chunks_mut(LANES)) {
        // The group's samples as one lane group per component (a short last group padded
        // with still air, whose holds are not used).
        let mut lanes = [WindSample::default(); LANES];
        lanes[..group.len()].copy_from_slice(group);
        let column = |f: fn(&WindSample) -> f32| Lanes::from_array(lanes.map(|s| f(&s)));
        let v = [
            column(|s| s.velocity.x),
            column(|s| s.velocity.y),
            column(|s| s.velocity.z),
        ];
        let g = [
            column(|s| s.gust.x),
            column(|s| s.gust.y),
            column(|s| s.gust.z),
        ];
        let finite = finite_lanes([v[0], v[1], v[2], g[0], g[1], g[2]]);
        let bad = !lane_bits(finite) & ((1 << group.len()) - 1);
        let (v, g) = if bad == 0 {
            (v, g)
        } else {
            nonfinite += bad.count_ones() as u64;
            for (j, s) in group.iter_mut().enumerate() {
                if bad & (1 << j) != 0 {
                    *s = WindSample::default();
                }
            }
            let still = |x: Lanes| Vec4::select(finite, x, Vec4::ZERO);
            (v.map(still), g.map(still))
        };
        let tilt = if noise {
            gust_tilt4(g, step.noise_reference_speed, step.noise_max_angle)
        } else {
            [Vec4::ZERO, Vec4::ZERO, Vec4::ONE]
        };
        let v = v.map(|l| l.to_array());
        let tilt = tilt.map(|l| l.to_array());
        for (j, &slot) in due_slots[k0..].iter().take(group.len()).enumerate() {
            let i = slot as usize;
            if b.phases.get(i) == Some(&Life::Falling) {
                let hold = WindHold {
                    velocity: Vec3::new(v[0][j], v[1][j], v[2][j]),
                    tilt: [tilt[0][j], tilt[1][j], tilt[2][j]],
                };
                b.quads[i / LANES].set_hold(i % LANES, &hold);
            } else {
                sample_of[i & (BATCH - 1)] = (k0 + j) as u8;
            }
        }
    }
    nonfinite
}
