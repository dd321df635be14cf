//! The viewer's tests on a real GPU pipeline (lavapipe in CI, `WGPU_BACKEND=vulkan`), one test
//! binary: `headless_render` renders in this process, `binary` runs the real `freefall-viewer`
//! executable in child processes.

mod binary;
mod common;
mod gpu_update;
mod headless_render;
