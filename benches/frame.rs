//! Per-frame cost of the many-petal runtime, against three baselines measured in
//! the same criterion group so the ratios come from one run:
//!
//! - `runtime_step`: `PetalField::step(1/60 s)` — motion-table playback, wind displacement,
//!   eq 5.11 orientation noise, landing/fade/recycling — in a 256² spectral wind plane, the
//!   thesis's own layout (§5.2: one 2D field scaled to each height by the log law, four
//!   nodes per sample);
//! - `runtime_step_volume`: the same in a 64³ spectral volume (eight nodes per sample, a
//!   3 MB grid), for wind that varies in height by more than the log law;
//! - `runtime_step_world`: the same step on rolling hills (a 161 × 161 heightfield), with
//!   four colliders (table, ball, capsule, tilted roof) and the gust/calm envelope over the
//!   spectral wind plane: what the world features add;
//! - `memcpy_instances`: copying the same number of 48-byte `Instance`s (read + write of
//!   the output buffer: the memory-bandwidth floor), parallel like the others;
//! - `apw_rk4`: one classic RK4 step per petal of the Andersen–Pesavento–Wang ODE at the same
//!   frame dt, plus writing its `Instance` ("just simulate it");
//! - `curl_noise`: a plain curl-noise particle update, what engines do today (Bridson et al.
//!   2007, "Curl-noise for procedural fluid flow": velocity = ∇ × (three gradient noises)).
//!
//! N = 1k, 10k, 100k, 1M petals with `Throughput::Elements(N)`. Environment:
//! `FREEFALL_BENCH_MAX_N=10000` keeps only N ≤ 10 000; `FREEFALL_BENCH_QUICK=1` does that
//! and shortens the measurement (a smoke run); `FREEFALL_PROFILE=plane` runs a fixed
//! workload for callgrind instead (see `profile`).

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use freefall::core::glam::Vec2;
use freefall::core::glam::{Quat, Vec3};
use freefall::core::integrate::rk4_step;
use freefall::core::ode::{Apw, PlanarState, PlanarSystem};
use freefall::core::runtime::{
    EmitterArea, EmitterConfig, FieldConfig, Instance, MotionLibrary, PetalField,
};
use freefall::core::wind::{
    FieldLayout, GustConfig, GustEnvelope, Terrain, WindField, WindFieldConfig as WindConfig,
};
use freefall::core::world::{Collider, Heightfield};
use rayon::prelude::*;

const DT: f32 = 1.0 / 60.0;

/// Slots per parallel task for the comparison cases: the policy `PetalField` uses (about
/// four tasks per thread, 1024 to 4096 slots), so every case is split the same way.
fn chunk(n: usize) -> usize {
    n.div_ceil(4 * rayon::current_num_threads())
        .next_multiple_of(128)
        .clamp(1024, 4096)
}

fn sizes() -> Vec<usize> {
    // `cargo test --all-targets` runs every bench once as a smoke test (criterion's test
    // mode, no `--bench` argument): the smallest N proves it works, in unoptimised code.
    if !std::env::args().any(|a| a == "--bench") {
        return vec![1_000];
    }
    let quick = std::env::var("FREEFALL_BENCH_QUICK").is_ok_and(|v| v != "0");
    let max = std::env::var("FREEFALL_BENCH_MAX_N")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(if quick { 10_000 } else { usize::MAX });
    [1_000, 10_000, 100_000, 1_000_000]
        .into_iter()
        .filter(|&n| n <= max)
        .collect()
}

/// A field of `n` petals in steady state: a 40 × 20 × 40 m box of release points up to 25 m,
/// a spawn rate that refills any free slot at once, in `wind`.
fn runtime_field(n: usize, wind: &Arc<WindField>) -> PetalField {
    let area = EmitterArea::Box {
        min: Vec3::new(-20.0, 5.0, -20.0),
        max: Vec3::new(20.0, 25.0, 20.0),
    };
    let mut petals = EmitterConfig::new(area, 1e9, n, MotionLibrary::DEMO_PETAL);
    petals.mix = vec![
        (MotionLibrary::DEMO_PETAL, 3.0),
        (MotionLibrary::DEMO_CONFETTI, 1.0),
    ];
    let mut cfg = FieldConfig::new(1, vec![petals]);
    cfg.orientation_noise.reference_speed = wind.gust_rms() as f32;
    let mut field = PetalField::new(cfg, MotionLibrary::demo(32, 1))
        .expect("valid bench config")
        .with_wind(Arc::clone(wind));
    // Spread spawn times over a fall: 20 s of frames at a coarse dt, then a few normal ones.
    for _ in 0..80 {
        field.step(0.25).unwrap();
    }
    for _ in 0..10 {
        field.step(DT).unwrap();
    }
    field
}

