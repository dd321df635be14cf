//! Per-frame cost of the GPU update (`freefall_viewer::gpu_update`) against the CPU runtime
//! step it ports, on the adapter at hand (lavapipe on a machine without a GPU):
//!
//! - `gpu_update`: one frame (one sub-step of 1/60 s: the spawn choice and the per-slot
//!   advance) timed on the GPU with timestamp queries (`iter_custom` sums the GPU times), so
//!   submission and CPU overhead are not in it;
//! - `cpu_step`: `PetalField::step(1/60 s)` of the same field on the CPU (wall time).
//!
//! Same storm on both: the analytic demo library, one disk emitter at 3 m releasing N / 6
//! petals a second, a 128² spectral wind plane (as the viewer's), prewarmed through 6 s so
//! the field is full. N = 10k, 100k, 1M with `Throughput::Elements(N)`;
//! `FREEFALL_BENCH_MAX_N=100000` keeps only N ≤ 100 000. Needs a GPU adapter with
//! `TIMESTAMP_QUERY` (`WGPU_BACKEND=vulkan` for lavapipe); without one the GPU group is skipped
//! with a message.

use std::sync::Arc;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use freefall_core::glam::Vec3;
use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
use freefall_core::wind::{FieldLayout, WindField, WindFieldConfig, KOLMOGOROV_BETA};
use freefall_viewer::gpu::{self, Gpu};
use freefall_viewer::gpu_update::GpuUpdate;

const DT: f32 = 1.0 / 60.0;
const PREWARM: f32 = 6.0;

fn sizes() -> Vec<usize> {
    // Under `cargo test --all-targets` (criterion's test mode, no `--bench` argument) one
    // small N proves the bench runs; the large ones are for `cargo bench`.
    if !std::env::args().any(|a| a == "--bench") {
        return vec![10_000];
    }
    let max = std::env::var("FREEFALL_BENCH_MAX_N")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(usize::MAX);
    [10_000, 100_000, 1_000_000]
        .into_iter()
        .filter(|&n| n <= max)
        .collect()
}

fn field(n: usize) -> PetalField {
    let area = EmitterArea::Disk {
        center: Vec3::new(0.0, 3.0, 0.0),
        radius: 4.0,
    };
    let emitter = EmitterConfig::new(area, n as f32 / 6.0, n, MotionLibrary::DEMO_PETAL);
    let wind = WindField::generate(&WindFieldConfig {
        layout: FieldLayout::Plane,
        size: 128,
        spacing: 1.0,
        mean_speed: 1.5,
        reference_height: 10.0,
        roughness: 0.03,
        beta: KOLMOGOROV_BETA,
        downwind_xz: [1.0, 0.0],
        divergence_free: false,
        seed: 3,
    })
    .expect("valid wind");
    PetalField::new(
        FieldConfig::new(1, vec![emitter]),
        MotionLibrary::demo(32, 2),
    )
    .expect("valid field")
    .with_wind(Arc::new(wind))
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("update");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(3));
    let gpu = Gpu::new(gpu::headless_instance(), None)
        .ok()
        .filter(|g| g.timestamps);
    if gpu.is_none() {
        eprintln!("gpu_update: no adapter with timestamp queries; only the CPU step is timed");
    }
    for n in sizes() {
        group.throughput(Throughput::Elements(n as u64));
        if let Some(gpu) = &gpu {
            let mut update = GpuUpdate::new(&gpu.device, field(n)).expect("runs on the GPU");
            update
                .prewarm(&gpu.device, &gpu.queue, PREWARM, 0.5)
                .expect("prewarm");
            update.set_timer(&gpu.device, &gpu.queue);
            group.bench_function(BenchmarkId::new("gpu_update", n), |b| {
                b.iter_custom(|iters| {
                    let mut total = 0.0;
                    for _ in 0..iters {
                        update.step(&gpu.device, &gpu.queue, DT).expect("step");
                        total += update.last_step_ms(&gpu.device).unwrap_or(0.0);
                    }
                    Duration::from_secs_f64(total / 1000.0)
                })
            });
            eprintln!("gpu_update: {} on {}", n, gpu.describe());
        }
        let mut cpu = field(n);
        cpu.prewarm(PREWARM, 0.5).expect("prewarm");
        group.bench_function(BenchmarkId::new("cpu_step", n), |b| {
            b.iter(|| cpu.step(DT).expect("step"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
