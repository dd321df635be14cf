//! Motion synthesis end to end, through the facade and the built-in segment database.
//!
//! Sources: the thesis (Xie 2012) — Hypothesis 4.1 (§4.1), the observed sequences of §6.2
//! (docs/physics.md#observed-falls: coin in water flutters; leaf SD → tumbling → helix; paper
//! tumbling → spiral), eq 3.3's 2:1 frequency ratio (§3.2.1), eq 2.15's descent speed U.

use freefall::core::body::{Body, Fluid, Shape};
use freefall::core::glam::Vec3;
use freefall::core::synthesis::{
    max_level, FallParams, Preset, Release, SynthesisError, Synthesizer, Trajectory,
};
use freefall::core::Regime;
use freefall::db::Database;
use freefall_core::test_support::assert_close;
use rustfft::{num_complex::Complex, FftPlanner};

fn synth_for(preset: &Preset) -> Synthesizer<'static> {
    Synthesizer::new(Database::builtin().segment_set()).with_markov(preset.markov())
}

fn fall(preset: &Preset, seed: u64) -> Trajectory {
    synth_for(preset)
        .synthesize(
            &preset.body,
            &preset.fluid,
            &Release::from_height(preset.height),
            seed,
        )
        .expect("presets synthesize")
}

fn sequence(t: &Trajectory) -> Vec<Regime> {
    t.pieces().iter().map(|p| p.regime).collect()
}

#[test]
fn hypothesis_4_1_holds_over_many_seeds() {
    for preset in Preset::all() {
        let params = FallParams::from_body(&preset.body, &preset.fluid).unwrap();
        let k = max_level(params.main_regime, params.is_disk);
        for seed in 0..150 {
            let t = fall(&preset, seed);
            let s = sequence(&t);
            assert!(
                s.windows(2).all(|w| w[0] < w[1]),
                "{} seed {seed}: {s:?}",
                preset.name
            );
            assert!(s.iter().all(|r| r.level() <= k), "{}: {s:?}", preset.name);
            // Pieces tile [0, duration].
            assert_eq!(t.pieces()[0].start, 0.0);
            assert_eq!(t.pieces().last().unwrap().end, t.duration());
            assert!(t.pieces().windows(2).all(|w| w[0].end == w[1].start));
        }
    }
}

#[test]
fn the_coin_is_dominated_by_fluttering() {
    // Fig 6.5: the 1-yen coin in water from 50 cm shows regular fluttering.
    let coin = Preset::by_name("coin").unwrap();
    let mut flutter_time = 0.0;
    let mut total = 0.0;
    for seed in 0..200 {
        let t = fall(&coin, seed);
        for p in t.pieces() {
            assert!(p.regime.level() <= 2, "coin left SD/PF: {:?}", p.regime);
            if p.regime == Regime::Fluttering {
                flutter_time += p.end - p.start;
            }
        }
        total += t.duration();
    }
    let share = flutter_time / total;
    assert!(share > 0.5, "fluttering share {share}");
}

#[test]
fn the_leaf_can_go_steady_descent_tumbling_helix() {
    // Fig 6.6: a leaf from 2.0 m: steady descent → tumbling → helix.
    let leaf = Preset::by_name("leaf").unwrap();
    let want = [Regime::SteadyDescent, Regime::Tumbling, Regime::Helix];
    let hits = (0..300)
        .filter(|&seed| sequence(&fall(&leaf, seed)) == want)
        .count();
    assert!(hits > 0, "never saw SD → PT → TH in 300 leaf falls");
}

#[test]
fn the_paper_can_go_tumbling_spiral() {
    // Fig 6.7: the red ellipse paper: tumbling → spiral.
    let paper = Preset::by_name("paper").unwrap();
    let hits = (0..300)
        .filter(|&seed| {
            sequence(&fall(&paper, seed))
                .windows(2)
                .any(|w| w == [Regime::Tumbling, Regime::Spiral])
        })
        .count();
    assert!(hits > 0, "never saw tumbling → spiral in 300 paper falls");
}

#[test]
fn same_seed_same_fall_different_seed_different_fall() {
    let paper = Preset::by_name("paper").unwrap();
    assert_eq!(fall(&paper, 5), fall(&paper, 5));
    assert_ne!(
        fall(&paper, 5).landing_point(),
        fall(&paper, 6).landing_point()
    );
}

fn velocity(t: &Trajectory, at: f32, h: f32) -> Vec3 {
    (t.pose(at + h).0 - t.pose(at - h).0) / (2.0 * h)
}

