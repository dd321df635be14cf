//! `freefall db build | inspect | verify`: make and check segment databases.

use std::path::PathBuf;

use freefall_core::Regime;
use freefall_db::stdio::printable;
use freefall_db::{BuildParams, ChecksumStatus, Database};
use serde::Serialize;

use crate::CliResult;

/// Arguments of `freefall db`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: DbCommand,
}

#[derive(clap::Subcommand)]
enum DbCommand {
    /// Build a segment database and write it to a file.
    Build {
        /// Output file.
        #[arg(long)]
        out: PathBuf,
        /// Approximate number of segments (default 1200, the thesis's figure).
        #[arg(long, default_value_t = BuildParams::default().segments)]
        segments: usize,
        /// Seed of the chaotic jitter and the k-means++ seeding.
        #[arg(long, default_value_t = BuildParams::default().seed)]
        seed: u64,
        /// Number of k-means clusters.
        #[arg(long, default_value_t = BuildParams::default().clusters)]
        clusters: usize,
    },
    /// Print a database's contents: segments, frames, motions, clusters, size, checksum.
    Inspect {
        /// Database file.
        file: PathBuf,
        /// Print one JSON document instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Check a database completely (layout, checksum, every frame); exit 0 only if valid.
    Verify {
        /// Database file.
        file: PathBuf,
    },
}

/// Runs `freefall db`.
pub fn run(args: Args) -> CliResult {
    match args.command {
        DbCommand::Build {
            out,
            segments,
            seed,
            clusters,
        } => build(out, segments, seed, clusters),
        DbCommand::Inspect { file, json } => inspect(file, json),
        DbCommand::Verify { file } => verify(file),
    }
}

fn build(out: PathBuf, segments: usize, seed: u64, clusters: usize) -> CliResult {
    let params = BuildParams {
        segments,
        seed,
        clusters,
        ..BuildParams::default()
    };
    // The destination is checked before the build (a device or FIFO is refused at once).
    freefall_db::atomic_write::check_regular_destination(&out)?;
    // A bar only for builds big enough to take a noticeable time, and only on a terminal
    // (indicatif hides itself when stderr is not one).
    let bar = (segments >= 20_000).then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} segments")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message("building");
        bar
    });
    let db = freefall_db::build_database_with_progress(&params, &mut |done, total| {
        if let Some(bar) = &bar {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        }
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    db.write(&out)?;
    crate::output::say(&format!(
        "wrote {} ({} segments, {} frames, {} bytes)",
        out.display(),
        db.segments().len(),
        db.frames().len(),
        db.byte_len()
    ));
    Ok(())
}

#[derive(Serialize)]
struct Inspection {
    file: String,
    segments: usize,
    frames: usize,
    motions: serde_json::Map<String, serde_json::Value>,
    glides: serde_json::Map<String, serde_json::Value>,
    clusters: usize,
    file_size: usize,
    checksum_ok: bool,
    frames_per_unit_time: f32,
    seed: u64,
    orientation_source: String,
    writer: String,
}

fn inspect(file: PathBuf, json: bool) -> CliResult {
    // Read, not mapped: a file truncated meanwhile is an error, not a SIGBUS.
    let db = Database::read(&file)?;
    let set = db.segment_set();
    let mut motions = serde_json::Map::new();
    let mut glides = serde_json::Map::new();
    for r in Regime::ALL {
        motions.insert(r.name().into(), set.count(r).into());
        let left = set
            .group_range(r, freefall_core::segment_set::Glide::Left)
            .len();
        let right = set
            .group_range(r, freefall_core::segment_set::Glide::Right)
            .len();
        glides.insert(
            r.name().into(),
            serde_json::json!({ "left": left, "right": right }),
        );
    }
    let info = Inspection {
        file: file.display().to_string(),
        segments: set.len(),
        frames: db.frames().len(),
        motions,
        glides,
        clusters: db.centroids().len(),
        file_size: db.byte_len(),
        checksum_ok: db.checksum_status() == ChecksumStatus::Verified,
        frames_per_unit_time: db.metadata().frames_per_unit_time,
        seed: db.metadata().seed,
        orientation_source: db.metadata().orientation_source.clone(),
        writer: db.metadata().writer.clone(),
    };
    if json {
        return crate::output::write_json(&info);
    }
    crate::output::with_stdout(|out| {
        writeln!(out, "file:        {}", printable(&info.file))?;
        writeln!(out, "segments:    {}", info.segments)?;
        writeln!(out, "frames:      {}", info.frames)?;
        for r in Regime::ALL {
            let g = &info.glides[r.name()];
            writeln!(
                out,
                "  {:<15} {:>6}  (left {}, right {})",
                r.name(),
                set.count(r),
                g["left"],
                g["right"]
            )?;
        }
        writeln!(out, "clusters:    {}", info.clusters)?;
        writeln!(out, "file size:   {} bytes", info.file_size)?;
        let checksum = if info.checksum_ok {
            "ok"
        } else {
            "not checked"
        };
        writeln!(out, "checksum:    {checksum}")?;
        writeln!(
            out,
            "frame rate:  {} per unit time",
            info.frames_per_unit_time
        )?;
        writeln!(out, "seed:        {}", info.seed)?;
        writeln!(out, "orientation: {}", printable(&info.orientation_source))?;
        writeln!(out, "writer:      {}", printable(&info.writer))
    })?;
    Ok(())
}

fn verify(file: PathBuf) -> CliResult {
    // Read, not mapped: a file another program truncates while it is
    // checked is an error, not a SIGBUS.
    let db = Database::read(&file)?;
    crate::output::with_stdout(|out| {
        writeln!(
            out,
            "{}: ok ({} segments, {} frames)",
            printable(&file.display().to_string()),
            db.segments().len(),
            db.frames().len()
        )
    })?;
    Ok(())
}
