//! The records the update shader (`update.wgsl`) reads and writes, as `#[repr(C)]` `Pod`
//! structs of 4-byte words whose sizes are whole 16-byte rows, so that a WGSL
//! `array<T>` (or uniform block) of the matching struct reads them as they are. The crate's
//! tests check every size against the shader's own structs with naga.

use bytemuck::{Pod, Zeroable};

/// One pose sample: offset from the motion's start (metres) and a unit quaternion
/// `[x, y, z, w]`; 32 bytes (`offset` is a WGSL `vec3<f32>` followed by one pad word).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuPose {
    /// Position relative to the motion's start, metres.
    pub offset: [f32; 3],
    /// Unused.
    pub pad: f32,
    /// Unit quaternion `[x, y, z, w]`, sign-aligned with the previous sample.
    pub rotation: [f32; 4],
}

/// Where one motion (clip) lives in [`crate::GpuTables::poses`]; 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuClip {
    /// Index of its first sample.
    pub first: u32,
    /// Number of sample intervals (samples − 1), ≥ 1.
    pub intervals: u32,
    /// Playable duration, seconds (`intervals / sample_rate`).
    pub duration: f32,
    /// Kind index of the motion.
    pub kind: u32,
    /// Offset of the last sample: how far one play moves the petal, metres.
    pub loop_offset: [f32; 3],
    /// Unused.
    pub pad: f32,
}

/// One petal kind; 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuKind {
    /// Reference length, metres (an instance's scale is `length · size factor`).
    pub length: f32,
    /// First clip of the kind's pool.
    pub first_clip: u32,
    /// Number of clips in the pool (≥ 1).
    pub clip_count: u32,
    /// Unused.
    pub pad: u32,
    /// Linear RGBA tint of its instances.
    pub tint: [f32; 4],
}

/// [`GpuEmitter::area_kind`] of an [`EmitterArea::Box`](freefall_core::runtime::EmitterArea::Box).
pub const GPU_AREA_BOX: u32 = 0;
/// [`GpuEmitter::area_kind`] of an [`EmitterArea::Disk`](freefall_core::runtime::EmitterArea::Disk).
pub const GPU_AREA_DISK: u32 = 1;

/// One emitter's configuration; 64 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuEmitter {
    /// [`GPU_AREA_BOX`] or [`GPU_AREA_DISK`].
    pub area_kind: u32,
    /// First slot of the emitter's range.
    pub start: u32,
    /// Number of slots (its budget, ≥ 1).
    pub count: u32,
    /// Soft cap on live petals, or 0 for none.
    pub soft_cap: u32,
    /// First entry of its kind mix in [`crate::GpuTables::mix`].
    pub mix_first: u32,
    /// Number of mix entries (≥ 1).
    pub mix_len: u32,
    /// Size spread j: size factors are uniform in [1 − j, 1 + j].
    pub size_jitter: f32,
    /// Petals per second.
    pub spawn_rate: f32,
    /// Box: `[min.x, min.y, min.z, 0]`; disk: `[center.x, center.y, center.z, radius]`.
    pub area_a: [f32; 4],
    /// Box: `[max.x, max.y, max.z, 0]`; disk: zeros.
    pub area_b: [f32; 4],
}

/// One entry of an emitter's kind mix: a draw u in [0, 1) picks the first entry with
/// u < `cumulative` (the last entry takes whatever is left); 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuMixEntry {
    /// Cumulative normalised weight up to and including this entry.
    pub cumulative: f32,
    /// Kind index.
    pub kind: u32,
    /// Unused.
    pub pad: [u32; 2],
}

/// The field-wide constants; 48 bytes, a WGSL uniform block of three `vec4`s.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuFieldParams {
    /// The seed part of every spawn stream's key
    /// ([`PetalField::spawn_seed_key`](freefall_core::runtime::PetalField::spawn_seed_key),
    /// `mix64(seed ^ 0x6A09_E667_F3BC_C909)`) as `[low, high]` 32-bit words (SplitMix64's finaliser, Steele et al. 2014): a spawn's
    /// stream starts at `mix64(seed_key ^ mix64((slot << 32 | count) ^ 0xBB67_AE85_84CA_A73B))`
    /// and steps by `0x9E37_79B9_7F4A_7C15`, each draw being `mix64(state) >> 40` over 2²⁴.
    pub seed_key: [u32; 2],
    /// Number of slots (the sum of the budgets).
    pub capacity: u32,
    /// Number of emitters.
    pub emitter_count: u32,
    /// Seconds a landed petal rests.
    pub rest_duration: f32,
    /// Seconds a petal takes to fade.
    pub fade_duration: f32,
    /// Longest flight, seconds.
    pub max_flight_time: f32,
    /// Pose-table rate, Hz.
    pub sample_rate: f32,
    /// W of eq 5.11, radians (0: no tilt).
    pub noise_max_angle: f32,
    /// Gust speed of N = tanh(1), m/s.
    pub noise_reference_speed: f32,
    /// Wind refresh interval, sub-steps (≥ 1).
    pub wind_refresh_interval: u32,
    /// 1 when some emitter has a soft cap (live petals must be counted), else 0.
    pub count_alive: u32,
}

/// One sub-step's constants (`Step` in the shader): 32 bytes used, uploaded into one
/// [`STEP_SLOT`]-byte slot of a uniform buffer per sub-step (the dynamic-offset alignment).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuStep {
    /// Sub-step length, seconds.
    pub h: f32,
    /// The sub-step's index modulo the wind refresh interval (which petals refresh their
    /// wind this sub-step).
    pub substep_mod: u32,
    /// The plane wind's Taylor shift `U t / Δ` in cells at the sub-step's start, as the sum
    /// `shift_hi + shift_lo` of two f32 words (the CPU holds it in f64).
    pub shift_hi: f32,
    /// Low word of the shift.
    pub shift_lo: f32,
    /// The volume wind's shift in cells, already reduced modulo its downwind node count.
    pub volume_shift: f32,
    /// Unused.
    pub pad: [f32; 3],
}

/// Bytes per sub-step slot of the step uniform buffer: WebGPU's minimum uniform-buffer
/// offset alignment, so any device can bind each slot with a dynamic offset.
pub const STEP_SLOT: u64 = 256;

/// One emitter's run-time state on the GPU (`EmitterRun` in the shader); 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuEmitterRun {
    /// Its round-robin cursor (slot offset within its range).
    pub cursor: u32,
    /// Spawns owed, high word of a double-f32 (the CPU sums `rate · h` in f64).
    pub owed_hi: f32,
    /// Spawns owed, low word.
    pub owed_lo: f32,
    /// Its live petals (counted only when some emitter has a soft cap).
    pub alive: u32,
}

/// Bytes of one petal's GPU state (`Petal` in the shader: placement, wind hold, motion
/// cursor). GPU-only: nothing on the CPU reads or writes it.
pub const PETAL_STATE_BYTES: u64 = 64;

/// Invocations per workgroup of the shader's per-slot pass (`advance`).
pub const WORKGROUP: u32 = 256;

/// Largest field the per-slot pass dispatches in one dimension: 65 535 workgroups of
/// [`WORKGROUP`].
pub const MAX_GPU_PETALS: usize = 65_535 * WORKGROUP as usize;

/// Storage buffers the shader binds (a device must allow this many per stage).
pub const STORAGE_BUFFERS: u32 = 11;
