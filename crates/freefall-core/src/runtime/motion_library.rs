//! The pool of pre-synthesized motions that petals play, resampled once into compact
//! fixed-rate pose tables so the per-frame kernel is a table lookup and an interpolation.
//!
//! A motion is any pose function `t ↦ (position, rotation)` over a duration: a trajectory
//! from the synthesizer (Markov chain + motion graph over the segment database), or an
//! analytic motion. Positions are stored relative to the pose at t = 0, rotations as unit
//! quaternions (rest frame → world, before the petal's own yaw), with consecutive samples
//! sign-aligned so plain normalised lerp never takes the long way round.
//!
//! One table for every use: per sample a 64-byte record (`PoseSpan`) holding the sample and
//! its change to the next one, so that the kernel's lookup is one aligned cache line and
//! one multiply-add per lane. A motion's last sample closes its records with a zero
//! change, so the samples themselves (what spawning, the GPU tables and
//! [`MotionLibrary::pose`] read) are the records' starts, exactly.

use glam::{Quat, Vec3, Vec4};

use super::error::RuntimeError;
use super::ids::PetalKindId;
use super::rng::SpawnRng;
use crate::wind::Medium;
use crate::InvalidParameter;

/// One sample of a motion table and the interval after it, as the per-frame kernel reads
/// it: the pose at the sample and its change to the next sample, so that the linear
/// interpolation at fraction a is `start + delta · a` (one multiply-add per lane, no
/// subtraction). The deltas are the f32 differences a lookup would otherwise compute, so
/// the result is the same to the bit. A motion's last sample has zero deltas (no interval
/// follows; no lookup reads them). 64 bytes, one cache line: a lookup is one record.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PoseSpan {
    /// Offset from the motion's start at the sample `[x, y, z, 0]`, metres.
    offset: Vec4,
    /// Rotation at the sample `[x, y, z, w]` (unit, sign-aligned with the previous one).
    rotation: Vec4,
    /// Offset at the next sample minus at this one.
    offset_delta: Vec4,
    /// Rotation at the next sample minus at this one.
    rotation_delta: Vec4,
}

impl PoseSpan {
    /// The sample (`offset`, `rotation`), its deltas still zero.
    fn at(offset: Vec3, rotation: Quat) -> Self {
        PoseSpan {
            offset: offset.extend(0.0),
            rotation: Vec4::from(rotation),
            ..PoseSpan::default()
        }
    }

    /// The linear interpolations of offset and rotation at fraction `a` of the interval:
    /// `start + delta · a` per lane (the rotation not yet unit).
    #[inline(always)]
    pub(crate) fn lerp(&self, a: f32) -> (Vec4, Vec4) {
        (
            self.offset + self.offset_delta * a,
            self.rotation + self.rotation_delta * a,
        )
    }

    /// Sets the deltas to the next sample `next`.
    fn close(&mut self, next: &PoseSpan) {
        self.offset_delta = next.offset - self.offset;
        self.rotation_delta = next.rotation - self.rotation;
    }
}

/// Where one motion lives in the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clip {
    /// Index of its first sample (and first interval) in the table.
    pub(crate) first: u32,
    /// Number of intervals (samples − 1), at least 1.
    pub(crate) intervals: u32,
    /// Playable duration, seconds: `intervals / sample_rate`.
    pub(crate) duration: f32,
    /// Position of the last sample relative to the first: how far one play moves the petal.
    pub(crate) loop_offset: Vec3,
    /// Petal kind this motion belongs to.
    pub(crate) kind: u32,
    /// `intervals − 1` as f32 (exact: at most [`MAX_MOTION_INTERVALS`]), the last interval
    /// a lookup may use.
    pub(crate) last_interval: f32,
}

