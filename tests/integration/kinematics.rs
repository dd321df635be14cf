//! How synthesized motions move, against the experiments and the APW model: rotation rates
//! bounded by the body's physics, no one-frame flips, joints C¹ in rotation, chaotic pieces
//! as fast sideways as the APW model's chaotic motion and no faster.
//!
//! The body's rate scale is its tumbling rate `Ω_T = TUMBLING_RATE_COEFFICIENT · U / a`
//! (Andersen, Pesavento & Wang 2005's periodic tumbling, converted; `docs/physics.md`). The
//! APW model's own motions peak at 1.6 (periodic tumbling) and 2.0 (chaotic) times their
//! mean rates, so no frame of a synthesized fall should turn faster than 3 Ω_T.

use freefall::core::glam::Vec3;
use freefall::core::synthesis::{
    FallParams, Preset, Release, Synthesizer, Trajectory, TrajectorySample, CHAOTIC_PEAK_SPEED,
    TUMBLING_RATE_COEFFICIENT,
};
use freefall::core::Regime;
use freefall::db::Database;

/// Frames per second of the measurements.
const FPS: f32 = 240.0;

/// Falls per preset.
const FALLS: u64 = 100;

/// Every preset's falls from its own height (seeds 0..FALLS), the README's way, with the
/// preset's tumbling rate.
fn falls() -> Vec<(&'static str, FallParams, f64, Vec<Trajectory>)> {
    Preset::all()
        .into_iter()
        .map(|preset| {
            let synth =
                Synthesizer::new(Database::builtin().segment_set()).with_markov(preset.markov());
            let p = FallParams::from_body(&preset.body, &preset.fluid).unwrap();
            let tumbling = TUMBLING_RATE_COEFFICIENT * p.descent_speed / p.width;
            let release = Release::from_height(preset.height);
            let t = (0..FALLS)
                .map(|seed| {
                    synth
                        .synthesize(&preset.body, &preset.fluid, &release, seed)
                        .unwrap()
                })
                .collect();
            (preset.name, p, tumbling, t)
        })
        .collect()
}

/// World angular velocity (rad/s) of each frame step.
fn angular_velocities(s: &[TrajectorySample]) -> Vec<Vec3> {
    s.windows(2)
        .map(|w| {
            let dq = w[1].rotation * w[0].rotation.inverse();
            let dq = if dq.w < 0.0 { -dq } else { dq };
            dq.to_scaled_axis() / (w[1].t - w[0].t).max(1e-9)
        })
        .collect()
}

#[test]
fn no_frame_turns_faster_than_three_tumbling_rates() {
    // Before the re-anchoring at joints: 175.5° in one 60 fps frame (paper), 180° (confetti);
    // at 240 fps 28.7 tumbling rates (paper), 26.2 (leaf).
    for (name, _, tumbling, falls) in falls() {
        let mut worst = (0.0f64, 0.0f32, Regime::SteadyDescent);
        for t in &falls {
            let s = t.sample_at_fps(FPS).unwrap();
            for w in s.windows(2) {
                let dt = f64::from(w[1].t - w[0].t);
                if dt <= 0.0 {
                    continue;
                }
                let rate = f64::from(w[0].rotation.angle_between(w[1].rotation)) / dt;
                if rate > worst.0 {
                    worst = (rate, w[0].t, w[0].regime);
                }
            }
        }
        assert!(
            worst.0 <= 3.0 * tumbling,
            "{name}: {:.1} rad/s = {:.2} tumbling rates at t = {} ({})",
            worst.0,
            worst.0 / tumbling,
            worst.1,
            worst.2
        );
    }
}

