//! The largest accepted build must fit in memory. Measured in a process of
//! its own (this file is its own test binary), from the peak resident set the kernel
//! reports, and extrapolated linearly to `MAX_SEGMENTS`.

#[cfg(target_os = "linux")]
fn status_kib(field: &str) -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix(field))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

#[cfg(target_os = "linux")]
#[test]
fn the_largest_build_fits_in_a_third_of_24_gb() {
    use freefall_db::BuildParams;
    use freefall_db::{build_database as build, MAX_SEGMENTS};
    let before = status_kib("VmRSS:");
    let segments = 20_000;
    let db = build(&BuildParams {
        segments,
        ..BuildParams::default()
    })
    .unwrap();
    let peak = status_kib("VmHWM:");
    let per_segment = (peak.saturating_sub(before) * 1024) as f64 / segments as f64;
    // The built database alone holds 32 bytes per frame; the peak must be more than that
    // (or the measurement measured nothing) and, scaled up, below 8 GiB.
    let frames_per_segment = db.frames().len() as f64 / segments as f64;
    assert!(
        per_segment > 32.0 * frames_per_segment,
        "{per_segment} B per segment"
    );
    let at_max = per_segment * MAX_SEGMENTS as f64;
    assert!(
        at_max < 8.0 * (1u64 << 30) as f64,
        "{per_segment:.0} B per segment: {:.1} GiB at {MAX_SEGMENTS} segments",
        at_max / (1u64 << 30) as f64
    );
}