/// [`runtime_field`] in a furnished world: hills 0–2 m high over the 40 × 40 m box (a
/// 161 × 161 heightfield, 0.25 m cells), four colliders, gusts and calms over the wind.
fn runtime_world_field(n: usize, wind: &Arc<WindField>) -> PetalField {
    let side = 161;
    let heights: Vec<f32> = (0..side * side)
        .map(|k| {
            let (x, z) = ((k % side) as f32 * 0.25, (k / side) as f32 * 0.25);
            1.0 + 0.6 * (0.31 * x).sin() * (0.23 * z).cos() + 0.4 * (0.17 * (x + z)).sin()
        })
        .collect();
    let hills =
        Heightfield::new(Vec2::new(-20.0, -20.0), 0.25, side, side, &heights).expect("valid hills");
    let gusty = GustEnvelope::new(GustConfig::default())
        .expect("valid gusts")
        .over(Arc::clone(wind));
    let mut field = runtime_field(n, wind)
        .with_ground(hills)
        .expect("emitter above the hills");
    field.set_wind(gusty);
    for c in [
        Collider::cuboid(Vec3::new(-5.0, 3.0, 0.0), Vec3::new(2.0, 0.05, 1.0)),
        Collider::Sphere {
            center: Vec3::new(6.0, 3.0, 4.0),
            radius: 2.0,
        },
        Collider::Capsule {
            a: Vec3::new(-8.0, 2.5, -6.0),
            b: Vec3::new(4.0, 2.5, -8.0),
            radius: 0.6,
        },
        Collider::Cuboid {
            center: Vec3::new(0.0, 4.0, 10.0),
            half_extents: Vec3::new(4.0, 0.1, 3.0),
            rotation: Quat::from_rotation_x(0.4),
        },
    ] {
        field.add_collider(c).expect("valid collider");
    }
    for _ in 0..40 {
        field.step(0.25).unwrap();
    }
    field
}

/// The bench's wind: 4 m/s at 2 m over open grass on a 1 m grid, as a 256² plane (256 m
/// period, 786 KB) or a 64³ volume (64 m, 3.1 MB).
fn wind_config(layout: FieldLayout) -> WindConfig {
    WindConfig {
        layout,
        size: match layout {
            FieldLayout::Plane => 256,
            FieldLayout::Volume => 64,
        },
        spacing: 1.0,
        mean_speed: 4.0,
        reference_height: 2.0,
        roughness: Terrain::DwOpenGrass.roughness(),
        seed: 3,
        ..WindConfig::default()
    }
}

/// APW state per petal, in the model's units. A 13 × 11 mm, 0.15 mm, 500 kg/m³ petal in air
/// (the synthesis `petal` preset): velocity scale √((ρs/ρf − 1) g b) ≈ 0.55 m/s with
/// b = 0.075 mm, length scale a = 6.5 mm, so the time unit is ≈ 12 ms and a 1/60 s frame is
/// h ≈ 1.4 model time units.
struct ApwPetals {
    model: Apw,
    h: f64,
    length_unit: f64,
    states: Vec<PlanarState>,
    yaws: Vec<Quat>,
    instances: Vec<Instance>,
}

impl ApwPetals {
    fn new(n: usize) -> Self {
        let (rho_s, rho_f, g) = (500.0f64, 1.204, 9.81);
        let (a, b) = (0.0065f64, 0.000_075);
        let velocity = ((rho_s / rho_f - 1.0) * g * b).sqrt();
        let time_unit = a / velocity;
        let inertia = rho_s * b / (rho_f * a);
        ApwPetals {
            model: Apw::new(inertia).expect("valid I*"),
            h: DT as f64 / time_unit,
            length_unit: a,
            states: (0..n)
                .map(|i| PlanarState::at_rest(0.1 + 0.8 * ((i * 7919) % 1000) as f64 / 1000.0))
                .collect(),
            yaws: (0..n)
                .map(|i| Quat::from_rotation_y(i as f32 * 2.399_963))
                .collect(),
            instances: vec![Instance::default(); n],
        }
    }

