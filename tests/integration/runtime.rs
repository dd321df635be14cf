//! Integration tests of the many-petal runtime through the facade.

use freefall::core::glam::Vec3;
use freefall::core::runtime::{
    EmitterArea, EmitterConfig, FieldConfig, Instance, MotionLibrary, PetalField, RuntimeError,
};
use freefall::core::wind::{SineGusts, StillAir, UniformWind, WindSample, WindSource};
use freefall::core::InvalidParameter;
use freefall_core::test_support::assert_close;

use crate::fixtures::two_emitters as config;

fn strong_gusts() -> SineGusts {
    // A gale: 15 m/s mean with ±8 m/s gusts (Beaufort 7), and an updraft component.
    SineGusts {
        mean: Vec3::new(15.0, 0.5, -3.0),
        amplitude: 8.0,
        wavelength: 6.0,
    }
}

fn run(field: &mut PetalField, frames: usize, dt: f32) {
    for _ in 0..frames {
        field.step(dt).unwrap();
    }
}

/// The exact bit patterns of every float of every instance.
fn bytes(instances: &[Instance]) -> Vec<u8> {
    instances
        .iter()
        .flat_map(|i| {
            i.position
                .iter()
                .chain(std::iter::once(&i.scale))
                .chain(i.rotation.iter())
                .chain(i.tint.iter())
                .flat_map(|f| f.to_bits().to_le_bytes())
                .collect::<Vec<u8>>()
        })
        .collect()
}

fn all_finite(instances: &[Instance]) -> bool {
    instances.iter().all(|i| {
        i.position
            .iter()
            .chain(std::iter::once(&i.scale))
            .chain(i.rotation.iter())
            .chain(i.tint.iter())
            .all(|x| x.is_finite())
    })
}

#[test]
fn bit_identical_on_one_two_and_three_threads_and_across_runs() {
    let run_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        // 3000 slots is only one rayon chunk; a 20 000-slot emitter splits into several,
        // of a length that depends on the thread count (4096 slots on one thread, 2688 on
        // two, 1792 on three).
        let mut cfg = config(7);
        cfg.emitters[0].budget = 20_000;
        cfg.emitters[0].spawn_rate = 20_000.0;
        let mut field = PetalField::new(cfg, MotionLibrary::demo(16, 3))
            .unwrap()
            .with_wind(strong_gusts());
        pool.install(|| run(&mut field, 300, 1.0 / 60.0));
        bytes(field.instances())
    };
    let one = run_on(1);
    let two = run_on(2);
    let three = run_on(3);
    let again = run_on(2);
    assert_eq!(one.len(), 21_000 * 48);
    assert!(one == two, "1 vs 2 threads differ");
    assert!(one == three, "1 vs 3 threads differ");
    assert!(two == again, "two runs with the same seed differ");
    // And a different seed really changes the output (the test can fail).
    let mut other = PetalField::new(config(8), MotionLibrary::demo(16, 3)).unwrap();
    run(&mut other, 60, 1.0 / 60.0);
    let mut same = PetalField::new(config(7), MotionLibrary::demo(16, 3)).unwrap();
    run(&mut same, 60, 1.0 / 60.0);
    assert_ne!(bytes(other.instances()), bytes(same.instances()));
}

#[test]
fn reset_replays_the_same_sequence() {
    let mut field = PetalField::new(config(5), MotionLibrary::demo(8, 1))
        .unwrap()
        .with_wind(strong_gusts());
    run(&mut field, 90, 1.0 / 60.0);
    let first = bytes(field.instances());
    field.reset();
    assert_eq!(field.alive(), 0);
    run(&mut field, 90, 1.0 / 60.0);
    assert_eq!(first, bytes(field.instances()));
}

#[test]
fn no_nan_over_a_long_run_in_strong_wind_with_ragged_frames() {
    let mut field = PetalField::new(config(11), MotionLibrary::demo(16, 2))
        .unwrap()
        .with_wind(strong_gusts());
    // 6000 frames with dt from 0.1 ms to 0.5 s (≈ 12 min of simulated time), plus stalls
    // of 10 s and 1 hour: sub-stepping must keep everything finite.
    let mut k: u32 = 1;
    for frame in 0..6_000 {
        k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let dt = match frame {
            2_000 => 10.0,
            4_000 => 3600.0,
            _ => 1e-4 + 0.5 * (k >> 8) as f32 / (1u32 << 24) as f32 * ((k & 3) as f32 / 3.0),
        };
        field.step(dt).unwrap();
        if frame % 500 == 0 {
            assert!(all_finite(field.instances()), "non-finite at frame {frame}");
        }
    }
    assert!(all_finite(field.instances()));
    assert_eq!(field.nonfinite_wind_samples(), 0);
    for i in field.instances() {
        let q = Vec3::from_slice(&i.rotation[..3]).length_squared() + i.rotation[3].powi(2);
        assert_close!(q, 1.0, abs = 1e-4, "rotation not unit: {q}");
        assert!(i.position[1] >= 0.0, "below ground: {:?}", i.position);
        assert!((0.0..=1.0).contains(&i.tint[3]));
    }
}

