//! What the plugin's test binaries share: a renderer-free app on a fixed frame clock.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use freefall_bevy::{FreefallPlugin, PetalStorm};

/// The fixed frame of every test app, seconds.
pub const FRAME: f64 = 1.0 / 60.0;

/// An app without a renderer, stepping [`FRAME`] per update.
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
    app.finish();
    app.cleanup();
    app
}
