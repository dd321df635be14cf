//! The fast kernel against its specification, the scalar one, bit for bit, on fields that
//! use every world feature; and the output of the default configuration pinned.

use crate::runtime::EmitterId;
use std::sync::Arc;

use glam::{Quat, Vec2, Vec3};

use super::PetalField;
use crate::runtime::kernel::life::Life;
use crate::runtime::kernel::Kernel;
use crate::runtime::Burst;
use crate::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary};
use crate::wind::{
    FieldLayout, GustConfig, GustEnvelope, Gusty, Medium, SineGusts, Terrain, WindField,
    WindFieldConfig, WindSample, WindSource,
};
use crate::world::{Collider, Heightfield};

/// A spectral wind plane with gusts and calms, a strong blast over x > 4 m (strong enough
/// to lift resting petals there) and a few poisoned points where the source returns NaN
/// (which the kernels count and treat as still air).
struct TestWind {
    inner: Gusty<Arc<WindField>>,
}

impl TestWind {
    /// The blast and the poisoned points over the inner wind's samples `out` at `positions`.
    fn disturb(positions: &[Vec3], out: &mut [WindSample]) {
        for (p, s) in positions.iter().zip(out.iter_mut()) {
            if p.x > 4.0 {
                s.velocity += Vec3::new(3.0, 1.0, -2.0);
                s.gust += Vec3::new(1.5, 0.0, 0.5);
            }
            if (p.x * 13.7 + p.z * 3.1).fract().abs() < 0.01 {
                s.velocity = Vec3::new(f32::NAN, 0.0, 0.0);
            }
        }
    }
}

impl WindSource for TestWind {
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        self.inner.sample(positions, time, out);
        TestWind::disturb(positions, out);
    }

    fn sample_over_ground(&self, at: &[Vec3], ground: &[f32], time: f64, out: &mut [WindSample]) {
        self.inner.sample_over_ground(at, ground, time, out);
        TestWind::disturb(at, out);
    }
}

fn spectral_plane(seed: u64) -> Arc<WindField> {
    Arc::new(
        WindField::generate(&WindFieldConfig {
            layout: FieldLayout::Plane,
            size: 64,
            spacing: 1.0,
            mean_speed: 4.0,
            reference_height: 2.0,
            roughness: Terrain::DwOpenGrass.roughness(),
            seed,
            ..WindFieldConfig::default()
        })
        .unwrap(),
    )
}

/// Rolling hills 0.4–1.6 m high over 24 × 24 m (0.25 m cells).
fn hills() -> Heightfield {
    let side = 97;
    let heights: Vec<f32> = (0..side * side)
        .map(|k| {
            let (x, z) = ((k % side) as f32 * 0.25, (k / side) as f32 * 0.25);
            1.0 + 0.4 * (0.41 * x).sin() * (0.29 * z).cos() + 0.2 * (0.23 * (x + z)).sin()
        })
        .collect();
    Heightfield::new(Vec2::new(-12.0, -12.0), 0.25, side, side, &heights).unwrap()
}

