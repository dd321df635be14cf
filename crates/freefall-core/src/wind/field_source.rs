//! [`WindField`] as a [`WindSource`]: the batched f32 sampling the many-petal runtime calls
//! every frame.

use super::field::WindField;
use super::source::WindSource;
use super::wind_sample::WindSample;
use glam::Vec3;

impl WindSource for WindField {
    /// Samples every position with the f32 fast path (same field as [`WindField::sample_precise`] to
    /// within 1·10⁻³ m/s, see the test below). The trait has no error channel, so a
    /// non-finite position or time gets zero wind rather than NaN.
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        self.sample_batch_fast(positions, time, out);
    }

    /// The field in terrain-following coordinates: sampled at each position's height above
    /// the ground under it, so the log law (and the turbulence's height) starts at the
    /// ground, not at y = 0 (`docs/physics.md#log-law`).
    fn sample_over_ground(
        &self,
        positions: &[Vec3],
        ground: &[f32],
        time: f64,
        out: &mut [WindSample],
    ) {
        // In chunks on the stack: the runtime's batches are at most 256 petals.
        const CHUNK: usize = 64;
        let mut above = [Vec3::ZERO; CHUNK];
        for ((p, g), o) in positions
            .chunks(CHUNK)
            .zip(ground.chunks(CHUNK))
            .zip(out.chunks_mut(CHUNK))
        {
            for ((a, p), g) in above.iter_mut().zip(p).zip(g) {
                *a = Vec3::new(p.x, p.y - g, p.z);
            }
            self.sample_batch_fast(&above[..p.len()], time, o);
        }
    }

    fn describe(&self) -> Option<super::WindDescription<'_>> {
        Some(super::WindDescription::Spectral(self))
    }
}

#[cfg(test)]
mod tests {
    use super::super::field::{FieldLayout, WindFieldConfig};
    use super::*;

    #[test]
    fn runtime_batch_matches_field_samples_and_never_gives_nan() {
        let f = WindField::generate(&WindFieldConfig {
            size: 16,
            ..WindFieldConfig::default()
        })
        .unwrap();
        let ps = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::NAN,
            Vec3::new(3.5, 0.2, -8.0),
            Vec3::new(f32::INFINITY, 1.0, 0.0),
            Vec3::new(2.0, 0.01, 0.0), // below z0 = 0.03 m: calm
        ];
        let mut out = [WindSample::default(); 5];
        WindSource::sample(&f, &ps, 0.7, &mut out);
        for i in [0, 2] {
            let exact = f.sample_precise(ps[i], 0.7).unwrap();
            assert!((out[i].velocity - exact.velocity).length() < 1e-4);
            assert!((out[i].gust - exact.gust).length() < 1e-4);
        }
        for i in [1, 3, 4] {
            assert_eq!(out[i], WindSample::default());
        }
        WindSource::sample(&f, &ps, f64::NAN, &mut out);
        assert!(out.iter().all(|s| *s == WindSample::default()));
    }

    /// Over ground at height g the field is the field at height y − g (terrain-following),
    /// through the wrappers too; a local source stays at its world position.
    #[test]
    fn over_ground_the_field_is_sampled_at_the_height_above_it() {
        use super::super::{GustConfig, GustEnvelope, LocalSource, LocalWind, RadialBlast};
        let f = std::sync::Arc::new(
            WindField::generate(&WindFieldConfig {
                size: 16,
                ..WindFieldConfig::default()
            })
            .unwrap(),
        );
        let ps = [Vec3::new(1.0, 0.5, 2.0), Vec3::new(-3.0, 2.0, 0.5)];
        let ground = [-1.5f32, 1.25];
        let above = [Vec3::new(1.0, 2.0, 2.0), Vec3::new(-3.0, 0.75, 0.5)];
        let (mut over, mut direct) = ([WindSample::default(); 2], [WindSample::default(); 2]);
        f.sample_over_ground(&ps, &ground, 0.3, &mut over);
        WindSource::sample(&f, &above, 0.3, &mut direct);
        assert_eq!(over, direct);
        // Below the ground's roughness above it: calm, though well above y = 0.
        f.sample_over_ground(&[Vec3::new(0.0, 3.01, 0.0)], &[3.0], 0.3, &mut over[..1]);
        assert_eq!(over[0], WindSample::default());
        // Gusty and LocalWind pass the ground to the field beneath them.
        let gusty = GustEnvelope::new(GustConfig::default())
            .unwrap()
            .over(f.clone());
        gusty.sample_over_ground(&ps, &ground, 0.3, &mut over);
        WindSource::sample(&gusty, &above, 0.3, &mut direct);
        assert_eq!(over, direct);
        let blast = std::sync::Arc::new(
            RadialBlast::new(Vec3::new(1.0, 0.5, 2.5), 150.0, 0.5, f32::INFINITY).unwrap(),
        );
        blast.trigger(0.0).unwrap();
        let local = LocalWind::new(f.clone()).with(blast.clone());
        local.sample_over_ground(&ps, &ground, 0.3, &mut over);
        WindSource::sample(&f, &above, 0.3, &mut direct);
        for k in 0..2 {
            let extra = blast.velocity_at(ps[k], 0.3);
            assert!((over[k].velocity - direct[k].velocity - extra).length() < 1e-5);
        }
        assert!(
            blast.velocity_at(ps[0], 0.3).length() > 0.1,
            "the blast reaches the point"
        );
    }

    /// The f32 path against the f64 reference ([`WindField::sample_precise`]) over positions within
    /// 1 km of the origin, heights from just above z0 to 40 m, times up to a day, for a plane
    /// and a volume on power-of-two and odd grids and an oblique wind. The stated tolerance,
    /// 1·10⁻³ m/s (0.1 % of a 1 m/s gust), covers f32 rounding of the lookup point
    /// (~6·10⁻⁸ × distance, in cells, times the field's gradient of ~1 m/s per cell) and of
    /// the log law.
    #[test]
    fn fast_path_matches_the_f64_sampler() {
        for (layout, size, dir) in [
            (FieldLayout::Plane, 64, [1.0, 0.0]),
            (FieldLayout::Plane, 45, [0.6, -0.8]),
            (FieldLayout::Volume, 32, [1.0, 0.0]),
            (FieldLayout::Volume, 20, [-0.3, 1.0]),
        ] {
            let f = WindField::generate(&WindFieldConfig {
                layout,
                size,
                downwind_xz: dir,
                seed: 11,
                ..WindFieldConfig::default()
            })
            .unwrap();
            let n = 2000;
            let ps: Vec<Vec3> = (0..n)
                .map(|i| {
                    let u = i as f32 / n as f32;
                    Vec3::new(
                        1000.0 * (37.0 * u).sin(),
                        0.031 + 40.0 * u * u,
                        -1000.0 * (53.0 * u).cos(),
                    )
                })
                .collect();
            let mut out = vec![WindSample::default(); n];
            let mut worst = 0.0f32;
            for t in [0.0, 0.37, 123.4, 86_400.0] {
                WindSource::sample(&f, &ps, t, &mut out);
                for (p, o) in ps.iter().zip(&out) {
                    let exact = f.sample_precise(*p, t).unwrap();
                    let dv = (o.velocity - exact.velocity).length();
                    let dg = (o.gust - exact.gust).length();
                    worst = worst.max(dv).max(dg);
                }
            }
            assert!(worst < 1e-3, "{layout:?} {size}: worst {worst} m/s");
        }
    }
}
