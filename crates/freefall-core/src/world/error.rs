//! Errors of the world geometry.

use thiserror::Error;

use crate::InvalidParameter;

/// What can be wrong with a ground or a collider. Bad input is reported, never clamped.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WorldError {
    /// A heightfield needs at least 2 × 2 samples.
    #[error("heightfield must have at least 2 x 2 samples, got {nx} x {nz}")]
    GridTooSmall {
        /// Samples along x.
        nx: usize,
        /// Samples along z.
        nz: usize,
    },
    /// The slice of heights does not hold nx · nz values.
    #[error("heightfield of {nx} x {nz} samples needs {expected} heights, got {got}")]
    HeightCount {
        /// Samples along x.
        nx: usize,
        /// Samples along z.
        nz: usize,
        /// nx · nz.
        expected: usize,
        /// Length of the slice given.
        got: usize,
    },
    /// A height is NaN or infinite.
    #[error("heightfield height {index} is not finite ({value:?})")]
    NonFiniteHeight {
        /// Index of the height in the slice (row-major, x fastest).
        index: usize,
        /// The rejected value.
        value: f32,
    },
    /// A height beyond ±[`super::MAX_EXTENT`].
    #[error("heightfield height {index} is {value:e} m, beyond the world's ±1e6 m (MAX_EXTENT)")]
    HeightOutOfRange {
        /// Index of the height in the slice (row-major, x fastest).
        index: usize,
        /// The rejected value.
        value: f32,
    },
    /// A length, position or direction parameter is not finite or out of range.
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
}
