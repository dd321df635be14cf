//! Turbulence intensity σ_u / U of a [`WindField`]: reading it, and rescaling the gusts to
//! a chosen one ([`WindField::with_turbulence_intensity`] explains both).

use super::error::{finite, WindError};
#[cfg(doc)]
use super::field::FieldLayout;
use super::field::WindField;

impl WindField {
    /// The turbulence intensity σ_u / U(h_ref): the standard deviation of the along-wind
    /// fluctuation over the grid ([`WindField::fluctuation_std`]) divided by the mean speed
    /// at the reference height. 0 for a field without mean wind (which has no turbulence
    /// either). See [`WindField::with_turbulence_intensity`].
    pub fn turbulence_intensity(&self) -> f64 {
        let mean = self.reference_speed();
        if mean > 0.0 {
            self.fluctuation_std()[0] / mean
        } else {
            0.0
        }
    }

    /// The same field with its fluctuations rescaled so that the turbulence intensity
    /// σ_u / U(h_ref) is `intensity` (finite, ≥ 0; 0 leaves the steady log-law wind).
    ///
    /// [`WindField::generate`] fixes the strength of the gusts from the log law: the spectral
    /// levels of thesis eq. 5.8 grow with the friction velocity u*, itself set by the mean
    /// speed and the roughness length z0 (eq. 5.6), with the component ratios of eq. 5.9.
    /// That ties gustiness to terrain. Field measurements and wind standards state it instead
    /// as the *turbulence intensity* I = σ_u / U: the standard deviation of the along-wind
    /// component over the mean wind speed at the same height. IEC 61400-1 (ed. 3, 2005,
    /// normal turbulence model) sizes wind turbines for I_ref = 0.16, 0.14 and 0.12
    /// (turbulence classes A, B and C, at a mean speed of 15 m/s); near the ground, over
    /// grass or among buildings, 0.1–0.3 is usual.
    ///
    /// Spectral synthesis is linear, so multiplying every fluctuation by one gain
    /// g = I·U / σ_u gives the field that would have been synthesized with every spectral
    /// level L_p multiplied by g²: the same slope β, the same eq. 5.9 ratios
    /// σ_u : σ_v : σ_w, the same Taylor advection and, for a projected field, still no
    /// divergence. Only the amplitude changes; the mean wind is untouched. On a
    /// [`FieldLayout::Plane`] every height is scaled by eq. 5.10, the mean and the
    /// fluctuation alike, so the intensity is the same at every height above z0; in a
    /// [`FieldLayout::Volume`] the fluctuations do not change with height and I is the value
    /// at the reference height.
    ///
    /// A field without mean wind (U = 0) has no turbulence, and σ_u = I·U = 0 keeps it calm
    /// for any intensity.
    ///
    /// # Errors
    /// [`WindError::NonFinite`] for a NaN or infinite intensity,
    /// [`WindError::InvalidIntensity`] for a negative one, or for a positive one asked of a
    /// field with mean wind whose fluctuations were already rescaled to zero (there is no
    /// gust left to scale up).
    ///
    /// ```
    /// use freefall_core::wind::{WindField, WindFieldConfig};
    /// let field = WindField::generate(&WindFieldConfig { size: 64, ..WindFieldConfig::default() })?
    ///     .with_turbulence_intensity(0.16)?; // IEC 61400-1 class A
    /// assert!((field.turbulence_intensity() - 0.16).abs() < 1e-6);
    /// # Ok::<(), freefall_core::wind::WindError>(())
    /// ```
    pub fn with_turbulence_intensity(mut self, intensity: f64) -> Result<Self, WindError> {
        finite("turbulence intensity", intensity)?;
        if intensity < 0.0 {
            return Err(WindError::InvalidIntensity {
                value: intensity,
                reason: "it must be >= 0",
            });
        }
        let mean = self.reference_speed();
        let sigma_u = self.fluctuation_std()[0];
        let gain = if mean == 0.0 || intensity == 0.0 {
            0.0
        } else if sigma_u > 0.0 {
            intensity * mean / sigma_u
        } else {
            return Err(WindError::InvalidIntensity {
                value: intensity,
                reason: "the field has a mean wind but no fluctuations to scale",
            });
        };
        self.scale_fluctuations(gain);
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::{FieldLayout, WindFieldConfig, WindSample};
    use glam::Vec3;

    fn field(layout: FieldLayout, size: usize, mean_speed: f64) -> WindField {
        WindField::generate(&WindFieldConfig {
            layout,
            size,
            mean_speed,
            reference_height: 10.0,
            downwind_xz: [0.6, 0.8],
            seed: 3,
            ..WindFieldConfig::default()
        })
        .unwrap()
    }

    /// Mean and standard deviation of the along-wind component, sampled at every node of the
    /// plane at height `h` (the grid is along e_u, e_v: node (i, j) sits at i·e_u + j·e_v).
    fn measured_along_wind(f: &WindField, h: f32, t: f64) -> (f64, f64) {
        let [e_u, e_v, _] = f.basis();
        let n = f.shape().sizes()[0];
        let mut u = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let p = e_u * i as f32 + e_v * j as f32 + Vec3::Y * h;
                u.push(f64::from(f.sample_precise(p, t).unwrap().velocity.dot(e_u)));
            }
        }
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / u.len() as f64;
        (mean, var.sqrt())
    }

    #[test]
    fn the_measured_intensity_is_the_one_asked_for_at_every_height() {
        // IEC 61400-1 classes A, B, C (0.16, 0.14, 0.12), a gusty 0.3 and a calm 0.
        for intensity in [0.16, 0.14, 0.12, 0.3, 0.0] {
            let f = field(FieldLayout::Plane, 48, 6.0)
                .with_turbulence_intensity(intensity)
                .unwrap();
            assert!((f.turbulence_intensity() - intensity).abs() < 1e-9);
            // At the reference height and, scaled by eq. 5.10, at 2 m and 30 m; at t = 0
            // and later, advected by Taylor's hypothesis.
            for (h, t) in [(10.0, 0.0), (2.0, 0.0), (30.0, 7.3)] {
                let (mean, std) = measured_along_wind(&f, h, t);
                let expected_mean = f.profile().mean_speed(f64::from(h));
                assert!(
                    (mean - expected_mean).abs() < 1e-4 * expected_mean,
                    "I {intensity}, h {h}: mean {mean} vs {expected_mean}"
                );
                let measured = std / mean;
                let close = if t == 0.0 {
                    // On the nodes: the grid's own σ_u.
                    (measured - intensity).abs() <= 1e-4 * intensity
                } else {
                    // Between nodes every sample is one convex combination of four nodes,
                    // which can only lower the variance; by a little for this red spectrum.
                    measured <= intensity * (1.0 + 1e-4) && measured >= 0.8 * intensity
                };
                assert!(close, "I {intensity}, h {h}, t {t}: measured {measured}");
            }
        }
    }

    #[test]
    fn rescaling_keeps_the_mean_and_the_shape_of_the_gusts() {
        for layout in [FieldLayout::Plane, FieldLayout::Volume] {
            let raw = field(layout, 24, 4.0);
            let before_std = raw.fluctuation_std();
            let gain = 0.2 * 4.0 / before_std[0];
            let points = [Vec3::new(2.5, 10.0, -1.0), Vec3::new(-7.0, 3.0, 11.0)];
            let before: Vec<WindSample> = points
                .iter()
                .map(|&p| raw.sample_precise(p, 0.3).unwrap())
                .collect();
            let f = raw.with_turbulence_intensity(0.2).unwrap();
            // eq. 5.9's ratios survive: every component is scaled by the same gain.
            for (after, before) in f.fluctuation_std().iter().zip(before_std) {
                assert!((after - gain * before).abs() < 1e-9 * before);
            }
            for (s, p) in before.iter().zip(points) {
                let after = f.sample_precise(p, 0.3).unwrap();
                let mean = |s: &WindSample| s.velocity - s.gust;
                assert!((mean(&after) - mean(s)).length() < 1e-5, "{layout:?}");
                assert!(
                    (after.gust - s.gust * gain as f32).length() < 1e-5,
                    "{layout:?}"
                );
            }
        }
    }

    #[test]
    fn calm_air_stays_calm_and_bad_intensities_are_errors() {
        let calm = field(FieldLayout::Plane, 16, 0.0)
            .with_turbulence_intensity(0.3)
            .unwrap();
        assert_eq!(calm.turbulence_intensity(), 0.0);
        assert_eq!(
            calm.sample_precise(Vec3::new(1.0, 2.0, 3.0), 1.0).unwrap(),
            WindSample::default()
        );
        let steady = field(FieldLayout::Plane, 16, 4.0)
            .with_turbulence_intensity(0.0)
            .unwrap();
        let s = steady
            .sample_precise(Vec3::new(1.0, 2.0, 3.0), 1.0)
            .unwrap();
        assert_eq!(s.gust, Vec3::ZERO);
        assert!(matches!(
            steady.with_turbulence_intensity(0.1),
            Err(WindError::InvalidIntensity { .. })
        ));
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(field(FieldLayout::Plane, 16, 4.0)
                .with_turbulence_intensity(bad)
                .is_err());
        }
    }
}
