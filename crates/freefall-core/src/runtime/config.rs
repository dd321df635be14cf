//! Configuration of a [`super::PetalField`].

use super::emitter::EmitterConfig;
use super::error::RuntimeError;
use crate::InvalidParameter;

/// Orientation noise under wind, thesis eq 5.11: θ(t) = W·N(t).
///
/// Applied with [`crate::wind::orientation_perturbation`]: N = tanh(|u′| / reference_speed)
/// with u′ the gust (the wind minus its mean at that height), so W really is the largest
/// tilt and a steady breeze, which carries a petal along without turning it, tilts nothing.
/// The tilt axis is up × u′: the petal's normal leans towards the gust. For a
/// [`crate::wind::WindField`], `reference_speed = field.gust_rms()` is the natural choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationNoise {
    /// W: the largest tilt angle, radians, in [0, π/2]. 0 disables the noise.
    pub max_angle: f32,
    /// Gust speed that gives N = tanh(1) ≈ 0.76, m/s (> 0).
    pub reference_speed: f32,
}

impl Default for OrientationNoise {
    fn default() -> Self {
        OrientationNoise {
            max_angle: 0.6,
            reference_speed: 1.5,
        }
    }
}

/// How [`super::PetalField::step`] slices the frame time it is given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TimeStepping {
    /// Fixed sub-steps of exactly `max_substep` seconds, run from an accumulator: each call
    /// adds its `dt` to the pending time and runs one sub-step per whole `max_substep` in
    /// it, keeping the remainder for the next call. The state after any sequence of calls
    /// depends only on how many sub-steps have run, not on how the time was sliced into
    /// frames (bit for bit), as long as no single call has more than `max_substeps` whole
    /// sub-steps pending. The instances show the field at the last whole sub-step, up to
    /// one sub-step behind the sum of the `dt`s.
    #[default]
    Fixed,
    /// Every call is split into ⌈dt / max_substep⌉ equal sub-steps and nothing is kept
    /// pending: the instances are always at the sum of the `dt`s, but the state depends on
    /// how that time was sliced (sub-step boundaries move with the frame rate).
    PerFrame,
}

impl TimeStepping {
    /// Slices a frame of `dt` seconds (> 0, finite) into sub-steps: returns their count and
    /// length and updates `pending`, the [`TimeStepping::Fixed`] accumulator. A frame that
    /// owes more than `max_substeps` sub-steps runs `max_substeps` longer ones instead (the
    /// stall rule of [`super::PetalField::step`]). The one implementation shared by the field
    /// and by [`super::SubStepClock`], so a GPU backend slices time exactly as the CPU does.
    pub(crate) fn slice(
        self,
        dt: f32,
        max_substep: f32,
        max_substeps: u32,
        pending: &mut f64,
    ) -> (u32, f32) {
        let max = max_substeps;
        match self {
            TimeStepping::PerFrame => {
                let wanted = (dt / max_substep).ceil();
                let count = if wanted >= max as f32 {
                    max
                } else {
                    (wanted as u32).max(1)
                };
                (count, dt / count as f32)
            }
            TimeStepping::Fixed => {
                let h = max_substep;
                let owed = *pending + dt as f64;
                let whole = (owed / h as f64).floor();
                if whole > max as f64 {
                    *pending = 0.0;
                    (max, (owed / max as f64) as f32)
                } else {
                    // max(0): the quotient may round up by an ulp.
                    *pending = (owed - whole * h as f64).max(0.0);
                    (whole as u32, h)
                }
            }
        }
    }
}

