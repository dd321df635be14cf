//! The per-petal update of one sub-step: what happens to every slot of a field between two
//! instants, written twice over the same physics.
//!
//! - [`scalar`]: the specification. One petal per call, every phase and every world
//!   feature, in plain sequential code: a falling petal samples the wind when its refresh
//!   is due (or its hold is stale), is carried by the held wind, plays its motion (clip
//!   clock, loop, pose-table lookup), turns by its yaw and its eq 5.11 tilt, lands on the
//!   ground or a collider or times out; a resting petal may be lifted by the wind, pushed
//!   or dropped by a changed world, or starts to fade; a fading petal fades out and frees
//!   its slot.
//! - [`fast`]: the same update four petals at a time (one [`lanes::Lanes`] per quantity),
//!   in three passes over a batch of [`BATCH`] slots (wind refresh, the airborne lanes, the
//!   resting and fading ones). It is what [`super::PetalField::step`] runs, and its output is
//!   the scalar kernel's to the bit (tested on fields with every world feature).
//!
//! Both call the same per-petal functions where a petal meets the world ([`contact`]:
//! landing, pick-up, pushes; [`fluid`]: wind per medium), the same tilt forms ([`tilt`]) and
//! the same pose arithmetic ([`pose`]), so the two can only differ in how they walk the
//! slots. The lane tricks the fast kernel relies on are named and tested in [`lanes`]; the
//! per-slot state is in [`state`], the world a petal meets in [`world`].
//!
//! The kernel reads the field's configuration through [`SubStep`] and its slots through
//! [`Chunk`]; it knows nothing of `PetalField` itself.

use std::sync::atomic::AtomicU64;

use super::instance::Instance;
use super::motion_library::MotionLibrary;
use crate::wind::WindSource;

pub(crate) mod contact;
pub(crate) mod fast;
pub(crate) mod fluid;
pub(crate) mod lanes;
pub(crate) mod life;
pub(crate) mod pose;
pub(crate) mod scalar;
pub(crate) mod state;
pub(crate) mod tilt;
pub(crate) mod world;

use contact::ContactRules;
use life::Life;
use state::Quad;

/// Petals per batch: one wind-sampling call (~11 KiB of positions, samples and holds: all
/// of it stays in L1). A whole number of quads.
pub(crate) const BATCH: usize = 128;

const _: () = assert!(BATCH.is_power_of_two(), "indices are masked with BATCH - 1");
const _: () = assert!(BATCH % lanes::LANES == 0, "a batch is whole quads");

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

impl SubStep<'_> {
    /// Whether slot `slot`'s wind refresh is due by the staggered clock: when
    /// (slot + substep) is a multiple of the refresh interval, so that each sub-step samples
    /// an even share of the petals. (A petal with a stale hold samples whatever this says.)
    #[inline]
    pub(crate) fn refresh_due(&self, slot: usize) -> bool {
        (slot as u64 + self.substep) % self.wind_refresh as u64 == 0
    }
}

/// The mutable state of one chunk of slots, starting at slot `first` (a multiple of four):
/// slot `first + i` is `phases[i]`, `instances[i]` and lane i % 4 of `quads[i / 4]`
/// (`quads` has ⌈len / 4⌉ entries; lanes past the end are padding).
pub(crate) struct Chunk<'a> {
    pub(crate) first: usize,
    pub(crate) quads: &'a mut [Quad],
    pub(crate) phases: &'a mut [Life],
    pub(crate) instances: &'a mut [Instance],
}

impl Chunk<'_> {
    /// Slot `i`'s clip index.
    #[inline]
    pub(crate) fn clip(&self, i: usize) -> u32 {
        self.quads[i / lanes::LANES].clip[i % lanes::LANES]
    }
}

/// Which implementation of the kernel a field's step runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// [`fast::advance_chunk`]: what every field runs.
    Fast,
    /// [`scalar::advance_chunk`]: the specification, for the tests that compare the two.
    #[cfg_attr(not(test), allow(dead_code))]
    Scalar,
}

impl Kernel {
    /// Advances `chunk` by one sub-step with this implementation.
    #[inline]
    pub(crate) fn advance_chunk(self, step: &SubStep<'_>, chunk: Chunk<'_>) {
        match self {
            Kernel::Fast => fast::advance_chunk(step, chunk),
            Kernel::Scalar => scalar::advance_chunk(step, chunk),
        }
    }
}
