//! Wind–object interaction (thesis §5.3): each step the object's still-air displacement is
//! added to the wind's displacement at its position (Fig. 5.4), and its orientation is
//! perturbed by θ(t) = W·N(t) (eq. 5.11).
//!
//! The thesis writes p₀p₁ = u(p₀, t₀) + p₀p′, adding a velocity to a displacement; the wind's
//! displacement over a step is u·δt, which is what is used here. Adding the full air motion
//! treats the object as carried by the air horizontally and vertically (no slip), fair for
//! leaves and petals whose response time to a gust is short compared with the gusts.
//!
//! In eq. 5.11 N(t) is a speed (m/s), so W·N is not an angle and W is not the maximum. Here
//! N(t) = tanh(|v′| / σ) with v′ the gust (the fluctuation about the mean) and σ the field's
//! RMS gust ([`WindField::gust_rms`]): dimensionless, 0 in calm air, about 0.76 for a typical
//! gust and never reaching 1, so W really is the largest tilt. The tilt turns the object's
//! normal towards the horizontal direction of the gust, about the axis up × gust; it is a
//! perturbation to compose as `tilt * synthesized_rotation` (world frame), not accumulated.

use super::error::{finite, WindError};
use super::field::{check_positions, WindField};
use glam::{Quat, Vec3};

/// Total displacement over one step (Fig. 5.4): the still-air step plus wind · δt.
#[inline]
pub fn displacement_in_wind(still_air_step: Vec3, wind_velocity: Vec3, dt: f32) -> Vec3 {
    still_air_step + wind_velocity * dt
}

/// Tilt angle θ = W·tanh(|gust| / gust_scale) (eq. 5.11 made dimensionless), radians.
/// Zero when `gust_scale` is not positive (calm field).
#[inline]
pub fn tilt_angle(gust: Vec3, gust_scale: f32, max_angle: f32) -> f32 {
    if gust_scale > 0.0 {
        max_angle * (gust.length() / gust_scale).tanh()
    } else {
        0.0
    }
}

/// The orientation perturbation of eq. 5.11: a rotation by [`tilt_angle`] about up × gust,
/// leaning the object's up-facing normal towards the gust. Identity when the gust has no
/// horizontal part.
#[inline]
pub fn orientation_perturbation(gust: Vec3, gust_scale: f32, max_angle: f32) -> Quat {
    let axis = Vec3::Y.cross(Vec3::new(gust.x, 0.0, gust.z));
    let len = axis.length();
    if len <= 1e-12 {
        return Quat::IDENTITY;
    }
    Quat::from_axis_angle(axis / len, tilt_angle(gust, gust_scale, max_angle))
}

/// One object's step in wind: where it moves and how it is tilted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindStep {
    /// Displacement over the step, metres (still-air step + wind · δt).
    pub displacement: Vec3,
    /// Orientation perturbation to compose with the synthesized rotation.
    pub tilt: Quat,
}

/// How strongly objects respond to wind: the maximum tilt W of eq. 5.11.
///
/// ```
/// use freefall_core::glam::{Quat, Vec3};
/// use freefall_core::wind::{WindFieldConfig, WindCoupling, WindField};
/// let field = WindField::generate(&WindFieldConfig { size: 32, ..WindFieldConfig::default() })?;
/// let coupling = WindCoupling::new(0.4)?;
/// // Per petal per frame: the synthesized still-air step, then the wind on top.
/// let mut positions = vec![Vec3::new(0.0, 1.5, 0.0), Vec3::new(2.0, 1.0, 1.0)];
/// let still_air = vec![Vec3::new(0.0, -0.02, 0.0); 2];
/// let mut tilts = vec![Quat::IDENTITY; 2];
/// coupling.advance_batch(&field, 0.0, 1.0 / 60.0, &mut positions, &still_air, &mut tilts)?;
/// assert!(positions[0].x > 0.0); // carried downwind (+x)
/// # Ok::<(), freefall_core::wind::WindError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindCoupling {
    max_angle: f32,
}

impl WindCoupling {
    /// A coupling with maximum tilt `max_angle` W in radians (0 ≤ W ≤ π).
    pub fn new(max_angle: f32) -> Result<Self, WindError> {
        if max_angle.is_finite() && (0.0..=std::f32::consts::PI).contains(&max_angle) {
            Ok(Self { max_angle })
        } else {
            Err(WindError::MaxAngleOutOfRange(max_angle as f64))
        }
    }

    /// The maximum tilt W, radians.
    pub fn max_angle(&self) -> f32 {
        self.max_angle
    }

    /// One object's step: wind sampled at its current `position` and time `t`.
    pub fn step(
        &self,
        field: &WindField,
        position: Vec3,
        still_air_step: Vec3,
        t: f64,
        dt: f32,
    ) -> Result<WindStep, WindError> {
        check_dt(dt)?;
        if !still_air_step.is_finite() {
            return Err(WindError::NonFinite {
                name: "still-air step",
                value: f64::NAN,
            });
        }
        let s = field.sample_precise(position, t)?;
        Ok(WindStep {
            displacement: displacement_in_wind(still_air_step, s.velocity, dt),
            tilt: orientation_perturbation(s.gust, field.gust_rms() as f32, self.max_angle),
        })
    }

