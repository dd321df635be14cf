//! Cost of the wind field at the thesis's sizes (Tables 5.2 and 5.3):
//!
//! - `wind_2d/{generate,bare_fft}/N`: a full N² plane (`WindField::generate`: random-phase
//!   spectrum, inverse FFTs of u, v, w, interleaving, statistics) beside the bare inverse
//!   real FFTs of the same three components (`InverseRealFft::process`, the lower bound),
//!   for N = 100, 500, 1000, 2000;
//! - `wind_2d/random_spectra/N`: the random-phase half spectra alone (the part of
//!   `generate` before the FFTs);
//! - `wind_3d/{generate,random_spectra,bare_fft}/N`: the same for N³ volumes, N = 50, 70, 100, 150;
//! - `wind_sample`: per-point cost (`Throughput::Elements`) of `sample_precise` (one point at a time, f64) on a plane and a
//!   volume, and of `WindCoupling::advance_batch` (sample + Fig. 5.4 step + eq. 5.11 tilt).
//! - `wind_directable`: per-point cost of the runtime's `WindSource::sample` (the f32 fast path)
//!   at 100k points in batches of 256, on a 256² plane alone and composed: gust envelope over
//!   the plane alone (`gusty`), and that plus a radial blast, a dust devil and a moving wake
//!   (`composed`, a `LocalWind`).
//!
//! `FREEFALL_BENCH_QUICK=1` keeps only the smallest grid of each group and shortens every
//! measurement (a smoke run).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use freefall::core::glam::{Quat, Vec3};
use freefall::core::wind::{
    DustDevil, FieldLayout, GridShape, GustConfig, GustEnvelope, InverseRealFft, LocalWind,
    MovingWake, RadialBlast, SpectralSynthesis, Terrain, WindCoupling, WindField, WindFieldConfig,
    WindSample, WindSource, KOLMOGOROV_BETA,
};
use rayon::prelude::*;
use std::sync::Arc;

fn quick() -> bool {
    std::env::var("FREEFALL_BENCH_QUICK").is_ok_and(|v| v != "0")
}

fn config(layout: FieldLayout, size: usize) -> WindFieldConfig {
    WindFieldConfig {
        layout,
        size,
        spacing: 1.0,
        mean_speed: 4.0,
        reference_height: 2.0,
        roughness: Terrain::Grass.roughness(),
        seed: 1,
        ..WindFieldConfig::default()
    }
}

fn grid_group(c: &mut Criterion, name: &str, layout: FieldLayout, sizes: &[usize]) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    if quick() {
        group
            .warm_up_time(Duration::from_millis(200))
            .measurement_time(Duration::from_millis(500));
    } else {
        group
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(4));
    }
    let sizes = if quick() { &sizes[..1] } else { sizes };
    for &n in sizes {
        let cfg = config(layout, n);
        group.bench_with_input(BenchmarkId::new("generate", n), &cfg, |b, cfg| {
            b.iter(|| black_box(WindField::generate(cfg).expect("valid config")))
        });

        let shape = GridShape::cube(layout.dims(), n).expect("valid shape");
        let synth = SpectralSynthesis::new(shape, 1.0, KOLMOGOROV_BETA).expect("valid synth");
        group.bench_function(BenchmarkId::new("random_spectra", n), |b| {
            b.iter(|| black_box(synth.random_spectra([1.0, 0.77, 0.3], 1)))
        });
        let pristine = synth.random_spectra([1.0, 0.77, 0.3], 1);
        let mut work = pristine.clone();
        let mut out = [
            vec![0.0f32; shape.points()],
            vec![0.0f32; shape.points()],
            vec![0.0f32; shape.points()],
        ];
        let fft = InverseRealFft::new(shape);
        // Three components in parallel, as `generate` does; the copy restores the input the
        // transform destroys (a memcpy, small against the FFT).
        group.bench_function(BenchmarkId::new("bare_fft", n), |b| {
            b.iter(|| {
                work.par_iter_mut()
                    .zip(out.par_iter_mut())
                    .zip(pristine.par_iter())
                    .for_each(|((w, o), p)| {
                        w.copy_from_slice(p);
                        fft.process(w, o).expect("sizes match");
                    });
                black_box(&out);
            })
        });
    }
    group.finish();
}

fn bench_2d(c: &mut Criterion) {
    grid_group(c, "wind_2d", FieldLayout::Plane, &[100, 500, 1000, 2000]);
}

fn bench_3d(c: &mut Criterion) {
    grid_group(c, "wind_3d", FieldLayout::Volume, &[50, 70, 100, 150]);
}

