//! `freefall bake`: synthesized falls or a recorded petal storm as glTF, CSV or JSON.
//!
//! ```text
//! freefall bake --preset paper --count 9 --out falls.glb
//! freefall bake --preset petal --storm 10 --fps 30 --petals 1000 --out storm.gltf
//! freefall bake --shape ellipse --length 0.073 --width 0.042 --thickness 0.0003 \
//!     --density 700 --fluid air --height 2 --count 4 --format csv --out leaves.csv
//! ```
//!
//! The format is `--format`, or else the extension of `--out`. A `.gltf` gets its buffer in
//! a `.bin` of the same stem next to it. Every file is written to a temporary file in the
//! same folder and renamed over the target only once it is complete, so a failed bake never
//! leaves a half-written file behind (and an existing file stays as it was). The
//! destinations are checked before anything is synthesized; a `.gltf` and its `.bin` are
//! written as a pair (`atomic_write::write_pair_atomically`): both complete before either
//! is renamed, renamed together under a lock so concurrent bakes never mix their files.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::body_flags::SubjectFlags;
use crate::output;
use crate::CliResult;
use freefall_bake::{Bake, BakeError, FallsSpec, GltfAsset, StormSpec, Tolerance};
use freefall_core::synthesis::Synthesizer;
use freefall_db::{atomic_write, Database};

/// Output formats of `freefall bake`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Binary glTF 2.0, one file.
    Glb,
    /// glTF 2.0 JSON plus a `.bin` buffer next to it.
    Gltf,
    /// Comma-separated samples with a header line.
    Csv,
    /// One JSON document.
    Json,
}

/// Arguments of `freefall bake`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What falls: `--preset` or the body and fluid flags.
    #[command(flatten)]
    pub subject: SubjectFlags,
    /// Number of falls, released side by side on a square grid.
    #[arg(long, default_value_t = 1, conflicts_with = "storm")]
    pub count: usize,
    /// Release height in metres (falls), or the emitter's height (storm); default with
    /// --preset: the preset's typical height.
    #[arg(long, allow_hyphen_values = true)]
    pub height: Option<f64>,
    /// Distance between neighbouring release points of the falls, metres.
    #[arg(
        long,
        default_value_t = 1.0,
        allow_hyphen_values = true,
        conflicts_with = "storm",
        value_parser = f32_value
    )]
    pub spacing: f32,
    /// Random seed: the same seed gives the same bake.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Record a petal storm for this many seconds instead of baking single falls.
    #[arg(long, allow_hyphen_values = true, value_parser = f32_value)]
    pub storm: Option<f32>,
    /// Most petals alive at once in the storm.
    #[arg(long, default_value_t = 200, requires = "storm")]
    pub petals: usize,
    /// Samples (falls) or frames (storm) per second.
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true, value_parser = f32_value)]
    pub fps: f32,
    /// Output format (default: from the extension of --out).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// glTF keyframe reduction: largest position error, metres (0 with
    /// --tolerance-angle 0 keeps every sample).
    #[arg(long, default_value_t = 0.001, allow_hyphen_values = true, value_parser = f32_value)]
    pub tolerance_position: f32,
    /// glTF keyframe reduction: largest rotation error, degrees.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true, value_parser = f32_value)]
    pub tolerance_angle: f32,
    /// The output file.
    #[arg(long)]
    pub out: PathBuf,
}

/// An f32 flag: a number that an f32 holds. A finite number beyond f32's range (`--storm
/// 1e308`) is refused by name here, rather than becoming infinity and an error that says
/// "got inf"; NaN and infinity are passed on for the checks to refuse.
fn f32_value(s: &str) -> Result<f32, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if v.is_finite() && v.abs() > f64::from(f32::MAX) {
        return Err(format!(
            "{s} is beyond the range of the f32 it is stored in (at most 3.4e38 in magnitude)"
        ));
    }
    Ok(v as f32)
}

