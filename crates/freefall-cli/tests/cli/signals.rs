//! SIGINT, SIGTERM and SIGHUP during a write remove its temporary file (a
//! `.k.ffdb.XXXX.tmp` of 0.5–39 MB would otherwise stay behind).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

/// Runs `freefall ARGS` in `dir`, sends `signal` as soon as its temporary file appears, and
/// returns its exit code (`None`: it finished before the temporary was seen).
fn interrupt_write(dir: &Path, args: &[&str], signal: &str) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_freefall"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return None;
        }
        if !temporaries(dir).is_empty() {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no temporary appeared"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    Some(status.code().unwrap_or(-1))
}

#[test]
fn a_signal_during_a_write_removes_the_temporary() {
    let jobs: [(&[&str], &str); 4] = [
        (
            &["db", "build", "--out", "k.ffdb", "--segments", "30000"],
            "INT",
        ),
        (
            &["db", "build", "--out", "k.ffdb", "--segments", "30000"],
            "TERM",
        ),
        (
            &["db", "build", "--out", "k.ffdb", "--segments", "30000"],
            "HUP",
        ),
        (
            &[
                "bake", "--preset", "petal", "--storm", "20", "--petals", "5000", "--out", "k.csv",
            ],
            "INT",
        ),
    ];
    for (args, signal) in jobs {
        let dir = tempfile::tempdir().unwrap();
        // The write may finish before the signal arrives: try again a few times.
        let code = (0..3).find_map(|_| interrupt_write(dir.path(), args, signal));
        assert_eq!(
            code,
            Some(130),
            "{args:?} {signal}: the signal never landed mid-write"
        );
        assert!(
            temporaries(dir.path()).is_empty(),
            "{args:?} {signal}: {:?}",
            temporaries(dir.path())
        );
    }
}
