//! Round trip, determinism, corrupted files and the built-in database.

use freefall_core::segment_set::{Frame, Glide};
use freefall_core::test_support::assert_close;
use freefall_core::Regime;
use freefall_db::format::{self, Header, FRAME_SIZE, PREAMBLE_LEN};
use freefall_db::{
    build_database as build, BuildParams, ChecksumStatus, Database, DbError, OpenOptions,
};

fn small() -> BuildParams {
    BuildParams {
        segments: 240,
        ..BuildParams::default()
    }
}

fn small_bytes() -> Vec<u8> {
    build(&small()).unwrap().to_bytes().unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("freefall-db-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Recomputes the trailing CRC after a deliberate edit, so a test reaches the check behind it.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
}

fn skip() -> OpenOptions {
    OpenOptions {
        verify_checksum: false,
    }
}

/// Replaces the header with `edit(header)` and re-lays the file out.
fn with_header(bytes: &[u8], edit: impl FnOnce(&mut Header)) -> Vec<u8> {
    let db = Database::from_bytes(bytes).unwrap();
    let mut header = db.header().clone();
    edit(&mut header);
    format::encode(&header, db.frames()).unwrap()
}

#[test]
fn round_trip_through_a_file_gives_identical_segments() {
    let built = build(&small()).unwrap();
    let path = tmp("round_trip.ffdb");
    built.write(&path).unwrap();
    let opened = Database::open(&path).unwrap();
    assert!(opened.is_memory_mapped());
    assert_eq!(opened.checksum_status(), ChecksumStatus::Verified);
    assert_eq!(opened.segments(), built.segments());
    assert_eq!(opened.frames(), built.frames());
    assert_eq!(opened.centroids(), built.centroids());
    assert_eq!(opened.metadata(), built.metadata());
    assert_eq!(
        opened.byte_len() as u64,
        std::fs::metadata(&path).unwrap().len()
    );
    let fast = Database::open_with(&path, skip()).unwrap();
    assert_eq!(fast.checksum_status(), ChecksumStatus::Skipped);
    assert_eq!(fast.frames(), built.frames());
    // The frames are cast in place: their address lies inside the map, 16-aligned.
    assert_eq!(opened.frames().as_ptr() as usize % 16, 0);
}

#[test]
fn same_parameters_and_seed_give_byte_identical_files() {
    assert_eq!(small_bytes(), small_bytes());
    let other = BuildParams {
        seed: small().seed + 1,
        ..small()
    };
    assert_ne!(small_bytes(), build(&other).unwrap().to_bytes().unwrap());
}

#[test]
fn builtin_has_all_six_motions_both_glides_and_about_1200_segments() {
    let db = Database::builtin();
    let set = db.segment_set();
    assert!((1100..=1300).contains(&set.len()), "{}", set.len());
    for r in Regime::ALL {
        assert!(set.count(r) > 0, "{r}");
        if r != Regime::SteadyDescent {
            assert!(!set.group_range(r, Glide::Left).is_empty(), "{r} left");
            assert!(!set.group_range(r, Glide::Right).is_empty(), "{r} right");
        }
    }
    assert!(db.metadata().orientation_source.starts_with("APW"));
    // The built-in database equals a fresh default build, byte for byte.
    let fresh = build(&BuildParams::default()).unwrap();
    assert_eq!(db.to_bytes().unwrap(), fresh.to_bytes().unwrap());
}

/// The normalisation contract of `freefall_core::segment_set`: start at the origin, feature
/// = last position, unit quaternions, left and right mirror each other in x.
#[test]
fn segments_follow_the_normalisation_contract() {
    let db = Database::builtin();
    let set = db.segment_set();
    for (i, s) in set.segments().iter().enumerate() {
        let f = set.frames_of(i);
        assert_eq!(f[0].position, [0.0; 3]);
        assert_eq!(f[f.len() - 1].position, s.feature);
        assert!(s.feature[1] < 0.0, "every segment descends");
        for fr in f {
            let n: f32 = fr.rotation.iter().map(|c| c * c).sum();
            assert_close!(n, 1.0, abs = 1e-5);
        }
        if s.regime.is_planar() {
            let sign = if s.glide == Glide::Right { 1.0 } else { -1.0 };
            assert!(s.feature[0] * sign > 0.0, "{:?} glides its way", s.glide);
            assert!(f.iter().all(|fr| fr.position[2] == 0.0), "planar in x-y");
        }
    }
}

/// Thesis Fig 3.4 / Table 3.1: a tumbling segment turns through a full revolution and
/// drifts one way; fluttering swings back and forth by less than a half turn.
#[test]
fn tumbling_turns_a_full_revolution_and_fluttering_does_not() {
    let db = Database::builtin();
    let set = db.segment_set();
    let angle_z = |fr: &Frame| {
        let q = glam::Quat::from_array(fr.rotation);
        let x = q * glam::Vec3::X;
        x.y.atan2(x.x)
    };
    for glide in [Glide::Left, Glide::Right] {
        for i in set.group_range(Regime::Tumbling, glide) {
            let f = set.frames_of(i);
            let mut total = 0.0f32;
            for w in f.windows(2) {
                let mut d = angle_z(&w[1]) - angle_z(&w[0]);
                d = (d + std::f32::consts::PI).rem_euclid(2.0 * std::f32::consts::PI)
                    - std::f32::consts::PI;
                total += d;
            }
            assert_close!(
                total.abs(),
                2.0 * std::f32::consts::PI,
                abs = 0.05,
                "{total}"
            );
            let xs: Vec<f32> = f.iter().map(|fr| fr.position[0]).collect();
            let monotonic = xs
                .windows(2)
                .all(|w| (w[1] - w[0]) * xs[xs.len() - 1] >= -1e-6);
            assert!(monotonic, "drifts one way");
        }
        for i in set.group_range(Regime::Fluttering, glide) {
            let max = set
                .frames_of(i)
                .iter()
                .map(|fr| angle_z(fr).abs())
                .fold(0.0, f32::max);
            assert!(max < std::f32::consts::FRAC_PI_2, "{max}");
        }
    }
}

#[test]
fn queries_return_segments_of_the_asked_group() {
    let set = Database::builtin().segment_set();
    for r in Regime::ALL {
        for g in [Glide::Left, Glide::Right] {
            let range = set.group_range(r, g);
            if range.is_empty() {
                continue;
            }
            let target = set.segments()[range.start].feature;
            let i = set.nearest(r, g, target.into()).unwrap();
            assert!(range.contains(&i));
            assert_eq!(set.segments()[i].feature, target);
            let end = set.sample(i, set.segments()[i].duration).unwrap();
            assert_eq!(end.position.to_array(), target);
        }
    }
}

#[test]
fn bad_magic_is_refused() {
    let mut b = small_bytes();
    b[0] = b'X';
    assert!(matches!(
        Database::from_bytes(&b),
        Err(DbError::BadMagic { .. })
    ));
    assert!(matches!(
        Database::from_bytes(b"hello"),
        Err(DbError::Truncated { .. })
    ));
    assert!(matches!(
        Database::from_bytes(&[]),
        Err(DbError::Truncated { .. })
    ));
}

#[test]
fn unknown_version_is_refused() {
    let mut b = small_bytes();
    b[8..12].copy_from_slice(&2u32.to_le_bytes());
    reseal(&mut b);
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(
        matches!(
            e,
            DbError::UnsupportedVersion {
                found: 2,
                supported: 1
            }
        ),
        "{e}"
    );
}

#[test]
fn wrong_endianness_is_refused() {
    let mut b = small_bytes();
    b[12..16].copy_from_slice(&format::ENDIAN_MARKER.to_be_bytes());
    reseal(&mut b);
    assert!(matches!(
        Database::from_bytes(&b),
        Err(DbError::WrongEndianness { .. })
    ));
}

#[test]
fn truncated_file_is_refused() {
    let b = small_bytes();
    for cut in [1, 4, 100, b.len() / 2, b.len() - PREAMBLE_LEN] {
        let e = Database::from_bytes(&b[..b.len() - cut]).unwrap_err();
        assert!(matches!(e, DbError::Truncated { .. }), "cut {cut}: {e}");
    }
    // Through a file and the memory map too.
    let path = tmp("truncated.ffdb");
    std::fs::write(&path, &b[..b.len() - 10]).unwrap();
    assert!(matches!(
        Database::open(&path),
        Err(DbError::Truncated { .. })
    ));
    std::fs::write(&path, b"").unwrap();
    assert!(matches!(
        Database::open(&path),
        Err(DbError::Truncated { .. })
    ));
}

#[test]
fn flipped_frame_byte_fails_the_checksum() {
    let mut b = small_bytes();
    let at = b.len() - 4 - FRAME_SIZE + 3;
    b[at] ^= 0x40;
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(matches!(e, DbError::ChecksumMismatch { .. }), "{e}");
    // Skipping the checksum opens it (memory safety never depended on the checksum).
    assert!(Database::from_bytes_with(&b, skip()).is_ok());
}

#[test]
fn misaligned_frame_offset_is_refused() {
    let mut b = small_bytes();
    let off = u64::from_le_bytes(b[24..32].try_into().unwrap());
    b[24..32].copy_from_slice(&(off + 8).to_le_bytes());
    reseal(&mut b);
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(matches!(e, DbError::MisalignedFrames { .. }), "{e}");
}

#[test]
fn out_of_range_offsets_are_refused() {
    let b = small_bytes();
    // Frame offset inside the header.
    let mut x = b.clone();
    x[24..32].copy_from_slice(&16u64.to_le_bytes());
    reseal(&mut x);
    assert!(matches!(
        Database::from_bytes(&x),
        Err(DbError::OffsetOutOfRange(_))
    ));
    // Frame count so large the layout overflows.
    let mut x = b.clone();
    x[32..40].copy_from_slice(&u64::MAX.to_le_bytes());
    reseal(&mut x);
    assert!(matches!(
        Database::from_bytes(&x),
        Err(DbError::OffsetOutOfRange(_))
    ));
    // Trailing bytes after the checksum.
    let mut x = b.clone();
    x.extend_from_slice(&[0; 16]);
    assert!(matches!(
        Database::from_bytes(&x),
        Err(DbError::OffsetOutOfRange(_))
    ));
    // A segment whose frames run past the frame array.
    let x = with_header(&b, |h| h.segments[3].first_frame = u32::MAX - 1);
    let e = Database::from_bytes(&x).unwrap_err();
    assert!(matches!(e, DbError::BadSegments(_)), "{e}");
    // A cluster without a centroid.
    let x = with_header(&b, |h| h.segments[0].cluster = 10_000);
    assert!(matches!(
        Database::from_bytes(&x),
        Err(DbError::BadSegments(_))
    ));
}

#[test]
fn bad_header_is_refused() {
    let mut b = small_bytes();
    // The first header bytes are the metadata's f32 frame rate and a varint seed; make the
    // string-length varint of `orientation_source` claim more bytes than the header has.
    for byte in &mut b[PREAMBLE_LEN + 4..PREAMBLE_LEN + 16] {
        *byte = 0xff;
    }
    reseal(&mut b);
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(matches!(e, DbError::BadHeader(_)), "{e}");
}

#[test]
fn empty_motion_class_is_refused() {
    let b = small_bytes();
    let x = with_header(&b, |h| h.segments.retain(|s| s.regime != Regime::Helix));
    let e = Database::from_bytes(&x).unwrap_err();
    assert!(matches!(e, DbError::EmptyMotion(Regime::Helix)), "{e}");
}

#[test]
fn invalid_frames_are_found_when_verifying() {
    let db = Database::from_bytes(&small_bytes()).unwrap();
    let mut frames = db.frames().to_vec();
    frames[7].rotation = [0.0, 0.0, 0.0, 2.0];
    let b = format::encode(db.header(), &frames).unwrap();
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(matches!(e, DbError::BadFrame { index: 7, .. }), "{e}");
    frames[7].rotation = [f32::NAN, 0.0, 0.0, 1.0];
    let b = format::encode(db.header(), &frames).unwrap();
    assert!(matches!(
        Database::from_bytes(&b),
        Err(DbError::BadFrame { index: 7, .. })
    ));
}

#[test]
fn from_bytes_accepts_an_unaligned_slice() {
    let b = small_bytes();
    let mut shifted = vec![0u8; b.len() + 1];
    shifted[1..].copy_from_slice(&b);
    let db = Database::from_bytes(&shifted[1..]).unwrap();
    assert_eq!(
        db.segments().len(),
        Database::from_bytes(&b).unwrap().segments().len()
    );
}

#[test]
fn missing_file_is_an_io_error() {
    let e = Database::open(tmp("does-not-exist.ffdb")).unwrap_err();
    assert!(matches!(e, DbError::Io { .. }), "{e}");
}

#[test]
fn bad_build_parameters_are_errors() {
    for segments in [0, 11, 10_000_000] {
        let p = BuildParams {
            segments,
            ..BuildParams::default()
        };
        assert!(build(&p).is_err());
    }
    let p = BuildParams {
        frames_per_unit_time: f32::NAN,
        ..BuildParams::default()
    };
    assert!(build(&p).is_err());
    let p = BuildParams {
        clusters: 0,
        ..BuildParams::default()
    };
    assert!(build(&p).is_err());
    // k is bounded (re-seeding near k = n would take O(k²n)).
    let p = BuildParams {
        clusters: freefall_db::MAX_CLUSTERS + 1,
        ..BuildParams::default()
    };
    assert!(matches!(
        build(&p),
        Err(freefall_db::BuildError::TooManyClusters { .. })
    ));
}

/// Values that decode and carry a correct checksum but are not what a
/// builder writes are refused, each with its reason.
#[test]
fn resealed_nonsense_values_are_refused_with_their_reason() {
    let b = small_bytes();
    type Edit = Box<dyn Fn(&mut Header)>;
    let cases: [(&str, Edit); 6] = [
        (
            "centroid 0 is not finite",
            Box::new(|h| h.centroids[0][1] = f32::NAN),
        ),
        (
            "frames per unit time 1e30",
            Box::new(|h| h.metadata.frames_per_unit_time = 1e30),
        ),
        (
            "its duration 1e-45",
            Box::new(|h| h.segments[5].duration = 1e-45),
        ),
        (
            "segment 1 starts at frame",
            Box::new(|h| {
                let all: u32 = h.segments.iter().map(|s| s.frame_count).sum();
                // Keep the duration consistent so the tiling check is what refuses it.
                let fps = h.metadata.frames_per_unit_time;
                h.segments[0].frame_count = all;
                h.segments[0].duration = (all - 1) as f32 / fps;
            }),
        ),
        (
            "segment 1 starts at frame 0",
            Box::new(|h| h.segments.iter_mut().for_each(|s| s.first_frame = 0)),
        ),
        (
            "frame array has",
            Box::new(|h| {
                let last = h.segments.len() - 1;
                h.segments.truncate(last);
            }),
        ),
    ];
    for (reason, edit) in cases {
        let x = with_header(&b, |h| edit(h));
        let e = Database::from_bytes(&x).unwrap_err();
        assert!(e.to_string().contains(reason), "{reason}: {e}");
        // Skipping the checksum does not skip these checks.
        assert!(Database::from_bytes_with(&x, skip()).is_err(), "{reason}");
    }
}

/// A non-zero reserved field of a frame is refused when verifying.
#[test]
fn a_nonzero_reserved_field_is_refused() {
    let mut b = small_bytes();
    let offset = u64::from_le_bytes(b[24..32].try_into().unwrap()) as usize;
    let at = offset + 10 * FRAME_SIZE + 12; // frame 10's reserved f32
    b[at..at + 4].copy_from_slice(&1.0f32.to_le_bytes());
    reseal(&mut b);
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(
        matches!(e, DbError::BadFrame { index: 10, .. }) && e.to_string().contains("reserved"),
        "{e}"
    );
}

/// A segment that does not start at the origin is refused when verifying.
#[test]
fn a_segment_off_the_origin_is_refused() {
    let db = Database::from_bytes(&small_bytes()).unwrap();
    let mut frames = db.frames().to_vec();
    let first = db.segments()[3].first_frame as usize;
    frames[first].position[1] = 0.5;
    let b = format::encode(db.header(), &frames).unwrap();
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(e.to_string().contains("origin"), "{e}");
}

/// Writing replaces the file through a new inode, so a database that is
/// open (memory-mapped) keeps reading its old contents intact.
#[test]
fn a_mapped_database_survives_its_path_being_replaced() {
    let path = tmp("replaced.ffdb");
    build(&small()).unwrap().write(&path).unwrap();
    let open = Database::open(&path).unwrap();
    assert!(open.is_memory_mapped());
    let before = open.frames().to_vec();
    let other = build(&BuildParams {
        seed: 99,
        ..small()
    })
    .unwrap();
    for _ in 0..3 {
        other.write(&path).unwrap();
    }
    assert_eq!(open.frames(), &before[..]);
    assert_eq!(Database::open(&path).unwrap().metadata().seed, 99);
}

/// The streamed encoding written by `Database::write` is byte-identical to `to_bytes`.
#[test]
fn the_written_file_equals_the_encoding() {
    let db = build(&small()).unwrap();
    let path = tmp("streamed.ffdb");
    db.write(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), db.to_bytes().unwrap());
}

