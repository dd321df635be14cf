//! The game-facing runtime through the facade: time semantics, per-petal control,
//! queries, reconfiguration and snapshots.

use freefall::core::bytemuck;
use freefall::core::glam::Vec3;
use freefall::core::runtime::{
    Burst, EmitterArea, EmitterConfig, EmitterId, FieldConfig, Instance, MotionLibrary, PetalField,
    Phase, Removal, RuntimeError, SlotId, TimeStepping,
};
use freefall::core::wind::{SineGusts, StillAir, UniformWind, WindSample, WindSource};

use crate::fixtures::two_emitters;

const H: f32 = 1.0 / 60.0;

/// The shared two-emitter field (a box of petals in slots 0..2000, a disk of petals and
/// confetti in slots 2000..3000) with half-second rest and fade.
fn config(seed: u64) -> FieldConfig {
    let mut cfg = two_emitters(seed);
    cfg.rest_duration = 0.5;
    cfg.fade_duration = 0.5;
    cfg
}

fn gusts() -> SineGusts {
    SineGusts {
        mean: Vec3::new(3.0, 0.2, -1.0),
        amplitude: 2.0,
        wavelength: 5.0,
    }
}

fn field(cfg: FieldConfig) -> PetalField {
    PetalField::new(cfg, MotionLibrary::demo(8, 3))
        .unwrap()
        .with_wind(gusts())
}

/// The exact bytes of every instance.
fn bits(field: &PetalField) -> Vec<u8> {
    bytemuck::cast_slice::<Instance, u8>(field.instances()).to_vec()
}

/// Index of the first differing 48-byte record, for failure messages.
fn first_difference(a: &[u8], b: &[u8]) -> Option<usize> {
    a.chunks(48).zip(b.chunks(48)).position(|(x, y)| x != y)
}

#[test]
fn zero_dt_is_a_pause_and_bad_dts_are_errors() {
    let mut f = field(config(1));
    for _ in 0..30 {
        f.step(H).unwrap();
    }
    let (before, time, pending) = (bits(&f), f.time(), f.pending_time());
    for _ in 0..100 {
        f.step(0.0).unwrap();
    }
    assert_eq!(before, bits(&f));
    assert_eq!((time, pending), (f.time(), f.pending_time()));
    for dt in [-H, -1e-30, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert!(matches!(f.step(dt), Err(RuntimeError::InvalidTimeStep(_))));
    }
    assert_eq!(before, bits(&f));
}

#[test]
fn fixed_stepping_does_not_depend_on_how_frames_slice_time() {
    // A game at 60 fps and one at 30 fps: 600 frames of 1/60 s against 300 of 1/30 s.
    let run = |stepping, max_substep, frames: usize, dt: f32| {
        let mut cfg = config(4);
        cfg.stepping = stepping;
        cfg.max_substep = max_substep;
        let mut f = field(cfg);
        for _ in 0..frames {
            f.step(dt).unwrap();
        }
        f
    };
    let a = run(TimeStepping::Fixed, H, 600, 1.0 / 60.0);
    let b = run(TimeStepping::Fixed, H, 300, 1.0 / 30.0);
    assert_eq!(a.time(), b.time());
    let (ba, bb) = (bits(&a), bits(&b));
    assert!(ba == bb, "record {:?} differs", first_difference(&ba, &bb));
    assert!(
        a.alive() > 1000,
        "the run must be busy, alive {}",
        a.alive()
    );

    // The same frames sliced per frame (sub-steps of up to 1/30 s, as before the fixed
    // step) do differ: the comparison above can fail.
    let c = run(TimeStepping::PerFrame, 1.0 / 30.0, 600, 1.0 / 60.0);
    let d = run(TimeStepping::PerFrame, 1.0 / 30.0, 300, 1.0 / 30.0);
    assert_ne!(bits(&c), bits(&d));

    // Ragged frames (a 144 Hz stretch, hitches, sub-step-sized slivers): the state equals
    // that of a field stepped exactly once per sub-step as often.
    let mut ragged = field(config(4));
    let mut k: u32 = 9;
    for frame in 0..900 {
        k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let dt = match frame % 5 {
            0 => 1.0 / 144.0,
            1 => 0.1 * (k >> 8) as f32 / (1u32 << 24) as f32,
            2 => 1e-4,
            _ => 1.0 / 50.0,
        };
        ragged.step(dt).unwrap();
    }
    let substeps = (ragged.time() / f64::from(H)).round() as usize;
    assert!(ragged.pending_time() < f64::from(H));
    let regular = run(TimeStepping::Fixed, H, substeps, H);
    assert_eq!(ragged.time(), regular.time());
    let (br, bg) = (bits(&ragged), bits(&regular));
    assert!(br == bg, "record {:?} differs", first_difference(&br, &bg));
}

