//! Local wind sources a game places and moves: a radial blast, a dust-devil vortex and the
//! wake of a moving body, composed with any base [`WindSource`] by [`LocalWind`].
//!
//! Frame: world, right-handed, y up, metres, seconds, velocities in m/s. The models and
//! their sources are in `docs/physics.md` (section "Local wind sources"); each type's docs
//! state its formula.
//!
//! Moving a source: a source's position (and a wake's velocity) lives in atomics, so a game
//! keeps an `Arc` of it, hands a clone to [`LocalWind::with`], and calls `set_position`
//! through its own `Arc` every frame — no lock, no allocation. Set them between runtime
//! steps, not while one runs: a step samples in parallel chunks and must see one position.
//!
//! A local source's velocity is added to both `velocity` and `gust` of the base sample: it
//! is not part of the mean wind at that height, so it counts as a fluctuation (and drives
//! the orientation noise like one).

use std::f32::consts::PI;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::Arc;

use glam::Vec3;

use super::error::{finite, positive, WindError};
use super::source::WindSource;
use super::wind_sample::WindSample;
use super::MAX_WIND_SPEED;
use crate::world::{within_extent, MAX_EXTENT};
use crate::InvalidParameter;

/// A local wind source: a velocity field added on top of a base wind.
pub trait LocalSource: Send + Sync {
    /// The source's velocity at `position` (metres, world frame) at field time `time`
    /// (seconds), m/s. Zero for a non-finite position or time; never NaN.
    fn velocity_at(&self, position: Vec3, time: f64) -> Vec3;

    /// Adds the source's velocity at each of `positions` to both `velocity` and `gust` of
    /// `out` (same length). Allocation-free.
    fn add_to(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        for (p, o) in positions.iter().zip(out.iter_mut()) {
            let v = self.velocity_at(*p, time);
            o.velocity += v;
            o.gust += v;
        }
    }
}

/// A shared local source (the game keeps one `Arc` to move it, the wind holds another).
impl<L: LocalSource + ?Sized> LocalSource for Arc<L> {
    fn velocity_at(&self, position: Vec3, time: f64) -> Vec3 {
        (**self).velocity_at(position, time)
    }

    fn add_to(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        (**self).add_to(positions, time, out)
    }
}

/// A base wind plus local sources: samples the base, then adds each local source. Sampling
/// allocates nothing; sources are added in the order given, so the sum is the same bits on
/// any thread count.
///
/// ```
/// use std::sync::Arc;
/// use freefall_core::glam::Vec3;
/// use freefall_core::wind::{
///     GustConfig, GustEnvelope, LocalWind, RadialBlast, UniformWind, WindSample, WindSource,
/// };
/// let blast = Arc::new(RadialBlast::new(Vec3::new(0.0, 0.5, 0.0), 50.0, 1.0, 1.5)?);
/// let base = UniformWind { velocity: Vec3::new(3.0, 0.0, 0.0) };
/// let wind = LocalWind::new(GustEnvelope::new(GustConfig::default())?.over(base))
///     .with(blast.clone());
/// // The game, on a key press and every frame after:
/// blast.trigger(10.0);
/// blast.set_position(Vec3::new(2.0, 0.5, 0.0));
/// let mut out = [WindSample::default(); 1];
/// wind.sample(&[Vec3::new(4.0, 0.5, 0.0)], 10.1, &mut out);
/// assert!(out[0].gust.x > 0.0, "the blast pushes outwards");
/// # Ok::<(), freefall_core::wind::WindError>(())
/// ```
pub struct LocalWind<W> {
    base: W,
    locals: Vec<Arc<dyn LocalSource>>,
}

impl<W: WindSource> LocalWind<W> {
    /// `base` with no local sources yet.
    pub fn new(base: W) -> Self {
        LocalWind {
            base,
            locals: Vec::new(),
        }
    }

    /// Adds a local source (pass an `Arc` clone to keep moving it).
    pub fn with(mut self, source: impl LocalSource + 'static) -> Self {
        self.push(source);
        self
    }

    /// Adds a local source.
    pub fn push(&mut self, source: impl LocalSource + 'static) {
        self.locals.push(Arc::new(source));
    }

    /// The base wind.
    pub fn base(&self) -> &W {
        &self.base
    }

    /// The base wind, mutably (e.g. to change a gust envelope).
    pub fn base_mut(&mut self) -> &mut W {
        &mut self.base
    }

    /// Number of local sources.
    pub fn len(&self) -> usize {
        self.locals.len()
    }

    /// Whether there are no local sources.
    pub fn is_empty(&self) -> bool {
        self.locals.is_empty()
    }
}

impl<W: WindSource> LocalWind<W> {
    /// Adds every local source's wind at `positions` to `out`.
    fn add_locals(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        for l in &self.locals {
            l.add_to(positions, time, out);
        }
    }
}

impl<W: WindSource> WindSource for LocalWind<W> {
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        self.base.sample(positions, time, out);
        self.add_locals(positions, time, out);
    }

    /// The base wind over the ground; the local sources stay where they are in the world.
    fn sample_over_ground(
        &self,
        positions: &[Vec3],
        ground: &[f32],
        time: f64,
        out: &mut [WindSample],
    ) {
        self.base.sample_over_ground(positions, ground, time, out);
        self.add_locals(positions, time, out);
    }
}

