//! Command-line interface of `freefall-viewer`.

use crate::camera::OrbitCamera;
use crate::error::ViewerError;
use crate::headless::HeadlessOptions;
use crate::settings::{
    ColliderKind, FluidKind, GroundKind, ObjectSettings, ShapeKind, UpdatePath, ViewerSettings,
    MAX_PETALS, MAX_TRAILS,
};
use crate::viewer::ViewerOptions;
use crate::windowed::{PresentChoice, WindowOptions};
use clap::Parser;
use freefall_core::synthesis;
use freefall_db::Database;
use std::path::PathBuf;
use std::sync::Arc;

/// Petal-storm demo of freefall: instanced petals, an egui control panel, headless
/// screenshots.
///
/// Windowed by default; `--headless` renders offscreen without any display.
#[derive(Debug, Parser)]
#[command(name = "freefall-viewer", version)]
pub struct Cli {
    /// Render offscreen (no window, no display needed).
    #[arg(long)]
    pub headless: bool,
    /// Headless: frames to render before the screenshot (1/60 s of simulated time each).
    #[arg(long, default_value_t = 60, requires = "headless", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: u32,
    /// Image or window size in pixels, WxH.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Headless: write the last frame (panel included) to this PNG.
    #[arg(long, requires = "headless")]
    pub screenshot: Option<PathBuf>,
    /// Headless: time this many further frames and print milliseconds per frame.
    #[arg(long, requires = "headless", value_parser = clap::value_parser!(u32).range(1..))]
    pub bench_frames: Option<u32>,
    /// Window: exit with status 0 after presenting this many frames (smoke tests).
    #[arg(long, conflicts_with = "headless", value_parser = clap::value_parser!(u32).range(1..))]
    pub exit_after_frames: Option<u32>,
    /// Window: present mode (fifo = vsync, the default).
    #[arg(long, default_value = "fifo", value_parser = ["fifo", "mailbox", "immediate"])]
    pub present_mode: String,
    /// Object preset (the core's synthesis presets).
    #[arg(long, default_value = "petal", value_parser = synthesis::Preset::NAMES)]
    pub preset: String,
    /// Override the preset's shape.
    #[arg(long, value_parser = ["disk", "rectangle", "ellipse"])]
    pub shape: Option<String>,
    /// Override the length (disk: diameter), metres.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub length: Option<f64>,
    /// Override the width, metres.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub width: Option<f64>,
    /// Override the thickness, metres.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub thickness: Option<f64>,
    /// Override the density, kg/m³.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub density: Option<f64>,
    /// Override the fluid.
    #[arg(long, value_parser = ["air", "water"])]
    pub fluid: Option<String>,
    /// Petal budget (1 to 1000000).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_PETALS)))]
    pub petals: u32,
    /// New petals per second. A steady storm needs about petals / lifetime (a lifetime is a
    /// fall plus 3 s of rest and fade: ≈ 11 s for the petal from 6 m); more fills the budget
    /// and the storm comes in waves.
    #[arg(long, default_value_t = 800.0, value_parser = non_negative, allow_hyphen_values = true)]
    pub spawn_rate: f64,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated seconds per real second (window mode).
    #[arg(long, default_value_t = 1.0, value_parser = non_negative, allow_hyphen_values = true)]
    pub time_scale: f64,
    /// Number of petals whose trajectories are drawn (0 to 16).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_TRAILS)))]
    pub trails: u32,
    /// Drawn size over true size of the petals (1 to 100).
    #[arg(long, default_value_t = 3.0, value_parser = exaggeration, allow_hyphen_values = true)]
    pub size_exaggeration: f64,
    /// Height of the emitter above the ground, metres.
    #[arg(long, default_value_t = 6.0, value_parser = positive, allow_hyphen_values = true)]
    pub emitter_height: f64,
    /// Radius of the emitter's disk, metres.
    #[arg(long, default_value_t = 4.0, value_parser = non_negative, allow_hyphen_values = true)]
    pub emitter_radius: f64,
    /// Start with an empty sky instead of one already full of petals.
    #[arg(long)]
    pub no_prewarm: bool,
    /// Where the petals are advanced: `cpu` (the runtime's step, instances uploaded every
    /// frame) or `gpu` (a compute pass writing the instance buffer; no trails, no live
    /// count). Default: `cpu` on a software adapter such as lavapipe, `gpu` on a real GPU.
    #[arg(long, value_parser = ["cpu", "gpu"])]
    pub update: Option<String>,
    /// Start paused.
    #[arg(long)]
    pub paused: bool,
    /// Mean wind speed at 10 m, m/s.
    #[arg(long, default_value_t = 1.5, value_parser = non_negative, allow_hyphen_values = true)]
    pub wind_speed: f64,
    /// Wind direction, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_hyphen_values = true)]
    pub wind_direction: f64,
    /// Terrain roughness length z0, metres.
    #[arg(long, default_value_t = 0.03, value_parser = positive, allow_hyphen_values = true)]
    pub roughness: f64,
    /// Gustiness (turbulence intensity, 0 to 1).
    #[arg(long, default_value_t = 0.25, value_parser = unit_interval, allow_hyphen_values = true)]
    pub gustiness: f64,
    /// Orientation-noise angle W of thesis eq. 5.11 (largest tilt by gusts), degrees (0 to 90).
    #[arg(long, default_value_t = 10.0, value_parser = right_angle, allow_hyphen_values = true)]
    pub orientation_noise: f64,
    /// Draw the wind slice.
    #[arg(long)]
    pub wind_slice: bool,
    /// Start with the panel hidden.
    #[arg(long)]
    pub hide_panel: bool,
    /// Show placeholders instead of timings and the adapter name (reproducible images).
    #[arg(long)]
    pub freeze_stats: bool,
    /// Draw the side panel through egui on every frame instead of copying its cached image
    /// while it does not change (the same image, slower; for measuring the cache).
    #[arg(long)]
    pub uncached_panel: bool,
    /// Camera distance from its target, metres (0.5 to 150, the range of the mouse-wheel zoom).
    #[arg(long, default_value_t = 7.0, value_parser = camera_distance, allow_hyphen_values = true)]
    pub camera_distance: f64,
    /// Camera angle around the vertical, degrees (any finite angle; taken modulo 360).
    #[arg(long, default_value_t = 25.8, value_parser = finite, allow_hyphen_values = true)]
    pub camera_yaw: f64,
    /// Camera elevation, degrees (-5 to 85).
    #[arg(long, default_value_t = 6.9, value_parser = pitch_degrees, allow_hyphen_values = true)]
    pub camera_pitch: f64,
    /// The ground: `flat` (y = 0) or `hills` (a rolling floor under the storm and hills of
    /// up to 2.5 m around it). Hills need the CPU update.
    #[arg(long, default_value = "flat", value_parser = ["flat", "hills"])]
    pub ground: String,
    /// A solid object petals rest on or slide off: `none`, `table` (a 2 m × 1.2 m top
    /// 0.75 m above the ground, on four legs) or `sphere` (0.6 m radius). Needs the CPU
    /// update.
    #[arg(long, default_value = "none", value_parser = ["none", "table", "sphere"])]
    pub collider: String,
    /// Wrap the wind in the gust/calm envelope (spells of `--calm-seconds` and
    /// `--gust-seconds` on average). Needs the CPU update.
    #[arg(long)]
    pub gusts: bool,
    /// Mean length of a calm spell with `--gusts`, seconds.
    #[arg(long, default_value_t = 12.0, value_parser = positive, allow_hyphen_values = true)]
    pub calm_seconds: f64,
    /// Mean length of a gust with `--gusts`, seconds.
    #[arg(long, default_value_t = 4.0, value_parser = positive, allow_hyphen_values = true)]
    pub gust_seconds: f64,
    /// Factor on the mean wind during a gust with `--gusts` (0 to 10; the fluctuations scale
    /// with it).
    #[arg(long, default_value_t = 1.4, value_parser = gust_factor, allow_hyphen_values = true)]
    pub gust_strength: f64,
    /// Wind speed above which resting petals are picked up again, m/s (default: never).
    /// Needs the CPU update.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub pickup_speed: Option<f64>,
    /// Headless: fire a radial blast at the scene centre this many simulated seconds after
    /// the first frame (resting petals rise only with `--pickup-speed`). Needs the CPU
    /// update.
    #[arg(long, requires = "headless", value_parser = non_negative, allow_hyphen_values = true)]
    pub blast_at: Option<f64>,
    /// Motion-segment database file (default: the built-in database).
    #[arg(long)]
    pub db: Option<PathBuf>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH like 1280x720, got {s:?}"))?;
    let side = |v: &str| -> Result<u32, String> {
        // A negative or huge side is a number, just out of range: say so (rather than call
        // `-64x64` "not a whole number").
        let n: u32 = match v.trim().parse::<i64>() {
            Ok(n) if !(1..=16384).contains(&n) => {
                return Err(format!("{n} is outside 1..=16384"));
            }
            Ok(n) => n as u32,
            Err(_) => return Err(format!("{v:?} is not a whole number")),
        };
        if (1..=16384).contains(&n) {
            Ok(n)
        } else {
            Err(format!("{n} is outside 1..=16384"))
        }
    };
    Ok((side(w)?, side(h)?))
}

