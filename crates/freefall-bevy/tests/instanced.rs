//! The instanced draw (`PetalRendering::Instanced`) against the entity path on the same
//! storm (seed 7, frame 240, rendered headless on a real GPU pipeline; lavapipe in CI:
//! `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`): both draw the same petals in the
//! same places with the same lighting, the instanced petals receive the shadow of an
//! occluder, and with petal shadows on they give the entity path's reference frame
//! (`tests/reference/storm_seed7.png`, shadows included); a kind's drawn scale grows the
//! petals in both ways and moves none. On a mismatch the frames and their difference image
//! are written under the target directory and their paths printed.

use bevy::prelude::*;
use freefall_bevy::{FreefallPlugin, PetalRendering, PetalSlot, PetalStorm};

// The shared frame clock; its simulation-only app is not used here.
#[allow(dead_code)]
mod common;
#[path = "common/render.rs"]
#[allow(dead_code)]
mod render;
use render::{
    assert_alike, capture, compare, is_petal_or_leaf, logged_errors, petal_coverage,
    read_reference, reference_path, render_app, render_app_with, render_lock, storm_drawn_at,
    storm_with_looks,
};

/// Frames of storm before the capture (4 s: petals in the air and on the ground).
const FRAMES: usize = 240;

/// A slab above the storm, out of the camera's view, that shades part of it from the sun.
fn spawn_canopy(app: &mut App) -> Entity {
    let world = app.world_mut();
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::new(2.5, 0.1, 4.0));
    let material = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(Color::srgb(0.2, 0.2, 0.2));
    world
        .spawn((
            Mesh3d(mesh),
            MeshMaterial3d(material),
            Transform::from_xyz(1.75, 4.5, 1.0),
        ))
        .id()
}

/// The storm app after [`FRAMES`] frames, its petals drawn by `rendering`, casting shadows
/// or not, under the canopy or not (its entity).
fn storm_at_frame_240(
    rendering: PetalRendering,
    cast_shadows: bool,
    canopy: bool,
) -> (App, Handle<Image>, Option<Entity>) {
    let plugin = FreefallPlugin {
        cast_shadows,
        ..FreefallPlugin::rendered(rendering)
    };
    let (mut app, target, _tree) = render_app(plugin);
    let canopy = canopy.then(|| spawn_canopy(&mut app));
    for _ in 0..FRAMES {
        app.update();
    }
    let mut slots = app.world_mut().query::<&PetalSlot>();
    let entities = slots.iter(app.world()).count();
    match rendering {
        PetalRendering::Entities => assert!(entities > 0, "no petal entities"),
        PetalRendering::Instanced => assert_eq!(entities, 0, "instanced petals need none"),
    }
    (app, target, canopy)
}

fn positions(app: &App) -> Vec<Vec3> {
    app.world().resource::<PetalStorm>().positions().collect()
}

/// Mean Rec. 709 luma of the pixels where `mask` is set.
fn mean_luma(image: &image::RgbaImage, mask: &[bool]) -> f64 {
    let (sum, n) =
        image
            .pixels()
            .zip(mask)
            .filter(|(_, &m)| m)
            .fold((0.0, 0usize), |(s, n), (p, _)| {
                let [r, g, b] = [p[0], p[1], p[2]].map(f64::from);
                (s + 0.2126 * r + 0.7152 * g + 0.0722 * b, n + 1)
            });
    sum / n.max(1) as f64
}

#[test]
fn instanced_petals_match_the_entity_petals_and_receive_shadows() {
    let _gpu = render_lock();
    // Petal shadows off in both: only the canopy shades.
    let (mut app, target, _) = storm_at_frame_240(PetalRendering::Entities, false, true);
    let (entities, entity_positions) = (capture(&mut app, target), positions(&app));
    drop(app);
    let (mut app, target, canopy) = storm_at_frame_240(PetalRendering::Instanced, false, true);
    let instanced = capture(&mut app, target.clone());
    // The same storm at the same frame: what differs is only how it is drawn.
    assert_eq!(positions(&app), entity_positions);
    app.world_mut().despawn(canopy.expect("a canopy"));
    let unshaded = capture(&mut app, target);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");

    let (covered, expected) = (petal_coverage(&instanced), petal_coverage(&entities));
    assert!(
        (0.003..0.5).contains(&covered) && (covered / expected - 1.0).abs() < 0.1,
        "instanced petals cover {:.3}% of the frame, entity petals {:.3}%",
        covered * 100.0,
        expected * 100.0
    );
    assert_alike("instanced_canopy", &instanced, &entities);

    // Shadows received: with the canopy gone the same petal pixels are brighter.
    let petals: Vec<bool> = unshaded.pixels().map(is_petal_or_leaf).collect();
    let (lit, shaded) = (
        mean_luma(&unshaded, &petals),
        mean_luma(&instanced, &petals),
    );
    assert!(
        shaded < 0.9 * lit,
        "petal luma {shaded:.1} under the canopy, {lit:.1} without: no shadow received"
    );
}

#[test]
fn instanced_petals_cast_the_reference_frames_shadows() {
    let _gpu = render_lock();
    let reference = read_reference(&reference_path());
    let (mut app, target, _) = storm_at_frame_240(PetalRendering::Instanced, true, false);
    let cast = capture(&mut app, target);
    drop(app);
    let (mut app, target, _) = storm_at_frame_240(PetalRendering::Instanced, false, false);
    let uncast = capture(&mut app, target);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");

    assert_alike("instanced_shadows", &cast, &reference);
    // Not vacuous: without the petals' shadows the frame is farther from the reference.
    let (cast_mean, cast_noticeable, _) = compare(&cast, &reference);
    let (uncast_mean, uncast_noticeable, _) = compare(&uncast, &reference);
    assert!(
        uncast_noticeable > 2.0 * cast_noticeable.max(1e-4),
        "without petal shadows {:.3}% of the pixels differ (mean ΔE {uncast_mean:.3}), with \
         them {:.3}% (mean ΔE {cast_mean:.3})",
        uncast_noticeable * 100.0,
        cast_noticeable * 100.0
    );
}

