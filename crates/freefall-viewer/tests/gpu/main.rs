//! The viewer's tests on a real GPU pipeline (lavapipe in CI, `WGPU_BACKEND=vulkan`), one test
//! binary: `headless_render` renders in this process, `binary` runs the real `freefall-viewer`
//! executable in child processes, `gpu_update` holds the compute-pass update to the CPU
//! runtime slot by slot, `panel_cache` the side panel's cached image.

mod binary;
mod common;
mod gpu_update;
mod headless_render;
mod panel_cache;
mod petal_outline;
mod world;