/// Largest magnitude a value may have: every value ends up as an f32, and physical inputs
/// beyond this are typing errors.
const MAX_MAGNITUDE: f64 = 1e30;

/// A finite number of an f32-representable magnitude (|v| in [1e-30, 1e30], or 0).
fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if !v.is_finite() {
        Err(format!("{s} is not finite"))
    } else if v != 0.0 && !(1.0 / MAX_MAGNITUDE..=MAX_MAGNITUDE).contains(&v.abs()) {
        Err(format!(
            "{v:?} is outside the supported magnitude (0 or 1e-30 to 1e30)"
        ))
    } else {
        Ok(v)
    }
}

fn camera_distance(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.5..=150.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in 0.5..=150 metres"))
    }
}

fn exaggeration(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (1.0..=100.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in 1..=100"))
    }
}

fn finite(s: &str) -> Result<f64, String> {
    number(s)
}

fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v:?} must be greater than 0"))
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v:?} must not be negative"))
    }
}

fn pitch_degrees(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (-5.0..=85.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in -5..=85 degrees"))
    }
}

fn right_angle(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=90.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in 0..=90 degrees"))
    }
}

fn gust_factor(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=10.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in 0..=10"))
    }
}

fn unit_interval(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v:?} must lie in 0..=1"))
    }
}

