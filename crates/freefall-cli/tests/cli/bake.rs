//! `freefall bake` end to end: runs the real binary and reads back what it wrote.

use std::path::Path;
use std::process::Output;

use crate::common::{self, body, ok_stdout, COIN};

fn bake(args: &[&str]) -> Output {
    common::freefall("bake", args)
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn glb_and_gltf_are_written_with_the_requested_objects() {
    let dir = tempdir();
    let glb = dir.path().join("falls.glb");
    let text = ok_stdout(&bake(&[
        "--preset",
        "paper",
        "--count",
        "3",
        "--seed",
        "2",
        "--out",
        path_str(&glb),
    ]));
    assert!(text.contains("3 objects"), "{text}");
    let bytes = std::fs::read(&glb).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
        bytes.len()
    );

    // .gltf + .bin by extension; the JSON names the .bin and has one node per storm slot
    // that was ever visible, under one root node with the timing in its extras.
    let gltf = dir.path().join("storm.gltf");
    ok_stdout(&bake(&[
        "--preset",
        "leaf",
        "--storm",
        "1",
        "--petals",
        "20",
        "--fps",
        "20",
        "--out",
        path_str(&gltf),
    ]));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&gltf).unwrap()).unwrap();
    assert_eq!(json["buffers"][0]["uri"], "storm.bin");
    let bin = std::fs::read(dir.path().join("storm.bin")).unwrap();
    assert_eq!(
        json["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin.len()
    );
    let nodes = json["nodes"].as_array().unwrap().len() - 1;
    assert!((1..=20).contains(&nodes), "{nodes}");
    assert_eq!(
        json["animations"][0]["channels"].as_array().unwrap().len(),
        3 * nodes
    );
    let root = &json["nodes"][json["scenes"][0]["nodes"][0].as_u64().unwrap() as usize];
    assert_eq!(root["children"].as_array().unwrap().len(), nodes);
    assert_eq!(root["extras"]["freefall"]["fps"], 20.0);
    assert_eq!(root["extras"]["freefall"]["frame_end"], 20.0);
}

#[test]
fn csv_and_json_hold_the_same_falls() {
    let dir = tempdir();
    let csv = dir.path().join("coins.csv");
    let json = dir.path().join("coins.json");
    let args = [
        &COIN[..],
        &["--height", "0.5", "--count", "2", "--seed", "4"],
    ]
    .concat();
    ok_stdout(&bake(&[&args[..], &["--out", path_str(&csv)]].concat()));
    ok_stdout(&bake(
        &[&args[..], &["--format", "json", "--out", path_str(&json)]].concat(),
    ));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "object,t,x,y,z,qx,qy,qz,qw,motion");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let doc: freefall_bake::BakeDocument =
        serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let freefall_bake::BakeDocument::Falls { falls, fps, .. } = doc else {
        panic!("falls expected");
    };
    assert_eq!(fps, 30.0);
    assert_eq!(falls.len(), 2);
    assert_eq!(rows.len(), falls[0].len() + falls[1].len());
    // Same samples in both: first row of the second fall.
    let r = &rows[falls[0].len()];
    assert_eq!(r[0], "1");
    assert_eq!(r[3].parse::<f32>().unwrap(), falls[1][0].position.y);
    assert_eq!(falls[1][0].position.y, 0.5); // released at --height
    assert_eq!(falls[1].last().unwrap().position.y, 0.0); // lands
}

#[test]
fn a_failed_bake_leaves_an_existing_file_alone() {
    let dir = tempdir();
    let out = dir.path().join("keep.glb");
    std::fs::write(&out, b"precious").unwrap();
    // Fails after parsing (a custom body without --height), then at synthesis (foam in water
    // floats): the old contents survive and no temporary file is left behind.
    for args in [
        body("disk", "0.02", "0.001", "2700", &["--fluid", "water"]),
        body(
            "disk",
            "0.05",
            "0.002",
            "30",
            &["--fluid", "water", "--height", "1"],
        ),
    ] {
        let o = bake(&[&args[..], &["--out", path_str(&out)]].concat());
        assert!(!o.status.success());
        assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    }
    let entries: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(entries.len(), 1, "a temporary file was left behind");
    // A successful bake replaces it whole.
    ok_stdout(&bake(&["--preset", "coin", "--out", path_str(&out)]));
    assert_eq!(&std::fs::read(&out).unwrap()[..4], b"glTF");
}

