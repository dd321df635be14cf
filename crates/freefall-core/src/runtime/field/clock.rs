//! The frame-time slicing of [`PetalField::step`] as a value of its own: the field owns
//! one, and a GPU backend runs another on the CPU to dispatch exactly the sub-steps the CPU
//! field would run.

use crate::runtime::config::{FieldConfig, TimeStepping};
use crate::runtime::error::RuntimeError;
#[cfg(doc)]
use crate::runtime::PetalField;

/// The sub-steps one call of [`SubStepClock::advance`] asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubSteps {
    /// How many sub-steps to run (0 when the time owed is less than one sub-step).
    pub count: u32,
    /// Length of each, seconds.
    pub h: f32,
    /// Field time at the start of the first, seconds.
    pub start_time: f64,
    /// Index of the first sub-step since the start (staggers the wind refresh).
    pub start_index: u64,
}

impl SubSteps {
    /// Field time at the start of sub-step `k` (0-based) of this call, summed in f64 as
    /// [`PetalField::step`] sums it (bit-identical).
    pub fn time(&self, k: u32) -> f64 {
        let mut t = self.start_time;
        for _ in 0..k {
            t += self.h as f64;
        }
        t
    }
}

/// The frame-time slicing of [`PetalField::step`] on its own: the accumulator of
/// [`TimeStepping::Fixed`] (or the equal split of [`TimeStepping::PerFrame`]) and the
/// stall rule, with the field time and sub-step count it implies. A GPU backend runs one of
/// these on the CPU to decide how many sub-steps to dispatch per frame, so that it slices
/// time exactly as the CPU runtime does.
#[derive(Clone, Debug, PartialEq)]
pub struct SubStepClock {
    stepping: TimeStepping,
    max_substep: f32,
    max_substeps: u32,
    pending: f64,
    time: f64,
    substeps: u64,
}

impl SubStepClock {
    /// A clock at time 0 for `config`'s stepping.
    pub fn new(config: &FieldConfig) -> Self {
        SubStepClock {
            stepping: config.stepping,
            max_substep: config.max_substep,
            max_substeps: config.max_substeps,
            pending: 0.0,
            time: 0.0,
            substeps: 0,
        }
    }

    /// Takes one frame of `dt` seconds and returns the sub-steps to run, advancing the
    /// clock past them.
    ///
    /// # Errors
    /// [`RuntimeError::InvalidTimeStep`] for a negative or non-finite `dt` (the clock is
    /// unchanged).
    pub fn advance(&mut self, dt: f32) -> Result<SubSteps, RuntimeError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(RuntimeError::InvalidTimeStep(dt));
        }
        let none = SubSteps {
            count: 0,
            h: self.max_substep,
            start_time: self.time,
            start_index: self.substeps,
        };
        if dt == 0.0 {
            return Ok(none);
        }
        let (count, h) =
            self.stepping
                .slice(dt, self.max_substep, self.max_substeps, &mut self.pending);
        let steps = SubSteps {
            count,
            h,
            start_time: self.time,
            start_index: self.substeps,
        };
        for _ in 0..count {
            self.time += h as f64;
            self.substeps += 1;
        }
        Ok(steps)
    }

    /// Field time, seconds (as [`PetalField::time`]).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Frame time received but not run yet, seconds (as [`PetalField::pending_time`]).
    pub fn pending_time(&self) -> f64 {
        self.pending
    }

    /// Sub-steps run since the start.
    pub fn substeps(&self) -> u64 {
        self.substeps
    }

    /// Back to time 0 with nothing pending.
    pub fn reset(&mut self) {
        self.pending = 0.0;
        self.time = 0.0;
        self.substeps = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{EmitterArea, EmitterConfig, MotionLibrary, PetalField};
    use glam::Vec3;

    /// A small field stepped as `stepping` says.
    fn field(stepping: TimeStepping) -> PetalField {
        let disk = EmitterArea::Disk {
            center: Vec3::new(0.0, 2.0, 0.0),
            radius: 0.5,
        };
        let config = FieldConfig {
            stepping,
            ..FieldConfig::new(
                5,
                vec![EmitterConfig::new(
                    disk,
                    30.0,
                    64,
                    MotionLibrary::DEMO_CONFETTI,
                )],
            )
        };
        PetalField::new(config, MotionLibrary::demo(2, 3)).unwrap()
    }

    #[test]
    fn the_clock_slices_time_as_the_field_does() {
        for stepping in [TimeStepping::Fixed, TimeStepping::PerFrame] {
            let mut f = field(stepping);
            let mut clock = SubStepClock::new(f.config());
            // Ordinary frames, a stall (more than max_substeps owed) and a zero frame.
            for (i, dt) in [0.016, 0.017, 0.0, 0.5, 0.001, 0.033, 0.2, 0.0167]
                .into_iter()
                .cycle()
                .take(40)
                .enumerate()
            {
                let before = clock.time();
                let steps = clock.advance(dt).unwrap();
                f.step(dt).unwrap();
                assert_eq!(steps.start_time, before, "frame {i}");
                assert_eq!(steps.time(steps.count), clock.time(), "frame {i}");
                assert_eq!(clock.time(), f.time(), "frame {i}");
                assert_eq!(clock.pending_time(), f.pending_time(), "frame {i}");
            }
        }
        let mut clock = SubStepClock::new(field(TimeStepping::Fixed).config());
        assert!(clock.advance(f32::NAN).is_err());
        assert!(clock.advance(-1.0).is_err());
        assert_eq!(clock.time(), 0.0);
    }
}
