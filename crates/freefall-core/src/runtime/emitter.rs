//! Emitters: where petals appear, how fast, and which petal kinds they are.

use glam::{Vec2, Vec3};

use super::error::RuntimeError;
use super::ids::{EmitterId, PetalKindId};
use super::motion_library::MotionLibrary;
use super::rng::SpawnRng;
use crate::world::{within_extent, Ground, MAX_EXTENT};

/// The region a new petal's release point is drawn from, uniformly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmitterArea {
    /// An axis-aligned box, metres (`min ≤ max` per axis; a flat box with equal y is fine).
    Box {
        /// Lower corner.
        min: Vec3,
        /// Upper corner.
        max: Vec3,
    },
    /// A horizontal disk of `radius` metres centred at `center` (release height = center.y).
    Disk {
        /// Centre of the disk.
        center: Vec3,
        /// Radius, metres (≥ 0).
        radius: f32,
    },
}

impl EmitterArea {
    pub(crate) fn validate(&self, emitter: EmitterId) -> Result<(), RuntimeError> {
        let bad = |reason| Err(RuntimeError::InvalidArea { emitter, reason });
        match *self {
            EmitterArea::Box { min, max } => {
                if !(within_extent(min) && within_extent(max)) {
                    return bad("box corners must be finite and within ±1e6 m (world::MAX_EXTENT)");
                }
                if min.cmpgt(max).any() {
                    return bad("box min must be <= max on every axis");
                }
            }
            EmitterArea::Disk { center, radius } => {
                if !(center.is_finite() && radius.is_finite()) {
                    return bad("disk centre and radius must be finite");
                }
                if radius < 0.0 {
                    return bad("disk radius must be >= 0");
                }
                if !within_extent(center) || radius > MAX_EXTENT {
                    return bad("disk centre and radius must be within ±1e6 m (world::MAX_EXTENT)");
                }
            }
        }
        Ok(())
    }

    /// Refuses an area whose top is not above `ground` anywhere under it (the ground's
    /// [`Ground::max_height_over`] the area's footprint: a box's, a disk's bounding square).
    pub(crate) fn check_ground(
        &self,
        emitter: EmitterId,
        ground: &dyn Ground,
    ) -> Result<(), RuntimeError> {
        let (lo, hi, y) = match *self {
            EmitterArea::Box { min, max } => {
                (Vec2::new(min.x, min.z), Vec2::new(max.x, max.z), max.y)
            }
            EmitterArea::Disk { center, radius } => {
                let c = Vec2::new(center.x, center.z);
                (c - Vec2::splat(radius), c + Vec2::splat(radius), center.y)
            }
        };
        let top = ground.max_height_over(lo, hi);
        if y <= top {
            return Err(RuntimeError::EmitterBelowGround {
                emitter,
                y,
                ground: top,
            });
        }
        Ok(())
    }

    /// A uniform point of the area (for a box, only the part above `floor`, the lowest the
    /// ground goes, is used).
    pub(crate) fn sample(&self, rng: &mut SpawnRng, floor: f32) -> Vec3 {
        match *self {
            EmitterArea::Box { min, max } => {
                let lo = Vec3::new(min.x, min.y.max(floor), min.z);
                let u = Vec3::new(rng.unit(), rng.unit(), rng.unit());
                lo + (max - lo) * u
            }
            EmitterArea::Disk { center, radius } => {
                // r = R √u gives uniform density over the disk's area.
                let r = radius * rng.unit().sqrt();
                let phi = std::f32::consts::TAU * rng.unit();
                center + Vec3::new(r * phi.cos(), 0.0, r * phi.sin())
            }
        }
    }
}

