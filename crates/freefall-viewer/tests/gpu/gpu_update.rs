//! The GPU update against its reference, the CPU runtime: the same configuration and seed
//! stepped on both for 600+ frames, compared slot by slot.

use freefall_core::glam::Vec3;
use freefall_core::runtime::{
    EmitterArea, EmitterConfig, EmitterId, FieldConfig, Instance, MotionLibrary, PetalField, Phase,
    SlotId,
};
use freefall_core::wind::{
    FieldLayout, SineGusts, WindField, WindFieldConfig, WindSource, KOLMOGOROV_BETA,
};
use freefall_gpu::Unsupported;
use freefall_viewer::gpu::{self, Gpu};
use freefall_viewer::gpu_update::{GpuSnapshot, GpuUpdate, GpuUpdateError};
use std::sync::Arc;

/// Position tolerance, metres. Both sides run the same f32 operations in the same order;
/// what differs is the GPU's sin/cos/log/sqrt (a few ulps), fused multiply-adds, and
/// wind samples ~1e-6 m/s apart integrated over a ~5 s flight: ~1e-5 m. 1e-4 m leaves
/// a margin of ten and is still a tenth of a millimetre on a 3 cm petal.
const POSITION_TOLERANCE: f32 = 1e-4;
/// Rotation tolerance: |q_cpu − q_gpu| of unit quaternions (≈ half the angle between them,
/// radians). The tilt sees the wind's ~1e-6 differences through tanh and the products of
/// three quaternions; measured on lavapipe: ≤ 4e-5 over 660 frames (positions ≤ 2e-5 m).
const ROTATION_TOLERANCE: f32 = 2e-4;
/// Relative scale tolerance: the size factor 1 + j(2u − 1) may be one fused multiply-add on
/// the GPU (1 ulp).
const SCALE_TOLERANCE: f32 = 1e-6;
/// Fade alpha tolerance (f32 rounding of timer / fade).
const ALPHA_TOLERANCE: f32 = 1e-4;
/// Frames of 1/60 s compared (10 s: every petal falls, rests, fades and is recycled).
const FRAMES: u32 = 660;

fn device() -> Gpu {
    Gpu::new(gpu::headless_instance(), None).expect("a GPU adapter (lavapipe counts)")
}

/// Two emitters: a disk below its steady rate (never blocked), and a box with a two-kind
/// mix and a soft cap it keeps hitting (the blocked path and the live count), in a
/// turbulent plane wind with orientation noise.
fn field() -> (PetalField, Arc<WindField>) {
    field_in(FieldLayout::Plane, 64)
}

fn field_in(layout: FieldLayout, size: usize) -> (PetalField, Arc<WindField>) {
    let disk = EmitterArea::Disk {
        center: Vec3::new(-2.0, 3.0, 0.5),
        radius: 1.5,
    };
    let boxed = EmitterArea::Box {
        min: Vec3::new(1.0, 2.0, -1.0),
        max: Vec3::new(2.5, 3.5, 1.0),
    };
    let mut mixed = EmitterConfig::new(boxed, 150.0, 600, MotionLibrary::DEMO_PETAL);
    mixed.mix = vec![
        (MotionLibrary::DEMO_PETAL, 1.0),
        (MotionLibrary::DEMO_CONFETTI, 2.0),
    ];
    mixed.soft_cap = Some(400);
    let emitters = vec![
        EmitterConfig::new(disk, 180.0, 1400, MotionLibrary::DEMO_PETAL),
        mixed,
    ];
    let config = FieldConfig::new(11, emitters);
    let wind = Arc::new(
        WindField::generate(&WindFieldConfig {
            layout,
            size,
            spacing: 1.0,
            mean_speed: 2.5,
            reference_height: 10.0,
            roughness: 0.03,
            beta: KOLMOGOROV_BETA,
            downwind_xz: [0.8, 0.6],
            divergence_free: false,
            seed: 5,
        })
        .unwrap(),
    );
    let mut field = PetalField::new(config, MotionLibrary::demo(6, 3)).unwrap();
    field.set_shared_wind(wind.clone());
    (field, wind)
}

/// How one slot compares.
#[derive(Debug, PartialEq)]
enum Verdict {
    Same,
    /// Landed, came to rest, started to fade or was freed one sub-step apart.
    OneSubStepApart,
    Different,
}

fn rotation_gap(a: &Instance, b: &Instance) -> f32 {
    let d: f32 = a.rotation.iter().zip(&b.rotation).map(|(x, y)| x * y).sum();
    let s = d.signum();
    a.rotation
        .iter()
        .zip(&b.rotation)
        .map(|(x, y)| (x - s * y).powi(2))
        .sum::<f32>()
        .sqrt()
}

