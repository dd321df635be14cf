//! The petal storm the viewer shows: the freefall runtime's [`PetalField`] and the wind it
//! falls through, built from the panel's [`ViewerSettings`], stepped and drawn once per frame.
//!
//! How the settings map onto the core:
//!
//! | panel | core |
//! |---|---|
//! | object preset / custom body | [`freefall_core::synthesis::Preset`] (`by_name`, or `Preset::custom` once a value is edited) |
//! | — | [`MotionLibrary`]: [`MOTIONS_PER_PRESET`] falls synthesized over the chosen database (built-in, or `--db FILE`), seeds `seed, seed + 1, …`, released from the emitter height |
//! | mean speed, direction | [`WindFieldConfig::mean_speed`] at [`WIND_REFERENCE_HEIGHT`], `downwind_xz = (cos θ, sin θ)` |
//! | terrain roughness | [`WindFieldConfig::roughness`] z0 (log law, eq. 5.6; height scaling, eq. 5.10) |
//! | gustiness | turbulence intensity σ_u / U: the field's spectral levels rescaled ([`WindField::with_turbulence_intensity`]) |
//! | orientation noise | [`OrientationNoise::max_angle`] W of eq. 5.11, `reference_speed` = the wind's `gust_rms()` |
//! | petals, spawn rate | one emitter's `budget` and `spawn_rate` |
//! | emitter height, radius | an [`EmitterArea::Disk`] at that height, shifted upwind by half the expected drift so the storm stays in view |
//! | seed | the field's seed; the wind plane's and the motions' seeds derive from it |
//! | prewarm | [`PetalField::prewarm`] through one [`FieldConfig::petal_lifetime`] (fall, rest, fade) before the first frame |
//! | ground | [`PetalField::set_ground`] with the hills' [`freefall_core::world::Heightfield`] ([`crate::world::hills`]); flat is the field's own y = 0 |
//! | collider | [`PetalField::add_collider`] for each of [`crate::world::scene_colliders`] (a table: top and four legs; a sphere) |
//! | gusts, calm / gust seconds, strength | the wind wrapped in a [`GustEnvelope`] ([`GustConfig`](freefall_core::wind::GustConfig) `mean_calm`, `mean_gust`, gust factors `strength` on the mean and `strength` × 2/1.4 on the fluctuations, the core's default calm factors and ramp) |
//! | pick-up speed | [`FieldConfig::pickup_speed`] |
//! | B key, `--blast-at` | a [`RadialBlast`] in a [`LocalWind`] over the wind (CPU path only), triggered at field time |
//!
//! The wind plane is [`WIND_PLANE_SIZE`]² nodes 1 m apart (a 128 m periodic tile), Kolmogorov
//! β = 5/3.

use crate::error::ViewerError;
use crate::gpu_update::GpuUpdate;
use crate::settings::{UpdatePath, ViewerSettings};
use freefall_core::glam::Vec3;
use freefall_core::runtime::{
    EmitterArea, EmitterConfig, EmitterId, FieldConfig, Instance, MotionLibrary, OrientationNoise,
    PetalField, RuntimeError, SynthesizedFalls,
};
use freefall_core::synthesis::Synthesizer;
use freefall_core::wind::{
    FieldLayout, GustEnvelope, LocalWind, RadialBlast, WindField, WindFieldConfig, WindSample,
    WindSource, KOLMOGOROV_BETA,
};
use freefall_db::Database;
use std::io::Write as _;
use std::sync::Arc;

/// Synthesized falls per preset: enough that neighbouring petals rarely share a motion.
pub const MOTIONS_PER_PRESET: usize = 32;
/// Nodes per side of the wind plane.
pub const WIND_PLANE_SIZE: usize = 128;
/// Node spacing of the wind plane, m.
pub const WIND_SPACING: f64 = 1.0;
/// Height of the mean wind speed the panel sets, m (the meteorological standard).
pub const WIND_REFERENCE_HEIGHT: f64 = 10.0;
/// Pose-table rate of the motion library, Hz.
const MOTION_SAMPLE_RATE: f32 = 60.0;
/// The synthesized falls start this much above the emitter, m, so that one play still spans
/// the release height after the runtime trims the landing.
const RELEASE_MARGIN: f64 = 0.5;
/// Longest prewarm, simulated seconds (a coin in water takes ~40 s for 6 m).
const MAX_PREWARM: f32 = 45.0;
/// Frame length of the prewarm steps, s: 8 sub-steps of 1/16 s each. That is four times the
/// runtime's own sub-step (1/60 s), which quarters the cost of a prewarm (≈ 5 µs per petal per
/// simulated second on two cores) at a cost in accuracy that nobody sees: petals released in
/// the same sub-step start 1/16 s × U ≈ 5 cm apart in height, well inside their flutter.
const PREWARM_FRAME: f32 = 0.5;
/// Peak volume flux of a blast, m³/s: 6 m/s outwards 3 m from the centre, 2.4 m/s at 5 m.
pub const BLAST_FLUX: f32 = 800.0;
/// Core radius of a blast, m.
pub const BLAST_CORE_RADIUS: f32 = 1.0;
/// Decay time of a blast, s.
pub const BLAST_DECAY: f32 = 1.5;
/// Height of a blast's centre above the ground, m (a point source needs to sit above it).
pub const BLAST_HEIGHT: f32 = 0.3;

