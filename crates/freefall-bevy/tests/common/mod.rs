//! What the plugin's test binaries share: a renderer-free app on a fixed frame clock.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use freefall_bevy::freefall::core::runtime::Phase;
use freefall_bevy::{FreefallPlugin, PetalStorm, StormFailed};

/// The fixed frame of every test app, seconds.
pub const FRAME: f64 = 1.0 / 60.0;

/// An app without a renderer, stepping [`FRAME`] per update, collecting the plugin's
/// failures ([`failures`]).
pub fn simulation_app(storm: PetalStorm) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        FreefallPlugin::simulation_only(),
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        FRAME,
    )))
    .insert_resource(storm);
    collect_failures(&mut app);
    app.finish();
    app.cleanup();
    app
}

/// Every [`StormFailed`] the plugin wrote since the app started, in order (collected by
/// [`collect_failures`]).
#[derive(Resource, Default)]
pub struct Failures(pub Vec<StormFailed>);

/// Collects the plugin's [`StormFailed`] messages into [`Failures`] at the end of each
/// frame, the way a game reads them (a `MessageReader` would see the same ones; draining
/// keeps the errors themselves, which are not `Clone`).
pub fn collect_failures(app: &mut App) {
    app.init_resource::<Failures>().add_systems(
        Last,
        |mut messages: ResMut<Messages<StormFailed>>, mut failures: ResMut<Failures>| {
            failures.0.extend(messages.drain());
        },
    );
}

/// The failures collected so far (see [`collect_failures`]).
pub fn failures(app: &App) -> &[StormFailed] {
    &app.world().resource::<Failures>().0
}

/// Where the storm's resting petals lie, in slot order.
#[allow(dead_code)] // the close-up tests' (resting, garden), not every binary's
pub fn resting_positions(storm: &PetalStorm) -> Vec<Vec3> {
    storm
        .phases()
        .zip(storm.positions())
        .filter(|(phase, _)| *phase == Phase::Resting)
        .map(|(_, p)| p)
        .collect()
}
