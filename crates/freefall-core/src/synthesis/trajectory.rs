//! A synthesized fall: poses sampled at a fixed rate, the primitive-motion pieces, and the
//! rest pose on the ground.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::error::SynthesisError;
use crate::regime::Regime;

/// Highest sample rate [`Trajectory::sample_at_fps`] accepts, samples per second.
pub const MAX_SAMPLE_RATE: f32 = 10_000.0;

/// Most samples [`Trajectory::sample_at_fps`] returns for one fall (about 0.5 GB of poses).
pub const MAX_SAMPLES: usize = 10_000_000;

/// One primitive motion of a fall and its time span, seconds from the release.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// The primitive motion.
    pub regime: Regime,
    /// Start time, s.
    pub start: f32,
    /// End time, s.
    pub end: f32,
}

/// One pose of a trajectory at a given time (see [`Trajectory::sample_at_fps`]).
///
/// Serialises (serde) as `{"t", "position": [x, y, z], "rotation": [x, y, z, w], "regime"}`
/// with the regime's snake_case name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySample {
    /// Time since the release, s.
    pub t: f32,
    /// Centre of mass, world metres, y up.
    pub position: Vec3,
    /// Unit quaternion, body rest frame (flat, normal +y, length +x) to world.
    pub rotation: Quat,
    /// The primitive motion at `t`.
    pub regime: Regime,
}

/// A synthesized fall from the release to the ground (y = 0), after which the body lies flat
/// at rest.
///
/// Stored compactly: one position and one rotation (28 bytes) per sample at a fixed rate,
/// the last sample exactly at touchdown. [`Trajectory::pose`] is O(1) and allocates nothing,
/// so a particle system can play one trajectory per object per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    sample_rate: f32,
    duration: f32,
    positions: Vec<[f32; 3]>,
    rotations: Vec<[f32; 4]>,
    pieces: Vec<Piece>,
    joints: Vec<f32>,
}

impl Trajectory {
    /// Builds a trajectory from samples at `i / sample_rate` (the last at `duration`).
    /// Internal: the synthesizer guarantees at least two samples and consistent lengths.
    pub(crate) fn from_parts(
        sample_rate: f32,
        duration: f32,
        positions: Vec<[f32; 3]>,
        rotations: Vec<[f32; 4]>,
        pieces: Vec<Piece>,
        joints: Vec<f32>,
    ) -> Trajectory {
        debug_assert!(positions.len() >= 2 && positions.len() == rotations.len());
        Trajectory {
            sample_rate,
            duration,
            positions,
            rotations,
            pieces,
            joints,
        }
    }

    /// Time from the release to touchdown, s.
    pub fn duration(&self) -> f32 {
        self.duration
    }

    /// The primitive motions in order, covering `[0, duration]`.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Times of the joints between spliced segments (within and between pieces), s.
    pub fn joints(&self) -> &[f32] {
        &self.joints
    }

    /// Samples per second of the stored poses.
    pub fn sample_rate(&self) -> f32 {
        self.sample_rate
    }

    /// Number of stored poses.
    pub fn sample_count(&self) -> usize {
        self.positions.len()
    }

    /// Where the fall starts.
    pub fn release_point(&self) -> Vec3 {
        Vec3::from(self.positions[0])
    }

    /// Where the body comes to rest (y = 0).
    pub fn landing_point(&self) -> Vec3 {
        Vec3::from(self.positions[self.positions.len() - 1])
    }

    /// The pose at time `t` (s): position lerp and rotation nlerp between the two nearest
    /// stored samples. Before 0 (or NaN) it is the release pose; from `duration` on, the body
    /// lies flat at rest where it landed. O(1), no allocation.
    #[inline]
    pub fn pose(&self, t: f32) -> (Vec3, Quat) {
        let n = self.positions.len();
        if t.is_nan() || t <= 0.0 {
            return (
                Vec3::from(self.positions[0]),
                Quat::from_array(self.rotations[0]),
            );
        }
        if t >= self.duration {
            return (
                Vec3::from(self.positions[n - 1]),
                Quat::from_array(self.rotations[n - 1]),
            );
        }
        let u = t * self.sample_rate;
        let i = (u as usize).min(n - 2);
        let t0 = i as f32 / self.sample_rate;
        let t1 = if i + 1 == n - 1 {
            self.duration
        } else {
            (i + 1) as f32 / self.sample_rate
        };
        let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let p = Vec3::from(self.positions[i]).lerp(Vec3::from(self.positions[i + 1]), f);
        let qa = Quat::from_array(self.rotations[i]);
        let mut qb = Quat::from_array(self.rotations[i + 1]);
        if qa.dot(qb) < 0.0 {
            qb = -qb;
        }
        let q = (qa * (1.0 - f) + qb * f).normalize();
        (p, q)
    }

    /// The primitive motion at `t` (the last one from `duration` on, the first before 0).
    pub fn regime_at(&self, t: f32) -> Regime {
        let i = self.pieces.partition_point(|p| p.end <= t);
        self.pieces[i.min(self.pieces.len() - 1)].regime
    }