/// One emitter of a [`super::FieldConfig`].
///
/// The fields are public so that an emitter is written as [`EmitterConfig::new`] with
/// struct-update syntax for whatever differs from its defaults; that is the intended style:
///
/// ```
/// use freefall_core::glam::Vec3;
/// use freefall_core::runtime::{EmitterArea, EmitterConfig, MotionLibrary};
/// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
/// let (petal, confetti) = (MotionLibrary::DEMO_PETAL, MotionLibrary::DEMO_CONFETTI);
/// let emitter = EmitterConfig {
///     soft_cap: Some(80),
///     mix: vec![(petal, 3.0), (confetti, 1.0)],
///     ..EmitterConfig::new(area, 40.0, 100, petal)
/// };
/// assert_eq!(emitter.budget, 100);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct EmitterConfig {
    /// Where release points are drawn.
    pub area: EmitterArea,
    /// New petals per second (finite, ≥ 0). Spawns that find the emitter's budget full are
    /// dropped, not queued, so a long frame never releases a burst.
    pub spawn_rate: f32,
    /// How many petals this emitter may have alive at once (≥ 1): the number of slots it
    /// owns. Can be raised later with [`super::PetalField::grow_budget`].
    pub budget: usize,
    /// Kind mix: `(kind, weight)` pairs; each new petal picks a kind with probability
    /// proportional to its weight (weights finite, ≥ 0, not all 0).
    pub mix: Vec<(PetalKindId, f32)>,
    /// Relative size spread: each petal's size factor s is uniform in `[1 − j, 1 + j]`
    /// (0 ≤ j < 1).
    pub size_jitter: f32,
    /// Soft cap: steady spawning (at `spawn_rate`) stops while this many of the emitter's
    /// petals are alive (in [1, budget]); `None` lets it fill the whole budget. Bursts
    /// ([`super::PetalField::burst`]) may go past it, up to the budget.
    pub soft_cap: Option<usize>,
}

impl EmitterConfig {
    /// An emitter of one kind with a ±15 % size spread.
    pub fn new(area: EmitterArea, spawn_rate: f32, budget: usize, kind: PetalKindId) -> Self {
        EmitterConfig {
            area,
            spawn_rate,
            budget,
            mix: vec![(kind, 1.0)],
            size_jitter: 0.15,
            soft_cap: None,
        }
    }
}

/// An emitter as it stands ([`super::PetalField::emitter_settings`]): its configuration with
/// every later change applied, in the form the spawn rule uses. A backend that spawns the
/// petals elsewhere (a compute shader) reads this rather than the [`EmitterConfig`] it was
/// built from, so that it draws kinds with the same cumulative shares to the bit.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct EmitterSettings {
    /// Where its petals are released.
    pub area: EmitterArea,
    /// Petals per second.
    pub spawn_rate: f32,
    /// Relative size spread (a petal's size is `1 ± size_jitter`, uniform).
    pub size_jitter: f32,
    /// The slots it owns, a contiguous range of the field's instances.
    pub slots: std::ops::Range<usize>,
    /// Most petals alive at once, if capped below its budget.
    pub soft_cap: Option<usize>,
    /// The kind mix as `(kind, cumulative share)`, in [`EmitterConfig::mix`]'s order, the
    /// shares rising to exactly `f32::INFINITY` in the last entry: a uniform draw `u` in
    /// [0, 1) picks the first entry with `u < share`.
    pub kind_mix: Vec<(PetalKindId, f32)>,
}

/// Run-time state of an emitter: its slice of the petal arrays and its spawn clock.
#[derive(Clone, Debug)]
pub(crate) struct EmitterState {
    pub(crate) area: EmitterArea,
    pub(crate) spawn_rate: f32,
    pub(crate) size_jitter: f32,
    /// First petal index of this emitter's slice.
    pub(crate) start: u32,
    /// Number of petals in its slice (its budget).
    pub(crate) count: u32,
    /// Next slot (relative to `start`) to try, round-robin.
    pub(crate) cursor: u32,
    /// Fractional spawns owed.
    pub(crate) owed: f64,
    /// Most petals alive at once that steady spawning tops the slice up to (≤ `count`);
    /// `None` is the whole budget. Bursts ignore it.
    pub(crate) soft_cap: Option<u32>,
    /// Cumulative normalised weights and their kinds.
    pub(crate) mix: Vec<(f32, PetalKindId)>,
}

