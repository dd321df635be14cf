//! Checks of the decoded values of a database, beyond what the bytes and the segment view
//! check: a file whose checksum was recomputed after an edit must still describe what the
//! builder writes.
//!
//! Structural checks (O(segments), no frame is read) run before the checksum, so a huge
//! file with a plausible preamble is refused without reading it; the frame checks run with
//! the checksum.

use freefall_core::segment_set::Frame;

use crate::error::DbError;
use crate::format::Header;

/// Largest nominal frame rate a database may declare (the builder's limit).
pub const MAX_FRAMES_PER_UNIT_TIME: f32 = 1000.0;

/// Largest coordinate a stored position, feature vector or centroid may have, normalised
/// units (horizontal amplitudes). The builder's largest is 200π ≈ 628 (a steady descent
/// segment); beyond 10⁴ a file describes no motion the builder makes, and synthesized falls
/// from it would leave any scene (a frame at 3·10³⁸ sends a fall 1.2·10²⁹ m away).
pub const MAX_SEGMENT_COORDINATE: f32 = 1.0e4;

/// Largest speed between consecutive frames of a segment, normalised units per normalised
/// time unit (distance over the frame interval). The builder's fastest is 200 (a steady
/// descent); a frame that jumps farther than this from its neighbour is a discontinuity no
/// model produces.
pub const MAX_SEGMENT_SPEED: f32 = 1.0e3;

/// Longest metadata string (the writer, the orientation source) a database may hold,
/// bytes. The builder writes a few dozen; a 1 MB "writer" is no database's.
pub const MAX_METADATA_STRING: usize = 1024;

/// How far a segment's feature vector may be from the position of its last frame (which it
/// is, V = P1 − P0 with P0 at the origin), relative to 1 + |P1|.
const FEATURE_SLACK: f32 = 1e-3;

/// How far (in frames) a segment's frame count may be from what its duration and the frame
/// rate imply, `⌈duration · frames_per_unit_time⌉ + 1`, to allow for f32 rounding.
const FRAME_COUNT_SLACK: f64 = 1e-3;

fn invalid(reason: String) -> DbError {
    DbError::InvalidContents(reason)
}

/// The checks of the decoded header against a frame array of `frame_count` records that
/// [`freefall_core::segment_set::SegmentSet::new`] does not make:
///
/// - the writer and orientation-source strings are at most [`MAX_METADATA_STRING`] bytes
///   and hold no control characters;
/// - the frame rate is at most [`MAX_FRAMES_PER_UNIT_TIME`];
/// - every centroid is finite and within ±[`MAX_SEGMENT_COORDINATE`], and so is every
///   segment's feature vector;
/// - every segment's frame count is the one its duration implies at that frame rate (frames
///   are evenly spaced over the duration at the nominal rate, `n = ⌈d·fps⌉ + 1`);
/// - the segments tile the frame array: segment `i + 1` starts where segment `i` ends, the
///   first starts at frame 0 and the last ends at the last frame (no frame is shared, none
///   is orphaned).
pub(crate) fn check_index(header: &Header, frame_count: usize) -> Result<(), DbError> {
    for (name, text) in [
        ("writer", &header.metadata.writer),
        ("orientation source", &header.metadata.orientation_source),
    ] {
        if text.len() > MAX_METADATA_STRING {
            return Err(invalid(format!(
                "the {name} string is {} bytes long, at most {MAX_METADATA_STRING} are allowed",
                text.len()
            )));
        }
        // Printed by `db inspect` and by programs of their own: no terminal escapes,
        // carriage returns or line breaks that could forge a line.
        if text.chars().any(char::is_control) {
            return Err(invalid(format!(
                "the {name} string holds control characters: {}",
                text.escape_debug()
            )));
        }
    }
    let fps = header.metadata.frames_per_unit_time;
    if !(fps > 0.0 && fps <= MAX_FRAMES_PER_UNIT_TIME) {
        return Err(invalid(format!(
            "frames per unit time {fps:?} is outside (0, {MAX_FRAMES_PER_UNIT_TIME}]"
        )));
    }
    if let Some(i) = header
        .centroids
        .iter()
        .position(|c| !c.iter().all(|v| v.is_finite()))
    {
        return Err(invalid(format!(
            "centroid {i} is not finite: {:?}",
            header.centroids[i]
        )));
    }
    let plausible = |v: &[f32; 3]| v.iter().all(|c| c.abs() <= MAX_SEGMENT_COORDINATE);
    if let Some(i) = header.centroids.iter().position(|c| !plausible(c)) {
        return Err(invalid(format!(
            "centroid {i} {:?} lies beyond ±{MAX_SEGMENT_COORDINATE} normalised units",
            header.centroids[i]
        )));
    }
    if let Some(i) = header.segments.iter().position(|s| !plausible(&s.feature)) {
        return Err(invalid(format!(
            "segment {i}'s feature vector {:?} lies beyond ±{MAX_SEGMENT_COORDINATE} \
             normalised units",
            header.segments[i].feature
        )));
    }
    let mut next: u64 = 0;
    for (i, s) in header.segments.iter().enumerate() {
        let implied = f64::from(s.duration) * f64::from(fps);
        let intervals = f64::from(s.frame_count) - 1.0;
        let slack = FRAME_COUNT_SLACK * (1.0 + implied);
        if !(intervals >= implied - slack && intervals <= implied + 1.0 + slack) {
            return Err(invalid(format!(
                "segment {i} has {} frames but its duration {:?} at {fps:?} frames per unit \
                 time implies {}",
                s.frame_count,
                s.duration,
                implied.ceil() + 1.0
            )));
        }
        if u64::from(s.first_frame) != next {
            return Err(invalid(format!(
                "segment {i} starts at frame {} but the previous segment ends at frame {next} \
                 (segments must tile the frame array)",
                s.first_frame
            )));
        }
        next += u64::from(s.frame_count);
    }
    if next != frame_count as u64 {
        return Err(invalid(format!(
            "the segments cover {next} frames but the frame array has {frame_count}"
        )));
    }
    Ok(())
}