/// A point that can be moved through a shared reference (three f32s in atomics).
#[derive(Debug)]
struct AtomicVec3([AtomicU32; 3]);

impl AtomicVec3 {
    fn new(v: Vec3) -> Self {
        AtomicVec3(v.to_array().map(|c| AtomicU32::new(c.to_bits())))
    }

    fn load(&self) -> Vec3 {
        Vec3::from_array(
            self.0
                .each_ref()
                .map(|c| f32::from_bits(c.load(Ordering::Relaxed))),
        )
    }

    fn store(&self, v: Vec3) {
        for (c, x) in self.0.iter().zip(v.to_array()) {
            c.store(x.to_bits(), Ordering::Relaxed);
        }
    }
}

fn finite_vec(name: &'static str, v: Vec3) -> Result<Vec3, WindError> {
    for c in v.to_array() {
        finite(name, f64::from(c))?;
        in_range(name, c, -MAX_EXTENT, MAX_EXTENT)?;
    }
    Ok(v)
}

/// The smallest radius, width, length, reach or height of a local source, metres (1 mm):
/// below it the squared sizes its wind divides by underflow f32 (a blast with a 10⁻³² m core
/// blew at infinite speed next to its centre).
pub const MIN_SOURCE_SIZE: f32 = 1e-3;

/// The largest `lift` factor of a [`MovingWake`] (a game parameter: the vertical wind is
/// `lift` times the wake's speed).
pub const MAX_LIFT: f32 = 100.0;

/// Checks `value` lies in [min, max].
fn in_range(name: &'static str, value: f32, min: f32, max: f32) -> Result<f32, WindError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(WindError::OutOfRange {
            name,
            value: f64::from(value),
            min: f64::from(min),
            max: f64::from(max),
        })
    }
}

/// A finite positive size in [`MIN_SOURCE_SIZE`], [`MAX_EXTENT`].
fn size(name: &'static str, value: f32) -> Result<f32, WindError> {
    positive(name, f64::from(value))?;
    in_range(name, value, MIN_SOURCE_SIZE, MAX_EXTENT)
}

/// Checks a peak speed (m/s, computed in f64) against [`MAX_WIND_SPEED`].
fn peak(name: &'static str, speed: f64) -> Result<(), WindError> {
    if speed <= MAX_WIND_SPEED {
        Ok(())
    } else {
        Err(WindError::SpeedTooHigh {
            name,
            value: speed,
            max: MAX_WIND_SPEED,
        })
    }
}

/// The fastest wind of a wake behind a body moving at `velocity` with `lift`, m/s.
fn wake_peak(velocity: Vec3, lift: f32) -> f64 {
    f64::from(velocity.length()) * (1.0 + f64::from(lift) * f64::from(lift)).sqrt()
}

/// Smoothstep of x clamped to [0, 1]: 0 → 0, 1 → 1, zero slope at both ends.
fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// A radial blast: an explosion, or the outflow under a helicopter.
///
/// The flow of a point source of volume flux Q (m³/s) in incompressible potential flow,
/// u = Q/(4π r²) r̂ (e.g. Batchelor, *An Introduction to Fluid Dynamics*, 1967, ch. 2),
/// with an algebraic core of radius a so it stays finite at the centre:
///
/// u(r, t) = Q(t) r / (4π (r² + a²)^(3/2)) r̂,  Q(t) = Q₀ e^(−(t − t₀)/τ) for t ≥ t₀, 0 before.
///
/// Far from the core the flux through any sphere tends to Q(t) (mass conservation); the
/// outward speed peaks at r = a/√2 with Q/(4π a²)·2/(3√3). A blast is off until
/// [`RadialBlast::trigger`]; an infinite decay time τ gives a steady outflow (downwash).
/// The source flows into all directions: put the centre a little above the ground.
#[derive(Debug)]
pub struct RadialBlast {
    centre: AtomicVec3,
    /// Trigger time t₀ (f64 bits); +∞ while not triggered.
    start: AtomicU64,
    flux: f32,
    core_radius: f32,
    decay_time: f32,
}

impl RadialBlast {
    /// A blast at `centre` (m) of peak volume flux `flux` Q₀ (m³/s, > 0), core radius
    /// `core_radius` a (m, > 0) and decay time `decay_time` τ (s, > 0, may be infinite).
    /// It blows from its first [`RadialBlast::trigger`].
    ///
    /// # Errors
    /// [`WindError::NonFinite`] / [`WindError::NotPositive`] for a bad parameter,
    /// [`WindError::OutOfRange`] for a centre beyond [`MAX_EXTENT`] or a core radius outside
    /// [[`MIN_SOURCE_SIZE`], [`MAX_EXTENT`]], [`WindError::SpeedTooHigh`] for a peak speed
    /// above [`MAX_WIND_SPEED`].
    pub fn new(
        centre: Vec3,
        flux: f32,
        core_radius: f32,
        decay_time: f32,
    ) -> Result<Self, WindError> {
        finite_vec("centre", centre)?;
        positive("flux", f64::from(flux))?;
        size("core_radius", core_radius)?;
        // |v| = Q r / (4π (r² + a²)^(3/2)) peaks at r = a/√2 with 0.3849 Q / (4π a²).
        let a = f64::from(core_radius);
        peak(
            "peak blast speed",
            0.3849 * f64::from(flux) / (4.0 * std::f64::consts::PI * a * a),
        )?;
        if decay_time.is_nan() || decay_time <= 0.0 {
            return Err(WindError::NotPositive {
                name: "decay_time",
                value: f64::from(decay_time),
            });
        }
        Ok(RadialBlast {
            centre: AtomicVec3::new(centre),
            start: AtomicU64::new(f64::INFINITY.to_bits()),
            flux,
            core_radius,
            decay_time,
        })
    }