impl Cli {
    /// The panel settings these flags describe.
    ///
    /// # Errors
    /// [`ViewerError::InvalidObject`] with the core's message for an object that is not a
    /// thin plate denser than its fluid.
    pub fn settings(&self) -> Result<ViewerSettings, ViewerError> {
        let object =
            ObjectSettings::named(&self.preset).map_err(|e| ViewerError::InvalidArgument {
                flag: "--preset",
                reason: e.to_string(),
            })?;
        let mut s = ViewerSettings {
            object,
            ..Default::default()
        };
        let o = &mut s.object;
        let overridden = self.shape.is_some()
            || self.length.is_some()
            || self.width.is_some()
            || self.thickness.is_some()
            || self.density.is_some()
            || self.fluid.is_some();
        if let Some(shape) = &self.shape {
            o.shape = ShapeKind::ALL
                .into_iter()
                .find(|k| k.name() == shape)
                .unwrap_or(o.shape);
        }
        o.length = self.length.unwrap_or(o.length);
        // As the CLI: a disk has one size, so a --width other than its diameter is an error,
        // not silently ignored.
        if o.shape == ShapeKind::Disk {
            if let Some(w) = self.width.filter(|&w| w != o.length) {
                return Err(ViewerError::InvalidObject(format!(
                    "a disk has one size: --width {w:?} differs from --length {:?} (the \
                     diameter); omit --width",
                    o.length
                )));
            }
        }
        o.width = self.width.unwrap_or(if o.shape == ShapeKind::Disk {
            o.length
        } else {
            o.width
        });
        o.thickness = self.thickness.unwrap_or(o.thickness);
        o.density = self.density.unwrap_or(o.density);
        if let Some(f) = &self.fluid {
            o.fluid = if f == "water" {
                FluidKind::Water
            } else {
                FluidKind::Air
            };
        }
        if overridden {
            o.preset = None;
        }
        o.body()
            .and_then(|body| body.dimensionless(&o.core_fluid()))
            .map_err(|e| ViewerError::InvalidObject(e.to_string()))?;
        s.scene.emitter_height = self.emitter_height;
        s.scene.emitter_radius = self.emitter_radius;
        s.wind.mean_speed = self.wind_speed;
        s.wind.direction_deg = self.wind_direction;
        s.wind.roughness = self.roughness;
        s.wind.gustiness = self.gustiness;
        s.wind.orientation_noise_deg = self.orientation_noise;
        s.wind.show_slice = self.wind_slice;
        s.scene.petals = self.petals;
        s.scene.spawn_rate = self.spawn_rate;
        s.scene.seed = self.seed;
        s.scene.time_scale = self.time_scale;
        s.scene.trails = self.trails;
        s.scene.size_exaggeration = self.size_exaggeration as f32;
        s.scene.prewarm = !self.no_prewarm;
        s.scene.update = self.update.as_deref().map(|u| match u {
            "gpu" => UpdatePath::Gpu,
            _ => UpdatePath::Cpu,
        });
        s.scene.paused = self.paused;
        s.show_panel = !self.hide_panel;
        let w = &mut s.world;
        w.ground = GroundKind::ALL
            .into_iter()
            .find(|k| k.name() == self.ground)
            .unwrap_or(GroundKind::Flat);
        w.collider = ColliderKind::ALL
            .into_iter()
            .find(|k| k.name() == self.collider)
            .unwrap_or(ColliderKind::None);
        w.gusts = self.gusts;
        w.calm_seconds = self.calm_seconds;
        w.gust_seconds = self.gust_seconds;
        w.gust_strength = self.gust_strength;
        w.pickup_speed = self.pickup_speed;
        w.blast_at = self.blast_at;
        // Refused here, before anything is built: spells so short that one frame would
        // evaluate millions of them (`--calm-seconds 1e-30` would render no frame).
        if let Err(e) = freefall_core::wind::GustEnvelope::new(w.gust_config(0)) {
            let flag = match &e {
                freefall_core::wind::WindError::SpellTooShort {
                    name: "mean_gust", ..
                } => "--gust-seconds",
                _ => "--calm-seconds",
            };
            return Err(ViewerError::InvalidArgument {
                flag,
                reason: e.to_string(),
            });
        }
        Ok(s)
    }