/// The checks of frame values that come with the checksum: the reserved field of every
/// frame is zero (as the writer stores it), every segment starts at the origin (the
/// normalisation of `freefall_core::segment_set`), every position lies within
/// ±[`MAX_SEGMENT_COORDINATE`], consecutive frames are at most [`MAX_SEGMENT_SPEED`] times
/// the frame interval apart, and each segment's feature vector is its last frame's
/// position.
pub(crate) fn check_frame_values(header: &Header, frames: &[Frame]) -> Result<(), DbError> {
    if let Some(index) = frames.iter().position(|f| f.reserved.to_bits() != 0) {
        return Err(DbError::BadFrame {
            index,
            reason: "reserved field is not zero",
        });
    }
    for (i, s) in header.segments.iter().enumerate() {
        let index = s.first_frame as usize;
        let Some(first) = frames.get(index) else {
            return Err(invalid(format!("segment {i} starts past the frame array")));
        };
        if first.position.iter().any(|c| c.abs() > 1e-6) {
            return Err(DbError::BadFrame {
                index,
                reason: "a segment does not start at the origin",
            });
        }
        let end = index + s.frame_count as usize;
        let Some(run) = frames.get(index..end) else {
            return Err(invalid(format!("segment {i} ends past the frame array")));
        };
        // Largest step allowed between consecutive frames (evenly spaced over the duration).
        let interval = f64::from(s.duration) / f64::from(s.frame_count.max(2) - 1);
        let max_step = f64::from(MAX_SEGMENT_SPEED) * interval;
        for (k, f) in run.iter().enumerate() {
            if f.position.iter().any(|c| c.abs() > MAX_SEGMENT_COORDINATE) {
                return Err(DbError::BadFrame {
                    index: index + k,
                    reason: "a position lies beyond the format's ±1e4 normalised units \
                             (MAX_SEGMENT_COORDINATE)",
                });
            }
            if k > 0 {
                let prev = run[k - 1].position;
                let step = (0..3)
                    .map(|c| (f64::from(f.position[c]) - f64::from(prev[c])).powi(2))
                    .sum::<f64>()
                    .sqrt();
                if step > max_step {
                    return Err(DbError::BadFrame {
                        index: index + k,
                        reason: "a frame jumps from the previous one faster than the \
                                 format's 1e3 normalised units per unit time \
                                 (MAX_SEGMENT_SPEED)",
                    });
                }
            }
        }
        let last = run[run.len() - 1].position;
        let size = 1.0 + last.iter().map(|c| c * c).sum::<f32>().sqrt();
        if (0..3).any(|c| (s.feature[c] - last[c]).abs() > FEATURE_SLACK * size) {
            return Err(invalid(format!(
                "segment {i}'s feature vector {:?} is not the position of its last frame {last:?}",
                s.feature
            )));
        }
    }
    Ok(())
}