    /// Poses at `0, 1/fps, 2/fps, …` and a last one exactly at touchdown; the times
    /// strictly increase.
    ///
    /// # Errors
    /// [`SynthesisError::BadSampleRate`] for a rate that is not positive and finite or above
    /// [`MAX_SAMPLE_RATE`], [`SynthesisError::SampleRateTooFine`] for one so high for this
    /// fall's duration that f32 times could not tell consecutive samples apart; [`SynthesisError::TooManySamples`] past
    /// [`MAX_SAMPLES`].
    pub fn sample_at_fps(&self, fps: f32) -> Result<Vec<TrajectorySample>, SynthesisError> {
        if !(fps.is_finite() && fps > 0.0 && fps <= MAX_SAMPLE_RATE) {
            return Err(SynthesisError::BadSampleRate(fps));
        }
        let count = (f64::from(self.duration) * f64::from(fps)).ceil();
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(SynthesisError::TooManySamples {
                samples: count,
                max: MAX_SAMPLES,
            });
        }
        // f32 times near the end of the fall are spaced by one ulp of the duration; the
        // sample interval must be well above that for the times to increase.
        let ulp = f32::from_bits(self.duration.to_bits() + 1) - self.duration;
        if f64::from(ulp) * 4.0 > 1.0 / f64::from(fps) {
            return Err(SynthesisError::SampleRateTooFine {
                rate: fps,
                duration: self.duration,
                ulp,
                max: (1.0 / (4.0 * f64::from(ulp))).floor() as f32,
            });
        }
        let frames = count as usize;
        let mut out = Vec::with_capacity(frames + 1);
        for i in 0..frames {
            let t = (i as f64 / f64::from(fps)) as f32;
            if t >= self.duration {
                break;
            }
            out.push(self.sample(t));
        }
        out.push(self.sample(self.duration));
        Ok(out)
    }

    fn sample(&self, t: f32) -> TrajectorySample {
        let (position, rotation) = self.pose(t);
        TrajectorySample {
            t,
            position,
            rotation,
            regime: self.regime_at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    fn line() -> Trajectory {
        // Straight drop from 1 m at 1 m/s, samples every 0.25 s, touchdown at 1.0 s.
        let positions = (0..5).map(|i| [0.0, 1.0 - i as f32 * 0.25, 0.0]).collect();
        let rotations = vec![[0.0, 0.0, 0.0, 1.0]; 5];
        let pieces = vec![
            Piece {
                regime: Regime::SteadyDescent,
                start: 0.0,
                end: 0.5,
            },
            Piece {
                regime: Regime::Fluttering,
                start: 0.5,
                end: 1.0,
            },
        ];
        Trajectory::from_parts(4.0, 1.0, positions, rotations, pieces, vec![0.5])
    }

    #[test]
    fn pose_interpolates_and_rests_on_the_ground() {
        let t = line();
        let (p, _) = t.pose(0.375);
        assert_close!(p.y, 0.625, abs = 1e-6);
        assert_eq!(t.pose(5.0).0, Vec3::ZERO);
        assert_eq!(t.pose(f32::NAN).0, Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(t.regime_at(0.2), Regime::SteadyDescent);
        assert_eq!(t.regime_at(0.7), Regime::Fluttering);
        assert_eq!(t.regime_at(9.0), Regime::Fluttering);
    }

    #[test]
    fn samples_round_trip_through_json() {
        let s = line().sample_at_fps(4.0).unwrap();
        let text = serde_json::to_string(&s).unwrap();
        assert!(text.contains("\"regime\":\"fluttering\""), "{text}");
        let back: Vec<TrajectorySample> = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn fps_sampling_ends_at_touchdown() {
        let s = line().sample_at_fps(3.0).unwrap();
        assert_eq!(s.len(), 4);
        assert_eq!(s.last().unwrap().t, 1.0);
        assert_eq!(s.last().unwrap().position.y, 0.0);
        assert!(line().sample_at_fps(0.0).is_err());
        assert!(line().sample_at_fps(f32::NAN).is_err());
    }

    /// Rates past the bound are errors (1e9 would allocate 150 GB, 3e38 wrap the frame
    /// count), and sample times strictly increase at the highest rate.
    #[test]
    fn sample_rates_are_bounded_and_times_increase() {
        let fall = line();
        for fps in [1e9, 3e38, MAX_SAMPLE_RATE * 2.0, f32::INFINITY, 0.0, -1.0] {
            assert!(
                matches!(
                    fall.sample_at_fps(fps),
                    Err(SynthesisError::BadSampleRate(_))
                ),
                "{fps}"
            );
        }
        let samples = fall.sample_at_fps(MAX_SAMPLE_RATE).unwrap();
        assert_eq!(samples.len(), 10_001);
        assert!(samples.windows(2).all(|w| w[1].t > w[0].t));
    }
}