    /// Moves the centre.
    ///
    /// # Errors
    /// [`WindError::InvalidParameter`] (and no move) for a centre not finite or beyond
    /// [`MAX_EXTENT`].
    pub fn set_position(&self, centre: Vec3) -> Result<(), WindError> {
        check_position("blast centre", centre)?;
        self.centre.store(centre);
        Ok(())
    }

    /// The centre, m.
    pub fn position(&self) -> Vec3 {
        self.centre.load()
    }

    /// Starts (or restarts) the blast at field time `time`, seconds; `f64::NEG_INFINITY`
    /// means "has always been blowing" (a steady outflow when τ is infinite).
    ///
    /// # Errors
    /// [`WindError::InvalidParameter`] (and no change) for a NaN time.
    pub fn trigger(&self, time: f64) -> Result<(), WindError> {
        if time.is_nan() {
            return Err(
                InvalidParameter::new("blast trigger time", time, "a time, s (not NaN)").into(),
            );
        }
        self.start.store(time.to_bits(), Ordering::Relaxed);
        Ok(())
    }

    /// The volume flux Q(t) at field time `time`, m³/s (0 before the trigger).
    pub fn flux_at(&self, time: f64) -> f32 {
        let age = time - f64::from_bits(self.start.load(Ordering::Relaxed));
        if age.is_nan() || age < 0.0 {
            return 0.0;
        }
        if self.decay_time.is_infinite() {
            self.flux
        } else {
            self.flux * (-(age / f64::from(self.decay_time))).exp() as f32
        }
    }
}

impl LocalSource for RadialBlast {
    fn velocity_at(&self, position: Vec3, time: f64) -> Vec3 {
        let q = self.flux_at(time);
        if q == 0.0 || !position.is_finite() {
            return Vec3::ZERO;
        }
        let d = position - self.centre.load();
        let s = d.length_squared() + self.core_radius * self.core_radius;
        d * (q / (4.0 * PI * s * s.sqrt()))
    }
}

/// A dust devil: a vertical Lamb–Oseen vortex with an updraft in its core.
///
/// Swirl (Lamb, *Hydrodynamics*, 6th ed. 1932, §334a; Oseen 1912): the tangential speed at
/// distance r from the axis is v(r) = Γ/(2π r)·(1 − e^(−r²/r_c²)), a solid-body rotation
/// inside the core radius r_c and a potential vortex Γ/(2π r) outside; it peaks at
/// r ≈ 1.1209 r_c with ≈ 0.6382·Γ/(2π r_c). The same swirl is the Burgers vortex's (Burgers
/// 1948), the classic dust-devil model, whose unbounded radial inflow is left out here.
/// The direction is ŷ × r̂ (vorticity along +y for Γ > 0: counter-clockwise seen from above).
///
/// Updraft: w(r, h) = W e^(−r²/r_c²)·(1 − S(h / H)) at height h above the base, with the
/// smoothstep S fading it out at the top H of the column (constant below the base) — a
/// bounded stand-in for the Burgers axial flow, so petals spiral up and fall out of the top.
#[derive(Debug)]
pub struct DustDevil {
    base: AtomicVec3,
    circulation: f32,
    core_radius: f32,
    updraft: f32,
    height: f32,
}

/// Where the Lamb–Oseen swirl peaks, in core radii: the root of 1 + 2x² = e^(x²).
pub const LAMB_OSEEN_PEAK_RADIUS: f32 = 1.120_906;
/// The Lamb–Oseen peak swirl in units of Γ/(2π r_c): (1 − e^(−x²))/x at the peak radius.
pub const LAMB_OSEEN_PEAK_SPEED: f32 = 0.638_173;

impl DustDevil {
    /// A dust devil standing at `base` (m; the axis is the vertical through it) with
    /// circulation `circulation` Γ (m²/s, any sign, finite), core radius `core_radius` r_c
    /// (m, > 0), core updraft `updraft` W (m/s, finite) and column height `height` H (m, > 0).
    ///
    /// # Errors
    /// [`WindError::NonFinite`] / [`WindError::NotPositive`] for a bad parameter.
    pub fn new(
        base: Vec3,
        circulation: f32,
        core_radius: f32,
        updraft: f32,
        height: f32,
    ) -> Result<Self, WindError> {
        finite_vec("base", base)?;
        finite("circulation", f64::from(circulation))?;
        size("core_radius", core_radius)?;
        finite("updraft", f64::from(updraft))?;
        size("height", height)?;
        peak(
            "peak swirl speed",
            f64::from(LAMB_OSEEN_PEAK_SPEED) * f64::from(circulation).abs()
                / (2.0 * std::f64::consts::PI * f64::from(core_radius)),
        )?;
        peak("updraft", f64::from(updraft).abs())?;
        Ok(DustDevil {
            base: AtomicVec3::new(base),
            circulation,
            core_radius,
            updraft,
            height,
        })
    }