/// The running petal storm. See the module documentation.
pub struct Storm {
    field: PetalField,
    wind: Arc<WindField>,
    start_time: f64,
    failure: Option<String>,
    /// The GPU update, once attached ([`Storm::attach_gpu`]); the CPU field is then only the
    /// configuration and the wind.
    gpu: Option<GpuStorm>,
    /// Prewarm still to run on the GPU (seconds, frame length) for a GPU-path storm.
    gpu_prewarm: Option<(f32, f32)>,
    /// The path the settings asked for when it was built.
    built_for: UpdatePath,
    /// The blast the B key and `--blast-at` fire (CPU path only).
    blast: Option<Arc<RadialBlast>>,
    /// The hills and colliders to draw, and an id that changes with every build.
    world_mesh: (u64, crate::world::WorldMesh),
}

/// Ids of the world meshes, so the renderer uploads each one once.
static MESH_IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// The compute-pass update and the device it runs on.
struct GpuStorm {
    update: GpuUpdate,
    device: wgpu::Device,
    queue: wgpu::Queue,
}

impl std::fmt::Debug for Storm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Storm")
            .field("field", &self.field)
            .field("wind_speed", &self.wind.reference_speed())
            .field("turbulence_intensity", &self.wind.turbulence_intensity())
            .field("failure", &self.failure)
            .finish_non_exhaustive()
    }
}

/// splitmix64, to derive independent seeds (wind, motions) from the scene seed.
fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The spawn rate (petals per second) at which `petals` would all be alive, with the
/// runtime's default timings, for a fall from `height` metres at the mean descent speed
/// `descent` (m/s): [`FieldConfig::steady_spawn_rate`] of the mean fall (the panel's hint).
/// `None` for a height or speed that gives no finite fall time.
pub fn steady_spawn_rate(petals: u32, height: f64, descent: f64) -> Option<f64> {
    FieldConfig::new(0, Vec::new())
        .steady_spawn_rate(petals as usize, (height / descent) as f32)
        .ok()
        .map(f64::from)
}

/// The wind field of the panel's wind settings, its gusts rescaled to the panel's
/// gustiness (turbulence intensity σ_u / U).
///
/// # Errors
/// [`ViewerError::Wind`] for settings the core rejects (z0 not below the reference height,
/// negative speed, non-finite direction).
pub fn wind_field(settings: &ViewerSettings) -> Result<WindField, ViewerError> {
    let w = &settings.wind;
    let direction = w.direction_deg.to_radians();
    Ok(WindField::generate(&WindFieldConfig {
        layout: FieldLayout::Plane,
        size: WIND_PLANE_SIZE,
        spacing: WIND_SPACING,
        mean_speed: w.mean_speed,
        reference_height: WIND_REFERENCE_HEIGHT,
        roughness: w.roughness,
        beta: KOLMOGOROV_BETA,
        downwind_xz: [direction.cos(), direction.sin()],
        divergence_free: false,
        seed: derive_seed(settings.scene.seed, 1),
    })?
    .with_turbulence_intensity(w.gustiness)?)
}

impl Storm {
    /// What the panel names the simulation.
    pub const NAME: &'static str = "freefall runtime";