/// A kind of petal a field spawns: its name, reference size, tint and pool of motions.
///
/// Not a [`crate::synthesis::Preset`] (a body, a fluid and a release height for the
/// synthesizer): [`MotionLibrary::add_synthesized`] turns one of those into a kind.
#[derive(Clone, Debug, PartialEq)]
pub struct PetalKind {
    /// Name, e.g. `"petal"`.
    pub name: String,
    /// Length of the body the motions were made for, metres (along the rest frame's +x):
    /// a petal of relative size s renders with `Instance::scale = length · s`.
    pub length: f32,
    /// Width of the body, metres (along the rest frame's +z; a petal of relative size s is
    /// `width · s` wide). Equal to `length` unless set with [`MotionLibrary::set_width`].
    pub width: f32,
    /// Linear RGBA tint given to its instances (alpha is the fade).
    pub tint: [f32; 4],
    /// The fluid it falls in: its petals are carried by that medium's wind (the field's
    /// wind for air, its current for water). Air unless set with
    /// [`MotionLibrary::set_medium`]; [`MotionLibrary::add_synthesized`] takes it from the
    /// preset's fluid.
    pub medium: Medium,
    pub(crate) first_clip: u32,
    pub(crate) clip_count: u32,
}

impl PetalKind {
    /// Number of motions in this kind's pool.
    pub fn motion_count(&self) -> usize {
        self.clip_count as usize
    }

    /// Indices of its motions among [`MotionLibrary::clip`]'s: kinds own consecutive
    /// ranges, in the order they were added.
    pub fn motions(&self) -> std::ops::Range<usize> {
        self.first_clip as usize..(self.first_clip + self.clip_count) as usize
    }

    /// Width over length (dimensionless): what a renderer scales its unit-length mesh by
    /// across, since [`super::Instance::scale`] carries the length only.
    pub fn aspect(&self) -> f32 {
        self.width / self.length
    }
}

/// One motion of a [`MotionLibrary`] as plain numbers ([`MotionLibrary::clip`]), for a
/// backend that plays the pose tables itself: a spawned petal picks one of its kind's
/// motions, plays it from the start, and at its end shifts by `loop_offset` and plays it
/// again.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct MotionClip {
    /// The kind it belongs to.
    pub kind: PetalKindId,
    /// Number of intervals of its table (its samples are one more).
    pub intervals: u32,
    /// Playable duration, seconds (`intervals / sample_rate`).
    pub duration: f32,
    /// Position of its last sample relative to its first, metres: how far one play moves
    /// the petal.
    pub loop_offset: Vec3,
}

/// Pose tables of every motion of every kind, sampled at one fixed rate.
///
/// Build one with [`MotionLibrary::new`], [`MotionLibrary::add_kind`] and
/// [`MotionLibrary::add_motion`], or take the analytic [`MotionLibrary::demo`].
/// Motions of a kind must be added right after the kind, before the next kind.
#[derive(Clone, Debug)]
pub struct MotionLibrary {
    sample_rate: f32,
    /// Every motion's samples, each with its interval to the next ([`PoseSpan`]).
    spans: Vec<PoseSpan>,
    pub(crate) clips: Vec<Clip>,
    kinds: Vec<PetalKind>,
}

/// Most pose samples a [`MotionLibrary`] holds: 2²⁶ (4 GiB at 64 bytes per sample, the
/// sample with its interval to the next; a petal preset's pool at 60 Hz is a few thousand
/// samples).
pub const MAX_LIBRARY_SAMPLES: usize = 1 << 26;

/// Most sample intervals one motion has: 2²² (19.4 hours at 60 Hz). The petal's clock is an
/// f32 of seconds: past 2²² intervals its resolution is coarser than a quarter interval,
/// so a longer motion could not be played smoothly anyway; below 2²³ a table index is an
/// exact f32, which the kernel's four-lane lookup relies on.
pub const MAX_MOTION_INTERVALS: u32 = 1 << 22;