    fn step(&mut self) {
        let (model, h, a) = (&self.model, self.h, self.length_unit);
        let len = chunk(self.states.len());
        self.states
            .par_chunks_mut(len)
            .zip(self.yaws.par_chunks(len))
            .zip(self.instances.par_chunks_mut(len))
            .for_each(|((states, yaws), out)| {
                for ((s, yaw), inst) in states.iter_mut().zip(yaws).zip(out.iter_mut()) {
                    let mut next = rk4_step(&PlanarSystem(model), 0.0, s, h);
                    if !(next.y.is_finite() && next.u.is_finite()) || next.y < -4000.0 {
                        next = PlanarState::at_rest(0.3); // re-release (a recycled petal)
                    }
                    *s = next;
                    let p = *yaw * Vec3::new((s.x * a) as f32, (s.y * a) as f32 + 20.0, 0.0);
                    let q = *yaw * Quat::from_rotation_z(s.theta as f32);
                    inst.position = p.to_array();
                    inst.rotation = q.to_array();
                }
            });
    }
}

// ---- curl noise ---------------------------------------------------------------------

/// Integer hash of a lattice point to a pseudo-random gradient in [-1, 1]³.
#[inline]
fn gradient(i: i32, j: i32, k: i32) -> Vec3 {
    let mut h = (i as u32).wrapping_mul(0x8DA6_B343)
        ^ (j as u32).wrapping_mul(0xD816_3841)
        ^ (k as u32).wrapping_mul(0xCB1A_B31F);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    let c = |s: u32| ((h >> s) & 0x3FF) as f32 * (2.0 / 1023.0) - 1.0;
    Vec3::new(c(0), c(10), c(20))
}

/// Gradient (Perlin-style) noise with its analytic gradient: quintic fade, trilinear blend
/// of the eight corner ramps (derivative formulas after Í. Quílez, "gradient noise
/// derivatives").
#[inline]
fn noise_with_gradient(p: Vec3) -> (f32, Vec3) {
    let i = p.floor();
    let f = p - i;
    let (ix, iy, iz) = (i.x as i32, i.y as i32, i.z as i32);
    let u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let du = 30.0 * f * f * (f * (f - 2.0) + 1.0);
    let g = |dx: i32, dy: i32, dz: i32| gradient(ix + dx, iy + dy, iz + dz);
    let (ga, gb, gc, gd) = (g(0, 0, 0), g(1, 0, 0), g(0, 1, 0), g(1, 1, 0));
    let (ge, gf, gg, gh) = (g(0, 0, 1), g(1, 0, 1), g(0, 1, 1), g(1, 1, 1));
    let va = ga.dot(f);
    let vb = gb.dot(f - Vec3::X);
    let vc = gc.dot(f - Vec3::Y);
    let vd = gd.dot(f - Vec3::new(1.0, 1.0, 0.0));
    let ve = ge.dot(f - Vec3::Z);
    let vf = gf.dot(f - Vec3::new(1.0, 0.0, 1.0));
    let vg = gg.dot(f - Vec3::new(0.0, 1.0, 1.0));
    let vh = gh.dot(f - Vec3::ONE);
    let k_xy = va - vb - vc + vd;
    let k_yz = va - vc - ve + vg;
    let k_zx = va - vb - ve + vf;
    let k_xyz = -va + vb + vc - vd + ve - vf - vg + vh;
    let value = va
        + u.x * (vb - va)
        + u.y * (vc - va)
        + u.z * (ve - va)
        + u.x * u.y * k_xy
        + u.y * u.z * k_yz
        + u.z * u.x * k_zx
        + u.x * u.y * u.z * k_xyz;
    let grad = ga
        + u.x * (gb - ga)
        + u.y * (gc - ga)
        + u.z * (ge - ga)
        + u.x * u.y * (ga - gb - gc + gd)
        + u.y * u.z * (ga - gc - ge + gg)
        + u.z * u.x * (ga - gb - ge + gf)
        + u.x * u.y * u.z * (-ga + gb + gc - gd + ge - gf - gg + gh)
        + du * (Vec3::new(vb, vc, ve) - Vec3::splat(va)
            + Vec3::new(u.y, u.z, u.x) * Vec3::new(k_xy, k_yz, k_zx)
            + Vec3::new(u.z, u.x, u.y) * Vec3::new(k_zx, k_xy, k_yz)
            + Vec3::new(u.y, u.z, u.x) * Vec3::new(u.z, u.x, u.y) * k_xyz);
    (value, grad)
}

