//! `freefall synth` end to end: runs the real binary.

use std::process::Output;

use crate::common;

use common::{body, ok_stdout, COIN};

fn synth(args: &[&str]) -> Output {
    common::freefall("synth", args)
}

#[test]
fn csv_rows_end_on_the_ground() {
    let text = ok_stdout(&synth(&["--preset", "paper", "--seed", "3", "--fps", "30"]));
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,y,z,qx,qy,qz,qw,motion");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 10);
    let num = |r: &Vec<&str>, i: usize| r[i].parse::<f64>().unwrap();
    assert_eq!(num(&rows[0], 2), 1.25); // released at the preset's 1.25 m
    assert_eq!(num(rows.last().unwrap(), 2), 0.0); // ends on the ground
    for r in &rows {
        assert_eq!(r.len(), 9);
        let q: f64 = (4..8).map(|i| num(r, i).powi(2)).sum();
        assert!((q - 1.0).abs() < 1e-4, "quaternion not unit: {r:?}");
        assert!(r[8].parse::<freefall_core::Regime>().is_ok(), "{}", r[8]);
    }
    // Time steps of 1/30 s, last row at touchdown; duration near h/U = 1.25/0.807 s.
    let t_end = num(rows.last().unwrap(), 0);
    assert!((t_end / (1.25 / 0.807) - 1.0).abs() < 0.3, "{t_end}");
}

#[test]
fn json_rows_have_the_csv_keys_and_same_seed_repeats() {
    let args = [&COIN[..], &["--height", "0.5", "--seed", "9", "--json"]].concat();
    let a = ok_stdout(&synth(&args));
    let b = ok_stdout(&synth(&args));
    assert_eq!(a, b, "same seed, same output");
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    let rows = v.as_array().unwrap();
    for key in ["t", "x", "y", "z", "qx", "qy", "qz", "qw", "motion"] {
        assert!(rows[0].get(key).is_some(), "missing {key}");
    }
    // The coin (disk, main motion fluttering) only uses levels 1–2.
    for r in rows {
        let m = r["motion"].as_str().unwrap();
        assert!(m == "fluttering" || m == "steady_descent", "{m}");
    }
    assert_eq!(rows.last().unwrap()["y"].as_f64().unwrap(), 0.0);
}

#[test]
fn bad_input_is_one_line_and_non_zero() {
    for args in [
        vec!["--preset", "anvil"],
        vec!["--preset", "coin", "--height", "-1"],
        vec!["--preset", "coin", "--fps", "0"],
        body(
            "disk",
            "0.02",
            "0.0015",
            "500",
            &["--fluid", "water", "--height", "1"],
        ),
        body(
            "ellipse",
            "0.02",
            "0.001",
            "700",
            &["--fluid", "air", "--height", "1"],
        ),
        body("disk", "0.02", "0.0015", "2700", &["--fluid", "water"]),
    ] {
        let out = synth(&args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("freefall: error:"), "{err}");
    }
}

/// The frame rate is bounded (1e9 would abort on a 150 GB allocation, 3e38 wrap the frame
/// count), and the times of an accepted rate strictly increase.
#[test]
fn the_frame_rate_is_bounded_and_time_increases() {
    for fps in ["1e9", "3e38", "1e7", "20000"] {
        let out = synth(&["--preset", "paper", "--fps", fps]);
        assert!(!out.status.success(), "--fps {fps}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("sample rate"), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    let text = ok_stdout(&synth(&[
        "--preset", "paper", "--seed", "1", "--fps", "10000",
    ]));
    let times: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(times.len() > 10_000);
    assert!(
        times.windows(2).all(|w| w[1] > w[0]),
        "times repeat or go back"
    );
}

#[test]
fn the_paper_preset_lands_where_the_library_default_lands() {
    // The CLI's default path is the library's default path (the one the README shows and
    // docs/validation.md measures against Fig 4.5): `Synthesizer::new` on the built-in
    // database, `synthesize` with the preset's body and fluid. Same landing point per seed.
    use freefall_core::synthesis::{Preset, Release, Synthesizer};
    let paper = Preset::paper();
    let library = Synthesizer::new(freefall_db::Database::builtin().segment_set());
    for seed in [1u64, 2, 17, 400] {
        let seed_text = seed.to_string();
        let args = [
            "--preset", "paper", "--height", "1.25", "--seed", &seed_text,
        ];
        let text = ok_stdout(&synth(&args));
        let last: Vec<f32> = text
            .lines()
            .last()
            .unwrap()
            .split(',')
            .take(4)
            .map(|v| v.parse().unwrap())
            .collect();
        let fall = library
            .synthesize(&paper.body, &paper.fluid, &Release::from_height(1.25), seed)
            .unwrap();
        let landing = fall.landing_point();
        assert_eq!(
            (last[1], last[2], last[3]),
            (landing.x, landing.y, landing.z),
            "seed {seed}"
        );
    }
}
