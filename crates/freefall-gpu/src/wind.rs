//! The wind as the shader's records: [`GpuWind`], built from a source's
//! [`WindDescription`] ([`WindSource::describe`]) for the sources the shader reproduces
//! (still air, uniform wind and the spectral [`WindField`], plane or volume).
//!
//! The constants are the ones the core's f32 wind fast path uses (the `WindSource`
//! implementation of [`WindField`]), so a shader that follows that path step by step samples
//! the same field to f32 rounding.

use bytemuck::{Pod, Zeroable};

use freefall_core::wind::{FieldLayout, WindDescription, WindField, WindSource, KARMAN};

/// Which sampler [`GpuWindParams`] describes (its `kind` word).
pub mod gpu_wind_kind {
    /// No wind: every sample is zero.
    pub const STILL: u32 = 0;
    /// One velocity everywhere, no gust.
    pub const UNIFORM: u32 = 1;
    /// A [`WindField`](freefall_core::wind::WindField) plane, scaled to other heights by the log law (eq. 5.10).
    pub const PLANE: u32 = 2;
    /// A [`WindField`](freefall_core::wind::WindField) volume.
    pub const VOLUME: u32 = 3;
}

/// The sampling constants of a [`GpuWind`], laid out as a WGSL uniform block of five
/// `vec4`s (80 bytes, `#[repr(C)]`, no padding).
///
/// Units: positions in metres, grid coordinates in cells, speeds in m/s.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuWindParams {
    /// `[kind, n0, n1, n2]`: the sampler ([`gpu_wind_kind`]) and the grid's node counts
    /// along the downwind, crosswind and vertical axes (1 for a missing axis).
    pub kind_and_sizes: [u32; 4],
    /// `[vx, vy, vz, 0]`: the velocity of a uniform wind, m/s.
    pub uniform_velocity: [f32; 4],
    /// `[e_u.x, e_u.z, e_v.x, e_v.z] / Δ`: world x and z to grid cells along the downwind
    /// and crosswind axes (f32 products, as the fast path forms them).
    pub to_cells: [f32; 4],
    /// `[e_u.x, e_u.z, e_v.x, e_v.z]`: the downwind and crosswind unit vectors (their y is 0).
    pub basis: [f32; 4],
    /// Plane: `[z0, U(h_ref), ln z0, 1 / ln(h_ref / z0)]`; volume:
    /// `[z0, 1 / Δ, ln z0, u* / κ]` (the log law U(h) = u*/κ · (ln h − ln z0)).
    pub profile: [f32; 4],
}

/// A wind source as plain data: the sampling constants and the grid nodes, ready to upload.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuWind {
    /// The constants (a uniform block).
    pub params: GpuWindParams,
    /// The fluctuation nodes (u′, v′, w′, 0) in the wind frame, in the layout of
    /// [`GridShape`](freefall_core::wind::GridShape) (axis 0 fastest); empty for still air and uniform wind.
    pub nodes: Vec<[f32; 4]>,
    /// U(h_ref) / Δ, cells per second: how fast the frozen pattern moves along axis 0
    /// (Taylor's hypothesis); 0 without a grid.
    pub cells_per_second: f64,
}

impl GpuWind {
    /// The pattern's shift along axis 0 at field time `t`, in cells, computed as the CPU
    /// sampler does (`U·t/Δ` in f64). A volume shifts by this modulo n0; a plane by it times
    /// the log-law ratio of each sample's height.
    pub fn shift_cells(&self, t: f64) -> f64 {
        self.cells_per_second * t
    }

    /// Still air.
    pub fn still() -> Self {
        GpuWind {
            params: GpuWindParams {
                kind_and_sizes: [gpu_wind_kind::STILL, 1, 1, 1],
                ..GpuWindParams::default()
            },
            nodes: Vec::new(),
            cells_per_second: 0.0,
        }
    }

    /// Whether the shader samples the described wind: the models
    /// [`GpuWind::from_description`] turns into records, decided without building them (a
    /// spectral field's nodes are megabytes).
    pub fn is_sampled(description: &WindDescription<'_>) -> bool {
        matches!(
            description,
            WindDescription::Still | WindDescription::Uniform { .. } | WindDescription::Spectral(_)
        )
    }

    /// The shader's records of a described wind, or `None` for a description the shader
    /// does not sample (a model added to [`WindDescription`] after this crate).
    pub fn from_description(description: &WindDescription<'_>) -> Option<GpuWind> {
        match *description {
            WindDescription::Still => Some(GpuWind::still()),
            WindDescription::Uniform { velocity } => {
                let mut wind = GpuWind::still();
                wind.params.kind_and_sizes[0] = gpu_wind_kind::UNIFORM;
                wind.params.uniform_velocity = [velocity.x, velocity.y, velocity.z, 0.0];
                Some(wind)
            }
            WindDescription::Spectral(field) => Some(spectral(field)),
            _ => None,
        }
    }

    /// The shader's records of `source`, or `None` when it has no description the shader
    /// samples (e.g. `SineGusts`, `Gusty`, `LocalWind` or a game's own source).
    pub fn of(source: &dyn WindSource) -> Option<GpuWind> {
        source
            .describe()
            .as_ref()
            .and_then(GpuWind::from_description)
    }
}