/// A field with every world feature: hills, four colliders (a table, a ball, a capsule, a
/// tilted roof), pick-up, a water kind carried by a current, short rest and fade times and
/// a flight-time limit (so slots recycle within the run).
fn furnished_field() -> PetalField {
    let area = EmitterArea::Box {
        min: Vec3::new(-10.0, 2.0, -10.0),
        max: Vec3::new(10.0, 7.0, 10.0),
    };
    let mut emitter = EmitterConfig::new(area, 400.0, 2003, MotionLibrary::DEMO_PETAL);
    emitter.mix = vec![
        (MotionLibrary::DEMO_PETAL, 3.0),
        (MotionLibrary::DEMO_CONFETTI, 1.0),
    ];
    let mut config = FieldConfig::new(11, vec![emitter]);
    config.rest_duration = 1.5;
    config.fade_duration = 0.5;
    config.max_flight_time = 4.0;
    config.pickup_speed = Some(2.5);
    config.orientation_noise.reference_speed = 1.0;
    let mut motions = MotionLibrary::demo(6, 4);
    motions
        .set_medium(MotionLibrary::DEMO_CONFETTI, Medium::Water)
        .unwrap();
    let plane = spectral_plane(9);
    let wind = TestWind {
        inner: GustEnvelope::new(GustConfig::default())
            .unwrap()
            .over(plane),
    };
    let mut field = PetalField::new(config, motions)
        .unwrap()
        .with_wind(wind)
        .with_current(SineGusts {
            mean: Vec3::new(0.3, 0.0, -0.2),
            amplitude: 0.2,
            wavelength: 3.0,
        })
        .with_ground(hills())
        .unwrap();
    for c in [
        Collider::cuboid(Vec3::new(-4.0, 2.2, 0.0), Vec3::new(2.0, 0.05, 1.5)),
        Collider::Sphere {
            center: Vec3::new(5.0, 2.0, 3.0),
            radius: 1.5,
        },
        Collider::Capsule {
            a: Vec3::new(-7.0, 2.0, -5.0),
            b: Vec3::new(3.0, 2.0, -6.0),
            radius: 0.5,
        },
        Collider::Cuboid {
            center: Vec3::new(0.0, 3.0, 6.0),
            half_extents: Vec3::new(3.0, 0.1, 2.0),
            rotation: Quat::from_rotation_x(0.4),
        },
    ] {
        field.add_collider(c).unwrap();
    }
    field
}

/// What the scalar run went through, to show the comparison covered every path.
#[derive(Debug, Default)]
struct Seen {
    landed: usize,
    lifted: usize,
    faded: usize,
    freed: usize,
}

/// Steps `field` with `kernel` on a pool of `threads` threads through a script of frames
/// (a moving collider, bursts thrown sideways, frames of varying length), calling `check`
/// after each frame.
fn run(kernel: Kernel, threads: usize, mut check: impl FnMut(usize, &PetalField)) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut field = furnished_field();
    let ball = field.colliders()[1].0;
    {
        for frame in 0..420 {
            if frame % 60 == 30 {
                let burst = Burst::at_point(Vec3::new(-2.0, 5.0, 1.0), 150)
                    .with_velocity(Vec3::new(4.0, 2.0, -1.0));
                field.burst(EmitterId::new(0), &burst).unwrap();
            }
            if frame % 45 == 10 {
                let x = 5.0 - 0.02 * frame as f32;
                let moved = Collider::Sphere {
                    center: Vec3::new(x, 1.8, 3.0),
                    radius: 1.5,
                };
                field.set_collider(ball, moved).unwrap();
            }
            let dt = [1.0 / 60.0, 1.0 / 30.0, 0.011][frame % 3];
            pool.install(|| field.step_with(dt, kernel)).unwrap();
            check(frame, &field);
        }
    }
}

/// Every bit of the per-slot state: phases, instances, the hot state of every quad.
fn state_bits(field: &PetalField) -> (Vec<Life>, Vec<u32>, Vec<u32>) {
    let instances = field
        .instances
        .iter()
        .flat_map(|i| {
            i.position
                .into_iter()
                .chain([i.scale])
                .chain(i.rotation)
                .chain(i.tint)
        })
        .map(f32::to_bits)
        .collect();
    let quads = (0..field.capacity())
        .flat_map(|i| {
            let (c, p, h) = (
                field.petals.cursor(i),
                field.petals.placement(i),
                field.petals.hold(i),
            );
            [c.t, c.rate, c.size, f32::from_bits(c.clip)]
                .into_iter()
                .chain(p.base.to_array())
                .chain([p.yaw_sin_half, p.yaw_cos_half, p.timer])
                .chain(h.velocity.to_array())
                .chain(h.tilt)
        })
        .map(f32::to_bits)
        .collect();
    (field.phases.clone(), instances, quads)
}