    /// Builds the field for `settings`, synthesizing its motions over `database`.
    ///
    /// # Errors
    /// [`ViewerError::InvalidObject`] with the core's `BodyError` message for an object that
    /// is not a falling thin plate; [`ViewerError::Wind`], [`ViewerError::Runtime`] or
    /// [`ViewerError::Synthesis`] for settings the core rejects.
    pub fn new(settings: &ViewerSettings, database: &Database) -> Result<Self, ViewerError> {
        let scene = &settings.scene;
        let height = scene.emitter_height;
        let preset = settings.object.synthesis_preset(height + RELEASE_MARGIN)?;
        let descent = preset
            .body
            .dimensionless(&preset.fluid)
            .map_err(|e| ViewerError::InvalidObject(e.to_string()))?
            .descent_speed;

        // 1. The motions.
        let synth = Synthesizer::new(database.segment_set());
        let mut motions = MotionLibrary::new(MOTION_SAMPLE_RATE)?;
        let [r, g, b] = settings.object.tint;
        let falls = SynthesizedFalls {
            tint: [r, g, b, 1.0],
            count: MOTIONS_PER_PRESET,
            release_height: height + RELEASE_MARGIN,
            seed: derive_seed(scene.seed, 2),
        };
        let id = motions.add_synthesized(&synth, &preset, &falls)?;

        // 2. The wind.
        let wind = Arc::new(wind_field(settings)?);

        // 3. The emitter, upwind by half the drift of a fall at the mean wind of mid-height.
        let downwind = {
            let a = settings.wind.direction_deg.to_radians();
            Vec3::new(a.cos() as f32, 0.0, a.sin() as f32)
        };
        let drift = wind.profile().mean_speed(0.5 * height) * height / descent;
        let centre = Vec3::new(0.0, height as f32, 0.0) - downwind * (0.5 * drift) as f32;
        let area = EmitterArea::Disk {
            center: centre,
            radius: scene.emitter_radius as f32,
        };
        let emitter = EmitterConfig::new(area, scene.spawn_rate as f32, scene.petals as usize, id);

        // 4. The field.
        let mut config = FieldConfig::new(scene.seed, vec![emitter]);
        config.pickup_speed = settings.world.pickup_speed.map(|v| v as f32);
        let lifetime = config.petal_lifetime((height / descent) as f32)?;
        let gust_rms = wind.gust_rms() as f32;
        config.orientation_noise = OrientationNoise {
            max_angle: settings.wind.orientation_noise_deg.to_radians() as f32,
            // Without gusts there is no tilt whatever the reference speed; any positive
            // value keeps the config valid.
            reference_speed: if gust_rms > 0.0 { gust_rms } else { 1.0 },
        };
        let mut field = PetalField::new(config, motions)?.with_wind(Arc::clone(&wind));

        // 5. The world: ground, colliders, gusts and the blast.
        let world = &settings.world;
        let hills = crate::world::scene_ground(world);
        if let Some(h) = &hills {
            field.set_ground(h.clone())?;
        }
        let colliders = crate::world::scene_colliders(world.collider, &**field.ground());
        for c in &colliders {
            field.add_collider(*c)?;
        }
        let mut air: Arc<dyn WindSource> = Arc::clone(&wind) as Arc<dyn WindSource>;
        if world.gusts {
            let envelope = GustEnvelope::new(world.gust_config(derive_seed(scene.seed, 3)))?;
            air = Arc::new(envelope.over(air));
        }
        // The GPU update samples only the plain wind field: no blast there.
        let blast = if scene.update == Some(UpdatePath::Gpu) {
            if world.blast_at.is_some() {
                return Err(ViewerError::InvalidArgument {
                    flag: "--blast-at",
                    reason: "the GPU update has no local wind sources (use --update cpu)"
                        .to_owned(),
                });
            }
            None
        } else {
            let centre = Vec3::new(
                0.0,
                field.ground().height(Default::default()) + BLAST_HEIGHT,
                0.0,
            );
            Some(Arc::new(RadialBlast::new(
                centre,
                BLAST_FLUX,
                BLAST_CORE_RADIUS,
                BLAST_DECAY,
            )?))
        };
        if let Some(b) = &blast {
            air = Arc::new(LocalWind::new(air).with(Arc::clone(b)));
        }
        if world.gusts || blast.is_some() {
            field.set_shared_wind(air);
        }
        let world_mesh = crate::world::scene_mesh(hills.as_ref(), &colliders, world.collider);

        // 6. Prewarm: one lifetime (fall from the emitter, rest, fade), so the air and the
        // ground are already full.
        // On the GPU path the field stays pristine here; the prewarm runs on the GPU once the
        // device is attached.
        let mut start_time = 0.0;
        let mut gpu_prewarm = None;
        let prewarm = (lifetime.min(MAX_PREWARM), PREWARM_FRAME);
        if scene.prewarm {
            if scene.update == Some(UpdatePath::Gpu) {
                gpu_prewarm = Some(prewarm);
            } else {
                field.prewarm(prewarm.0, prewarm.1)?;
                start_time = field.time();
            }
        }
        if let (Some(b), Some(t)) = (&blast, world.blast_at) {
            b.trigger(start_time + t)?;
        }
        Ok(Storm {
            field,
            wind,
            start_time,
            failure: None,
            gpu: None,
            gpu_prewarm,
            built_for: scene.update.unwrap_or(UpdatePath::Cpu),
            blast,
            world_mesh: (
                MESH_IDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
                world_mesh,
            ),
        })
    }

