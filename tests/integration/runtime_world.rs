//! The world around the petals: landing on a heightfield, resting on and sliding
//! off colliders, never inside one, pick-up by strong wind, and each fluid's own wind.

use std::collections::HashMap;
use std::sync::Arc;

use freefall::core::glam::{Quat, Vec2, Vec3};
use freefall::core::runtime::{
    Burst, EmitterArea, EmitterConfig, EmitterId, FieldConfig, MotionLibrary, PetalField, Phase,
    RuntimeError, SlotId,
};
use freefall::core::wind::{
    LocalSource, LocalWind, Medium, RadialBlast, SineGusts, StillAir, UniformWind,
};
use freefall::core::world::{Collider, FlatGround, Ground, Heightfield, SlopedGround};
use freefall_core::test_support::assert_close;

/// Rolling hills: 41 × 41 samples 0.25 m apart over [−5, 5]², heights 0–0.6 m.
fn hills() -> Heightfield {
    let n = 41;
    let heights: Vec<f32> = (0..n * n)
        .map(|k| {
            let (x, z) = ((k % n) as f32 * 0.25 - 5.0, (k / n) as f32 * 0.25 - 5.0);
            0.3 + 0.2 * (1.3 * x).sin() * (0.9 * z).cos() + 0.1 * (0.7 * x + 0.4 * z).cos()
        })
        .collect();
    Heightfield::new(Vec2::new(-5.0, -5.0), 0.25, n, n, &heights).unwrap()
}

fn disk(y: f32, radius: f32) -> EmitterArea {
    EmitterArea::Disk {
        center: Vec3::new(0.0, y, 0.0),
        radius,
    }
}

/// The up axis of a resting petal and its angle to `normal`.
fn tilt_from(rotation: [f32; 4], normal: Vec3) -> f32 {
    (Quat::from_array(rotation) * Vec3::Y).angle_between(normal)
}

/// Every resting petal lies on `ground` (within 1 mm) with its up axis along the normal
/// (within 0.25°); returns how many were checked.
fn check_resting_on(field: &PetalField, ground: &dyn Ground) -> usize {
    let mut checked = 0;
    for slot in 0..field.capacity() {
        if field.phase(SlotId::new(slot)).unwrap() != Phase::Resting {
            continue;
        }
        let i = field.instances()[slot];
        let xz = Vec2::new(i.position[0], i.position[2]);
        assert_close!(i.position[1], ground.height(xz), abs = 1e-3);
        let angle = tilt_from(i.rotation, ground.normal(xz));
        assert!(angle < 0.25f32.to_radians(), "slot {slot}: {angle} rad");
        checked += 1;
    }
    checked
}

#[test]
fn petals_land_on_a_heightfield_and_a_slope_and_lie_along_the_normal() {
    let grounds: [Arc<dyn Ground>; 2] = [
        Arc::new(hills()),
        Arc::new(SlopedGround::rising(Vec3::ZERO, Vec2::new(1.0, 0.5), 0.35).unwrap()),
    ];
    for ground in grounds {
        let mut cfg = FieldConfig::new(
            5,
            vec![EmitterConfig::new(
                disk(3.0, 2.0),
                400.0,
                2000,
                MotionLibrary::DEMO_PETAL,
            )],
        );
        cfg.rest_duration = 5.0;
        let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 2))
            .unwrap()
            .with_wind(UniformWind {
                velocity: Vec3::new(0.4, 0.0, 0.2),
            });
        field.set_shared_ground(ground.clone()).unwrap();
        let mut checked = 0;
        for frame in 0..360 {
            field.step(1.0 / 60.0).unwrap();
            if frame % 30 == 29 {
                checked += check_resting_on(&field, &*ground);
            }
        }
        assert!(checked > 1000, "{checked} resting petals checked");
        // And nobody is below the surface.
        for i in field.instances().iter().filter(|i| i.scale > 0.0) {
            let xz = Vec2::new(i.position[0], i.position[2]);
            assert!(i.position[1] >= ground.height(xz) - 1e-4);
        }
    }
}

