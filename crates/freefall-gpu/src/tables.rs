//! [`GpuTables`]: a [`PetalField`]'s configuration as the records the shader reads, built
//! from the field's public read-only views (its motion library's pose samples, its emitters'
//! settings, its seed key and timings). The per-petal state is not part of it: the shader
//! starts from an empty field at time 0 (see [`crate::unsupported`]).

use freefall_core::runtime::{EmitterArea, PetalField};

use crate::records::{
    GpuClip, GpuEmitter, GpuFieldParams, GpuKind, GpuMixEntry, GpuPose, GPU_AREA_BOX, GPU_AREA_DISK,
};
use crate::wind::GpuWind;

/// Everything a GPU backend uploads to run a [`PetalField`]'s configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuTables {
    /// Field-wide constants.
    pub field: GpuFieldParams,
    /// The f32 pose table of every clip, clip after clip.
    pub poses: Vec<GpuPose>,
    /// The clips, indexed by motion.
    pub clips: Vec<GpuClip>,
    /// The kinds, indexed by kind id.
    pub kinds: Vec<GpuKind>,
    /// The emitters in config order (their slot ranges are contiguous, in that order).
    pub emitters: Vec<GpuEmitter>,
    /// Every emitter's kind mix, concatenated.
    pub mix: Vec<GpuMixEntry>,
    /// The air's wind as the shader's records, or `None` when the field's wind source has
    /// no description the shader samples (a GPU update must then refuse the field).
    pub wind: Option<GpuWind>,
}

