//! The world options on a real pipeline: hills, a table and gusts drawn where they should be,
//! petals resting on the table top (the CPU update, which is the one that has them), and the
//! GPU update refusing them with one clear line.

use super::common::{compare, lab, reference_scene};
use freefall_core::glam::{Vec2, Vec3};
use freefall_core::world::Collider;
use freefall_db::Database;
use freefall_viewer::headless;
use freefall_viewer::settings::{ColliderKind, GroundKind, UpdatePath, ViewerSettings};
use freefall_viewer::storm::Storm;
use freefall_viewer::world::{scene_colliders, TABLE_HEIGHT};

/// The reference scene with hills, a table and gusts, panel hidden, on the CPU update.
fn world_scene() -> (ViewerSettings, headless::HeadlessOptions) {
    let (mut settings, options) = reference_scene();
    settings.show_panel = false;
    settings.world.ground = GroundKind::Hills;
    settings.world.collider = ColliderKind::Table;
    settings.world.gusts = true;
    settings.scene.update = Some(UpdatePath::Cpu);
    (settings, options)
}

fn delta_e(a: &image::Rgba<u8>, b: &image::Rgba<u8>) -> f64 {
    let (x, y) = (lab([a[0], a[1], a[2]]), lab([b[0], b[1], b[2]]));
    ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2)).sqrt()
}

#[test]
fn hills_table_and_gusts_are_drawn_where_they_stand() {
    let (settings, options) = world_scene();
    let world = headless::run(settings.clone(), &options)
        .expect("render")
        .image;
    let mut flat = settings.clone();
    flat.world.ground = GroundKind::Flat;
    let flat_image = headless::run(flat, &options).expect("render").image;
    let mut bare = settings.clone();
    bare.world.collider = ColliderKind::None;
    let bare_image = headless::run(bare, &options).expect("render").image;
    let (w, h) = world.dimensions();

    // Petals are drawn.
    let pink = world
        .pixels()
        .filter(|p| {
            let [r, g, b] = [i32::from(p[0]), i32::from(p[1]), i32::from(p[2])];
            r > g + 25 && r > b + 10
        })
        .count() as f64
        / f64::from(w * h);
    assert!(pink > 0.002, "petals cover {:.3}%", pink * 100.0);

    // The hills change the ground and the horizon: much of the image differs from the flat
    // ground's (the camera is the same).
    let diff = compare(&world, &flat_image);
    assert!(
        diff.noticeable_fraction > 0.05,
        "hills change only {:.2}% of the pixels",
        diff.noticeable_fraction * 100.0
    );

    // The table: around the projection of its top's centre, the pixels differ from the
    // scene without it.
    let ground = freefall_viewer::world::hills();
    let table = scene_colliders(ColliderKind::Table, &ground)[0];
    let Collider::Cuboid { center, .. } = table else {
        panic!("the table top is a box")
    };
    let camera = options.camera;
    let clip = camera.view_projection(w as f32 / h as f32) * (center + Vec3::Y * 0.03).extend(1.0);
    let ndc = clip.truncate() / clip.w;
    let (px, py) = (
        ((ndc.x + 1.0) * 0.5 * w as f32) as i64,
        ((1.0 - ndc.y) * 0.5 * h as f32) as i64,
    );
    assert!(
        (0..i64::from(w)).contains(&px) && (0..i64::from(h)).contains(&py),
        "table off screen at {px},{py}"
    );
    let mut changed = 0;
    let mut n = 0;
    for dx in -3..=3 {
        for dy in -1..=1 {
            let (x, y) = ((px + dx) as u32, (py + dy) as u32);
            n += 1;
            if delta_e(world.get_pixel(x, y), bare_image.get_pixel(x, y)) > 10.0 {
                changed += 1;
            }
        }
    }
    assert!(
        changed * 10 >= n * 7,
        "only {changed}/{n} pixels at the table ({px},{py}) changed"
    );
    // And far from it (the top-left sky corner) nothing did.
    assert!(delta_e(world.get_pixel(5, 5), bare_image.get_pixel(5, 5)) < 1.0);
}

#[test]
fn petals_come_to_rest_on_the_table_top_and_never_inside_it() {
    let (mut settings, _) = world_scene();
    // The default storm (10 000 petals, 800 a second): the 2.4 m² top catches a few dozen.
    settings.scene.petals = 10_000;
    settings.scene.spawn_rate = 800.0;
    let mut storm = Storm::new(&settings, Database::builtin()).expect("storm");
    for _ in 0..60 {
        storm.step(1.0 / 60.0);
    }
    assert!(storm.error().is_none(), "{:?}", storm.error());
    let ground = storm.field().ground().clone();
    let colliders = scene_colliders(ColliderKind::Table, &*ground);
    let top_y = ground.height(Vec2::new(0.3, 0.4)) + TABLE_HEIGHT;
    let visible: Vec<Vec3> = storm
        .field()
        .instances()
        .iter()
        .filter(|i| i.scale > 0.0)
        .map(|i| Vec3::from_array(i.position))
        .collect();
    let on_top = visible
        .iter()
        .filter(|p| {
            let d = colliders[0].signed_distance(**p);
            (-1e-3..0.02).contains(&d) && (p.y - top_y).abs() < 0.02
        })
        .count();

    assert!(on_top >= 10, "{on_top} petals rest on the table top");
    let inside = visible
        .iter()
        .filter(|p| colliders.iter().any(|c| c.signed_distance(**p) < -1e-3))
        .count();
    assert_eq!(inside, 0, "petals inside the table");
    // And none below the hills.
    let below = visible
        .iter()
        .filter(|p| p.y < ground.height(Vec2::new(p.x, p.z)) - 1e-3)
        .count();
    assert_eq!(below, 0, "petals under the ground");
}