    /// Moves the storm onto the GPU update (its field must be pristine: built for
    /// [`UpdatePath::Gpu`]) and runs its prewarm there. A no-op when already attached.
    ///
    /// # Errors
    /// [`ViewerError::GpuUpdate`] when the field cannot run on the GPU (see
    /// [`GpuUpdate::supports`]), or a prewarm the runtime rejects.
    pub fn attach_gpu(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<(), ViewerError> {
        if self.gpu.is_some() {
            return Ok(());
        }
        let mut update = GpuUpdate::new(device, self.field.clone())?;
        if device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            update.set_timer(device, queue);
        }
        if let Some((duration, frame)) = self.gpu_prewarm.take() {
            update.prewarm(device, queue, duration, frame)?;
            self.start_time = update.time();
        }
        self.gpu = Some(GpuStorm {
            update,
            device: device.clone(),
            queue: queue.clone(),
        });
        Ok(())
    }

    /// The GPU update's instance buffer and record count, when the storm runs on the GPU:
    /// the draw reads it directly (nothing is uploaded per frame).
    pub fn gpu_instances(&self) -> Option<(&wgpu::Buffer, u32)> {
        self.gpu
            .as_ref()
            .map(|g| (g.update.instance_buffer(), g.update.capacity() as u32))
    }

    /// The path the settings asked for (a GPU-path storm runs on the CPU until
    /// [`Storm::attach_gpu`]).
    pub fn built_for(&self) -> UpdatePath {
        self.built_for
    }

    /// GPU milliseconds of the last frame's update passes, from timestamp queries (waits for
    /// the GPU: for benchmarks, not for a frame loop). `None` on the CPU path or without
    /// timestamps.
    pub fn last_gpu_update_ms(&self) -> Option<f64> {
        self.gpu
            .as_ref()
            .and_then(|g| g.update.last_step_ms(&g.device))
    }

    /// Which path advances the storm now.
    pub fn update_path(&self) -> UpdatePath {
        if self.gpu.is_some() {
            UpdatePath::Gpu
        } else {
            UpdatePath::Cpu
        }
    }

    /// The running field.
    pub fn field(&self) -> &PetalField {
        &self.field
    }

    /// The wind the field samples (gusts already rescaled to the gustiness).
    pub fn wind(&self) -> &WindField {
        &self.wind
    }

    /// Advances the simulation by `dt` seconds of simulated time (already scaled by the
    /// viewer's time scale; zero while paused or at zero time scale, which does nothing).
    /// The first failure is kept for [`Storm::error`], never a panic.
    pub fn step(&mut self, dt: f32) {
        // A zero step is a paused or zero-time-scale frame: nothing to do, not an error.
        if dt == 0.0 {
            return;
        }
        let result = match &mut self.gpu {
            Some(g) => g
                .update
                .step(&g.device, &g.queue, dt)
                .map(|_| ())
                .map_err(|e| e.to_string()),
            None => self.field.step(dt).map_err(|e| e.to_string()),
        };
        if let Err(e) = result {
            if self.failure.is_none() {
                let message = format!("simulation step failed: {e}");
                // Not `eprintln!`: a full or closed stderr must not panic the viewer.
                let _ = writeln!(std::io::stderr(), "freefall-viewer: {message}");
                self.failure = Some(message);
            }
        }
    }

    /// The instances to draw this frame, uploaded to the GPU as one buffer; free slots are
    /// instances of zero scale and zero alpha. Empty on the GPU path (they live in
    /// [`Storm::gpu_instances`] and are never read back).
    pub fn instances(&self) -> &[Instance] {
        if self.gpu.is_some() {
            &[]
        } else {
            self.field.instances()
        }
    }