    /// The circulation that gives a peak swirl of `peak_speed` (m/s) for core radius
    /// `core_radius` (m): Γ = 2π r_c v_max / 0.6382.
    pub fn circulation_for_peak(peak_speed: f32, core_radius: f32) -> f32 {
        2.0 * PI * core_radius * peak_speed / LAMB_OSEEN_PEAK_SPEED
    }

    /// Moves the base.
    ///
    /// # Errors
    /// [`WindError::InvalidParameter`] (and no move) for a base not finite or beyond
    /// [`MAX_EXTENT`].
    pub fn set_position(&self, base: Vec3) -> Result<(), WindError> {
        check_position("dust devil base", base)?;
        self.base.store(base);
        Ok(())
    }

    /// The base, m.
    pub fn position(&self) -> Vec3 {
        self.base.load()
    }
}

impl LocalSource for DustDevil {
    fn velocity_at(&self, position: Vec3, time: f64) -> Vec3 {
        if !position.is_finite() || !time.is_finite() {
            return Vec3::ZERO;
        }
        let d = position - self.base.load();
        let r2 = d.x * d.x + d.z * d.z;
        let x = r2 / (self.core_radius * self.core_radius);
        // v/r = Γ/(2π r²)(1 − e^(−x)); its limit at the axis is Γ/(2π r_c²).
        let e = (-x).exp();
        let omega = if x > 1e-6 {
            // 1 − e loses digits for small x; exp_m1 does not.
            let one_minus = if x < 0.1 { -(-x).exp_m1() } else { 1.0 - e };
            self.circulation / (2.0 * PI * r2) * one_minus
        } else {
            self.circulation / (2.0 * PI * self.core_radius * self.core_radius)
        };
        let swirl = Vec3::new(d.z, 0.0, -d.x) * omega;
        let up = self.updraft * e * (1.0 - smoothstep(d.y / self.height));
        swirl + Vec3::new(0.0, up, 0.0)
    }
}

/// The wake of a body moving through the air: a character running through fallen leaves.
///
/// In the ground frame the air behind a moving body is dragged along. The far wake of an
/// axisymmetric body is self-similar: at distance x behind it the centre-line speed falls as
/// x^(−2/3) and the width grows as x^(1/3), so the momentum flux u·b² stays constant
/// (Tennekes & Lumley, *A First Course in Turbulence*, 1972, §4.2), with a Gaussian cross
/// profile. With a virtual origin one length L behind the body:
///
/// u(x, ρ) = |U| (1 + x/L)^(−2/3) e^(−ρ²/b²),  b = b₀ (1 + x/L)^(1/3),
///
/// along the body's direction of motion Û, ρ the distance from the track line, b₀ the
/// body's half width. Ahead of the body (x < 0) the air is pushed over one half width:
/// u = |U| e^(−x²/b₀²) e^(−ρ²/b₀²). The wake fades to zero over the last quarter of its
/// `reach` with a smoothstep. On top, a vertical component `lift`·u (a game parameter, not
/// physics: air thrown up off the ground) makes it pick leaves up. The wake is that of
/// steady motion at the current velocity: when the body stops, its wake stops too.
#[derive(Debug)]
pub struct MovingWake {
    position: AtomicVec3,
    velocity: AtomicVec3,
    half_width: f32,
    length: f32,
    reach: f32,
    lift: f32,
}

impl MovingWake {
    /// A wake behind a body at `position` (m) moving at `velocity` (m/s), of half width
    /// `half_width` b₀ (m, > 0), virtual-origin length `length` L (m, > 0), reach (m,
    /// > 0: no wake further behind) and `lift` (≥ 0, vertical speed per unit wake speed).
    ///
    /// # Errors
    /// [`WindError::NonFinite`] / [`WindError::NotPositive`] / [`WindError::NegativeSpeed`]
    /// for a bad parameter.
    pub fn new(
        position: Vec3,
        velocity: Vec3,
        half_width: f32,
        length: f32,
        reach: f32,
        lift: f32,
    ) -> Result<Self, WindError> {
        finite_vec("position", position)?;
        finite_vec("velocity", velocity)?;
        size("half_width", half_width)?;
        size("length", length)?;
        size("reach", reach)?;
        super::error::speed("lift", f64::from(lift))?;
        in_range("lift", lift, 0.0, MAX_LIFT)?;
        // The wake blows at most the body's speed along it and `lift` times that upwards.
        peak("peak wake speed", wake_peak(velocity, lift))?;
        Ok(MovingWake {
            position: AtomicVec3::new(position),
            velocity: AtomicVec3::new(velocity),
            half_width,
            length,
            reach,
            lift,
        })
    }

    /// Moves the body.
    ///
    /// # Errors
    /// [`WindError::InvalidParameter`] (and no move) for a position not finite or beyond
    /// [`MAX_EXTENT`].
    pub fn set_position(&self, position: Vec3) -> Result<(), WindError> {
        check_position("wake body position", position)?;
        self.position.store(position);
        Ok(())
    }