#[test]
fn bad_arguments_are_one_line_errors() {
    let dir = tempdir();
    let out = dir.path().join("x.glb");
    let o = path_str(&out);
    for (args, needle) in [
        (vec!["--preset", "anvil", "--out", o], "anvil"),
        (
            vec!["--preset", "coin", "--count", "0", "--out", o],
            "count",
        ),
        (vec!["--preset", "coin", "--fps", "0", "--out", o], "fps"),
        (
            vec!["--preset", "coin", "--tolerance-angle", "-1", "--out", o],
            "angle tolerance",
        ),
        (
            vec![
                "--preset",
                "coin",
                "--tolerance-position",
                "nan",
                "--out",
                o,
            ],
            "position tolerance",
        ),
        (
            vec!["--preset", "coin", "--storm", "-2", "--out", o],
            "seconds",
        ),
        (vec!["--preset", "coin", "--out", "x.png"], "format"),
        (
            vec![
                "--preset", "coin", "--storm", "1", "--petals", "0", "--out", o,
            ],
            "petals",
        ),
        // Rejected values print as typed (no long digit strings of f32s, no "got inf" for 1e308).
        (
            vec!["--preset", "coin", "--fps", "1e30", "--out", o],
            "fps = 1e30 is invalid",
        ),
        (
            vec!["--preset", "coin", "--fps", "1000.0001", "--out", o],
            "= 1000.0001 is invalid",
        ),
        (
            vec!["--preset", "coin", "--storm", "1e308", "--out", o],
            "beyond the range of the f32",
        ),
    ] {
        let r = bake(&args);
        assert!(!r.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!out.exists());
}

/// Runs `freefall bake ARGS` with its address space limited to `limit_kib` (`ulimit -v`), so
/// a bake that tries to allocate what it was asked for aborts instead of swapping.
fn bake_limited(limit_kib: u64, args: &[&str]) -> Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {limit_kib} && exec \"$0\" bake \"$@\""))
        .arg(env!("CARGO_BIN_EXE_freefall"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn huge_bakes_are_refused_up_front_naming_their_size() {
    // Each of these would abort (SIGABRT, rc 134) allocating gigabytes if it were accepted.
    let dir = tempdir();
    let glb = dir.path().join("big.glb");
    let csv = dir.path().join("x.csv");
    let (glb, csv) = (path_str(&glb), path_str(&csv));
    let started = std::time::Instant::now();
    for (args, needle) in [
        (
            vec![
                "--preset", "petal", "--storm", "33333", "--fps", "30", "--petals", "200", "--out",
                glb,
            ],
            "200 objects x 999990 samples = 199998000 samples (about 9155 MiB",
        ),
        (
            vec![
                "--preset", "petal", "--storm", "1", "--petals", "16777216", "--out", glb,
            ],
            "petals = 16777216 is invalid: expected in 1..=1048576",
        ),
        (
            vec![
                "--preset", "petal", "--storm", "10", "--petals", "1000000", "--out", csv,
            ],
            "= 300000000 samples",
        ),
        (
            vec!["--preset", "petal", "--count", "4294967295", "--out", csv],
            "count = 4294967295 is invalid: expected in 1..=16777216",
        ),
        (
            vec!["--preset", "petal", "--count", "4294967296", "--out", csv],
            "count = 4294967296 is invalid: expected in 1..=16777216",
        ),
        (
            vec!["--preset", "paper", "--count", "16000000", "--out", csv],
            "16000000 objects x",
        ),
    ] {
        let r = bake_limited(2_000_000, &args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_gltf_pair_is_checked_before_anything_is_written() {
    let dir = tempdir();
    // A FIFO .gltf must be refused before its .bin is replaced.
    let q = dir.path().join("q.gltf");
    std::fs::write(dir.path().join("q.bin"), b"DATA\n").unwrap();
    assert!(std::process::Command::new("mkfifo")
        .arg(&q)
        .status()
        .unwrap()
        .success());
    // Item 4b: the JSON overwrote its own buffer; item 19: /dev/full was found out only
    // after the whole storm had been recorded.
    let same = dir.path().join("same.bin");
    let started = std::time::Instant::now();
    for (args, needle) in [
        (vec!["--preset", "petal", "--out", path_str(&q)], "FIFO"),
        (
            vec![
                "--preset",
                "petal",
                "--format",
                "gltf",
                "--out",
                path_str(&same),
            ],
            "same name with .bin",
        ),
        (
            vec![
                "--preset",
                "petal",
                "--format",
                "gltf",
                "--out",
                "/dev/full",
            ],
            "a device",
        ),
        (
            vec![
                "--preset",
                "petal",
                "--storm",
                "60",
                "--petals",
                "2000",
                "--format",
                "csv",
                "--out",
                "/dev/full",
            ],
            "a device",
        ),
    ] {
        let r = bake(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(started.elapsed().as_secs() < 20, "{:?}", started.elapsed());
    assert_eq!(std::fs::read(dir.path().join("q.bin")).unwrap(), b"DATA\n");
    assert!(!same.exists());
    assert!(!Path::new("/dev/full.bin").exists());
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["q.bin", "q.gltf"]);
}

#[test]
fn concurrent_bakes_of_one_gltf_leave_a_matching_pair() {
    // Concurrent bakes to one g.gltf must leave a .gltf whose byteLength matches the .bin
    // beside it.
    let dir = tempdir();
    let gltf = dir.path().join("g.gltf");
    for round in 0..3 {
        let children: Vec<_> = (0..6)
            .map(|k| {
                let seed = (10 * round + k).to_string();
                std::process::Command::new(env!("CARGO_BIN_EXE_freefall"))
                    .args(["bake", "--preset", "coin", "--count", "2", "--seed", &seed])
                    .args(["--tolerance-position", "0", "--tolerance-angle", "0"])
                    .arg("--out")
                    .arg(&gltf)
                    .stdout(std::process::Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut c in children {
            assert!(c.wait().unwrap().success());
        }
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&gltf).unwrap()).unwrap();
        let bin = std::fs::metadata(dir.path().join("g.bin")).unwrap().len();
        assert_eq!(
            json["buffers"][0]["byteLength"].as_u64().unwrap(),
            bin,
            "round {round}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }
}