#[test]
fn fixed_stepping_replays_the_old_per_frame_split_at_60_fps_and_in_long_frames() {
    // The pattern of a renderer that prewarms in 0.5 s frames and then runs at 60 fps: the
    // default (fixed 1/60 s sub-steps) must give the very bits of the old default (each frame
    // split into sub-steps of at most 1/30 s), so scenes and reference images made before the
    // fixed step are unchanged.
    let run = |stepping, max_substep| {
        let mut cfg = config(14);
        cfg.stepping = stepping;
        cfg.max_substep = max_substep;
        let mut f = field(cfg);
        for _ in 0..20 {
            f.step(0.5).unwrap();
        }
        for _ in 0..120 {
            f.step(1.0 / 60.0).unwrap();
        }
        f
    };
    let fixed = run(TimeStepping::Fixed, H);
    let old = run(TimeStepping::PerFrame, 1.0 / 30.0);
    assert_eq!(fixed.time(), old.time());
    assert_eq!(fixed.pending_time(), 0.0);
    let (bf, bo) = (bits(&fixed), bits(&old));
    assert!(bf == bo, "record {:?} differs", first_difference(&bf, &bo));
}

#[test]
fn fixed_stepping_keeps_the_remainder_and_catches_up_after_a_stall() {
    let mut f = field(config(2));
    f.step(0.5 * H).unwrap();
    assert_eq!(f.time(), 0.0, "half a sub-step runs nothing yet");
    assert_eq!(f.alive(), 0);
    f.step(0.5 * H).unwrap();
    assert_eq!(f.time(), f64::from(H));
    assert!(f.alive() > 0);
    // A 10 s stall: 8 long sub-steps covering all of it, nothing left pending.
    let before = f.time();
    f.step(10.0).unwrap();
    assert!((f.time() - before - 10.0).abs() < 1e-5, "time {}", f.time());
    assert_eq!(f.pending_time(), 0.0);
}

#[test]
fn bursts_release_exactly_the_count_asked_for_budget_permitting() {
    let mut cfg = config(3);
    cfg.emitters[0].spawn_rate = 0.0;
    cfg.emitters[1].spawn_rate = 0.0;
    let mut f = field(cfg);
    let tree = Vec3::new(10.0, 3.0, -4.0);
    assert_eq!(
        f.burst(EmitterId::new(0), &Burst::at_point(tree, 500))
            .unwrap(),
        500
    );
    assert_eq!(f.alive(), 500);
    assert_eq!(f.airborne(), 500);
    // Every burst petal is in emitter 0's slots and appears at the point.
    let slots = f.emitter_slots(EmitterId::new(0)).unwrap();
    for (slot, position) in f.airborne_petals() {
        assert!(slots.contains(&slot.index()));
        assert_eq!(position, tree);
    }
    // The budget caps what is released, and says so.
    assert_eq!(
        f.burst(EmitterId::new(0), &Burst::at_point(tree, 2000))
            .unwrap(),
        1500
    );
    assert_eq!(
        f.burst(EmitterId::new(0), &Burst::at_point(tree, 1))
            .unwrap(),
        0
    );
    assert_eq!(f.alive(), 2000);
    // Emitter 1 is unaffected; a kind override holds for every petal of a burst.
    let area = EmitterArea::Box {
        min: Vec3::new(0.0, 1.0, 0.0),
        max: Vec3::new(1.0, 2.0, 1.0),
    };
    let confetti = Burst::in_area(area, 300).with_kind(MotionLibrary::DEMO_CONFETTI);
    assert_eq!(f.burst(EmitterId::new(1), &confetti).unwrap(), 300);
    for slot in f.emitter_slots(EmitterId::new(1)).unwrap() {
        if let Some(p) = f.petal(SlotId::new(slot)).unwrap() {
            assert_eq!(
                (p.kind, p.emitter),
                (MotionLibrary::DEMO_CONFETTI, EmitterId::new(1))
            );
            assert!((0.0..=1.0).contains(&p.position.x) && (1.0..=2.0).contains(&p.position.y));
        }
    }
    // Bad bursts are typed errors and change nothing.
    let before = bits(&f);
    let below = Burst::at_point(Vec3::new(0.0, -1.0, 0.0), 5);
    assert!(matches!(
        f.burst(EmitterId::new(1), &below),
        Err(RuntimeError::EmitterBelowGround { .. })
    ));
    let nan = Burst::at_point(tree, 5).with_velocity(Vec3::NAN);
    assert!(matches!(
        f.burst(EmitterId::new(1), &nan),
        Err(RuntimeError::InvalidParameter(_))
    ));
    let foreign = crate::fixtures::kind_unknown_to_the_demo();
    let unknown = Burst::at_point(tree, 5).with_kind(foreign);
    assert_eq!(
        f.burst(EmitterId::new(1), &unknown),
        Err(RuntimeError::UnknownKind(foreign))
    );
    assert_eq!(
        f.burst(EmitterId::new(7), &Burst::at_point(tree, 5)),
        Err(RuntimeError::UnknownEmitter(EmitterId::new(7)))
    );
    assert_eq!(before, bits(&f));
}

