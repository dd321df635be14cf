//! What the headless render tests share: the seed-7 storm scene rendered on a real GPU
//! pipeline (lavapipe in CI: `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`), its
//! capture, a perceptual image comparison (CIE76 ΔE in L*a*b*) and a count of the errors
//! Bevy and wgpu log.
//!
//! Included with `#[path]` by the binaries that render (not by `mod common`, whose other
//! users have no renderer).

use freefall_bevy::freefall::prelude::PetalKindId;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use bevy::app::{Plugins, PluginsState};
use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::log::tracing::{Event, Level, Subscriber};
use bevy::log::tracing_subscriber::layer::{Context, Layer};
use bevy::log::{BoxedLayer, LogPlugin};
use bevy::prelude::*;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::render::RenderPlugin;
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use freefall_bevy::freefall::core::synthesis::Preset;
use freefall_bevy::{FreefallPlugin, PetalKindSpec, PetalLook, PetalStorm, StormBuilder, Wind};

use crate::common::FRAME;

/// Image size of the rendered frames.
pub const SIZE: (u32, u32) = (480, 320);
/// Mean ΔE allowed over the whole image (1 ≈ just noticeable).
pub const MEAN_TOLERANCE: f64 = 1.0;
/// ΔE above which a pixel counts as visibly different.
pub const NOTICEABLE: f64 = 10.0;
/// Fraction of pixels allowed to differ visibly (a few petal edges).
pub const NOTICEABLE_TOLERANCE: f64 = 0.005;

/// A storm of pink petals and green leaves (few falls each, to start fast) in a 1 m/s
/// breeze along +x.
pub fn storm(seed: u64) -> PetalStorm {
    storm_drawn_at(seed, 1.0)
}

/// [`storm`] with both kinds drawn `drawn_scale` times their size.
pub fn storm_drawn_at(seed: u64, drawn_scale: f32) -> PetalStorm {
    storm_with_looks(
        seed,
        drawn_scale,
        [PetalLook::default(), PetalLook::default()],
    )
}

/// [`storm_drawn_at`] with the petals' and the leaves' own looks.
pub fn storm_with_looks(seed: u64, drawn_scale: f32, [petal, leaf]: [PetalLook; 2]) -> PetalStorm {
    let mut builder = StormBuilder::new(seed);
    let spec = |preset, color, seed, look| PetalKindSpec {
        falls: 3,
        release_height: 3.5,
        seed,
        drawn_scale,
        look,
        ..PetalKindSpec::new(preset, color)
    };
    builder
        .add_kind(&spec(
            Preset::petal(),
            Color::srgb(1.0, 0.45, 0.6),
            1,
            petal,
        ))
        .expect("petal kind");
    builder
        .add_kind(&spec(Preset::leaf(), Color::srgb(0.3, 0.6, 0.2), 9, leaf))
        .expect("leaf kind");
    builder
        .wind(Wind::Uniform {
            velocity: Vec3::new(1.0, 0.0, 0.0),
        })
        .build()
        .expect("storm")
}

/// Errors logged (by any app of the process) since it started.
static LOGGED_ERRORS: AtomicUsize = AtomicUsize::new(0);

/// Counts the `ERROR` events that pass Bevy's log filter.
struct ErrorCounter;

impl<S: Subscriber> Layer<S> for ErrorCounter {
    fn on_event(&self, event: &Event<'_>, _: Context<'_, S>) {
        if *event.metadata().level() == Level::ERROR {
            LOGGED_ERRORS.fetch_add(1, Ordering::Relaxed);
        }
    }
}

fn error_counter(_: &mut App) -> Option<BoxedLayer> {
    Some(Box::new(ErrorCounter))
}

/// The errors Bevy, wgpu and naga logged so far in this process (shader and pipeline
/// failures, validation errors, refused storm operations are all logged as errors or
/// warnings; only errors are counted).
pub fn logged_errors() -> usize {
    LOGGED_ERRORS.load(Ordering::Relaxed)
}

