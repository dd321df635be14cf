//! The plugin inside real Bevy apps: simulation-only apps for the messages, emitters and
//! paused time, and one app rendered headless on a real GPU pipeline (lavapipe in CI:
//! `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`) whose frame is compared with the
//! reference image `tests/reference/storm_seed7.png` under a perceptual tolerance (CIE76 ΔE
//! in L*a*b*, like the viewer's headless test). On a mismatch the actual image and a
//! difference image are written under the target directory and their paths printed.
//! Regenerate the reference after an intended change of the scene (plugin, runtime,
//! synthesis or database) with
//! `FREEFALL_UPDATE_REFERENCE=1 cargo test --manifest-path crates/freefall-bevy/Cargo.toml --test storm`.

use bevy::prelude::*;
use freefall_bevy::freefall::core::runtime::Phase;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::freefall::prelude::{EmitterId, PetalKindId};
use freefall_bevy::{
    BurstPetals, FreefallPlugin, KillPetal, PetalEmitter, PetalKindSpec, PetalRendering, PetalSlot,
    PetalStorm, StormBuilder, StormError, StormFailed,
};

mod common;
#[path = "common/render.rs"]
mod render;
use common::{failures, simulation_app};
use render::{
    assert_reference, capture, compare, logged_errors, petal_coverage, reference_path, render_app,
    render_lock, storm, NOTICEABLE_TOLERANCE, SIZE,
};

fn run(app: &mut App, frames: usize) {
    for _ in 0..frames {
        app.update();
    }
}

fn storm_of(app: &App) -> &PetalStorm {
    app.world().resource::<PetalStorm>()
}

#[test]
fn the_readme_program_is_the_minimal_example() {
    let readme = include_str!("../../../README.md");
    let example = include_str!("../examples/minimal.rs");
    // The example without its `//!` header and the blank line after it.
    let program: String = example
        .lines()
        .skip_while(|l| l.starts_with("//!"))
        .skip(1)
        .map(|l| format!("{l}\n"))
        .collect();
    let block = readme
        .split("## Use it from Bevy")
        .nth(1)
        .and_then(|s| s.split("```rust,ignore\n").nth(1))
        .and_then(|s| s.split("```").next())
        .expect("README has the Bevy program");
    assert_eq!(block, program, "README and examples/minimal.rs differ");
}

#[test]
fn a_storm_without_kinds_is_an_error() {
    assert!(matches!(
        StormBuilder::new(0).build(),
        Err(StormError::InvalidParameter(ref p)) if p.name == "kinds"
    ));
}

#[test]
fn a_custom_body_is_a_kind_and_bad_heights_are_refused() {
    use freefall_bevy::freefall::core::body::{Body, Fluid, Shape};
    let card = Body::new(
        Shape::Rectangle {
            length: 0.09,
            width: 0.05,
        },
        0.0003,
        900.0,
    )
    .expect("a thin card");
    let preset = Preset::custom(card, Fluid::AIR_20C, 2.0).expect("it falls in air");
    let mut builder = StormBuilder::new(1);
    let spec = PetalKindSpec {
        falls: 1,
        release_height: 2.0,
        ..PetalKindSpec::new(preset, Color::WHITE)
    };
    assert_eq!(
        builder.add_kind(&spec).expect("custom kind"),
        PetalKindId::new(0)
    );
    let bad = PetalKindSpec {
        release_height: f32::NAN,
        ..spec.clone()
    };
    assert!(matches!(
        builder.add_kind(&bad),
        Err(StormError::InvalidParameter(ref p)) if p.name == "release_height"
    ));
    // A drawn size multiplier must be finite and positive; the message says what it is.
    for drawn_scale in [0.0, -2.0, f32::NAN, f32::INFINITY] {
        let bad = PetalKindSpec {
            drawn_scale,
            ..spec.clone()
        };
        let error = builder.add_kind(&bad).expect_err("a bad drawn scale");
        assert!(
            matches!(
                error,
                StormError::InvalidParameter(ref p) if p.name == "drawn_scale"
            ),
            "{error:?}"
        );
        assert!(error.to_string().contains("drawn_scale"), "{error}");
    }
    assert!(builder.build().is_ok());
}

