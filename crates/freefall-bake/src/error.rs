//! The error type of the exporter.

use freefall_core::InvalidParameter;
use thiserror::Error;

/// Everything that can go wrong when recording or writing a bake. Bad input is reported,
/// never clamped.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BakeError {
    /// A parameter is out of its range (count, fps, duration, tolerance, spacing, …).
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejected_values_print_as_short_as_they_read_back() {
        // A rejected f32 prints as it was typed (`1e30`), not as its 31-digit expansion.
        let e = |value: &dyn std::fmt::Debug| {
            BakeError::from(InvalidParameter::new("fps", value, "in (0, 1000]")).to_string()
        };
        assert_eq!(e(&1e30f32), "fps = 1e30 is invalid: expected in (0, 1000]");
        assert!(e(&1000.0001f32).contains("= 1000.0001 "));
        assert!(e(&4294967296u64).contains("= 4294967296 "));
        assert!(e(&f32::NAN).contains("= NaN "));
    }
}