#[test]
fn joints_have_no_position_or_velocity_jump() {
    for preset in Preset::all() {
        for seed in 0..20 {
            let t = fall(&preset, seed);
            let h = 1.0 / t.sample_rate(); // the stored sample spacing
            let joints = t.joints();
            let v_max = (1..(t.duration() / h) as usize)
                .map(|i| velocity(&t, i as f32 * h, h).length())
                .fold(0.0f32, f32::max);
            for (j, &tj) in joints.iter().enumerate() {
                if tj < 3.0 * h || tj > t.duration() - 3.0 * h {
                    continue;
                }
                // Position: across the joint no faster than the fastest motion anywhere.
                let step = (t.pose(tj + h).0 - t.pose(tj - h).0).length();
                assert!(
                    step <= 2.0 * h * v_max * 1.05 + 1e-6,
                    "{} seed {seed} jump {step}",
                    preset.name
                );
                // Velocity: the change across the joint is no larger than the largest change
                // over the same interval inside the two adjoining segments.
                let jump = (velocity(&t, tj + h, h) - velocity(&t, tj - h, h)).length();
                let lo = if j == 0 { 0.0 } else { joints[j - 1] };
                let hi = joints.get(j + 1).copied().unwrap_or(t.duration());
                let mut within = 0.0f32;
                let mut s = lo + 2.0 * h;
                while s < hi - 2.0 * h {
                    if (s - tj).abs() > 2.0 * h {
                        within =
                            within.max((velocity(&t, s + h, h) - velocity(&t, s - h, h)).length());
                    }
                    s += h / 2.0;
                }
                assert!(
                    jump <= within * 1.05 + 1e-4,
                    "{} seed {seed} joint {j} at {tj}: jump {jump} > within {within}",
                    preset.name
                );
            }
        }
    }
}

/// Frequency of the spectral peak of `x` sampled at `rate` (Hann window, 16× zero padding).
fn peak_frequency(x: &[f32], rate: f32) -> f32 {
    let n = x.len();
    let mean = x.iter().sum::<f32>() / n as f32;
    let padded = (n * 16).next_power_of_two();
    let mut buf: Vec<Complex<f32>> = (0..padded)
        .map(|i| {
            if i < n {
                let w = 0.5 - 0.5 * (std::f32::consts::TAU * i as f32 / (n - 1) as f32).cos();
                Complex::new((x[i] - mean) * w, 0.0)
            } else {
                Complex::new(0.0, 0.0)
            }
        })
        .collect();
    FftPlanner::new().plan_fft_forward(padded).process(&mut buf);
    let (k, _) = buf[1..padded / 2]
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
        .unwrap();
    (k + 1) as f32 * rate / padded as f32
}