#[test]
fn a_drawn_scale_grows_the_petals_in_both_modes_and_moves_none() {
    let _gpu = render_lock();
    const SCALE: f32 = 2.0;
    let frame = |rendering, drawn_scale| {
        let plugin = FreefallPlugin {
            cast_shadows: false,
            ..FreefallPlugin::rendered(rendering)
        };
        let (mut app, target, _tree) = render_app_with(plugin, storm_drawn_at(7, drawn_scale));
        for _ in 0..FRAMES {
            app.update();
        }
        let bits: Vec<[u32; 3]> = positions(&app)
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect();
        (capture(&mut app, target), bits)
    };
    let (true_size, true_positions) = frame(PetalRendering::Instanced, 1.0);
    let (instanced, instanced_positions) = frame(PetalRendering::Instanced, SCALE);
    let (entities, entity_positions) = frame(PetalRendering::Entities, SCALE);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");
    // The physics is the true size's, bit for bit.
    assert!(!true_positions.is_empty());
    assert_eq!(instanced_positions, true_positions);
    assert_eq!(entity_positions, true_positions);

    // The drawn area grows about as the square of the scale (a little less: the larger
    // petals hide more of each other).
    let coverage = [&true_size, &instanced, &entities].map(petal_coverage);
    let growth = coverage[1] / coverage[0];
    println!(
        "petal coverage: {:.3}% at true size, {:.3}% instanced and {:.3}% as entities at \
         {SCALE}x: {growth:.2}x",
        coverage[0] * 100.0,
        coverage[1] * 100.0,
        coverage[2] * 100.0
    );
    let square = f64::from(SCALE * SCALE);
    assert!(
        (0.7 * square..1.1 * square).contains(&growth),
        "drawn {SCALE}x, the petals cover {growth:.2}x the pixels (expected about {square})"
    );
    // Both ways draw the grown petals alike.
    assert!(
        (coverage[2] / coverage[1] - 1.0).abs() < 0.1,
        "grown petals cover {:.3}% instanced, {:.3}% as entities",
        coverage[1] * 100.0,
        coverage[2] * 100.0
    );
    assert_alike("drawn_scale", &instanced, &entities);
}

/// The texture the look test puts on the pink petals: its first half along the petal's
/// length (u < 0.5) black, the rest white.
const HALF_BLACK: Handle<Image> = bevy::asset::uuid_handle!("6c1f2a0e-8f43-4b7e-9d0a-1f5e3c2b7a91");

fn half_black_image() -> Image {
    use bevy::asset::RenderAssetUsages;
    use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
    let (w, h) = (8u32, 2u32);
    let data: Vec<u8> = (0..w * h)
        .flat_map(|i| {
            if i % w < w / 2 {
                [0, 0, 0, 255]
            } else {
                [255; 4]
            }
        })
        .collect();
    Image::new(
        Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::RENDER_WORLD,
    )
}

/// The seed-7 storm with its own looks: the pink petals half black (a texture) and glossy,
/// the leaves half metallic and glowing faintly red.
fn storm_with_own_looks() -> PetalStorm {
    use freefall_bevy::PetalLook;
    let striped = PetalLook {
        base_color_texture: Some(HALF_BLACK),
        perceptual_roughness: 0.3,
        ..PetalLook::default()
    };
    let glowing = PetalLook {
        metallic: 0.5,
        emissive: LinearRgba::rgb(0.4, 0.0, 0.0),
        ..PetalLook::default()
    };
    storm_with_looks(7, 1.0, [striped, glowing])
}

#[test]
fn a_kinds_own_look_is_drawn_alike_in_both_modes() {
    let _gpu = render_lock();
    let reference = read_reference(&reference_path());
    let frame = |rendering| {
        let (mut app, target, _tree) =
            render_app_with(FreefallPlugin::rendered(rendering), storm_with_own_looks());
        app.world_mut()
            .resource_mut::<Assets<Image>>()
            .insert(&HALF_BLACK, half_black_image())
            .expect("insert the texture");
        for _ in 0..FRAMES {
            app.update();
        }
        capture(&mut app, target)
    };
    let instanced = frame(PetalRendering::Instanced);
    let entities = frame(PetalRendering::Entities);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");
    // The same look through the StandardMaterial of the entity path and the instanced
    // shader's parameters: the same texture mapping, the same lighting.
    assert_alike("petal_look", &instanced, &entities);
    // And not the default look (the reference frame: the same storm, plain petals): half of
    // every pink petal is black now, and the leaves' red glow turns them from leaf green to
    // yellow-brown, so most petal and leaf pixels change and few still read as either.
    let (mean, noticeable, _) = compare(&instanced, &reference);
    let (plain, looked) = (petal_coverage(&reference), petal_coverage(&instanced));
    println!(
        "own look vs plain: mean ΔE {mean:.3}, {:.3}% of pixels noticeably different; petal \
         and leaf pixels {:.3}% plain, {:.3}% with the looks",
        noticeable * 100.0,
        plain * 100.0,
        looked * 100.0
    );
    assert!(
        noticeable > 0.5 * plain,
        "the looks changed only {:.3}% of the pixels",
        noticeable * 100.0
    );
    assert!(
        looked < 0.85 * plain,
        "petal and leaf pixels: {:.3}% with the looks, {:.3}% plain",
        looked * 100.0,
        plain * 100.0
    );
}
