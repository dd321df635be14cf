//! The error type of the exporter.

use thiserror::Error;

/// Everything that can go wrong when recording or writing a bake. Bad input is reported,
/// never clamped.
#[derive(Debug, Error)]
pub enum BakeError {
    /// A parameter is out of its range (count, fps, duration, tolerance, spacing, …).
    #[error("{name} must be {expected}, got {}", Shortest(*value))]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The `.bin` file name of a `.gltf` is empty or contains a path separator.
    #[error("the .bin name must be a plain file name without '/' or '\\', got {0:?}")]
    InvalidBinName(String),
    /// A storm recorded no visible object: nothing to export.
    #[error("nothing to export: no object was visible during the recording")]
    Empty,
    /// The synthesizer refused the body, fluid or release.
    #[error(transparent)]
    Synthesis(#[from] freefall_core::synthesis::SynthesisError),
    /// The runtime refused the field, its motions or a step.
    #[error(transparent)]
    Runtime(#[from] freefall_core::runtime::RuntimeError),
    /// Writing to the output failed.
    #[error("write failed: {0}")]
    Io(#[from] std::io::Error),
    /// JSON serialisation failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// CSV serialisation failed.
    #[error("CSV: {0}")]
    Csv(#[from] csv::Error),
    /// The bake would hold more samples than [`crate::MAX_SAMPLES`] (refused before the
    /// recording or synthesis allocates them).
    #[error(
        "the bake would hold {objects} objects x {frames} samples = {samples} samples \
         (about {mib} MiB of records); at most {max} samples are allowed: {hint}"
    )]
    TooManySamples {
        /// Objects: falls, or storm slots.
        objects: u64,
        /// Samples per object: frames of a storm, or (estimated) samples per fall.
        frames: u64,
        /// `objects · frames`.
        samples: u64,
        /// Memory of the records alone, MiB.
        mib: u64,
        /// [`crate::MAX_SAMPLES`].
        max: u64,
        /// Which parameters to lower.
        hint: &'static str,
    },
    /// The binary buffer would exceed glTF's 4 GiB GLB limit.
    #[error("the baked data ({0} bytes) exceeds the 4 GiB limit of a GLB file")]
    TooLarge(u64),
}

/// A rejected value as short as it reads back: the parameters are f32s carried as f64, so
/// an f32 prints as the f32 it is (`1e30`, `1000.0001`), not the f64 digits of its
/// conversion (`1000000015047466200000000000000`, `1000.0001220703125`).
struct Shortest(f64);

impl std::fmt::Display for Shortest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v.fract() == 0.0 && v.abs() < 9.0e15 {
            // A count or a whole number: all its digits.
            return write!(f, "{v}");
        }
        let as_f32 = v as f32;
        if f64::from(as_f32) == v || v.is_nan() {
            write!(f, "{as_f32:?}")
        } else {
            write!(f, "{v:?}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejected_values_print_as_short_as_they_read_back() {
        // A rejected f32 prints as it was typed (`1e30`), not as its 31-digit expansion.
        let e = |value: f64| {
            BakeError::InvalidParameter {
                name: "fps",
                value,
                expected: "in (0, 1000]",
            }
            .to_string()
        };
        assert!(e(f64::from(1e30f32)).ends_with("got 1e30"), "{}", e(1e30));
        assert!(e(f64::from(1000.0001f32)).ends_with("got 1000.0001"));
        assert!(e(4294967296.0).ends_with("got 4294967296"));
        assert!(e(0.1).ends_with("got 0.1"));
        assert!(e(f64::NAN).ends_with("got NaN"));
    }
}
