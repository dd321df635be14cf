//! Planar ODE models of a falling plate, integrated with RK4 (thesis §2.5, §3.2.1).
//!
//! Three models implement one trait, [`PlanarModel`]:
//! - [`TanabeKaneko`]: the phenomenological model of Tanabe & Kaneko 1994 (thesis eq 2.24 /
//!   3.1), linear drag plus a Kutta–Joukowski lift, in SI-like units with gravity g.
//! - [`Belmonte`]: the quadratic-drag extension of Belmonte, Eisenberg & Moses 1998 (thesis
//!   eq 2.27), nondimensional, controlled by the Froude number.
//! - [`Apw`]: the quasi-steady model of Andersen, Pesavento & Wang 2005 (`docs/physics.md#apw`),
//!   nondimensional, with body-frame velocities, controlled by its own I*.
//!
//! All work in the vertical x–y plane, y up, θ the angle of the plate's chord from the +x
//! axis (counter-clockwise positive), ω = dθ/dt. [`simulate`] integrates any of them with
//! the classic RK4 of [`crate::integrate`] on a fixed grid and returns one [`PlanarSample`]
//! per step with the position, angle and the **world-frame** velocities.
//!
//! ```
//! use freefall_core::ode::{simulate, Apw, PlanarState};
//!
//! // A thin plate released at rest, tilted 0.3 rad, I* = 0.3 (APW units): it flutters.
//! let model = Apw::new(0.3).unwrap();
//! let samples = simulate(&model, PlanarState::at_rest(0.3), 0.01, 40.0).unwrap();
//! assert_eq!(samples.len(), 4001);
//! assert!(samples.last().unwrap().y < -5.0); // it fell
//! ```

mod apw;
mod belmonte;
mod tanabe_kaneko;

pub use apw::{Apw, ApwCoefficients};

/// The APW model at `inertia`, released at rest 0.3 rad from horizontal and run for 400 of
/// its time units (RK4, dt = 0.005): its samples at the half-way point and at the end, the
/// settled stretch over which the synthesis's model tables (glide angles, descent speeds)
/// were measured and their tests measure again.
#[cfg(test)]
pub(crate) fn apw_settled_span(inertia: f64) -> (PlanarSample, PlanarSample) {
    let s = simulate(
        &Apw::new(inertia).unwrap(),
        PlanarState::at_rest(0.3),
        0.005,
        400.0,
    )
    .unwrap();
    (s[s.len() / 2], s[s.len() - 1])
}
pub use belmonte::Belmonte;
pub use tanabe_kaneko::TanabeKaneko;

use serde::{Deserialize, Serialize};

use crate::integrate::{rk4_step, GridError, OdeSystem, TimeGrid, VectorSpace};

/// The state of a planar model: position, angle and their rates.
///
/// `u`, `v` are the model's own velocity variables: world-frame dx/dt, dy/dt for
/// [`TanabeKaneko`] and [`Belmonte`], body-frame (along the chord, normal to it) for [`Apw`].
/// [`PlanarModel::world_velocity`] converts; [`PlanarSample`] always holds world velocities.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlanarState {
    /// Horizontal position.
    pub x: f64,
    /// Vertical position (up).
    pub y: f64,
    /// Angle of the chord from +x (rad, counter-clockwise).
    pub theta: f64,
    /// First velocity variable (see the type docs).
    pub u: f64,
    /// Second velocity variable (see the type docs).
    pub v: f64,
    /// Angular velocity dθ/dt (rad per time unit).
    pub omega: f64,
}

impl PlanarState {
    /// At the origin, at rest, tilted by `theta` (rad).
    pub fn at_rest(theta: f64) -> Self {
        PlanarState {
            theta,
            ..Default::default()
        }
    }

    fn components(&self) -> [f64; 6] {
        [self.x, self.y, self.theta, self.u, self.v, self.omega]
    }
}

impl VectorSpace for PlanarState {
    fn add(&self, o: &Self) -> Self {
        PlanarState {
            x: self.x + o.x,
            y: self.y + o.y,
            theta: self.theta + o.theta,
            u: self.u + o.u,
            v: self.v + o.v,
            omega: self.omega + o.omega,
        }
    }
    fn scale(&self, k: f64) -> Self {
        PlanarState {
            x: self.x * k,
            y: self.y * k,
            theta: self.theta * k,
            u: self.u * k,
            v: self.v * k,
            omega: self.omega * k,
        }
    }
}

