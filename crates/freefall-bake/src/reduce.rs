//! Keyframe reduction: drop the keys that interpolation between their neighbours already
//! reproduces within a tolerance.
//!
//! Each channel is reduced on its own by the Douglas–Peucker scheme: keep the first and the
//! last key; between two kept keys find the original sample that the interpolation between
//! them misses most, and if it misses by more than the tolerance keep it and recurse on both
//! halves. The reconstruction uses what a glTF viewer uses for `LINEAR` samplers: linear
//! interpolation for translation and scale, spherical linear interpolation (slerp) for
//! rotation. So by construction every original sample is reproduced within the tolerance.
//!
//! Rotation keys are also never left more than [`MAX_KEY_ROTATION_DEGREES`] apart: a slerp
//! between quaternions whose dot product is negative goes the long way round in some viewers
//! and the short way in others, and viewers that lerp the components and normalise (Blender
//! does) drift from slerp as the angle grows: by at most 0.9° between keys 90° apart, 2.2°
//! at 120°, 8.1° at 180°. The reducer never drops a key that would leave two kept keys
//! further apart than the limit; the samples themselves are made no further apart before
//! reduction (the exporter inserts keys between samples that are, see
//! [`crate::GltfAsset`]), so the limit holds for every written key.
//!
//! A pose with a scale ([`keep_pose`]) also keeps every zero-scale key next to a non-zero
//! one, so a node that jumps while hidden (a recycled storm slot) still jumps hidden after
//! reduction.

use glam::{Quat, Vec3};

use crate::error::BakeError;
use freefall_core::InvalidParameter;

/// The largest rotation between two consecutive kept rotation keys, degrees.
pub const MAX_KEY_ROTATION_DEGREES: f32 = 120.0;

/// How far a reduced animation may stray from the baked samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest position error, metres (also used for the scale, which is a length). 0 keeps
    /// every translation and scale key.
    pub position: f32,
    /// Largest rotation error, degrees. 0 keeps every rotation key.
    pub angle_degrees: f32,
}

impl Tolerance {
    /// No reduction: every sample becomes a key.
    pub const EXACT: Tolerance = Tolerance {
        position: 0.0,
        angle_degrees: 0.0,
    };

    /// A checked tolerance: both values finite and ≥ 0, the angle at most 180°.
    pub fn new(position: f32, angle_degrees: f32) -> Result<Tolerance, BakeError> {
        if !(position.is_finite() && position >= 0.0) {
            return Err(BakeError::from(InvalidParameter::new(
                "position tolerance",
                position,
                "finite and >= 0 m",
            )));
        }
        if !(angle_degrees.is_finite() && (0.0..=180.0).contains(&angle_degrees)) {
            return Err(BakeError::from(InvalidParameter::new(
                "angle tolerance",
                angle_degrees,
                "in [0, 180] degrees",
            )));
        }
        Ok(Tolerance {
            position,
            angle_degrees,
        })
    }
}

impl Default for Tolerance {
    /// 1 mm and 0.5°: below what a viewer can see on centimetre-sized petals.
    fn default() -> Self {
        Tolerance {
            position: 0.001,
            angle_degrees: 0.5,
        }
    }
}

/// Angle of the rotation that turns `a` into `b`, radians, accurate for small angles too
/// (from the chord |a ∓ b| = 2 sin(θ/4) rather than an arccosine near 1).
pub fn rotation_angle(a: Quat, b: Quat) -> f32 {
    let (a, b) = (
        glam::Vec4::from(a).as_dvec4(),
        glam::Vec4::from(b).as_dvec4(),
    );
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let chord: f64 = (a - b).length().min(2.0);
    (4.0 * (0.5 * chord).asin()) as f32
}