impl MotionLibrary {
    /// The `"petal"` kind of [`MotionLibrary::demo`].
    pub const DEMO_PETAL: PetalKindId = PetalKindId::new(0);
    /// The `"confetti"` kind of [`MotionLibrary::demo`].
    pub const DEMO_CONFETTI: PetalKindId = PetalKindId::new(1);

    /// An empty library sampling every motion at `sample_rate_hz` (e.g. 60 Hz; must be
    /// finite and in [1, 10 000]: below 1 Hz a fall of a few seconds would not fill one
    /// table interval, so the library could never hold a motion).
    pub fn new(sample_rate_hz: f32) -> Result<Self, RuntimeError> {
        if !(sample_rate_hz.is_finite() && (1.0..=10_000.0).contains(&sample_rate_hz)) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "sample_rate_hz",
                sample_rate_hz,
                "finite, in [1, 10000] Hz",
            )));
        }
        Ok(MotionLibrary {
            sample_rate: sample_rate_hz,
            spans: Vec::new(),
            clips: Vec::new(),
            kinds: Vec::new(),
        })
    }

    /// Adds a kind with no motions yet; `length` (metres, > 0) is the size of the body its
    /// motions describe and `tint` the linear RGBA colour of its instances.
    pub fn add_kind(
        &mut self,
        name: impl Into<String>,
        length: f32,
        tint: [f32; 4],
    ) -> Result<PetalKindId, RuntimeError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "length",
                length,
                "finite and > 0 m",
            )));
        }
        if !tint.iter().all(|c| c.is_finite()) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "tint",
                tint,
                "finite RGBA",
            )));
        }
        self.kinds.push(PetalKind {
            name: name.into(),
            length,
            width: length,
            tint,
            medium: Medium::Air,
            first_clip: self.clips.len() as u32,
            clip_count: 0,
        });
        Ok(PetalKindId::new(self.kinds.len() - 1))
    }

    /// Sets the width of `kind`, metres (finite, > 0); see [`PetalKind::width`].
    pub fn set_width(&mut self, kind: PetalKindId, width: f32) -> Result<(), RuntimeError> {
        if !(width.is_finite() && width > 0.0) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "width",
                width,
                "finite and > 0 m",
            )));
        }
        let k = self
            .kinds
            .get_mut(kind.index())
            .ok_or(RuntimeError::UnknownKind(kind))?;
        k.width = width;
        Ok(())
    }

    /// Sets the medium `kind` falls in (see [`PetalKind::medium`]).
    pub fn set_medium(&mut self, kind: PetalKindId, medium: Medium) -> Result<(), RuntimeError> {
        let k = self
            .kinds
            .get_mut(kind.index())
            .ok_or(RuntimeError::UnknownKind(kind))?;
        k.medium = medium;
        Ok(())
    }

    /// Resamples the motion `pose(t)` for t in [0, duration] (seconds) into the table of
    /// `kind`, which must be the most recently added kind. The playable duration is
    /// rounded down to whole sample intervals and must hold at least one and at most
    /// [`MAX_MOTION_INTERVALS`]. Every sample must
    /// be finite with a unit rotation, and the motion must lose height overall (a petal
    /// playing it has to land eventually).
    pub fn add_motion(
        &mut self,
        kind: PetalKindId,
        duration: f32,
        mut pose: impl FnMut(f32) -> (Vec3, Quat),
    ) -> Result<(), RuntimeError> {
        if kind.index() >= self.kinds.len() {
            return Err(RuntimeError::UnknownKind(kind));
        }
        if kind.index() + 1 != self.kinds.len() {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "kind",
                kind,
                "the most recently added kind",
            )));
        }
        let kind = kind.index();
        let intervals = (duration as f64 * self.sample_rate as f64).floor();
        if !(duration.is_finite() && intervals >= 1.0) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "duration",
                duration,
                "finite and at least one sample interval",
            )));
        }
        if self.spans.len() as f64 + intervals + 1.0 > MAX_LIBRARY_SAMPLES as f64 {
            return Err(RuntimeError::LibraryTooLarge);
        }
        if intervals > MAX_MOTION_INTERVALS as f64 {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "duration",
                duration,
                "at most MAX_MOTION_INTERVALS (2^22) sample intervals",
            )));
        }
        self.spans
            .try_reserve(intervals as usize + 1)
            .map_err(|_| RuntimeError::OutOfMemory("motion library samples"))?;
        let intervals = intervals as u32;
        let motion = self.kinds[kind].clip_count as usize;
        let bad = |time: f32, kinds: &[PetalKind]| RuntimeError::BadMotionSample {
            kind: kinds[kind].name.clone(),
            motion,
            time,
        };
        let first = self.spans.len();
        let (origin, _) = pose(0.0);
        let mut previous = Quat::IDENTITY;
        for k in 0..=intervals {
            let t = k as f32 / self.sample_rate;
            let (p, q) = pose(t);
            let unit = (q.length_squared() - 1.0).abs() < 1e-3;
            if !(p.is_finite() && q.is_finite() && unit) {
                self.spans.truncate(first);
                return Err(bad(t, &self.kinds));
            }
            let mut q = q.normalize();
            if k > 0 && q.dot(previous) < 0.0 {
                q = -q;
            }
            previous = q;
            let sample = PoseSpan::at(p - origin, q);
            if let Some(previous) = self.spans[first..].last_mut() {
                previous.close(&sample);
            }
            self.spans.push(sample);
        }
        let loop_offset = self.spans[first + intervals as usize].offset.truncate();
        if loop_offset.y >= 0.0 || loop_offset.y.is_nan() {
            self.spans.truncate(first);
            return Err(RuntimeError::NonDescendingMotion {
                kind: self.kinds[kind].name.clone(),
                motion,
                drop: -loop_offset.y,
            });
        }
        self.clips.push(Clip {
            first: first as u32,
            intervals,
            duration: intervals as f32 / self.sample_rate,
            loop_offset,
            kind: kind as u32,
            last_interval: (intervals - 1) as f32,
        });
        self.kinds[kind].clip_count += 1;
        Ok(())
    }

    /// An analytic library for examples, tests and benchmarks, independent of the segment
    /// database: kinds `"petal"` (3 × 2 cm, pink, fluttering zig-zag with side-to-side
    /// rocking, ~1 m/s descent) and `"confetti"` (1.5 × 1 cm, gold, tumbling with a drift,
    /// ~0.8 m/s),
    /// `motions_per_preset` motions each with amplitudes, periods and phases drawn from
    /// `seed`. Illustrative, not physical: use the synthesizer's trajectories for that.
    pub fn demo(motions_per_preset: usize, seed: u64) -> Self {
        let mut lib = MotionLibrary::new(60.0).expect("60 Hz is a valid rate");
        let n = motions_per_preset.max(1);
        let petal = lib
            .add_kind("petal", 0.03, [1.0, 0.72, 0.80, 1.0])
            .expect("valid kind");
        debug_assert_eq!(petal, Self::DEMO_PETAL);
        lib.set_width(petal, 0.02).expect("valid width");
        for m in 0..n {
            let mut rng = SpawnRng::new(seed, m as u32, 0);
            let amplitude = 0.05 + 0.10 * rng.unit(); // m
            let period = 0.6 + 0.6 * rng.unit(); // s, one full zig-zag
            let descent = 0.8 + 0.4 * rng.unit(); // m/s
            let tilt = 0.3 + 0.4 * rng.unit(); // rad
            let w = std::f32::consts::TAU / period;
            // Two full periods per clip so the loop seam is smooth (pose periodic, drift linear).
            lib.add_motion(petal, 2.0 * period, |t| {
                let s = (w * t).sin();
                let c = (w * t).cos();
                // Rises slightly at the turning points (|s| = 1), as real flutter does.
                let p = Vec3::new(amplitude * s, -descent * t + 0.01 * s * s, 0.0);
                let q = Quat::from_rotation_z(tilt * c) * Quat::from_rotation_x(0.2 * tilt * s);
                (p, q)
            })
            .expect("analytic motion is valid");
        }
        let confetti = lib
            .add_kind("confetti", 0.015, [1.0, 0.84, 0.25, 1.0])
            .expect("valid kind");
        debug_assert_eq!(confetti, Self::DEMO_CONFETTI);
        lib.set_width(confetti, 0.01).expect("valid width");
        for m in 0..n {
            let mut rng = SpawnRng::new(seed, m as u32, 1);
            let period = 0.3 + 0.3 * rng.unit(); // s per turn
            let drift = 0.1 + 0.3 * rng.unit(); // m/s sideways
            let descent = 0.6 + 0.4 * rng.unit(); // m/s
            let w = std::f32::consts::TAU / period;
            lib.add_motion(confetti, 3.0 * period, |t| {
                let p = Vec3::new(drift * t, -descent * t + 0.005 * (2.0 * w * t).sin(), 0.0);
                (p, Quat::from_rotation_z(w * t))
            })
            .expect("analytic motion is valid");
        }
        lib
    }

    /// Sample rate of every table, Hz.
    pub fn sample_rate(&self) -> f32 {
        self.sample_rate
    }

    /// The kinds, indexed by [`PetalKindId`].
    pub fn kinds(&self) -> &[PetalKind] {
        &self.kinds
    }

    /// Total number of motions over all kinds.
    pub fn motion_count(&self) -> usize {
        self.clips.len()
    }

    /// Motion `index` (0-based over all kinds, [`PetalKind::motions`] gives each kind's), or
    /// `None` past [`MotionLibrary::motion_count`].
    pub fn clip(&self, index: usize) -> Option<MotionClip> {
        self.clips.get(index).map(|c| MotionClip {
            kind: PetalKindId::new(c.kind as usize),
            intervals: c.intervals,
            duration: c.duration,
            loop_offset: c.loop_offset,
        })
    }

    /// The stored pose samples of motion `index`, `intervals + 1` of them at
    /// [`MotionLibrary::sample_rate`]: `(offset from the motion's start, metres; unit
    /// rotation)`, exactly the f32 values the runtime interpolates between (consecutive
    /// rotations sign-aligned, so a component-wise lerp takes the short way). Empty past
    /// [`MotionLibrary::motion_count`].
    pub fn clip_poses(&self, index: usize) -> impl ExactSizeIterator<Item = (Vec3, Quat)> + '_ {
        let range = self.clips.get(index).map_or(0..0, |c| {
            c.first as usize..(c.first + c.intervals + 1) as usize
        });
        range.map(|i| {
            let (offset, rotation) = self.sample(i as u32);
            (Vec3::from_array(offset), Quat::from_array(rotation))
        })
    }

    /// Bytes held by the pose table: 64 bytes per sample (the sample and its interval to
    /// the next one).
    pub fn table_bytes(&self) -> usize {
        self.spans.len() * std::mem::size_of::<PoseSpan>()
    }

    /// Sample `index` of the table (a clip's samples are `first ..= first + intervals`):
    /// its offset from the motion's start, metres, and its unit rotation `[x, y, z, w]`.
    pub(crate) fn sample(&self, index: u32) -> ([f32; 3], [f32; 4]) {
        let s = &self.spans[index as usize];
        (s.offset.truncate().to_array(), s.rotation.to_array())
    }

    /// Pose of clip `clip` at local time `t` in [0, duration): linear interpolation of the
    /// offset, normalised lerp of the (sign-aligned) rotation.
    #[inline]
    pub(crate) fn pose(&self, clip: &Clip, t: f32) -> (Vec3, Quat) {
        let f = t * self.sample_rate;
        // `t < duration` so f < intervals; the min() guards the f32 rounding at the end.
        let i = (f as u32).min(clip.intervals - 1);
        let a = f - i as f32;
        let span = &self.spans[(clip.first + i) as usize];
        let q = (span.rotation + span.rotation_delta * a).normalize();
        let p = span.offset + span.offset_delta * a;
        (p.truncate(), Quat::from_vec4(q))
    }

    /// The record of sample `index` and the interval after it (the kernel's pose lookups
    /// read these; `kernel::pose`).
    #[inline(always)]
    pub(crate) fn span(&self, index: usize) -> &PoseSpan {
        &self.spans[index]
    }

    /// Checks there is a kind and every kind has at least one motion.
    pub(crate) fn validate(&self) -> Result<(), RuntimeError> {
        if self.kinds.is_empty() {
            return Err(RuntimeError::EmptyLibrary);
        }
        for p in &self.kinds {
            if p.clip_count == 0 {
                return Err(RuntimeError::KindWithoutMotions(p.name.clone()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_rate_too_low_to_hold_a_motion_is_refused() {
        // 1e-45 Hz is refused: no motion could ever fit.
        for hz in [1e-45, 0.5, 0.0, -1.0, f32::NAN, 10_001.0] {
            assert!(MotionLibrary::new(hz).is_err(), "{hz}");
        }
        assert!(MotionLibrary::new(1.0).is_ok());
    }

    #[test]
    fn table_reproduces_the_source_at_sample_points_and_interpolates_between() {
        let mut lib = MotionLibrary::new(10.0).unwrap();
        let p = lib.add_kind("line", 0.1, [1.0; 4]).unwrap();
        lib.add_motion(p, 1.0, |t| {
            (Vec3::new(t, -2.0 * t, 0.0), Quat::from_rotation_y(t))
        })
        .unwrap();
        let clip = lib.clips[0];
        assert_eq!(clip.intervals, 10);
        assert!((clip.loop_offset - Vec3::new(1.0, -2.0, 0.0)).length() < 1e-6);
        let (pos, rot) = lib.pose(&clip, 0.35);
        assert!((pos - Vec3::new(0.35, -0.7, 0.0)).length() < 1e-6);
        // nlerp between 0.3 and 0.4 rad about y is within 1e-4 rad of slerp at 0.35.
        assert!(rot.angle_between(Quat::from_rotation_y(0.35)) < 1e-4);
    }

    #[test]
    fn rejects_non_descending_nan_and_short_motions() {
        let mut lib = MotionLibrary::new(60.0).unwrap();
        let p = lib.add_kind("bad", 0.1, [1.0; 4]).unwrap();
        assert!(matches!(
            lib.add_motion(p, 1.0, |t| (Vec3::new(0.0, t, 0.0), Quat::IDENTITY)),
            Err(RuntimeError::NonDescendingMotion { .. })
        ));
        assert!(matches!(
            lib.add_motion(p, 1.0, |t| (Vec3::splat(t / (t - 0.5)), Quat::IDENTITY)),
            Err(RuntimeError::BadMotionSample { .. })
        ));
        assert!(matches!(
            lib.add_motion(p, 0.001, |t| (Vec3::new(0.0, -t, 0.0), Quat::IDENTITY)),
            Err(RuntimeError::InvalidParameter(_))
        ));
        assert!(lib.spans.is_empty());
        assert!(matches!(
            lib.validate(),
            Err(RuntimeError::KindWithoutMotions(_))
        ));
    }

    /// Sizes past the limits are errors before anything is allocated (a motion of
    /// u32::MAX samples or a field of billions of petals would abort the process).
    #[test]
    fn oversized_libraries_and_fields_are_errors() {
        let mut lib = MotionLibrary::new(10_000.0).unwrap();
        let p = lib.add_kind("long", 0.1, [1.0; 4]).unwrap();
        let duration = (MAX_LIBRARY_SAMPLES as f32) / 10_000.0 + 1.0;
        let mut calls = 0u64;
        let r = lib.add_motion(p, duration, |t| {
            calls += 1;
            (Vec3::new(0.0, -t, 0.0), Quat::IDENTITY)
        });
        assert_eq!(r, Err(RuntimeError::LibraryTooLarge));
        assert!(calls <= 1, "{calls} samples computed before the refusal");
        let area = crate::runtime::EmitterArea::Disk {
            center: Vec3::new(0.0, 3.0, 0.0),
            radius: 1.0,
        };
        let budget = crate::runtime::MAX_TOTAL_BUDGET as usize;
        let emitters = vec![
            crate::runtime::EmitterConfig::new(area, 1.0, budget, MotionLibrary::DEMO_PETAL),
            crate::runtime::EmitterConfig::new(area, 1.0, 1, MotionLibrary::DEMO_PETAL),
        ];
        let config = crate::runtime::FieldConfig::new(1, emitters);
        let r = crate::runtime::PetalField::new(config, MotionLibrary::demo(8, 1));
        assert!(
            matches!(r, Err(RuntimeError::BudgetTooLarge(n)) if n == budget as u64 + 1),
            "{:?}",
            r.err()
        );
    }

    #[test]
    fn a_motion_longer_than_the_clock_resolves_is_refused() {
        let mut lib = MotionLibrary::new(60.0).unwrap();
        let kind = lib.add_kind("k", 0.01, [1.0; 4]).unwrap();
        let too_long = (MAX_MOTION_INTERVALS as f32 + 10.0) / 60.0;
        let err = lib
            .add_motion(kind, too_long, |t| {
                (Vec3::new(0.0, -t, 0.0), Quat::IDENTITY)
            })
            .unwrap_err();
        assert!(matches!(
            err,
            RuntimeError::InvalidParameter(InvalidParameter {
                name: "duration",
                ..
            })
        ));
    }

    #[test]
    fn one_record_per_sample_and_the_samples_are_the_source() {
        let lib = MotionLibrary::demo(4, 9);
        // One 64-byte record per sample: intervals + 1 per clip.
        let samples: u32 = lib.clips.iter().map(|c| c.intervals + 1).sum();
        assert_eq!(lib.table_bytes(), samples as usize * 64);
        // The samples read back are the ones the source gave (the last one of each clip
        // is its loop offset, not a start plus a rounded delta).
        let mut exact = MotionLibrary::new(10.0).unwrap();
        let k = exact.add_kind("k", 0.1, [1.0; 4]).unwrap();
        let source = |t: f32| {
            let p = Vec3::new(1e-7 * t, -0.3 - 3.7 * t * t, 1e3 * t);
            (p, Quat::from_rotation_z(0.7 * t))
        };
        exact.add_motion(k, 1.0, source).unwrap();
        let origin = source(0.0).0;
        for i in 0..=10 {
            let (p, q) = source(i as f32 / 10.0);
            let (offset, rotation) = exact.sample(i);
            assert_eq!(offset, (p - origin).to_array(), "sample {i}");
            assert_eq!(rotation, q.normalize().to_array(), "sample {i}");
        }
        assert_eq!(exact.clips[0].loop_offset.to_array(), exact.sample(10).0);
    }

    #[test]
    fn rotations_are_sign_aligned_for_nlerp() {
        let mut lib = MotionLibrary::new(30.0).unwrap();
        let p = lib.add_kind("spin", 0.1, [1.0; 4]).unwrap();
        // Fast spin: the raw quaternion flips sign every turn.
        lib.add_motion(p, 2.0, |t| {
            (Vec3::new(0.0, -t, 0.0), Quat::from_rotation_z(9.0 * t))
        })
        .unwrap();
        for i in 0..lib.clips[0].intervals {
            let a = glam::Vec4::from_array(lib.sample(i).1);
            let b = glam::Vec4::from_array(lib.sample(i + 1).1);
            assert!(a.dot(b) >= 0.0);
        }
    }
}
