//! Ground and colliders through the plugin, in simulation-only apps: petals land on a
//! raised ground at its height, rest on a moving table's top and never end inside it, and
//! bad shapes come back as the plugin's errors; a heightfield ground's mesh and height
//! queries in Bevy's types agree with freefall's own ground and with where petals rest.

use bevy::mesh::{Indices, VertexAttributeValues};
use bevy::prelude::*;
use freefall_bevy::convert::{ToBevy, ToFreefall};
use freefall_bevy::freefall::core::glam as ff;
use freefall_bevy::freefall::core::runtime::{Phase, Removal, RuntimeError};
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::freefall::core::world::{Collider, Ground, Heightfield, WorldError};
use freefall_bevy::freefall::prelude::PetalKindId;
use freefall_bevy::{
    PetalCollider, PetalEmitter, PetalGround, PetalKindSpec, PetalStorm, StormBuilder, StormError,
    Wind,
};

/// Frame length, s.
mod common;
use common::{failures, simulation_app};

/// A builder with one petal kind (two falls from 4 m) in still air.
fn builder() -> StormBuilder {
    let mut builder = StormBuilder::new(21);
    builder
        .add_kind(&PetalKindSpec {
            falls: 2,
            release_height: 4.0,
            ..PetalKindSpec::new(Preset::petal(), Color::WHITE)
        })
        .expect("petal kind");
    // Landed petals stay long enough to be counted.
    builder.wind(Wind::Still).ground_timings(30.0, 1.0)
}

fn storm_of(app: &App) -> &PetalStorm {
    app.world().resource::<PetalStorm>()
}

/// `(phase, position)` of every live petal, in freefall's vectors.
fn live(storm: &PetalStorm) -> Vec<(Phase, ff::Vec3)> {
    storm
        .phases()
        .zip(storm.positions())
        .filter(|(phase, _)| *phase != Phase::Free)
        .map(|(phase, p)| (phase, ff::Vec3::from_array(p.to_array())))
        .collect()
}

#[test]
fn petals_land_on_a_raised_ground_at_its_height() {
    let height = 1.5;
    let storm = builder()
        .ground(PetalGround::Flat { height })
        .build()
        .expect("storm");
    let mut app = simulation_app(storm);
    app.world_mut().spawn((
        PetalEmitter::disk(1.0, 300.0, 150, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 4.0, 0.0),
    ));
    let mut lowest = f32::INFINITY;
    for _ in 0..420 {
        app.update();
        for (_, p) in live(storm_of(&app)) {
            lowest = lowest.min(p.y);
        }
    }
    let storm = storm_of(&app);
    let resting: Vec<f32> = live(storm)
        .into_iter()
        .filter(|(phase, _)| *phase == Phase::Resting)
        .map(|(_, p)| p.y)
        .collect();
    assert!(resting.len() > 100, "{} resting", resting.len());
    for y in resting {
        assert!((y - height).abs() < 1e-3, "a petal rests at y = {y}");
    }
    assert!(lowest >= height - 1e-4, "a petal went down to y = {lowest}");
    assert_eq!(storm.error_count(), 0);
}