    /// How many of [`Storm::instances`] are petals (airborne, resting or fading); on the GPU
    /// path, which keeps no count on the CPU, the number of slots drawn.
    pub fn alive(&self) -> usize {
        match &self.gpu {
            Some(g) => g.update.capacity(),
            None => self.field.alive(),
        }
    }

    /// The wind velocity (m/s, world frame, y up) at a point now (zero below z0 and for a
    /// non-finite point), for the wind slice: the air's wind of the field, gusts and blast
    /// included.
    pub fn wind_at(&self, position: Vec3) -> Vec3 {
        let mut out = [WindSample::default()];
        (self.field.wind()).sample(&[position], self.field_time(), &mut out);
        out[0].velocity
    }

    /// Fires the blast now at `position` (m; a point under the ground is lifted to
    /// [`BLAST_HEIGHT`] above it). Returns false on the GPU path, which has no blast, and
    /// for a point the blast cannot be moved to (not finite, or beyond the world's extent).
    pub fn blast(&mut self, position: Vec3) -> bool {
        let Some(b) = &self.blast else {
            return false;
        };
        let ground = self
            .field
            .ground()
            .height(freefall_core::glam::Vec2::new(position.x, position.z));
        let at = Vec3::new(
            position.x,
            position.y.max(ground + BLAST_HEIGHT),
            position.z,
        );
        b.set_position(at).is_ok() && b.trigger(self.field_time()).is_ok()
    }

    /// The hills and colliders to draw (empty for a flat ground without a collider) and an
    /// id that is new for every storm built.
    pub fn world_mesh(&self) -> (u64, &crate::world::WorldMesh) {
        (self.world_mesh.0, &self.world_mesh.1)
    }

    /// Changes the spawn rate (petals per second) without a rebuild.
    ///
    /// # Errors
    /// The core's [`RuntimeError::InvalidSpawnRate`] for a negative or non-finite rate.
    pub fn set_spawn_rate(&mut self, rate: f64) -> Result<(), RuntimeError> {
        if let Some(g) = &mut self.gpu {
            return g
                .update
                .set_spawn_rate(&g.queue, EmitterId::new(0), rate as f32)
                .map_err(|e| match e {
                    crate::gpu_update::GpuUpdateError::Runtime(r) => r,
                    _ => RuntimeError::InvalidSpawnRate {
                        emitter: EmitterId::new(0),
                        rate: rate as f32,
                    },
                });
        }
        self.field.set_spawn_rate(EmitterId::new(0), rate as f32)
    }

    /// Field time now, seconds (including the prewarm).
    fn field_time(&self) -> f64 {
        self.gpu
            .as_ref()
            .map_or(self.field.time(), |g| g.update.time())
    }

    /// Simulated seconds since the first frame (the prewarm not counted).
    pub fn time(&self) -> f32 {
        (self.field_time() - self.start_time) as f32
    }