    /// Sets the body's velocity, m/s.
    ///
    /// # Errors
    /// [`WindError::InvalidParameter`] (and no change) for a velocity not finite or so fast
    /// that the wake would blow faster than [`MAX_WIND_SPEED`].
    pub fn set_velocity(&self, velocity: Vec3) -> Result<(), WindError> {
        if !(velocity.is_finite() && wake_peak(velocity, self.lift) <= MAX_WIND_SPEED) {
            return Err(InvalidParameter::new(
                "wake body velocity",
                velocity,
                "finite, with a wake peak at most MAX_WIND_SPEED",
            )
            .into());
        }
        self.velocity.store(velocity);
        Ok(())
    }

    /// The body's position, m.
    pub fn position(&self) -> Vec3 {
        self.position.load()
    }

    /// The body's velocity, m/s.
    pub fn velocity(&self) -> Vec3 {
        self.velocity.load()
    }
}

/// Refuses a source position a setter cannot hold: not finite or beyond [`MAX_EXTENT`].
fn check_position(name: &'static str, p: Vec3) -> Result<(), WindError> {
    if within_extent(p) {
        Ok(())
    } else {
        Err(InvalidParameter::new(name, p, "finite and within ±1e6 m (world::MAX_EXTENT)").into())
    }
}

impl LocalSource for MovingWake {
    fn velocity_at(&self, position: Vec3, time: f64) -> Vec3 {
        let u = self.velocity.load();
        let speed = u.length();
        if !position.is_finite() || !time.is_finite() || speed < 1e-6 {
            return Vec3::ZERO;
        }
        let dir = u / speed;
        let d = position - self.position.load();
        let ahead = d.dot(dir);
        let x = -ahead;
        if x >= self.reach {
            return Vec3::ZERO;
        }
        let rho2 = (d - dir * ahead).length_squared();
        let b0 = self.half_width;
        let (centre, b2) = if x >= 0.0 {
            // s^(1/3) once: the centre line falls as s^(−2/3), the width² grows as s^(2/3).
            let c = (1.0 + x / self.length).cbrt();
            let c2 = c * c;
            (1.0 / c2, b0 * b0 * c2)
        } else {
            ((-(x * x) / (b0 * b0)).exp(), b0 * b0)
        };
        if rho2 > 100.0 * b2 {
            // e^(−100): nothing left (and the exp below is skipped off the track).
            return Vec3::ZERO;
        }
        let fade = 1.0 - smoothstep((x - 0.75 * self.reach) / (0.25 * self.reach));
        let s = speed * centre * (-rho2 / b2).exp() * fade;
        dir * s + Vec3::new(0.0, self.lift * s, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::source::UniformWind;
    use super::*;

    fn close(a: f32, b: f32, rel: f32) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-6)
    }

    #[test]
    fn lamb_oseen_peak_constants_solve_their_equations() {
        let x = LAMB_OSEEN_PEAK_RADIUS as f64;
        assert!((1.0 + 2.0 * x * x - (x * x).exp()).abs() < 1e-5);
        let v = (1.0 - (-x * x).exp()) / x;
        assert!((v - LAMB_OSEEN_PEAK_SPEED as f64).abs() < 1e-6);
    }

    #[test]
    fn dust_devil_swirl_matches_lamb_oseen_and_peaks_at_1_121_rc() {
        let (rc, gamma) = (2.0f32, 30.0f32);
        let d = DustDevil::new(Vec3::new(5.0, 0.0, -3.0), gamma, rc, 0.0, 20.0).unwrap();
        let base = d.position();
        // In f64: in f32, 1 − e^(−x) loses its digits near the axis.
        let formula = |r: f32| {
            let (r, rc, g) = (f64::from(r), f64::from(rc), f64::from(gamma));
            (g / (std::f64::consts::TAU * r) * (1.0 - (-(r * r) / (rc * rc)).exp())) as f32
        };
        let mut best = (0.0f32, 0.0f32);
        for i in 1..4000 {
            let r = i as f32 * 0.002;
            let q = base + Vec3::new(r, 1.0, 0.0);
            let v = d.velocity_at(q, 0.0);
            // The radius the source sees (f32 rounding of base + r).
            let r = (q - base).x;
            // Along +x the direction ŷ × x̂ = −ẑ: pure swirl, no radial or vertical part.
            assert!(v.x.abs() < 1e-6 && v.y == 0.0 && v.z <= 0.0);
            assert!(
                close(-v.z, formula(r), 1e-5),
                "r {r}: {} vs {}",
                -v.z,
                formula(r)
            );
            if -v.z > best.1 {
                best = (r, -v.z);
            }
        }
        assert!(
            (best.0 / rc - 1.121).abs() < 0.003,
            "peak at {} rc",
            best.0 / rc
        );
        assert!(close(best.1, 0.6382 * gamma / (2.0 * PI * rc), 1e-4));
        let peak = DustDevil::circulation_for_peak(best.1, rc);
        assert!(close(peak, gamma, 1e-4));
        // Axisymmetric: same speed, rotated direction, at every angle.
        for k in 0..12 {
            let a = k as f32 * std::f32::consts::FRAC_PI_6;
            let p = Vec3::new(3.0 * a.cos(), 0.0, 3.0 * a.sin());
            let v = d.velocity_at(base + p, 0.0);
            assert!(close(v.length(), formula(3.0), 1e-5));
            assert!(v.dot(p).abs() < 1e-5, "tangential");
            assert!(p.cross(v).y > 0.0, "counter-clockwise about +y");
        }
        // Solid-body rotation at the axis, potential vortex far out, tiny far away.
        assert_eq!(d.velocity_at(base, 0.0), Vec3::ZERO);
        let far = d
            .velocity_at(base + Vec3::new(0.0, 0.0, 40.0 * rc), 0.0)
            .length();
        assert!(close(far, gamma / (2.0 * PI * 40.0 * rc), 1e-5));
        assert!(d.velocity_at(base + Vec3::new(1e5, 0.0, 0.0), 0.0).length() < 1e-4);
    }