#[test]
fn fluttering_keeps_the_two_to_one_frequency_ratio() {
    // §3.2.1 / eq 3.3: the vertical velocity oscillates at twice the horizontal frequency.
    // From 2 m rather than the coin's 0.5 m: at a disk's Strouhal number (≈ 0.15) a swing
    // takes about 1.3 s, and a spectral peak needs two periods of it.
    let coin = Preset::by_name("coin").unwrap();
    let rate = 240.0;
    let mut checked = 0;
    for seed in 0..40 {
        let t = synth_for(&coin)
            .synthesize(&coin.body, &coin.fluid, &Release::from_height(2.0), seed)
            .expect("presets synthesize");
        for p in t.pieces() {
            if p.regime != Regime::Fluttering || p.end - p.start < 2.0 {
                continue;
            }
            let h = 1.0 / rate;
            let times: Vec<f32> = (0..)
                .map(|i| p.start + 0.1 + i as f32 * h)
                .take_while(|&s| s < p.end - 0.1)
                .collect();
            let v: Vec<Vec3> = times.iter().map(|&s| velocity(&t, s, h)).collect();
            // Horizontal velocity along the glide plane (its dominant horizontal direction).
            let dir = v
                .iter()
                .map(|v| Vec3::new(v.x, 0.0, v.z))
                .max_by(|a, b| a.length().total_cmp(&b.length()))
                .unwrap()
                .normalize();
            let vx: Vec<f32> = v.iter().map(|v| v.dot(dir)).collect();
            let vy: Vec<f32> = v.iter().map(|v| v.y).collect();
            let (fx, fy) = (peak_frequency(&vx, rate), peak_frequency(&vy, rate));
            let ratio = fy / fx;
            // A spectral peak needs at least two periods of the slower component in the
            // window (a 2.2 s window of a 0.56 Hz flutter holds only 1.2).
            let window = times.len() as f32 * h;
            if fx * window < 2.0 {
                continue;
            }
            assert_close!(ratio, 2.0, abs = 0.25, "seed {seed}: fx {fx} fy {fy}");
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} long fluttering pieces");
}

#[test]
fn fall_duration_matches_height_over_descent_speed() {
    // A fall descends at U (eq 2.15) on average: its pieces share h / U out in the APW
    // model's proportions (`descent_speeds`), each stored segment scaled to its piece's
    // speed. The ground cuts the last segment wherever it happens to be, and a fluttering
    // glide dives after each turning point and climbs before the next (the APW model's
    // vertical swing, docs/physics.md#descent-speeds), so the ground is touched up to half a
    // glide's descent ahead of the mean line: the coin, with few long glides over 0.5 m,
    // lands about 12 % early. So the check is on the fall's *schedule*: the time of its last
    // turning point plus the height left over the last piece's mean descent speed so far
    // must be h / U within a few per cent over many falls, and each fall's real duration
    // within 30 % of it.
    for preset in Preset::all() {
        let u = preset
            .body
            .dimensionless(&preset.fluid)
            .unwrap()
            .descent_speed;
        let expected = (preset.height / u) as f32;
        let (mut sum, mut scheduled) = (0.0, 0);
        for seed in 0..100 {
            let t = fall(&preset, seed);
            let d = t.duration();
            assert_close!(
                d,
                expected,
                rel = 0.3,
                "{} seed {seed}: {d} vs {expected}",
                preset.name
            );
            let last = t.pieces().last().unwrap();
            let Some(&turn) = t.joints().iter().rev().find(|&&j| j > last.start) else {
                continue; // the last piece is one cut segment: no speed of its own to read
            };
            let (top, at_turn) = (t.pose(last.start).0.y, t.pose(turn).0.y);
            let speed = (top - at_turn) / (turn - last.start);
            sum += (turn + at_turn / speed) / expected;
            scheduled += 1;
        }
        assert!(scheduled >= 50, "{}: {scheduled} falls", preset.name);
        let mean = sum / scheduled as f32;
        assert_close!(mean, 1.0, abs = 0.03, "{}: mean ratio {mean}", preset.name);
    }
}

#[test]
fn falls_end_on_the_ground_and_lie_flat() {
    for preset in Preset::all() {
        let t = fall(&preset, 3);
        let (p, q) = t.pose(t.duration() + 10.0);
        assert_eq!(p.y, 0.0);
        assert!((q * Vec3::Y).y.abs() > 0.999);
        let frames = t.sample_at_fps(60.0).unwrap();
        assert_eq!(frames.last().unwrap().position.y, 0.0);
        assert!(frames
            .iter()
            .all(|f| f.position.y >= 0.0 && f.position.is_finite()));
    }
}

#[test]
fn physical_scale_is_sane() {
    // Coin in water from 0.5 m: lands within a few coin diameters; paper in air from 1.25 m:
    // tens of centimetres (Fig 4.5: class means 17–76 cm), never metres away on average.
    let mean_distance = |name: &str| {
        let p = Preset::by_name(name).unwrap();
        (0..100)
            .map(|s| {
                let l = fall(&p, s).landing_point();
                (l.x * l.x + l.z * l.z).sqrt()
            })
            .sum::<f32>()
            / 100.0
    };
    let coin = mean_distance("coin");
    assert!((0.005..0.1).contains(&coin), "coin {coin} m");
    let paper = mean_distance("paper");
    assert!((0.1..1.0).contains(&paper), "paper {paper} m");
}

#[test]
fn bad_inputs_are_typed_errors() {
    let s = Synthesizer::new(Database::builtin().segment_set());
    let coin = Preset::by_name("coin").unwrap();
    let r = |h: f64| Release::from_height(h);
    assert!(matches!(
        s.synthesize(&coin.body, &coin.fluid, &r(-1.0), 0),
        Err(SynthesisError::BadHeight(_))
    ));
    assert!(matches!(
        s.synthesize(&coin.body, &coin.fluid, &r(f64::NAN), 0),
        Err(SynthesisError::BadHeight(_))
    ));
    // A body lighter than the fluid rises: the body error comes through.
    let cork = Body::new(Shape::Disk { diameter: 0.02 }, 0.002, 240.0).unwrap();
    assert!(matches!(
        s.synthesize(&cork, &Fluid::WATER_20C, &r(1.0), 0),
        Err(SynthesisError::Body(_))
    ));
    assert!(matches!(
        Preset::by_name("brick"),
        Err(SynthesisError::UnknownPreset(_))
    ));
}