/// `n` points spread evenly (golden-ratio sequences) over x, z in [−half_width, half_width)
/// and y in [bottom, bottom + height).
fn scattered_points(n: usize, half_width: f32, bottom: f32, height: f32) -> Vec<Vec3> {
    (0..n)
        .map(|i| {
            let f = i as f32;
            Vec3::new(
                (f * 0.618).fract() * 2.0 * half_width - half_width,
                bottom + (f * 0.377).fract() * height,
                (f * 0.127).fract() * 2.0 * half_width - half_width,
            )
        })
        .collect()
}

fn bench_sampling(c: &mut Criterion) {
    let points = 10_000;
    let positions = scattered_points(points, 100.0, 0.2, 20.0);
    let plane = WindField::generate(&config(FieldLayout::Plane, 256)).expect("valid");
    let volume = WindField::generate(&config(FieldLayout::Volume, 64)).expect("valid");
    let coupling = WindCoupling::new(0.4).expect("valid angle");
    let mut group = c.benchmark_group("wind_sample");
    group.throughput(Throughput::Elements(points as u64));
    if quick() {
        group
            .warm_up_time(Duration::from_millis(200))
            .measurement_time(Duration::from_millis(500));
    } else {
        group.measurement_time(Duration::from_secs(3));
    }
    let mut velocities = vec![Vec3::ZERO; points];
    for (name, field) in [("plane_256", &plane), ("volume_64", &volume)] {
        group.bench_function(BenchmarkId::new("sample_precise", name), |b| {
            let mut t = 0.0;
            b.iter(|| {
                t += 1.0 / 60.0;
                for (p, v) in black_box(&positions).iter().zip(&mut velocities) {
                    *v = field.sample_precise(*p, t).expect("finite").velocity;
                }
                black_box(&velocities);
            })
        });
    }
    let still = vec![Vec3::new(0.0, -0.01, 0.0); points];
    let mut tilts = vec![Quat::IDENTITY; points];
    group.bench_function(BenchmarkId::new("advance_batch", "plane_256"), |b| {
        let mut pos = positions.clone();
        let mut t = 0.0;
        b.iter(|| {
            t += 1.0 / 60.0;
            pos.copy_from_slice(&positions);
            coupling
                .advance_batch(&plane, t, 1.0 / 60.0, &mut pos, &still, &mut tilts)
                .expect("finite");
            black_box(&pos);
        })
    });
    group.finish();
}

fn bench_directable(c: &mut Criterion) {
    let points = 100_000;
    let positions = scattered_points(points, 30.0, 0.1, 10.0);
    let plane = Arc::new(WindField::generate(&config(FieldLayout::Plane, 256)).expect("valid"));
    let blast = Arc::new(RadialBlast::new(Vec3::new(0.0, 0.5, 0.0), 60.0, 1.0, 1.5).expect("ok"));
    blast.trigger(0.0).expect("0 s is a time");
    let devil = DustDevil::new(Vec3::new(8.0, 0.0, -5.0), 40.0, 1.5, 3.0, 15.0).expect("ok");
    let wake = MovingWake::new(
        Vec3::new(-5.0, 0.5, 3.0),
        Vec3::new(4.0, 0.0, 1.0),
        0.4,
        0.8,
        12.0,
        0.6,
    )
    .expect("ok");
    let envelope = GustEnvelope::new(GustConfig::default()).expect("valid");
    let gusty = envelope.clone().over(plane.clone());
    let composed = LocalWind::new(envelope.over(plane.clone()))
        .with(blast)
        .with(devil)
        .with(wake);
    let mut group = c.benchmark_group("wind_directable");
    group.throughput(Throughput::Elements(points as u64));
    if quick() {
        group
            .warm_up_time(Duration::from_millis(200))
            .measurement_time(Duration::from_millis(500));
    } else {
        group.measurement_time(Duration::from_secs(3));
    }
    let mut out = vec![WindSample::default(); points];
    let sources: [(&str, &dyn WindSource); 3] = [
        ("plain_256", &plane),
        ("gusty_256", &gusty),
        ("composed_256", &composed),
    ];
    for (name, source) in sources {
        group.bench_function(BenchmarkId::new("sample", name), |b| {
            let mut t = 0.0;
            b.iter(|| {
                t += 1.0 / 60.0;
                // The runtime's batch size: one call per 256 petals.
                for (p, o) in positions.chunks(256).zip(out.chunks_mut(256)) {
                    source.sample(black_box(p), t, o);
                }
                black_box(&out);
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    bench_2d,
    bench_3d,
    bench_sampling,
    bench_directable
);
criterion_main!(benches);