/// A checksum-fixed database with implausible magnitudes must not verify "ok".
#[test]
fn implausible_magnitudes_and_discontinuities_are_refused() {
    let db = Database::from_bytes(&small_bytes()).unwrap();
    let s = db.segments()[5].clone();
    let mid = s.first_frame as usize + s.frame_count as usize / 2;
    let last = (s.first_frame + s.frame_count - 1) as usize;
    // A mid-segment frame at (3e38, -3e38, 3e38); a small jump that stays within the
    // coordinate bound but is a discontinuity; a last frame moved so the feature no longer
    // matches.
    type FrameEdit<'a> = &'a dyn Fn(&mut Vec<Frame>);
    let cases: [(FrameEdit, &str); 3] = [
        (&|f| f[mid].position = [3e38, -3e38, 3e38], "beyond"),
        (&|f| f[mid].position[0] += 500.0, "jumps"),
        (&|f| f[last].position[2] += 5.0, "feature vector"),
    ];
    for (edit, reason) in cases {
        let mut frames = db.frames().to_vec();
        edit(&mut frames);
        let b = format::encode(db.header(), &frames).unwrap();
        let e = Database::from_bytes(&b).unwrap_err();
        assert!(e.to_string().contains(reason), "{reason}: {e}");
    }
    // A centroid and a feature of 3e38 (unrelated to the frames) in the header.
    for (edit, reason) in [
        (
            Box::new(|h: &mut Header| h.centroids[0] = [3e38, 0.0, 0.0])
                as Box<dyn Fn(&mut Header)>,
            "centroid 0",
        ),
        (
            Box::new(|h: &mut Header| h.segments[2].feature = [0.0, 3e38, 0.0]),
            "feature vector",
        ),
    ] {
        let mut header = db.header().clone();
        edit(&mut header);
        let b = format::encode(&header, db.frames()).unwrap();
        let e = Database::from_bytes(&b).unwrap_err();
        assert!(e.to_string().contains(reason), "{reason}: {e}");
    }
    // The builder's own output is within every bound.
    assert!(Database::from_bytes(&Database::builtin().to_bytes().unwrap()).is_ok());
}