    #[test]
    fn dust_devil_updraft_is_gaussian_and_fades_at_the_top() {
        let d = DustDevil::new(Vec3::ZERO, 0.0, 1.5, 4.0, 10.0).unwrap();
        assert!(close(
            d.velocity_at(Vec3::new(0.0, 0.0, 0.0), 0.0).y,
            4.0,
            1e-6
        ));
        let r = 1.5;
        assert!(close(
            d.velocity_at(Vec3::new(r, 0.0, 0.0), 0.0).y,
            4.0 / 1f32.exp(),
            1e-5
        ));
        assert!(close(
            d.velocity_at(Vec3::new(0.0, 5.0, 0.0), 0.0).y,
            2.0,
            1e-5
        ));
        assert_eq!(d.velocity_at(Vec3::new(0.0, 10.0, 0.0), 0.0), Vec3::ZERO);
        assert!(d.velocity_at(Vec3::new(0.0, 2.0, 30.0), 0.0).length() < 1e-30);
        // Moving it moves the field.
        d.set_position(Vec3::new(50.0, 0.0, 0.0)).unwrap();
        assert!(close(
            d.velocity_at(Vec3::new(50.0, 0.0, 0.0), 0.0).y,
            4.0,
            1e-6
        ));
    }

    #[test]
    fn blast_is_radial_conserves_flux_and_decays() {
        let (q, a, tau) = (40.0f32, 0.5f32, 2.0f32);
        let b = RadialBlast::new(Vec3::new(1.0, 0.3, 2.0), q, a, tau).unwrap();
        let c = b.position();
        let p = c + Vec3::new(2.0, 1.0, -2.0);
        assert_eq!(b.velocity_at(p, 10.0), Vec3::ZERO, "off until triggered");
        b.trigger(10.0).unwrap();
        assert_eq!(
            b.velocity_at(p, 9.99),
            Vec3::ZERO,
            "nothing before the trigger"
        );
        let v = b.velocity_at(p, 10.0);
        let r = 3.0f32;
        assert!(v.normalize().dot((p - c).normalize()) > 0.99999, "outward");
        let expect = q * r / (4.0 * PI * (r * r + a * a).powf(1.5));
        assert!(close(v.length(), expect, 1e-5));
        // Flux through a sphere of radius R ≫ a tends to Q: 4πR² u(R) = Q (R³/(R²+a²)^1.5).
        for big in [20.0f32, 80.0] {
            let u = b.velocity_at(c + Vec3::new(0.0, big, 0.0), 10.0).length();
            assert!(close(4.0 * PI * big * big * u, q, 2e-3), "R {big}");
        }
        // Peak at a/√2 with Q/(4πa²)·2/(3√3).
        let peak = b
            .velocity_at(c + Vec3::new(a / 2f32.sqrt(), 0.0, 0.0), 10.0)
            .length();
        assert!(close(
            peak,
            q / (4.0 * PI * a * a) * 2.0 / (3.0 * 3f32.sqrt()),
            1e-5
        ));
        for dr in [-0.01, 0.01] {
            let near = c + Vec3::new(a / 2f32.sqrt() + dr, 0.0, 0.0);
            assert!(b.velocity_at(near, 10.0).length() < peak);
        }
        // Exponential decay in time, symmetric in space.
        let later = b.velocity_at(p, 10.0 + f64::from(tau)).length();
        assert!(close(later, expect / 1f32.exp(), 1e-5));
        let mirror = c - (p - c);
        assert!((b.velocity_at(mirror, 11.0) + b.velocity_at(p, 11.0)).length() < 1e-6);
        assert!(b.velocity_at(p, 10.0 + 60.0 * f64::from(tau)).length() < 1e-12);
        assert!(b.velocity_at(c + Vec3::splat(1e4), 10.0).length() < 1e-7);
        // A steady outflow (downwash) from −∞ with τ = ∞.
        let steady = RadialBlast::new(Vec3::ZERO, q, a, f32::INFINITY).unwrap();
        steady.trigger(f64::NEG_INFINITY).unwrap();
        assert!(close(steady.flux_at(1e6), q, 0.0));
    }