    /// The first failure of a step, if any, shown in the panel.
    pub fn error(&self) -> Option<&str> {
        self.failure.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(petals: u32) -> ViewerSettings {
        let mut s = ViewerSettings::default();
        s.scene.petals = petals;
        s.scene.spawn_rate = 500.0;
        s.scene.prewarm = false;
        s
    }

    #[test]
    fn petals_fall_from_the_emitter_and_land() {
        let mut source = Storm::new(&settings(300), Database::builtin()).unwrap();
        assert_eq!(source.instances().len(), 300);
        assert_eq!(source.alive(), 0);
        for _ in 0..60 {
            source.step(1.0 / 60.0);
        }
        let alive = source.alive();
        // 500 petals/s for 1 s, capped by the budget of 300.
        assert!(alive > 250 && alive <= 300, "{alive} alive");
        let visible: Vec<_> = source
            .instances()
            .iter()
            .filter(|i| i.scale > 0.0)
            .collect();
        assert!(visible
            .iter()
            .all(|i| i.position[1] >= 0.0 && i.position[1] <= 6.6));
        // 20 s later (several falls of ~8 s from 6 m) some petals lie on the ground.
        for _ in 0..20 * 60 {
            source.step(1.0 / 60.0);
        }
        let on_ground = source
            .instances()
            .iter()
            .filter(|i| i.scale > 0.0 && i.position[1] < 0.05)
            .count();
        assert!(on_ground > 0, "nothing landed");
        assert!(source.error().is_none());
    }

    #[test]
    fn same_seed_same_instances() {
        let run = || {
            let mut s = settings(200);
            s.scene.prewarm = true;
            let mut source = Storm::new(&s, Database::builtin()).unwrap();
            for _ in 0..10 {
                source.step(1.0 / 60.0);
            }
            source.instances().to_vec()
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn a_body_that_would_rise_is_the_cores_body_error() {
        let mut s = settings(10);
        s.object.preset = None;
        s.object.density = 0.5; // lighter than air
        let err = Storm::new(&s, Database::builtin()).unwrap_err();
        assert!(
            matches!(&err, ViewerError::InvalidObject(m) if m.contains("must exceed the fluid density")),
            "{err}"
        );
    }

    #[test]
    fn a_bad_step_is_reported_once_not_a_panic() {
        let mut source = Storm::new(&settings(10), Database::builtin()).unwrap();
        source.step(f32::NAN);
        source.step(f32::INFINITY);
        assert!(source.error().unwrap().contains("time step"));
        source.step(0.0); // paused: not an error
    }

    /// A blast at the centre with pick-up on lifts resting petals off the ground: many more
    /// petals that lay within 5 cm of it move than in the same storm without the blast
    /// (there only those about to land do).
    #[test]
    fn a_blast_with_pick_up_lifts_resting_petals() {
        let lifted = |blast: Option<f64>| {
            let mut s = settings(1500);
            s.scene.spawn_rate = 150.0;
            s.scene.prewarm = true;
            s.world.blast_at = blast;
            s.world.pickup_speed = Some(3.0);
            let mut storm = Storm::new(&s, Database::builtin()).unwrap();
            for _ in 0..3 {
                storm.step(1.0 / 30.0);
            }
            let before: Vec<_> = storm
                .instances()
                .iter()
                .map(|i| (i.position, i.scale))
                .collect();
            for _ in 0..6 {
                storm.step(1.0 / 30.0);
            }
            assert!(storm.error().is_none());
            // Slots on the ground before, still near it after (not recycled to the emitter),
            // that moved.
            before
                .iter()
                .zip(storm.instances())
                .filter(|((p, scale), now)| {
                    *scale > 0.0
                        && p[1] < 0.05
                        && now.position[1] < 3.0
                        && Vec3::from_array(*p).distance(Vec3::from_array(now.position)) > 0.01
                })
                .count()
        };
        let (with, without) = (lifted(Some(0.1)), lifted(None));
        assert!(
            with > without + 20,
            "{with} petals near the ground moved after the blast, {without} without it"
        );
    }

    /// The gust envelope scales the wind between its calm and gust factors.
    #[test]
    fn gusts_scale_the_wind_between_calm_and_gust() {
        let mut s = settings(10);
        s.wind.gustiness = 0.0; // a steady wind: the envelope is all that changes it
        let plain = Storm::new(&s, Database::builtin()).unwrap();
        s.world.gusts = true;
        s.world.gust_strength = 2.0;
        let mut gusty = Storm::new(&s, Database::builtin()).unwrap();
        let p = Vec3::new(0.0, 10.0, 0.0);
        let u = plain.wind_at(p).x;
        let (mut lo, mut hi) = (f32::INFINITY, 0.0f32);
        for _ in 0..600 {
            gusty.step(0.1);
            let r = gusty.wind_at(p).x / u;
            (lo, hi) = (lo.min(r), hi.max(r));
        }
        let calm = freefall_core::wind::GustConfig::default().calm.mean;
        assert!(lo >= calm - 1e-4 && hi <= 2.0 + 1e-4, "{lo}..{hi}");
        assert!(
            hi - lo > 0.5,
            "a minute of wind never changed spell: {lo}..{hi}"
        );
    }

    #[test]
    fn wind_at_samples_the_wind_field() {
        let mut s = settings(10);
        s.wind.mean_speed = 5.0;
        s.wind.direction_deg = 90.0; // towards +z
        s.wind.gustiness = 0.0;
        let source = Storm::new(&s, Database::builtin()).unwrap();
        let w = source.wind_at(Vec3::new(0.0, 10.0, 0.0));
        // Steady log-law wind of 5 m/s at the 10 m reference height, along +z.
        assert!((w[2] - 5.0).abs() < 1e-3 && w[0].abs() < 1e-3, "{w:?}");
        assert_eq!(source.wind_at(Vec3::ZERO), Vec3::ZERO, "no wind below z0");
    }
}
