//! Petals resting on the ground, seen from close by: drawn whole, in both rendering
//! modes, at the runtime's pose with no lift of the plugin's own. The library's cupped mesh
//! used to dip below its centre, which lies on the surface, so a resting petal's middle sank
//! into the ground and a close-up showed hollow rings. The frame is compared with
//! `tests/reference/resting_closeup.png` (rendered headless on lavapipe in CI:
//! `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`; `FREEFALL_UPDATE_REFERENCE=1` rewrites
//! it). On a mismatch the frame and the difference image are written under the target
//! directory and their paths printed.

use std::path::PathBuf;

use bevy::prelude::*;
use freefall_bevy::{FreefallPlugin, PetalRendering, PetalStorm};

// The shared frame clock; its simulation-only app is not used here.
#[allow(dead_code)]
mod common;
#[path = "common/render.rs"]
#[allow(dead_code)]
mod render;
use render::{
    assert_alike, assert_reference, capture, petal_coverage, read_reference, render_app,
    render_lock,
};

/// Frames of storm before the capture (4 s: many petals on the ground).
const FRAMES: usize = 240;

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/resting_closeup.png")
}

/// The seed-7 storm after [`FRAMES`] frames, seen from 0.5 m above and beside the middle of
/// the petals lying on the ground.
fn close_up(rendering: PetalRendering) -> image::RgbaImage {
    let (mut app, target, _tree) = render_app(FreefallPlugin::rendered(rendering));
    for _ in 0..FRAMES {
        app.update();
    }
    let storm = app.world().resource::<PetalStorm>();
    let resting = common::resting_positions(storm);
    assert!(resting.len() > 50, "{} petals resting", resting.len());
    // The median resting petal in x and z: the middle of the carpet.
    let median = |f: fn(&Vec3) -> f32| {
        let mut v: Vec<f32> = resting.iter().map(f).collect();
        v.sort_by(f32::total_cmp);
        v[v.len() / 2]
    };
    let centre = Vec3::new(median(|p| p.x), 0.0, median(|p| p.z));
    let mut cameras = app
        .world_mut()
        .query_filtered::<&mut Transform, With<Camera3d>>();
    for mut camera in cameras.iter_mut(app.world_mut()) {
        *camera = Transform::from_translation(centre + Vec3::new(0.0, 0.35, 0.45))
            .looking_at(centre, Vec3::Y);
    }
    capture(&mut app, target)
}

#[test]
fn resting_petals_are_drawn_whole_at_close_range_in_both_modes() {
    let _gpu = render_lock();
    let entities = close_up(PetalRendering::Entities);
    let covered = petal_coverage(&entities);
    assert!(
        (0.01..0.9).contains(&covered),
        "petals cover {:.2}% of the close-up",
        covered * 100.0
    );
    let path = reference_path();
    assert_reference("resting_closeup_entities", &entities, &path);
    // Against the entity frame's reference (the one just written, when updating).
    let instanced = close_up(PetalRendering::Instanced);
    assert_alike(
        "resting_closeup_instanced",
        &instanced,
        &read_reference(&path),
    );
}
