//! `freefall ode` through the real binary.

use std::process::Output;

use crate::common;

/// Runs `freefall ARGS...`; the first argument is the subcommand (`ode`).
fn freefall(args: &[&str]) -> Output {
    common::freefall(args[0], &args[1..])
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 output")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("utf-8 output")
}

/// Parses CSV rows after checking the header.
fn rows(o: &Output) -> Vec<Vec<f64>> {
    let text = stdout(o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,theta,u,v,omega"));
    lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect()
}

/// The Tanabe–Kaneko model with the added-mass coefficients of thesis Fig 3.2.
const TANABE_KANEKO_FIG_3_2: [&str; 6] = [
    "--model",
    "tanabe-kaneko",
    "--a-perp",
    "4.1",
    "--a-par",
    "0.9",
];

#[test]
fn csv_has_one_row_per_step_for_every_model() {
    for args in [
        &TANABE_KANEKO_FIG_3_2[..],
        &["--model", "belmonte", "--froude", "0.5"][..],
        &["--model", "apw", "--inertia", "0.3"][..],
    ] {
        let mut all = vec!["ode", "--duration", "1", "--dt", "0.01", "--csv"];
        all.extend_from_slice(args);
        let o = freefall(&all);
        assert!(o.status.success(), "{all:?}: {}", stderr(&o));
        let r = rows(&o);
        assert_eq!(r.len(), 101, "{all:?}");
        assert!(r
            .iter()
            .all(|row| row.len() == 7 && row.iter().all(|v| v.is_finite())));
        assert_eq!(r[0][3], 0.3, "default --theta0");
        assert!((r[100][0] - 1.0).abs() < 1e-12);
        assert!(r[100][2] < 0.0, "{all:?} falls");
    }
}

/// Thesis Fig 3.2 parameters through the CLI: the Tanabe–Kaneko plate flutters — x swings
/// both ways and the angle never makes a full turn.
#[test]
fn tanabe_kaneko_fig_3_2_flutters_through_cli() {
    let o = freefall(
        &[
            &["ode"][..],
            &TANABE_KANEKO_FIG_3_2,
            &["--duration", "20", "--dt", "0.001", "--theta0", "-0.3"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = rows(&o);
    let late = &r[r.len() / 4..];
    let (lo, hi) = late.iter().fold((f64::MAX, f64::MIN), |(lo, hi), row| {
        (lo.min(row[3]), hi.max(row[3]))
    });
    assert!(hi - lo < std::f64::consts::PI && hi - lo > 0.2);
    assert!(late.iter().any(|row| row[4] > 0.0) && late.iter().any(|row| row[4] < 0.0));
}

#[test]
fn json_output_has_model_units_and_samples() {
    let o = freefall(&[
        "ode",
        "--model",
        "apw",
        "--duration",
        "0.5",
        "--dt",
        "0.1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["model"], "apw");
    assert_eq!(v["units"], "nondimensional");
    let samples = v["samples"].as_array().expect("samples array");
    assert_eq!(samples.len(), 6);
    for key in ["t", "x", "y", "theta", "u", "v", "omega"] {
        assert!(samples[5][key].is_f64(), "{key}");
    }
}

/// Bad values exit non-zero with one readable line on stderr and nothing on stdout.
#[test]
fn bad_arguments_fail_with_one_line() {
    let cases: [&[&str]; 6] = [
        &["ode", "--model", "apw", "--duration", "1", "--dt", "0"],
        &["ode", "--model", "apw", "--duration", "-1", "--dt", "0.1"],
        &["ode", "--model", "apw", "--duration", "1e9", "--dt", "1e-6"],
        &[
            "ode",
            "--model",
            "apw",
            "--duration",
            "1",
            "--dt",
            "0.1",
            "--inertia",
            "-2",
        ],
        &[
            "ode",
            "--model",
            "tanabe-kaneko",
            "--duration",
            "1",
            "--dt",
            "0.1",
            "--a-par",
            "NaN",
        ],
        &[
            "ode",
            "--model",
            "belmonte",
            "--duration",
            "1",
            "--dt",
            "0.1",
            "--inertia",
            "1",
        ],
    ];
    for args in cases {
        let o = freefall(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("freefall: error: "), "{err}");
        assert!(stdout(&o).is_empty());
    }
    // An unknown model is refused by the argument parser (exit 2), not a panic.
    let o = freefall(&["ode", "--model", "bogus", "--duration", "1", "--dt", "0.1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bogus"));
}

#[test]
fn help_documents_columns_and_units() {
    let o = freefall(&["ode", "--help"]);
    assert!(o.status.success());
    let help = stdout(&o);
    for needle in [
        "t,x,y,theta,u,v,omega",
        "nondimensional",
        "--inertia",
        "--froude",
        "--a-perp",
    ] {
        assert!(help.contains(needle), "help lacks {needle}");
    }
}

/// Negative values, `-inf` included, reach the value checks instead of
/// being read as unknown flags.
#[test]
fn negative_values_reach_the_checks() {
    let apw = |theta0| {
        freefall(&[
            "ode",
            "--model",
            "apw",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--theta0",
            theta0,
        ])
    };
    let o = apw("-inf");
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("--theta0 must be finite"), "{err}");
    let o = apw("-0.4");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).lines().count() > 50);
}
