//! The runtime's tables and per-slot configuration as plain `Pod` data, for a GPU backend
//! that advances the petals itself (the viewer's WGSL compute pass): [`PetalField::gpu_tables`]
//! (the frame-time slicing of [`PetalField::step`] is [`super::SubStepClock`]).
//!
//! Nothing here depends on a graphics API. Every record is `#[repr(C)]`, made of 4-byte
//! words, 16-byte multiples in size, so a WGSL `array<T>` of the matching struct reads it
//! as is. The pose table is a separate f32 copy built from the library (the CPU kernel's own
//! table may use another encoding).
//!
//! The GPU side starts from an empty field at time 0 (as after [`PetalField::reset`]) and
//! must reproduce, per sub-step: the spawns of every emitter (round-robin over its slots,
//! [`super::SPAWN_PROBE`] slots probed, the soft cap, the owed-spawn accumulator), each
//! spawn's draws from the counter-based SplitMix64 stream keyed by (seed, slot, spawn
//! count), and the per-petal update that `kernel/scalar.rs` specifies (wind refresh, pose
//! playback, tilt, landing, rest, fade).

use bytemuck::{Pod, Zeroable};

use super::emitter::EmitterArea;
use super::field::PetalField;
use super::motion_library::MotionLibrary;
use super::rng::seed_key;
use crate::wind::GpuWind;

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

/// Where one motion (clip) lives in [`GpuTables::poses`]; 32 bytes.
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

/// [`GpuEmitter::area_kind`] of an [`EmitterArea::Box`].
pub const GPU_AREA_BOX: u32 = 0;
/// [`GpuEmitter::area_kind`] of an [`EmitterArea::Disk`].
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
    /// First entry of its kind mix in [`GpuTables::mix`].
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
    /// The seed part of every spawn stream's key, `mix64(seed ^ 0x6A09_E667_F3BC_C909)`
    /// as `[low, high]` 32-bit words (SplitMix64's finaliser, Steele et al. 2014): a spawn's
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

/// Everything a GPU backend uploads to run a [`PetalField`]'s configuration: see the
/// module documentation. Built by [`PetalField::gpu_tables`].
#[derive(Clone, Debug, PartialEq)]
pub struct GpuTables {
    /// Field-wide constants.
    pub field: GpuFieldParams,
    /// The f32 pose table of every clip.
    pub poses: Vec<GpuPose>,
    /// The clips, indexed by motion.
    pub clips: Vec<GpuClip>,
    /// The kinds, indexed by [`super::PetalKindId`].
    pub kinds: Vec<GpuKind>,
    /// The emitters in config order (their slot ranges are contiguous, in that order).
    pub emitters: Vec<GpuEmitter>,
    /// Every emitter's kind mix, concatenated.
    pub mix: Vec<GpuMixEntry>,
    /// The wind source as plain data, or `None` when the field's source has no GPU form
    /// (a GPU update must then refuse the field).
    pub wind: Option<GpuWind>,
}

impl PetalField {
    /// The field's tables and configuration as plain data for a GPU backend (see
    /// [`GpuTables`]). Reflects the configuration as it stands (spawn rates, areas, soft caps
    /// and budgets changed since creation included); the per-petal state is not part of it.
    ///
    /// ```
    /// use freefall_core::glam::Vec3;
    /// use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
    /// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
    /// let field = PetalField::new(
    ///     FieldConfig::new(7, vec![EmitterConfig::new(area, 100.0, 500, 0)]),
    ///     MotionLibrary::demo(4, 1),
    /// )?;
    /// let tables = field.gpu_tables();
    /// assert_eq!(tables.field.capacity, 500);
    /// assert_eq!(tables.clips.len(), 8); // 4 petal motions, 4 confetti
    /// assert!(tables.wind.is_some()); // still air has a GPU form
    /// # Ok::<(), freefall_core::runtime::RuntimeError>(())
    /// ```
    pub fn gpu_tables(&self) -> GpuTables {
        let lib = self.motions();
        let poses = lib
            .clips
            .iter()
            .flat_map(|c| (0..=c.intervals).map(move |k| pose_sample(lib, c.first + k)))
            .collect::<Vec<_>>();
        let mut first = 0u32;
        let clips = lib
            .clips
            .iter()
            .map(|c| {
                let clip = GpuClip {
                    first,
                    intervals: c.intervals,
                    duration: c.duration,
                    kind: c.kind,
                    loop_offset: c.loop_offset.to_array(),
                    pad: 0.0,
                };
                first += c.intervals + 1;
                clip
            })
            .collect();
        let kinds = lib
            .kinds()
            .iter()
            .map(|k| GpuKind {
                length: k.length,
                first_clip: k.first_clip,
                clip_count: k.clip_count,
                pad: 0,
                tint: k.tint,
            })
            .collect();
        let mut mix = Vec::new();
        let emitters = self
            .emitter_states()
            .iter()
            .map(|e| {
                let mix_first = mix.len() as u32;
                mix.extend(e.mix.iter().map(|&(cumulative, kind)| GpuMixEntry {
                    cumulative,
                    kind: kind as u32,
                    pad: [0; 2],
                }));
                let (area_kind, area_a, area_b) = match e.area {
                    EmitterArea::Box { min, max } => (
                        GPU_AREA_BOX,
                        [min.x, min.y, min.z, 0.0],
                        [max.x, max.y, max.z, 0.0],
                    ),
                    EmitterArea::Disk { center, radius } => (
                        GPU_AREA_DISK,
                        [center.x, center.y, center.z, radius],
                        [0.0; 4],
                    ),
                };
                GpuEmitter {
                    area_kind,
                    start: e.start,
                    count: e.count,
                    soft_cap: e.soft_cap.unwrap_or(0),
                    mix_first,
                    mix_len: e.mix.len() as u32,
                    size_jitter: e.size_jitter,
                    spawn_rate: e.spawn_rate,
                    area_a,
                    area_b,
                }
            })
            .collect::<Vec<_>>();
        let c = self.config();
        let key = seed_key(c.seed);
        let field = GpuFieldParams {
            seed_key: [key as u32, (key >> 32) as u32],
            capacity: self.capacity() as u32,
            emitter_count: emitters.len() as u32,
            rest_duration: c.rest_duration,
            fade_duration: c.fade_duration,
            max_flight_time: c.max_flight_time,
            sample_rate: lib.sample_rate(),
            noise_max_angle: c.orientation_noise.max_angle,
            noise_reference_speed: c.orientation_noise.reference_speed,
            wind_refresh_interval: c.wind_refresh_interval,
            count_alive: emitters.iter().any(|e| e.soft_cap > 0) as u32,
        };
        GpuTables {
            field,
            poses,
            clips,
            kinds,
            emitters,
            mix,
            wind: self.wind().gpu_wind(),
        }
    }

