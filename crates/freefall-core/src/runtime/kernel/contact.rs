//! The kernel's contact rules: where a falling petal meets the ground or a collider it
//! lands, rests or slides; a resting petal may be picked up by the wind, pushed by a moving
//! collider or left without support. Called by both kernels ([`super::scalar`] and
//! [`super::fast`]); each function touches one petal only (same result on any thread
//! count). Physics notes:
//! `docs/physics.md#ground-and-colliders` and `docs/physics.md#pick-up`.

use std::sync::atomic::Ordering;

use glam::{Quat, Vec2, Vec3};

use super::life::Life;
use super::state::{Cursor, Placement, WindHold};
use super::world::Surroundings;
use super::SubStep;
use crate::runtime::instance::Instance;
use crate::wind::WindSample;

/// How far outside a collider's surface a pushed-out petal is put, metres: 0.1 mm, so it
/// is outside, not on the boundary, after f32 rounding at positions of tens of metres.
pub(crate) const SKIN: f32 = 1e-4;

/// A resting petal counts as supported while it is within this of the ground or of a
/// collider's surface, metres.
const SUPPORT_GAP: f32 = 2e-3;

/// What the kernel needs of the world in a sub-step.
pub(crate) struct ContactRules<'a> {
    pub(crate) world: &'a Surroundings,
    /// cos of `FieldConfig::max_rest_slope`: a surface with normal.y at least this holds.
    pub(crate) rest_cos: f32,
    /// `FieldConfig::pickup_speed`, squared; +∞ when pick-up is off.
    pub(crate) pickup_speed2: f32,
}

impl ContactRules<'_> {
    /// Whether resting petals sample the wind (pick-up is on).
    #[inline]
    pub(crate) fn pickup(&self) -> bool {
        self.pickup_speed2 < f32::INFINITY
    }

    /// The height above which [`land`] leaves a petal untouched and returns `None` (above
    /// the ground's highest point and every collider's top): the kernel skips the call there.
    #[inline]
    pub(crate) fn clear_height(&self) -> f32 {
        self.world.top.max(self.world.colliders_top)
    }
}

/// The phases whose petals take a wind sample when their refresh is due, as a bit set (bit
/// `life` set for phase `life`; every phase is below 8): airborne petals, and resting ones
/// when pick-up is on (their wind may lift them). Computed once per batch.
#[inline]
pub(crate) fn wind_phases(step: &SubStep<'_>) -> u8 {
    (1 << Life::Falling as u8) | ((step.contact.pickup() as u8) << Life::Resting as u8)
}

/// Whether a petal of phase `life` is in the set `phases` of [`wind_phases`].
#[inline]
pub(crate) fn wants_wind(phases: u8, life: Life) -> bool {
    (phases >> (life as u8 & 7)) & 1 != 0
}

/// The rest pose on a surface of normal `n`: the petal's yaw, turned so its up axis is `n`.
#[inline]
fn lie_on(n: Vec3, yaw: Quat) -> Quat {
    Quat::from_rotation_arc(Vec3::Y, n) * yaw
}

/// The most sphere-tracing steps [`first_touch`] takes along one segment.
const MAX_MARCH: usize = 48;

/// Where the segment `from → to` first comes within half a [`SKIN`] of `collider` from
/// outside, as a distance along it (metres); `None` when it stays clear, starts inside (the
/// end-point contact handles that) or grazes the surface for more than [`MAX_MARCH`] steps.
///
/// Sphere tracing: the signed distance is exact outside every collider shape, so a step of
/// that length never crosses the surface. A petal out of the collider's reach (distance at
/// least the segment's length, the common case) costs one evaluation.
#[inline]
fn first_touch(collider: &crate::world::Collider, from: Vec3, to: Vec3) -> Option<f32> {
    let d = to - from;
    let len = d.length();
    let mut dist = collider.signed_distance(from);
    if len.is_nan() || len <= 0.0 || dist <= 0.0 || dist >= len {
        return None;
    }
    let dir = d / len;
    let mut t = 0.0;
    for _ in 0..MAX_MARCH {
        if dist <= 0.5 * SKIN {
            return Some(t);
        }
        t += dist;
        if t >= len {
            return None;
        }
        dist = collider.signed_distance(from + dir * t);
    }
    None
}

