//! Filling a [`MotionLibrary`] from the synthesizer: a pool of falls of one body preset,
//! each a different seed, resampled into the library's pose tables.

use crate::synthesis::{Preset, Release, Synthesizer};
use crate::wind::Medium;

use super::error::RuntimeError;
use super::ids::PetalKindId;
use super::motion_library::MotionLibrary;
use crate::InvalidParameter;

/// Seconds cut from the end of each synthesized fall before it enters the pool: the
/// synthesizer turns the body flat over the last 0.15 s before touchdown, and the runtime
/// does its own landing (a petal released lower than the synthesis height must not play the
/// landing in mid-air, and the clip loops from its end if a petal outlasts it).
pub const LANDING_TRIM: f32 = 0.25;

/// Longest loop cross-fade, seconds (at most a quarter of the clip; see
/// [`MotionLibrary::add_synthesized`]).
const LOOP_BLEND: f32 = 0.5;

/// How [`MotionLibrary::add_synthesized`] fills a petal kind's pool from a synthesis
/// [`Preset`].
///
/// This is the seam between the two precision sides: `release_height` is handed to the
/// off-line synthesizer and is `f64` like [`Release::height`]; `tint` is per-frame render data
/// and is `f32` like [`crate::runtime::Instance::tint`].
///
/// ```
/// use freefall_core::runtime::SynthesizedFalls;
/// let pink = SynthesizedFalls {
///     tint: [1.0, 0.72, 0.80, 1.0],
///     count: 32,
///     release_height: 6.0,
///     ..SynthesizedFalls::default()
/// };
/// assert_eq!(pink.seed, 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthesizedFalls {
    /// Linear RGBA tint of the kind's instances (default opaque white).
    pub tint: [f32; 4],
    /// Number of falls in the pool, at least 1 (default 16).
    pub count: usize,
    /// Release height of every fall, m (default 3 m). Choose it at least as high as the
    /// highest emitter so one play covers a whole fall.
    pub release_height: f64,
    /// Seed of the first fall; the others use `seed + 1, seed + 2, …`, wrapping past
    /// `u64::MAX` to 0 (default 0).
    pub seed: u64,
}

impl Default for SynthesizedFalls {
    fn default() -> Self {
        SynthesizedFalls {
            tint: [1.0; 4],
            count: 16,
            release_height: 3.0,
            seed: 0,
        }
    }
}

