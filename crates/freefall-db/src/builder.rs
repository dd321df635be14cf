//! Building the segment database: parameter sweeps of the harmonic models, segmentation at
//! turning points, orientation (see [`crate::orientation_reference`]), k-means clustering.
//! What a build makes is documented on [`build_database`].

use std::f64::consts::PI;

use freefall_core::harmonic::{HarmonicPath, PlanarHarmonic, UnifiedHarmonic};
use freefall_core::segment_set::{Frame, Glide, SegmentInfo};
use freefall_core::Regime;
use glam::{DMat3, DQuat, DVec3};
use rand::RngExt;

use crate::database::Database;
use crate::error::BuildError;
use crate::format::{Header, Metadata};
use crate::kmeans::kmeans;
use crate::orientation_reference::{References, VerticalSwing};

/// Parameters of a database build.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildParams {
    /// Approximate number of segments (the shares are rounded per motion).
    pub segments: usize,
    /// Seed of the chaotic jitter and of the k-means++ seeding.
    pub seed: u64,
    /// Number of k-means clusters of the feature vectors (capped at the segment count).
    pub clusters: usize,
    /// Nominal frames per unit normalised time.
    pub frames_per_unit_time: f32,
}

impl Default for BuildParams {
    /// 1200 segments (thesis §3.3), seed 2012, 32 clusters, 16 frames per unit time.
    fn default() -> Self {
        BuildParams {
            segments: 1200,
            seed: 2012,
            clusters: 32,
            frames_per_unit_time: 16.0,
        }
    }
}

/// Smallest segment count a build accepts (one steady segment and a left/right pair of
/// each other motion need 11; 12 keeps every share non-zero).
pub const MIN_SEGMENTS: usize = 12;
/// Largest segment count a build accepts. A build holds about 4 KB per segment at its peak
/// (the frames once as generated and once sorted; the file is streamed, not encoded in
/// memory), so the maximum needs about 4 GB of memory and writes a 2 GB file; frame
/// indices stay far inside u32.
pub const MAX_SEGMENTS: usize = 1_000_000;

/// Largest cluster count a build accepts. k-means costs O(segments · clusters) per Lloyd
/// iteration; the thesis uses a few dozen clusters for its 1200 segments.
pub const MAX_CLUSTERS: usize = 1024;

/// Shares of the motions, per 1200 segments, in level order.
const SHARES: [(Regime, usize); 6] = [
    (Regime::SteadyDescent, 100),
    (Regime::Fluttering, 300),
    (Regime::Chaotic, 240),
    (Regime::Tumbling, 240),
    (Regime::Helix, 160),
    (Regime::Spiral, 160),
];

/// One generated segment before clustering, already in its stored f32 form (the f64 poses
/// of one segment live only while it is generated, so a build holds about two copies of
/// the final frame array at its peak, not five).
struct RawSegment {
    regime: Regime,
    glide: Glide,
    duration: f64,
    /// The feature vector, the end point in f64.
    feature: [f64; 3],
    frames: Vec<Frame>,
}

impl RawSegment {
    fn new(
        regime: Regime,
        glide: Glide,
        duration: f64,
        positions: Vec<DVec3>,
        rotations: Vec<DQuat>,
    ) -> RawSegment {
        let feature = positions[positions.len() - 1].to_array();
        let frames = positions
            .iter()
            .zip(&rotations)
            .map(|(p, q)| {
                let q = q.normalize().as_quat();
                Frame {
                    position: p.as_vec3().to_array(),
                    reserved: 0.0,
                    rotation: q.normalize().to_array(),
                }
            })
            .collect();
        RawSegment {
            regime,
            glide,
            duration,
            feature,
            frames,
        }
    }
}

