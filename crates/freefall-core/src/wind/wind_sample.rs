//! [`WindSample`]: what every sampler writes for one point, on its own so that the samplers
//! (the trait's implementations and the field's own f64 sampler) and the trait share it
//! without importing each other.

use glam::Vec3;

/// Wind at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindSample {
    /// Total wind velocity, m/s, world frame (y up).
    pub velocity: Vec3,
    /// The fluctuating (turbulent) part of `velocity`, i.e. velocity minus the mean wind at
    /// that height, m/s. Drives the orientation noise (thesis eq 5.11).
    pub gust: Vec3,
}