#[test]
fn petals_rest_on_a_moving_table_and_never_end_inside_it() {
    let mut app = simulation_app(builder().build().expect("storm"));
    app.world_mut().spawn((
        PetalEmitter::disk(0.5, 300.0, 300, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    // A table top 2 m × 2 m, 10 cm thick, its top at y = 1.05; turned a little about y.
    let half = Vec3::new(1.0, 0.05, 1.0);
    let table = app
        .world_mut()
        .spawn((
            PetalCollider::Cuboid { half_extents: half },
            Transform::from_xyz(0.0, 1.0, 0.0).with_rotation(Quat::from_rotation_y(0.3)),
        ))
        .id();
    let mut max_inside = 0.0f32;
    for frame in 0..600 {
        // Slides to and fro along x for 4 s, then stands still.
        if frame < 240 {
            let t = frame as f32 / 60.0;
            app.world_mut()
                .get_mut::<Transform>(table)
                .expect("table")
                .translation
                .x = 0.3 * (1.5 * t).sin();
        }
        app.update();
        let storm = storm_of(&app);
        let field = storm.field().expect("field");
        // The collider joins with the field, on the first frame, at its entity's pose (not
        // at the origin, where its unpropagated `GlobalTransform` would put it).
        assert_eq!(field.colliders().len(), 1);
        let (_, collider) = field.colliders()[0];
        if frame == 0 {
            let top = ff::Vec3::new(0.0, 1.05, 0.0);
            assert!(collider.signed_distance(top).abs() < 1e-5);
        }
        for (_, p) in live(storm) {
            max_inside = max_inside.max(-collider.signed_distance(p));
        }
    }
    assert!(
        max_inside <= 0.0,
        "a petal was {max_inside} m inside the table"
    );
    let storm = storm_of(&app);
    let at = app
        .world()
        .get::<Transform>(table)
        .expect("table")
        .translation;
    match storm.field().expect("field").colliders()[0].1 {
        Collider::Cuboid {
            center,
            half_extents,
            ..
        } => {
            // The box's size comes back through the pose matrix: equal to rounding.
            assert_eq!(center.to_array(), at.to_array());
            for (got, want) in half_extents.to_array().into_iter().zip(half.to_array()) {
                assert!((got - want).abs() < 1e-6, "half extent {got}, not {want}");
            }
        }
        other => panic!("the table became {other:?}"),
    }
    let on_top = live(storm)
        .into_iter()
        .filter(|(phase, p)| *phase == Phase::Resting && (p.y - 1.05).abs() < 1e-3)
        .count();
    assert!(on_top > 50, "{on_top} petals rest on the table top");
    assert_eq!(storm.error_count(), 0);

    // Despawning the entity removes its collider: the petals on the top fall to the floor.
    app.world_mut().despawn(table);
    for _ in 0..240 {
        app.update();
    }
    let storm = storm_of(&app);
    assert!(storm.field().expect("field").colliders().is_empty());
    assert_eq!(storm.collider_count(), 0);
    assert!(live(storm).iter().all(|(_, p)| p.y < 1.0));
}

#[test]
fn a_bad_heightfield_or_collider_is_the_plugins_error() {
    let short = PetalGround::Heightfield {
        origin: Vec2::ZERO,
        spacing: 1.0,
        nx: 3,
        nz: 3,
        heights: vec![0.0; 8],
    };
    assert!(matches!(
        builder().ground(short).build(),
        Err(StormError::World(WorldError::HeightCount {
            expected: 9,
            got: 8,
            ..
        }))
    ));
    let mut heights = vec![0.0; 9];
    heights[4] = f32::NAN;
    let holed = PetalGround::Heightfield {
        origin: Vec2::ZERO,
        spacing: 1.0,
        nx: 3,
        nz: 3,
        heights,
    };
    assert!(matches!(
        builder().ground(holed).build(),
        Err(StormError::World(WorldError::NonFiniteHeight {
            index: 4,
            ..
        }))
    ));
    assert!(matches!(
        builder().pickup_speed(Some(-1.0)).build(),
        Err(StormError::Runtime(RuntimeError::InvalidParameter(ref p))) if p.name == "pickup_speed"
    ));

    // A good hill; an emitter below it and a collider of radius 0 are refused every frame,
    // reported and counted, and the app goes on.
    let hill = PetalGround::Heightfield {
        origin: Vec2::new(-2.0, -2.0),
        spacing: 2.0,
        nx: 3,
        nz: 3,
        heights: vec![0.0, 0.5, 0.0, 0.5, 2.0, 0.5, 0.0, 0.5, 0.0],
    };
    let mut storm = builder()
        .ground(hill)
        .pickup_speed(Some(3.0))
        .build()
        .expect("storm");
    assert!(storm
        .set_ground(&PetalGround::Flat { height: f32::NAN })
        .is_err());
    let mut app = simulation_app(storm);
    let below = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.2, 100.0, 50, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 1.0, 0.0),
        ))
        .id();
    let flat = app
        .world_mut()
        .spawn((
            PetalCollider::Sphere { radius: 0.0 },
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    for _ in 0..5 {
        app.update();
    }
    let storm = storm_of(&app);
    assert!(storm.field().is_none());
    assert!(storm.error_count() >= 5);
    app.world_mut().spawn((
        PetalEmitter::disk(0.2, 100.0, 50, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    for _ in 0..5 {
        app.update();
    }
    let storm = storm_of(&app);
    assert!(storm.field().is_some());
    // Every refusal is a message naming its entity, not only the last one.
    let failed = failures(&app);
    assert_eq!(failed.len() as u64, storm.error_count());
    let of = |entity| failed.iter().filter(move |f| f.entity == Some(entity));
    assert!(of(below).count() >= 5, "{failed:?}");
    assert!(
        of(below).all(|f| matches!(
            f.error,
            StormError::Runtime(RuntimeError::EmitterBelowGround { .. })
        )),
        "{failed:?}"
    );
    assert!(of(flat).count() >= 1, "{failed:?}");
    assert!(
        of(flat).all(|f| matches!(f.error, StormError::Runtime(RuntimeError::World(_)))),
        "{failed:?}"
    );
}

/// A despawned emitter gives its slots back (setting its spawn rate to 0 would leak them). A
/// thousand spawn/despawn cycles of a second emitter leave the storm at its first capacity,
/// and the first emitter's petals exactly as in an app that never had the second one.
#[test]
fn a_despawned_emitter_gives_its_slots_back_over_a_thousand_cycles() {
    let app_with_tree = || {
        let mut app = simulation_app(builder().build().expect("storm"));
        app.world_mut().spawn((
            PetalEmitter::disk(1.0, 200.0, 150, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 4.0, 0.0),
        ));
        app.update();
        app
    };
    let (mut cycled, mut plain) = (app_with_tree(), app_with_tree());
    for cycle in 0..1000 {
        let cart = cycled
            .world_mut()
            .spawn((
                PetalEmitter::disk(0.5, 600.0, 200, PetalKindId::new(0)),
                Transform::from_xyz(2.0, 3.0, 0.0),
            ))
            .id();
        cycled.update();
        plain.update();
        assert_eq!(
            storm_of(&cycled).capacity(),
            350,
            "cycle {cycle}: {:?}",
            failures(&cycled).last()
        );
        cycled.world_mut().despawn(cart);
        cycled.update();
        plain.update();
        let (a, b) = (storm_of(&cycled), storm_of(&plain));
        assert_eq!(a.capacity(), 150, "cycle {cycle}");
        assert_eq!(live(a), live(b), "cycle {cycle}");
    }
    let storm = storm_of(&cycled);
    assert!(storm.alive() > 50, "{} alive", storm.alive());
    assert_eq!(storm.error_count(), 0);
}

/// Rolling hills: 9 × 7 samples 0.5 m apart from (−2, −1.5), 0.1 to 0.5 m high, no two cells
/// alike (so the bilinear cells are twisted and the creases are real).
fn hills() -> PetalGround {
    let (nx, nz) = (9, 7);
    let heights = (0..nz)
        .flat_map(|j| {
            (0..nx).map(move |i| {
                let (x, z) = (i as f32 * 0.5 - 2.0, j as f32 * 0.5 - 1.5);
                0.3 + 0.15 * (1.3 * x).sin() * (0.9 * z + 0.4).cos() + 0.02 * x
            })
        })
        .collect();
    PetalGround::Heightfield {
        origin: Vec2::new(-2.0, -1.5),
        spacing: 0.5,
        nx,
        nz,
        heights,
    }
}

/// freefall's own ground of a [`PetalGround::Heightfield`].
fn core_heightfield(ground: &PetalGround) -> Heightfield {
    let PetalGround::Heightfield {
        origin,
        spacing,
        nx,
        nz,
        heights,
    } = ground
    else {
        panic!("not a heightfield: {ground:?}");
    };
    Heightfield::new(origin.to_freefall(), *spacing, *nx, *nz, heights).expect("heightfield")
}

#[test]
fn the_heightfield_mesh_lies_on_the_ground_petals_land_on() {
    let ground = hills();
    let core = core_heightfield(&ground);
    let PetalGround::Heightfield { heights, .. } = &ground else {
        unreachable!()
    };
    for subdivisions in [1, 3] {
        let mesh = ground.mesh(subdivisions).expect("mesh");
        let (cx, cz) = (8 * subdivisions as usize, 6 * subdivisions as usize);
        let (vx, vz) = (cx + 1, cz + 1);
        let Some(VertexAttributeValues::Float32x3(positions)) =
            mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        else {
            panic!("no positions");
        };
        let Some(VertexAttributeValues::Float32x3(normals)) =
            mesh.attribute(Mesh::ATTRIBUTE_NORMAL)
        else {
            panic!("no normals");
        };
        let Some(VertexAttributeValues::Float32x2(uvs)) = mesh.attribute(Mesh::ATTRIBUTE_UV_0)
        else {
            panic!("no uvs");
        };
        assert_eq!(
            (positions.len(), normals.len(), uvs.len()),
            (vx * vz, vx * vz, vx * vz)
        );
        assert_eq!(uvs[0], [0.0, 0.0]);
        assert_eq!(uvs[vx * vz - 1], [1.0, 1.0]);
        assert_eq!(positions[0], [-2.0, heights[0], -1.5]);
        assert_eq!(positions[vx * vz - 1], [2.0, heights[9 * 7 - 1], 1.5]);
        let s = subdivisions as usize;
        for (k, (p, n)) in positions.iter().zip(normals).enumerate() {
            let (i, j) = (k % vx, k / vx);
            let xz = ff::Vec2::new(p[0], p[2]);
            // On the surface, and exactly on the samples.
            assert!((p[1] - core.height(xz)).abs() < 1e-6, "vertex {k}: {p:?}");
            if i.is_multiple_of(s) && j.is_multiple_of(s) {
                assert_eq!(p[1], heights[i / s + 9 * (j / s)], "sample vertex {k}");
            }
            let n = Vec3::from_array(*n);
            assert!(
                (n.length() - 1.0).abs() < 1e-5 && n.y > 0.5,
                "normal {k}: {n}"
            );
            // Inside a cell the normal is the bilinear surface's own.
            if !i.is_multiple_of(s) && !j.is_multiple_of(s) {
                let want: Vec3 = core.normal(xz).to_bevy();
                assert!((n - want).length() < 1e-4, "normal {k}: {n}, core {want}");
            }
        }
        let Some(Indices::U32(indices)) = mesh.indices() else {
            panic!("no u32 indices");
        };
        assert_eq!(indices.len(), cx * cz * 6);
        assert!(indices.iter().all(|&i| (i as usize) < vx * vz));
        // Every triangle faces up (counter-clockwise seen from above: Bevy's front face).
        for t in indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from_array(positions[i as usize]));
            assert!((b - a).cross(c - a).y > 0.0, "triangle {t:?} faces down");
        }
    }
    // A plane has no extent of its own; over a rectangle any ground draws.
    assert!(matches!(
        PetalGround::Flat { height: 1.0 }.mesh(1),
        Err(StormError::InvalidParameter(_))
    ));
    assert!(matches!(
        ground.mesh(0),
        Err(StormError::InvalidParameter(_))
    ));
    let slope = PetalGround::Sloped {
        point: Vec3::new(0.0, 1.0, 0.0),
        normal: Vec3::new(0.2, 1.0, 0.0),
    };
    let plane = slope
        .mesh_over(Vec2::splat(-1.0), Vec2::splat(1.0), UVec2::new(2, 3))
        .expect("mesh");
    assert_eq!(plane.count_vertices(), 12);
    assert_eq!(plane.indices().map(Indices::len), Some(36));
    let Some(VertexAttributeValues::Float32x3(positions)) =
        plane.attribute(Mesh::ATTRIBUTE_POSITION)
    else {
        panic!("no positions");
    };
    for p in positions {
        let want = slope.height_at(Vec2::new(p[0], p[2])).expect("height");
        assert_eq!(p[1], want);
    }
}

#[test]
fn ground_queries_in_bevy_types_agree_with_freefall_and_with_resting_petals() {
    let ground = hills();
    let core = core_heightfield(&ground);
    // The plugin's queries are freefall's ground, bit for bit, on the grid and off it.
    for j in -10..=30 {
        for i in -10..=40 {
            let xz = Vec2::new(i as f32 * 0.13 - 2.5, j as f32 * 0.11 - 2.0);
            let want = core.height(xz.to_freefall());
            assert_eq!(ground.height_at(xz).expect("height"), want, "at {xz}");
            assert_eq!(
                ground.normal_at(xz).expect("normal"),
                core.normal(xz.to_freefall()).to_bevy()
            );
        }
    }
    assert!(matches!(
        PetalGround::Flat { height: f32::NAN }.height_at(Vec2::ZERO),
        Err(StormError::World(_))
    ));

    // Petals resting on the hills lie at the ground's height under them.
    let storm = builder().ground(ground.clone()).build().expect("storm");
    assert_eq!(
        storm.height_at(Vec2::new(0.3, -0.7)),
        core.height(ff::Vec2::new(0.3, -0.7))
    );
    let mut app = simulation_app(storm);
    app.world_mut().spawn((
        PetalEmitter::disk(1.2, 300.0, 200, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    for _ in 0..360 {
        app.update();
    }
    let storm = storm_of(&app);
    let resting: Vec<Vec3> = live(storm)
        .into_iter()
        .filter(|(phase, _)| *phase == Phase::Resting)
        .map(|(_, p)| p.to_bevy())
        .collect();
    assert!(resting.len() > 100, "{} resting", resting.len());
    let mut spread = (f32::INFINITY, f32::NEG_INFINITY);
    for p in &resting {
        let xz = p.xz();
        let h = storm.height_at(xz);
        assert_eq!(p.y, h, "a petal rests at {p}, the ground is at {h}");
        assert_eq!(ground.height_at(xz).expect("height"), h);
        assert!(storm.normal_at(xz).y > 0.8);
        spread = (spread.0.min(h), spread.1.max(h));
    }
    // They rest at many heights: the test is not of a flat patch.
    assert!(spread.1 - spread.0 > 0.1, "resting heights span {spread:?}");
    assert_eq!(storm.error_count(), 0);
}

/// Two catches in one frame never get the same petal when they remove it
/// with `PetalStorm::kill` (a `KillPetal` message is applied later in the frame, so the
/// nearest airborne petal came back twice), and `petals_within` finds resting petals too.
#[test]
fn catches_in_one_frame_get_different_petals_and_resting_ones_are_found() {
    let storm = builder().build().expect("storm");
    let mut app = simulation_app(storm);
    app.world_mut().spawn((
        PetalEmitter::disk(1.0, 30.0, 200, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 4.0, 0.0),
    ));
    // 7 s at 30 petals a second: the first have landed, the last are still falling.
    for _ in 0..420 {
        app.update();
    }
    let net = Vec3::new(0.0, 3.0, 0.0);
    let mut storm = app.world_mut().resource_mut::<PetalStorm>();
    let (first, _) = storm.nearest_airborne(net, 10.0).unwrap().expect("a petal");
    assert!(storm.kill(first, Removal::Immediate).unwrap());
    let (second, _) = storm.nearest_airborne(net, 10.0).unwrap().expect("another");
    assert_ne!(first, second);
    assert!(
        !storm.kill(first, Removal::Immediate).unwrap(),
        "killed twice"
    );
    // Within a radius: resting and falling petals alike, exactly those inside it.
    let centre = Vec3::new(0.0, 0.8, 0.0);
    let found: Vec<_> = storm.petals_within(centre, 1.5).collect();
    assert!(
        found.iter().any(|(_, _, p)| *p == Phase::Resting)
            && found.iter().any(|(_, _, p)| *p == Phase::Falling),
        "{} found, {} resting",
        found.len(),
        found
            .iter()
            .filter(|(_, _, p)| *p == Phase::Resting)
            .count()
    );
    let inside = storm
        .phases()
        .zip(storm.positions())
        .filter(|(ph, p)| *ph != Phase::Free && p.distance(centre) <= 1.5)
        .count();
    assert_eq!(found.len(), inside);
    assert!(found
        .iter()
        .all(|(s, p, _)| p.distance(centre) <= 1.5 && *s != first));
    assert_eq!(storm.petals_within(Vec3::NAN, 1.0).count(), 0);
    assert_eq!(storm.petals_within(centre, -1.0).count(), 0);
}

/// A `PetalLanded` message for each petal that comes to rest, once, naming
/// the collider or the ground it rests on.
#[test]
fn each_landing_is_reported_once_with_what_it_rests_on() {
    use freefall_bevy::{LandedOn, PetalLanded};
    let mut app = simulation_app(builder().build().expect("storm"));
    app.world_mut().spawn((
        PetalEmitter::disk(1.5, 300.0, 300, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    // A table top over half of the release area, its top at y = 1.05.
    let table = app
        .world_mut()
        .spawn((
            PetalCollider::Cuboid {
                half_extents: Vec3::new(0.75, 0.05, 1.5),
            },
            Transform::from_xyz(0.75, 1.0, 0.0),
        ))
        .id();
    let mut cursor = app.world().resource::<Messages<PetalLanded>>().get_cursor();
    let mut landed: Vec<PetalLanded> = Vec::new();
    for _ in 0..480 {
        app.update();
        let messages = app.world().resource::<Messages<PetalLanded>>();
        landed.extend(cursor.read(messages).copied());
    }
    let storm = storm_of(&app);
    let resting: Vec<usize> = storm
        .phases()
        .enumerate()
        .filter(|(_, p)| *p == Phase::Resting)
        .map(|(s, _)| s)
        .collect();
    let mut slots: Vec<usize> = landed.iter().map(|l| l.slot).collect();
    slots.sort_unstable();
    assert_eq!(slots, resting, "one message per resting petal, no more");
    let (mut on_table, mut on_ground) = (0, 0);
    for l in &landed {
        match l.on {
            LandedOn::Collider(e) => {
                assert_eq!(e, table);
                assert!((l.position.y - 1.05).abs() < 2e-3, "{l:?}");
                on_table += 1;
            }
            LandedOn::Ground => {
                assert!(l.position.y.abs() < 1e-3, "{l:?}");
                on_ground += 1;
            }
        }
    }
    assert!(
        on_table > 20 && on_ground > 20,
        "{on_table} on the table, {on_ground} on the ground"
    );
}

/// A storm put back to its snapshot replays the same petals bit for bit, a
/// moving table and gusty wind included, and the plugin carries on from there.
#[test]
fn a_restored_snapshot_replays_bit_for_bit() {
    let storm = builder()
        .wind(Wind::Sine {
            mean: Vec3::new(1.0, 0.0, 0.3),
            amplitude: 1.5,
            wavelength: 3.0,
        })
        .build()
        .expect("storm");
    let mut app = simulation_app(storm);
    app.world_mut().spawn((
        PetalEmitter::disk(1.0, 200.0, 300, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    app.world_mut().spawn((
        PetalCollider::Sphere { radius: 0.4 },
        Transform::from_xyz(0.5, 0.8, 0.0),
    ));
    for _ in 0..120 {
        app.update();
    }
    let saved = storm_of(&app).snapshot().expect("a field");
    let run = |app: &mut App| -> Vec<Vec<(Phase, ff::Vec3)>> {
        (0..90)
            .map(|_| {
                app.update();
                live(storm_of(app))
            })
            .collect()
    };
    let first = run(&mut app);
    app.world_mut().resource_mut::<PetalStorm>().restore(&saved);
    let again = run(&mut app);
    assert_eq!(first, again);
    assert!(first.last().is_some_and(|l| l.len() > 100));
    assert_eq!(storm_of(&app).error_count(), 0);
}

/// A local wind source is a component that follows its entity, a game's
/// own `WindSource` is a `Wind`, and despawning the source's entity takes its wind away.
#[test]
fn local_wind_components_follow_their_entity_and_a_game_wind_blows() {
    use freefall_bevy::freefall::core::wind::{WindSample, WindSource};
    use freefall_bevy::{CustomWind, LocalWindSource};
    use std::sync::Arc;
    /// A game's wind: 2 m/s along +z above 1 m, still below.
    struct Shelf;
    impl WindSource for Shelf {
        fn sample(&self, positions: &[ff::Vec3], _time: f64, out: &mut [WindSample]) {
            for (p, o) in positions.iter().zip(out) {
                let v = if p.y > 1.0 {
                    ff::Vec3::Z * 2.0
                } else {
                    ff::Vec3::ZERO
                };
                *o = WindSample {
                    velocity: v,
                    gust: ff::Vec3::ZERO,
                };
            }
        }
    }
    let storm = builder()
        .wind(Wind::Custom(CustomWind::new(Shelf)))
        .build()
        .expect("storm");
    let mut app = simulation_app(storm);
    app.world_mut().spawn((
        PetalEmitter::disk(0.5, 200.0, 200, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    for _ in 0..120 {
        app.update();
    }
    // The game's wind carried the airborne petals along +z.
    let drift: Vec<f32> = live(storm_of(&app))
        .iter()
        .filter(|(p, _)| *p == Phase::Falling)
        .map(|(_, p)| p.z)
        .collect();
    let mean_z = drift.iter().sum::<f32>() / drift.len() as f32;
    assert!(mean_z > 0.5, "mean z {mean_z} of {} falling", drift.len());
    // A steady fan (a blast that never decays) on an entity; then the entity moves.
    let fan = app
        .world_mut()
        .spawn((
            LocalWindSource::RadialBlast {
                flux: 20.0,
                core_radius: 0.3,
                decay_time: f32::INFINITY,
            },
            Transform::from_xyz(0.0, 2.0, 0.0),
        ))
        .id();
    app.update();
    app.update();
    let storm = storm_of(&app);
    assert_eq!(storm.local_wind_count(), 1);
    let sample = |storm: &PetalStorm, at: Vec3| {
        let mut out = [WindSample::default()];
        let field = storm.field().expect("field");
        let wind: Arc<dyn WindSource> = field.wind().clone();
        wind.sample(
            &[ff::Vec3::from_array(at.to_array())],
            field.time(),
            &mut out,
        );
        out[0].velocity
    };
    // 0.5 m beside the fan: its outflow plus the shelf wind.
    let beside = sample(storm, Vec3::new(0.5, 2.0, 0.0));
    assert!(beside.x > 0.5, "{beside}");
    app.world_mut()
        .get_mut::<Transform>(fan)
        .expect("fan")
        .translation
        .x = 3.0;
    app.update();
    app.update();
    let moved = sample(storm_of(&app), Vec3::new(0.5, 2.0, 0.0));
    assert!(
        moved.x < 0.0,
        "the fan at x = 3 blows back towards -x: {moved}"
    );
    app.world_mut().despawn(fan);
    app.update();
    let storm = storm_of(&app);
    assert_eq!(storm.local_wind_count(), 0);
    let gone = sample(storm, Vec3::new(0.5, 2.0, 0.0));
    assert_eq!(gone, ff::Vec3::Z * 2.0);
    assert_eq!(storm.error_count(), 0);
}

/// A wake component takes its entity's velocity from its motion, and a game wind with a bad
/// gust scale is the plugin's error.
#[test]
fn a_wake_follows_its_moving_entity_and_a_bad_custom_wind_is_refused() {
    use freefall_bevy::freefall::core::wind::{StillAir, WindSample, WindSource};
    use freefall_bevy::{CustomWind, LocalWindSource};
    let bad = CustomWind {
        gust_rms: f32::NAN,
        ..CustomWind::new(StillAir)
    };
    assert!(matches!(
        builder().wind(Wind::Custom(bad)).build(),
        Err(StormError::InvalidParameter(ref p)) if p.name == "gust_rms"
    ));
    let mut app = simulation_app(builder().build().expect("storm"));
    app.world_mut().spawn((
        PetalEmitter::disk(0.5, 50.0, 50, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    let runner = app
        .world_mut()
        .spawn((
            LocalWindSource::MovingWake {
                half_width: 0.3,
                length: 0.5,
                reach: 4.0,
                lift: 0.2,
            },
            Transform::from_xyz(0.0, 0.5, 0.0),
        ))
        .id();
    // Runs along +x at 3 m/s.
    for frame in 1..=30 {
        app.world_mut()
            .get_mut::<Transform>(runner)
            .expect("runner")
            .translation
            .x = 3.0 * frame as f32 / 60.0;
        app.update();
    }
    let storm = storm_of(&app);
    assert_eq!(storm.local_wind_count(), 1);
    let field = storm.field().expect("field");
    let x = app
        .world()
        .get::<Transform>(runner)
        .expect("runner")
        .translation
        .x;
    let mut out = [WindSample::default()];
    field
        .wind()
        .sample(&[ff::Vec3::new(x - 0.5, 0.5, 0.0)], field.time(), &mut out);
    // Behind the runner the air is dragged along +x (and lifted a little).
    assert!(
        out[0].velocity.x > 0.5 && out[0].velocity.y > 0.0,
        "{}",
        out[0].velocity
    );
}
