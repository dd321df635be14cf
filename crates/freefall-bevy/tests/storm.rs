//! The plugin inside real Bevy apps: simulation-only apps for the messages, emitters and
//! paused time, and one app rendered headless on a real GPU pipeline (lavapipe in CI:
//! `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`) whose frame is compared with the
//! reference image `tests/reference/storm_seed7.png` under a perceptual tolerance (CIE76 ΔE
//! in L*a*b*, like the viewer's headless test). On a mismatch the actual image and a
//! difference image are written under the target directory and their paths printed.
//! Regenerate the reference after an intended change of the scene (plugin, runtime,
//! synthesis or database) with
//! `FREEFALL_UPDATE_REFERENCE=1 cargo test --manifest-path crates/freefall-bevy/Cargo.toml --test storm`.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use bevy::app::PluginsState;
use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::render::RenderPlugin;
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use freefall_bevy::freefall::core::runtime::Phase;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::{
    BurstPetals, FreefallPlugin, KillPetal, PetalEmitter, PetalKindSpec, PetalSlot, PetalStorm,
    StormBuilder, StormError, Wind,
};

/// Frame length of every test app, s.
mod common;
use common::{simulation_app, FRAME};
/// Image size of the reference frame.
const SIZE: (u32, u32) = (480, 320);
/// Mean ΔE allowed over the whole image (1 ≈ just noticeable).
const MEAN_TOLERANCE: f64 = 1.0;
/// ΔE above which a pixel counts as visibly different.
const NOTICEABLE: f64 = 10.0;
/// Fraction of pixels allowed to differ visibly (a few petal edges).
const NOTICEABLE_TOLERANCE: f64 = 0.005;

/// A storm of pink petals and green leaves (few falls each, to start fast) in a 1 m/s
/// breeze along +x.
fn storm(seed: u64) -> PetalStorm {
    let mut builder = StormBuilder::new(seed);
    let spec = |preset, color, seed| PetalKindSpec {
        falls: 3,
        release_height: 3.5,
        seed,
        ..PetalKindSpec::new(preset, color)
    };
    builder
        .add_kind(&spec(Preset::petal(), Color::srgb(1.0, 0.45, 0.6), 1))
        .expect("petal kind");
    builder
        .add_kind(&spec(Preset::leaf(), Color::srgb(0.3, 0.6, 0.2), 9))
        .expect("leaf kind");
    builder
        .wind(Wind::Uniform {
            velocity: Vec3::new(1.0, 0.0, 0.0),
        })
        .build()
        .expect("storm")
}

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
        Err(StormError::InvalidParameter { name: "kinds", .. })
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
    assert_eq!(builder.add_kind(&spec).expect("custom kind"), 0);
    let bad = PetalKindSpec {
        release_height: f32::NAN,
        ..spec
    };
    assert!(matches!(
        builder.add_kind(&bad),
        Err(StormError::InvalidParameter {
            name: "release_height",
            ..
        })
    ));
    assert!(builder.build().is_ok());
}

