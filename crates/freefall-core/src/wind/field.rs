//! Wind fields a game samples anywhere, any time: a 2D plane at a reference height scaled to
//! other heights (thesis eq. 5.10) or a 3D volume, advected by the mean wind (Taylor's frozen
//! turbulence), plus 1D time series at a point (thesis Fig. 5.1).
//!
//! # Axes in a y-up world
//!
//! The mean wind blows horizontally along the unit vector `e_u = (dx, 0, dz)` given by
//! [`WindFieldConfig::downwind_xz`]. The components follow the meteorological convention:
//! **u** along the mean wind, **v** horizontal across it, **w** vertical (world +y), forming a
//! right-handed frame e_u × e_v = e_w, so `e_v = e_w × e_u = (dz, 0, -dx)` (for wind along +x,
//! v points along −z). Height above ground is world y, with the ground at y = 0.
//!
//! Grid axis 0 runs along e_u, axis 1 along e_v and (3D) axis 2 up; node (i, j, k) sits at
//! world position i·Δ·e_u + j·Δ·e_v + k·Δ·e_w. Because the spectrum is isotropic, pointing the
//! grid along the wind loses nothing, and Taylor advection becomes a shift along axis 0.
//!
//! # Time
//!
//! Taylor's hypothesis (`docs/physics.md#taylor`): u(x, t) = u'(x − U t). A plane at height h
//! moves with the local mean speed U(h) (each height is a separate layer scaled by eq. 5.10); a volume moves
//! as one block with U(h_ref), which keeps a projected volume divergence-free at all times.
//! A fixed point therefore sees gusts come and go with the spatial −β slope turned into a
//! temporal one (f = U k).
//!
//! # Amplitude
//!
//! The one-sided frequency spectrum of component p at the reference height is
//! S_p(n) = L_p n^-β ([`LogProfile::spectral_levels`], eq. 5.8 with eq. 5.9's ratios). Under
//! Taylor's hypothesis the spatial spectrum along the wind is then S_p(k) = L_p U^(1-β) k^-β,
//! which is what the grids are synthesized with, so that sampling the advected field at a
//! fixed point gives the same spectrum as a [`WindSeries`]. With U = 0 there is no turbulence.
//! [`WindField::with_turbulence_intensity`] rescales these levels to a chosen σ_u / U.
//!
//! At or below the roughness length z0 the wind is zero (the log law's own boundary).

use super::error::{finite, positive, speed, WindError};
use super::fast_ln;
use super::grid::GridShape;
use super::profile::LogProfile;
use super::sample::{PeriodicGrid, WrappedNodes};
use super::spectrum::{check_beta, SpectralSynthesis, KOLMOGOROV_BETA};
use super::terrain::Terrain;
use glam::{Vec3, Vec4};

/// The wind at one point (total velocity and gust), shared with the runtime.
use super::wind_sample::WindSample;

/// The fastest wind any source here is built for, m/s: the mean wind of a [`WindField`] and
/// the peak speed of a local source ([`super::RadialBlast`], [`super::DustDevil`],
/// [`super::MovingWake`]). Far above any wind on Earth (the fastest gust measured is
/// 113 m/s), and low enough that f32 arithmetic on it stays finite (a mean of 10³⁹ m/s
/// overflowed the field to NaN, reported as a bad spacing; a blast of 2·10¹¹ m³/s with a
/// 10⁻³² m core blew at infinite speed).
pub const MAX_WIND_SPEED: f64 = 1e4;

/// A 2D plane at a reference height or a 3D volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldLayout {
    /// A horizontal plane at the reference height, scaled to other heights by eq. 5.10 (the
    /// thesis's choice for real time).
    Plane,
    /// A periodic volume; the vertical axis wraps every n·Δ metres.
    Volume,
}

impl FieldLayout {
    /// Number of grid axes (2 or 3).
    pub fn dims(self) -> usize {
        match self {
            FieldLayout::Plane => 2,
            FieldLayout::Volume => 3,
        }
    }
}

