//! The `garden` example played headless (rendered on a real GPU pipeline; lavapipe in CI:
//! `WGPU_BACKEND=vulkan`, `. scripts/runtime-env.sh`) with scripted actions instead of keys:
//! a shake raises the airborne count by the burst, a gust blows the petals east of it
//! downwind, two catches in one frame take two different petals that are gone for good,
//! pausing freezes every petal and the cart, no petal is ever below the hills, and a
//! close-up of petals resting on the table and the hills is compared with
//! `tests/reference/garden_closeup.png` (whole petals, no hollow rings;
//! `FREEFALL_UPDATE_REFERENCE=1` rewrites it; on a mismatch the frame and the difference
//! image are written under the target directory and their paths printed).

use std::collections::HashMap;
use std::path::PathBuf;

use bevy::prelude::*;
use freefall_bevy::freefall::core::runtime::Phase;
use freefall_bevy::{FreefallPlugin, PetalStorm};

#[allow(dead_code)]
mod common;
#[path = "../examples/garden/game.rs"]
mod game;
#[path = "common/render.rs"]
#[allow(dead_code)]
mod render;
use common::{collect_failures, failures};
use game::{Garden, GardenAction, GardenPlugin};
use render::{
    assert_reference, capture, headless_app, logged_errors, petal_coverage, render_lock,
    spawn_camera,
};

fn storm_of(app: &App) -> &PetalStorm {
    app.world().resource::<PetalStorm>()
}

fn garden(app: &App) -> &Garden {
    app.world().resource::<Garden>()
}

/// Steps `frames` frames, checking after each that no live petal is below the hills (1 µm
/// of rounding allowed); returns the largest depth seen (≤ 0: none below).
fn play(app: &mut App, frames: usize) -> f32 {
    let mut deepest = f32::NEG_INFINITY;
    for _ in 0..frames {
        app.update();
        let storm = storm_of(app);
        for (phase, p) in storm.phases().zip(storm.positions()) {
            if phase != Phase::Free {
                deepest = deepest.max(storm.height_at(p.xz()) - p.y);
            }
        }
    }
    assert!(deepest <= 1e-6, "a petal was {deepest} m below the hills");
    deepest
}

/// The airborne petals by slot.
fn airborne(storm: &PetalStorm) -> HashMap<usize, Vec3> {
    storm
        .phases()
        .zip(storm.positions())
        .enumerate()
        .filter(|(_, (phase, _))| *phase == Phase::Falling)
        .map(|(slot, (_, p))| (slot, p))
        .collect()
}

/// The mean move along x over `frames` frames of the petals airborne now, east of `from`
/// and within 3 m of it, that are still airborne then; and how many there were.
fn mean_drift_east_of(app: &mut App, from: Vec3, frames: usize) -> (f32, usize) {
    let before: HashMap<usize, Vec3> = airborne(storm_of(app))
        .into_iter()
        .filter(|(_, p)| p.x > from.x && p.distance(from) < 3.0)
        .collect();
    play(app, frames);
    let after = airborne(storm_of(app));
    let moves: Vec<f32> = before
        .iter()
        .filter_map(|(slot, p)| after.get(slot).map(|q| q.x - p.x))
        .collect();
    (
        moves.iter().sum::<f32>() / moves.len().max(1) as f32,
        moves.len(),
    )
}

fn world_position(app: &mut App, entity: Entity) -> Vec3 {
    app.world_mut()
        .query::<&GlobalTransform>()
        .get(app.world(), entity)
        .expect("a transform")
        .translation()
}

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/garden_closeup.png")
}

