//! CSV and JSON output of the same samples the glTF is made from.
//!
//! - CSV, falls: `object,t,x,y,z,qx,qy,qz,qw,motion`, one row per sample of each fall, the
//!   columns of `freefall synth` plus the fall's index.
//! - CSV, storm: `frame,t,object,x,y,z,qx,qy,qz,qw,scale,r,g,b,a`, one row per visible
//!   petal per frame (free slots are left out); `object` is the slot, `scale` the petal's
//!   length and `a` its fade, as in [`Instance`].
//! - JSON: a [`BakeDocument`], which reads back with serde.

use std::io::Write;

use freefall_core::runtime::Instance;
use freefall_core::synthesis::TrajectorySample;
use freefall_core::Regime;
use serde::{Deserialize, Serialize};

use crate::error::BakeError;
use crate::recording::{Bake, Content};

/// A bake as one JSON document, tagged by `"kind"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BakeDocument {
    /// N synthesized falls.
    Falls {
        /// The body's name (`"petal"`, `"custom"`, …).
        name: String,
        /// Samples per second.
        fps: f32,
        /// The body's length, metres.
        length: f32,
        /// Each fall's samples, release to touchdown.
        falls: Vec<Vec<TrajectorySample>>,
    },
    /// A recorded petal storm.
    Storm {
        /// The body's name.
        name: String,
        /// Frames per second.
        fps: f32,
        /// Every frame: its time and every slot's record (free slots have scale 0, alpha 0).
        frames: Vec<StormFrame>,
    },
}

/// One frame of a recorded storm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StormFrame {
    /// Seconds since the start of the recording.
    pub t: f32,
    /// Every slot's record, as [`freefall_core::runtime::PetalField::instances`] gave it.
    pub instances: Vec<Instance>,
}

#[derive(Serialize)]
struct FallRow {
    object: usize,
    t: f32,
    x: f32,
    y: f32,
    z: f32,
    qx: f32,
    qy: f32,
    qz: f32,
    qw: f32,
    motion: Regime,
}

/// The CSV header of falls (the fields of `FallRow`).
const FALL_COLUMNS: [&str; 10] = [
    "object", "t", "x", "y", "z", "qx", "qy", "qz", "qw", "motion",
];

/// The CSV header of a storm (the fields of `StormRow`).
const STORM_COLUMNS: [&str; 15] = [
    "frame", "t", "object", "x", "y", "z", "qx", "qy", "qz", "qw", "scale", "r", "g", "b", "a",
];

#[derive(Serialize)]
struct StormRow {
    frame: usize,
    t: f32,
    object: usize,
    x: f32,
    y: f32,
    z: f32,
    qx: f32,
    qy: f32,
    qz: f32,
    qw: f32,
    scale: f32,
    r: f32,
    g: f32,
    b: f32,
    a: f32,
}

impl Bake {
    /// Writes the samples as CSV (see the module docs for the columns).
    pub fn write_csv(&self, out: impl Write) -> Result<(), BakeError> {
        // The header is written whatever follows, so a storm in which no petal was ever
        // visible is a header line, not an empty file that a CSV reader cannot tell apart
        // from a missing one.
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(out);
        match &self.content {
            Content::Falls { .. } => w.write_record(FALL_COLUMNS)?,
            Content::Storm { .. } => w.write_record(STORM_COLUMNS)?,
        }
        match &self.content {
            Content::Falls { falls, .. } => {
                for (object, samples) in falls.iter().enumerate() {
                    for s in samples {
                        w.serialize(FallRow {
                            object,
                            t: s.t,
                            x: s.position.x,
                            y: s.position.y,
                            z: s.position.z,
                            qx: s.rotation.x,
                            qy: s.rotation.y,
                            qz: s.rotation.z,
                            qw: s.rotation.w,
                            motion: s.regime,
                        })?;
                    }
                }
            }
            Content::Storm { times, frames, .. } => {
                for (frame, (t, instances)) in times.iter().zip(frames).enumerate() {
                    for (object, i) in instances.iter().enumerate() {
                        if i.scale <= 0.0 || i.tint[3] <= 0.0 {
                            continue;
                        }
                        w.serialize(StormRow {
                            frame,
                            t: *t,
                            object,
                            x: i.position[0],
                            y: i.position[1],
                            z: i.position[2],
                            qx: i.rotation[0],
                            qy: i.rotation[1],
                            qz: i.rotation[2],
                            qw: i.rotation[3],
                            scale: i.scale,
                            r: i.tint[0],
                            g: i.tint[1],
                            b: i.tint[2],
                            a: i.tint[3],
                        })?;
                    }
                }
            }
        }
        w.flush()?;
        Ok(())
    }

    /// The bake as a [`BakeDocument`].
    pub fn document(&self) -> BakeDocument {
        let name = self.appearance.name.clone();
        match &self.content {
            Content::Falls { falls, length } => BakeDocument::Falls {
                name,
                fps: self.fps,
                length: *length,
                falls: falls.clone(),
            },
            Content::Storm { times, frames, .. } => BakeDocument::Storm {
                name,
                fps: self.fps,
                frames: times
                    .iter()
                    .zip(frames)
                    .map(|(&t, instances)| StormFrame {
                        t,
                        instances: instances.clone(),
                    })
                    .collect(),
            },
        }
    }

    /// Writes the [`BakeDocument`] as JSON.
    pub fn write_json(&self, mut out: impl Write) -> Result<(), BakeError> {
        serde_json::to_writer(&mut out, &self.document())?;
        out.write_all(b"\n")?;
        out.flush()?;
        Ok(())
    }
}