/// Everything that defines a [`WindField`].
#[derive(Clone, Debug, PartialEq)]
pub struct WindFieldConfig {
    /// Plane or volume.
    pub layout: FieldLayout,
    /// Nodes per axis (≥ 2; any size, powers of two are not required).
    pub size: usize,
    /// Node spacing Δ, metres.
    pub spacing: f64,
    /// Mean wind speed U(h_ref) at the reference height, m/s (≥ 0).
    pub mean_speed: f64,
    /// Reference height h_ref above ground, metres (> z0).
    pub reference_height: f64,
    /// Roughness length z0, metres (> 0); see [`Terrain`].
    pub roughness: f64,
    /// Spectral exponent β (1 ≤ β ≤ 3; 5/3 is Kolmogorov).
    pub beta: f64,
    /// Horizontal direction the mean wind blows towards, as (x, z); need not be normalised.
    pub downwind_xz: [f64; 2],
    /// Project the field to be divergence-free ([`super::project_divergence_free`]).
    pub divergence_free: bool,
    /// Random seed: same seed, same field.
    pub seed: u64,
}

impl Default for WindFieldConfig {
    /// A 128² plane, 1 m spacing, 4 m/s at 2 m over open grass (z0 = 0.03 m), β = 5/3,
    /// wind along +x, seed 0.
    fn default() -> Self {
        Self {
            layout: FieldLayout::Plane,
            size: 128,
            spacing: 1.0,
            mean_speed: 4.0,
            reference_height: 2.0,
            roughness: Terrain::DwOpenGrass.roughness(),
            beta: KOLMOGOROV_BETA,
            downwind_xz: [1.0, 0.0],
            divergence_free: false,
            seed: 0,
        }
    }
}

/// Unit vectors (x, z) of e_u and e_v for a downwind direction.
fn wind_frame(downwind_xz: [f64; 2]) -> Result<([f64; 2], [f64; 2]), WindError> {
    let [x, z] = downwind_xz;
    finite("direction x", x)?;
    finite("direction z", z)?;
    let len = x.hypot(z);
    if len == 0.0 || !len.is_finite() {
        return Err(WindError::ZeroDirection { x, z });
    }
    let eu = [x / len, z / len];
    Ok((eu, [eu[1], -eu[0]]))
}