    /// Viewer options; opens `--db` (memory-mapped and validated by
    /// [`Database::open`]).
    ///
    /// # Errors
    /// [`ViewerError::Database`] when the file cannot be read or is not a valid database.
    pub fn viewer_options(&self, reproducible: bool) -> Result<ViewerOptions, ViewerError> {
        let (database, database_label) = match &self.db {
            None => (None, String::new()),
            Some(path) => {
                let db = Database::open(path).map_err(|e| ViewerError::Database {
                    path: path.clone(),
                    reason: e.to_string(),
                })?;
                let label = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                );
                (Some(Arc::new(db)), label)
            }
        };
        Ok(ViewerOptions {
            freeze_stats: self.freeze_stats,
            no_animations: reproducible,
            uncached_panel: self.uncached_panel,
            database,
            database_label,
        })
    }

    /// The initial camera.
    pub fn camera(&self) -> OrbitCamera {
        OrbitCamera {
            distance: self.camera_distance as f32,
            yaw: (self.camera_yaw.rem_euclid(360.0) as f32).to_radians(),
            pitch: (self.camera_pitch as f32).to_radians(),
            ..Default::default()
        }
    }

    /// Options of a headless run.
    ///
    /// # Errors
    /// As [`Cli::viewer_options`].
    pub fn headless_options(&self) -> Result<HeadlessOptions, ViewerError> {
        Ok(HeadlessOptions {
            frames: self.frames,
            size: self.size,
            screenshot: self.screenshot.clone(),
            bench_frames: self.bench_frames,
            viewer: self.viewer_options(true)?,
            camera: self.camera(),
        })
    }

    /// Options of a windowed run.
    ///
    /// # Errors
    /// As [`Cli::viewer_options`].
    pub fn window_options(&self) -> Result<WindowOptions, ViewerError> {
        let present = match self.present_mode.as_str() {
            "mailbox" => PresentChoice::Mailbox,
            "immediate" => PresentChoice::Immediate,
            _ => PresentChoice::Fifo,
        };
        Ok(WindowOptions {
            size: self.size,
            exit_after_frames: self.exit_after_frames,
            present,
            viewer: self.viewer_options(false)?,
            camera: self.camera(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("freefall-viewer").chain(args.iter().copied()))
    }

    #[test]
    fn sizes_parse_and_reject_garbage() {
        assert_eq!(parse_size("640x360"), Ok((640, 360)));
        assert!(parse_size("640").is_err());
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("axb").is_err());
        // A negative side is out of range, not "not a whole number".
        assert_eq!(
            parse_size("-64x64"),
            Err("-64 is outside 1..=16384".to_string())
        );
        assert!(parse_size("99999999999x1").unwrap_err().contains("outside"));
    }

    /// A `--width` for a disk is refused, as the CLI refuses it (a disk has one size).
    #[test]
    fn a_disk_with_another_width_is_refused() {
        let err = parse(&["--shape", "disk", "--length", "0.01", "--width", "0.5"])
            .unwrap()
            .settings()
            .unwrap_err();
        assert!(err.to_string().contains("a disk has one size"), "{err}");
        let same = parse(&["--shape", "disk", "--length", "0.01", "--width", "0.01"]);
        assert!(same.unwrap().settings().is_ok());
    }

    #[test]
    fn bad_values_are_rejected_by_the_parser() {
        assert!(parse(&["--headless", "--frames", "0"]).is_err());
        assert!(parse(&["--petals", "1000001"]).is_err());
        assert!(parse(&["--preset", "feather"]).is_err());
        assert!(parse(&["--gustiness", "2"]).is_err());
        assert!(parse(&["--length", "nan"]).is_err());
        assert!(
            parse(&["--screenshot", "a.png"]).is_err(),
            "needs --headless"
        );
    }

    #[test]
    fn the_update_path_is_chosen_by_flag_or_left_to_the_adapter() {
        let path = |args: &[&str]| parse(args).unwrap().settings().unwrap().scene.update;
        assert_eq!(path(&[]), None);
        assert_eq!(path(&["--update", "gpu"]), Some(UpdatePath::Gpu));
        assert_eq!(path(&["--update", "cpu"]), Some(UpdatePath::Cpu));
        assert!(parse(&["--update", "tpu"]).is_err());
        assert_eq!(UpdatePath::default_for(true), UpdatePath::Cpu);
        assert_eq!(UpdatePath::default_for(false), UpdatePath::Gpu);
    }

    /// Negative values inside documented ranges parse (they used to read as unknown flags).
    #[test]
    fn negative_values_in_range_are_accepted() {
        let cli = parse(&["--camera-pitch", "-5", "--camera-yaw", "-90"]).unwrap();
        assert_eq!(cli.camera_pitch, -5.0);
        let cam = cli.camera();
        assert!((cam.yaw - 270f32.to_radians()).abs() < 1e-6, "{}", cam.yaw);
        assert!(parse(&["--wind-direction", "-45.5"]).is_ok());
        let e = parse(&["--camera-pitch", "-6"]).unwrap_err().to_string();
        assert!(e.contains("-5..=85"), "{e}");
        let e = parse(&["--length", "-1"]).unwrap_err().to_string();
        assert!(e.contains("greater than 0"), "{e}");
    }

    /// Values that pass an f64 check but are meaningless as the f32 the renderer uses are
    /// refused, and the message shows them readably.
    #[test]
    fn values_beyond_f32_or_the_camera_range_are_refused() {
        for args in [
            ["--camera-distance", "1e308"],
            ["--camera-distance", "1e-300"],
            ["--camera-distance", "0.1"],
            ["--camera-yaw", "1e308"],
            ["--size-exaggeration", "1e308"],
            ["--emitter-height", "1e-300"],
        ] {
            let e = parse(&args).unwrap_err().to_string();
            assert!(
                !e.chars()
                    .collect::<Vec<_>>()
                    .windows(20)
                    .any(|w| w.iter().all(char::is_ascii_digit)),
                "{args:?}: {e}"
            );
        }
        // A large yaw is reduced exactly, not cast to a meaningless f32 first.
        let cam = parse(&["--camera-yaw", "3600090"]).unwrap().camera();
        assert!((cam.yaw - 90f32.to_radians()).abs() < 1e-6);
    }

    #[test]
    fn a_body_that_would_rise_is_an_error() {
        let cli = parse(&["--preset", "petal", "--density", "1.0"]).unwrap();
        assert!(matches!(cli.settings(), Err(ViewerError::InvalidObject(_))));
        let cli = parse(&["--thickness", "0.5"]).unwrap();
        assert!(matches!(cli.settings(), Err(ViewerError::InvalidObject(_))));
    }

    #[test]
    fn world_flags_reach_the_settings_and_bad_ones_are_refused() {
        let s = parse(&[]).unwrap().settings().unwrap();
        assert_eq!(s.world, crate::settings::WorldSettings::default());
        assert!(!s.world.needs_cpu());
        let s = parse(&[
            "--headless",
            "--ground",
            "hills",
            "--collider",
            "table",
            "--gusts",
            "--calm-seconds",
            "5",
            "--gust-seconds",
            "2",
            "--gust-strength",
            "2.5",
            "--pickup-speed",
            "3",
            "--blast-at",
            "0.5",
        ])
        .unwrap()
        .settings()
        .unwrap();
        let w = &s.world;
        assert_eq!(
            (w.ground, w.collider, w.gusts),
            (GroundKind::Hills, ColliderKind::Table, true)
        );
        assert_eq!(
            (w.calm_seconds, w.gust_seconds, w.gust_strength),
            (5.0, 2.0, 2.5)
        );
        assert_eq!((w.pickup_speed, w.blast_at), (Some(3.0), Some(0.5)));
        assert!(w.needs_cpu());
        for args in [
            &["--ground", "mountains"][..],
            &["--collider", "chair"],
            &["--calm-seconds", "0"],
            &["--gust-seconds", "-1"],
            &["--gust-strength", "11"],
            &["--pickup-speed", "0"],
            &["--pickup-speed", "nan"],
            &["--headless", "--blast-at", "-1"],
            &["--blast-at", "1"],
        ] {
            assert!(parse(args).is_err(), "{args:?}");
        }
        // Spells so short a frame would evaluate millions of them: refused before anything
        // is built, naming the flag.
        for (args, flag) in [
            (
                &["--gusts", "--calm-seconds", "1e-30"][..],
                "--calm-seconds",
            ),
            (&["--gusts", "--gust-seconds", "1e-9"], "--gust-seconds"),
            (&["--calm-seconds", "0.004"], "--calm-seconds"),
        ] {
            match parse(args).unwrap().settings() {
                Err(ViewerError::InvalidArgument { flag: f, reason }) => {
                    assert_eq!(f, flag, "{reason}");
                }
                other => panic!("{args:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn flags_reach_the_settings() {
        let cli = parse(&[
            "--headless",
            "--petals",
            "123",
            "--seed",
            "9",
            "--preset",
            "coin",
        ])
        .unwrap();
        let s = cli.settings().unwrap();
        assert_eq!((s.scene.petals, s.scene.seed), (123, 9));
        assert_eq!(s.object.fluid, FluidKind::Water);
    }
}