#[test]
fn a_scripted_garden_session_shakes_blows_catches_pauses_and_rests_on_the_hills() {
    let _gpu = render_lock();
    let (mut app, target) = headless_app(
        (FreefallPlugin::default(), GardenPlugin),
        game::storm().expect("the garden's storm"),
    );
    collect_failures(&mut app);
    let camera = spawn_camera(&mut app, &target, Transform::default());
    let act = |app: &mut App, action| {
        app.world_mut().write_message(action);
    };

    // The tree sheds petals as the cart rolls.
    play(&mut app, 150);
    let shed = storm_of(&app).alive();
    assert!(shed > 100, "{shed} petals shed in 2.5 s");

    // A shake: the burst is in the air at once.
    let before = storm_of(&app).airborne();
    act(&mut app, GardenAction::Shake);
    play(&mut app, 1);
    let after = storm_of(&app).airborne();
    assert!(
        after >= before + game::SHAKE_COUNT - 5,
        "airborne {before} before the shake, {after} after"
    );

    // The drift of the petals east of where the gust will blow from, first in still air,
    // then in the gust.
    let tree = garden(&app).tree;
    let from = world_position(&mut app, tree) + Vec3::new(-1.5, -1.0, 0.0);
    let (calm, calm_n) = mean_drift_east_of(&mut app, from, 30);
    act(&mut app, GardenAction::Gust);
    play(&mut app, 1);
    let gust = *garden(&app).gusts.last().expect("a gust");
    let from = world_position(&mut app, gust);
    let (blown, blown_n) = mean_drift_east_of(&mut app, from, 30);
    println!(
        "mean drift over 0.5 s east of the gust: {calm:.3} m in still air ({calm_n} petals), \
         {blown:.3} m in the gust ({blown_n} petals)"
    );
    assert!(calm_n > 30 && blown_n > 30, "{calm_n} and {blown_n} petals");
    assert!(
        blown > 0.3 && blown > calm + 0.25,
        "the gust moved the petals {blown} m downwind (still air: {calm} m)"
    );
    // The gust blows itself out and is despawned; the storm drops its source.
    play(&mut app, 200);
    assert_eq!(storm_of(&app).local_wind_count(), 0);

    // Pause: every petal and the cart stand still.
    act(&mut app, GardenAction::TogglePause);
    play(&mut app, 1);
    let cart = garden(&app).cart;
    let frozen: Vec<Vec3> = storm_of(&app).positions().collect();
    let cart_at = world_position(&mut app, cart);
    play(&mut app, 30);
    assert_eq!(storm_of(&app).positions().collect::<Vec<_>>(), frozen);
    assert_eq!(world_position(&mut app, cart), cart_at);

    // Two catches in one frame: two different petals, gone, and not found again.
    act(&mut app, GardenAction::Catch);
    act(&mut app, GardenAction::Catch);
    play(&mut app, 1);
    let caught = garden(&app).caught.clone();
    assert_eq!(caught.len(), 2, "{caught:?}");
    assert_ne!(caught[0].0, caught[1].0);
    let storm = storm_of(&app);
    for &(slot, _) in &caught {
        assert_eq!(storm.phases().nth(slot), Some(Phase::Free));
    }
    let net = garden(&app).net;
    let net = world_position(&mut app, net);
    let next = storm_of(&app)
        .nearest_airborne(net, game::NET_REACH)
        .expect("a finite query");
    assert!(next.is_none_or(|(slot, _)| caught.iter().all(|&(s, _)| s != slot)));
    // Resume: the petals move again.
    act(&mut app, GardenAction::TogglePause);
    play(&mut app, 2);
    assert_ne!(storm_of(&app).positions().collect::<Vec<_>>(), frozen);

    // Let the petals settle, then look closely at the table and the hills behind it.
    play(&mut app, 150);
    let storm = storm_of(&app);
    let resting = common::resting_positions(storm);
    let top = game::TABLE_TOP + Vec3::Y * game::TABLE_HALF.y;
    let on_table = resting
        .iter()
        .filter(|p| {
            (p.x - top.x).abs() < game::TABLE_HALF.x
                && (p.z - top.z).abs() < game::TABLE_HALF.z
                && (p.y - top.y).abs() < 0.01
        })
        .count();
    println!("{} petals resting, {on_table} on the table", resting.len());
    assert!(on_table >= 10, "{on_table} petals on the table");
    assert!(resting.len() >= on_table + 100, "{} resting", resting.len());
    assert!(failures(&app).is_empty(), "{:?}", failures(&app));

    *app.world_mut()
        .get_mut::<Transform>(camera)
        .expect("the camera") = Transform::from_translation(top + Vec3::new(0.2, 0.8, 0.5))
        .looking_at(top + Vec3::new(-0.2, -0.45, -0.75), Vec3::Y);
    let close_up = capture(&mut app, target);
    assert_eq!(logged_errors(), 0, "Bevy or wgpu logged errors");
    let covered = petal_coverage(&close_up);
    assert!(
        (0.005..0.9).contains(&covered),
        "petals cover {:.2}% of the close-up",
        covered * 100.0
    );
    assert_reference("garden_closeup", &close_up, &reference_path());
}