    #[test]
    fn wake_follows_the_self_similar_law_and_conserves_momentum_flux() {
        let (b0, l, reach) = (0.4f32, 0.8f32, 20.0f32);
        let w = MovingWake::new(Vec3::ZERO, Vec3::new(3.0, 0.0, 4.0), b0, l, reach, 0.5).unwrap();
        let dir = Vec3::new(0.6, 0.0, 0.8);
        let side = Vec3::new(-0.8, 0.0, 0.6);
        // Centre line: speed (1 + x/L)^(−2/3), along the motion, lifted by half of it.
        for x in [0.0f32, 0.5, 2.0, 8.0, 14.0] {
            let v = w.velocity_at(-dir * x, 0.0);
            let u = 5.0 * (1.0 + x / l).powf(-2.0 / 3.0);
            assert!(close(v.dot(dir), u, 1e-5), "x {x}");
            assert!(close(v.y, 0.5 * u, 1e-5));
            // Momentum flux ∫ u dA = π b² u_c is the same at every distance: integrate
            // the Gaussian numerically over the cross-section.
            let b = b0 * (1.0 + x / l).powf(1.0 / 3.0);
            let (mut flux, dr) = (0.0f32, b / 200.0);
            for i in 0..1200 {
                let rho = (i as f32 + 0.5) * dr;
                let s = w.velocity_at(-dir * x + side * rho, 0.0).dot(dir);
                flux += 2.0 * PI * rho * s * dr;
            }
            assert!(close(flux, PI * b0 * b0 * 5.0, 2e-3), "x {x}: {flux}");
        }
        // Symmetric about the track; pushed ahead over a half width; zero beyond the reach.
        let a = w.velocity_at(-dir * 3.0 + side * 0.3, 0.0);
        let b = w.velocity_at(-dir * 3.0 - side * 0.3, 0.0);
        assert!((a - b).length() < 1e-6);
        let front = w.velocity_at(dir * b0, 0.0).dot(dir);
        assert!(close(front, 5.0 / 1f32.exp(), 1e-5));
        assert_eq!(w.velocity_at(-dir * reach, 0.0), Vec3::ZERO);
        assert!(w.velocity_at(-dir * 19.9, 0.0).length() < 0.01);
        assert!(w.velocity_at(side * 10.0, 0.0).length() < 1e-12);
        // Speed-dependent: double the speed, double the wake; stopped, no wake.
        w.set_velocity(Vec3::new(6.0, 0.0, 8.0)).unwrap();
        assert!(close(
            w.velocity_at(-dir * 2.0, 0.0).dot(dir),
            10.0 * (1.0 + 2.0 / l).powf(-2.0 / 3.0),
            1e-5
        ));
        w.set_velocity(Vec3::ZERO).unwrap();
        assert_eq!(w.velocity_at(-dir * 2.0, 0.0), Vec3::ZERO);
        // Moves with its body.
        w.set_velocity(Vec3::new(3.0, 0.0, 4.0)).unwrap();
        w.set_position(Vec3::new(10.0, 0.0, 10.0)).unwrap();
        assert!(close(
            w.velocity_at(Vec3::new(10.0, 0.0, 10.0), 0.0).dot(dir),
            5.0,
            1e-6
        ));
    }

    #[test]
    fn local_wind_adds_sources_to_the_base_in_velocity_and_gust() {
        let blast = Arc::new(RadialBlast::new(Vec3::ZERO, 10.0, 0.5, 1.0).unwrap());
        let devil = DustDevil::new(Vec3::new(4.0, 0.0, 0.0), 20.0, 1.0, 2.0, 10.0).unwrap();
        let base = UniformWind {
            velocity: Vec3::new(2.0, 0.0, 0.0),
        };
        let wind = LocalWind::new(base).with(blast.clone()).with(devil);
        assert_eq!(wind.len(), 2);
        blast.trigger(0.0).unwrap();
        let ps = [
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(4.5, 0.5, 0.5),
            Vec3::NAN,
        ];
        let mut out = [WindSample::default(); 3];
        wind.sample(&ps, 0.5, &mut out);
        for (p, o) in ps.iter().zip(&out).take(2) {
            let local = blast.velocity_at(*p, 0.5) + wind.locals[1].velocity_at(*p, 0.5);
            assert!((o.velocity - base.velocity - local).length() < 1e-6);
            assert!((o.gust - local).length() < 1e-6);
        }
        assert_eq!(out[2].velocity, base.velocity, "no NaN from a bad position");
        // Moving the blast through the game's handle changes the composed wind.
        blast.set_position(Vec3::new(100.0, 0.0, 0.0)).unwrap();
        let mut moved = [WindSample::default(); 3];
        wind.sample(&ps, 0.5, &mut moved);
        assert_ne!(moved[0], out[0]);
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(RadialBlast::new(Vec3::ZERO, 0.0, 1.0, 1.0).is_err());
        assert!(RadialBlast::new(Vec3::NAN, 1.0, 1.0, 1.0).is_err());
        assert!(RadialBlast::new(Vec3::ZERO, 1.0, 1.0, f32::NAN).is_err());
        assert!(DustDevil::new(Vec3::ZERO, f32::NAN, 1.0, 1.0, 1.0).is_err());
        assert!(DustDevil::new(Vec3::ZERO, 1.0, 0.0, 1.0, 1.0).is_err());
        assert!(MovingWake::new(Vec3::ZERO, Vec3::X, 1.0, 1.0, 1.0, -0.1).is_err());
        assert!(MovingWake::new(Vec3::ZERO, Vec3::INFINITY, 1.0, 1.0, 1.0, 0.1).is_err());
    }