/// Everything a [`super::PetalField`] is built from, except the motions and the wind.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldConfig {
    /// Seed of every random draw (same seed, same config ⇒ bit-identical output).
    pub seed: u64,
    /// The emitters; the field's capacity is the sum of their budgets.
    pub emitters: Vec<EmitterConfig>,
    /// Seconds a landed petal lies flat at full opacity (≥ 0).
    pub rest_duration: f32,
    /// Seconds over which a resting petal fades to transparent before it is recycled (> 0).
    pub fade_duration: f32,
    /// Seconds a petal may stay airborne before it is faded out in the air and recycled
    /// (> 0); guards against petals an updraft keeps aloft forever.
    pub max_flight_time: f32,
    /// How [`super::PetalField::step`] turns frame time into sub-steps (default
    /// [`TimeStepping::Fixed`]).
    pub stepping: TimeStepping,
    /// Sub-step length, seconds (> 0): with [`TimeStepping::Fixed`] the length of every
    /// sub-step, with [`TimeStepping::PerFrame`] the longest one.
    pub max_substep: f32,
    /// Most sub-steps per call of `step` (≥ 1). Past `max_substep · max_substeps` the
    /// sub-steps get longer instead of more numerous; see [`super::PetalField::step`] for
    /// why that is safe.
    pub max_substeps: u32,
    /// Orientation noise under wind (eq 5.11).
    pub orientation_noise: OrientationNoise,
    /// Each airborne petal samples the wind every this many sub-steps (≥ 1) and holds the
    /// velocity and tilt in between; refreshes are staggered by slot so each sub-step samples
    /// 1/interval of the petals. 1 samples every sub-step (the thesis's scheme). The default
    /// 4 is 15 Hz at 60 fps: a turbulent field on a 1 m grid advected at a few m/s changes
    /// over ~0.25 s, so holding a sample for 67 ms costs little accuracy and saves most of
    /// the sampling cost (the dominant cost of a step, see BENCHMARKS.md).
    pub wind_refresh_interval: u32,
    /// Steepest surface a petal comes to rest on, radians from level, in [0, π/2]: a petal
    /// that meets a collider where the outward normal is within this angle of up rests
    /// there (a table, a roof); on a steeper side it is pushed out along the normal and
    /// keeps falling (it slides off). The ground always holds a petal. Default 0.6 rad
    /// (34°, tan = 0.68): dry friction on a slope holds while tan(slope) ≤ μ, and μ ≈ 0.7 is
    /// a design choice for a leaf on wood or tiles (`docs/physics.md#ground-and-colliders`).
    pub max_rest_slope: f32,
    /// Pick-up: a resting petal is lifted back into the air when the wind speed at it (its
    /// own medium's, sampled every `wind_refresh_interval` sub-steps) exceeds this, m/s
    /// (finite, > 0). `None` (the default) leaves resting petals where they are and costs
    /// nothing. The threshold compares the dynamic pressure ½ρu² with the petal's weight
    /// per area, u_t = U·√(2 / C_L) with U its descent speed scale (thesis eq 2.15): about
    /// 1.4–2 U; see `docs/physics.md#pick-up`.
    pub pickup_speed: Option<f32>,
}

impl FieldConfig {
    /// A config with the given seed and emitters and default timings: rest 2 s, fade 1 s,
    /// max flight 120 s, fixed sub-steps of 1/60 s, at most 8 per call, wind refreshed every
    /// 4th sub-step; rest on slopes up to 0.6 rad, no pick-up.
    pub fn new(seed: u64, emitters: Vec<EmitterConfig>) -> Self {
        FieldConfig {
            seed,
            emitters,
            rest_duration: 2.0,
            fade_duration: 1.0,
            max_flight_time: 120.0,
            stepping: TimeStepping::Fixed,
            max_substep: 1.0 / 60.0,
            max_substeps: 8,
            orientation_noise: OrientationNoise::default(),
            wind_refresh_interval: 4,
            max_rest_slope: 0.6,
            pickup_speed: None,
        }
    }