#[test]
fn joints_change_the_angular_velocity_no_faster_than_the_motions_do() {
    // C¹ in rotation: across a joint the angular velocity changes from one frame to the next
    // no more than it does anywhere inside the motions (the change of rate is spread over
    // the joint's blend window, as for the position). The bound is the largest such change
    // away from joints and from the landing, over the same falls.
    for (name, _, tumbling, falls) in falls() {
        let (mut at_joint, mut inside) = (0.0f32, 0.0f32);
        for t in &falls {
            let s = t.sample_at_fps(FPS).unwrap();
            let omega = angular_velocities(&s);
            for k in 1..omega.len() {
                let change = (omega[k] - omega[k - 1]).length();
                let at = s[k].t;
                if t.joints().iter().any(|j| (j - at).abs() < 1.5 / FPS) {
                    at_joint = at_joint.max(change);
                } else if at < t.duration() - 0.5 {
                    inside = inside.max(change);
                }
            }
        }
        assert!(
            at_joint <= inside,
            "{name}: {:.2} tumbling rates a frame at a joint, {:.2} inside",
            at_joint / tumbling as f32,
            inside / tumbling as f32
        );
    }
}

/// The 99th percentile of chaotic pieces' sideways speed over U, per preset that reaches
/// chaotic motion (100 falls each, 240 fps).
pub(crate) fn chaotic_sideways_p99() -> Vec<(&'static str, f64)> {
    let mut out = Vec::new();
    for (name, p, _, falls) in falls() {
        let mut speeds = Vec::new();
        for t in &falls {
            let s = t.sample_at_fps(FPS).unwrap();
            for w in s.windows(2) {
                if w[0].regime == Regime::Chaotic && w[1].regime == Regime::Chaotic {
                    let d = w[1].position - w[0].position;
                    let v = f64::from((d.x * d.x + d.z * d.z).sqrt() / (w[1].t - w[0].t));
                    speeds.push(v / p.descent_speed);
                }
            }
        }
        if speeds.is_empty() {
            continue; // the coin never reaches chaotic motion
        }
        speeds.sort_by(f64::total_cmp);
        out.push((name, speeds[speeds.len() * 99 / 100]));
    }
    out
}

#[test]
fn chaotic_pieces_move_sideways_no_faster_than_the_apw_model() {
    // Andersen et al.'s chaotic motion stays at or below 1.41 U sideways (their plates:
    // mean |v_x| ≤ 1.7 U); the chaotic rescaling of §3.4.3 used to reach 4.1–5.1 U at the
    // 99th percentile.
    let p99s = chaotic_sideways_p99();
    assert!(p99s.len() >= 3, "{p99s:?}");
    for (name, p99) in p99s {
        assert!(
            p99 <= CHAOTIC_PEAK_SPEED + 0.02,
            "{name}: 99th percentile {p99:.2} U"
        );
    }
}

/// The APW model's mean descent speed over U per motion, as ranges over the windows where
/// the model shows that motion (integrated by this project, `docs/physics.md#descent-speeds`):
/// fluttering 0.21–0.42 (I* 0.3–1.1), periodic tumbling 0.23–0.69 (I* 1.25–1.4), chaotic
/// 0.41–0.45 (I* 2–2.5), steady broadside descent 0.81. Helix and spiral, which have no
/// planar counterpart, grow out of the fluttering zigzag and take its range.
fn model_descent_range(regime: Regime) -> (f64, f64) {
    match regime {
        Regime::SteadyDescent => (0.809, 0.809),
        Regime::Fluttering | Regime::Helix | Regime::Spiral => (0.207, 0.415),
        Regime::Tumbling => (0.233, 0.685),
        Regime::Chaotic => (0.413, 0.453),
    }
}

/// For every pair of pieces of different motions in one fall (each but the last, which the
/// landing slows): the motions, the ratio of their mean descent speeds, and the range of
/// that ratio the APW model allows ([`model_descent_range`]), over every preset's falls.
pub(crate) fn descent_speed_ratios() -> Vec<(Regime, Regime, f64, (f64, f64))> {
    let mut out = Vec::new();
    for (_, _, _, falls) in falls() {
        for t in &falls {
            let pieces = t.pieces();
            let speeds: Vec<(Regime, f64)> = pieces[..pieces.len().saturating_sub(1)]
                .iter()
                .map(|p| {
                    let drop = t.pose(p.start).0.y - t.pose(p.end).0.y;
                    (p.regime, f64::from(drop / (p.end - p.start)))
                })
                .collect();
            for (i, &(a, va)) in speeds.iter().enumerate() {
                for &(b, vb) in &speeds[i + 1..] {
                    if a != b {
                        let (ra, rb) = (model_descent_range(a), model_descent_range(b));
                        out.push((a, b, va / vb, (ra.0 / rb.1, ra.1 / rb.0)));
                    }
                }
            }
        }
    }
    out
}