#[test]
fn a_thrown_burst_travels_velocity_times_the_relaxation_time_further() {
    // Still air, no tilt, released 50 m up so nothing lands in 2 s: the only difference
    // between the two fields is the throw.
    let area = EmitterArea::Disk {
        center: Vec3::new(0.0, 50.0, 0.0),
        radius: 0.0,
    };
    let mut cfg = FieldConfig::new(
        6,
        vec![EmitterConfig::new(
            area,
            0.0,
            200,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.orientation_noise.max_angle = 0.0;
    let make = || {
        PetalField::new(cfg.clone(), MotionLibrary::demo(8, 3))
            .unwrap()
            .with_wind(StillAir)
    };
    let (mut still, mut thrown) = (make(), make());
    let v = Vec3::new(4.0, 0.0, 3.0); // 5 m/s sideways
    let point = Vec3::new(0.0, 50.0, 0.0);
    still
        .burst(EmitterId::new(0), &Burst::at_point(point, 200))
        .unwrap();
    thrown
        .burst(
            EmitterId::new(0),
            &Burst::at_point(point, 200).with_velocity(v),
        )
        .unwrap();
    let t = 2.0;
    for _ in 0..120 {
        still.step(H).unwrap();
        thrown.step(H).unwrap();
    }
    for ((a, b), slot) in still.instances().iter().zip(thrown.instances()).zip(0..) {
        let (pa, pb) = (Vec3::from_array(a.position), Vec3::from_array(b.position));
        // Linear drag with terminal speed U: τ = U/g, extra travel v τ (1 − e^(−t/τ)).
        // U from the unthrown twin's own descent over the 2 s (a steady descent plus a
        // centimetre of flutter, so within a few per cent).
        let descent = (50.0 - pa.y) / t;
        let tau = descent / 9.806_65;
        let expected = v * tau * (1.0 - (-t / tau).exp());
        let extra = pb - pa;
        assert_eq!(
            extra.y, 0.0,
            "slot {slot}: a sideways throw changes no height"
        );
        assert!(
            (extra - expected).length() < 0.05 * expected.length(),
            "slot {slot}: extra travel {extra}, expected {expected}"
        );
    }
}

#[test]
fn kill_removes_one_petal_at_once_or_after_its_fade() {
    let mut cfg = config(5);
    cfg.emitters[0].spawn_rate = 0.0;
    cfg.emitters[1].spawn_rate = 0.0;
    cfg.fade_duration = 0.5;
    let mut f = field(cfg);
    f.burst(
        EmitterId::new(0),
        &Burst::at_point(Vec3::new(0.0, 5.0, 0.0), 10),
    )
    .unwrap();
    f.step(H).unwrap();
    let live: Vec<SlotId> = f.airborne_petals().map(|(s, _)| s).collect();
    assert_eq!(live.len(), 10);

    assert!(f.kill(live[0], Removal::Immediate).unwrap());
    assert_eq!(f.phase(live[0]).unwrap(), Phase::Free);
    assert_eq!(f.instances()[live[0].index()].scale, 0.0);
    assert_eq!(f.alive(), 9);
    assert!(
        !f.kill(live[0], Removal::Immediate).unwrap(),
        "already free"
    );

    assert!(f.kill(live[1], Removal::Fade).unwrap());
    assert_eq!(f.phase(live[1]).unwrap(), Phase::Fading);
    let frozen = f.instances()[live[1].index()].position;
    let mut alpha = 1.0;
    let mut steps = 0;
    while f.phase(live[1]).unwrap() == Phase::Fading {
        f.step(H).unwrap();
        steps += 1;
        let inst = f.instances()[live[1].index()];
        if f.phase(live[1]).unwrap() == Phase::Fading {
            assert!(inst.tint[3] < alpha, "alpha must fall while fading");
            assert_eq!(inst.position, frozen, "a fading petal stays where it is");
            alpha = inst.tint[3];
        }
        assert!(steps <= 31);
    }
    // 0.5 s of fade = 30 sub-steps (give or take the f32 sum of the timer).
    assert!((29..=31).contains(&steps), "faded in {steps} sub-steps");
    assert_eq!(f.phase(live[1]).unwrap(), Phase::Free);
    assert_eq!(f.instances()[live[1].index()].scale, 0.0);
    assert_eq!(f.alive(), 8);
    assert_eq!(
        f.kill(SlotId::new(3000), Removal::Fade),
        Err(RuntimeError::UnknownSlot {
            slot: SlotId::new(3000),
            capacity: 3000
        })
    );
    // The freed slots are reused.
    assert_eq!(
        f.burst(EmitterId::new(0), &Burst::at_point(Vec3::ONE, 1992))
            .unwrap(),
        1992
    );
}

#[test]
fn slot_queries_report_phase_emitter_kind_and_age() {
    let mut f = field(config(8));
    assert_eq!(f.emitter_slots(EmitterId::new(0)).unwrap(), 0..2000);
    assert_eq!(f.emitter_slots(EmitterId::new(1)).unwrap(), 2000..3000);
    assert_eq!(f.emitter_of(SlotId::new(1999)).unwrap(), EmitterId::new(0));
    assert_eq!(f.emitter_of(SlotId::new(2000)).unwrap(), EmitterId::new(1));
    assert_eq!(f.slot_kinds().len(), f.capacity());
    let demo = f.motions().kinds();
    assert!((demo[0].aspect() - 2.0 / 3.0).abs() < 1e-6);
    assert!((demo[1].aspect() - 2.0 / 3.0).abs() < 1e-6);

    let mut seen = [0usize; 4];
    for _ in 0..240 {
        f.step(H).unwrap();
        for slot in (0..f.capacity()).step_by(7) {
            let phase = f.phase(SlotId::new(slot)).unwrap();
            seen[phase as usize] += 1;
            match f.petal(SlotId::new(slot)).unwrap() {
                None => assert_eq!(phase, Phase::Free),
                Some(p) => {
                    assert_eq!(p.phase, phase);
                    assert_eq!(p.emitter, EmitterId::new(usize::from(slot >= 2000)));
                    assert_eq!(p.kind.index(), f.slot_kinds()[slot] as usize);
                    assert!(p.age >= 0.0 && p.age <= f.time());
                    assert_eq!(p.position, Vec3::from_array(f.instances()[slot].position));
                    if p.phase == Phase::Resting {
                        assert_eq!(p.position.y, 0.0);
                    }
                    // Emitter 0 releases only petals (kind 0).
                    if p.emitter == EmitterId::new(0) {
                        assert_eq!(p.kind, MotionLibrary::DEMO_PETAL);
                    }
                }
            }
        }
    }
    assert!(seen.iter().all(|&n| n > 0), "every phase seen: {seen:?}");
    // The 1 : 3 petal/confetti mix of emitter 1.
    let live: Vec<usize> = f
        .emitter_slots(EmitterId::new(1))
        .unwrap()
        .filter(|&s| f.phase(SlotId::new(s)).unwrap() != Phase::Free)
        .map(|s| f.slot_kinds()[s] as usize)
        .collect();
    let confetti = live.iter().filter(|&&p| p == 1).count() as f64 / live.len() as f64;
    assert!((confetti - 0.75).abs() < 0.06, "confetti share {confetti}");

    // Age: a burst petal is as old as the sub-steps since its release.
    let mut cfg = config(8);
    cfg.emitters[0].spawn_rate = 0.0;
    let mut g = field(cfg);
    for _ in 0..10 {
        g.step(H).unwrap();
    }
    assert_eq!(g.phase(SlotId::new(0)).unwrap(), Phase::Free);
    g.burst(
        EmitterId::new(0),
        &Burst::at_point(Vec3::new(0.0, 9.0, 0.0), 1),
    )
    .unwrap();
    let released = g.time();
    for _ in 0..30 {
        g.step(H).unwrap();
    }
    let age = g
        .petal(SlotId::new(0))
        .unwrap()
        .expect("burst petal in slot 0")
        .age;
    assert_eq!(age, g.time() - released);
    assert!((age - 0.5).abs() < 1e-5, "age {age}");
    assert!(matches!(
        g.phase(SlotId::new(3000)),
        Err(RuntimeError::UnknownSlot { .. })
    ));
}

#[test]
fn nearest_airborne_petal_matches_a_brute_force_search() {
    let mut f = field(config(9));
    for _ in 0..90 {
        f.step(H).unwrap();
    }
    let airborne: Vec<(SlotId, Vec3)> = f.airborne_petals().collect();
    assert_eq!(airborne.len(), f.airborne());
    for (k, probe) in [
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::new(5.0, 2.0, 1.0),
        Vec3::new(40.0, 2.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        for radius in [0.05, 0.5, 3.0] {
            let expected = airborne
                .iter()
                .filter(|(_, p)| p.distance(probe) <= radius)
                .min_by(|a, b| a.1.distance(probe).total_cmp(&b.1.distance(probe)))
                .copied();
            let got = f.nearest_airborne(probe, radius).unwrap();
            assert_eq!(
                got.map(|g| g.1.distance(probe)),
                expected.map(|e| e.1.distance(probe)),
                "probe {k}, radius {radius}"
            );
            if let Some((slot, position)) = got {
                assert_eq!(f.phase(slot).unwrap(), Phase::Falling);
                assert_eq!(
                    position,
                    Vec3::from_array(f.instances()[slot.index()].position)
                );
            }
        }
    }
    // Far from every petal: none.
    assert_eq!(
        f.nearest_airborne(Vec3::new(0.0, 500.0, 0.0), 1.0).unwrap(),
        None
    );
    assert!(f.nearest_airborne(Vec3::ZERO, -1.0).is_err());
    assert!(f.nearest_airborne(Vec3::NAN, 1.0).is_err());
}

#[test]
fn reconfiguring_keeps_live_petals() {
    let mut f = field(config(10));
    for _ in 0..60 {
        f.step(H).unwrap();
    }
    // Move emitter 0 far away: old petals stay, new ones appear in the new box.
    let before = bits(&f);
    let far = EmitterArea::Box {
        min: Vec3::new(100.0, 3.0, 100.0),
        max: Vec3::new(101.0, 4.0, 101.0),
    };
    f.set_area(EmitterId::new(0), far).unwrap();
    assert_eq!(before, bits(&f), "moving an area moves no petal");
    let old: Vec<SlotId> = f.airborne_petals().map(|(s, _)| s).collect();
    let time = f.time();
    f.step(H).unwrap();
    let fresh: Vec<Vec3> = (0..2000)
        .filter_map(|s| f.petal(SlotId::new(s)).unwrap())
        .filter(|p| p.age < f.time() - time + 1e-9)
        .map(|p| p.position)
        .collect();
    assert!(
        fresh.len() >= 10,
        "{} petals released since the move",
        fresh.len()
    );
    assert!(
        fresh.iter().all(|p| p.x > 95.0 && p.z > 95.0),
        "petals released after the move start in the new area"
    );
    assert_eq!(f.config().emitters[0].area, far);
    assert!(old.iter().all(|&s| f.phase(s).unwrap() != Phase::Free));

    // A soft cap holds steady spawning under it (a fresh field: nothing alive yet).
    let live1 = |f: &PetalField| {
        f.emitter_slots(EmitterId::new(1))
            .unwrap()
            .filter(|&s| f.phase(SlotId::new(s)).unwrap() != Phase::Free)
            .count()
    };
    let mut g = field(config(10));
    g.set_soft_cap(EmitterId::new(1), Some(150)).unwrap();
    g.set_spawn_rate(EmitterId::new(1), 5000.0).unwrap();
    for _ in 0..200 {
        g.step(H).unwrap();
        assert!(live1(&g) <= 150, "{} alive over the soft cap", live1(&g));
    }
    assert!(live1(&g) >= 140, "the cap is reached: {}", live1(&g));
    // A burst may go past it; lifting it lets steady spawning fill the budget.
    let at = Vec3::new(5.0, 4.0, 0.0);
    assert_eq!(
        g.burst(EmitterId::new(1), &Burst::at_point(at, 100))
            .unwrap(),
        100
    );
    assert!(live1(&g) > 150);
    g.set_soft_cap(EmitterId::new(1), None).unwrap();
    for _ in 0..30 {
        g.step(H).unwrap();
    }
    assert!(live1(&g) > 900, "uncapped: {}", live1(&g));
    assert!(matches!(
        g.set_soft_cap(EmitterId::new(1), Some(1001)),
        Err(RuntimeError::InvalidSoftCap { .. })
    ));

    // Grow emitter 0: every petal keeps its state; emitter 1's slots move up by 500.
    let instances = f.instances().to_vec();
    let kinds = f.slot_kinds().to_vec();
    let time = f.time();
    f.grow_budget(EmitterId::new(0), 2500).unwrap();
    assert_eq!(f.capacity(), 3500);
    assert_eq!(f.emitter_slots(EmitterId::new(1)).unwrap(), 2500..3500);
    assert_eq!(f.time(), time);
    assert_eq!(&f.instances()[..2000], &instances[..2000]);
    assert_eq!(&f.instances()[2500..], &instances[2000..]);
    assert_eq!(&f.slot_kinds()[2500..], &kinds[2000..]);
    assert!(f.instances()[2000..2500].iter().all(|i| i.scale == 0.0));
    assert!(matches!(
        f.grow_budget(EmitterId::new(0), 10),
        Err(RuntimeError::BudgetShrink { .. })
    ));
    let added = f
        .add_emitter(EmitterConfig::new(
            far,
            100.0,
            50,
            MotionLibrary::DEMO_CONFETTI,
        ))
        .unwrap();
    assert_eq!(f.emitter_slots(added).unwrap(), 3500..3550);
    for _ in 0..60 {
        f.step(H).unwrap();
    }
    assert!(f
        .emitter_slots(added)
        .unwrap()
        .any(|s| f.phase(SlotId::new(s)).unwrap() != Phase::Free));
    assert!(f
        .instances()
        .iter()
        .all(|i| i.position.iter().all(|x| x.is_finite())));

    // The wind reads back as what was set.
    f.set_wind(UniformWind {
        velocity: Vec3::new(1.0, 2.0, 3.0),
    });
    let mut out = [WindSample::default(); 1];
    f.wind().sample(&[Vec3::ONE], f.time(), &mut out);
    assert_eq!(out[0].velocity, Vec3::new(1.0, 2.0, 3.0));
}

/// A fixed script of frames with bursts and kills, the same for every run.
fn scripted(f: &mut PetalField, frames: std::ops::Range<usize>) {
    for frame in frames {
        if frame % 37 == 0 {
            let at = Vec3::new((frame % 5) as f32, 4.0, 1.0);
            f.burst(
                EmitterId::new(0),
                &Burst::at_point(at, 40).with_velocity(Vec3::new(2.0, 1.0, 0.0)),
            )
            .unwrap();
        }
        if frame % 11 == 0 {
            if let Some((slot, _)) = f.nearest_airborne(Vec3::new(0.0, 3.0, 0.0), 2.0).unwrap() {
                let how = if frame % 22 == 0 {
                    Removal::Fade
                } else {
                    Removal::Immediate
                };
                f.kill(slot, how).unwrap();
            }
        }
        f.step(1.0 / 60.0 + (frame % 3) as f32 * 0.004).unwrap();
    }
}

#[test]
fn a_clone_is_a_snapshot_that_replays_bit_for_bit() {
    let mut f = field(config(12));
    scripted(&mut f, 0..100);
    let snapshot = f.clone();
    assert!(
        std::sync::Arc::ptr_eq(f.wind(), snapshot.wind()),
        "wind is shared"
    );
    scripted(&mut f, 100..300);
    let mut replay = snapshot.clone();
    scripted(&mut replay, 100..300);
    assert_eq!(bits(&f), bits(&replay));
    assert_eq!(f.time(), replay.time());
    // Rewind the original in place and play a different future, then the same again.
    f.clone_from(&snapshot);
    assert_eq!(bits(&f), bits(&snapshot));
    scripted(&mut f, 100..300);
    assert_eq!(bits(&f), bits(&replay));
    // The snapshot itself did not move.
    assert_ne!(bits(&snapshot), bits(&replay));
}

#[test]
fn bursts_and_kills_are_bit_identical_on_one_and_two_threads() {
    let run_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut cfg = config(13);
        cfg.emitters[0].budget = 12_000; // several rayon chunks
        cfg.emitters[0].spawn_rate = 20_000.0;
        let mut f = field(cfg);
        pool.install(|| scripted(&mut f, 0..240));
        bits(&f)
    };
    assert!(run_on(1) == run_on(2));
}