/// The spectral field's constants as the f32 fast path forms them.
fn spectral(field: &WindField) -> GpuWind {
    let [e_u, e_v, _] = field.basis();
    let inv_dx = 1.0 / field.spacing();
    let (eu, ev) = (e_u * inv_dx as f32, e_v * inv_dx as f32);
    let [n0, n1, n2] = field.shape().sizes();
    let z0 = field.profile().roughness();
    let h_ref = field.reference_height();
    let (kind, profile) = match field.layout() {
        FieldLayout::Plane => (
            gpu_wind_kind::PLANE,
            [
                z0 as f32,
                field.reference_speed() as f32,
                z0.ln() as f32,
                (1.0 / (h_ref / z0).ln()) as f32,
            ],
        ),
        FieldLayout::Volume => (
            gpu_wind_kind::VOLUME,
            [
                z0 as f32,
                inv_dx as f32,
                z0.ln() as f32,
                (field.profile().friction_velocity() / KARMAN) as f32,
            ],
        ),
    };
    GpuWind {
        params: GpuWindParams {
            kind_and_sizes: [kind, n0 as u32, n1 as u32, n2 as u32],
            uniform_velocity: [0.0; 4],
            to_cells: [eu.x, eu.z, ev.x, ev.z],
            basis: [e_u.x, e_u.z, e_v.x, e_v.z],
            profile,
        },
        nodes: field
            .nodes()
            .iter()
            .map(|&[u, v, w]| [u, v, w, 0.0])
            .collect(),
        cells_per_second: field.reference_speed() * inv_dx,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::glam::Vec3;
    use freefall_core::wind::{SineGusts, StillAir, UniformWind, WindFieldConfig, WindSample};

    /// Bilinear sampling from the exported constants and nodes, written out the way a shader
    /// does it, against the CPU fast path.
    #[test]
    fn exported_plane_reproduces_the_fast_path() {
        let f = WindField::generate(&WindFieldConfig {
            size: 16,
            downwind_xz: [0.6, 0.8],
            ..WindFieldConfig::default()
        })
        .unwrap();
        let g = GpuWind::of(&f).unwrap();
        let p = g.params;
        assert_eq!(p.kind_and_sizes, [gpu_wind_kind::PLANE, 16, 16, 1]);
        let t = 1.25;
        for i in 0..50 {
            let pos = Vec3::new(
                i as f32 * 0.37 - 4.0,
                0.2 + i as f32 * 0.11,
                3.0 - i as f32 * 0.21,
            );
            let mut cpu = [WindSample::default()];
            WindSource::sample(&f, &[pos], t, &mut cpu);
            let s = (pos.y.ln() - p.profile[2]) * p.profile[3];
            let shift = (s as f64 * g.shift_cells(t)).rem_euclid(16.0) as f32;
            let x = pos.x * p.to_cells[0] + pos.z * p.to_cells[1] - shift;
            let y = pos.x * p.to_cells[2] + pos.z * p.to_cells[3];
            let node = |i: f32, j: f32| {
                let (i, j) = (i.rem_euclid(16.0) as usize, j.rem_euclid(16.0) as usize);
                g.nodes[j * 16 + i]
            };
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let mut n = [0.0f32; 3];
            for (c, v) in n.iter_mut().enumerate() {
                let a = node(x0, y0)[c] * (1.0 - fx) + node(x0 + 1.0, y0)[c] * fx;
                let b = node(x0, y0 + 1.0)[c] * (1.0 - fx) + node(x0 + 1.0, y0 + 1.0)[c] * fx;
                *v = a * (1.0 - fy) + b * fy;
            }
            let e_u = Vec3::new(p.basis[0], 0.0, p.basis[1]);
            let e_v = Vec3::new(p.basis[2], 0.0, p.basis[3]);
            let gust = (e_u * n[0] + e_v * n[1] + Vec3::Y * n[2]) * s;
            let velocity = gust + e_u * (p.profile[1] * s);
            assert!((gust - cpu[0].gust).length() < 1e-4, "{pos}");
            assert!((velocity - cpu[0].velocity).length() < 1e-4, "{pos}");
        }
    }

    #[test]
    fn only_described_sources_have_gpu_records() {
        let uniform = UniformWind {
            velocity: Vec3::new(1.0, 0.0, -2.0),
        };
        let g = GpuWind::of(&uniform).unwrap();
        assert_eq!(g.params.kind_and_sizes[0], gpu_wind_kind::UNIFORM);
        assert_eq!(g.params.uniform_velocity, [1.0, 0.0, -2.0, 0.0]);
        assert_eq!(GpuWind::of(&StillAir), Some(GpuWind::still()));
        let shared: std::sync::Arc<dyn WindSource> = std::sync::Arc::new(uniform);
        assert_eq!(GpuWind::of(&shared), Some(g));
        let gusts = SineGusts {
            mean: Vec3::X,
            amplitude: 0.5,
            wavelength: 3.0,
        };
        assert_eq!(GpuWind::of(&gusts), None);
        assert_eq!(std::mem::size_of::<GpuWindParams>(), 80);
        // `is_sampled` answers as `from_description` does, without building records.
        let field = WindField::generate(&WindFieldConfig {
            size: 8,
            ..WindFieldConfig::default()
        })
        .unwrap();
        for d in [
            WindDescription::Still,
            WindDescription::Uniform { velocity: Vec3::X },
            WindDescription::Spectral(&field),
        ] {
            assert!(GpuWind::is_sampled(&d));
            assert!(GpuWind::from_description(&d).is_some());
        }
    }
}