/// Builds the database.
///
/// # What the default database holds
/// About [`BuildParams::segments`] segments (default 1200, the thesis's figure), split over
/// the six primitive motions in fixed shares (steady descent 1/12, fluttering 1/4, chaotic
/// 1/5, tumbling 1/5, helix 2/15, spiral 2/15), each planar and turning motion with equal
/// numbers of left and right segments. All normalised as `freefall_core::segment_set`
/// fixes: time in 1/Ω, lengths in the horizontal amplitude, starting at the origin.
///
/// - **Fluttering** (eq 3.3's horizontal motion with A_x = Ω = 1): one glide between
///   consecutive turning points, Ωt from π/2 to 3π/2 (glide right, towards +x) or 3π/2 to
///   5π/2 (glide left), descending u π with u = U/A_x ∈ [0.1, 0.6] (which covers the thesis's
///   Fig 3.6, U/A_x = 0.19 … 0.45). The vertical motion about that mean is the APW model's
///   (the references' `VerticalSwing`, swept across their I* = 0.3–1.1), not eq 3.3's
///   `A_y sin 2Ωt`: eq 3.3 puts the extremes of the vertical speed a quarter glide from the
///   turning points and leaves their size free, while the model climbs before each turning
///   point (Pesavento & Wang 2004), with a swing 1.8–2.1 times its mean descent
///   (`docs/physics.md#eq-3-3`).
/// - **Chaotic**: the same glides over a wider, seeded-jittered grid (a ∈ [0.4, 1.2],
///   u ∈ [0.2, 0.9]) with pitch swings amplified to near vertical, and every third pair
///   flipping over (half a turn) during the glide — the mix of glides and tumbles that the
///   search tree of §3.4.1 makes of chaotic motion.
/// - **Tumbling**: eq 3.3 has no mean drift, which a tumbling plate has (Mahadevan et al.
///   1999: it descends along a path of nearly constant inclination). So tumbling segments
///   use eq 3.3's form with a drift added, x(τ) = ±(d τ + ½ sin 2τ),
///   y(τ) = −u τ − (a/2)(cos 2τ − 1), over one revolution τ ∈ [0, 2π] (the undulation is at
///   twice the rotation frequency, since a plate turned by π looks the same); d ≥ 1 keeps
///   ẋ ≥ 0, so every segment drifts one way. The body turns through one full revolution.
/// - **Helix / spiral** (eq 3.4 with A_e = Ω = 1): half a revolution, Ωt ∈ [0, π]; the next
///   half-revolution continues seamlessly after a yaw of π about +y (r(t) is π-periodic for
///   k = 4 and constant for the spiral). Left turns counter-clockwise seen from above (as
///   `UnifiedHarmonic` with Ω > 0), right is its mirror z → −z. Helix: ε_e ∈ [0.15, 0.6],
///   k = 4; spiral: ε_e = 0, k = 1; both over u = U/(A_e Ω) and a bank angle.
/// - **Steady descent**: eq 3.4's spiral with a descent u = U/(A_e Ω) ∈ [20, 200] — the
///   "A_e → 0" limit expressed in units of A_e, i.e. a nearly straight vertical fall whose
///   tiny residual circle the synthesizer scales by its own small amplitude. Flat, glide
///   `Left` only (a steady descent has no direction).
///
/// Orientation: planar segments take the pitch of reference glides and tumbles integrated
/// with the Andersen–Pesavento–Wang ODE, matched by descent angle (thesis §3.3); helix and
/// spiral segments bank into the turn; [`Metadata::orientation_source`] records which
/// references a build used.
///
/// Frames: `n = ceil(duration · frames_per_unit_time) + 1`, evenly spaced over the duration.
pub fn build_database(params: &BuildParams) -> Result<Database, BuildError> {
    build_database_with_progress(params, &mut |_, _| {})
}

/// Segment counts per motion for a requested total.
pub fn motion_counts(segments: usize) -> [(Regime, usize); 6] {
    SHARES.map(|(regime, share)| {
        let raw = (segments * share) as f64 / 1200.0;
        let n = if regime == Regime::SteadyDescent {
            (raw.round() as usize).max(1)
        } else {
            ((raw / 2.0).round() as usize).max(1) * 2
        };
        (regime, n)
    })
}