/// Non-zero padding between the header and the frames must not verify "ok".
#[test]
fn nonzero_padding_is_refused() {
    let mut b = small_bytes();
    let header_len = u64::from_le_bytes(b[16..24].try_into().unwrap()) as usize;
    let offset = u64::from_le_bytes(b[24..32].try_into().unwrap()) as usize;
    let pad = PREAMBLE_LEN + header_len;
    assert!(offset > pad, "this build has padding");
    b[offset - 1] = 0x5a;
    reseal(&mut b);
    let e = Database::from_bytes(&b).unwrap_err();
    assert!(e.to_string().contains("padding"), "{e}");
}

/// Escape sequences in the writer or orientation string must not reach the terminal through
/// `db inspect`, and a 1 MB writer string must not verify.
#[test]
fn control_characters_and_huge_metadata_strings_are_refused() {
    let b = small_bytes();
    for (edit, reason) in [
        (
            Box::new(|h: &mut Header| h.metadata.writer = "\x1b[31mRED\x1b[0m\r\nfake: ok".into())
                as Box<dyn Fn(&mut Header)>,
            "control characters",
        ),
        (
            Box::new(|h: &mut Header| h.metadata.orientation_source = "\x1b]0;pwned\x07".into()),
            "control characters",
        ),
        (
            Box::new(|h: &mut Header| h.metadata.writer = "w".repeat(1 << 20)),
            "1048576 bytes long",
        ),
    ] {
        let x = with_header(&b, |h| edit(h));
        let e = Database::from_bytes(&x).unwrap_err();
        assert!(e.to_string().contains(reason), "{reason}: {e}");
        assert!(
            !e.to_string().contains('\x1b'),
            "the error itself is escaped: {e}"
        );
    }
}

/// `Database::read` holds the file in memory instead of mapping it.
#[test]
fn read_validates_like_open_without_a_map() {
    let path = tmp("read.ffdb");
    std::fs::write(&path, small_bytes()).unwrap();
    let db = Database::read(&path).unwrap();
    assert_eq!(db.checksum_status(), ChecksumStatus::Verified);
    assert_eq!(
        db.segments().len(),
        Database::open(&path).unwrap().segments().len()
    );
    let mut bad = small_bytes();
    let n = bad.len();
    bad[n / 2] ^= 1;
    std::fs::write(&path, &bad).unwrap();
    assert!(matches!(
        Database::read(&path),
        Err(DbError::ChecksumMismatch { .. })
    ));
    assert!(Database::read(std::env::temp_dir()).is_err(), "a directory");
}