#[test]
fn bad_time_steps_are_typed_errors_and_leave_the_field_untouched() {
    let mut field = PetalField::new(config(1), MotionLibrary::demo(4, 1)).unwrap();
    run(&mut field, 30, 1.0 / 60.0);
    let before = bytes(field.instances());
    let t = field.time();
    for dt in [-1.0 / 60.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        match field.step(dt) {
            Err(RuntimeError::InvalidTimeStep(x)) => assert!(x.is_nan() || x == dt),
            other => panic!("dt = {dt}: expected InvalidTimeStep, got {other:?}"),
        }
    }
    assert_eq!(before, bytes(field.instances()));
    assert_eq!(t, field.time());
    // The tiniest positive step is fine.
    field.step(f32::MIN_POSITIVE).unwrap();
    assert!(all_finite(field.instances()));
}

#[test]
fn petals_land_lie_flat_fade_and_are_recycled() {
    // One emitter, low release (1 m), short rest/fade, still air: the demo petals descend at
    // 0.8–1.2 m/s, so every petal lands within ~1.5 s, rests 0.5 s, fades 0.5 s.
    let area = EmitterArea::Disk {
        center: Vec3::new(0.0, 1.0, 0.0),
        radius: 0.5,
    };
    let mut cfg = FieldConfig::new(
        3,
        vec![EmitterConfig::new(
            area,
            100.0,
            200,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.rest_duration = 0.5;
    cfg.fade_duration = 0.5;
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 1))
        .unwrap()
        .with_wind(StillAir);
    let mut saw_flat = false;
    let mut saw_fading = false;
    for _ in 0..600 {
        field.step(1.0 / 60.0).unwrap();
        for i in field.instances() {
            if i.scale > 0.0 && i.position[1] == 0.0 {
                // Lying flat: the rotation is a pure yaw, so the normal (+y) stays +y.
                let q = freefall::core::glam::Quat::from_array(i.rotation);
                assert!((q * Vec3::Y).y > 0.9999, "landed petal not flat: {q:?}");
                saw_flat = true;
                if i.tint[3] < 1.0 {
                    saw_fading = true;
                }
            }
        }
    }
    assert!(saw_flat && saw_fading);
    // A petal lives ≈ 1 s + 0.5 s + 0.5 s, so 200 slots sustain ≈ 100 spawns/s: over 10 s
    // every slot must have been reused several times.
    assert!(field.spawned() >= 3 * 200, "spawned {}", field.spawned());
    assert!(field.alive() <= 200);
}

#[test]
fn wind_carries_petals_downwind() {
    // Thesis §5.3: the wind displacement is ∫u dt. With a uniform 3 m/s wind along +x and
    // the demo petals (no net horizontal motion along their own x besides zig-zag, random
    // yaw), the mean x of the airborne petals after t seconds of flight must be ≈ 3 t.
    let area = EmitterArea::Disk {
        center: Vec3::new(0.0, 50.0, 0.0),
        radius: 0.0,
    };
    let mut cfg = FieldConfig::new(
        9,
        vec![EmitterConfig::new(
            area,
            1e6,
            500,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.orientation_noise.max_angle = 0.0;
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 1))
        .unwrap()
        .with_wind(UniformWind {
            velocity: Vec3::new(3.0, 0.0, 0.0),
        });
    field.step(1e-3).unwrap(); // spawns all 500 at once
    run(&mut field, 120, 1.0 / 60.0);
    let xs: Vec<f32> = field.instances().iter().map(|i| i.position[0]).collect();
    let mean = xs.iter().sum::<f32>() / xs.len() as f32;
    // All 500 were released at the first sub-step, so they have flown for the field's time.
    let t = field.time() as f32;
    // Zig-zag amplitude ≤ 0.15 m averages out over 500 random phases and yaws.
    assert_close!(
        mean,
        3.0 * t,
        abs = 0.1,
        "mean x {mean}, expected {}",
        3.0 * t
    );
}

#[test]
fn memory_is_constant_over_ten_thousand_frames() {
    // The field's heap footprint is fixed at creation: capture the addresses and lengths of
    // the instance buffer and check they never change (no reallocation), while the content
    // does change and slots recycle.
    let mut cfg = config(21);
    cfg.emitters[0].budget = 200;
    cfg.emitters[1].budget = 100;
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 1))
        .unwrap()
        .with_wind(strong_gusts());
    let ptr = field.instances().as_ptr();
    let len = field.capacity();
    for _ in 0..10_000 {
        field.step(1.0 / 60.0).unwrap();
        assert_eq!(field.instances().as_ptr(), ptr);
        assert_eq!(field.instances().len(), len);
    }
    assert!(field.spawned() > len as u64, "slots never recycled");
}