fn position_gap(a: &Instance, b: &Instance) -> f32 {
    (Vec3::from_array(a.position) - Vec3::from_array(b.position)).length()
}

/// A petal moves at most this far in one sub-step of 1/60 s (descent ≤ 1.3 m/s, wind
/// ≤ ~6 m/s near the ground here), metres.
const ONE_SUBSTEP_TRAVEL: f32 = 0.15;
/// The fade alpha changes by this much per sub-step (h / fade_duration).
const ONE_SUBSTEP_ALPHA: f32 = (1.0 / 60.0) / 1.0;

fn verdict(cpu: (Phase, &Instance), gpu: (Phase, &Instance)) -> Verdict {
    let (pc, ic) = cpu;
    let (pg, ig) = gpu;
    let alpha = (ic.tint[3] - ig.tint[3]).abs();
    if pc == pg {
        let same = pc == Phase::Free
            || (position_gap(ic, ig) <= POSITION_TOLERANCE
                && rotation_gap(ic, ig) <= ROTATION_TOLERANCE
                && alpha <= ALPHA_TOLERANCE
                && (ic.scale - ig.scale).abs() <= SCALE_TOLERANCE * ic.scale);
        if same {
            return Verdict::Same;
        }
    }
    // One side crossed a lifecycle boundary one sub-step before the other: the landing
    // test y <= 0 (or a rest/fade timer) fell on the other side of a sub-step boundary
    // because of a rounding difference. The two then agree up to one sub-step of motion
    // (at rest: the landing point), one sub-step of fade, and the same petal.
    let near = position_gap(ic, ig) <= ONE_SUBSTEP_TRAVEL || pc == Phase::Free || pg == Phase::Free;
    let faded = alpha <= ONE_SUBSTEP_ALPHA * 1.01 + ALPHA_TOLERANCE;
    let on_ground = ic.position[1] < ONE_SUBSTEP_TRAVEL && ig.position[1] < ONE_SUBSTEP_TRAVEL;
    if near && faded && on_ground {
        Verdict::OneSubStepApart
    } else {
        Verdict::Different
    }
}

struct Tally {
    live: usize,
    same: usize,
    apart: usize,
    different: usize,
    worst_position: f32,
    worst_rotation: f32,
}

fn compare(cpu: &PetalField, gpu: &GpuSnapshot) -> Tally {
    let mut t = Tally {
        live: 0,
        same: 0,
        apart: 0,
        different: 0,
        worst_position: 0.0,
        worst_rotation: 0.0,
    };
    for (slot, (ic, ig)) in cpu.instances().iter().zip(&gpu.instances).enumerate() {
        let pc = cpu.phase(SlotId::new(slot)).unwrap();
        let pg = gpu.phases[slot];
        if pc != Phase::Free || pg != Phase::Free {
            t.live += 1;
        }
        match verdict((pc, ic), (pg, ig)) {
            Verdict::Same => {
                t.same += 1;
                if pc != Phase::Free {
                    t.worst_position = t.worst_position.max(position_gap(ic, ig));
                    t.worst_rotation = t.worst_rotation.max(rotation_gap(ic, ig));
                }
            }
            Verdict::OneSubStepApart => t.apart += 1,
            Verdict::Different => {
                if t.different < 5 {
                    eprintln!("slot {slot}: cpu {pc:?} {ic:?}\n         gpu {pg:?} {ig:?}");
                }
                t.different += 1;
            }
        }
    }
    t
}

#[test]
fn the_gpu_update_follows_the_cpu_runtime_slot_by_slot() {
    let gpu = device();
    let (mut cpu, _) = field();
    let (twin, _) = field();
    let mut update = GpuUpdate::new(&gpu.device, twin).expect("the field runs on the GPU");
    let dt = 1.0 / 60.0;
    let mut apart_total = 0;
    for frame in 1..=FRAMES {
        cpu.step(dt).unwrap();
        let ran = update.step(&gpu.device, &gpu.queue, dt).unwrap();
        assert_eq!(update.time(), cpu.time());
        assert!(ran <= 1);
        if frame % 60 == 0 {
            let snapshot = update.read_back(&gpu.device, &gpu.queue).unwrap();
            let t = compare(&cpu, &snapshot);
            let spawned: u64 = snapshot.spawn_counts.iter().map(|&c| u64::from(c)).sum();
            eprintln!(
                "frame {frame}: {} live, {} same, {} a sub-step apart, {} different; worst \
                 {:.2e} m, {:.2e}; spawned cpu {} gpu {spawned}",
                t.live,
                t.same,
                t.apart,
                t.different,
                t.worst_position,
                t.worst_rotation,
                cpu.spawned()
            );
            assert_eq!(t.different, 0, "frame {frame}");
            assert_eq!(spawned, cpu.spawned(), "frame {frame}: the same spawns");
            assert!(t.worst_position <= POSITION_TOLERANCE);
            // A rounding difference that moves a lifecycle boundary by one sub-step happens
            // to a petal whose landing test is within ~1e-5 m of 0 at a sub-step: rare.
            assert!(
                t.apart * 100 <= t.live,
                "frame {frame}: {} of {}",
                t.apart,
                t.live
            );
            apart_total = apart_total.max(t.apart);
            if frame >= 300 {
                assert!(t.live > 1000, "frame {frame}: the storm is running");
            }
        }
    }
    eprintln!("at most {apart_total} slots one sub-step apart at a checkpoint");
}