/// The value at `t` of a linear interpolation between keys `(t0, a)` and `(t1, b)`.
fn fraction(t0: f32, t1: f32, t: f32) -> f32 {
    if t1 > t0 {
        ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Indices of the keys to keep (ascending, first and last included) from samples `values`
/// at `times` (strictly increasing), such that linear interpolation between kept keys is
/// within `tolerance` (Euclidean distance) of every sample. `tolerance == 0` keeps all.
pub fn keep_linear(times: &[f32], values: &[Vec3], tolerance: f32) -> Vec<usize> {
    debug_assert_eq!(times.len(), values.len());
    douglas_peucker(
        times.len(),
        tolerance,
        |i, j, k| {
            let f = fraction(times[i], times[j], times[k]);
            values[i].lerp(values[j], f).distance(values[k])
        },
        |_, _| true,
    )
}

/// As [`keep_linear`] for a scalar channel (the scale).
pub fn keep_scalar(times: &[f32], values: &[f32], tolerance: f32) -> Vec<usize> {
    debug_assert_eq!(times.len(), values.len());
    douglas_peucker(
        times.len(),
        tolerance,
        |i, j, k| {
            let f = fraction(times[i], times[j], times[k]);
            (values[i] + (values[j] - values[i]) * f - values[k]).abs()
        },
        |_, _| true,
    )
}

/// Indices of the rotation keys to keep such that slerp between kept keys is within
/// `tolerance_degrees` of every sample, and no two consecutive kept keys are more than
/// [`MAX_KEY_ROTATION_DEGREES`] apart (provided no two consecutive samples are: the reducer
/// only drops keys, it inserts none). `rotations` must be unit quaternions, sign-aligned
/// (consecutive dot products ≥ 0). `tolerance_degrees == 0` keeps all.
pub fn keep_slerp(times: &[f32], rotations: &[Quat], tolerance_degrees: f32) -> Vec<usize> {
    debug_assert_eq!(times.len(), rotations.len());
    let max_step = MAX_KEY_ROTATION_DEGREES.to_radians();
    douglas_peucker(
        times.len(),
        tolerance_degrees.to_radians(),
        |i, j, k| {
            let f = fraction(times[i], times[j], times[k]);
            rotation_angle(rotations[i].slerp(rotations[j], f), rotations[k])
        },
        |i, j| {
            rotations[i].dot(rotations[j]) > 0.0
                && rotation_angle(rotations[i], rotations[j]) <= max_step
        },
    )
}

/// One set of keys for a whole pose track: translation, rotation and (when given) scale keep
/// the same key times, and every channel is within its tolerance at every sample (scale
/// errors count against `tolerance.position`). Sharing the key times lets the three
/// channels share one time accessor, which makes files smaller than reducing each channel
/// alone. A zero tolerance for a channel keeps every key. Rotations as for [`keep_slerp`].
///
/// With scales, every zero-scale sample next to a non-zero one is kept, whatever the
/// tolerance: between two kept keys of which either has a scale above 0, every sample has a
/// scale above 0 except perhaps the last or the first, so a node that moves while hidden
/// (scale 0 at both ends of the move) is still hidden while it moves after reduction.
pub fn keep_pose(
    times: &[f32],
    positions: &[Vec3],
    rotations: &[Quat],
    scales: Option<&[f32]>,
    tolerance: Tolerance,
) -> Vec<usize> {
    debug_assert!(times.len() == positions.len() && times.len() == rotations.len());
    if tolerance.position <= 0.0 || tolerance.angle_degrees <= 0.0 {
        return (0..times.len()).collect();
    }
    let angle = tolerance.angle_degrees.to_radians();
    let max_step = MAX_KEY_ROTATION_DEGREES.to_radians();
    let n = times.len();
    let fixed: Vec<usize> = scales.map_or_else(Vec::new, |s| {
        (0..n)
            .filter(|&k| {
                s[k] == 0.0 && ((k > 0 && s[k - 1] != 0.0) || (k + 1 < n && s[k + 1] != 0.0))
            })
            .collect()
    });
    douglas_peucker_fixed(
        n,
        &fixed,
        1.0,
        |i, j, k| {
            let f = fraction(times[i], times[j], times[k]);
            let p = positions[i].lerp(positions[j], f).distance(positions[k]) / tolerance.position;
            let r = rotation_angle(rotations[i].slerp(rotations[j], f), rotations[k]) / angle;
            let s = scales.map_or(0.0, |s| (s[i] + (s[j] - s[i]) * f - s[k]).abs())
                / tolerance.position;
            p.max(r).max(s)
        },
        |i, j| {
            rotations[i].dot(rotations[j]) > 0.0
                && rotation_angle(rotations[i], rotations[j]) <= max_step
        },
    )
}

/// The reduction itself: `deviation(i, j, k)` is how far the interpolation between kept keys
/// `i` and `j` misses sample `k` (i < k < j); `allowed(i, j)` says whether keys `i` and `j`
/// may be neighbours at all.
fn douglas_peucker(
    n: usize,
    tolerance: f32,
    deviation: impl Fn(usize, usize, usize) -> f32,
    allowed: impl Fn(usize, usize) -> bool,
) -> Vec<usize> {
    douglas_peucker_fixed(n, &[], tolerance, deviation, allowed)
}

/// As [`douglas_peucker`], also keeping the keys `fixed` (indices below `n`, ascending).
fn douglas_peucker_fixed(
    n: usize,
    fixed: &[usize],
    tolerance: f32,
    deviation: impl Fn(usize, usize, usize) -> f32,
    allowed: impl Fn(usize, usize) -> bool,
) -> Vec<usize> {
    if n <= 2 || tolerance <= 0.0 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    for &k in fixed {
        keep[k] = true;
    }
    let anchors: Vec<usize> = (0..n).filter(|&k| keep[k]).collect();
    let mut spans: Vec<(usize, usize)> = anchors.windows(2).map(|w| (w[0], w[1])).collect();
    while let Some((i, j)) = spans.pop() {
        if j <= i + 1 {
            continue;
        }
        let mut worst = (f32::NEG_INFINITY, i + 1);
        for k in i + 1..j {
            let d = deviation(i, j, k);
            // A NaN deviation (never for finite input) counts as a miss.
            let d = if d.is_nan() { f32::INFINITY } else { d };
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > tolerance || !allowed(i, j) {
            let k = worst.1;
            keep[k] = true;
            spans.push((i, k));
            spans.push((k, j));
        }
    }
    keep.iter()
        .enumerate()
        .filter_map(|(i, &k)| k.then_some(i))
        .collect()
}

/// Flips quaternion signs along a sequence so that consecutive ones have a dot product ≥ 0
/// (the same rotations; interpolation then never takes the long way round), and normalises.
pub fn sign_align(rotations: &mut [Quat]) {
    let mut previous: Option<Quat> = None;
    for q in rotations.iter_mut() {
        let mut r = q.normalize();
        if let Some(p) = previous {
            if p.dot(r) < 0.0 {
                r = -r;
            }
        }
        *q = r;
        previous = Some(r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reconstruction a glTF viewer does, at time `t`, from kept keys.
    fn lerp_at(times: &[f32], values: &[Vec3], keep: &[usize], t: f32) -> Vec3 {
        let w = keep.windows(2).find(|w| times[w[1]] >= t).unwrap();
        let f = fraction(times[w[0]], times[w[1]], t);
        values[w[0]].lerp(values[w[1]], f)
    }

    fn slerp_at(times: &[f32], values: &[Quat], keep: &[usize], t: f32) -> Quat {
        let w = keep.windows(2).find(|w| times[w[1]] >= t).unwrap();
        let f = fraction(times[w[0]], times[w[1]], t);
        values[w[0]].slerp(values[w[1]], f)
    }

    #[test]
    fn a_straight_line_keeps_its_ends_and_a_zigzag_its_corners() {
        let times: Vec<f32> = (0..31).map(|i| i as f32 / 30.0).collect();
        let line: Vec<Vec3> = times.iter().map(|&t| Vec3::new(t, -2.0 * t, 0.5)).collect();
        assert_eq!(keep_linear(&times, &line, 1e-4), vec![0, 30]);
        let zigzag: Vec<Vec3> = (0..31)
            .map(|i| {
                Vec3::new(
                    (i % 10) as f32 * if (i / 10) % 2 == 0 { 1.0 } else { -1.0 },
                    0.0,
                    0.0,
                )
            })
            .collect();
        let keep = keep_linear(&times, &zigzag, 1e-3);
        assert!(
            keep.contains(&9) && keep.contains(&10) && keep.contains(&20),
            "{keep:?}"
        );
        assert_eq!(
            keep_linear(&times, &line, 0.0).len(),
            31,
            "0 keeps every key"
        );
    }

    #[test]
    fn reconstruction_is_within_tolerance_at_every_sample() {
        // A fluttering-like path: a swinging, sinking body, samples at 60 Hz.
        let times: Vec<f32> = (0..600).map(|i| i as f32 / 60.0).collect();
        let pos: Vec<Vec3> = times
            .iter()
            .map(|&t| {
                Vec3::new(
                    0.3 * (2.1 * t).sin(),
                    3.0 - 0.8 * t + 0.02 * (4.2 * t).cos(),
                    0.1 * t,
                )
            })
            .collect();
        let mut rot: Vec<Quat> = times
            .iter()
            .map(|&t| Quat::from_rotation_z(0.9 * (2.1 * t).cos()) * Quat::from_rotation_y(0.7 * t))
            .collect();
        sign_align(&mut rot);
        for tol in [0.0005, 0.002, 0.01] {
            let keep = keep_linear(&times, &pos, tol);
            assert!(keep.len() < times.len() / 2, "{} keys at {tol}", keep.len());
            for (k, &t) in times.iter().enumerate() {
                let err = lerp_at(&times, &pos, &keep, t).distance(pos[k]);
                assert!(err <= tol, "sample {k}: {err} > {tol}");
            }
        }
        for tol_deg in [0.1f32, 0.5, 2.0] {
            let keep = keep_slerp(&times, &rot, tol_deg);
            assert!(
                keep.len() < times.len() / 2,
                "{} keys at {tol_deg}°",
                keep.len()
            );
            for (k, &t) in times.iter().enumerate() {
                let err = rotation_angle(slerp_at(&times, &rot, &keep, t), rot[k]).to_degrees();
                assert!(err <= tol_deg, "sample {k}: {err}° > {tol_deg}°");
            }
        }
    }

    #[test]
    fn a_shared_key_set_keeps_every_channel_within_its_tolerance() {
        let times: Vec<f32> = (0..300).map(|i| i as f32 / 30.0).collect();
        let pos: Vec<Vec3> = times
            .iter()
            .map(|&t| Vec3::new((1.3 * t).sin(), -t, 0.0))
            .collect();
        let mut rot: Vec<Quat> = times
            .iter()
            .map(|&t| Quat::from_rotation_x((2.0 * t).sin()))
            .collect();
        sign_align(&mut rot);
        let scales: Vec<f32> = times.iter().map(|&t| 0.05 * (1.0 - t / 10.0)).collect();
        let tol = Tolerance::new(0.002, 0.5).unwrap();
        let keep = keep_pose(&times, &pos, &rot, Some(&scales), tol);
        assert!(keep.len() < 150, "{}", keep.len());
        for (k, &t) in times.iter().enumerate() {
            assert!(lerp_at(&times, &pos, &keep, t).distance(pos[k]) <= tol.position);
            let a = rotation_angle(slerp_at(&times, &rot, &keep, t), rot[k]).to_degrees();
            assert!(a <= tol.angle_degrees, "{a}");
        }
        assert_eq!(
            keep_pose(&times, &pos, &rot, None, Tolerance::EXACT).len(),
            300
        );
    }

    #[test]
    fn steady_spin_is_split_into_keys_less_than_the_limit_apart() {
        // Tumbling at a constant rate: slerp reproduces it exactly, yet the keys must stay
        // within MAX_KEY_ROTATION_DEGREES of each other.
        let times: Vec<f32> = (0..301).map(|i| i as f32 / 30.0).collect();
        let mut rot: Vec<Quat> = times
            .iter()
            .map(|&t| Quat::from_rotation_z(3.0 * t))
            .collect();
        sign_align(&mut rot);
        let keep = keep_slerp(&times, &rot, 1.0);
        assert!(keep.len() < 60, "{}", keep.len());
        for w in keep.windows(2) {
            let step = rotation_angle(rot[w[0]], rot[w[1]]).to_degrees();
            assert!(step <= MAX_KEY_ROTATION_DEGREES + 1e-3, "{step}°");
            assert!(rot[w[0]].dot(rot[w[1]]) > 0.0);
        }
    }

    #[test]
    fn a_hidden_jump_stays_hidden_whatever_the_tolerance() {
        // Visible at x = 0, shrinks to 0, jumps to x = 0.5 hidden, grows: with a 1 m
        // tolerance the jump would otherwise be interpolated while the scale is above 0.
        let times: Vec<f32> = (0..8).map(|i| i as f32).collect();
        let xs = [0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.5];
        let scales = [1.0, 1.0, 0.5, 0.0, 0.0, 0.5, 1.0, 1.0];
        let pos: Vec<Vec3> = xs.iter().map(|&x| Vec3::new(x, 0.0, 0.0)).collect();
        let rot = vec![Quat::IDENTITY; 8];
        let tol = Tolerance::new(1.0, 10.0).unwrap();
        let keep = keep_pose(&times, &pos, &rot, Some(&scales), tol);
        for w in keep.windows(2) {
            let moved = pos[w[0]].distance(pos[w[1]]) > 0.1;
            assert!(
                !moved || (scales[w[0]] == 0.0 && scales[w[1]] == 0.0),
                "{keep:?}"
            );
        }
        assert!(keep.contains(&3) && keep.contains(&4), "{keep:?}");
    }

    #[test]
    fn rotation_angle_is_accurate_and_sign_blind() {
        let a = Quat::from_rotation_x(0.3);
        let b = Quat::from_rotation_x(0.3 + 1e-4);
        assert!((rotation_angle(a, b) - 1e-4).abs() < 2e-6);
        assert!((rotation_angle(a, -b) - 1e-4).abs() < 2e-6);
        let c = Quat::from_rotation_y(2.5);
        assert!((rotation_angle(Quat::IDENTITY, c) - 2.5).abs() < 1e-5);
    }

    #[test]
    fn bad_tolerances_are_errors() {
        assert!(Tolerance::new(-1.0, 1.0).is_err());
        assert!(Tolerance::new(f32::NAN, 1.0).is_err());
        assert!(Tolerance::new(0.001, 200.0).is_err());
        assert!(Tolerance::new(0.001, f32::INFINITY).is_err());
        assert_eq!(Tolerance::new(0.0, 0.0).unwrap(), Tolerance::EXACT);
    }
}