/// [`build_database`], calling `progress(done, total)` as segments are generated.
pub fn build_database_with_progress(
    params: &BuildParams,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Database, BuildError> {
    if !(MIN_SEGMENTS..=MAX_SEGMENTS).contains(&params.segments) {
        return Err(BuildError::SegmentCount {
            requested: params.segments,
            min: MIN_SEGMENTS,
            max: MAX_SEGMENTS,
        });
    }
    if params.clusters == 0 {
        return Err(BuildError::NoClusters);
    }
    if params.clusters > MAX_CLUSTERS {
        return Err(BuildError::TooManyClusters {
            requested: params.clusters,
            max: MAX_CLUSTERS,
        });
    }
    let fps = f64::from(params.frames_per_unit_time);
    if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0) {
        return Err(BuildError::FrameRate(params.frames_per_unit_time));
    }
    let refs = References::from_ode();
    let counts = motion_counts(params.segments);
    let total: usize = counts.iter().map(|c| c.1).sum();
    let mut rng = freefall_core::seeded_rng(params.seed);
    let mut raw: Vec<RawSegment> = Vec::with_capacity(total);
    for (regime, n) in counts {
        let pairs = if regime == Regime::SteadyDescent {
            n
        } else {
            n / 2
        };
        for i in 0..pairs {
            let (g1, g2) = grid(i, pairs);
            match regime {
                Regime::SteadyDescent => {
                    let u =
                        20.0 * 10f64.powf(i as f64 / pairs.max(2).saturating_sub(1).max(1) as f64);
                    raw.push(turning(regime, Glide::Left, 0.0, 1.0, u, 0.0, fps)?);
                }
                Regime::Fluttering => {
                    let vertical = Vertical::Model(refs.swing_at(g1));
                    let u = lerp(0.1, 0.6, g2);
                    for glide in [Glide::Left, Glide::Right] {
                        raw.push(glide_segment(
                            regime, glide, vertical, u, &refs, 1.0, false, fps,
                        )?);
                    }
                }
                Regime::Chaotic => {
                    let mut jitter = || 1.0 + 0.15 * (2.0 * rng.random::<f64>() - 1.0);
                    let a = lerp(0.4, 1.2, g1) * jitter();
                    let u = lerp(0.2, 0.9, g2) * jitter();
                    let flip = i % 3 == 2;
                    for glide in [Glide::Left, Glide::Right] {
                        raw.push(glide_segment(
                            regime,
                            glide,
                            Vertical::Harmonic(a),
                            u,
                            &refs,
                            1.4,
                            flip,
                            fps,
                        )?);
                    }
                }
                Regime::Tumbling => {
                    let d = lerp(1.0, 2.0, g1);
                    let u = lerp(0.3, 1.2, g2);
                    let a = lerp(0.1, 0.5, ((i * 7) % 5) as f64 / 4.0);
                    for glide in [Glide::Left, Glide::Right] {
                        raw.push(tumble_segment(glide, d, u, a, &refs, fps));
                    }
                }
                Regime::Helix => {
                    let eps = lerp(0.15, 0.6, g1);
                    let u = lerp(0.1, 1.2, g2);
                    let bank = lerp(10.0, 30.0, (i % 3) as f64 / 2.0).to_radians();
                    for glide in [Glide::Left, Glide::Right] {
                        raw.push(turning(regime, glide, eps, 4.0, u, bank, fps)?);
                    }
                }
                Regime::Spiral => {
                    let u = lerp(0.05, 1.0, g1);
                    let bank = lerp(15.0, 40.0, g2).to_radians();
                    for glide in [Glide::Left, Glide::Right] {
                        raw.push(turning(regime, glide, 0.0, 1.0, u, bank, fps)?);
                    }
                }
            }
            progress(raw.len(), total);
        }
    }
    assemble(params, raw, refs.source)
}