    /// Whether the field is as [`PetalField::new`] or [`PetalField::reset`] left it: time 0,
    /// nothing pending, every slot free and never used. A GPU backend that starts from an
    /// empty field checks this instead of dropping state it cannot carry over.
    pub fn is_pristine(&self) -> bool {
        let clock = self.clock();
        clock.time() == 0.0
            && clock.pending_time() == 0.0
            && clock.substeps() == 0
            && !self.has_kicks()
            && self.spawn_counts().iter().all(|&c| c == 0)
    }
}

/// Sample `index` of the library's pose table as f32 (the one place that reads the CPU
/// table's encoding).
fn pose_sample(lib: &MotionLibrary, index: u32) -> GpuPose {
    let (offset, rotation) = lib.sample(index);
    GpuPose {
        offset,
        pad: 0.0,
        rotation,
    }
}

#[cfg(test)]
mod tests {
    use super::super::config::{FieldConfig, TimeStepping};
    use super::super::emitter::EmitterConfig;
    use super::*;
    use glam::Vec3;

    fn field(stepping: TimeStepping) -> PetalField {
        let area = EmitterArea::Box {
            min: Vec3::new(-1.0, 2.0, -1.0),
            max: Vec3::new(1.0, 3.0, 1.0),
        };
        let mut e = EmitterConfig::new(area, 50.0, 100, 0);
        e.mix = vec![(0, 1.0), (1, 3.0)];
        e.soft_cap = Some(80);
        let mut config = FieldConfig::new(3, vec![e]);
        config.stepping = stepping;
        PetalField::new(config, MotionLibrary::demo(3, 2)).unwrap()
    }

    #[test]
    fn the_tables_are_the_library_and_the_config() {
        let mut f = field(TimeStepping::Fixed);
        let t = f.gpu_tables();
        assert_eq!(t.kinds.len(), 2);
        assert_eq!(t.clips.len(), 6);
        let last = t.clips[5];
        assert_eq!(t.poses.len() as u32, last.first + last.intervals + 1);
        // The table reproduces the library's own poses at the sample points, and each
        // clip's last sample is its loop offset.
        for (c, lib) in t.clips.iter().zip(&f.motions().clips) {
            assert_eq!(c.duration, lib.duration);
            assert_eq!(
                t.poses[(c.first + c.intervals) as usize].offset,
                c.loop_offset
            );
            assert_eq!(t.poses[c.first as usize].offset, [0.0; 3]);
        }
        let e = t.emitters[0];
        assert_eq!((e.start, e.count, e.soft_cap, e.mix_len), (0, 100, 80, 2));
        assert_eq!(t.mix[0].cumulative, 0.25);
        assert_eq!(t.mix[1].cumulative, f32::INFINITY);
        assert_eq!(t.field.count_alive, 1);
        let key = super::super::rng::mix64(3 ^ 0x6A09_E667_F3BC_C909);
        assert_eq!(t.field.seed_key, [key as u32, (key >> 32) as u32]);
        assert!(f.is_pristine());
        f.step(0.1).unwrap();
        assert!(!f.is_pristine());
        f.reset();
        assert!(f.is_pristine());
        // The records are whole 16-byte rows (WGSL array strides).
        for size in [
            std::mem::size_of::<GpuPose>(),
            std::mem::size_of::<GpuClip>(),
            std::mem::size_of::<GpuKind>(),
            std::mem::size_of::<GpuEmitter>(),
            std::mem::size_of::<GpuMixEntry>(),
            std::mem::size_of::<GpuFieldParams>(),
        ] {
            assert_eq!(size % 16, 0);
        }
    }
}
