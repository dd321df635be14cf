//! Errors of motion synthesis.

use crate::body::BodyError;
use crate::regime::Regime;
use crate::segment_set::Glide;

/// Why a user-supplied Markov chain (§4.2) is not a valid one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MarkovError {
    /// A probability is NaN, infinite or negative.
    #[error("{what} entry ({row}, {col}) is {value:?}; probabilities must be finite and >= 0")]
    BadEntry {
        /// `"transition"`, `"initial"` or `"main-motion weight"`.
        what: &'static str,
        /// Row (0-based, level − 1); 0 for the initial distribution.
        row: usize,
        /// Column (0-based, level − 1).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A row (or the initial distribution) does not sum to 1 within the tolerance.
    #[error("{what} row {row} sums to {sum:?}, not 1 (tolerance {tolerance:?})")]
    RowSum {
        /// `"transition"` or `"initial"`.
        what: &'static str,
        /// Row (0-based, level − 1).
        row: usize,
        /// Its sum.
        sum: f64,
        /// The accepted distance from 1.
        tolerance: f64,
    },
    /// A transition goes down in level, which Hypothesis 4.1 forbids.
    #[error(
        "transition {from} -> {to} has probability {value:?}; Hypothesis 4.1 needs an upper-triangular matrix (levels never decrease)"
    )]
    NotUpperTriangular {
        /// Source motion.
        from: Regime,
        /// Target motion (lower level).
        to: Regime,
        /// The non-zero probability.
        value: f64,
    },
    /// No observations were given to estimate a chain from.
    #[error("no observed sequences to count transitions from")]
    NoObservations,
    /// An observed sequence is empty, has a non-positive/non-finite weight, or goes down in level.
    #[error("observation {index} is invalid: {reason}")]
    BadObservation {
        /// Index in the observation list.
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
}

/// Why a trajectory could not be synthesized.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SynthesisError {
    /// The body or fluid is invalid (from [`crate::body::Body::dimensionless`]).
    #[error(transparent)]
    Body(#[from] BodyError),
    /// The release height is not a positive finite number of metres.
    #[error("release height must be positive and finite (metres), got {0:?}")]
    BadHeight(f64),
    /// The release position has a NaN or infinite component (in f64, or once rounded to the
    /// f32 of the poses).
    #[error("release position must be finite, got {0:?}")]
    BadPosition([f64; 3]),
    /// The release angle is NaN or infinite (in f64, or once rounded to f32).
    #[error("release angle must be finite (radians), got {0:?}")]
    BadAngle(f64),
    /// The trajectory sample rate is not a positive finite number or exceeds
    /// `MAX_SAMPLE_RATE` of the trajectory module.
    #[error(
        "sample rate must be positive, finite and at most 10000 samples per second, got {0:?}"
    )]
    BadSampleRate(f32),
    /// The sample rate is too fine for this fall: f32 times near its end are spaced too
    /// closely to tell samples `1 / rate` apart.
    #[error(
        "{rate} samples per second is too fine for a {duration} s fall (f32 times late in it \
         are {ulp:e} s apart); at most {max} samples per second for this fall"
    )]
    SampleRateTooFine {
        /// The rate asked for, samples per second.
        rate: f32,
        /// The fall's duration, seconds.
        duration: f32,
        /// The spacing of f32 times at the end of the fall, seconds.
        ulp: f32,
        /// The finest rate this fall allows, samples per second (rounded down).
        max: f32,
    },
    /// The fall would have more samples than `MAX_SAMPLES` of the trajectory module.
    #[error("the fall would have {samples:e} samples; at most {max} are returned")]
    TooManySamples {
        /// Samples the duration and rate imply.
        samples: f64,
        /// The limit.
        max: usize,
    },
    /// A value a parameter does not accept (e.g. a motion level outside 1..=6).
    #[error(transparent)]
    InvalidParameter(#[from] crate::InvalidParameter),
    /// A physical parameter handed to the synthesizer is not positive and finite.
    #[error("{name} must be positive and finite, got {value:?}")]
    BadParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The segment set has no segment for a motion and glide the synthesis needs.
    #[error("the segment set has no {regime} segments gliding {glide:?}")]
    MissingSegments {
        /// The motion.
        regime: Regime,
        /// The glide direction.
        glide: Glide,
    },
    /// A stored segment does not descend, so it cannot be scaled to the body's descent speed.
    #[error("segment {index} ({regime}) does not descend (feature y = {drop:?}); cannot scale it")]
    DegenerateSegment {
        /// Segment index.
        index: usize,
        /// Its motion.
        regime: Regime,
        /// Its vertical displacement in normalised units.
        drop: f32,
    },
    /// The Markov chain, restricted to the allowed levels, has no state to start in.
    #[error("the Markov chain gives no initial probability to any level <= {max_level}")]
    NoInitialState {
        /// Highest allowed level.
        max_level: u8,
    },
    /// No preset has this name.
    #[error("unknown preset {0:?}; expected one of coin, leaf, petal, paper, confetti")]
    UnknownPreset(String),
    /// The fall would need more segments than the synthesizer allows (a very high release).
    #[error("the fall needs more than {limit} segments; lower the release height")]
    TooManySegments {
        /// The limit.
        limit: usize,
    },
}
