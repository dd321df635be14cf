//! Standard output and error that cannot be written: a full
//! disk, a closed descriptor, a broken pipe give a non-zero exit, never a panic (101) or a
//! silent success.

use std::process::{Command, Output};

/// Runs `freefall ARGS REDIRECTIONS` through `sh`, so the test can close or redirect its
/// descriptors.
fn sh(args: &str, redirections: &str) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("exec \"$0\" {args} {redirections}"))
        .arg(env!("CARGO_BIN_EXE_freefall"))
        .output()
        .unwrap()
}

#[test]
fn help_and_version_that_cannot_be_written_fail() {
    for args in ["--help", "--version", "bake --help"] {
        for redirect in [">/dev/full", ">&-"] {
            let o = sh(args, redirect);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{args} {redirect}: {err}");
            assert_eq!(err.trim().lines().count(), 1, "{args} {redirect}: {err}");
            assert!(err.contains("standard output"), "{args} {redirect}: {err}");
        }
        // Written normally, it is a success.
        let o = sh(args, "");
        assert!(o.status.success() && !o.stdout.is_empty(), "{args}");
    }
}

#[test]
fn errors_with_a_full_or_closed_stderr_do_not_panic() {
    for args in [
        "classify --preset anvil",
        "db build --segments -1",
        "bake --preset coin --count 0 --out x.csv",
    ] {
        for redirect in ["2>/dev/full", "2>&-"] {
            let o = sh(args, redirect);
            assert!(
                matches!(o.status.code(), Some(1 | 2)),
                "{args} {redirect}: {:?}",
                o.status
            );
        }
    }
}

#[test]
fn argument_errors_are_one_line() {
    // Item 17: clap's errors were four lines (message, blank, usage, "for more information");
    // item 13: `--seed -1` said only "unexpected argument".
    for (args, needle) in [
        ("db build --segments -1", "a negative number is not a value"),
        (
            "synth --preset coin --seed -1",
            "a negative number is not a value",
        ),
        ("bake --preset coin --bogus", "--bogus"),
        ("synth --preset", "a value is required"),
        // The missing arguments are named, on the same line.
        ("ode", "were not provided: --"),
    ] {
        let o = sh(args, "");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args}: {err}");
        assert!(err.starts_with("freefall: error: "), "{args}: {err}");
        assert!(err.contains(needle), "{args}: {err}");
    }
}

/// Errors name the real cause: a 10³⁹ m/s wind is not a bad `--spacing`, a 10³⁰⁸ s duration
/// not exactly 18446744073709551615 steps, and 10 000 samples per second over a 400 m fall
/// not "at most 10000, got 10000.0".
#[test]
fn errors_name_the_real_cause() {
    let cases: [(&str, &[&str], &[&str]); 3] = [
        (
            "wind",
            &[
                "--dims",
                "1",
                "--size",
                "64",
                "--spacing",
                "1",
                "--height",
                "2",
                "--terrain",
                "grass",
                "--mean-speed",
                "1e39",
            ],
            &["mean speed", "at most 10000 m/s", "1e39"],
        ),
        (
            "ode",
            &["--model", "apw", "--dt", "0.01", "--duration", "1e308"],
            &["more than 1.8e19 steps"],
        ),
        (
            "synth",
            &["--preset", "paper", "--height", "400", "--fps", "10000"],
            &["too fine", "s fall", "at most"],
        ),
    ];
    for (command, args, wanted) in cases {
        let out = crate::common::freefall(command, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{command} {args:?} succeeded");
        assert_eq!(err.lines().count(), 1, "{err}");
        for w in wanted {
            assert!(err.contains(w), "{command}: {err:?} does not say {w:?}");
        }
        assert!(!err.contains("spacing"), "{err}");
    }
}
