//! The freefall runtime on the GPU, without a graphics API: the records a compute shader
//! reads and writes, the tables built from a [`PetalField`](freefall_core::runtime::PetalField),
//! the wind as uniform data, and the shader itself ([`UPDATE_WGSL`]).
//!
//! A backend (the demo viewer's wgpu update; a Bevy render-graph node; your own) does four
//! things with it:
//!
//! 1. [`unsupported`]: refuse what the shader does not model (a wind without a
//!    description, uneven ground, colliders, pick-up, water, a field that has already run).
//! 2. [`GpuTables::new`]: upload the pose table, clips, kinds, emitters, kind mixes and the
//!    field constants as storage/uniform buffers (every record is `#[repr(C)]` `Pod` in
//!    whole 16-byte rows, so `bytemuck::cast_slice` gives the bytes a WGSL `array<T>` reads).
//! 3. Per frame, slice the frame time with the core's
//!    [`SubStepClock`](freefall_core::runtime::SubStepClock) (exactly as the CPU
//!    runtime does) and write one [`GpuStep`] per sub-step into its [`STEP_SLOT`]-byte slot.
//! 4. Per sub-step, dispatch `choose_spawns` (one invocation per emitter) and `advance` (one
//!    per slot, [`WORKGROUP`] to a group), then draw the instance buffer it writes: the
//!    core's [`Instance`](freefall_core::runtime::Instance) records.
//!
//! The shader follows the CPU kernel's operations in the CPU kernel's order, so the two
//! agree to f32 rounding: `sin`, `cos`, `log`, `sqrt` and division are the GPU's (a few ulps
//! apart), a compiler may fuse multiply-adds, and the f64 sums of the CPU (the owed-spawn
//! accumulator, the plane wind's Taylor shift) are carried as two f32 words.
//!
//! ```
//! use freefall_gpu::{UPDATE_WGSL, GpuPose};
//! assert!(UPDATE_WGSL.contains("fn advance"));
//! assert_eq!(std::mem::size_of::<GpuPose>() % 16, 0);
//! ```

mod records;
mod support;
mod tables;
mod wind;

pub use records::{
    GpuClip, GpuEmitter, GpuEmitterRun, GpuFieldParams, GpuKind, GpuMixEntry, GpuPose, GpuStep,
    GPU_AREA_BOX, GPU_AREA_DISK, MAX_GPU_PETALS, PETAL_STATE_BYTES, STEP_SLOT, STORAGE_BUFFERS,
    WORKGROUP,
};
pub use support::{unsupported, Unsupported};
pub use tables::GpuTables;
pub use wind::{gpu_wind_kind, GpuWind, GpuWindParams};

/// The compute shader (WGSL): entry points `choose_spawns` and `advance`, bindings as the
/// viewer's `gpu_update` module lays them out.
pub const UPDATE_WGSL: &str = include_str!("update.wgsl");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shader_validates_and_its_structs_are_the_records() {
        let module = naga::front::wgsl::parse_str(UPDATE_WGSL)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(UPDATE_WGSL)));
        let mut validator = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        );
        validator
            .validate(&module)
            .unwrap_or_else(|e| panic!("{e:?}"));
        let entries: Vec<_> = module
            .entry_points
            .iter()
            .map(|e| (e.name.as_str(), e.workgroup_size[0]))
            .collect();
        assert_eq!(entries[1], ("advance", WORKGROUP));
        assert_eq!(entries[0].0, "choose_spawns");
        let wgsl = |name: &str| {
            let (_, ty) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("struct {name}"));
            ty.inner.size(module.to_ctx()) as usize
        };
        use std::mem::size_of;
        assert_eq!(wgsl("Field"), size_of::<GpuFieldParams>());
        assert_eq!(wgsl("Wind"), size_of::<GpuWindParams>());
        assert_eq!(wgsl("Step"), size_of::<GpuStep>());
        assert!(size_of::<GpuStep>() as u64 <= STEP_SLOT);
        assert_eq!(wgsl("Pose"), size_of::<GpuPose>());
        assert_eq!(wgsl("Clip"), size_of::<GpuClip>());
        assert_eq!(wgsl("Kind"), size_of::<GpuKind>());
        assert_eq!(wgsl("Emitter"), size_of::<GpuEmitter>());
        assert_eq!(wgsl("MixEntry"), size_of::<GpuMixEntry>());
        assert_eq!(wgsl("EmitterRun"), size_of::<GpuEmitterRun>());
        assert_eq!(wgsl("Petal") as u64, PETAL_STATE_BYTES);
        assert_eq!(
            wgsl("Instance"),
            size_of::<freefall_core::runtime::Instance>()
        );
        // The shader's spawn probe is the CPU runtime's.
        let probe = format!(
            "const SPAWN_PROBE: u32 = {}u;",
            freefall_core::runtime::SPAWN_PROBE
        );
        assert!(UPDATE_WGSL.contains(&probe), "{probe}");
        // Every record is whole 16-byte rows (WGSL array strides).
        for size in [
            size_of::<GpuPose>(),
            size_of::<GpuClip>(),
            size_of::<GpuKind>(),
            size_of::<GpuEmitter>(),
            size_of::<GpuMixEntry>(),
            size_of::<GpuFieldParams>(),
            size_of::<GpuEmitterRun>(),
            size_of::<GpuWindParams>(),
        ] {
            assert_eq!(size % 16, 0);
        }
    }
}