#[test]
fn each_motion_descends_at_the_apw_models_speed_relative_to_the_others() {
    // The APW model descends 2–4 times faster in steady broadside descent than while
    // fluttering, and every synthesized motion used to descend at exactly U (ratio 1). A
    // fall keeps U as its mean (`fall_duration_matches_height_over_descent_speed`); its pieces
    // must share it in the model's proportions, within 10 % (the motion graph blends the
    // first and last moments of each piece into its neighbours).
    let ratios = descent_speed_ratios();
    let steady_flutter = ratios
        .iter()
        .filter(|r| r.0 == Regime::SteadyDescent && r.1 == Regime::Fluttering)
        .count();
    assert!(
        steady_flutter >= 10,
        "{steady_flutter} steady → fluttering falls"
    );
    for (a, b, ratio, (lo, hi)) in ratios {
        assert!(
            (0.9 * lo..=1.1 * hi).contains(&ratio),
            "{a} against {b}: {ratio:.2} (the model: {lo:.2}–{hi:.2})"
        );
    }
}

/// Of the frames of planar pieces (fluttering, chaotic, tumbling) over `falls` falls of
/// `body` in `fluid` from `height` that turn faster than half the tumbling rate, away from
/// joints and the landing: the share whose turning axis lies within 25° of the body's
/// length axis (so its width, the chord every rate is computed from, sweeps the plane).
fn share_turning_about_the_length(
    body: &freefall::core::body::Body,
    fluid: &freefall::core::body::Fluid,
    height: f64,
    falls: u64,
) -> (f64, usize) {
    let synth = Synthesizer::new(Database::builtin().segment_set());
    let p = FallParams::from_body(body, fluid).unwrap();
    let tumbling = (TUMBLING_RATE_COEFFICIENT * p.descent_speed / p.width) as f32;
    let (mut about_length, mut frames) = (0usize, 0usize);
    for seed in 0..falls {
        let t = synth
            .synthesize(body, fluid, &Release::from_height(height), seed)
            .unwrap();
        let s = t.sample_at_fps(FPS).unwrap();
        let omega = angular_velocities(&s);
        for (k, w) in omega.iter().enumerate() {
            let f = &s[k];
            let near_joint = t.joints().iter().any(|j| (j - f.t).abs() < 0.1);
            if !f.regime.is_planar()
                || near_joint
                || f.t > t.duration() - 0.5
                || w.length() < 0.5 * tumbling
            {
                continue;
            }
            let length = f.rotation * Vec3::X;
            frames += 1;
            about_length += usize::from(w.normalize().dot(length).abs() > 25f32.to_radians().cos());
        }
    }
    (about_length as f64 / frames.max(1) as f64, frames)
}

#[test]
fn planar_motions_turn_about_the_length_axis_with_the_width_sweeping() {
    // Every planar rate (Ω, the swing, Re, I*) is computed from the width a; a plate turns
    // about its long axis with its short side sweeping (Belmonte et al.'s strips, Mahadevan
    // et al.'s cards, Andersen et al.'s plates). A long paper strip (16 × 2 cm, 80 g/m²)
    // and the thesis's paper used to flutter about their width axis, the length sweeping.
    let strip = freefall::core::body::Body::new(
        freefall::core::body::Shape::Rectangle {
            length: 0.16,
            width: 0.02,
        },
        0.0001,
        800.0,
    )
    .unwrap();
    let paper = Preset::paper();
    for (name, body, fluid) in [
        ("strip", &strip, &paper.fluid),
        ("paper", &paper.body, &paper.fluid),
    ] {
        let (share, frames) = share_turning_about_the_length(body, fluid, 1.25, 40);
        assert!(frames >= 200, "{name}: {frames} frames");
        assert!(
            share >= 0.8,
            "{name}: {:.0} % of frames turn about the length",
            100.0 * share
        );
    }
}