/// Population standard deviation.
fn std_dev(x: &[f32]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().map(|&v| v as f64).sum::<f64>() / n;
    (x.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// A periodic turbulent wind field over a plane or a volume, sampled by interpolation.
pub struct WindField {
    layout: FieldLayout,
    shape: GridShape,
    spacing: f64,
    beta: f64,
    profile: LogProfile,
    reference_height: f64,
    reference_speed: f64,
    e_u: [f64; 2],
    e_v: [f64; 2],
    nodes: Vec<[f32; 3]>,
    /// The nodes again, laid out for [`Self::sample_batch_fast`] (16 bytes a node and one
    /// more node along every axis: 1.1 MB beside the 0.8 MB of `nodes` for a 256² plane).
    fast: WrappedNodes,
    std: [f64; 3],
    divergence_free: bool,
    ln_z0: f64,
    inv_ln_ref: f64,
}

impl WindField {
    /// Synthesizes a field.
    ///
    /// Errors: size < 2 or too large, non-finite values, spacing ≤ 0, negative speed,
    /// z0 ≤ 0, reference height ≤ z0, β outside [1, 3], zero direction.
    ///
    /// ```
    /// use freefall_core::glam::Vec3;
    /// use freefall_core::wind::{WindFieldConfig, WindField};
    /// let field = WindField::generate(&WindFieldConfig { size: 64, ..WindFieldConfig::default() })?;
    /// let here = field.sample_precise(Vec3::new(3.0, 1.5, -2.0), 0.5)?;
    /// assert!(here.velocity.x > 0.0 || here.gust.length() > 0.0);
    /// # Ok::<(), freefall_core::wind::WindError>(())
    /// ```
    pub fn generate(config: &WindFieldConfig) -> Result<Self, WindError> {
        let spacing = positive("spacing", config.spacing)?;
        let u_ref = speed("mean speed", config.mean_speed)?;
        let beta = check_beta(config.beta)?;
        let (e_u, e_v) = wind_frame(config.downwind_xz)?;
        let h_ref = config.reference_height;
        let profile = LogProfile::from_mean_speed(u_ref, h_ref, config.roughness)?;
        let shape = GridShape::cube(config.layout.dims(), config.size)?;
        let temporal = profile.spectral_levels(h_ref)?;
        let spatial = if u_ref > 0.0 {
            temporal.map(|l| l * u_ref.powf(1.0 - beta))
        } else {
            [0.0; 3]
        };
        let synth = SpectralSynthesis::new(shape, spacing, beta)?;
        let [u, v, w] = synth.synthesize(spatial, config.divergence_free, config.seed)?;
        let std = [std_dev(&u), std_dev(&v), std_dev(&w)];
        let nodes: Vec<[f32; 3]> = u
            .iter()
            .zip(&v)
            .zip(&w)
            .map(|((&a, &b), &c)| [a, b, c])
            .collect();
        let fast = WrappedNodes::new(PeriodicGrid {
            nodes: &nodes,
            n: shape.sizes(),
        });
        let z0 = profile.roughness();
        Ok(Self {
            layout: config.layout,
            shape,
            spacing,
            beta,
            profile,
            reference_height: h_ref,
            reference_speed: u_ref,
            e_u,
            e_v,
            nodes,
            fast,
            std,
            divergence_free: config.divergence_free,
            ln_z0: z0.ln(),
            inv_ln_ref: 1.0 / (h_ref / z0).ln(),
        })
    }

    /// Plane or volume.
    pub fn layout(&self) -> FieldLayout {
        self.layout
    }

    /// The grid.
    pub fn shape(&self) -> GridShape {
        self.shape
    }

    /// Node spacing Δ, metres.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Spectral exponent β.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// The log-law profile (u*, z0).
    pub fn profile(&self) -> LogProfile {
        self.profile
    }

    /// Reference height h_ref, metres.
    pub fn reference_height(&self) -> f64 {
        self.reference_height
    }

    /// Mean speed U(h_ref), m/s.
    pub fn reference_speed(&self) -> f64 {
        self.reference_speed
    }

    /// Whether the field was projected to be divergence-free.
    pub fn is_divergence_free(&self) -> bool {
        self.divergence_free
    }

    /// Length of one period along each horizontal axis, metres (n·Δ).
    pub fn period(&self) -> f64 {
        self.shape.sizes()[0] as f64 * self.spacing
    }

    /// World-frame unit vectors (e_u, e_v, e_w): downwind, crosswind, up.
    pub fn basis(&self) -> [Vec3; 3] {
        [
            Vec3::new(self.e_u[0] as f32, 0.0, self.e_u[1] as f32),
            Vec3::new(self.e_v[0] as f32, 0.0, self.e_v[1] as f32),
            Vec3::Y,
        ]
    }

    /// The fluctuation nodes (u', v', w') in the wind frame, at the reference amplitude,
    /// in the layout of [`GridShape`].
    pub fn nodes(&self) -> &[[f32; 3]] {
        &self.nodes
    }

    /// Standard deviations of u', v', w' over the grid, m/s.
    pub fn fluctuation_std(&self) -> [f64; 3] {
        self.std
    }

    /// √(σ_u² + σ_v² + σ_w²): the typical gust magnitude at the reference height, m/s.
    pub fn gust_rms(&self) -> f64 {
        (self.std[0].powi(2) + self.std[1].powi(2) + self.std[2].powi(2)).sqrt()
    }

    /// Multiplies every fluctuation node, and so every standard deviation, by `gain` (finite,
    /// ≥ 0; the caller checks). Used by [`WindField::with_turbulence_intensity`].
    pub(super) fn scale_fluctuations(&mut self, gain: f64) {
        for node in &mut self.nodes {
            *node = node.map(|c| (f64::from(c) * gain) as f32);
        }
        self.fast = WrappedNodes::new(PeriodicGrid {
            nodes: &self.nodes,
            n: self.shape.sizes(),
        });
        self.std = self.std.map(|s| s * gain);
    }

    /// Height of node layer `k` of a volume, metres (k·Δ); the reference height for a plane.
    pub fn node_height(&self, k: usize) -> f64 {
        match self.layout {
            FieldLayout::Plane => self.reference_height,
            FieldLayout::Volume => k as f64 * self.spacing,
        }
    }

    /// Total velocity (u, v, w) in the wind frame at node (i, j, k) at time 0, m/s: the mean
    /// U at the node's height plus the fluctuation (zero at or below z0).
    pub fn node_velocity(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let grid = PeriodicGrid {
            nodes: &self.nodes,
            n: self.shape.sizes(),
        };
        let f = grid.node(i, j, k).map(f64::from);
        let h = self.node_height(k);
        if h <= self.profile.roughness() {
            return [0.0; 3];
        }
        [self.profile.mean_speed(h) + f[0], f[1], f[2]]
    }

    /// The wind at world position `p` (metres, y up) and time `t` (seconds), evaluated in
    /// f64: the reference the per-frame f32 sampler ([`super::WindSource::sample`], which the
    /// runtime calls for a batch of petals) is tested against. These are the field's two
    /// samplers, one per precision.
    ///
    /// # Errors
    /// [`WindError::NonFinite`] for a time and [`WindError::NonFinitePosition`] for a
    /// position that is not finite.
    pub fn sample_precise(&self, p: Vec3, t: f64) -> Result<WindSample, WindError> {
        finite("time", t)?;
        if !p.is_finite() {
            return Err(WindError::NonFinitePosition { index: 0 });
        }
        Ok(self.sample_unchecked(p, t))
    }

    /// [`Self::sample_precise`] without the finiteness checks (callers check).
    #[inline]
    pub(crate) fn sample_unchecked(&self, p: Vec3, t: f64) -> WindSample {
        let h = p.y as f64;
        let z0 = self.profile.roughness();
        if h <= z0 {
            return WindSample::default();
        }
        let (x, z) = (p.x as f64, p.z as f64);
        let a = x * self.e_u[0] + z * self.e_u[1];
        let b = x * self.e_v[0] + z * self.e_v[1];
        let inv_dx = 1.0 / self.spacing;
        let grid = PeriodicGrid {
            nodes: &self.nodes,
            n: self.shape.sizes(),
        };
        let (g, scale, mean) = match self.layout {
            FieldLayout::Plane => {
                // f32 logarithm: eq. 5.10's ratio needs no more; the fast path's own
                // (`fast_ln`), so the two paths differ only in the lookup's rounding.
                let s = ((fast_ln::ln(h as f32) as f64) - self.ln_z0) * self.inv_ln_ref;
                let u_h = self.reference_speed * s;
                let g = grid.bilinear((a - u_h * t) * inv_dx, b * inv_dx);
                (g, s as f32, u_h as f32)
            }
            FieldLayout::Volume => {
                let g = grid.trilinear(
                    (a - self.reference_speed * t) * inv_dx,
                    b * inv_dx,
                    h * inv_dx,
                );
                (g, 1.0, self.profile.mean_speed(h) as f32)
            }
        };
        let [e_u, e_v, _] = self.basis();
        let gust = (e_u * g[0] + e_v * g[1] + Vec3::Y * g[2]) * scale;
        WindSample {
            velocity: gust + e_u * mean,
            gust,
        }
    }
}

impl WindField {
    /// The f32 fast path of [`Self::sample`] over a batch of positions at one time: what the
    /// runtime's [`WindSource`](super::WindSource) calls. A non-finite position (or time) gets
    /// zero wind. Differences from the f64 path, all at f32 rounding level:
    ///
    /// - positions are projected on the wind frame and scaled to grid units in f32, so the
    ///   lookup point carries a relative error of ~6·10⁻⁸ of the distance from the origin
    ///   (≈ 60 µm at 1 km, against a 1 m grid);
    /// - the Taylor shift U·t is reduced modulo the period in f64 once per batch (volume), or
    ///   per sample (plane, where it depends on height), so large t costs no precision;
    /// - the log law uses an f32 logarithm (the plane: [`fast_ln`], four samples at a time,
    ///   which `sample` uses too);
    /// - cell indices wrap with a bit mask on power-of-two axes.
    ///
    /// The interpolation itself is the f64 path's arithmetic (same operations, same order, so
    /// the same bits for the same grid coordinates), over a copy of the nodes laid out for it
    /// ([`WrappedNodes`]: every axis one node longer, so that only a cell's first corner
    /// wraps, and 16 bytes a node, so that a node and the next are two aligned loads), four
    /// samples at a time, and the samples are built lane-wide.
    ///
    /// `fast_path_matches_the_f64_sampler` bounds the difference (1·10⁻³ m/s for positions
    /// within 1 km and times within a day).
    pub(crate) fn sample_batch_fast(&self, positions: &[Vec3], t: f64, out: &mut [WindSample]) {
        if !t.is_finite() {
            out.fill(WindSample::default());
            return;
        }
        let inv_dx = 1.0 / self.spacing;
        let n0 = self.shape.sizes()[0] as f64;
        let inv_n0 = 1.0 / n0;
        let grid = self.fast.grid();
        let [e_u, e_v, _] = self.basis();
        let (eu, ev) = (e_u * inv_dx as f32, e_v * inv_dx as f32);
        let z0 = self.profile.roughness() as f32;
        // Shift of the pattern along axis 0 in cells at this time (for the plane: at the
        // reference speed, scaled per sample by the log-law ratio).
        let t_cells = self.reference_speed * t * inv_dx;
        const ROUND: f64 = 6_755_399_441_055_744.0;
        let u_ref = self.reference_speed as f32;
        // The volume moves as one block: its shift is the same for every sample.
        let volume_shift = Vec4::splat(t_cells.rem_euclid(n0) as f32);
        let inv_dx32 = inv_dx as f32;
        let mean_coef = (self.profile.friction_velocity() / super::profile::KARMAN) as f32;
        let ln_z0 = self.ln_z0 as f32;
        match self.layout {
            FieldLayout::Plane => {
                four_at_a_time(positions, out, z0, [e_u, e_v], |px, _, pz, ln_h| {
                    let ln_h = ln_h.to_array();
                    let (mut s, mut shift) = ([0.0f32; 4], [0.0f32; 4]);
                    for k in 0..4 {
                        // The log-law ratio in f64 (as in `sample`): it multiplies U·t, which
                        // grows without bound, so its rounding would show as a drift at large t.
                        // s·U·t/Δ reduced to [−n0/2, n0/2] in f64 (the nearest whole number of
                        // periods from the bits of 1.5·2⁵², exact below 2⁵¹ periods), then
                        // everything in f32.
                        let s64 = (ln_h[k] as f64 - self.ln_z0) * self.inv_ln_ref;
                        let cells = s64 * t_cells;
                        let periods = (cells * inv_n0 + ROUND) - ROUND;
                        shift[k] = (cells - periods * n0) as f32;
                        s[k] = s64 as f32;
                    }
                    let x = px * eu.x + pz * eu.z - Vec4::from_array(shift);
                    let y = px * ev.x + pz * ev.z;
                    let s = Vec4::from_array(s);
                    (grid.bilinear4(x, y), s, s * u_ref)
                })
            }
            FieldLayout::Volume => {
                four_at_a_time(positions, out, z0, [e_u, e_v], |px, h, pz, ln_h| {
                    let x = px * eu.x + pz * eu.z - volume_shift;
                    let y = px * ev.x + pz * ev.z;
                    let g = grid.trilinear4(x, y, h * inv_dx32);
                    (g, Vec4::ONE, (ln_h - Vec4::splat(ln_z0)) * mean_coef)
                })
            }
        }
    }
}

/// The loop of [`WindField::sample_batch_fast`]: `positions` four at a time (a short last
/// group padded), calm air in `out` for a lane at or below `z0` (or NaN) or not finite, and
/// for the others `lookup(x, y, z, ln y)` of the four lanes: the interpolated (u′, v′, w′)
/// as lane-wide columns, the scale of the gust and the mean speed along e_u, turned into
/// world-frame samples by `e_u` and `e_v` lane-wide. Every lane goes through the same
/// operations, so a sample does not depend on where it sits in the batch.
#[inline(always)]
fn four_at_a_time(
    positions: &[Vec3],
    out: &mut [WindSample],
    z0: f32,
    [e_u, e_v]: [Vec3; 2],
    mut lookup: impl FnMut(Vec4, Vec4, Vec4, Vec4) -> ([Vec4; 3], Vec4, Vec4),
) {
    let n = positions.len().min(out.len());
    for (p, o) in positions[..n].chunks(4).zip(out[..n].chunks_mut(4)) {
        let lanes: [Vec3; 4] = p.try_into().unwrap_or_else(|_| {
            let mut padded = [Vec3::ONE; 4];
            padded[..p.len()].copy_from_slice(p);
            padded
        });
        let px = Vec4::new(lanes[0].x, lanes[1].x, lanes[2].x, lanes[3].x);
        let h = Vec4::new(lanes[0].y, lanes[1].y, lanes[2].y, lanes[3].y);
        let pz = Vec4::new(lanes[0].z, lanes[1].z, lanes[2].z, lanes[3].z);
        // Above z0 is false for a NaN or −∞ height, so only +∞ is left to rule out there.
        let live = h.cmpgt(Vec4::splat(z0))
            & h.cmplt(Vec4::INFINITY)
            & px.is_finite_mask()
            & pz.is_finite_mask();
        let ln_h = fast_ln::ln4(Vec4::select(live, h, Vec4::ONE));
        let ([g0, g1, g2], scale, mean) = lookup(px, h, pz, ln_h);
        // gust = (e_u g0 + e_v g1 + ŷ g2)·scale, velocity = gust + e_u·mean, per component
        // (e_u and e_v are horizontal), zero in the lanes that are not live.
        let calm = |v: Vec4| Vec4::select(live, v, Vec4::ZERO);
        let gx = (g0 * e_u.x + g1 * e_v.x) * scale;
        let gz = (g0 * e_u.z + g1 * e_v.z) * scale;
        let gust = [calm(gx), calm(g2 * scale), calm(gz)];
        let velocity = [calm(gx + mean * e_u.x), gust[1], calm(gz + mean * e_u.z)];
        let sample = |k: usize| WindSample {
            velocity: Vec3::new(velocity[0][k], velocity[1][k], velocity[2][k]),
            gust: Vec3::new(gust[0][k], gust[1][k], gust[2][k]),
        };
        if let Ok(o) = <&mut [WindSample; 4]>::try_from(&mut *o) {
            // Written out: as a loop, each lane was picked through a jump table.
            *o = [sample(0), sample(1), sample(2), sample(3)];
        } else {
            for (k, o) in o.iter_mut().enumerate() {
                *o = sample(k);
            }
        }
    }
}

/// Errors on the first non-finite position.
pub(crate) fn check_positions(positions: &[Vec3]) -> Result<(), WindError> {
    match positions.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(WindError::NonFinitePosition { index }),
        None => Ok(()),
    }
}

/// Everything that defines a [`WindSeries`].
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesConfig {
    /// Number of samples (≥ 2).
    pub samples: usize,
    /// Time step, seconds.
    pub dt: f64,
    /// Mean wind speed U(h), m/s.
    pub mean_speed: f64,
    /// Height h above ground, metres (> z0).
    pub height: f64,
    /// Roughness length z0, metres.
    pub roughness: f64,
    /// Spectral exponent β (1 ≤ β ≤ 3).
    pub beta: f64,
    /// Random seed.
    pub seed: u64,
}

impl Default for SeriesConfig {
    /// Thesis Fig. 5.1: U = 4 m/s at h = 2 m, z0 = 0.3 m, β = 5/3; 1024 samples of 0.1 s.
    fn default() -> Self {
        Self {
            samples: 1024,
            dt: 0.1,
            mean_speed: 4.0,
            height: 2.0,
            roughness: 0.3,
            beta: KOLMOGOROV_BETA,
            seed: 0,
        }
    }
}

/// A periodic time series of the wind at one point (thesis Fig. 5.1), in the wind frame.
#[derive(Clone, Debug, PartialEq)]
pub struct WindSeries {
    dt: f64,
    mean_speed: f64,
    components: [Vec<f32>; 3],
}

impl WindSeries {
    /// Synthesizes a series with one-sided spectra S_p(n) = L_p n^-β.
    ///
    /// ```
    /// use freefall_core::wind::{SeriesConfig, WindSeries};
    /// let s = WindSeries::generate(&SeriesConfig::default())?;
    /// assert_eq!(s.len(), 1024);
    /// let [u, _v, _w] = s.velocity(10);
    /// assert!(u.is_finite());
    /// # Ok::<(), freefall_core::wind::WindError>(())
    /// ```
    pub fn generate(config: &SeriesConfig) -> Result<Self, WindError> {
        let dt = positive("time step", config.dt)?;
        let profile =
            LogProfile::from_mean_speed(config.mean_speed, config.height, config.roughness)?;
        let levels = profile.spectral_levels(config.height)?;
        let synth = SpectralSynthesis::new(GridShape::new(&[config.samples])?, dt, config.beta)?;
        let components = synth.synthesize(levels, false, config.seed)?;
        Ok(Self {
            dt,
            mean_speed: config.mean_speed,
            components,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.components[0].len()
    }

    /// Always false: a series has at least two samples.
    pub fn is_empty(&self) -> bool {
        self.components[0].is_empty()
    }

    /// Time step, seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of sample `i`, seconds.
    pub fn time(&self, i: usize) -> f64 {
        i as f64 * self.dt
    }

    /// Mean speed U(h), m/s.
    pub fn mean_speed(&self) -> f64 {
        self.mean_speed
    }

    /// (u, v, w) at sample `i` (wrapping), m/s: u includes the mean speed.
    pub fn velocity(&self, i: usize) -> [f64; 3] {
        let i = i % self.len();
        let [u, v, w] = &self.components;
        [self.mean_speed + u[i] as f64, v[i] as f64, w[i] as f64]
    }

    /// The fluctuations u', v', w'.
    pub fn fluctuations(&self) -> &[Vec<f32>; 3] {
        &self.components
    }

    /// Standard deviations of u', v', w', m/s.
    pub fn fluctuation_std(&self) -> [f64; 3] {
        self.components.each_ref().map(|c| std_dev(c))
    }
}

#[cfg(test)]
mod tests {
    use super::super::psd_fit::{axis0_spectrum, fit_slope};
    use super::*;
    use crate::test_support::assert_close;

    fn plane(size: usize, seed: u64) -> WindField {
        WindField::generate(&WindFieldConfig {
            size,
            seed,
            ..WindFieldConfig::default()
        })
        .unwrap()
    }

    #[test]
    fn mean_at_height_follows_the_log_law() {
        // U(2 m) = 4 m/s over z0 = 0.03 m: U(h) = 4 ln(h/0.03)/ln(2/0.03) (eq. 5.6).
        let f = plane(64, 1);
        for h in [0.5f32, 1.0, 2.0, 7.0] {
            let n = 64;
            let mut sum = Vec3::ZERO;
            for i in 0..n {
                for j in 0..n {
                    let p = Vec3::new(i as f32, h, -(j as f32));
                    sum += f.sample_precise(p, 0.0).unwrap().velocity;
                }
            }
            let mean = sum / (n * n) as f32;
            let expected = 4.0 * (h as f64 / 0.03).ln() / (2.0f64 / 0.03).ln();
            assert_close!(mean.x as f64, expected, rel = 1e-4, "h {h}: {mean}");
            assert_close!(mean.y, 0.0, abs = 1e-4);
            assert_close!(mean.z, 0.0, abs = 1e-4);
        }
        let s = WindSeries::generate(&SeriesConfig::default()).unwrap();
        let mean_u = (0..s.len()).map(|i| s.velocity(i)[0]).sum::<f64>() / s.len() as f64;
        assert_close!(mean_u, 4.0, abs = 1e-5);
    }

    #[test]
    fn component_deviations_keep_eq_5_9_ratios() {
        for std in [
            plane(96, 4).fluctuation_std(),
            WindField::generate(&WindFieldConfig {
                layout: FieldLayout::Volume,
                size: 24,
                ..WindFieldConfig::default()
            })
            .unwrap()
            .fluctuation_std(),
            WindSeries::generate(&SeriesConfig::default())
                .unwrap()
                .fluctuation_std(),
        ] {
            assert!(std[0] > 0.0);
            assert_close!(std[1] / std[0], 0.88, abs = 0.01, "{std:?}");
            assert_close!(std[2] / std[0], 0.55, abs = 0.01, "{std:?}");
        }
    }

    #[test]
    fn series_and_fixed_point_in_advected_field_have_the_kolmogorov_slope() {
        let s = WindSeries::generate(&SeriesConfig {
            samples: 2048,
            ..SeriesConfig::default()
        })
        .unwrap();
        let (f, p) = axis0_spectrum(&s.fluctuations()[0], [2048, 1, 1], 0.1);
        let (slope, _) = fit_slope(&f[4..256], &p[4..256]);
        assert_close!(slope, -(5.0 / 3.0), abs = 0.02, "series slope {slope}");

        // Fixed points in a plane advected at U(2 m) = 4 m/s, sampled every 0.25 s (one
        // node spacing per step): gusts come and go with the −5/3 character in time. The
        // periodograms of the 256 points on a crosswind line are averaged, which leaves the
        // plane's 1D spectrum along the wind, seen through sampling and advection.
        let field = plane(256, 2);
        let n = 256;
        let dt = 0.25;
        let mut mean_psd = vec![0.0; n / 2 + 1];
        let mut freqs = Vec::new();
        for j in 0..n {
            let p = Vec3::new(0.0, 2.0, -(j as f32));
            let u: Vec<f32> = (0..n)
                .map(|i| field.sample_precise(p, i as f64 * dt).unwrap().gust.x)
                .collect();
            assert!(
                u.iter().any(|&x| x != u[0]),
                "the point must see changing wind"
            );
            let (f, psd) = axis0_spectrum(&u, [n, 1, 1], dt);
            freqs = f;
            for (m, s) in mean_psd.iter_mut().zip(psd) {
                *m += s / n as f64;
            }
        }
        let (slope, _) = fit_slope(&freqs[3..n / 8], &mean_psd[3..n / 8]);
        assert_close!(slope, -(5.0 / 3.0), abs = 0.15, "fixed-point slope {slope}");
    }

    #[test]
    fn taylor_advection_moves_the_pattern_by_u_t() {
        for layout in [FieldLayout::Plane, FieldLayout::Volume] {
            let f = WindField::generate(&WindFieldConfig {
                layout,
                size: 32,
                downwind_xz: [1.0, 1.0],
                ..WindFieldConfig::default()
            })
            .unwrap();
            let h = 2.0f32; // the reference height: the plane moves at exactly 4 m/s there
            let [e_u, ..] = f.basis();
            let t = 1.7;
            let shift = 4.0 * t as f32;
            for q in [Vec3::new(1.3, h, 2.2), Vec3::new(-5.0, h, 9.1)] {
                let later = f.sample_precise(q + e_u * shift, t).unwrap();
                let now = f.sample_precise(q, 0.0).unwrap();
                assert!(
                    (later.velocity - now.velocity).length() < 1e-3,
                    "{layout:?}"
                );
                // ...and the field does change at the fixed point.
                assert!((f.sample_precise(q, t).unwrap().gust - now.gust).length() > 1e-3);
            }
        }
    }

    #[test]
    fn fields_are_periodic() {
        let f = plane(40, 5);
        let l = f.period() as f32;
        let [e_u, e_v, _] = f.basis();
        for q in [Vec3::new(0.3, 1.0, 0.7), Vec3::new(17.2, 3.0, -4.4)] {
            let a = f.sample_precise(q, 0.4).unwrap().velocity;
            let b = f
                .sample_precise(q + e_u * l - e_v * (2.0 * l), 0.4)
                .unwrap()
                .velocity;
            assert!((a - b).length() < 1e-3);
        }
        let v = WindField::generate(&WindFieldConfig {
            layout: FieldLayout::Volume,
            size: 16,
            reference_height: 1.0,
            ..WindFieldConfig::default()
        })
        .unwrap();
        let l = v.period() as f32;
        let q = Vec3::new(2.5, 3.25, 1.5);
        let a = v.sample_precise(q, 0.0).unwrap().gust;
        let b = v.sample_precise(q + Vec3::new(l, l, -l), 0.0).unwrap().gust;
        assert!((a - b).length() < 1e-3);
    }

    #[test]
    fn same_seed_same_field() {
        assert_eq!(plane(32, 9).nodes(), plane(32, 9).nodes());
        assert_ne!(plane(32, 9).nodes(), plane(32, 10).nodes());
    }

    #[test]
    fn ground_and_calm_give_no_wind() {
        let f = plane(16, 0);
        assert_eq!(
            f.sample_precise(Vec3::new(1.0, 0.01, 1.0), 0.0).unwrap(),
            WindSample::default()
        );
        assert_eq!(
            f.sample_precise(Vec3::new(1.0, -3.0, 1.0), 0.0).unwrap(),
            WindSample::default()
        );
        let calm = WindField::generate(&WindFieldConfig {
            mean_speed: 0.0,
            size: 16,
            ..WindFieldConfig::default()
        })
        .unwrap();
        assert_eq!(calm.gust_rms(), 0.0);
        assert_eq!(
            calm.sample_precise(Vec3::new(1.0, 2.0, 1.0), 3.0)
                .unwrap()
                .velocity,
            Vec3::ZERO
        );
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        let base = WindFieldConfig::default();
        let cases = [
            WindFieldConfig {
                size: 0,
                ..base.clone()
            },
            WindFieldConfig {
                size: 1,
                ..base.clone()
            },
            WindFieldConfig {
                spacing: 0.0,
                ..base.clone()
            },
            WindFieldConfig {
                spacing: f64::NAN,
                ..base.clone()
            },
            WindFieldConfig {
                mean_speed: -1.0,
                ..base.clone()
            },
            WindFieldConfig {
                mean_speed: f64::INFINITY,
                ..base.clone()
            },
            WindFieldConfig {
                reference_height: 0.03,
                ..base.clone()
            },
            WindFieldConfig {
                reference_height: 0.01,
                ..base.clone()
            },
            WindFieldConfig {
                roughness: 0.0,
                ..base.clone()
            },
            WindFieldConfig {
                beta: 3.5,
                ..base.clone()
            },
            WindFieldConfig {
                downwind_xz: [0.0, 0.0],
                ..base.clone()
            },
            WindFieldConfig {
                downwind_xz: [f64::NAN, 1.0],
                ..base.clone()
            },
            WindFieldConfig {
                size: 1 << 14,
                layout: FieldLayout::Volume,
                ..base.clone()
            },
        ];
        for c in cases {
            assert!(WindField::generate(&c).is_err(), "{c:?}");
        }
        assert!(matches!(
            WindField::generate(&WindFieldConfig {
                reference_height: 0.02,
                ..base
            }),
            Err(WindError::HeightNotAboveRoughness { .. })
        ));
        assert!(matches!(
            WindSeries::generate(&SeriesConfig {
                samples: 0,
                ..SeriesConfig::default()
            }),
            Err(WindError::SizeTooSmall { .. })
        ));
        assert!(WindSeries::generate(&SeriesConfig {
            dt: -0.1,
            ..SeriesConfig::default()
        })
        .is_err());
    }
}
