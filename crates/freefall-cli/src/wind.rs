//! `freefall wind`: synthesize a 1/f^β wind field and print it, optionally as a picture.
//!
//! ```text
//! freefall wind --dims 2 --size 100 --spacing 1 --mean-speed 4 --height 2 --terrain grass --png wind.png
//! freefall wind --dims 1 --size 1024 --spacing 0.1 --mean-speed 4 --height 2 --roughness 0.3
//! ```
//!
//! Axes: u along the mean wind (+x), v across it (−z), w up (+y). `--spacing` is the time step
//! in seconds for `--dims 1` and the node spacing in metres otherwise. Rows: `t,u,v,w` (1D),
//! `i,j,u,v,w` (2D, at `--height`), `i,j,k,u,v,w` (3D, node k at height k·spacing; zero wind at
//! or below z0). u includes the mean wind of the log law.

use crate::output::{write_csv, write_json, FormatFlags};
use crate::CliResult;
use freefall_core::glam::Vec3;
use freefall_core::wind::{
    FieldLayout, SeriesConfig, Terrain, WindError, WindField, WindFieldConfig, WindSeries,
    KOLMOGOROV_BETA,
};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `freefall wind`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// 1 (time series at a point), 2 (plane at --height) or 3 (volume).
    #[arg(long)]
    pub dims: usize,
    /// Points per axis (≥ 2; any size).
    #[arg(long)]
    pub size: usize,
    /// Time step in seconds (1D) or node spacing in metres (2D, 3D).
    #[arg(long, allow_hyphen_values = true)]
    pub spacing: f64,
    /// Mean wind speed U at --height, m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub mean_speed: f64,
    /// Reference height h above ground, metres (must be above z0).
    #[arg(long, allow_hyphen_values = true)]
    pub height: f64,
    /// Roughness length z0 in metres (or give --terrain).
    #[arg(long, allow_hyphen_values = true)]
    pub roughness: Option<f64>,
    /// Terrain preset for z0: snow, grass, few-trees, many-trees, forest, city (thesis Table
    /// 5.1) or dw-open-sea, dw-mud-flats, dw-open-grass, dw-low-crops, dw-high-crops,
    /// dw-parkland, dw-suburb, dw-city (Davenport–Wieringa).
    #[arg(long)]
    pub terrain: Option<String>,
    /// Spectral exponent β of S(f) ∝ f^-β (1..3; 5/3 is Kolmogorov).
    #[arg(long, default_value_t = KOLMOGOROV_BETA, allow_hyphen_values = true)]
    pub beta: f64,
    /// Project the field to be divergence-free (2D: horizontal divergence; 3D: full).
    #[arg(long)]
    pub divergence_free: bool,
    /// Random seed (same seed, same field).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output format.
    #[command(flatten)]
    pub format: FormatFlags,
    /// Also write a horizontal slice at --height as a PNG coloured like thesis Fig. 5.2.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// The JSON document (its rows streamed, never collected).
#[derive(Serialize)]
#[serde(bound(serialize = "R: Iterator<Item = Vec<f64>>"))]
struct Document<'a, R: Iterator<Item = Vec<f64>>> {
    dims: usize,
    size: usize,
    spacing: f64,
    mean_speed: f64,
    height: f64,
    roughness: f64,
    friction_velocity: f64,
    beta: f64,
    seed: u64,
    divergence_free: bool,
    fluctuation_std: [f64; 3],
    columns: &'a [&'a str],
    rows: crate::output::StreamedSeq<R>,
}

/// Runs `freefall wind`.
pub fn run(args: Args) -> CliResult {
    let roughness = match (args.roughness, &args.terrain) {
        (Some(z0), None) => z0,
        (None, Some(name)) => name.parse::<Terrain>()?.roughness(),
        (Some(_), Some(_)) => return Err("give either --roughness or --terrain, not both".into()),
        (None, None) => return Err("give --roughness Z0 or --terrain NAME".into()),
    };
    match args.dims {
        1 => run_series(&args, roughness),
        2 | 3 => run_field(&args, roughness),
        d => Err(WindError::BadDimensions(d).into()),
    }
}

fn run_series(args: &Args, roughness: f64) -> CliResult {
    if args.png.is_some() {
        return Err("--png needs --dims 2 or 3".into());
    }
    if args.divergence_free {
        return Err("--divergence-free needs --dims 2 or 3".into());
    }
    let series = WindSeries::generate(&SeriesConfig {
        samples: args.size,
        dt: args.spacing,
        mean_speed: args.mean_speed,
        height: args.height,
        roughness,
        beta: args.beta,
        seed: args.seed,
    })?;
    let columns = ["t", "u", "v", "w"];
    let rows = (0..series.len()).map(|i| {
        let [u, v, w] = series.velocity(i);
        vec![series.time(i), u, v, w]
    });
    let u_star =
        freefall_core::wind::LogProfile::from_mean_speed(args.mean_speed, args.height, roughness)?
            .friction_velocity();
    emit(
        args,
        roughness,
        u_star,
        series.fluctuation_std(),
        &columns,
        rows,
    )
}

