//! The wind boundary: a batch sampler of wind velocity at petal positions, which the
//! many-petal runtime calls every frame and every wind model here implements.
//!
//! The runtime only needs, for each airborne petal and each sub-step, the wind velocity at
//! its position (integrated into a wind displacement, thesis §5.3: p₁ − p₀ = u·δt + (f(t₀+δt)
//! − f(t₀))) and the turbulent part of it (which drives the orientation noise of eq 5.11).
//! Sampling is batched so a grid-based field pays one virtual call per chunk of petals, not
//! per petal.

use glam::Vec3;

use super::description::WindDescription;
use super::wind_sample::WindSample;

/// A wind field the runtime can sample. Implementations must be pure functions of
/// (position, time): the runtime samples in parallel chunks whose boundaries depend on the
/// thread count, and bit-identical results across thread counts rely on this.
pub trait WindSource: Send + Sync {
    /// Writes the wind at each of `positions` (metres, world frame) at field time `time`
    /// (seconds) into `out`. `out.len() == positions.len()` always.
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]);

    /// [`WindSource::sample`] over uneven ground: `ground[i]` is the height of the ground
    /// under `positions[i]` (metres; `ground.len() == positions.len()` always). A source
    /// whose wind depends on the height above the ground (a log-law profile,
    /// [`super::WindField`]) measures it from there, so the wind follows the terrain: it is as
    /// strong just above a hilltop as just above a dip. Sources in world coordinates (a
    /// blast at a point, a uniform wind) ignore `ground`, which is the default. The
    /// many-petal runtime calls this one, with the ground it lands petals on.
    fn sample_over_ground(
        &self,
        positions: &[Vec3],
        ground: &[f32],
        time: f64,
        out: &mut [WindSample],
    ) {
        let _ = ground;
        self.sample(positions, time, out);
    }

    /// What this source is, as a model and its parameters, for a backend that reproduces
    /// it elsewhere (a compute shader, a peer), or `None` when it cannot be described that
    /// way (the default). A backend must refuse a source without a description rather than
    /// ignore it.
    fn describe(&self) -> Option<WindDescription<'_>> {
        None
    }
}

/// No wind at all.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StillAir;

impl WindSource for StillAir {
    fn sample(&self, _positions: &[Vec3], _time: f64, out: &mut [WindSample]) {
        out.fill(WindSample::default());
    }

    fn describe(&self) -> Option<WindDescription<'_>> {
        Some(WindDescription::Still)
    }
}

/// A steady, uniform wind with no turbulence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UniformWind {
    /// Wind velocity, m/s.
    pub velocity: Vec3,
}

impl WindSource for UniformWind {
    fn sample(&self, _positions: &[Vec3], _time: f64, out: &mut [WindSample]) {
        out.fill(WindSample {
            velocity: self.velocity,
            gust: Vec3::ZERO,
        });
    }

    fn describe(&self) -> Option<WindDescription<'_>> {
        Some(WindDescription::Uniform {
            velocity: self.velocity,
        })
    }
}

/// A cheap analytic gusty wind for tests and demos: a mean wind plus three travelling
/// sinusoidal gust waves (frozen pattern advected with the mean wind, Taylor's hypothesis).
/// Not a turbulence model — use the spectral [`super::WindField`] for that.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SineGusts {
    /// Mean wind, m/s.
    pub mean: Vec3,
    /// Gust amplitude per component, m/s.
    pub amplitude: f32,
    /// Gust wavelength, metres (> 0).
    pub wavelength: f32,
}

impl WindSource for SineGusts {
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        let k = std::f32::consts::TAU / self.wavelength;
        // Taylor advection: the pattern moves with the mean wind, so sample at x − U t.
        // Wrap the shift to one wavelength per axis to keep f32 precision at large t.
        let shift = (self.mean.as_dvec3() * time).as_vec3();
        let shift = shift - (shift / self.wavelength).floor() * self.wavelength;
        for (p, o) in positions.iter().zip(out.iter_mut()) {
            let q = (*p - shift) * k;
            let gust = self.amplitude
                * Vec3::new(
                    (q.y + 0.7 * q.z).sin(),
                    0.5 * (q.x + 1.3 * q.z).sin(),
                    (q.x - 0.9 * q.y).cos(),
                );
            *o = WindSample {
                velocity: self.mean + gust,
                gust,
            };
        }
    }
}

/// A shared wind source (e.g. one [`super::WindField`] used by several fields and a
/// debug view).
impl<W: WindSource + ?Sized> WindSource for std::sync::Arc<W> {
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        (**self).sample(positions, time, out)
    }

    fn sample_over_ground(
        &self,
        positions: &[Vec3],
        ground: &[f32],
        time: f64,
        out: &mut [WindSample],
    ) {
        (**self).sample_over_ground(positions, ground, time, out)
    }

    fn describe(&self) -> Option<WindDescription<'_>> {
        (**self).describe()
    }
}