/// Cell `i` of a near-square grid of `n` cells, as two coordinates in [0, 1].
fn grid(i: usize, n: usize) -> (f64, f64) {
    let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
    let rows = n.div_ceil(cols).max(1);
    let c = i % cols;
    let r = i / cols;
    let norm = |k: usize, m: usize| {
        if m <= 1 {
            0.5
        } else {
            k as f64 / (m - 1) as f64
        }
    };
    (norm(c, cols), norm(r, rows))
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

fn frame_times(duration: f64, fps: f64) -> impl Iterator<Item = f64> {
    let n = (duration * fps).ceil() as usize + 1;
    (0..n).map(move |i| duration * i as f64 / (n - 1) as f64)
}

fn model_err(e: impl std::fmt::Display) -> BuildError {
    BuildError::Model(e.to_string())
}

/// The vertical motion of a glide segment.
#[derive(Clone, Copy, Debug)]
enum Vertical {
    /// Eq 3.3's `A_y` over `A_x`: `ẏ = −u + a sin 2Ωt`.
    Harmonic(f64),
    /// The APW model's glide: `ẏ = −u (1 + A sin(2τ + δ))` over the glide's `τ ∈ [0, π]`.
    Model(VerticalSwing),
}

/// A planar glide of eq 3.3 between consecutive turning points.
#[allow(clippy::too_many_arguments)]
fn glide_segment(
    regime: Regime,
    glide: Glide,
    vertical: Vertical,
    u: f64,
    refs: &References,
    peak_pitch: f64,
    flip: bool,
    fps: f64,
) -> Result<RawSegment, BuildError> {
    let a = match vertical {
        Vertical::Harmonic(a) => a,
        Vertical::Model(_) => 0.0,
    };
    let model = PlanarHarmonic::new(1.0, a, u, 1.0).map_err(model_err)?;
    let t0 = match glide {
        Glide::Right => PI / 2.0,
        Glide::Left => 1.5 * PI,
    };
    let start = DVec3::from(model.position(t0));
    let positions: Vec<DVec3> = frame_times(PI, fps)
        .map(|t| {
            let mut p = DVec3::from(model.position(t0 + t)) - start;
            if let Vertical::Model(s) = vertical {
                // ∫ −u (1 + A sin(2τ + δ)) dτ from 0: the mean descent u π over the glide is
                // eq 3.3's, the oscillation about it the model's.
                p.y = -u * t + 0.5 * u * s.amplitude * ((2.0 * t + s.phase).cos() - s.phase.cos());
            }
            p
        })
        .collect();
    let end = positions[positions.len() - 1];
    let phi = (-end.y).atan2(end.x.abs());
    let reference = refs.glide_for(phi);
    // Fluttering keeps the reference's swing; chaotic swings are amplified to `peak_pitch`
    // (near vertical at the turning points, where chaotic motion is decided, §3.4.1).
    let gain = if regime == Regime::Fluttering {
        1.0
    } else {
        (peak_pitch / reference.peak().max(1e-3)).clamp(1.0, 4.0)
    };
    let mirror = match glide {
        Glide::Right => 1.0,
        Glide::Left => -1.0,
    };
    // The tumble reference's sense for a +x drift; a flip turns half a revolution that way.
    let tumble_sense = refs.tumble.at(1.0).signum();
    let rotations = positions
        .iter()
        .map(|p| {
            let s = (p.x / end.x).clamp(0.0, 1.0);
            let mut theta = gain * reference.at(s);
            if flip {
                theta = theta * (1.0 - s) + tumble_sense * PI * smoothstep(s) + theta * s;
            }
            DQuat::from_rotation_z(mirror * theta)
        })
        .collect();
    Ok(RawSegment::new(regime, glide, PI, positions, rotations))
}

fn smoothstep(s: f64) -> f64 {
    s * s * (3.0 - 2.0 * s)
}

/// One revolution of a drifting tumble (see the module docs).
fn tumble_segment(glide: Glide, d: f64, u: f64, a: f64, refs: &References, fps: f64) -> RawSegment {
    let mirror = match glide {
        Glide::Right => 1.0,
        Glide::Left => -1.0,
    };
    let duration = 2.0 * PI;
    let mut positions = Vec::new();
    let mut rotations = Vec::new();
    for t in frame_times(duration, fps) {
        let x = mirror * (d * t + 0.5 * (2.0 * t).sin());
        let y = -u * t - 0.5 * a * ((2.0 * t).cos() - 1.0);
        positions.push(DVec3::new(x, y, 0.0));
        rotations.push(DQuat::from_rotation_z(
            mirror * refs.tumble.at(t / duration),
        ));
    }
    RawSegment::new(Regime::Tumbling, glide, duration, positions, rotations)
}

/// Half a revolution of eq 3.4 (helix, spiral, steady descent), banked into the turn.
fn turning(
    regime: Regime,
    glide: Glide,
    eps: f64,
    k: f64,
    u: f64,
    bank: f64,
    fps: f64,
) -> Result<RawSegment, BuildError> {
    let model = UnifiedHarmonic::new(1.0, eps, k, 1.0, u).map_err(model_err)?;
    let mirror = |v: [f64; 3]| match glide {
        Glide::Left => DVec3::from(v),
        Glide::Right => DVec3::new(v[0], v[1], -v[2]),
    };
    let start = mirror(model.position(0.0));
    let mut positions = Vec::new();
    let mut rotations: Vec<DQuat> = Vec::new();
    for t in frame_times(PI, fps) {
        let p = mirror(model.position(t));
        positions.push(p - start);
        let q = if regime == Regime::SteadyDescent {
            DQuat::IDENTITY
        } else {
            banked(p, mirror(model.velocity(t)), bank)
        };
        // Keep consecutive quaternions on one hemisphere.
        let q = match rotations.last() {
            Some(prev) if prev.dot(q) < 0.0 => -q,
            _ => q,
        };
        rotations.push(q);
    }
    Ok(RawSegment::new(regime, glide, PI, positions, rotations))
}

/// Body length along the horizontal velocity, normal tilted by `bank` towards the turn axis
/// (the vertical line through the origin of eq 3.4).
fn banked(position: DVec3, velocity: DVec3, bank: f64) -> DQuat {
    let heading = DVec3::new(velocity.x, 0.0, velocity.z).normalize_or(DVec3::X);
    let inward = DVec3::new(-position.x, 0.0, -position.z);
    let inward = (inward - heading * inward.dot(heading)).normalize_or(DVec3::ZERO);
    let normal = (DVec3::Y * bank.cos() + inward * bank.sin()).normalize();
    let side = heading.cross(normal);
    DQuat::from_mat3(&DMat3::from_cols(heading, normal, side)).normalize()
}

/// Clusters, sorts by (motion, glide, cluster), lays out the frame array.
fn assemble(
    params: &BuildParams,
    raw: Vec<RawSegment>,
    orientation_source: String,
) -> Result<Database, BuildError> {
    let features: Vec<[f64; 3]> = raw.iter().map(|s| s.feature).collect();
    let clustering = kmeans(&features, params.clusters, params.seed, 100);
    let mut order: Vec<usize> = (0..raw.len()).collect();
    order.sort_by_key(|&i| {
        let s = &raw[i];
        let key = SegmentInfo {
            regime: s.regime,
            glide: s.glide,
            cluster: 0,
            feature: [0.0; 3],
            duration: 1.0,
            first_frame: 0,
            frame_count: 0,
        }
        .group_key();
        (key, clustering.assignment[i])
    });
    let total_frames: usize = raw.iter().map(|s| s.frames.len()).sum();
    if u32::try_from(total_frames).is_err() {
        return Err(BuildError::TooManyFrames(total_frames));
    }
    let mut frames = Vec::with_capacity(total_frames);
    let mut segments = Vec::with_capacity(raw.len());
    let mut raw = raw;
    for i in order {
        let s = &mut raw[i];
        let first_frame = frames.len() as u32;
        let frame_count = s.frames.len() as u32;
        frames.append(&mut s.frames);
        s.frames = Vec::new();
        segments.push(SegmentInfo {
            regime: s.regime,
            glide: s.glide,
            cluster: clustering.assignment[i],
            feature: features[i].map(|c| c as f32),
            duration: s.duration as f32,
            first_frame,
            frame_count,
        });
    }
    let header = Header {
        metadata: Metadata {
            frames_per_unit_time: params.frames_per_unit_time,
            seed: params.seed,
            requested_segments: params.segments as u32,
            orientation_source,
            writer: concat!("freefall-db ", env!("CARGO_PKG_VERSION")).to_string(),
        },
        segments,
        centroids: clustering
            .centroids
            .iter()
            .map(|c| c.map(|v| v as f32))
            .collect(),
    };
    Database::from_parts(header, frames).map_err(|e| BuildError::Invalid(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::test_support::assert_close;

    #[test]
    fn counts_follow_the_shares_and_pair_up() {
        let c = motion_counts(1200);
        assert_eq!(c.iter().map(|x| x.1).sum::<usize>(), 1200);
        for n in [12, 100, 1201, 100_000] {
            for (regime, count) in motion_counts(n) {
                assert!(count >= 1);
                if regime != Regime::SteadyDescent {
                    assert_eq!(count % 2, 0, "{regime} pairs left and right");
                }
            }
        }
    }

    #[test]
    fn grid_covers_the_unit_square() {
        let cells: Vec<_> = (0..9).map(|i| grid(i, 9)).collect();
        assert!(cells.contains(&(0.0, 0.0)) && cells.contains(&(1.0, 1.0)));
        assert_eq!(grid(0, 1), (0.5, 0.5));
    }

    #[test]
    fn banked_rotation_tilts_the_normal_towards_the_axis() {
        // On the +x side of the axis, moving towards −z (counter-clockwise from above).
        let q = banked(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, -0.5, -1.0), 0.3);
        let normal = q * DVec3::Y;
        let length = q * DVec3::X;
        assert!((length - DVec3::NEG_Z).length() < 1e-12);
        assert_close!(
            normal.x,
            -0.3f64.sin(),
            abs = 1e-12,
            "tilted towards −x: {normal}"
        );
        assert_close!(normal.y, 0.3f64.cos(), abs = 1e-12);
    }
}