    /// Seconds a petal holds its slot when its fall lasts `fall_time` seconds: the fall, then
    /// `rest_duration` on the ground and `fade_duration` fading out. A fall longer than
    /// `max_flight_time` is cut there and faded out in the air, without the rest.
    ///
    /// `fall_time` is the caller's estimate, typically the release height over the mean
    /// descent speed of the body (`Dimensionless::descent_speed`); see
    /// [`FieldConfig::steady_spawn_rate`] for what it is used for.
    ///
    /// # Errors
    /// [`RuntimeError::InvalidParameter`] for a negative or non-finite `fall_time`, or for
    /// timings of this config that are out of range.
    ///
    /// ```
    /// use freefall_core::runtime::FieldConfig;
    /// let config = FieldConfig::new(0, Vec::new()); // default timings: rest 2 s, fade 1 s
    /// assert_eq!(config.petal_lifetime(5.0)?, 8.0);
    /// # Ok::<(), freefall_core::runtime::RuntimeError>(())
    /// ```
    pub fn petal_lifetime(&self, fall_time: f32) -> Result<f32, RuntimeError> {
        self.validate_timings()?;
        if !(fall_time.is_finite() && fall_time >= 0.0) {
            return Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                "fall_time",
                fall_time,
                "finite and >= 0 s",
            )));
        }
        Ok(if fall_time < self.max_flight_time {
            fall_time + self.rest_duration + self.fade_duration
        } else {
            self.max_flight_time + self.fade_duration
        })
    }

    /// The spawn rate, petals per second, that a budget of `budget` petals sustains as a
    /// steady storm when a fall lasts `fall_time` seconds: budget over
    /// [`FieldConfig::petal_lifetime`].
    ///
    /// Below this rate, petals alive = rate × mean lifetime (Little's law). Which fall to
    /// pass depends on what the rate is for:
    ///
    /// - the *longest* fall gives the rate at which no spawn is ever dropped: an emitter
    ///   reuses its slots round-robin, so every slot is free again when its turn comes back;
    /// - the *mean* fall (release height over the mean descent speed) gives the rate at which
    ///   the live count would reach the budget. Between the two, slots of the slower petals
    ///   are still busy when their turn comes, spawns are dropped, and the storm comes in
    ///   waves with fewer petals on average; above it the budget is full.
    ///
    /// # Errors
    /// As [`FieldConfig::petal_lifetime`].
    pub fn steady_spawn_rate(&self, budget: usize, fall_time: f32) -> Result<f32, RuntimeError> {
        Ok(budget as f32 / self.petal_lifetime(fall_time)?)
    }

    pub(crate) fn validate(&self) -> Result<(), RuntimeError> {
        self.validate_timings()?;
        if self.emitters.is_empty() {
            return Err(RuntimeError::NoEmitters);
        }
        Ok(())
    }

    /// Everything [`FieldConfig::validate`] checks except the emitters.
    fn validate_timings(&self) -> Result<(), RuntimeError> {
        let check = |name, value: f32, ok: bool, expected| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(RuntimeError::InvalidParameter(InvalidParameter::new(
                    name, value, expected,
                )))
            }
        };
        check(
            "rest_duration",
            self.rest_duration,
            self.rest_duration >= 0.0,
            "finite and >= 0 s",
        )?;
        check(
            "fade_duration",
            self.fade_duration,
            self.fade_duration > 0.0,
            "finite and > 0 s",
        )?;
        check(
            "max_flight_time",
            self.max_flight_time,
            self.max_flight_time > 0.0,
            "finite and > 0 s",
        )?;
        check(
            "max_substep",
            self.max_substep,
            self.max_substep > 0.0,
            "finite and > 0 s",
        )?;
        check(
            "max_substeps",
            self.max_substeps as f32,
            self.max_substeps >= 1,
            ">= 1",
        )?;
        check(
            "wind_refresh_interval",
            self.wind_refresh_interval as f32,
            self.wind_refresh_interval >= 1,
            ">= 1",
        )?;
        check(
            "max_rest_slope",
            self.max_rest_slope,
            (0.0..=std::f32::consts::FRAC_PI_2).contains(&self.max_rest_slope),
            "in [0, pi/2] rad",
        )?;
        if let Some(speed) = self.pickup_speed {
            check("pickup_speed", speed, speed > 0.0, "finite and > 0 m/s")?;
        }
        let noise = &self.orientation_noise;
        check(
            "orientation_noise.max_angle",
            noise.max_angle,
            (0.0..=std::f32::consts::FRAC_PI_2).contains(&noise.max_angle),
            "in [0, pi/2] rad",
        )?;
        check(
            "orientation_noise.reference_speed",
            noise.reference_speed,
            noise.reference_speed > 0.0,
            "finite and > 0 m/s",
        )?;
        Ok(())
    }
}