/// One output row of [`simulate`]: `t, x, y, theta, u, v, omega` with world velocities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanarSample {
    /// Time.
    pub t: f64,
    /// Horizontal position.
    pub x: f64,
    /// Vertical position (up).
    pub y: f64,
    /// Angle of the chord from +x (rad), unwrapped (a tumbling plate's angle keeps growing).
    pub theta: f64,
    /// World horizontal velocity dx/dt.
    pub u: f64,
    /// World vertical velocity dy/dt.
    pub v: f64,
    /// Angular velocity dθ/dt.
    pub omega: f64,
}

/// An autonomous planar model of a falling plate: ds/dt = f(s).
pub trait PlanarModel {
    /// A short name for messages and output (`"tanabe-kaneko"`, `"belmonte"`, `"apw"`).
    fn name(&self) -> &'static str;

    /// The right-hand side ds/dt. Must return finite values for every finite state.
    fn derivative(&self, s: &PlanarState) -> PlanarState;

    /// The world-frame velocity (dx/dt, dy/dt) of a state. The default is `(s.u, s.v)`,
    /// right for models whose velocity variables are world-frame.
    fn world_velocity(&self, s: &PlanarState) -> (f64, f64) {
        (s.u, s.v)
    }

    /// The output row of state `s` at time `t`.
    fn to_sample(&self, t: f64, s: &PlanarState) -> PlanarSample {
        let (u, v) = self.world_velocity(s);
        PlanarSample {
            t,
            x: s.x,
            y: s.y,
            theta: s.theta,
            u,
            v,
            omega: s.omega,
        }
    }
}

/// Adapts a [`PlanarModel`] to the generic [`OdeSystem`] that [`rk4_step`] integrates.
#[derive(Debug, Clone, Copy)]
pub struct PlanarSystem<'a, M: ?Sized>(pub &'a M);

impl<M: PlanarModel + ?Sized> OdeSystem for PlanarSystem<'_, M> {
    type State = PlanarState;
    fn derivative(&self, _t: f64, s: &PlanarState) -> PlanarState {
        self.0.derivative(s)
    }
}

/// Any state component larger than this in magnitude is taken as a blow-up.
pub const DIVERGENCE_LIMIT: f64 = 1e9;

/// Why a model cannot be built or a simulation cannot run or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError {
    /// A model parameter is NaN or infinite.
    #[error("{model} parameter {name} must be finite, got {value:?}")]
    NotFinite {
        /// Model name.
        model: &'static str,
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A model parameter that must be positive is zero or negative.
    #[error("{model} parameter {name} must be positive, got {value:?}")]
    NotPositive {
        /// Model name.
        model: &'static str,
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A model parameter that must not be negative is negative.
    #[error("{model} parameter {name} must not be negative, got {value:?}")]
    Negative {
        /// Model name.
        model: &'static str,
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The initial state has a NaN or infinite component.
    #[error("initial state must be finite, got {0:?}")]
    InitialNotFinite(PlanarState),
    /// The time grid is invalid.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// The solution became NaN or infinite (the step is too large or the model is stiff).
    #[error("{model} solution became non-finite at t = {t:?}; try a smaller dt")]
    NonFinite {
        /// Model name.
        model: &'static str,
        /// Time of the first bad state.
        t: f64,
    },
    /// The solution grew past [`DIVERGENCE_LIMIT`].
    #[error("{model} solution diverged (|state| > {limit:e}) at t = {t:?}; try a smaller dt")]
    Diverged {
        /// Model name.
        model: &'static str,
        /// Time of the first bad state.
        t: f64,
        /// The limit, [`DIVERGENCE_LIMIT`].
        limit: f64,
    },
}

pub(crate) fn check_finite(
    model: &'static str,
    name: &'static str,
    value: f64,
) -> Result<f64, OdeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(OdeError::NotFinite { model, name, value })
    }
}

pub(crate) fn check_positive(
    model: &'static str,
    name: &'static str,
    value: f64,
) -> Result<f64, OdeError> {
    check_finite(model, name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(OdeError::NotPositive { model, name, value })
    }
}

pub(crate) fn check_non_negative(
    model: &'static str,
    name: &'static str,
    value: f64,
) -> Result<f64, OdeError> {
    check_finite(model, name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(OdeError::Negative { model, name, value })
    }
}