fn run_field(args: &Args, roughness: f64) -> CliResult {
    // Where the image goes is checked before the field is synthesized, so that
    // `--png /dev/full` is refused before the work, not after it.
    if let Some(path) = &args.png {
        freefall_db::atomic_write::check_regular_destination(path)?;
    }
    let layout = if args.dims == 2 {
        FieldLayout::Plane
    } else {
        FieldLayout::Volume
    };
    let field = WindField::generate(&WindFieldConfig {
        layout,
        size: args.size,
        spacing: args.spacing,
        mean_speed: args.mean_speed,
        reference_height: args.height,
        roughness,
        beta: args.beta,
        downwind_xz: [1.0, 0.0],
        divergence_free: args.divergence_free,
        seed: args.seed,
    })?;
    if let Some(path) = &args.png {
        write_png(&field, args.height, path)?;
    }
    let n = args.size;
    let u_star = field.profile().friction_velocity();
    let std = field.fluctuation_std();
    if args.dims == 2 {
        let columns = ["i", "j", "u", "v", "w"];
        let rows = (0..n).flat_map(|i| {
            let field = &field;
            (0..n).map(move |j| {
                let [u, v, w] = field.node_velocity(i, j, 0);
                vec![i as f64, j as f64, u, v, w]
            })
        });
        emit(args, roughness, u_star, std, &columns, rows)
    } else {
        let columns = ["i", "j", "k", "u", "v", "w"];
        let rows = (0..n).flat_map(|i| {
            let field = &field;
            (0..n).flat_map(move |j| {
                (0..n).map(move |k| {
                    let [u, v, w] = field.node_velocity(i, j, k);
                    vec![i as f64, j as f64, k as f64, u, v, w]
                })
            })
        });
        emit(args, roughness, u_star, std, &columns, rows)
    }
}

fn emit(
    args: &Args,
    roughness: f64,
    friction_velocity: f64,
    fluctuation_std: [f64; 3],
    columns: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> CliResult {
    // A non-finite standard deviation means some fluctuation overflowed (an extreme
    // --spacing, say): refuse rather than print NaN rows.
    if !fluctuation_std.iter().all(|s| s.is_finite()) {
        return Err(format!(
            "the synthesized wind is not finite (fluctuation standard deviations {:?}); \
             --spacing {:?} is outside what the spectrum can represent",
            fluctuation_std, args.spacing
        )
        .into());
    }
    if args.format.is_json() {
        write_json(&Document {
            dims: args.dims,
            size: args.size,
            spacing: args.spacing,
            mean_speed: args.mean_speed,
            height: args.height,
            roughness,
            friction_velocity,
            beta: args.beta,
            seed: args.seed,
            divergence_free: args.divergence_free,
            fluctuation_std,
            columns,
            rows: crate::output::StreamedSeq::new(rows),
        })
    } else {
        write_csv(columns, rows)?;
        Ok(())
    }
}

/// Thesis Fig. 5.2 colours: red V > 2U, pink U < V ≤ 2U, blue U/2 < V ≤ U, black V ≤ U/2.
fn fig_5_2_colour(speed: f32, mean: f32) -> [u8; 3] {
    if speed > 2.0 * mean {
        [220, 30, 30]
    } else if speed > mean {
        [255, 150, 190]
    } else if speed > 0.5 * mean {
        [40, 80, 230]
    } else {
        [0, 0, 0]
    }
}

/// A horizontal slice at `height`, x (downwind) to the right, one block of pixels per node.
fn write_png(field: &WindField, height: f64, path: &std::path::Path) -> CliResult {
    let n = field.shape().sizes()[0];
    let scale = (256 / n).max(1);
    let side = u32::try_from(n * scale).map_err(|_| "grid too large for a PNG")?;
    let mean = field.profile().mean_speed(height) as f32;
    let [e_u, e_v, _] = field.basis();
    let dx = field.spacing() as f32;
    let mut img = image::RgbImage::new(side, side);
    for j in 0..n {
        for i in 0..n {
            let p = e_u * (i as f32 * dx) + e_v * (j as f32 * dx) + Vec3::Y * height as f32;
            let v = field.sample_precise(p, 0.0)?.velocity.length();
            let c = image::Rgb(fig_5_2_colour(v, mean));
            for y in 0..scale {
                for x in 0..scale {
                    img.put_pixel((i * scale + x) as u32, (j * scale + y) as u32, c);
                }
            }
        }
    }
    freefall_db::atomic_write::write_atomically(path, |out| {
        let mut seekable = std::io::Cursor::new(Vec::new());
        img.write_to(&mut seekable, image::ImageFormat::Png)
            .map_err(freefall_db::atomic_write::Contents::io)?;
        out.write_all(seekable.get_ref())
    })?;
    Ok(())
}
