//! Wind per medium in the kernel: a petal whose kind falls in water is carried by the
//! water's current, not the air's wind ([`crate::wind::FluidWind`]).

use glam::Vec3;

use super::life::Life;
use super::{Chunk, SubStep, BATCH};
use crate::wind::{Medium, WindSample, WindSource};

/// The height a petal's wind is measured from, for a petal of phase `life` and instance
/// scale `scale` over ground of height `ground`: the ground itself (a log law over hills
/// follows them; the same ground the petals land on), except for a resting petal sampled
/// for pick-up. That one lies at height 0, where the log law is calm: it feels the wind
/// one petal length above the ground instead, the wind over it (docs/physics.md#pick-up).
#[inline]
pub(crate) fn wind_floor(step: &SubStep<'_>, life: Life, scale: f32, ground: f32) -> f32 {
    if step.contact.pickup() && life == Life::Resting {
        ground - scale
    } else {
        ground
    }
}

/// Whether the petals playing clip `clip` are carried by the water's current (their kind's
/// medium is water and the field has a current) rather than the air's wind.
#[inline]
pub(crate) fn in_water(step: &SubStep<'_>, clip: u32) -> bool {
    let kind = step.library.clips[clip as usize].kind as usize;
    step.current.is_some() && step.library.kinds()[kind].medium == Medium::Water
}

/// The wind source of the petals playing clip `clip`: the water's current for the water
/// kinds, else the air's wind.
#[inline]
pub(crate) fn source_of<'a>(step: &SubStep<'a>, clip: u32) -> &'a dyn WindSource {
    match step.current {
        Some(current) if in_water(step, clip) => current,
        _ => step.wind,
    }
}

/// Samples the wind for the `positions` gathered from batch `b` (the due petals, in slot
/// order, at the batch's slots `due_slots`) into `out`: all from the air's wind, then, if
/// the library has water kinds, the water petals' entries again from the current.
pub(crate) fn sample_batch(
    step: &SubStep<'_>,
    b: &Chunk<'_>,
    due_slots: &[u8],
    positions: &[Vec3],
    out: &mut [WindSample],
) {
    let mut ground = [0.0f32; BATCH];
    let ground = &mut ground[..positions.len().min(BATCH)];
    step.contact.world.ground_heights(positions, ground);
    if step.contact.pickup() {
        for (g, &slot) in ground.iter_mut().zip(due_slots) {
            let slot = slot as usize;
            *g = wind_floor(step, b.phases[slot], b.instances[slot].scale, *g);
        }
    }
    step.wind
        .sample_over_ground(positions, ground, step.time, out);
    let Some(current) = step.current else {
        return;
    };
    // Which of the due petals are in water.
    let mut which = [0u16; BATCH];
    let mut wet = [Vec3::ZERO; BATCH];
    let mut wet_ground = [0.0f32; BATCH];
    let mut n = 0;
    for (due, &slot) in due_slots.iter().enumerate().take(BATCH) {
        if in_water(step, b.clip(slot as usize)) {
            which[n] = due as u16;
            wet[n] = positions[due];
            wet_ground[n] = ground[due];
            n += 1;
        }
    }
    if n == 0 {
        return;
    }
    let mut water = [WindSample::default(); BATCH];
    current.sample_over_ground(&wet[..n], &wet_ground[..n], step.time, &mut water[..n]);
    for (k, s) in which[..n].iter().zip(&water[..n]) {
        out[*k as usize] = *s;
    }
}