/// Integrates `model` from `initial` at t = 0 with fixed-step RK4 of step `dt` for
/// `duration` (see [`TimeGrid`] for how the step count is chosen) and returns one sample
/// per grid time, the initial state included.
///
/// Fails with a typed error on a bad grid or initial state, and stops with
/// [`OdeError::NonFinite`] / [`OdeError::Diverged`] rather than ever returning NaN.
pub fn simulate<M: PlanarModel + ?Sized>(
    model: &M,
    initial: PlanarState,
    dt: f64,
    duration: f64,
) -> Result<Vec<PlanarSample>, OdeError> {
    let grid = TimeGrid::new(dt, duration)?;
    if !initial.components().iter().all(|c| c.is_finite()) {
        return Err(OdeError::InitialNotFinite(initial));
    }
    let sys = PlanarSystem(model);
    let mut out = Vec::with_capacity(grid.steps() + 1);
    let mut s = initial;
    out.push(model.to_sample(0.0, &s));
    for i in 0..grid.steps() {
        s = rk4_step(&sys, grid.time(i), &s, dt);
        let t = grid.time(i + 1);
        let c = s.components();
        if !c.iter().all(|x| x.is_finite()) {
            return Err(OdeError::NonFinite {
                model: model.name(),
                t,
            });
        }
        if c.iter().any(|x| x.abs() > DIVERGENCE_LIMIT) {
            return Err(OdeError::Diverged {
                model: model.name(),
                t,
                limit: DIVERGENCE_LIMIT,
            });
        }
        let sample = model.to_sample(t, &s);
        if !(sample.u.is_finite() && sample.v.is_finite()) {
            return Err(OdeError::NonFinite {
                model: model.name(),
                t,
            });
        }
        out.push(sample);
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::PlanarSample;

    /// Span between the smallest and largest angle of `s` (rad).
    pub fn angle_range(s: &[PlanarSample]) -> f64 {
        let (lo, hi) = s.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.theta), hi.max(p.theta))
        });
        hi - lo
    }

    /// Number of sign changes of a series.
    pub fn sign_changes(x: impl Iterator<Item = f64>) -> usize {
        let mut last = 0.0f64;
        let mut n = 0;
        for v in x {
            if v != 0.0 {
                if last != 0.0 && v.signum() != last.signum() {
                    n += 1;
                }
                last = v;
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    /// A model that blows up: ds/dt = s², exact solution 1/(1 − t) from 1, singular at t = 1.
    struct Blowup;
    impl PlanarModel for Blowup {
        fn name(&self) -> &'static str {
            "blowup"
        }
        fn derivative(&self, s: &PlanarState) -> PlanarState {
            PlanarState {
                x: s.x * s.x,
                ..Default::default()
            }
        }
    }

    #[test]
    fn blow_up_is_an_error_not_nan() {
        let init = PlanarState {
            x: 1.0,
            ..Default::default()
        };
        let err = simulate(&Blowup, init, 0.01, 2.0).unwrap_err();
        assert!(
            matches!(err, OdeError::Diverged { .. } | OdeError::NonFinite { .. }),
            "{err}"
        );
        // Before the singularity it integrates fine and matches 1/(1 − t).
        let s = simulate(&Blowup, init, 1e-3, 0.5).unwrap();
        assert_close!(s.last().unwrap().x, 2.0, abs = 1e-6);
    }

    #[test]
    fn bad_grid_and_initial_state_are_errors() {
        let m = Apw::new(0.1).unwrap();
        let rest = PlanarState::at_rest(0.1);
        assert!(matches!(
            simulate(&m, rest, 0.0, 1.0),
            Err(OdeError::Grid(GridError::BadStep(_)))
        ));
        assert!(matches!(
            simulate(&m, rest, 0.1, -1.0),
            Err(OdeError::Grid(GridError::BadDuration(_)))
        ));
        assert!(matches!(
            simulate(&m, rest, 1e-9, 1e6),
            Err(OdeError::Grid(GridError::TooManySteps { .. }))
        ));
        assert!(matches!(
            simulate(&m, PlanarState::at_rest(f64::NAN), 0.1, 1.0),
            Err(OdeError::InitialNotFinite(_))
        ));
    }
}