#[test]
fn invalid_configs_are_rejected() {
    let lib = || MotionLibrary::demo(2, 1);
    let area = EmitterArea::Box {
        min: Vec3::ZERO,
        max: Vec3::ONE,
    };
    let ok = EmitterConfig::new(area, 10.0, 10, MotionLibrary::DEMO_PETAL);
    type Expect = fn(&RuntimeError) -> bool;
    let cases: Vec<(FieldConfig, Expect)> = vec![
        (FieldConfig::new(0, vec![]), |e| {
            matches!(e, RuntimeError::NoEmitters)
        }),
        (
            FieldConfig::new(
                0,
                vec![EmitterConfig {
                    budget: 0,
                    ..ok.clone()
                }],
            ),
            |e| matches!(e, RuntimeError::EmptyBudget { .. }),
        ),
        (
            FieldConfig::new(
                0,
                vec![EmitterConfig {
                    spawn_rate: f32::NAN,
                    ..ok.clone()
                }],
            ),
            |e| matches!(e, RuntimeError::InvalidSpawnRate { .. }),
        ),
        (
            FieldConfig::new(
                0,
                vec![EmitterConfig {
                    mix: vec![(crate::fixtures::kind_unknown_to_the_demo(), 1.0)],
                    ..ok.clone()
                }],
            ),
            |e| matches!(e, RuntimeError::InvalidMix { .. }),
        ),
        (
            FieldConfig::new(
                0,
                vec![EmitterConfig {
                    area: EmitterArea::Disk {
                        center: Vec3::new(0.0, -1.0, 0.0),
                        radius: 1.0,
                    },
                    ..ok.clone()
                }],
            ),
            |e| matches!(e, RuntimeError::EmitterBelowGround { .. }),
        ),
        (
            FieldConfig {
                max_substep: 0.0,
                ..FieldConfig::new(0, vec![ok.clone()])
            },
            |e| {
                matches!(
                    e,
                    RuntimeError::InvalidParameter(InvalidParameter {
                        name: "max_substep",
                        ..
                    })
                )
            },
        ),
    ];
    for (cfg, expected) in cases {
        let err = PetalField::new(cfg, lib()).unwrap_err();
        assert!(expected(&err), "unexpected error {err}");
    }
}

/// A wind that is broken east of x = 0 (NaN velocity, or an infinite gust) and a steady
/// breeze with a gust elsewhere; or, with `broken` false, still air east of x = 0.
struct HalfBroken {
    broken: bool,
}

impl WindSource for HalfBroken {
    fn sample(&self, positions: &[Vec3], _time: f64, out: &mut [WindSample]) {
        for (p, o) in positions.iter().zip(out) {
            *o = if p.x <= 0.0 {
                WindSample {
                    velocity: Vec3::new(1.5, 0.0, 0.5),
                    gust: Vec3::new(0.5, 0.1, 0.5),
                }
            } else if !self.broken {
                WindSample::default()
            } else if p.z > 0.0 {
                WindSample {
                    velocity: Vec3::new(f32::NAN, 0.0, 0.0),
                    gust: Vec3::ZERO,
                }
            } else {
                WindSample {
                    velocity: Vec3::new(1.0, 0.0, 0.0),
                    gust: Vec3::new(0.0, f32::INFINITY, 0.0),
                }
            };
        }
    }
}

#[test]
fn non_finite_wind_counts_as_still_air_and_is_counted() {
    let run = |broken| {
        let mut field = PetalField::new(config(5), MotionLibrary::demo(8, 4))
            .unwrap()
            .with_wind(HalfBroken { broken });
        for _ in 0..240 {
            field.step(1.0 / 60.0).unwrap();
        }
        field
    };
    let (broken, still) = (run(true), run(false));
    assert!(all_finite(broken.instances()));
    assert!(
        broken.nonfinite_wind_samples() > 100,
        "{}",
        broken.nonfinite_wind_samples()
    );
    assert_eq!(still.nonfinite_wind_samples(), 0);
    // Exactly what still air in those places gives, bit for bit.
    assert_eq!(bytes(broken.instances()), bytes(still.instances()));
}