impl GpuTables {
    /// The field's tables and configuration as they stand (spawn rates, areas, soft caps
    /// and budgets changed since creation included).
    ///
    /// ```
    /// use freefall_core::glam::Vec3;
    /// use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalField};
    /// use freefall_gpu::GpuTables;
    /// let area = EmitterArea::Disk { center: Vec3::new(0.0, 3.0, 0.0), radius: 1.0 };
    /// let emitter = EmitterConfig::new(area, 100.0, 500, MotionLibrary::DEMO_PETAL);
    /// let field = PetalField::new(FieldConfig::new(7, vec![emitter]), MotionLibrary::demo(4, 1))?;
    /// let tables = GpuTables::new(&field);
    /// assert_eq!(tables.field.capacity, 500);
    /// assert_eq!(tables.clips.len(), 8); // 4 petal motions, 4 confetti
    /// assert!(tables.wind.is_some()); // still air: the shader samples it
    /// # Ok::<(), freefall_core::runtime::RuntimeError>(())
    /// ```
    pub fn new(field: &PetalField) -> GpuTables {
        let lib = field.motions();
        let mut poses = Vec::new();
        let mut clips = Vec::with_capacity(lib.motion_count());
        for index in 0..lib.motion_count() {
            let Some(clip) = lib.clip(index) else { break };
            clips.push(GpuClip {
                first: poses.len() as u32,
                intervals: clip.intervals,
                duration: clip.duration,
                kind: clip.kind.index() as u32,
                loop_offset: clip.loop_offset.to_array(),
                pad: 0.0,
            });
            poses.extend(lib.clip_poses(index).map(|(offset, rotation)| GpuPose {
                offset: offset.to_array(),
                pad: 0.0,
                rotation: rotation.to_array(),
            }));
        }
        let kinds = lib
            .kinds()
            .iter()
            .map(|k| GpuKind {
                length: k.length,
                first_clip: k.motions().start as u32,
                clip_count: k.motions().len() as u32,
                pad: 0,
                tint: k.tint,
            })
            .collect();
        let (emitters, mix) = GpuTables::emitter_records(field);
        let c = field.config();
        let key = field.spawn_seed_key();
        let params = GpuFieldParams {
            seed_key: [key as u32, (key >> 32) as u32],
            capacity: field.capacity() as u32,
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
            field: params,
            poses,
            clips,
            kinds,
            emitters,
            mix,
            wind: GpuWind::of(field.wind().as_ref()),
        }
    }
    /// The emitters' records and their concatenated kind mixes as they stand: what a backend
    /// uploads again after changing a spawn rate, an area or a soft cap, without rebuilding
    /// the pose table.
    pub fn emitter_records(field: &PetalField) -> (Vec<GpuEmitter>, Vec<GpuMixEntry>) {
        let mut mix = Vec::new();
        let emitters = field
            .emitter_ids()
            .filter_map(|id| field.emitter_settings(id).ok())
            .map(|e| {
                let mix_first = mix.len() as u32;
                mix.extend(e.kind_mix.iter().map(|&(kind, cumulative)| GpuMixEntry {
                    cumulative,
                    kind: kind.index() as u32,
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
                    start: e.slots.start as u32,
                    count: e.slots.len() as u32,
                    soft_cap: e.soft_cap.map_or(0, |c| c as u32),
                    mix_first,
                    mix_len: e.kind_mix.len() as u32,
                    size_jitter: e.size_jitter,
                    spawn_rate: e.spawn_rate,
                    area_a,
                    area_b,
                }
            })
            .collect::<Vec<_>>();
        (emitters, mix)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::glam::Vec3;
    use freefall_core::runtime::{
        EmitterConfig, EmitterId, FieldConfig, MotionLibrary, TimeStepping,
    };

    fn field(stepping: TimeStepping) -> PetalField {
        let area = EmitterArea::Box {
            min: Vec3::new(-1.0, 2.0, -1.0),
            max: Vec3::new(1.0, 3.0, 1.0),
        };
        let mut e = EmitterConfig::new(area, 50.0, 100, MotionLibrary::DEMO_PETAL);
        e.mix = vec![
            (MotionLibrary::DEMO_PETAL, 1.0),
            (MotionLibrary::DEMO_CONFETTI, 3.0),
        ];
        e.soft_cap = Some(80);
        let mut config = FieldConfig::new(3, vec![e]);
        config.stepping = stepping;
        PetalField::new(config, MotionLibrary::demo(3, 2)).unwrap()
    }

    #[test]
    fn the_tables_are_the_library_and_the_config() {
        let mut f = field(TimeStepping::Fixed);
        let t = GpuTables::new(&f);
        assert_eq!(t.kinds.len(), 2);
        assert_eq!(t.clips.len(), 6);
        let last = t.clips[5];
        assert_eq!(t.poses.len() as u32, last.first + last.intervals + 1);
        // Each clip's first sample is its start and its last is its loop offset.
        for (i, c) in t.clips.iter().enumerate() {
            let lib = f.motions().clip(i).unwrap();
            assert_eq!(c.duration, lib.duration);
            assert_eq!(
                t.poses[(c.first + c.intervals) as usize].offset,
                c.loop_offset
            );
            assert_eq!(t.poses[c.first as usize].offset, [0.0; 3]);
        }
        // Kinds own consecutive clip ranges.
        assert_eq!((t.kinds[0].first_clip, t.kinds[0].clip_count), (0, 3));
        assert_eq!((t.kinds[1].first_clip, t.kinds[1].clip_count), (3, 3));
        let e = t.emitters[0];
        assert_eq!((e.start, e.count, e.soft_cap, e.mix_len), (0, 100, 80, 2));
        assert_eq!(t.mix[0].cumulative, 0.25);
        assert_eq!(t.mix[1].cumulative, f32::INFINITY);
        assert_eq!(t.field.count_alive, 1);
        let key = f.spawn_seed_key();
        assert_eq!(t.field.seed_key, [key as u32, (key >> 32) as u32]);
        // The emitters alone, as a backend re-uploads them, are the tables' own.
        assert_eq!(
            GpuTables::emitter_records(&f),
            (t.emitters.clone(), t.mix.clone())
        );
        // Changes made after creation are what the tables show.
        f.set_spawn_rate(EmitterId::new(0), 7.5).unwrap();
        assert_eq!(GpuTables::new(&f).emitters[0].spawn_rate, 7.5);
    }

    #[test]
    fn different_seeds_give_different_keys() {
        let a = field(TimeStepping::Fixed);
        let mut config = a.config().clone();
        config.seed = 4;
        let b = PetalField::new(config, MotionLibrary::demo(3, 2)).unwrap();
        assert_ne!(
            GpuTables::new(&a).field.seed_key,
            GpuTables::new(&b).field.seed_key
        );
    }
}