#[test]
fn emitters_below_the_ground_are_refused() {
    let cfg = FieldConfig::new(
        1,
        vec![EmitterConfig::new(
            disk(0.5, 3.0),
            10.0,
            10,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    let field = PetalField::new(cfg, MotionLibrary::demo(4, 1)).unwrap();
    // The hills reach 0.6 m: a disk at 0.5 m cuts them.
    let err = field.with_ground(hills()).unwrap_err();
    assert!(
        matches!(
            err,
            RuntimeError::EmitterBelowGround { emitter, .. } if emitter == EmitterId::new(0)
        ),
        "{err}"
    );
    // Below a flat ground too, and the field keeps its ground after a refusal.
    let cfg = FieldConfig::new(
        1,
        vec![EmitterConfig::new(
            disk(2.0, 1.0),
            10.0,
            10,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    let mut field = PetalField::new(cfg, MotionLibrary::demo(4, 1))
        .unwrap()
        .with_ground(FlatGround::new(-1.0).unwrap())
        .unwrap();
    assert!(field.set_ground(FlatGround::new(2.5).unwrap()).is_err());
    assert_eq!(field.ground().flat_height(), Some(-1.0));
    // Below y = 0 is fine over a ground at −1 m, below it is not: areas, bursts, emitters.
    field.set_area(EmitterId::new(0), disk(-0.5, 1.0)).unwrap();
    assert!(matches!(
        field.set_area(EmitterId::new(0), disk(-1.5, 1.0)),
        Err(RuntimeError::EmitterBelowGround { .. })
    ));
    assert!(matches!(
        field.burst(
            EmitterId::new(0),
            &Burst::at_point(Vec3::new(0.0, -2.0, 0.0), 3)
        ),
        Err(RuntimeError::EmitterBelowGround { .. })
    ));
    let low = EmitterConfig::new(disk(-3.0, 1.0), 1.0, 4, MotionLibrary::DEMO_PETAL);
    assert!(matches!(
        field.add_emitter(low),
        Err(RuntimeError::EmitterBelowGround { emitter, .. }) if emitter == EmitterId::new(1)
    ));
    assert_eq!(field.emitter_count(), 1);
}

/// A table, a ball, a capsule (a fallen log), a tilted roof and a ball that moves.
fn furniture() -> [Collider; 5] {
    [
        Collider::cuboid(Vec3::new(-1.5, 0.75, 0.0), Vec3::new(0.8, 0.03, 0.5)),
        Collider::Sphere {
            center: Vec3::new(2.2, 0.6, 0.6),
            radius: 0.6,
        },
        Collider::Capsule {
            a: Vec3::new(-1.0, 0.25, -1.6),
            b: Vec3::new(1.5, 0.25, -1.2),
            radius: 0.25,
        },
        Collider::Cuboid {
            center: Vec3::new(0.0, 1.4, 1.6),
            half_extents: Vec3::new(0.9, 0.05, 0.6),
            rotation: Quat::from_rotation_x(0.3),
        },
        moving_ball(0),
    ]
}

/// The moving ball at frame `frame`: it rolls to and fro across the pile at about 1 m/s,
/// clear of the other colliders (overlapping colliders can pinch a petal between them)
/// and of the ground.
fn moving_ball(frame: usize) -> Collider {
    let x = 2.0 * (frame as f32 * 0.009).sin();
    Collider::Sphere {
        center: Vec3::new(x, 0.36, -0.4),
        radius: 0.35,
    }
}

fn furnished_storm(budget: usize, seed: u64) -> PetalField {
    let area = EmitterArea::Box {
        min: Vec3::new(-2.5, 1.8, -2.2),
        max: Vec3::new(2.5, 3.0, 2.2),
    };
    let mut cfg = FieldConfig::new(
        seed,
        vec![EmitterConfig::new(
            area,
            budget as f32,
            budget,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.rest_duration = 1.5;
    cfg.fade_duration = 0.5;
    cfg.pickup_speed = Some(4.0);
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 3))
        .unwrap()
        .with_wind(SineGusts {
            mean: Vec3::new(1.5, 0.0, 0.5),
            amplitude: 2.0,
            wavelength: 4.0,
        });
    for c in furniture() {
        field.add_collider(c).unwrap();
    }
    field
}

fn step_storm(field: &mut PetalField, frame: usize) {
    let (handle, _) = field.colliders()[4];
    field.set_collider(handle, moving_ball(frame)).unwrap();
    field.step(1.0 / 60.0).unwrap();
}

#[test]
fn no_petal_is_ever_inside_a_collider_and_tops_hold_them() {
    let mut field = furnished_storm(3000, 11);
    let shapes = furniture();
    let (table_top, roof) = (0.78, shapes[3]);
    let mut on_table = 0;
    let mut on_roof = 0;
    let mut pushed_by_ball = 0;
    let mut max_inside = 0.0f32;
    for frame in 0..2400 {
        step_storm(&mut field, frame);
        let (_, ball) = field.colliders()[4];
        for (slot, i) in field.instances().iter().enumerate() {
            if i.scale == 0.0 {
                continue;
            }
            let p = Vec3::from_array(i.position);
            for (_, c) in field.colliders() {
                max_inside = max_inside.max(-c.signed_distance(p));
            }
            if frame % 60 == 0 && field.phase(SlotId::new(slot)).unwrap() == Phase::Resting {
                let up = Quat::from_array(i.rotation) * Vec3::Y;
                if (p.y - table_top).abs() < 1e-3 && (p.x + 1.5).abs() < 0.8 {
                    assert!(up.angle_between(Vec3::Y) < 1e-3);
                    on_table += 1;
                }
                if roof.signed_distance(p).abs() < 1e-3 {
                    // The roof's 17° is within the 34° that holds a petal.
                    assert!(up.angle_between(Quat::from_rotation_x(0.3) * Vec3::Y) < 1e-3);
                    on_roof += 1;
                }
                if ball.signed_distance(p).abs() < 1e-3 {
                    pushed_by_ball += 1;
                }
                // Nobody rests on a face steeper than the rest slope (the balls' sides, the
                // log's flanks, the table's edges): there they slide off.
                for (_, c) in field.colliders() {
                    if c.signed_distance(p).abs() < 1e-3 && p.y > 1e-3 {
                        let cos = field.config().max_rest_slope.cos();
                        assert!(up.y >= cos - 1e-4, "resting on a steep face: {up}");
                    }
                }
            }
        }
    }
    assert!(
        max_inside <= 0.0,
        "a petal was {max_inside} m inside a collider"
    );
    assert!(
        on_table > 20 && on_roof > 20,
        "{on_table} on the table, {on_roof} on the roof"
    );
    assert!(
        pushed_by_ball > 0,
        "the moving ball never met a resting petal"
    );
}

#[test]
fn colliders_are_added_moved_and_removed_through_handles() {
    let mut field = furnished_storm(100, 1);
    assert_eq!(field.colliders().len(), 5);
    assert_eq!(field.ground().flat_height(), Some(0.0));
    let (table, shape) = field.colliders()[0];
    let gone = field.remove_collider(table).unwrap();
    assert_eq!(gone, shape);
    assert_eq!(field.colliders().len(), 4);
    assert!(field.colliders().iter().all(|(h, _)| *h != table));
    assert_eq!(
        field.remove_collider(table),
        Err(RuntimeError::UnknownCollider(table))
    );
    assert!(matches!(
        field.set_collider(table, shape),
        Err(RuntimeError::UnknownCollider(_))
    ));
    let bad = Collider::Sphere {
        center: Vec3::ZERO,
        radius: -1.0,
    };
    assert!(matches!(
        field.add_collider(bad),
        Err(RuntimeError::World(_))
    ));
    let (ball, before) = field.colliders()[0];
    assert!(field.set_collider(ball, bad).is_err());
    assert_eq!(
        field.colliders()[0],
        (ball, before),
        "a refused move changes nothing"
    );
    // A new handle is never an old one.
    let again = field.add_collider(shape).unwrap();
    assert_ne!(again, table);
}

#[test]
fn the_world_gives_the_same_bits_on_one_and_two_threads() {
    let run_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        // 12 000 slots: three rayon chunks.
        let mut field = furnished_storm(12_000, 3).with_ground(hills()).unwrap();
        pool.install(|| {
            for frame in 0..240 {
                step_storm(&mut field, frame);
            }
        });
        field.instances().to_vec()
    };
    let (one, two) = (run_on(1), run_on(2));
    assert!(one == two, "1 vs 2 threads differ");
}

#[test]
fn a_strong_wind_picks_resting_petals_up_and_a_weaker_one_does_not() {
    let threshold = 3.0;
    let mut cfg = FieldConfig::new(
        2,
        vec![EmitterConfig::new(
            disk(1.0, 3.0),
            0.0,
            3000,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.rest_duration = 100.0;
    cfg.pickup_speed = Some(threshold);
    cfg.wind_refresh_interval = 1;
    let blast =
        Arc::new(RadialBlast::new(Vec3::new(0.0, 0.2, 0.0), 150.0, 0.5, f32::INFINITY).unwrap());
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 4))
        .unwrap()
        .with_wind(LocalWind::new(StillAir).with(blast.clone()));
    field
        .burst(EmitterId::new(0), &Burst::in_area(disk(1.0, 3.0), 3000))
        .unwrap();
    for _ in 0..180 {
        field.step(1.0 / 60.0).unwrap();
    }
    let resting: HashMap<usize, Vec3> = (0..field.capacity())
        .filter(|&s| field.phase(SlotId::new(s)).unwrap() == Phase::Resting)
        .map(|s| (s, Vec3::from_array(field.instances()[s].position)))
        .collect();
    assert!(resting.len() > 2500, "{} resting", resting.len());
    // Still air: nobody moves.
    field.step(1.0 / 60.0).unwrap();
    assert!(resting
        .keys()
        .all(|&s| field.phase(SlotId::new(s)).unwrap() == Phase::Resting));
    // The blast: lifted exactly where its speed exceeds the threshold (margins of ±5 %
    // leave out the petals the f32 sums could put either side).
    blast.trigger(field.time()).unwrap();
    let t = field.time();
    field.step(1.0 / 60.0).unwrap();
    let (mut lifted, mut stayed) = (0, 0);
    for (&slot, &p) in &resting {
        let speed = blast.velocity_at(p, t).length();
        let up = field.phase(SlotId::new(slot)).unwrap() == Phase::Falling;
        if speed > 1.05 * threshold {
            assert!(up, "slot {slot} at {speed} m/s stayed");
            lifted += 1;
        } else if speed < 0.95 * threshold {
            assert!(!up, "slot {slot} at {speed} m/s was lifted");
            stayed += 1;
        }
    }
    assert!(
        lifted > 100 && stayed > 100,
        "{lifted} lifted, {stayed} stayed"
    );
    // Lifted petals rise off the ground: the excess speed lifts them along the normal.
    let mut highest: HashMap<usize, f32> = HashMap::new();
    for _ in 0..20 {
        field.step(1.0 / 60.0).unwrap();
        for &s in resting.keys() {
            let y = field.instances()[s].position[1];
            let h = highest.entry(s).or_insert(y);
            *h = h.max(y);
        }
    }
    let high = highest.values().filter(|&&y| y > 0.05).count();
    assert!(high > lifted / 2, "{high} of {lifted} rose above 5 cm");
}

#[test]
fn a_water_kind_is_carried_by_the_current_not_by_the_air() {
    let mut motions = MotionLibrary::demo(8, 6);
    motions
        .set_medium(MotionLibrary::DEMO_CONFETTI, Medium::Water)
        .unwrap();
    assert_eq!(motions.kinds()[0].medium, Medium::Air);
    let emitters = vec![
        EmitterConfig::new(disk(8.0, 1.0), 0.0, 500, MotionLibrary::DEMO_PETAL),
        EmitterConfig::new(disk(8.0, 1.0), 0.0, 500, MotionLibrary::DEMO_CONFETTI),
    ];
    let run = |air: Vec3, current: Vec3| {
        let mut field = PetalField::new(FieldConfig::new(9, emitters.clone()), motions.clone())
            .unwrap()
            .with_wind(UniformWind { velocity: air })
            .with_current(UniformWind { velocity: current });
        for e in 0..2 {
            field
                .burst(EmitterId::new(e), &Burst::in_area(disk(8.0, 1.0), 500))
                .unwrap();
        }
        for _ in 0..60 {
            field.step(1.0 / 60.0).unwrap();
        }
        field.instances().to_vec()
    };
    let still = run(Vec3::ZERO, Vec3::ZERO);
    let windy = run(Vec3::new(5.0, 0.0, 0.0), Vec3::ZERO);
    let stream = run(Vec3::ZERO, Vec3::new(0.0, 0.0, 2.0));
    // The air's wind carries the air kind 5 m in 1 s and leaves the water kind untouched.
    for s in 0..500 {
        assert_close!(windy[s].position[0] - still[s].position[0], 5.0, abs = 1e-3);
    }
    assert!(
        windy[500..] == still[500..],
        "the air's wind moved the water kind"
    );
    // The current carries the water kind 2 m and leaves the air kind untouched.
    assert!(
        stream[..500] == still[..500],
        "the current moved the air kind"
    );
    for s in 500..1000 {
        assert_close!(
            stream[s].position[2] - still[s].position[2],
            2.0,
            abs = 1e-3
        );
    }
}

/// A resting petal's whole sheet lies above what it rests on, for every mesh the library
/// provides, drawn at the runtime's pose with no renderer lift: on hills and on a table top.
/// (A mesh centred on its mean height sinks a resting petal's middle 0.0225 lengths into the
/// surface, and a close-up shows it as a hollow ring.)
#[test]
fn resting_petals_lie_wholly_above_the_hills_and_the_table_top() {
    use freefall::core::runtime::{MeshOutline, PetalMesh};
    let hills = Arc::new(hills());
    let table = Collider::cuboid(Vec3::new(0.5, 1.2, 0.0), Vec3::new(0.6, 0.02, 0.4));
    let area = EmitterArea::Box {
        min: Vec3::new(-1.0, 2.5, -0.8),
        max: Vec3::new(1.5, 3.0, 0.8),
    };
    let mut cfg = FieldConfig::new(
        3,
        vec![EmitterConfig::new(
            area,
            600.0,
            1500,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.rest_duration = 10.0;
    let library = MotionLibrary::demo(8, 2);
    let kinds: Vec<f32> = library.kinds().iter().map(|k| k.aspect()).collect();
    let mut field = PetalField::new(cfg, library).unwrap();
    field.set_shared_ground(hills.clone()).unwrap();
    field.add_collider(table).unwrap();
    for _ in 0..300 {
        field.step(1.0 / 60.0).unwrap();
    }
    let (mut on_hills, mut on_table, mut lowest) = (0, 0, f32::MAX);
    for slot in 0..field.capacity() {
        if field.phase(SlotId::new(slot)).unwrap() != Phase::Resting {
            continue;
        }
        let pose = field.instances()[slot].to_transform();
        let aspect = kinds[field.slot_kinds()[slot] as usize];
        let on_top = table.signed_distance(pose.translation) < 1e-3;
        for outline in [
            MeshOutline::Disk,
            MeshOutline::Rectangle,
            MeshOutline::Ellipse,
        ] {
            for v in PetalMesh::build(outline, aspect).vertices {
                let p = pose.matrix().transform_point3(Vec3::from_array(v.position));
                // Height above the surface under the vertex.
                let above = if on_top {
                    table.signed_distance(p)
                } else {
                    p.y - hills.height(Vec2::new(p.x, p.z))
                };
                lowest = lowest.min(above);
                assert!(
                    above > 0.0,
                    "slot {slot} ({outline:?}, on the {}): a vertex {above} m above the surface",
                    if on_top { "table" } else { "hills" }
                );
            }
        }
        if on_top {
            on_table += 1;
        } else {
            on_hills += 1;
        }
    }
    assert!(
        on_hills > 100 && on_table > 50,
        "{on_hills} resting on the hills, {on_table} on the table"
    );
    assert!(
        lowest < 1e-3,
        "the sheets float {lowest} m above the surface"
    );
}

/// Petals thrown at a thin slab stop on it at any speed. Testing only the end of each
/// sub-step lets 58 of 500 through a 4 cm table top at 3 m/s, 397 at 10 m/s and all 500 at
/// 30 m/s, so the sub-step's motion is swept against the colliders.
#[test]
fn no_speed_carries_a_petal_through_a_thin_slab() {
    // A 1 cm slab, 3 × 3 m, its top at 1 m.
    let slab = Collider::cuboid(Vec3::new(0.0, 0.995, 0.0), Vec3::new(1.5, 0.005, 1.5));
    for speed in [3.0f32, 10.0, 30.0] {
        let cfg = FieldConfig::new(
            8,
            vec![EmitterConfig::new(
                disk(2.0, 0.1),
                0.0,
                500,
                MotionLibrary::DEMO_PETAL,
            )],
        );
        let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 2))
            .unwrap()
            .with_wind(StillAir);
        field.add_collider(slab).unwrap();
        let thrown = Burst::in_area(disk(1.6, 0.4), 500).with_velocity(Vec3::new(0.0, -speed, 0.0));
        assert_eq!(field.burst(EmitterId::new(0), &thrown).unwrap(), 500);
        let mut below = 0;
        for _ in 0..120 {
            field.step(1.0 / 60.0).unwrap();
            below = field
                .instances()
                .iter()
                .filter(|i| i.scale > 0.0 && i.position[1] < 0.99)
                .count();
            if below > 0 {
                break;
            }
        }
        let resting = (0..field.capacity())
            .filter(|&s| field.phase(SlotId::new(s)).unwrap() == Phase::Resting)
            .count();
        assert_eq!(below, 0, "{below} of 500 under the slab at {speed} m/s");
        assert!(
            resting > 400,
            "{resting} of 500 rest on the slab at {speed} m/s"
        );
    }
}

/// The log-law wind is measured from the ground the petals lie on, so a gust lifts petals
/// in a dip as it lifts them on a rise. A profile in world height would leave petals resting
/// below y = 0 without wind (0 of 42, 0 of 64, 0 of 670 lifted in a 7 m/s gust over hills)
/// while those on hilltops are lifted.
#[test]
fn a_gust_lifts_petals_in_a_dip_as_on_a_rise() {
    use freefall::core::wind::{FieldLayout, WindField, WindFieldConfig};
    // A valley floor 0.8 m below y = 0 for x < −1.5 m, a terrace 0.8 m above it for x > 1.5 m.
    let (n, m) = (33, 25);
    let heights: Vec<f32> = (0..n * m)
        .map(|k| 0.8 * ((k % n) as f32 * 0.25 - 4.0).tanh())
        .collect();
    let terrain = Arc::new(Heightfield::new(Vec2::new(-4.0, -3.0), 0.25, n, m, &heights).unwrap());
    let mut cfg = FieldConfig::new(
        4,
        vec![EmitterConfig::new(
            disk(2.0, 3.5),
            0.0,
            2000,
            MotionLibrary::DEMO_PETAL,
        )],
    );
    cfg.rest_duration = 100.0;
    cfg.pickup_speed = Some(1.5);
    cfg.wind_refresh_interval = 1;
    let mut field = PetalField::new(cfg, MotionLibrary::demo(8, 4))
        .unwrap()
        .with_wind(StillAir);
    field.set_shared_ground(terrain.clone()).unwrap();
    let area = EmitterArea::Box {
        min: Vec3::new(-3.5, 1.2, -2.5),
        max: Vec3::new(3.5, 1.6, 2.5),
    };
    field
        .burst(EmitterId::new(0), &Burst::in_area(area, 2000))
        .unwrap();
    for _ in 0..240 {
        field.step(1.0 / 60.0).unwrap();
    }
    let side = |x: f32| {
        if x < -1.5 {
            Some(0)
        } else if x > 1.5 {
            Some(1)
        } else {
            None
        }
    };
    let resting: Vec<(usize, usize)> = (0..field.capacity())
        .filter(|&s| field.phase(SlotId::new(s)).unwrap() == Phase::Resting)
        .filter_map(|s| side(field.instances()[s].position[0]).map(|k| (s, k)))
        .collect();
    // A 7 m/s wind at 10 m over short grass (z0 = 2 mm): about 2 m/s a petal length (3 cm)
    // above the ground, above the 1.5 m/s pick-up threshold, on either side.
    let wind = WindField::generate(&WindFieldConfig {
        layout: FieldLayout::Plane,
        size: 32,
        spacing: 1.0,
        mean_speed: 7.0,
        roughness: 0.002,
        ..WindFieldConfig::default()
    })
    .unwrap();
    field.set_wind(wind);
    for _ in 0..30 {
        field.step(1.0 / 60.0).unwrap();
    }
    let mut counts = [[0usize; 2]; 2]; // [side][resting before, lifted]
    for &(slot, k) in &resting {
        counts[k][0] += 1;
        counts[k][1] += usize::from(field.phase(SlotId::new(slot)).unwrap() != Phase::Resting);
    }
    let share = |k: usize| counts[k][1] as f64 / counts[k][0] as f64;
    assert!(
        counts[0][0] > 100 && counts[1][0] > 100,
        "{counts:?}: too few resting in the dip or on the rise"
    );
    assert!(
        share(0) > 0.5 && share(1) > 0.5 && (share(0) - share(1)).abs() < 0.2,
        "lifted in the dip {:.2}, on the rise {:.2} ({counts:?})",
        share(0),
        share(1)
    );
}