/// Curl of the potential ψ = (N(p), N(p + o₁), N(p + o₂)).
#[inline]
fn curl_noise(p: Vec3) -> Vec3 {
    let (_, d1) = noise_with_gradient(p);
    let (_, d2) = noise_with_gradient(p + Vec3::new(31.4, 17.3, 5.9));
    let (_, d3) = noise_with_gradient(p + Vec3::new(-11.7, 43.1, 27.2));
    Vec3::new(d3.y - d2.z, d1.z - d3.x, d2.x - d1.y)
}

/// Engine-style particles: position, spin axis and angle; each frame v = A·curl(p/λ, t) +
/// gravity drift, p += v dt, spin += ω dt, then write the instance.
struct CurlParticles {
    positions: Vec<Vec3>,
    spins: Vec<(Vec3, f32)>,
    instances: Vec<Instance>,
    time: f32,
}

impl CurlParticles {
    fn new(n: usize) -> Self {
        CurlParticles {
            positions: (0..n)
                .map(|i| {
                    let i = i as f32;
                    Vec3::new(
                        (i * 0.618).fract() * 40.0,
                        (i * 0.414).fract() * 20.0 + 1.0,
                        (i * 0.732).fract() * 40.0,
                    )
                })
                .collect(),
            spins: (0..n)
                .map(|i| (Vec3::new(1.0, (i % 7) as f32, 0.5).normalize(), 0.0))
                .collect(),
            instances: vec![Instance::default(); n],
            time: 0.0,
        }
    }

    fn step(&mut self) {
        let t = self.time;
        let len = chunk(self.positions.len());
        self.positions
            .par_chunks_mut(len)
            .zip(self.spins.par_chunks_mut(len))
            .zip(self.instances.par_chunks_mut(len))
            .for_each(|((ps, spins), out)| {
                for ((p, (axis, angle)), inst) in ps.iter_mut().zip(spins).zip(out.iter_mut()) {
                    let v = 1.5 * curl_noise(*p * 0.25 + Vec3::new(0.0, 0.0, 0.3 * t))
                        + Vec3::new(1.0, -1.0, 0.0);
                    *p += v * DT;
                    if p.y < 0.0 {
                        p.y += 20.0;
                    }
                    *angle += 4.0 * DT;
                    inst.position = p.to_array();
                    inst.rotation = Quat::from_axis_angle(*axis, *angle).to_array();
                    inst.scale = 0.03;
                }
            });
        self.time += DT;
    }
}

/// The curl of a gradient field is divergence-free; check the kernel numerically once so the
/// baseline is an honest curl-noise, not a typo.
fn check_curl_noise() {
    let e = 1e-2;
    for k in 0..20 {
        let p = Vec3::new(0.37 * k as f32, 1.3 + 0.11 * k as f32, -0.7 * k as f32);
        let d = |a: Vec3| (curl_noise(p + a * e) - curl_noise(p - a * e)) / (2.0 * e);
        let div = d(Vec3::X).x + d(Vec3::Y).y + d(Vec3::Z).z;
        let scale = curl_noise(p).length().max(1.0);
        assert!(
            div.abs() < 0.02 * scale,
            "curl noise divergence {div} at {p}"
        );
    }
}