#[test]
fn paused_time_stands_still_without_errors() {
    let mut app = simulation_app(storm(3));
    app.world_mut().spawn((
        PetalEmitter::disk(1.0, 200.0, 500, 0),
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
            PetalEmitter::disk(0.5, 0.0, 300, 0),
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    run(&mut app, 2);
    assert_eq!(storm_of(&app).alive(), 0);
    app.world_mut().write_message(BurstPetals {
        velocity: Vec3::new(0.0, 2.0, 0.0),
        kind: Some(1),
        ..BurstPetals::at(tree, Vec3::new(0.0, 3.0, 0.0), 120)
    });
    run(&mut app, 1);
    assert_eq!(storm_of(&app).alive(), 120);
    let (slot, _) = storm_of(&app)
        .nearest_airborne(Vec3::new(0.0, 3.0, 0.0), 2.0)
        .expect("finite query")
        .expect("a petal near the release point");
    app.world_mut()
        .write_message(KillPetal { slot, fade: false });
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
    let mut storm = app.world_mut().resource_mut::<PetalStorm>();
    assert_eq!(storm.error_count(), 1);
    assert!(matches!(
        storm.take_error(),
        Some(StormError::UnknownEmitter(e)) if e == stranger
    ));
}

#[test]
fn an_emitter_follows_its_transform_and_several_emitters_share_the_field() {
    let mut app = simulation_app(storm(5));
    let moving = app
        .world_mut()
        .spawn((
            PetalEmitter::disk(0.0, 0.0, 50, 0),
            Transform::from_xyz(0.0, 3.0, 0.0),
        ))
        .id();
    app.world_mut().spawn((
        PetalEmitter::cuboid(Vec3::new(1.0, 0.5, 1.0), 100.0, 200, 1),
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
        rate: 600.0,
        ..PetalEmitter::disk(0.0, 0.0, 50, 0)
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

/// CIE L*a*b* (D65) of an sRGB pixel.
fn lab(p: [u8; 3]) -> [f64; 3] {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let [r, g, b] = p.map(lin);
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// Mean ΔE, fraction of pixels above [`NOTICEABLE`], and a difference image (ΔE × 10 grey).
fn compare(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64, image::RgbaImage) {
    assert_eq!(a.dimensions(), b.dimensions(), "image sizes differ");
    let mut diff = image::RgbaImage::new(a.width(), a.height());
    let (mut sum, mut noticeable) = (0.0, 0usize);
    for ((pa, pb), out) in a.pixels().zip(b.pixels()).zip(diff.pixels_mut()) {
        let (la, lb) = (lab([pa[0], pa[1], pa[2]]), lab([pb[0], pb[1], pb[2]]));
        let de = la
            .iter()
            .zip(&lb)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        sum += de;
        if de > NOTICEABLE {
            noticeable += 1;
        }
        let v = (de * 10.0).min(255.0) as u8;
        *out = image::Rgba([v, v, v, 255]);
    }
    let n = f64::from(a.width() * a.height());
    (sum / n, noticeable as f64 / n, diff)
}

/// The captured frame, written by the screenshot observer.
#[derive(Resource, Clone, Default)]
struct Captured(Arc<Mutex<Option<image::RgbaImage>>>);

/// The headless scene: ground, a "tree" emitter, a sun with shadows, a camera rendering
/// into an image.
fn render_app() -> (App, Handle<Image>, Entity) {
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                ..default()
            })
            .set(RenderPlugin {
                // Every pipeline ready at the first frame: the frame is deterministic.
                synchronous_pipeline_compilation: true,
                ..default()
            })
            .disable::<WinitPlugin>()
            .disable::<PipelinedRenderingPlugin>(),
    )
    .add_plugins(FreefallPlugin::default())
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        FRAME,
    )))
    .insert_resource(ClearColor(Color::srgb(0.55, 0.7, 0.9)))
    .insert_resource(GlobalAmbientLight {
        brightness: 1500.0,
        ..default()
    })
    .insert_resource(storm(7))
    .init_resource::<Captured>();
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();

    let world = app.world_mut();
    let mut target = Image::new_target_texture(SIZE.0, SIZE.1, TextureFormat::Rgba8UnormSrgb, None);
    target.texture_descriptor.usage |= TextureUsages::COPY_SRC;
    let target = world.resource_mut::<Assets<Image>>().add(target);
    let ground = world
        .resource_mut::<Assets<Mesh>>()
        .add(Plane3d::default().mesh().size(12.0, 12.0));
    let grass = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(Color::srgb(0.35, 0.5, 0.3));
    world.spawn((Mesh3d(ground), MeshMaterial3d(grass)));
    let tree = world
        .spawn((
            PetalEmitter::disk(1.2, 500.0, 1500, 0).with_mix(vec![(0, 3.0), (1, 1.0)]),
            Transform::from_xyz(-1.0, 3.0, 0.0),
        ))
        .id();
    world.spawn((
        DirectionalLight {
            illuminance: 8000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(3.0, 8.0, 4.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Camera3d::default(),
        // Camera off while the storm develops: only the last frames are rendered.
        Camera {
            is_active: false,
            ..default()
        },
        RenderTarget::Image(target.clone().into()),
        Tonemapping::AcesFitted,
        Transform::from_xyz(0.0, 1.8, 4.0).looking_at(Vec3::new(0.0, 1.2, 0.0), Vec3::Y),
    ));
    (app, target, tree)
}

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/storm_seed7.png")
}

/// Petal pink or leaf green: neither the blue sky nor the grey-green ground.
fn is_petal_or_leaf(p: &image::Rgba<u8>) -> bool {
    let [r, g, b] = [i32::from(p[0]), i32::from(p[1]), i32::from(p[2])];
    (r > g + 30 && r > b + 10) || (g > r + 40 && g > b + 40)
}

#[test]
fn headless_storm_renders_the_reference_frame_and_its_petals_land() {
    let (mut app, target, _tree) = render_app();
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

    // Render: pause the clock (dt = 0, the field stands still), switch the camera on,
    // render a few frames, capture one.
    app.world_mut().resource_mut::<Time<Virtual>>().pause();
    let mut cameras = app.world_mut().query::<&mut Camera>();
    for mut camera in cameras.iter_mut(app.world_mut()) {
        camera.is_active = true;
    }
    run(&mut app, 3);
    let captured = app.world().resource::<Captured>().clone();
    let sink = captured.clone();
    app.world_mut().spawn(Screenshot::image(target)).observe(
        move |shot: On<ScreenshotCaptured>| {
            let image = &shot.image;
            let data = image.data.clone().unwrap_or_default();
            *sink.0.lock().expect("lock") =
                image::RgbaImage::from_raw(image.width(), image.height(), data);
        },
    );
    for _ in 0..10 {
        app.update();
        if captured.0.lock().expect("lock").is_some() {
            break;
        }
    }
    let actual = captured
        .0
        .lock()
        .expect("lock")
        .take()
        .expect("the screenshot arrived");
    assert_eq!(actual.dimensions(), SIZE);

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

    let covered =
        actual.pixels().filter(|p| is_petal_or_leaf(p)).count() as f64 / f64::from(SIZE.0 * SIZE.1);
    assert!(
        (0.003..0.5).contains(&covered),
        "petals and leaves cover {:.3}% of the frame",
        covered * 100.0
    );

    let path = reference_path();
    if std::env::var_os("FREEFALL_UPDATE_REFERENCE").is_some_and(|v| v == "1") {
        actual.save(&path).expect("write reference");
        eprintln!("updated reference {}", path.display());
        return;
    }
    let reference = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "cannot read {} ({e}); create it with FREEFALL_UPDATE_REFERENCE=1",
                path.display()
            )
        })
        .to_rgba8();
    let (mean, noticeable, diff) = compare(&actual, &reference);
    if mean > MEAN_TOLERANCE || noticeable > NOTICEABLE_TOLERANCE {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("freefall-bevy");
        std::fs::create_dir_all(&dir).expect("create the output dir");
        let (a, d) = (
            dir.join("storm_seed7-actual.png"),
            dir.join("storm_seed7-difference.png"),
        );
        actual.save(&a).expect("write actual");
        diff.save(&d).expect("write difference");
        panic!(
            "the frame differs from {}: mean ΔE {mean:.3} (allowed {MEAN_TOLERANCE}), \
             {:.3}% of pixels above ΔE {NOTICEABLE} (allowed {:.1}%); wrote {} and {}. If \
             the change is intended, rerun with FREEFALL_UPDATE_REFERENCE=1.",
            path.display(),
            noticeable * 100.0,
            NOTICEABLE_TOLERANCE * 100.0,
            a.display(),
            d.display()
        );
    }
    // The tolerance is not vacuous: the bare sky differs from the frame.
    let sky = image::RgbaImage::from_pixel(SIZE.0, SIZE.1, *actual.get_pixel(0, 0));
    let (_, sky_noticeable, _) = compare(&actual, &sky);
    assert!(sky_noticeable > NOTICEABLE_TOLERANCE);
}
