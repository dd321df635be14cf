//! `freefall db build | inspect | verify` through the real binary.

use std::process::Command;

fn freefall() -> Command {
    Command::new(env!("CARGO_BIN_EXE_freefall"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("freefall-cli-db-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn build_inspect_verify_round_trip() {
    let path = tmp("cli.ffdb");
    let out = freefall()
        .args(["db", "build", "--segments", "300", "--seed", "7", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let out = freefall()
        .args(["db", "inspect", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let segments = v["segments"].as_u64().unwrap();
    assert!((280..=320).contains(&segments), "{segments}");
    assert!(v["frames"].as_u64().unwrap() > 2 * segments);
    assert_eq!(v["checksum_ok"], serde_json::Value::Bool(true));
    let motions = v["motions"].as_object().unwrap();
    let names = [
        "steady_descent",
        "fluttering",
        "chaotic",
        "tumbling",
        "helix",
        "spiral",
    ];
    let mut sum = 0;
    for name in names {
        let n = motions[name].as_u64().unwrap();
        assert!(n > 0, "{name}");
        sum += n;
    }
    assert_eq!(sum, segments);
    assert_eq!(motions.len(), 6);
    assert_eq!(v["seed"].as_u64(), Some(7));

    let text = freefall()
        .args(["db", "inspect"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("tumbling"));

    let ok = freefall()
        .args(["db", "verify"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(ok.status.success());

    // Same seed, same bytes.
    let again = tmp("cli-again.ffdb");
    let out = freefall()
        .args(["db", "build", "--segments", "300", "--seed", "7", "--out"])
        .arg(&again)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
fn verify_fails_on_a_damaged_file_with_one_line() {
    let path = tmp("damaged.ffdb");
    let out = freefall()
        .args(["db", "build", "--segments", "120", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let mut b = std::fs::read(&path).unwrap();
    let n = b.len();
    b[n - 40] ^= 1;
    std::fs::write(&path, &b).unwrap();
    for cmd in ["verify", "inspect"] {
        let out = freefall().args(["db", cmd]).arg(&path).output().unwrap();
        assert!(!out.status.success(), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("checksum"), "{err}");
    }
}

#[test]
fn bad_input_gives_a_one_line_error() {
    let missing = tmp("nope.ffdb");
    let out = freefall()
        .args(["db", "verify"])
        .arg(&missing)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr)
            .trim_end()
            .lines()
            .count(),
        1
    );

    let not_db = tmp("not-a-db.txt");
    std::fs::write(
        &not_db,
        "just some text, long enough to hold a preamble......",
    )
    .unwrap();
    let out = freefall()
        .args(["db", "verify"])
        .arg(&not_db)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not a freefall segment database"), "{err}");

    let out = freefall()
        .args(["db", "build", "--segments", "3", "--out"])
        .arg(tmp("tiny.ffdb"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("segment count"), "{err}");
}

/// Builds `segments` segments with `seed` to `path` and returns the process output.
fn build_to(path: &std::path::Path, seed: u64, segments: usize) -> std::process::Output {
    freefall()
        .args(["db", "build", "--segments"])
        .arg(segments.to_string())
        .arg("--seed")
        .arg(seed.to_string())
        .arg("--out")
        .arg(path)
        .output()
        .unwrap()
}

/// Names in `dir` other than `keep`.
fn strays(dir: &std::path::Path, keep: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !keep.contains(&n.as_str()))
        .collect()
}

fn fresh_dir(name: &str) -> std::path::PathBuf {
    let d = tmp(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two builds to one `--out` both succeed, the file is one complete build
/// (byte-identical to a build of that seed alone), and readers verifying the path while it
/// is replaced never crash (SIGBUS) or see a damaged file.
#[test]
fn concurrent_builds_to_one_path_never_mix_and_readers_never_crash() {
    let dir = fresh_dir("race");
    let segments = 3000;
    let reference: Vec<Vec<u8>> = [1u64, 2]
        .iter()
        .map(|&seed| {
            let p = dir.join(format!("ref{seed}.ffdb"));
            assert!(build_to(&p, seed, segments).status.success());
            std::fs::read(&p).unwrap()
        })
        .collect();
    let out = dir.join("s.ffdb");
    std::fs::write(&out, &reference[0]).unwrap();
    for round in 0..4 {
        let builds: Vec<_> = [1u64, 2]
            .iter()
            .map(|&seed| {
                freefall()
                    .args(["db", "build", "--segments", &segments.to_string()])
                    .args(["--seed", &seed.to_string(), "--out"])
                    .arg(&out)
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let readers: Vec<_> = (0..3)
            .map(|_| {
                let out = out.clone();
                std::thread::spawn(move || {
                    let mut results = Vec::new();
                    for _ in 0..6 {
                        results.push(
                            freefall()
                                .args(["db", "verify"])
                                .arg(&out)
                                .output()
                                .unwrap(),
                        );
                    }
                    results
                })
            })
            .collect();
        for b in builds {
            let o = b.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "round {round}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        for r in readers {
            for o in r.join().unwrap() {
                assert!(
                    o.status.success(),
                    "round {round}: a reader failed ({:?}): {}",
                    o.status,
                    String::from_utf8_lossy(&o.stderr)
                );
            }
        }
        let now = std::fs::read(&out).unwrap();
        assert!(
            now == reference[0] || now == reference[1],
            "round {round}: the file is neither build"
        );
        assert_eq!(
            strays(&dir, &["ref1.ffdb", "ref2.ffdb", "s.ffdb"]),
            Vec::<String>::new()
        );
    }
}

/// An old-style temporary path planted as a symlink is never followed, and
/// special files are refused as destinations.
#[cfg(unix)]
#[test]
fn planted_temporaries_and_special_destinations_are_safe() {
    let dir = fresh_dir("planted");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, b"precious").unwrap();
    std::os::unix::fs::symlink(&victim, dir.join("o.ffdb.tmp")).unwrap();
    let o = build_to(&dir.join("o.ffdb"), 1, 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
    assert!(std::fs::symlink_metadata(dir.join("o.ffdb.tmp"))
        .unwrap()
        .file_type()
        .is_symlink());
    for (dest, kind) in [("/dev/full", "a device"), ("/dev/null", "a device")] {
        let o = build_to(std::path::Path::new(dest), 1, 120);
        assert!(!o.status.success(), "{dest}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(kind) && err.contains("cannot write"), "{err}");
    }
}

/// A directory as `--out` fails with a message that says writing, and leaves nothing behind
/// (no complete `<dir>.tmp` beside it).
#[test]
fn a_failed_write_leaves_no_temporary_file() {
    let dir = fresh_dir("outdir");
    let target = dir.join("target");
    std::fs::create_dir(&target).unwrap();
    let o = build_to(&target, 1, 120);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cannot write") && err.contains("a directory"),
        "{err}"
    );
    assert!(!err.contains("cannot read"), "{err}");
    assert_eq!(strays(&dir, &["target"]), Vec::<String>::new());
    assert_eq!(strays(&target, &[]), Vec::<String>::new());
}

/// Builds killed at any moment never damage the destination: it stays the
/// complete old file or becomes the complete new one. (A build killed during the short
/// write itself can leave its uniquely named hidden temporary file, which nothing reuses.)
#[test]
fn killed_builds_never_damage_the_destination() {
    let dir = fresh_dir("killed");
    let old_path = dir.join("old.ffdb");
    let new_path = dir.join("new.ffdb");
    assert!(build_to(&old_path, 1, 2000).status.success());
    assert!(build_to(&new_path, 2, 2000).status.success());
    let old = std::fs::read(&old_path).unwrap();
    let new = std::fs::read(&new_path).unwrap();
    let out = dir.join("o.ffdb");
    let start = std::time::Instant::now();
    assert!(build_to(&out, 2, 2000).status.success());
    let full = start.elapsed();
    for i in 0..8u32 {
        std::fs::write(&out, &old).unwrap();
        let mut child = freefall()
            .args(["db", "build", "--segments", "2000", "--seed", "2", "--out"])
            .arg(&out)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(full * i / 7);
        let _ = child.kill();
        let _ = child.wait();
        let now = std::fs::read(&out).unwrap();
        assert!(now == old || now == new, "kill {i}: damaged destination");
        for name in strays(&dir, &["old.ffdb", "new.ffdb", "o.ffdb"]) {
            assert!(
                name.starts_with(".o.ffdb.") && name.ends_with(".tmp"),
                "kill {i}: unexpected {name}"
            );
        }
    }
}

/// Runs `freefall ARGS` and fails the test if it takes more than `limit`.
fn within(
    args: &[&str],
    path: &std::path::Path,
    limit: std::time::Duration,
) -> std::process::Output {
    let mut child = freefall()
        .args(args)
        .arg(path)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("freefall {args:?} still running after {limit:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// A FIFO given as the database is refused at once (reading it would block forever).
#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_blocking() {
    let dir = fresh_dir("fifo");
    let fifo = dir.join("p");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    for cmd in ["verify", "inspect"] {
        let o = within(&["db", cmd], &fifo, std::time::Duration::from_secs(20));
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("FIFO") && err.contains("not a regular file"),
            "{err}"
        );
    }
}

/// A huge sparse file with a plausible preamble is refused by the cheap checks before any
/// checksum is computed (checksumming it would take a minute).
#[test]
fn a_huge_sparse_file_is_refused_before_its_checksum() {
    let dir = fresh_dir("sparse");
    let path = dir.join("huge.ffdb");
    assert!(build_to(&path, 1, 120).status.success());
    let mut b = std::fs::read(&path).unwrap();
    let frames_offset = u64::from_le_bytes(b[24..32].try_into().unwrap());
    let frames: u64 = 1 << 30; // 32 GiB of frames, never written (a sparse file)
    b[32..40].copy_from_slice(&frames.to_le_bytes());
    let len = frames_offset + 32 * frames + 4;
    let f = std::fs::File::create(&path).unwrap();
    use std::io::Write;
    (&f).write_all(&b[..frames_offset as usize]).unwrap();
    if f.set_len(len).is_err() {
        return; // a file system without sparse files of this size
    }
    drop(f);
    let o = within(&["db", "verify"], &path, std::time::Duration::from_secs(20));
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("segments cover"), "{err}");
    let _ = std::fs::remove_file(&path);
}

/// Output errors are errors, a broken pipe ends quietly, a closed stdout
/// is reported.
#[cfg(unix)]
#[test]
fn stdout_failures_are_reported_and_a_broken_pipe_is_quiet() {
    let path = tmp("stdout.ffdb");
    assert!(build_to(&path, 1, 120).status.success());
    for args in [
        &["db", "verify"][..],
        &["db", "inspect"],
        &["db", "inspect", "--json"],
    ] {
        let o = freefall()
            .args(args)
            .arg(&path)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("cannot write to standard output"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        // Descriptor 1 closed: reported, not lost with exit 0.
        let o = Command::new("sh")
            .arg("-c")
            .arg("exec \"$0\" \"$@\" >&-")
            .arg(env!("CARGO_BIN_EXE_freefall"))
            .args(args)
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?} with stdout closed");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("standard output is closed"), "{err}");
    }
    // A reader that goes away: no panic, no message, the SIGPIPE-style status.
    let mut child = Command::new(env!("CARGO_BIN_EXE_freefall"))
        .args(["wind", "--dims", "2", "--size", "512", "--spacing", "1"])
        .args(["--mean-speed", "4", "--height", "2", "--roughness", "0.03"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::Read;
        let mut first = [0u8; 64];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    }
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(141));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The cluster count is bounded (k near the segment count would take O(k²n)).
#[test]
fn an_absurd_cluster_count_is_refused() {
    let o = freefall()
        .args([
            "db",
            "build",
            "--segments",
            "20000",
            "--clusters",
            "20000",
            "--out",
        ])
        .arg(tmp("k.ffdb"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cluster count 20000 is out of range"), "{err}");
}

/// `db verify` refuses a file whose values were edited and resealed.
#[test]
fn verify_refuses_resealed_nonsense() {
    let path = tmp("nonsense.ffdb");
    assert!(build_to(&path, 1, 120).status.success());
    let db = freefall_db::Database::open(&path).unwrap();
    let mut header = db.header().clone();
    header.metadata.frames_per_unit_time = 1e30;
    let bytes = freefall_db::format::encode(&header, db.frames()).unwrap();
    drop(db);
    std::fs::write(&path, bytes).unwrap();
    let o = freefall()
        .args(["db", "verify"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("frames per unit time 1e30"), "{err}");
}

/// `db build`: the destination is checked before the build.
#[test]
fn db_build_to_a_device_is_refused_before_building() {
    let started = std::time::Instant::now();
    let out = crate::common::freefall(
        "db",
        &["build", "--out", "/dev/full", "--segments", "100000"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("a device"), "{err}");
    assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
}