/// A falling petal that moved from `from` to `position` in this sub-step: if it reached the
/// ground it is put on it and the rest pose returned; a collider pushes it out to its
/// surface, where it rests if the surface holds (the rest pose is returned) or slides off
/// (`base` moves with it, so it keeps falling from there).
///
/// The motion is swept against the colliders first, so no speed carries a petal through a
/// thin one between two sub-steps (a 1 cm slab at 30 m/s, 0.5 m a sub-step): a petal whose
/// path meets a collider is stopped where it first touches (just inside, where the contact
/// below pushes it out), and `base` moves with it.
#[inline]
pub(crate) fn land(
    rules: &ContactRules<'_>,
    from: Vec3,
    position: &mut Vec3,
    base: &mut Vec3,
    yaw: Quat,
) -> Option<Quat> {
    let world = rules.world;
    if from.y.min(position.y) <= world.colliders_top {
        let first = world
            .colliders
            .iter()
            .filter_map(|(_, c)| first_touch(c, from, *position))
            .fold(f32::INFINITY, f32::min);
        if first.is_finite() {
            let dir = (*position - from).normalize_or_zero();
            let stop = from + dir * (first + SKIN);
            *base += stop - *position;
            *position = stop;
        }
    }
    let mut rest = None;
    if position.y <= world.top {
        if let Some(h) = world.flat {
            if position.y <= h {
                position.y = h;
                rest = Some(yaw);
            }
        } else {
            let xz = Vec2::new(position.x, position.z);
            let h = world.ground.height(xz);
            if position.y <= h {
                position.y = h;
                rest = Some(lie_on(world.ground.normal(xz), yaw));
            }
        }
    }
    if position.y > world.colliders_top {
        return rest;
    }
    for (_, collider) in &world.colliders {
        if let Some(hit) = collider.contact(*position) {
            let out = hit.point + hit.normal * SKIN;
            if hit.normal.y >= rules.rest_cos {
                rest = Some(lie_on(hit.normal, yaw));
            } else {
                *base += out - *position;
            }
            *position = out;
        }
    }
    rest
}

/// A resting petal: lifted by a wind `sample` above the pick-up speed, or (after the
/// world changed) pushed out of a collider that moved onto it, or left to fall when its
/// support is gone. Returns true if it is airborne again (phase, placement and hold set).
#[inline]
pub(crate) fn unsettle(
    step: &SubStep<'_>,
    sample: Option<WindSample>,
    cursor: &Cursor,
    placement: &mut Placement,
    life: &mut Life,
    hold: &mut WindHold,
    inst: &mut Instance,
) -> bool {
    let rules = &step.contact;
    if let Some(s) = sample {
        let speed2 = s.velocity.length_squared();
        if speed2.is_finite() && speed2 > rules.pickup_speed2 {
            // Lift-off: carried by the wind, plus the excess speed along the surface normal
            // (the excess dynamic pressure turned into lift; docs/physics.md#pick-up).
            // The hold carries the launch velocity to the field, which turns it into a kick
            // (`PetalField::launch_lifted`).
            let normal = Quat::from_array(inst.rotation) * Vec3::Y;
            let lift = (speed2 - rules.pickup_speed2).sqrt();
            *hold = WindHold {
                velocity: normal * lift,
                tilt: [0.0, 0.0, 1.0],
            };
            relaunch(step, cursor, placement, life, inst);
            *life = Life::Lifted;
            rules.world.lifted.fetch_add(1, Ordering::Relaxed);
            return true;
        }
    }
    if !rules.world.changed {
        return false;
    }
    let world = rules.world;
    let yaw = placement.yaw();
    let mut p = Vec3::from_array(inst.position);
    let xz = Vec2::new(p.x, p.z);
    let ground = world.ground.height(xz);
    let mut supported = p.y <= ground + SUPPORT_GAP;
    if p.y < ground {
        p.y = ground;
        inst.rotation = lie_on(world.ground.normal(xz), yaw).to_array();
    }
    for (_, collider) in &world.colliders {
        if let Some(hit) = collider.contact(p) {
            p = hit.point + hit.normal * SKIN;
            if hit.normal.y >= rules.rest_cos {
                inst.rotation = lie_on(hit.normal, yaw).to_array();
                supported = true;
            } else {
                supported = false;
                break;
            }
        } else if collider.signed_distance(p) <= SKIN + SUPPORT_GAP {
            supported = true;
        }
    }
    inst.position = p.to_array();
    if !supported {
        *hold = WindHold::STALE;
        relaunch(step, cursor, placement, life, inst);
    }
    !supported
}

/// A fading petal (it does not move): pushed out of any collider that moved onto it.
#[inline]
pub(crate) fn keep_out(step: &SubStep<'_>, inst: &mut Instance) {
    if !step.contact.world.changed {
        return;
    }
    let mut p = Vec3::from_array(inst.position);
    for (_, collider) in &step.contact.world.colliders {
        if let Some(hit) = collider.contact(p) {
            p = hit.point + hit.normal * SKIN;
        }
    }
    inst.position = p.to_array();
}

/// Airborne again from where the petal lies: its motion resumes at its clock, anchored so
/// that the position is continuous.
fn relaunch(
    step: &SubStep<'_>,
    cursor: &Cursor,
    placement: &mut Placement,
    life: &mut Life,
    inst: &Instance,
) {
    let clip = &step.library.clips[cursor.clip as usize];
    let (offset, _) = step.library.pose(clip, cursor.t);
    placement.base = Vec3::from_array(inst.position) - placement.yaw_rotate(offset * cursor.size);
    placement.timer = 0.0;
    *life = Life::Falling;
}