#[test]
fn paused_time_stands_still_without_errors() {
    let mut app = simulation_app(storm(3));
    app.world_mut().spawn((
        PetalEmitter::disk(1.0, 200.0, 500, PetalKindId::new(0)),
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    run(&mut app, 30);
    let (time, alive) = (storm_of(&app).time(), storm_of(&app).alive());
    assert!(time > 0.3 && alive > 0, "t = {time}, {alive} alive");
    let before: Vec<Vec3> = storm_of(&app).positions().collect();
    app.world_mut().resource_mut::<Time<Virtual>>().pause();
    run(&mut app, 20);
    let storm = storm_of(&app);
    assert_eq!(storm.time(), time);
    assert_eq!(storm.positions().collect::<Vec<_>>(), before);
    assert_eq!(storm.error_count(), 0);
}

#[test]
fn bursts_and_kills_arrive_as_messages() {
    let mut app = simulation_app(storm(4));
    // A silent emitter: only bursts release petals.
    let tree = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.5, 0.0, 300, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    run(&mut app, 2);
    assert_eq!(storm_of(&app).alive(), 0);
    app.world_mut().write_message(BurstPetals {
        velocity: Vec3::new(0.0, 2.0, 0.0),
        kind: Some(PetalKindId::new(1)),
        ..BurstPetals::at(tree, Vec3::new(0.0, 3.0, 0.0), 120)
    });
    run(&mut app, 1);
    assert_eq!(storm_of(&app).alive(), 120);
    let (slot, _) = storm_of(&app)
        .nearest_airborne(Vec3::new(0.0, 3.0, 0.0), 2.0)
        .expect("finite query")
        .expect("a petal near the release point");
    app.world_mut().write_message(KillPetal::immediate(slot));
    run(&mut app, 1);
    let storm = storm_of(&app);
    assert_eq!(storm.alive(), 119);
    assert_eq!(storm.phases().nth(slot), Some(Phase::Free));
    assert_eq!(storm.error_count(), 0);

    // A burst from an entity that is no emitter is refused and reported, not a panic.
    let stranger = app.world_mut().spawn_empty().id();
    app.world_mut()
        .write_message(BurstPetals::at(stranger, Vec3::new(0.0, 3.0, 0.0), 5));
    run(&mut app, 1);
    assert_eq!(storm_of(&app).error_count(), 1);
    assert!(matches!(
        failures(&app),
        [StormFailed { entity: Some(by), error: StormError::UnknownEmitter(e) }]
            if *e == stranger && *by == stranger
    ));
}

#[test]
fn an_emitter_follows_its_transform_and_several_emitters_share_the_field() {
    let mut app = simulation_app(storm(5));
    let moving = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.0, 0.0, 50, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    app.world_mut().spawn((
        PetalEmitter::cuboid(Vec3::new(1.0, 0.5, 1.0), 100.0, 200, PetalKindId::new(1)),
        Transform::from_xyz(-5.0, 4.0, 0.0),
    ));
    run(&mut app, 2);
    assert_eq!(storm_of(&app).capacity(), 250);
    app.world_mut()
        .entity_mut(moving)
        .insert(Transform::from_xyz(7.0, 2.0, -3.0));
    // One frame to propagate the transform, one to move the area.
    run(&mut app, 2);
    app.world_mut()
        .write_message(BurstPetals::at(moving, Vec3::new(7.0, 2.0, -3.0), 10));
    app.world_mut().entity_mut(moving).insert(PetalEmitter {
        spawn_rate: 600.0,
        ..PetalEmitter::disk(0.0, 0.0, 50, PetalKindId::new(0))
    });
    run(&mut app, 3);
    let storm = storm_of(&app);
    let index = storm.emitter_index(moving).expect("registered");
    let slots = storm
        .field()
        .expect("field")
        .emitter_slots(index)
        .expect("slots");
    let positions: Vec<Vec3> = storm.positions().collect();
    let alive: Vec<Vec3> = slots
        .clone()
        .filter(|&s| storm.phases().nth(s) != Some(Phase::Free))
        .map(|s| positions[s])
        .collect();
    assert!(alive.len() > 10, "{} alive", alive.len());
    for p in &alive {
        // Released at (7, 2, −3), a few frames of fall and breeze away from it.
        assert!(
            p.distance(Vec3::new(7.0, 2.0, -3.0)) < 1.0,
            "petal at {p} is far from the moved emitter"
        );
    }
    assert_eq!(storm.error_count(), 0);
}

/// Before a storm is inserted the plugin's systems do not run (`run_if`), the emitter
/// waits, and a burst sent meanwhile expires as any Bevy message does (two frames) rather
/// than being applied to the storm inserted later. The components are registered for
/// reflection (inspectors, scenes).
#[test]
fn without_a_storm_the_plugin_waits_and_old_messages_expire() {
    use bevy::ecs::reflect::ReflectComponent;
    use std::time::Duration;
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        FreefallPlugin::simulation_only(),
    ))
    .insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
        Duration::from_secs_f64(common::FRAME),
    ));
    common::collect_failures(&mut app);
    app.finish();
    app.cleanup();
    let tree = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.5, 0.0, 100, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    app.world_mut()
        .write_message(BurstPetals::at(tree, Vec3::new(0.0, 3.0, 0.0), 30));
    run(&mut app, 3);
    app.insert_resource(storm(4));
    run(&mut app, 1);
    let storm = storm_of(&app);
    assert_eq!(storm.capacity(), 100);
    assert_eq!(storm.alive(), 0, "a stale burst was applied");
    assert!(failures(&app).is_empty());

    let registry = app.world().resource::<AppTypeRegistry>().read();
    for id in [
        std::any::TypeId::of::<PetalEmitter>(),
        std::any::TypeId::of::<freefall_bevy::PetalCollider>(),
        std::any::TypeId::of::<freefall_bevy::LocalWindSource>(),
    ] {
        let registration = registry.get(id).expect("registered");
        assert!(registration.data::<ReflectComponent>().is_some());
    }
}