impl MotionLibrary {
    /// Adds a petal kind named after `preset` (a synthesis preset: body and fluid) holding
    /// `falls.count` synthesized falls from `falls.release_height`, tinted `falls.tint`, and
    /// returns its id. Each fall is stored relative to its release point, minus its last
    /// [`LANDING_TRIM`] seconds.
    ///
    /// A petal that outlives its clip plays it again from the start, so each clip is made
    /// seamless: a fall f of duration T becomes a clip c of duration T′ = T − W
    /// (W = 0.5 s, at most T/4) whose first W seconds cross-fade from the fall's
    /// continuation past T′ into its own start, c(t) = f(t) + (1 − s)(f(T′ + t) − f(T′) −
    /// f(t) + f(0)) for the position and slerp(f(T′ + t), f(t), s) for the rotation, with
    /// s = smoothstep(t / W). Then c(0) after one loop offset is f(T′), and c's velocity and
    /// rotation at 0 are f's at T′: position C1 and rotation continuous across every seam.
    ///
    /// # Errors
    /// [`RuntimeError::InvalidParameter`] for a zero count; the synthesizer's error (e.g. a
    /// release height that is not positive and finite) as [`RuntimeError::Synthesis`]; and
    /// the errors of [`MotionLibrary::add_kind`] and [`MotionLibrary::add_motion`].
    pub fn add_synthesized(
        &mut self,
        synthesizer: &Synthesizer<'_>,
        preset: &Preset,
        falls: &SynthesizedFalls,
    ) -> Result<PetalKindId, RuntimeError> {
        let &SynthesizedFalls {
            tint,
            count,
            release_height,
            seed,
        } = falls;
        if count == 0 {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "count",
                count,
                ">= 1 motion",
            )));
        }
        let synth = synthesizer.clone().with_markov(preset.markov());
        let id = self.add_kind(preset.name, preset.body.length() as f32, tint)?;
        self.set_width(id, preset.body.width() as f32)?;
        self.set_medium(id, Medium::of(&preset.fluid))?;
        let release = Release::from_height(release_height);
        for k in 0..count {
            let fall = synth.synthesize(
                &preset.body,
                &preset.fluid,
                &release,
                seed.wrapping_add(k as u64),
            )?;
            let duration = (fall.duration() - LANDING_TRIM).max(0.5 * fall.duration());
            let blend = LOOP_BLEND.min(0.25 * duration);
            // A whole number n of table intervals: the clip's table ends on its n-th sample,
            // so a loop point between samples would skip the rest of that interval at every
            // seam (a doubled step in position and rotation). `add_motion` floors the
            // duration it is given into intervals, so it gets n + ½ of them, which floors to
            // n however the f32 rounds.
            let rate = f64::from(self.sample_rate());
            let intervals = (f64::from(duration - blend) * rate).floor().max(1.0);
            let looped = (intervals / rate) as f32;
            let table_duration = ((intervals + 0.5) / rate) as f32;
            let (start, _) = fall.pose(0.0);
            let (end, _) = fall.pose(looped);
            self.add_motion(id, table_duration, |t| {
                let (p, q) = fall.pose(t);
                if t >= blend {
                    return (p, q);
                }
                let x = t / blend;
                let s = x * x * (3.0 - 2.0 * x);
                let (p_next, q_next) = fall.pose(looped + t);
                let p = p + (1.0 - s) * ((p_next - end) - (p - start));
                (p, q_next.slerp(q, s).normalize())
            })?;
        }
        Ok(id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment_set::SegmentSet;
    use crate::test_support::tiny_set;
    use glam::Vec3;

    #[test]
    fn synthesized_pool_descends_from_the_release_height() {
        let (infos, frames) = tiny_set();
        let centroids = [[0.0f32; 3]];
        let set = SegmentSet::new(&infos, &frames, &centroids, 16.0).unwrap();
        let synth = Synthesizer::new(set);
        let preset = Preset::petal();
        let mut lib = MotionLibrary::new(60.0).unwrap();
        let falls = SynthesizedFalls {
            count: 4,
            release_height: 3.0,
            seed: 10,
            ..SynthesizedFalls::default()
        };
        let id = lib.add_synthesized(&synth, &preset, &falls).unwrap();
        assert_eq!(lib.kinds()[id.index()].motion_count(), 4);
        assert_eq!(lib.kinds()[id.index()].length, preset.body.length() as f32);
        assert_eq!(lib.kinds()[id.index()].width, preset.body.width() as f32);
        assert_eq!(lib.kinds()[id.index()].medium, Medium::Air);
        for clip in &lib.clips {
            // The synthesized fall goes from 3 m to the ground; trimming the last 0.25 s
            // leaves most of the 3 m drop (a petal descends ~1 m/s: at most ~0.3 m lost,
            // with a wide margin for the slow landing phase).
            let drop = -clip.loop_offset.y;
            assert!(drop > 2.0 && drop <= 3.0 + 1e-3, "drop {drop}");
        }
        assert!(lib.validate().is_ok());
        // The coin preset falls in water: its kind is carried by the current, not the air.
        let short = SynthesizedFalls {
            count: 1,
            release_height: 0.5,
            ..falls
        };
        let coin = lib
            .add_synthesized(&synth, &Preset::coin(), &short)
            .unwrap();
        assert_eq!(lib.kinds()[coin.index()].medium, Medium::Water);
    }

    /// `seed: u64::MAX, count: 2` must not overflow `seed + k` (a panic in debug).
    #[test]
    fn the_last_seed_wraps_to_the_first() {
        let (infos, frames) = tiny_set();
        let centroids = [[0.0f32; 3]];
        let set = SegmentSet::new(&infos, &frames, &centroids, 16.0).unwrap();
        let synth = Synthesizer::new(set);
        let mut lib = MotionLibrary::new(60.0).unwrap();
        let falls = SynthesizedFalls {
            count: 2,
            release_height: 1.0,
            seed: u64::MAX,
            ..SynthesizedFalls::default()
        };
        let id = lib
            .add_synthesized(&synth, &Preset::petal(), &falls)
            .unwrap();
        assert_eq!(lib.kinds()[id.index()].motion_count(), 2);
    }

    /// A petal that outlives its clip loops it: across every seam the position moves on
    /// smoothly and the rotation turns no faster than it does inside the clip. Played here
    /// at 240 frames per second over five loops of each clip, the way the runtime's kernel
    /// plays it (local time wrapped, the base moved on by the loop offset).
    #[test]
    fn looping_a_clip_has_no_jump_at_the_seam() {
        let (infos, frames) = tiny_set();
        let centroids = [[0.0f32; 3]];
        let set = SegmentSet::new(&infos, &frames, &centroids, 16.0).unwrap();
        let synth = Synthesizer::new(set);
        let preset = Preset::leaf();
        let mut lib = MotionLibrary::new(240.0).unwrap();
        let falls = SynthesizedFalls {
            count: 6,
            release_height: 1.0,
            seed: 3,
            ..SynthesizedFalls::default()
        };
        lib.add_synthesized(&synth, &preset, &falls).unwrap();
        let dt = 1.0 / 240.0;
        for clip in &lib.clips {
            let mut poses = Vec::new();
            let mut seams = Vec::new();
            let mut t = 0.0f32;
            let mut base = Vec3::ZERO;
            for frame in 0..(5.0 * clip.duration / dt) as usize {
                if t >= clip.duration {
                    t -= clip.duration;
                    base += clip.loop_offset;
                    seams.push(frame);
                }
                let (p, q) = lib.pose(clip, t);
                poses.push((base + p, q));
                t += dt;
            }
            assert!(seams.len() >= 4);
            let step = |i: usize| {
                let ((p0, q0), (p1, q1)) = (poses[i - 1], poses[i]);
                ((p1 - p0).length(), q0.angle_between(q1))
            };
            let accel = |i: usize| {
                let v = |j: usize| poses[j].0 - poses[j - 1].0;
                (v(i + 1) - v(i)).length()
            };
            let inside = |f: &dyn Fn(usize) -> f32| {
                (2..poses.len() - 1)
                    .filter(|i| seams.iter().all(|s| i.abs_diff(*s) > 2))
                    .map(f)
                    .fold(0.0f32, f32::max)
            };
            let (move_max, turn_max) = (inside(&|i| step(i).0), inside(&|i| step(i).1));
            let accel_max = inside(&accel);
            for &s in &seams {
                let (moved, turned) = step(s);
                assert!(
                    moved <= 1.25 * move_max,
                    "position jump {moved} > {move_max}"
                );
                assert!(
                    turned <= 1.25 * turn_max,
                    "rotation jump {turned} > {turn_max}"
                );
                // C1: the velocity changes across the seam no more than inside the clip.
                let kink = accel(s).max(accel(s - 1));
                assert!(
                    kink <= 1.5 * accel_max + 1e-5,
                    "velocity kink {kink} > {accel_max}"
                );
            }
        }
    }
}
