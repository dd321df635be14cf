//! `freefall classify` end to end: runs the real binary.

use std::process::Output;

use crate::common;

use common::{body, COIN};

fn freefall(args: &[&str]) -> Output {
    common::freefall("classify", args)
}

fn rel(x: f64, expected: f64) -> f64 {
    (x - expected).abs() / expected
}

#[test]
fn coin_json_matches_the_thesis() {
    // Thesis Table 6.2 (docs/physics.md#table-6-2): the 1-yen coin (aluminium 2700 kg/m³, 2.0 cm,
    // 0.15 cm) in water at 25 °C: U ≈ 0.158 m/s, Re ≈ 3.55e3, I* ≈ 9.9e-3, regular fluttering.
    let mut args = COIN.to_vec();
    args.push("--json");
    let out = freefall(&args);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let num = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("missing {k}: {v}"));
    assert!(rel(num("descent_speed"), 0.158) < 0.01);
    assert!(rel(num("reynolds"), 3.55e3) < 0.01);
    assert!(rel(num("inertia"), 9.94e-3) < 0.01);
    let fr = num("froude");
    assert!(fr.is_finite() && fr > 0.0);
    assert_eq!(v["regime"], "fluttering");
}

#[test]
fn coin_text_names_the_regime() {
    let out = freefall(&COIN);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("fluttering (level 2)"), "{text}");
    assert!(text.contains("Reynolds"), "{text}");
}

#[test]
fn custom_fluid_and_disk_width_equal_to_length() {
    // docs/physics.md#table-6-2: the coin with ν = 1.0e-6 has Re = 3.16e3.
    let out = freefall(&body(
        "disk",
        "0.02",
        "0.0015",
        "2700",
        &[
            "--width",
            "0.02",
            "--fluid-density",
            "1000",
            "--viscosity",
            "1e-6",
            "--json",
        ],
    ));
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(rel(v["reynolds"].as_f64().unwrap(), 3.16e3) < 0.01);
}

#[test]
fn a_paper_ellipse_in_air_tumbles() {
    // docs/physics.md#table-6-2 / thesis §6.2: paper (800 kg/m³; ellipse 8 cm × 2 cm × 0.1 mm) in
    // air has I* of order 1 and is seen to tumble.
    let out = freefall(&body(
        "ellipse",
        "0.08",
        "0.0001",
        "800",
        &["--width", "0.02", "--fluid", "air", "--json"],
    ));
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let inertia = v["inertia"].as_f64().unwrap();
    assert!((0.3..10.0).contains(&inertia), "I* = {inertia}");
    assert_eq!(v["regime"], "tumbling");
}

/// Asserts a failed run: non-zero exit, a one-line message on stderr containing `needle`,
/// nothing on stdout and no panic.
fn assert_rejected(args: &[&str], needle: &str) {
    let out = freefall(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
}

/// The coin's arguments with `flag`'s value replaced.
fn coin_with(flag: &str, value: &'static str) -> Vec<&'static str> {
    let mut args = COIN.to_vec();
    let i = args.iter().position(|a| *a == flag).unwrap();
    args[i + 1] = value;
    args
}

#[test]
fn bad_sizes_and_densities_exit_non_zero_with_a_message() {
    assert_rejected(
        &coin_with("--thickness", "-0.001"),
        "thickness must be positive",
    );
    assert_rejected(&coin_with("--length", "0"), "diameter must be positive");
    assert_rejected(&coin_with("--thickness", "NaN"), "finite");
    assert_rejected(&coin_with("--density", "inf"), "finite");
    assert_rejected(&coin_with("--thickness", "0.03"), "thin plate");
    // Lighter than water: it would rise.
    assert_rejected(&coin_with("--density", "500"), "rises");
}

#[test]
fn bad_shape_and_fluid_arguments_exit_non_zero_with_a_message() {
    assert_rejected(
        &coin_with("--shape", "rectangle"),
        "--width is required for --shape rectangle",
    );
    let mut disk_mismatch = COIN.to_vec();
    disk_mismatch.extend(["--width", "0.03"]);
    assert_rejected(&disk_mismatch, "a disk has one size");
    assert_rejected(
        &COIN[..8],
        "give --fluid air|water|water-25c, or both --fluid-density and --viscosity",
    );
    let mut bad_viscosity = COIN.to_vec();
    bad_viscosity.extend(["--viscosity", "-1e-6"]);
    assert_rejected(&bad_viscosity, "kinematic viscosity must be positive");
}

#[test]
fn unknown_values_are_usage_errors() {
    // clap's own errors: non-zero exit and no panic (clap prints a short usage block).
    for args in [
        coin_with("--shape", "sphere"),
        coin_with("--fluid", "honey"),
    ] {
        let out = freefall(&args);
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("invalid value"), "{stderr}");
        assert!(!stderr.contains("panicked"));
    }
}

/// True when `text` has a run of more than 20 digits (1e308 printed in full).
fn has_digit_run(text: &str) -> bool {
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        if run > 20 {
            return true;
        }
    }
    false
}

/// Overflowing numbers are an error, not inf / NaN / `null` with a
/// regime, and the message prints 1e308 readably.
#[test]
fn overflow_is_an_error_with_a_readable_message() {
    let thin_fluid = ["--fluid-density", "0.001", "--viscosity", "1e-5"];
    let cases = [
        body("disk", "1e308", "0.0015", "2700", &["--fluid", "water-25c"]),
        body(
            "disk",
            "0.02",
            "0.0015",
            "1e308",
            &[&thin_fluid[..], &["--json"]].concat(),
        ),
        body("disk", "0.02", "0.0015", "1e308", &thin_fluid),
    ];
    for args in &cases {
        let out = freefall(args);
        assert!(!out.status.success(), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("not a finite number"), "{err}");
        assert!(!has_digit_run(&err), "{err}");
    }
    // A bad value given as 1e308 is shown as 1e308 too.
    let out = freefall(&body(
        "disk",
        "0.02",
        "0.0015",
        "2700",
        &["--width", "1e308", "--fluid", "water"],
    ));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1e308") && !has_digit_run(&err), "{err}");
}

/// A text report to a full disk is an error, not a panic.
#[cfg(unix)]
#[test]
fn text_output_to_a_full_disk_is_an_error() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_freefall"))
        .arg("classify")
        .args(COIN)
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot write to standard output"), "{err}");
}

/// Extreme but valid numbers print short (a 1e-308 m thickness is not 310 digits, a 1e300
/// kg/m³ body's speed not 150).
#[test]
fn extreme_bodies_print_every_number_short() {
    for (thickness, density) in [("1e-308", "2700"), ("0.0001", "1e300")] {
        let out = freefall(&[
            "--shape",
            "disk",
            "--length",
            "0.02",
            "--thickness",
            thickness,
            "--density",
            density,
            "--fluid",
            "air",
        ]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        for line in text.lines() {
            assert!(line.len() < 160, "{} chars: {line}", line.len());
        }
        assert!(
            text.contains(thickness) || text.contains("0.0001"),
            "{text}"
        );
    }
}
