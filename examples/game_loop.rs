//! A game's frame loop around a `PetalField`: a tree that sheds petals and leaves, a key
//! that shakes it (a burst of 500 thrown petals), a player who catches the nearest petal
//! within reach, and a pause key (the engine then reports dt = 0).
//!
//! There is no window here, so the key presses come from a scripted timeline and the
//! "renderer" just counts what it would draw per petal kind (`instances()` with the parallel
//! `slot_kinds()`, each kind drawn with its own mesh and aspect ratio).
//!
//! ```sh
//! cargo run --release --example game_loop
//! ```

use freefall::core::glam::Vec3;
use freefall::core::runtime::{
    Burst, EmitterArea, EmitterConfig, EmitterId, FieldConfig, MotionLibrary, PetalField, Removal,
    SynthesizedFalls,
};
use freefall::core::synthesis::{Preset, Synthesizer};
use freefall::core::wind::{WindField, WindFieldConfig};
use freefall::db::Database;

/// What the player pressed, and when (seconds of wall-clock game time).
#[derive(Clone, Copy, Debug)]
enum Key {
    /// Shake the tree: a burst of petals thrown up and outwards.
    Shake,
    /// Reach out and catch the nearest airborne petal.
    Catch,
    /// Toggle pause.
    Pause,
}

const SCRIPT: [(f64, Key); 10] = [
    (1.0, Key::Shake),
    (2.5, Key::Catch),
    (2.6, Key::Catch),
    (3.0, Key::Pause),
    (4.0, Key::Pause),
    (4.2, Key::Catch),
    (4.5, Key::Shake),
    (5.5, Key::Catch),
    (6.0, Key::Catch),
    (6.5, Key::Catch),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Load time: pools of synthesized falls (physics: Markov chain + motion graph over the
    // built-in segment database), a turbulent wind, one emitter under the canopy.
    let synth = Synthesizer::new(Database::builtin().segment_set());
    let mut motions = MotionLibrary::new(60.0)?;
    let petals = SynthesizedFalls {
        tint: [1.0, 0.72, 0.80, 1.0],
        count: 12,
        release_height: 6.0,
        seed: 1,
    };
    let leaves = SynthesizedFalls {
        tint: [0.35, 0.55, 0.20, 1.0],
        count: 6,
        seed: 50,
        ..petals
    };
    let petal = motions.add_synthesized(&synth, &Preset::petal(), &petals)?;
    let leaf = motions.add_synthesized(&synth, &Preset::leaf(), &leaves)?;
    let wind = WindField::generate(&WindFieldConfig {
        mean_speed: 2.0,
        seed: 5,
        ..WindFieldConfig::default()
    })?;
    let canopy = Vec3::new(0.0, 4.0, 0.0);
    let area = EmitterArea::Disk {
        center: canopy,
        radius: 2.0,
    };
    let mut tree = EmitterConfig::new(area, 40.0, 3000, petal);
    tree.mix = vec![(petal, 4.0), (leaf, 1.0)];
    tree.soft_cap = Some(600); // steady shedding stays light; shakes may go past it
    let mut config = FieldConfig::new(42, vec![tree]);
    config.orientation_noise.reference_speed = wind.gust_rms() as f32;
    let mut field = PetalField::new(config, motions)?.with_wind(wind);

    // The player stands under the canopy, hands up at 2 m, with 1 m of reach.
    let hands = Vec3::new(0.5, 2.0, 0.0);
    let reach = 1.0;

    let frame_dt = 1.0 / 60.0;
    let mut paused = false;
    let mut script = SCRIPT.iter().peekable();
    let mut caught = 0;
    for frame in 0..480u32 {
        let now = f64::from(frame) * f64::from(frame_dt);
        while let Some(&&(at, key)) = script.peek() {
            if at > now {
                break;
            }
            script.next();
            match key {
                Key::Shake => {
                    let burst = Burst::in_area(area, 500)
                        .with_velocity(Vec3::new(1.5, 2.0, 0.0))
                        .with_kind(petal);
                    let released = field.burst(EmitterId::new(0), &burst)?;
                    println!("t = {now:.2} s: shake, {released} petals released");
                }
                Key::Catch => match field.nearest_airborne(hands, reach)? {
                    Some((slot, position)) => {
                        let petal_info = field.petal(slot)?.expect("airborne slot is alive");
                        field.kill(slot, Removal::Immediate)?;
                        caught += 1;
                        println!(
                            "t = {now:.2} s: caught a {} aged {:.2} s at {:.2?} m",
                            field.motions().kinds()[petal_info.kind.index()].name,
                            petal_info.age,
                            position.to_array()
                        );
                    }
                    None => println!("t = {now:.2} s: nothing within {reach} m"),
                },
                Key::Pause => {
                    paused = !paused;
                    println!(
                        "t = {now:.2} s: {}",
                        if paused { "paused" } else { "resumed" }
                    );
                }
            }
        }
        // A paused engine reports dt = 0: the field stands still, nothing is an error.
        let dt = if paused { 0.0 } else { frame_dt };
        field.step(dt)?;

        // The renderer: one instance buffer, drawn per kind with its own mesh.
        if frame % 60 == 59 {
            let mut per_kind = [0usize; 2];
            for (inst, &kind) in field.instances().iter().zip(field.slot_kinds()) {
                if inst.scale > 0.0 {
                    per_kind[kind as usize] += 1;
                }
            }
            let kinds = field.motions().kinds();
            println!(
                "t = {:.2} s (field {:.2} s): {} {}s (aspect {:.2}), {} {}s (aspect {:.2}), \
                 {} airborne",
                now + f64::from(frame_dt),
                field.time(),
                per_kind[petal.index()],
                kinds[petal.index()].name,
                kinds[petal.index()].aspect(),
                per_kind[leaf.index()],
                kinds[leaf.index()].name,
                kinds[leaf.index()].aspect(),
                field.airborne()
            );
        }
    }
    println!("caught {caught} petals");
    Ok(())
}