impl EmitterState {
    pub(crate) fn new(
        config: &EmitterConfig,
        emitter: EmitterId,
        start: u32,
        library: &MotionLibrary,
    ) -> Result<Self, RuntimeError> {
        config.area.validate(emitter)?;
        if !(config.spawn_rate.is_finite() && config.spawn_rate >= 0.0) {
            return Err(RuntimeError::InvalidSpawnRate {
                emitter,
                rate: config.spawn_rate,
            });
        }
        if config.budget == 0 {
            return Err(RuntimeError::EmptyBudget { emitter });
        }
        check_soft_cap(emitter, config.soft_cap, config.budget)?;
        if !(config.size_jitter.is_finite() && (0.0..1.0).contains(&config.size_jitter)) {
            return Err(RuntimeError::InvalidSizeJitter {
                emitter,
                jitter: config.size_jitter,
            });
        }
        let mix_err = |reason| RuntimeError::InvalidMix { emitter, reason };
        if config.mix.is_empty() {
            return Err(mix_err("no kinds"));
        }
        // Summed in f64: f32 weights near f32::MAX would overflow an f32 sum to infinity
        // (two weights of 3e38 were refused as "all 0").
        let mut total = 0.0f64;
        for &(kind, weight) in &config.mix {
            if kind.index() >= library.kinds().len() {
                return Err(mix_err("unknown kind"));
            }
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(mix_err("weights must be finite and >= 0"));
            }
            total += f64::from(weight);
        }
        if total <= 0.0 {
            return Err(mix_err("weights must not all be 0"));
        }
        let mut acc = 0.0f64;
        let mut mix: Vec<(f32, PetalKindId)> = config
            .mix
            .iter()
            .map(|&(p, w)| {
                acc += f64::from(w) / total;
                (acc as f32, p)
            })
            .collect();
        if let Some(last) = mix.last_mut() {
            last.0 = f32::INFINITY; // rounding must never let a draw fall off the end
        }
        Ok(EmitterState {
            area: config.area,
            spawn_rate: config.spawn_rate,
            size_jitter: config.size_jitter,
            start,
            count: config.budget as u32,
            cursor: 0,
            owed: 0.0,
            soft_cap: config.soft_cap.map(|c| c as u32),
            mix,
        })
    }

    /// The emitter as it stands, for [`super::PetalField::emitter_settings`].
    pub(crate) fn settings(&self) -> EmitterSettings {
        EmitterSettings {
            area: self.area,
            spawn_rate: self.spawn_rate,
            size_jitter: self.size_jitter,
            slots: self.start as usize..(self.start + self.count) as usize,
            soft_cap: self.soft_cap.map(|c| c as usize),
            kind_mix: self
                .mix
                .iter()
                .map(|&(share, kind)| (kind, share))
                .collect(),
        }
    }

    /// Picks a kind for a uniform draw `u` in [0, 1).
    pub(crate) fn pick_kind(&self, u: f32) -> PetalKindId {
        self.mix
            .iter()
            .find(|(c, _)| u < *c)
            .map(|&(_, p)| p)
            .unwrap_or(self.mix[self.mix.len() - 1].1)
    }
}

/// Checks a soft cap against the emitter's budget.
pub(crate) fn check_soft_cap(
    emitter: EmitterId,
    cap: Option<usize>,
    budget: usize,
) -> Result<(), RuntimeError> {
    match cap {
        Some(cap) if cap == 0 || cap > budget => Err(RuntimeError::InvalidSoftCap {
            emitter,
            cap,
            budget,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Weights near f32::MAX would overflow an f32 sum (and be refused as "must not all be
    /// 0"); they are relative weights, summed in f64, and split the draws.
    #[test]
    fn huge_weights_are_relative_weights() {
        let library = MotionLibrary::demo(2, 1);
        let area = EmitterArea::Disk {
            center: glam::Vec3::new(0.0, 2.0, 0.0),
            radius: 1.0,
        };
        let mut config = EmitterConfig::new(area, 10.0, 10, MotionLibrary::DEMO_PETAL);
        config.mix = vec![
            (MotionLibrary::DEMO_PETAL, 3e38),
            (MotionLibrary::DEMO_CONFETTI, 3e38),
        ];
        let state = EmitterState::new(&config, EmitterId::new(0), 0, &library).unwrap();
        assert_eq!(state.pick_kind(0.25), MotionLibrary::DEMO_PETAL);
        assert_eq!(state.pick_kind(0.75), MotionLibrary::DEMO_CONFETTI);
        config.mix = vec![
            (MotionLibrary::DEMO_PETAL, 0.0),
            (MotionLibrary::DEMO_CONFETTI, 0.0),
        ];
        let err = EmitterState::new(&config, EmitterId::new(0), 0, &library).unwrap_err();
        assert!(err.to_string().contains("must not all be 0"), "{err}");
    }
}