    /// The many-object path: moves every position by its still-air step plus the wind's
    /// displacement, and writes each object's tilt. Allocation-free; checks everything before
    /// changing anything.
    pub fn advance_batch(
        &self,
        field: &WindField,
        t: f64,
        dt: f32,
        positions: &mut [Vec3],
        still_air_steps: &[Vec3],
        tilts: &mut [Quat],
    ) -> Result<(), WindError> {
        check_dt(dt)?;
        finite("time", t)?;
        for (name, len) in [
            ("still-air steps", still_air_steps.len()),
            ("tilts", tilts.len()),
        ] {
            if len != positions.len() {
                return Err(WindError::LengthMismatch {
                    name,
                    expected: positions.len(),
                    found: len,
                });
            }
        }
        check_positions(positions)?;
        if let Some(index) = still_air_steps.iter().position(|s| !s.is_finite()) {
            return Err(WindError::NonFinitePosition { index });
        }
        let scale = field.gust_rms() as f32;
        for ((p, step), tilt) in positions
            .iter_mut()
            .zip(still_air_steps)
            .zip(tilts.iter_mut())
        {
            let s = field.sample_unchecked(*p, t);
            *p += displacement_in_wind(*step, s.velocity, dt);
            *tilt = orientation_perturbation(s.gust, scale, self.max_angle);
        }
        Ok(())
    }
}

fn check_dt(dt: f32) -> Result<(), WindError> {
    finite("time step", dt as f64)?;
    if dt < 0.0 {
        return Err(WindError::NotPositive {
            name: "time step",
            value: dt as f64,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::field::WindFieldConfig;
    use super::*;

    fn field() -> WindField {
        WindField::generate(&WindFieldConfig {
            size: 32,
            ..WindFieldConfig::default()
        })
        .unwrap()
    }

    #[test]
    fn displacement_is_still_air_step_plus_wind_times_dt() {
        // Thesis Fig. 5.4: p1 = p0 + u(p0, t0) δt + (p' - p0).
        let f = field();
        let c = WindCoupling::new(0.3).unwrap();
        let p0 = Vec3::new(1.2, 1.4, -3.3);
        let still = Vec3::new(0.01, -0.05, 0.002);
        let dt = 0.02;
        let step = c.step(&f, p0, still, 1.0, dt).unwrap();
        let u = f.sample_precise(p0, 1.0).unwrap().velocity;
        assert!((step.displacement - (still + u * dt)).length() < 1e-7);
        // On the ground there is no wind: only the still-air step remains.
        let ground = c
            .step(&f, Vec3::new(0.0, 0.0, 0.0), still, 1.0, dt)
            .unwrap();
        assert_eq!(ground.displacement, still);
        assert_eq!(ground.tilt, Quat::IDENTITY);
    }

    #[test]
    fn tilt_never_exceeds_w_and_leans_with_the_gust() {
        let w = 0.5;
        for g in [0.1f32, 1.0, 10.0, 1e6] {
            let gust = Vec3::new(g, 0.3 * g, -g);
            let q = orientation_perturbation(gust, 1.0, w);
            let (_, angle) = q.to_axis_angle();
            assert!(angle <= w + 1e-6 && angle > 0.0, "angle {angle}");
            // The up-facing normal turns towards the gust's horizontal direction.
            let n = q * Vec3::Y;
            assert!(n.dot(Vec3::new(gust.x, 0.0, gust.z)) > 0.0);
        }
        assert_eq!(orientation_perturbation(Vec3::ZERO, 1.0, w), Quat::IDENTITY);
        assert_eq!(
            orientation_perturbation(Vec3::Y * 3.0, 1.0, w),
            Quat::IDENTITY
        );
        assert_eq!(tilt_angle(Vec3::X, 0.0, w), 0.0);
        // Eq. 5.11 monotone in the gust: a stronger gust tilts more.
        assert!(tilt_angle(Vec3::X * 2.0, 1.0, w) > tilt_angle(Vec3::X, 1.0, w));
    }

    #[test]
    fn batch_matches_single_steps() {
        let f = field();
        let c = WindCoupling::new(0.7).unwrap();
        let start: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(i as f32, 0.5 + 0.1 * i as f32, 0.0))
            .collect();
        let still: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(0.0, -0.01 * i as f32, 0.0))
            .collect();
        let mut pos = start.clone();
        let mut tilts = vec![Quat::IDENTITY; 20];
        c.advance_batch(&f, 0.5, 0.1, &mut pos, &still, &mut tilts)
            .unwrap();
        for i in 0..20 {
            let s = c.step(&f, start[i], still[i], 0.5, 0.1).unwrap();
            assert!((pos[i] - (start[i] + s.displacement)).length() < 1e-6);
            assert_eq!(tilts[i], s.tilt);
        }
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        assert!(WindCoupling::new(-0.1).is_err());
        assert!(WindCoupling::new(4.0).is_err());
        assert!(WindCoupling::new(f32::NAN).is_err());
        let f = field();
        let c = WindCoupling::new(0.2).unwrap();
        assert!(c.step(&f, Vec3::ONE, Vec3::ZERO, 0.0, -1.0).is_err());
        assert!(c.step(&f, Vec3::ONE, Vec3::ZERO, 0.0, f32::NAN).is_err());
        assert!(c.step(&f, Vec3::ONE, Vec3::NAN, 0.0, 0.1).is_err());
        let mut pos = vec![Vec3::ONE; 3];
        let mut tilts = vec![Quat::IDENTITY; 2];
        assert!(matches!(
            c.advance_batch(&f, 0.0, 0.1, &mut pos, &[Vec3::ZERO; 3], &mut tilts),
            Err(WindError::LengthMismatch { .. })
        ));
        let mut tilts = vec![Quat::IDENTITY; 3];
        pos[1] = Vec3::INFINITY;
        let before = pos.clone();
        assert!(c
            .advance_batch(&f, 0.0, 0.1, &mut pos, &[Vec3::ZERO; 3], &mut tilts)
            .is_err());
        assert_eq!(pos[0], before[0]);
    }
}