impl Args {
    fn format(&self) -> Result<Format, String> {
        if let Some(f) = self.format {
            return Ok(f);
        }
        let ext = self
            .out
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("glb") => Ok(Format::Glb),
            Some("gltf") => Ok(Format::Gltf),
            Some("csv") => Ok(Format::Csv),
            Some("json") => Ok(Format::Json),
            _ => Err(format!(
                "cannot tell the format from {:?}: give --format glb|gltf|csv|json or an \
                 --out ending in .glb, .gltf, .csv or .json",
                self.out.display().to_string()
            )),
        }
    }
}

/// Writes `path` through the database crate's safe writer (a unique temporary file beside
/// it, synced, renamed over `path` only when `write` succeeded; special destinations refused).
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<(), BakeError>,
) -> CliResult {
    atomic_write::write_atomically(path, |w| write(w).map_err(std::io::Error::other))?;
    Ok(())
}

/// A progress bar on stderr (drawn only when stderr is a terminal).
fn progress_bar(what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

/// Runs `freefall bake`.
pub fn run(args: Args) -> CliResult {
    let format = args.format()?;
    let (preset, height) = args.subject.resolve(args.height)?;
    let tolerance = Tolerance::new(args.tolerance_position, args.tolerance_angle)?;
    if args.out.is_dir() {
        return Err(format!("--out {} is a folder, not a file", args.out.display()).into());
    }
    // Check where the files go before the work, so a bad destination costs nothing: a FIFO,
    // a device or a .gltf whose buffer would be itself is refused before anything is
    // synthesized.
    let bin = (format == Format::Gltf).then(|| args.out.with_extension("bin"));
    atomic_write::check_regular_destination(&args.out)?;
    if let Some(bin) = &bin {
        if bin == &args.out {
            return Err(format!(
                "--out {}: a .gltf's buffer is written to the same name with .bin, which \
                 would be this file; give --out a name ending in .gltf",
                args.out.display()
            )
            .into());
        }
        atomic_write::check_regular_destination(bin)?;
    }
    let synth = Synthesizer::new(Database::builtin().segment_set());
    let bar = progress_bar(if args.storm.is_some() {
        "recording"
    } else {
        "synthesizing"
    });
    let tick = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let bake = match args.storm {
        Some(seconds) => {
            let mut spec = StormSpec::new(preset, args.petals, seconds, args.fps);
            spec.height = height as f32;
            spec.seed = args.seed;
            Bake::storm(&synth, &spec, tick)?
        }
        None => {
            let mut spec = FallsSpec::new(preset, args.count);
            spec.height = height;
            spec.seed = args.seed;
            spec.fps = args.fps;
            spec.spacing = args.spacing;
            Bake::falls(&synth, &spec, tick)?
        }
    };
    bar.finish_and_clear();
    let out = &args.out;
    match format {
        Format::Glb | Format::Gltf => {
            let asset = GltfAsset::new(&bake, tolerance)?;
            if format == Format::Glb {
                write_atomically(out, |w| asset.write_glb(w))?;
            } else {
                let bin = out.with_extension("bin");
                let bin_name = bin
                    .file_name()
                    .and_then(|n| n.to_str())
                    .ok_or("the --out file name must be valid UTF-8")?
                    .to_string();
                // Both checked, both written to temporaries, renamed together (.bin first,
                // then the .gltf that names it) under a lock on the folder.
                atomic_write::write_pair_atomically(
                    &bin,
                    |w| w.write_all(asset.bin()),
                    out,
                    |w| {
                        asset
                            .write_gltf(w, &bin_name)
                            .map_err(std::io::Error::other)
                    },
                )?;
            }
            let s = asset.stats();
            output::with_stdout(|o| {
                writeln!(
                    o,
                    "wrote {}: {} objects, {:.2} s, {} of {} keys kept ({} inserted)",
                    out.display(),
                    s.nodes,
                    bake.duration(),
                    s.keys,
                    s.samples,
                    s.inserted
                )
            })?;
        }
        Format::Csv | Format::Json => {
            if format == Format::Csv {
                write_atomically(out, |w| bake.write_csv(w))?;
            } else {
                write_atomically(out, |w| bake.write_json(w))?;
            }
            output::with_stdout(|o| {
                writeln!(
                    o,
                    "wrote {}: {} objects",
                    out.display(),
                    bake.object_count()
                )
            })?;
        }
    }
    Ok(())
}