/// Whether an app of this process installed the logger.
static LOGGER_INSTALLED: AtomicBool = AtomicBool::new(false);

/// Held by a test while it renders: one render app at a time (their frames are then
/// reproducible, and lavapipe's threads are not shared between two).
pub fn render_lock() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The headless scene: ground, a "tree" emitter, a sun with shadows, a camera rendering
/// into an image, the petals drawn by `plugin` (a [`headless_app`]).
pub fn render_app(plugin: FreefallPlugin) -> (App, Handle<Image>, Entity) {
    render_app_with(plugin, storm(7))
}

/// [`render_app`] with another storm.
pub fn render_app_with(plugin: FreefallPlugin, storm: PetalStorm) -> (App, Handle<Image>, Entity) {
    let (mut app, target) = headless_app(plugin, storm);
    let world = app.world_mut();
    let ground = world
        .resource_mut::<Assets<Mesh>>()
        .add(Plane3d::default().mesh().size(12.0, 12.0));
    let grass = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(Color::srgb(0.35, 0.5, 0.3));
    world.spawn((Mesh3d(ground), MeshMaterial3d(grass)));
    let tree = world
        .spawn((
            freefall_bevy::PetalEmitter::disk(1.2, 500.0, 1500, PetalKindId::new(0))
                .with_mix(vec![(PetalKindId::new(0), 3.0), (PetalKindId::new(1), 1.0)]),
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
    spawn_camera(
        &mut app,
        &target,
        Transform::from_xyz(0.0, 1.8, 4.0).looking_at(Vec3::new(0.0, 1.2, 0.0), Vec3::Y),
    );
    (app, target, tree)
}

/// A headless app (no window, every pipeline compiled at its first frame, [`FRAME`] per
/// update) with `plugins` (the freefall plugin, a game's) and `storm`, the sky colour and ambient light of the test scenes,
/// and the image a camera of [`spawn_camera`] renders into; no scene yet. The first app of
/// a process installs the logger (it counts the errors for [`logged_errors`]); later ones
/// log through it.
pub fn headless_app<M>(plugins: impl Plugins<M>, storm: PetalStorm) -> (App, Handle<Image>) {
    let mut app = App::new();
    let defaults = DefaultPlugins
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
        .disable::<PipelinedRenderingPlugin>();
    if !LOGGER_INSTALLED.swap(true, Ordering::SeqCst) {
        app.add_plugins(defaults.set(LogPlugin {
            custom_layer: error_counter,
            ..default()
        }));
    } else {
        app.add_plugins(defaults.disable::<LogPlugin>());
    }
    app.add_plugins(plugins)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
            FRAME,
        )))
        .insert_resource(ClearColor(Color::srgb(0.55, 0.7, 0.9)))
        .insert_resource(GlobalAmbientLight {
            brightness: 1500.0,
            ..default()
        })
        .insert_resource(storm)
        .init_resource::<Captured>();
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
    let mut target = Image::new_target_texture(SIZE.0, SIZE.1, TextureFormat::Rgba8UnormSrgb, None);
    target.texture_descriptor.usage |= TextureUsages::COPY_SRC;
    let target = app.world_mut().resource_mut::<Assets<Image>>().add(target);
    (app, target)
}

/// A camera at `at` rendering into `target`, switched off until [`capture`] (only the
/// captured frames are rendered).
pub fn spawn_camera(app: &mut App, target: &Handle<Image>, at: Transform) -> Entity {
    app.world_mut()
        .spawn((
            Camera3d::default(),
            Camera {
                is_active: false,
                ..default()
            },
            RenderTarget::Image(target.clone().into()),
            Tonemapping::AcesFitted,
            at,
        ))
        .id()
}