    /// Moving a source off the world or to a non-number is refused and leaves it where it
    /// was (it used to be ignored without a word).
    #[test]
    fn bad_moves_are_refused_and_change_nothing() {
        let blast = RadialBlast::new(Vec3::ONE, 1.0, 1.0, 1.0).unwrap();
        let devil = DustDevil::new(Vec3::ONE, 1.0, 1.0, 1.0, 1.0).unwrap();
        let wake = MovingWake::new(Vec3::ONE, Vec3::X, 0.3, 1.0, 5.0, 0.5).unwrap();
        for bad in [
            Vec3::NAN,
            Vec3::new(0.0, f32::INFINITY, 0.0),
            Vec3::splat(2e6),
        ] {
            let refused = |r: Result<(), WindError>| matches!(r, Err(WindError::InvalidParameter(ref p)) if p.expected.contains("MAX_EXTENT"));
            assert!(refused(blast.set_position(bad)), "{bad}");
            assert!(refused(devil.set_position(bad)), "{bad}");
            assert!(refused(wake.set_position(bad)), "{bad}");
        }
        assert_eq!(
            (blast.position(), devil.position(), wake.position()),
            (Vec3::ONE, Vec3::ONE, Vec3::ONE)
        );
        assert!(blast.trigger(f64::NAN).is_err());
        assert_eq!(blast.flux_at(1e9), 0.0); // never triggered
        assert!(wake.set_velocity(Vec3::splat(f32::NAN)).is_err());
        assert!(wake.set_velocity(Vec3::X * 1e9).is_err());
        assert_eq!(wake.velocity(), Vec3::X);
        let message = blast.set_position(Vec3::NAN).unwrap_err().to_string();
        assert_eq!(message, "blast centre = Vec3(NaN, NaN, NaN) is invalid: expected finite and within ±1e6 m (world::MAX_EXTENT)");
    }

    /// Found by fuzzing (`fuzz/fuzz_targets/wind_params.rs`): a blast of 2.3·10¹¹ m³/s with
    /// a 10⁻³² m core passed validation and blew at infinite speed by its centre. Sources
    /// whose peak speed or sizes leave f32's range are refused; at the accepted extremes the
    /// wind is finite everywhere in the world.
    #[test]
    fn sources_whose_wind_would_overflow_are_refused() {
        let o = Vec3::ZERO;
        assert!(matches!(
            RadialBlast::new(o, 2.258e11, 9.84e-33, 3.6e-43),
            Err(WindError::OutOfRange {
                name: "core_radius",
                ..
            })
        ));
        assert!(matches!(
            RadialBlast::new(o, 1e9, 1.0, 1.0),
            Err(WindError::SpeedTooHigh { .. })
        ));
        assert!(DustDevil::new(o, 1e9, 1.0, 1.0, 10.0).is_err());
        assert!(DustDevil::new(o, 1.0, 1.0, 1e9, 10.0).is_err());
        assert!(DustDevil::new(Vec3::splat(3e38), 1.0, 1.0, 1.0, 10.0).is_err());
        assert!(MovingWake::new(o, Vec3::splat(1e30), 0.3, 1.0, 5.0, 0.5).is_err());
        assert!(MovingWake::new(o, Vec3::X, 1e-30, 1.0, 5.0, 0.5).is_err());
        assert!(MovingWake::new(o, Vec3::X, 0.3, 1.0, 5.0, 1e30).is_err());
        // The extremes accepted: the smallest core at the largest flux it allows, the
        // fastest swirl and updraft, the fastest wake.
        let a = MIN_SOURCE_SIZE;
        let flux = (MAX_WIND_SPEED * 4.0 * std::f64::consts::PI * f64::from(a * a) / 0.385) as f32;
        let blast = RadialBlast::new(o, flux, a, f32::INFINITY).unwrap();
        blast.trigger(0.0).unwrap();
        let gamma = DustDevil::circulation_for_peak(MAX_WIND_SPEED as f32 * 0.999, a);
        let devil = DustDevil::new(o, gamma, a, MAX_WIND_SPEED as f32, a).unwrap();
        let fastest = (MAX_WIND_SPEED as f32 * 0.999) / (1.0 + MAX_LIFT * MAX_LIFT).sqrt();
        let wake = MovingWake::new(o, Vec3::X * fastest, a, a, a, MAX_LIFT).unwrap();
        assert!(MovingWake::new(o, Vec3::X * 2.0 * fastest, a, a, a, MAX_LIFT).is_err());
        for p in [
            o,
            Vec3::splat(1e-7),
            Vec3::new(a / 2.0_f32.sqrt(), 0.0, 0.0),
            Vec3::new(-5e-4, 1e-4, 2e-4),
            Vec3::splat(MAX_EXTENT),
            Vec3::splat(-MAX_EXTENT),
        ] {
            for v in [
                blast.velocity_at(p, 1.0),
                devil.velocity_at(p, 1.0),
                wake.velocity_at(p, 1.0),
            ] {
                assert!(
                    v.is_finite() && f64::from(v.length()) <= 2.0 * MAX_WIND_SPEED,
                    "{v} at {p}"
                );
            }
        }
    }
}