#[test]
fn the_fast_kernel_is_the_scalar_one_to_the_bit_on_any_thread_count() {
    let mut spec = Vec::new();
    let mut seen = Seen::default();
    let mut last: Vec<Life> = Vec::new();
    let mut nonfinite = 0;
    run(Kernel::Scalar, 1, |_, f| {
        let now = f.phases.clone();
        for (i, p) in now.iter().enumerate() {
            let before = last.get(i).copied().unwrap_or(Life::Free);
            match (before, *p) {
                (Life::Falling, Life::Resting) => seen.landed += 1,
                (Life::Resting, Life::Falling) => seen.lifted += 1,
                (Life::Falling | Life::Resting, Life::Fading) => seen.faded += 1,
                (Life::Fading, Life::Free) => seen.freed += 1,
                _ => {}
            }
        }
        last = now;
        nonfinite = f.nonfinite_wind_samples();
        spec.push(state_bits(f));
    });
    // The comparison covers landings, pick-ups (and drops from the moving ball), fades,
    // frees and the non-finite wind samples.
    assert!(
        seen.landed > 1000 && seen.lifted > 20 && seen.faded > 1000 && seen.freed > 1000,
        "{seen:?}"
    );
    assert!(nonfinite > 0);
    for threads in [1, 2, 4] {
        run(Kernel::Fast, threads, |frame, f| {
            let (phases, instances, quads) = state_bits(f);
            let (p, i, q) = &spec[frame];
            assert!(
                phases == *p,
                "{threads} threads, frame {frame}: phases differ"
            );
            assert!(
                instances == *i,
                "{threads} threads, frame {frame}: instances differ"
            );
            assert!(
                quads == *q,
                "{threads} threads, frame {frame}: petal state differs"
            );
            if frame == spec.len() - 1 {
                assert_eq!(f.nonfinite_wind_samples(), nonfinite);
            }
        });
    }
}

/// The checksum the frame benchmark's profile mode prints (`FREEFALL_PROFILE=plane`):
/// 20 000 petals in the default configuration in the bench's 256² wind plane, after its
/// warm-up and 10 frames of 1/60 s. A change of any output bit changes it; a change of the
/// synthesis that is meant to change the output re-pins it.
#[test]
fn the_default_field_gives_the_pinned_output() {
    let wind = Arc::new(
        WindField::generate(&WindFieldConfig {
            layout: FieldLayout::Plane,
            size: 256,
            spacing: 1.0,
            mean_speed: 4.0,
            reference_height: 2.0,
            roughness: Terrain::DwOpenGrass.roughness(),
            seed: 3,
            ..WindFieldConfig::default()
        })
        .unwrap(),
    );
    let n = 20_000;
    let area = EmitterArea::Box {
        min: Vec3::new(-20.0, 5.0, -20.0),
        max: Vec3::new(20.0, 25.0, 20.0),
    };
    let mut petals = EmitterConfig::new(area, 1e9, n, MotionLibrary::DEMO_PETAL);
    petals.mix = vec![
        (MotionLibrary::DEMO_PETAL, 3.0),
        (MotionLibrary::DEMO_CONFETTI, 1.0),
    ];
    let mut config = FieldConfig::new(1, vec![petals]);
    config.orientation_noise.reference_speed = wind.gust_rms() as f32;
    let mut field = PetalField::new(config, MotionLibrary::demo(32, 1))
        .unwrap()
        .with_wind(Arc::clone(&wind));
    for _ in 0..80 {
        field.step(0.25).unwrap();
    }
    for _ in 0..20 {
        field.step(1.0 / 60.0).unwrap();
    }
    let mut sum = 0u64;
    for inst in field.instances() {
        for v in inst.position.iter().chain(&inst.rotation) {
            sum = sum.wrapping_mul(31).wrapping_add(v.to_bits() as u64);
        }
    }
    assert_eq!((field.alive(), field.airborne()), (19_181, 17_845));
    assert_eq!(sum, 0x803b_ab5e_d3ed_a019, "checksum {sum:016x}");
}
