//! The real `freefall-viewer` binary: argument errors, the no-adapter message, a headless
//! screenshot, and the windowed smoke test under Xvfb.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_freefall-viewer");

fn run_with_deadline(mut cmd: Command, deadline: Duration) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > deadline {
            let _ = child.kill();
            let out = child.wait_with_output().expect("output");
            panic!(
                "{cmd:?} did not finish within {deadline:?}; stderr:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn stderr_lines(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter(|l| !l.contains("XDG_RUNTIME_DIR"))
        .map(str::to_owned)
        .collect()
}

/// Asserts the run failed with exit 1 and exactly one stderr line, and returns that line.
fn the_one_error_line(out: &Output) -> String {
    let lines = stderr_lines(out);
    assert_eq!(out.status.code(), Some(1), "{lines:?}");
    assert_eq!(lines.len(), 1, "{lines:?}");
    lines.into_iter().next().unwrap()
}

#[test]
fn bad_arguments_give_one_line_and_a_non_zero_exit() {
    for args in [
        &["--petals", "banana"][..],
        &["--size", "12"],
        &["--headless", "--frames", "0"],
        &["--preset", "feather"],
        &["--density", "0.5"],
        &["--screenshot", "x.png"],
    ] {
        let mut cmd = Command::new(BIN);
        cmd.args(args);
        let out = run_with_deadline(cmd, Duration::from_secs(30));
        assert!(!out.status.success(), "{args:?} succeeded");
        let lines = stderr_lines(&out);
        assert_eq!(lines.len(), 1, "{args:?}: {lines:?}");
        assert!(lines[0].starts_with("freefall-viewer: "), "{lines:?}");
        assert!(!lines[0].contains("panicked"), "{lines:?}");
    }
}

/// The GPU update has no hills, colliders, gusts or blasts: asking for both is one line
/// naming what it cannot run, exit 1.
#[test]
fn the_gpu_update_refuses_the_world_options_in_one_line() {
    for (args, expected) in [
        (&["--ground", "hills"][..], "a ground other than the level"),
        (&["--collider", "table"], "colliders"),
        (&["--gusts"], "wind source"),
        (&["--blast-at", "1"], "--blast-at"),
    ] {
        let mut cmd = Command::new(BIN);
        cmd.args([
            "--headless",
            "--frames",
            "1",
            "--size",
            "64x64",
            "--petals",
            "100",
        ])
        .args(["--update", "gpu"])
        .args(args);
        let out = run_with_deadline(cmd, Duration::from_secs(120));
        let line = the_one_error_line(&out);
        assert!(
            line.starts_with("freefall-viewer: ") && line.contains(expected),
            "{args:?}: {line}"
        );
    }
    // Bad values of the new flags are refused by the parser, in one line.
    for args in [
        &["--ground", "mountains"][..],
        &["--collider", "chair"],
        &["--pickup-speed", "-1"],
    ] {
        let mut cmd = Command::new(BIN);
        cmd.args(["--headless"]).args(args);
        let out = run_with_deadline(cmd, Duration::from_secs(30));
        assert!(!out.status.success(), "{args:?} succeeded");
        let lines = stderr_lines(&out);
        assert_eq!(lines.len(), 1, "{args:?}: {lines:?}");
    }
}

#[test]
fn no_adapter_is_one_clear_message_naming_the_backends() {
    // dx12 is not compiled in on Linux, so no adapter can exist.
    let mut cmd = Command::new(BIN);
    cmd.args(["--headless", "--frames", "1", "--size", "64x64"])
        .env("WGPU_BACKEND", "dx12");
    let out = run_with_deadline(cmd, Duration::from_secs(60));
    assert_eq!(out.status.code(), Some(1));
    let lines = stderr_lines(&out);
    let line = lines
        .iter()
        .find(|l| l.starts_with("freefall-viewer: "))
        .expect("message");
    assert!(line.contains("no usable GPU adapter"), "{line}");
    assert!(
        line.contains("dx12") && line.contains("WGPU_BACKEND"),
        "{line}"
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

#[test]
fn headless_writes_a_png_of_the_requested_size() {
    let path = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer-cli-shot.png");
    let _ = std::fs::remove_file(&path);
    let mut cmd = Command::new(BIN);
    cmd.args([
        "--headless",
        "--frames",
        "3",
        "--size",
        "320x200",
        "--petals",
        "500",
        "--seed",
        "3",
    ])
    .arg("--screenshot")
    .arg(&path);
    let out = run_with_deadline(cmd, Duration::from_secs(120));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&path).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
}

#[test]
fn a_bad_database_file_is_one_line_and_a_non_zero_exit() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let junk = dir.join("viewer-not-a-database.ffdb");
    std::fs::write(&junk, b"these bytes are not a segment database").expect("write junk");
    let missing = dir.join("viewer-no-such-database.ffdb");
    let _ = std::fs::remove_file(&missing);
    for (path, why) in [
        (&junk, "not a freefall segment database"),
        (&missing, "cannot read"),
    ] {
        let mut cmd = Command::new(BIN);
        cmd.args(["--headless", "--frames", "1", "--size", "64x64", "--db"])
            .arg(path);
        let out = run_with_deadline(cmd, Duration::from_secs(60));
        let line = the_one_error_line(&out);
        assert!(
            line.starts_with("freefall-viewer: cannot use database ") && line.contains(why),
            "{path:?}: {line}"
        );
    }
}

/// A FIFO as `--db` is refused at once instead of blocking forever.
#[cfg(unix)]
#[test]
fn a_fifo_as_database_is_refused_without_blocking() {
    let fifo = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer-fifo.ffdb");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo")
        .success());
    let mut cmd = Command::new(BIN);
    cmd.args(["--headless", "--frames", "1", "--size", "64x64", "--db"])
        .arg(&fifo);
    let out = run_with_deadline(cmd, Duration::from_secs(60));
    let line = the_one_error_line(&out);
    assert!(line.contains("not a regular file"), "{line}");
}

