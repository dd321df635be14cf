//! The viewer's error type: every failure the binary reports as one line and a non-zero exit.

use std::path::PathBuf;

/// Everything that can go wrong in the viewer, each with a message meant for the user.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewerError {
    /// A command-line value that does not parse or is out of range.
    #[error("invalid argument {flag}: {reason}")]
    InvalidArgument {
        /// The flag, e.g. `--size`.
        flag: &'static str,
        /// Why the value was rejected.
        reason: String,
    },
    /// No GPU adapter could be created on any of the backends that were tried.
    #[error(
        "no usable GPU adapter: tried backends [{backends}] ({source_of_backends}); {detail}. \
         On Linux without a GPU install Mesa's software Vulkan driver lavapipe \
         (`apt-get install mesa-vulkan-drivers libvulkan1`, or scripts/install-system-deps)"
    )]
    NoAdapter {
        /// The backends wgpu was allowed to use, e.g. `vulkan, gl`.
        backends: String,
        /// Where that set came from (`WGPU_BACKEND=...` or the platform default).
        source_of_backends: String,
        /// What wgpu answered.
        detail: String,
    },
    /// The adapter refused to create a device.
    #[error("the GPU adapter {adapter} refused to create a device: {source}")]
    RequestDevice {
        /// Adapter name.
        adapter: String,
        /// wgpu's error.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// The window surface could not be created or has no usable configuration.
    #[error("cannot present to the window: {0}")]
    Surface(String),
    /// The window system could not be opened (no display, event loop failure).
    #[error("cannot open a window: {0}")]
    Window(String),
    /// The GPU reported an out-of-memory or validation error while rendering (caught in an
    /// error scope rather than left to wgpu's panicking default handler).
    #[error("GPU error: {0}")]
    Gpu(String),
    /// Reading the rendered frame back from the GPU failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// Writing the screenshot failed.
    #[error("cannot write screenshot {path}: {source}")]
    Screenshot {
        /// The PNG path.
        path: PathBuf,
        /// The encoder's or file system's error.
        #[source]
        source: image::ImageError,
    },
    /// The object parameters do not describe a falling body.
    #[error("invalid object: {0}")]
    InvalidObject(String),
    /// The `--db` database file could not be used.
    #[error("cannot use database {path}: {reason}")]
    Database {
        /// The file given with `--db`.
        path: PathBuf,
        /// Why it was rejected.
        reason: String,
    },
    /// The runtime rejected the scene (budget, spawn rate, emitter area, noise angle…).
    #[error("petal runtime: {0}")]
    Runtime(#[from] freefall_core::runtime::RuntimeError),
    /// The wind settings do not describe a wind field (e.g. z0 above the 10 m reference).
    #[error("wind field: {0}")]
    Wind(#[from] freefall_core::wind::WindError),
    /// The GPU update cannot run this scene (or this device is too small for it).
    #[error("GPU update: {0}")]
    GpuUpdate(#[from] crate::gpu_update::GpuUpdateError),
    /// The synthesizer could not make the object's falls.
    #[error("synthesis: {0}")]
    Synthesis(freefall_core::synthesis::SynthesisError),
}

impl From<freefall_core::synthesis::SynthesisError> for ViewerError {
    /// A body that is not a valid falling object is an [`ViewerError::InvalidObject`] (the
    /// core's `BodyError` message, shown in the panel); anything else a synthesis error.
    fn from(e: freefall_core::synthesis::SynthesisError) -> Self {
        match e {
            freefall_core::synthesis::SynthesisError::Body(body) => {
                ViewerError::InvalidObject(body.to_string())
            }
            other => ViewerError::Synthesis(other),
        }
    }
}