/// An emitter, a collider and a wind source spawned in the middle of a game work from the
/// frame they are spawned in, even as the child of a cart: their `GlobalTransform` is not
/// propagated yet then (it is the identity, an emitter at the origin would be below the
/// ground), so the plugin computes it from the entity's and its parents' `Transform`s.
#[test]
fn an_emitter_spawned_on_a_cart_releases_from_its_first_frame() {
    let mut app = simulation_app(storm(6));
    run(&mut app, 3);
    let cart = app
        .world_mut()
        .spawn(Transform::from_xyz(4.0, 0.5, -2.0))
        .id();
    let tree = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.0, 6000.0, 40, PetalKindId::new(0)),
            Transform::from_xyz(0.0, 2.5, 0.0),
            ChildOf(cart),
        ))
        .id();
    app.world_mut().spawn((
        freefall_bevy::PetalCollider::Cuboid {
            half_extents: Vec3::new(0.5, 0.02, 0.5),
        },
        Transform::from_xyz(0.0, 1.0, 0.0),
        ChildOf(cart),
    ));
    run(&mut app, 1);
    let storm = storm_of(&app);
    assert!(failures(&app).is_empty(), "{:?}", failures(&app));
    assert_eq!(storm.emitter_index(tree), Some(EmitterId::new(0)));
    assert_eq!(storm.capacity(), 40);
    assert_eq!(storm.collider_count(), 1);
    let collider = storm.field().expect("field").colliders()[0].1;
    let centre = collider.signed_distance(freefall_bevy::freefall::core::glam::Vec3::new(
        4.0, 1.5, -2.0,
    ));
    // The table's top is 2 cm above its centre at (4, 1.5, −2), not at the origin.
    assert!(
        (centre + 0.02).abs() < 1e-5,
        "table centre at distance {centre}"
    );
    // Petals released in the first step, at the cart's tree, 3 m up.
    let released: Vec<Vec3> = storm
        .phases()
        .zip(storm.positions())
        .filter(|(phase, _)| *phase != Phase::Free)
        .map(|(_, p)| p)
        .collect();
    assert!(!released.is_empty(), "nothing released on the first frame");
    for p in &released {
        assert!(p.distance(Vec3::new(4.0, 3.0, -2.0)) < 0.1, "petal at {p}");
    }
}

#[test]
fn headless_storm_renders_the_reference_frame_and_its_petals_land() {
    let _gpu = render_lock();
    let (mut app, target, _tree) = render_app(FreefallPlugin::rendered(PetalRendering::Entities));
    // 4 s of storm: petals released at 3 m fall at about 1 m/s, so the first have landed.
    run(&mut app, 240);
    let storm = storm_of(&app);
    let phases: Vec<Phase> = storm.phases().collect();
    let count = |p| phases.iter().filter(|&&q| q == p).count();
    let (falling, resting) = (count(Phase::Falling), count(Phase::Resting));
    assert!(falling > 300, "{falling} petals airborne");
    assert!(resting > 100, "{resting} petals landed");
    let positions: Vec<Vec3> = storm.positions().collect();
    for (slot, phase) in phases.iter().enumerate() {
        let p = positions[slot];
        match phase {
            Phase::Resting => assert!(p.y.abs() < 1e-3, "resting petal at {p}"),
            Phase::Falling => assert!(p.y > 0.0 && p.y < 3.6, "airborne petal at {p}"),
            _ => {}
        }
    }
    // Carried by the breeze: the petals' mean x moved downwind of the emitter (x = −1).
    let alive: Vec<Vec3> = phases
        .iter()
        .zip(&positions)
        .filter(|(p, _)| **p != Phase::Free)
        .map(|(_, x)| *x)
        .collect();
    let mean_x = alive.iter().map(|p| p.x).sum::<f32>() / alive.len() as f32;
    assert!(
        mean_x > -0.3,
        "mean x {mean_x}: the breeze did not carry the petals"
    );

    let actual = capture(&mut app, target);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");

    // The petal entities show the field's petals.
    let storm = storm_of(&app);
    let positions: Vec<Vec3> = storm.positions().collect();
    let mut shown = 0;
    let mut slots = app
        .world_mut()
        .query::<(&PetalSlot, &Transform, &Visibility)>();
    for (slot, transform, visibility) in slots.iter(app.world()) {
        if *visibility != Visibility::Hidden {
            assert_eq!(transform.translation, positions[slot.slot()]);
            shown += 1;
        }
    }
    assert!(shown > 400, "{shown} petal entities visible");

    let covered = petal_coverage(&actual);
    assert!(
        (0.003..0.5).contains(&covered),
        "petals and leaves cover {:.3}% of the frame",
        covered * 100.0
    );

    assert_reference("storm_seed7", &actual, &reference_path());
    // The tolerance is not vacuous: the bare sky differs from the frame.
    let sky = image::RgbaImage::from_pixel(SIZE.0, SIZE.1, *actual.get_pixel(0, 0));
    let (_, sky_noticeable, _) = compare(&actual, &sky);
    assert!(sky_noticeable > NOTICEABLE_TOLERANCE);
}