/// A size the CLI accepts but the device cannot render is one
/// line and exit 1 (it was a wgpu panic, exit 101); a negative pitch in its documented
/// range is accepted; a screenshot path that is a directory is refused.
#[test]
fn oversized_frames_and_bad_screenshot_paths_are_errors_not_panics() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let mut cmd = Command::new(BIN);
    cmd.args([
        "--headless",
        "--frames",
        "1",
        "--size",
        "11586x11586",
        "--petals",
        "10",
    ])
    .arg("--screenshot")
    .arg(dir.join("viewer-huge.png"));
    let out = run_with_deadline(cmd, Duration::from_secs(300));
    let line = the_one_error_line(&out);
    assert!(line.contains("--size") || line.contains("GPU"), "{line}");

    let shot_dir = dir.join("viewer-shot-is-a-dir.png");
    std::fs::create_dir_all(&shot_dir).expect("mkdir");
    let mut cmd = Command::new(BIN);
    cmd.args([
        "--headless",
        "--frames",
        "1",
        "--size",
        "32x32",
        "--petals",
        "10",
    ])
    .args(["--camera-pitch", "-5"])
    .arg("--screenshot")
    .arg(&shot_dir);
    let out = run_with_deadline(cmd, Duration::from_secs(120));
    let line = the_one_error_line(&out);
    assert!(line.contains("a directory"), "{line}");
}

#[test]
fn a_database_file_given_with_db_is_loaded_and_used() {
    // The built-in database written to a file and opened (memory-mapped) with --db renders
    // exactly what the built-in one does: the falls are synthesized over the same segments.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let db = dir.join("viewer-builtin-copy.ffdb");
    freefall_db::Database::builtin()
        .write(&db)
        .expect("write database");
    let shot = |name: &str, with_db: bool| {
        let png = dir.join(name);
        let _ = std::fs::remove_file(&png);
        let mut cmd = Command::new(BIN);
        cmd.args([
            "--headless",
            "--frames",
            "5",
            "--size",
            "160x100",
            "--petals",
            "300",
            "--hide-panel",
        ])
        .arg("--screenshot")
        .arg(&png);
        if with_db {
            cmd.arg("--db").arg(&db);
        }
        let out = run_with_deadline(cmd, Duration::from_secs(120));
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        image::open(&png).expect("png").to_rgba8()
    };
    assert_eq!(
        shot("viewer-db-file.png", true),
        shot("viewer-db-builtin.png", false)
    );
}

fn xvfb_run() -> Option<std::path::PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|p| p.join("xvfb-run"))
            .find(|p| p.is_file())
    })
}

#[test]
fn window_opens_under_xvfb_renders_frames_and_exits_zero() {
    let Some(xvfb) = xvfb_run() else {
        let in_ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
        assert!(
            !in_ci,
            "xvfb-run is missing but CI is set: install it (scripts/install-system-deps)"
        );
        eprintln!("SKIPPED window smoke test: xvfb-run not installed (scripts/install-system-deps installs it)");
        return;
    };
    let mut cmd = Command::new(xvfb);
    cmd.args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(BIN)
        .args([
            "--exit-after-frames",
            "8",
            "--size",
            "640x360",
            "--petals",
            "2000",
        ])
        // The default present mode (Fifo) is what users get; it paces fine under Xvfb.
        .env_remove("WAYLAND_DISPLAY");
    let out = run_with_deadline(cmd, Duration::from_secs(180));
    assert!(
        out.status.success(),
        "windowed run failed ({:?}):\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    // The viewer reports the surface it configured: the window really was opened.
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("surface ") && stderr.contains("present Fifo"),
        "{stderr}"
    );
}

/// Runs the binary through `sh` with `redirections` (closed or full standard streams).
fn sh(args: &str, redirections: &str) -> Output {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("exec \"$0\" {args} {redirections}"))
        .arg(BIN);
    run_with_deadline(cmd, Duration::from_secs(120))
}

#[test]
fn output_that_cannot_be_written_is_an_error_not_a_panic() {
    // --help / --version to a full or closed stdout used to exit 0 with nothing written.
    for args in ["--help", "--version"] {
        for redirect in [">/dev/full", ">&-"] {
            let out = sh(args, redirect);
            let line = the_one_error_line(&out);
            assert!(
                line.contains("standard output"),
                "{args} {redirect}: {line}"
            );
        }
    }
    // An argument error with a full or closed stderr panicked (101).
    for redirect in ["2>/dev/full", "2>&-"] {
        let out = sh("--size -64x64", redirect);
        assert_eq!(out.status.code(), Some(2), "{redirect}");
    }
    // The benchmark report to /dev/full panicked; to a closed stdout it was lost with exit 0.
    let bench = "--headless --frames 1 --bench-frames 2 --size 64x64 --petals 100";
    for redirect in [">/dev/full", ">&-"] {
        let out = sh(bench, redirect);
        let line = the_one_error_line(&out);
        assert!(line.contains("standard output"), "{redirect}: {line}");
    }
    // A broken pipe ends quietly, as the CLI does: 141, nothing on stderr.
    let mut cmd = Command::new("bash");
    cmd.arg("-c")
        .arg(format!("set -o pipefail; \"$0\" {bench} | true"))
        .arg(BIN);
    let out = run_with_deadline(cmd, Duration::from_secs(120));
    assert_eq!(out.status.code(), Some(141), "{:?}", stderr_lines(&out));
    assert!(stderr_lines(&out).is_empty(), "{:?}", stderr_lines(&out));
}