/// Runs `frames` frames of 1/60 s on both and checks every checkpoint.
fn follow(make: impl Fn() -> PetalField, frames: u32) {
    let gpu = device();
    let mut cpu = make();
    let mut update = GpuUpdate::new(&gpu.device, make()).expect("the field runs on the GPU");
    for frame in 1..=frames {
        cpu.step(1.0 / 60.0).unwrap();
        update.step(&gpu.device, &gpu.queue, 1.0 / 60.0).unwrap();
        if frame % 100 == 0 {
            let snapshot = update.read_back(&gpu.device, &gpu.queue).unwrap();
            let t = compare(&cpu, &snapshot);
            eprintln!(
                "frame {frame}: {} live, {} apart, {} different, worst {:.2e} m",
                t.live, t.apart, t.different, t.worst_position
            );
            assert_eq!(t.different, 0, "frame {frame}");
            assert!(t.apart * 100 <= t.live, "frame {frame}");
            let spawned: u64 = snapshot.spawn_counts.iter().map(|&c| u64::from(c)).sum();
            assert_eq!(spawned, cpu.spawned());
        }
    }
}

/// The volume sampler (trilinear, its own log law and Taylor shift), uniform wind and still
/// air follow the CPU as the plane does.
#[test]
fn volume_uniform_and_still_winds_follow_the_cpu_too() {
    follow(|| field_in(FieldLayout::Volume, 20).0, 400);
    follow(
        || {
            let (mut f, _) = field();
            f.set_wind(freefall_core::wind::UniformWind {
                velocity: Vec3::new(0.7, 0.1, -0.4),
            });
            f
        },
        300,
    );
    follow(
        || {
            let (mut f, _) = field();
            f.set_wind(freefall_core::wind::StillAir);
            f
        },
        300,
    );
}

#[test]
fn stalls_and_long_frames_slice_time_like_the_cpu() {
    let gpu = device();
    let (mut cpu, _) = field();
    let (twin, _) = field();
    let mut update = GpuUpdate::new(&gpu.device, twin).unwrap();
    for dt in [0.05f32, 0.5, 0.001, 0.034, 0.2, 0.0, 0.016]
        .into_iter()
        .cycle()
        .take(42)
    {
        cpu.step(dt).unwrap();
        update.step(&gpu.device, &gpu.queue, dt).unwrap();
        assert_eq!(update.time(), cpu.time());
    }
    let t = compare(&cpu, &update.read_back(&gpu.device, &gpu.queue).unwrap());
    eprintln!(
        "{} live, {} same, {} apart, {} different",
        t.live, t.same, t.apart, t.different
    );
    assert_eq!(t.different, 0);
    assert!(t.apart * 100 <= t.live);
}

#[test]
fn what_the_gpu_update_cannot_run_is_refused_with_an_error() {
    let (mut gusty, _) = field();
    gusty.set_wind(SineGusts {
        mean: Vec3::X,
        amplitude: 0.5,
        wavelength: 4.0,
    });
    assert!(gusty.wind().describe().is_none());
    assert_eq!(
        GpuUpdate::supports(&gusty),
        Err(GpuUpdateError::Unsupported(Unsupported::Wind))
    );
    let gpu = device();
    let err = GpuUpdate::new(&gpu.device, gusty).unwrap_err();
    assert!(err.to_string().contains("wind source"), "{err}");

    let (mut stepped, _) = field();
    stepped.step(0.1).unwrap();
    assert!(matches!(
        GpuUpdate::supports(&stepped),
        Err(GpuUpdateError::Unsupported(Unsupported::NotPristine { .. }))
    ));
    stepped.reset();
    assert_eq!(GpuUpdate::supports(&stepped), Ok(()));

    let (ok, _) = field();
    let mut update = GpuUpdate::new(&gpu.device, ok).unwrap();
    assert!(update.step(&gpu.device, &gpu.queue, f32::NAN).is_err());
    assert!(update
        .set_spawn_rate(&gpu.queue, EmitterId::new(0), -1.0)
        .is_err());
    assert_eq!(update.time(), 0.0);
}