/// The captured frame, written by the screenshot observer.
#[derive(Resource, Clone, Default)]
struct Captured(Arc<Mutex<Option<image::RgbaImage>>>);

/// Pauses the clock (dt = 0, the field stands still), switches the camera on, renders a
/// few frames and captures one.
pub fn capture(app: &mut App, target: Handle<Image>) -> image::RgbaImage {
    app.world_mut().resource_mut::<Time<Virtual>>().pause();
    let mut cameras = app.world_mut().query::<&mut Camera>();
    for mut camera in cameras.iter_mut(app.world_mut()) {
        camera.is_active = true;
    }
    for _ in 0..3 {
        app.update();
    }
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
    actual
}

/// Petal pink or leaf green: neither the blue sky nor the grey-green ground.
pub fn is_petal_or_leaf(p: &image::Rgba<u8>) -> bool {
    let [r, g, b] = [i32::from(p[0]), i32::from(p[1]), i32::from(p[2])];
    (r > g + 30 && r > b + 10) || (g > r + 40 && g > b + 40)
}

/// Fraction of the frame's pixels that are petal or leaf.
pub fn petal_coverage(image: &image::RgbaImage) -> f64 {
    image.pixels().filter(|p| is_petal_or_leaf(p)).count() as f64
        / f64::from(image.width() * image.height())
}

/// The reference frame of the seed-7 storm at frame 240, drawn by the entity path with
/// petal shadows.
pub fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/storm_seed7.png")
}

/// Whether `FREEFALL_UPDATE_REFERENCE=1` asks the tests to rewrite their reference frames.
pub fn updating_references() -> bool {
    std::env::var_os("FREEFALL_UPDATE_REFERENCE").is_some_and(|v| v == "1")
}

/// The reference frame at `path` (a panic saying how to create it when it is missing).
pub fn read_reference(path: &std::path::Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| {
            panic!(
                "cannot read {} ({e}); create it with FREEFALL_UPDATE_REFERENCE=1",
                path.display()
            )
        })
        .to_rgba8()
}

/// With `FREEFALL_UPDATE_REFERENCE=1`, writes `actual` as the reference frame at `path`;
/// otherwise [`assert_alike`] with it.
pub fn assert_reference(name: &str, actual: &image::RgbaImage, path: &std::path::Path) {
    if updating_references() {
        actual.save(path).expect("write reference");
        eprintln!("updated reference {}", path.display());
    } else {
        assert_alike(name, actual, &read_reference(path));
    }
}

/// Panics, writing `{name}-actual.png`, `{name}-expected.png` and `{name}-difference.png`
/// under [`output_dir`], if `actual` and `expected` differ beyond the reference tolerance.
pub fn assert_alike(name: &str, actual: &image::RgbaImage, expected: &image::RgbaImage) {
    let (mean, noticeable, diff) = compare(actual, expected);
    if mean > MEAN_TOLERANCE || noticeable > NOTICEABLE_TOLERANCE {
        let dir = output_dir();
        let paths =
            ["actual", "expected", "difference"].map(|k| dir.join(format!("{name}-{k}.png")));
        for (image, path) in [actual, expected, &diff].iter().zip(&paths) {
            image.save(path).expect("write image");
        }
        panic!(
            "{name}: the frames differ: mean ΔE {mean:.3} (allowed {MEAN_TOLERANCE}), {:.3}% of \
             pixels above ΔE {NOTICEABLE} (allowed {:.1}%); wrote {}, {} and {}. If the change \
             is intended, rerun with FREEFALL_UPDATE_REFERENCE=1.",
            noticeable * 100.0,
            NOTICEABLE_TOLERANCE * 100.0,
            paths[0].display(),
            paths[1].display(),
            paths[2].display()
        );
    }
}

/// Where a failing comparison writes its images.
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("freefall-bevy");
    std::fs::create_dir_all(&dir).expect("create the output dir");
    dir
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
pub fn compare(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64, image::RgbaImage) {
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