fn frame(c: &mut Criterion) {
    check_curl_noise();
    let quick = std::env::var("FREEFALL_BENCH_QUICK").is_ok_and(|v| v != "0");
    let plane =
        Arc::new(WindField::generate(&wind_config(FieldLayout::Plane)).expect("valid wind"));
    let volume =
        Arc::new(WindField::generate(&wind_config(FieldLayout::Volume)).expect("valid wind"));
    let mut group = c.benchmark_group("frame");
    if quick {
        group
            .warm_up_time(Duration::from_millis(200))
            .measurement_time(Duration::from_millis(500))
            .sample_size(10);
    } else {
        group
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(4))
            .sample_size(20);
    }
    for n in sizes() {
        group.throughput(Throughput::Elements(n as u64));

        for (name, wind) in [("runtime_step", &plane), ("runtime_step_volume", &volume)] {
            let mut field = runtime_field(n, wind);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    field.step(DT).unwrap();
                    black_box(field.instances().as_ptr());
                })
            });
        }

        let mut field = runtime_world_field(n, &plane);
        group.bench_with_input(BenchmarkId::new("runtime_step_world", n), &n, |b, _| {
            b.iter(|| {
                field.step(DT).unwrap();
                black_box(field.instances().as_ptr());
            })
        });
        drop(field);

        let source = vec![Instance::default(); n];
        let mut target = vec![Instance::default(); n];
        group.bench_with_input(BenchmarkId::new("memcpy_instances", n), &n, |b, _| {
            let len = chunk(n);
            b.iter(|| {
                target
                    .par_chunks_mut(len)
                    .zip(source.par_chunks(len))
                    .for_each(|(t, s)| t.copy_from_slice(s));
                black_box(target.as_ptr());
            })
        });
        drop((source, target));

        let mut apw = ApwPetals::new(n);
        group.bench_with_input(BenchmarkId::new("apw_rk4", n), &n, |b, _| {
            b.iter(|| {
                apw.step();
                black_box(apw.instances.as_ptr());
            })
        });
        drop(apw);

        let mut curl = CurlParticles::new(n);
        group.bench_with_input(BenchmarkId::new("curl_noise", n), &n, |b, _| {
            b.iter(|| {
                curl.step();
                black_box(curl.instances.as_ptr());
            })
        });
    }
    group.finish();
}

criterion_group!(benches, frame);

/// The frames that count in a profile: callgrind's `--toggle-collect=*measured_frames*`
/// collects only these.
#[inline(never)]
fn measured_frames(field: &mut PetalField, frames: usize) {
    for _ in 0..frames {
        field.step(DT).unwrap();
    }
}

/// Nanoseconds this thread has run on a CPU (Linux `schedstat`; `None` elsewhere): unlike
/// wall time, not inflated by other processes on a shared machine.
fn thread_cpu_ns() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    stat.split_whitespace().next()?.parse().ok()
}

/// `FREEFALL_PROFILE=LAYOUT[,N[,FRAMES]]` (`plane` or `volume`; defaults 20 000 petals, 10
/// frames): instead of benchmarking, step `runtime_step`'s field FRAMES frames on one
/// thread, the main thread itself, so that
/// `valgrind --tool=callgrind --toggle-collect='*measured_frames*'` counts exactly that work
/// (divide by N × FRAMES for instructions per slot-frame). Prints the live count and a
/// checksum of the instances (two builds that give the same output print the same), and
/// the time per slot: wall and this thread's CPU time, a rough look only.
fn profile(spec: &str) {
    let mut args = spec.split(',');
    let layout = match args.next() {
        Some("volume") => FieldLayout::Volume,
        _ => FieldLayout::Plane,
    };
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10);
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .use_current_thread()
        .build_global()
        .expect("first pool");
    let wind = Arc::new(WindField::generate(&wind_config(layout)).expect("valid wind"));
    let mut field = runtime_field(n, &wind);
    let (start, cpu_start) = (std::time::Instant::now(), thread_cpu_ns());
    measured_frames(&mut field, frames);
    let slots = (n * frames.max(1)) as f64;
    let wall = start.elapsed().as_secs_f64() * 1e9 / slots;
    let cpu = thread_cpu_ns()
        .zip(cpu_start)
        .map(|(b, a)| format!(", {:.1} ns on the CPU", (b - a) as f64 / slots))
        .unwrap_or_default();
    let mut sum = 0u64;
    for inst in field.instances() {
        for v in inst.position.iter().chain(&inst.rotation) {
            sum = sum.wrapping_mul(31).wrapping_add(v.to_bits() as u64);
        }
    }
    println!(
        "alive {} airborne {} checksum {sum:016x}; {wall:.1} ns per slot per frame (wall){cpu}",
        field.alive(),
        field.airborne()
    );
}

// `criterion_main!` with the profile mode in front.
fn main() {
    if let Ok(spec) = std::env::var("FREEFALL_PROFILE") {
        return profile(&spec);
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
