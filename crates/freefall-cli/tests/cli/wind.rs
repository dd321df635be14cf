//! End-to-end tests of `freefall wind`, running the real binary.

use std::process::Output;

use crate::common;

fn freefall(args: &[&str]) -> Output {
    common::freefall("wind", args)
}

fn ok_stdout(args: &[&str]) -> String {
    let out = freefall(args);
    assert!(
        out.status.success(),
        "freefall wind {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The flags every run here names (`--dims`, `--size`, `--spacing`, `--mean-speed`, and a
/// reference height of 2 m), followed by `extra`.
fn field_args<'a>(
    dims: &'a str,
    size: &'a str,
    spacing: &'a str,
    mean_speed: &'a str,
    extra: &[&'a str],
) -> Vec<&'a str> {
    common::flags(
        &[
            ("--dims", dims),
            ("--size", size),
            ("--spacing", spacing),
            ("--mean-speed", mean_speed),
            ("--height", "2"),
        ],
        extra,
    )
}

/// One row of a JSON document's `rows` as numbers.
fn json_row(row: &serde_json::Value) -> Vec<f64> {
    row.as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// Parses CSV output into (header, rows).
fn csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn std_dev(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Least-squares slope of ln S against ln f of the one-sided periodogram of `x` over bins
/// `lo..hi` (plain DFT: the series are short).
fn periodogram_slope(x: &[f64], lo: usize, hi: usize) -> f64 {
    let n = x.len();
    let pts: Vec<(f64, f64)> = (lo..hi)
        .map(|m| {
            let (mut re, mut im) = (0.0, 0.0);
            for (t, v) in x.iter().enumerate() {
                let a = -std::f64::consts::TAU * (m * t) as f64 / n as f64;
                re += v * a.cos();
                im += v * a.sin();
            }
            ((m as f64).ln(), (re * re + im * im).ln())
        })
        .collect();
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn series_rows_follow_the_log_law_mean_and_the_requested_slope() {
    for (beta, tolerance) in [("1.6666666666666667", 0.02), ("2.5", 0.02)] {
        let text = ok_stdout(&field_args(
            "1",
            "1024",
            "0.1",
            "4",
            &["--roughness", "0.3", "--beta", beta, "--seed", "3"],
        ));
        let (header, rows) = csv(&text);
        assert_eq!(header, ["t", "u", "v", "w"]);
        assert_eq!(rows.len(), 1024);
        assert!((rows[10][0] - 1.0).abs() < 1e-9);
        let u: Vec<f64> = rows.iter().map(|r| r[1]).collect();
        let v: Vec<f64> = rows.iter().map(|r| r[2]).collect();
        let w: Vec<f64> = rows.iter().map(|r| r[3]).collect();
        // Mean of u is U(h) = 4 m/s exactly (the fluctuation has no k = 0 mode).
        assert!((u.iter().sum::<f64>() / 1024.0 - 4.0).abs() < 1e-4);
        // Eq. 5.9 ratios of the standard deviations.
        assert!((std_dev(&v) / std_dev(&u) - 0.88).abs() < 0.01);
        assert!((std_dev(&w) / std_dev(&u) - 0.55).abs() < 0.01);
        let b: f64 = beta.parse().unwrap();
        let slope = periodogram_slope(&u, 4, 128);
        assert!((slope + b).abs() < tolerance, "beta {b}: slope {slope}");
    }
}

#[test]
fn plane_rows_same_seed_same_field() {
    let args = |seed: &'static str| {
        field_args("2", "16", "1", "3", &["--terrain", "grass", "--seed", seed])
    };
    let a = ok_stdout(&args("5"));
    let b = ok_stdout(&args("5"));
    let c = ok_stdout(&args("6"));
    assert_eq!(a, b);
    assert_ne!(a, c);
    let (header, rows) = csv(&a);
    assert_eq!(header, ["i", "j", "u", "v", "w"]);
    assert_eq!(rows.len(), 256);
    assert_eq!((rows[17][0], rows[17][1]), (1.0, 1.0));
    let mean_u = rows.iter().map(|r| r[2]).sum::<f64>() / 256.0;
    assert!((mean_u - 3.0).abs() < 1e-4, "mean {mean_u}");
}

#[test]
fn volume_json_projected_field_has_little_divergence() {
    let run = |extra: &[&str]| -> serde_json::Value {
        let mut args = field_args(
            "3",
            "20",
            "0.5",
            "4",
            &["--terrain", "dw-open-grass", "--json", "--seed", "2"],
        );
        args.extend_from_slice(extra);
        serde_json::from_str(&ok_stdout(&args)).unwrap()
    };
    let raw = run(&[]);
    let proj = run(&["--divergence-free"]);
    assert_eq!(
        raw["columns"],
        serde_json::json!(["i", "j", "k", "u", "v", "w"])
    );
    let n = 20;
    let grid = |doc: &serde_json::Value| -> Vec<[f64; 3]> {
        let rows = doc["rows"].as_array().unwrap();
        assert_eq!(rows.len(), n * n * n);
        rows.iter()
            .map(|r| {
                let r = json_row(r);
                [r[3], r[4], r[5]]
            })
            .collect()
    };
    let std = raw["fluctuation_std"].as_array().unwrap();
    let s: Vec<f64> = std.iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((s[1] / s[0] - 0.88).abs() < 0.01 && (s[2] / s[0] - 0.55).abs() < 0.01);
    // Rows are ordered i, j, k (k fastest). Central-difference divergence away from the
    // ground layer k = 0 (zero wind below z0) and the vertical wrap.
    let div_ms = |g: &[[f64; 3]]| {
        let at = |i: usize, j: usize, k: usize| g[((i % n) * n + (j % n)) * n + (k % n)];
        let mut sum = 0.0;
        let mut count = 0.0;
        for i in 0..n {
            for j in 0..n {
                for k in 2..n - 2 {
                    let d = (at(i + 1, j, k)[0] - at(i + n - 1, j, k)[0])
                        + (at(i, j + 1, k)[1] - at(i, j + n - 1, k)[1])
                        + (at(i, j, k + 1)[2] - at(i, j, k - 1)[2]);
                    sum += d * d;
                    count += 1.0;
                }
            }
        }
        sum / count
    };
    let (d_raw, d_proj) = (div_ms(&grid(&raw)), div_ms(&grid(&proj)));
    assert!(d_proj < 0.25 * d_raw, "projected {d_proj} vs raw {d_raw}");
}

#[test]
fn png_uses_the_fig_5_2_colours() {
    let path = std::env::temp_dir().join(format!("freefall_wind_{}.png", std::process::id()));
    let p = path.to_str().unwrap();
    ok_stdout(&field_args(
        "2",
        "64",
        "1",
        "4",
        &["--roughness", "0.3", "--png", p],
    ));
    let img = image::open(&path).unwrap().to_rgb8();
    std::fs::remove_file(&path).ok();
    assert_eq!(img.width(), 256); // 64 nodes, 4 pixels each
    let allowed = [[220, 30, 30], [255, 150, 190], [40, 80, 230], [0, 0, 0]];
    let mut seen = [false; 4];
    for px in img.pixels() {
        let i = allowed
            .iter()
            .position(|c| *c == px.0)
            .expect("only Fig. 5.2 colours");
        seen[i] = true;
    }
    // Around the mean speed both sides of U appear (pink above, blue below).
    assert!(seen[1] && seen[2], "{seen:?}");
}

#[test]
fn bad_parameters_are_one_line_errors() {
    let base = field_args("2", "8", "1", "4", &[]);
    let cases: &[&[&str]] = &[
        &["--roughness", "2"],   // h <= z0
        &["--roughness", "3"],   // h < z0
        &["--roughness", "0"],   // z0 = 0
        &["--roughness", "nan"], // non-finite
        &["--terrain", "moon"],  // unknown preset
        &[],                     // no ground
        &["--roughness", "0.1", "--terrain", "grass"],
        &["--roughness", "0.1", "--beta", "4"],
    ];
    for extra in cases {
        let mut args = base.clone();
        args.extend_from_slice(extra);
        check_error(&args);
    }
    let ground = ["--roughness", "0.03"];
    for (flag, value) in [
        ("--dims", "4"),
        ("--size", "0"),
        ("--size", "1"),
        ("--spacing", "0"),
        ("--spacing", "-1"),
        ("--spacing", "inf"),
        ("--mean-speed", "-1"),
        ("--mean-speed", "nan"),
        ("--height", "0.01"),
    ] {
        let mut args = base.clone();
        let pos = args.iter().position(|a| *a == flag).unwrap();
        args[pos + 1] = value;
        args.extend_from_slice(&ground);
        check_error(&args);
    }
    check_error(&field_args(
        "1",
        "8",
        "1",
        "4",
        &["--roughness", "0.03", "--png", "/tmp/never.png"],
    ));
}

fn check_error(args: &[&str]) {
    let out = freefall(args);
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.starts_with("freefall: error:"), "{args:?}: {err}");
    assert!(out.stdout.is_empty());
}

/// A field that overflows (an extreme spacing) is an error, not rows of
/// NaN with exit 0.
#[test]
fn an_overflowing_field_is_an_error() {
    for json in [false, true] {
        let mut args = field_args("1", "8", "1e25", "4", &["--roughness", "0.03"]);
        if json {
            args.push("--json");
        }
        let out = freefall(&args);
        assert!(!out.status.success(), "json {json}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("not finite"), "{err}");
    }
}

/// The JSON document is streamed and still one valid document whose rows
/// equal the CSV rows.
#[test]
fn streamed_json_equals_the_csv() {
    let base = field_args("2", "16", "1", "4", &["--roughness", "0.03", "--seed", "5"]);
    let (_, csv_rows) = csv(&ok_stdout(&base));
    let mut args = base.clone();
    args.push("--json");
    let doc: serde_json::Value = serde_json::from_str(&ok_stdout(&args)).unwrap();
    let rows = doc["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 256);
    for (j, c) in rows.iter().zip(&csv_rows) {
        let j = json_row(j);
        assert_eq!(j.len(), c.len());
        // serde_json's default float parser may be one ulp off the shortest text.
        for (a, b) in j.iter().zip(c) {
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
    assert_eq!(doc["size"], 16);
}

/// `--png` goes through the atomic writer: a directory is refused, nothing is
/// left behind.
#[test]
fn png_to_a_directory_is_refused() {
    let dir = std::env::temp_dir().join(format!("freefall-wind-png-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("shot.png")).unwrap();
    let target = dir.join("shot.png");
    let out = freefall(&field_args(
        "2",
        "8",
        "1",
        "4",
        &["--roughness", "0.03", "--png", target.to_str().unwrap()],
    ));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("a directory"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

/// `--dims 3 --size 200 --png /dev/full` is refused before the whole volume is synthesized,
/// not after.
#[test]
fn png_to_a_device_is_refused_before_the_field_is_made() {
    let started = std::time::Instant::now();
    let out = freefall(&field_args(
        "3",
        "200",
        "1",
        "4",
        &["--roughness", "0.03", "--png", "/dev/full"],
    ));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("a device"), "{err}");
    assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
}
