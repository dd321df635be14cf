//! End to end: the keys written into the `.glb` reproduce every baked sample within the
//! reduction tolerance, read back the way a viewer plays them (lerp, and slerp for
//! rotations), and reduction really shrinks the file.

mod common;

use freefall_bake::{Bake, GltfAsset, Tolerance};
use freefall_core::glam::{Quat, Vec3};
use gltf_json as json;

/// A parsed `.glb`: the JSON and the BIN chunk.
struct Glb {
    root: json::Root,
    bin: Vec<u8>,
}

fn parse_glb(bytes: &[u8]) -> Glb {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2, "version");
    assert_eq!(u32_at(8), bytes.len(), "total length");
    let json_len = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    let root = json::Root::from_slice(&bytes[20..20 + json_len]).unwrap();
    let b = 20 + json_len;
    assert_eq!(&bytes[b + 4..b + 8], b"BIN\0");
    let bin = bytes[b + 8..b + 8 + u32_at(b)].to_vec();
    Glb { root, bin }
}

impl Glb {
    fn floats(&self, accessor: json::Index<json::Accessor>) -> Vec<f32> {
        let a = &self.root.accessors[accessor.value()];
        let view = &self.root.buffer_views[a.buffer_view.unwrap().value()];
        let start = view.byte_offset.map_or(0, |o| o.0) + a.byte_offset.map_or(0, |o| o.0);
        let width = match a.type_.as_ref().unwrap() {
            json::accessor::Type::Scalar => 1,
            json::accessor::Type::Vec3 => 3,
            json::accessor::Type::Vec4 => 4,
            other => panic!("unexpected accessor type {other:?}"),
        };
        let n = a.count.0 as usize * width;
        let bytes = &self.bin[start as usize..start as usize + 4 * n];
        bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    /// The node's (translation, rotation, scale) at time `t`, as a LINEAR sampler plays it.
    fn pose(&self, node: usize, t: f32) -> (Vec3, Quat, f32) {
        let n = &self.root.nodes[node];
        let mut pose = (
            Vec3::from_array(n.translation.unwrap()),
            Quat::from_array(n.rotation.unwrap().0),
            n.scale.unwrap()[0],
        );
        let anim = &self.root.animations[0];
        for ch in anim
            .channels
            .iter()
            .filter(|c| c.target.node.value() == node)
        {
            let s = &anim.samplers[ch.sampler.value()];
            let times = self.floats(s.input);
            let out = self.floats(s.output);
            let k = times
                .partition_point(|&x| x <= t)
                .clamp(1, times.len().max(2) - 1);
            let (i, j) = if times.len() == 1 { (0, 0) } else { (k - 1, k) };
            let f = if j > i {
                ((t - times[i]) / (times[j] - times[i])).clamp(0.0, 1.0)
            } else {
                0.0
            };
            use json::animation::Property;
            match ch.target.path.as_ref().unwrap() {
                Property::Translation => {
                    let v = |m: usize| Vec3::from_slice(&out[3 * m..3 * m + 3]);
                    pose.0 = v(i).lerp(v(j), f);
                }
                Property::Rotation => {
                    let q = |m: usize| Quat::from_slice(&out[4 * m..4 * m + 4]);
                    pose.1 = q(i).slerp(q(j), f);
                }
                Property::Scale => pose.2 = out[3 * i] + (out[3 * j] - out[3 * i]) * f,
                Property::MorphTargetWeights => panic!("no morph targets are written"),
            }
        }
        pose
    }
}

/// Largest position (m), angle (degrees) and scale (m) error over every baked sample.
fn worst_errors(bake: &Bake, glb: &Glb) -> (f32, f32, f32) {
    let mut worst = (0.0f32, 0.0f32, 0.0f32);
    let mut update = |node: usize, t: f32, p: Vec3, q: Quat, s: f32| {
        let (gp, gq, gs) = glb.pose(node, t);
        worst.0 = worst.0.max(gp.distance(p));
        worst.1 = worst
            .1
            .max(freefall_bake::reduce::rotation_angle(gq, q).to_degrees());
        worst.2 = worst.2.max((gs - s).abs());
    };
    if let Some(falls) = bake.fall_samples() {
        let length = glb.root.nodes[0].scale.unwrap()[0];
        for (node, samples) in falls.iter().enumerate() {
            for s in samples {
                update(node, s.t, s.position, s.rotation, length);
            }
        }
    } else {
        let (times, frames) = bake.storm_frames().unwrap();
        // Nodes are the slots that are ever visible, in slot order.
        let slots: Vec<usize> = (0..frames[0].len())
            .filter(|&s| {
                frames
                    .iter()
                    .any(|f| f[s].scale > 0.0 && f[s].tint[3] > 0.0)
            })
            .collect();
        assert_eq!(
            slots.len() + 1,
            glb.root.nodes.len(),
            "the slots and the root"
        );
        let shown = |k: usize, slot: usize| {
            frames
                .get(k)
                .is_some_and(|f| f[slot].scale > 0.0 && f[slot].tint[3] > 0.0)
        };
        let jump = |a: usize, b: usize, slot: usize| {
            let (p, q) = (frames[a][slot].position, frames[b][slot].position);
            Vec3::from_array(p).distance(Vec3::from_array(q)) > 0.3
        };
        // Frames the exporter shows at scale 0 although the slot is visible: both sides of
        // a recycle between two visible frames, and the last frame before a single free one.
        let parked = |k: usize, slot: usize| {
            (shown(k + 1, slot) && jump(k, k + 1, slot))
                || (k > 0 && shown(k - 1, slot) && jump(k - 1, k, slot))
                || (!shown(k + 1, slot) && shown(k + 2, slot))
        };
        for (node, &slot) in slots.iter().enumerate() {
            for (k, (t, frame)) in times.iter().zip(frames).enumerate() {
                let i = frame[slot];
                if i.scale > 0.0 && i.tint[3] > 0.0 {
                    let x = i.to_transform();
                    let scale = if parked(k, slot) {
                        0.0
                    } else {
                        x.scale * x.fade
                    };
                    update(node, *t, x.translation, x.rotation, scale);
                }
            }
        }
    }
    worst
}

#[test]
fn reduced_keys_reproduce_every_sample_within_the_tolerance() {
    let falls = common::paper_falls();
    let storm = common::leaf_storm();
    let recycling = common::recycling_storm();
    for bake in [&falls, &storm, &recycling] {
        let exact = GltfAsset::new(bake, Tolerance::EXACT).unwrap();
        let exact_glb = exact.glb().unwrap();
        let (p, a, s) = worst_errors(bake, &parse_glb(&exact_glb));
        assert!(p < 1e-6 && a < 0.02 && s < 1e-6, "exact: {p} m, {a}°, {s}");
        assert_eq!(exact.stats().keys, exact.stats().samples);
        for tolerance in [
            Tolerance::new(0.0005, 0.25).unwrap(),
            Tolerance::default(),
            Tolerance::new(0.01, 3.0).unwrap(),
        ] {
            let asset = GltfAsset::new(bake, tolerance).unwrap();
            let glb = asset.glb().unwrap();
            let (p, a, s) = worst_errors(bake, &parse_glb(&glb));
            // Tiny slack for the viewer's f32 slerp against the reducer's own.
            assert!(p <= tolerance.position * 1.0001, "{p} m > {tolerance:?}");
            assert!(a <= tolerance.angle_degrees + 0.02, "{a}° > {tolerance:?}");
            assert!(
                s <= tolerance.position * 1.0001,
                "scale {s} > {tolerance:?}"
            );
            println!(
                "{tolerance:?}: {:?}, {} bytes (exact {})",
                asset.stats(),
                glb.len(),
                exact_glb.len()
            );
            // At half a millimetre and a quarter degree a fluttering fall (which climbs and
            // dives within every swing) may need every sample; from the default tolerance on
            // the reduction must drop keys.
            if tolerance.position < Tolerance::default().position {
                assert!(asset.stats().keys <= exact.stats().keys);
                continue;
            }
            assert!(
                asset.stats().keys < exact.stats().keys,
                "{:?}",
                asset.stats()
            );
            assert!(
                glb.len() < exact_glb.len(),
                "{} vs {}",
                glb.len(),
                exact_glb.len()
            );
        }
    }
}

#[test]
fn same_seed_same_bytes() {
    let a = GltfAsset::new(&common::paper_falls(), Tolerance::default()).unwrap();
    let b = GltfAsset::new(&common::paper_falls(), Tolerance::default()).unwrap();
    assert_eq!(a.glb().unwrap(), b.glb().unwrap());
}

#[test]
fn a_storm_bakes_to_the_same_bytes_on_any_thread_count() {
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let storm = common::leaf_storm();
            GltfAsset::new(&storm, Tolerance::default())
                .unwrap()
                .glb()
                .unwrap()
        })
    };
    assert_eq!(on(1), on(3));
}

#[test]
fn falls_start_at_the_release_height_and_end_on_the_ground() {
    let falls = common::paper_falls();
    let glb = parse_glb(
        &GltfAsset::new(&falls, Tolerance::default())
            .unwrap()
            .glb()
            .unwrap(),
    );
    assert_eq!(glb.root.nodes.len(), 5, "four falls and the root");
    for (node, samples) in falls.fall_samples().unwrap().iter().enumerate() {
        let (start, ..) = glb.pose(node, 0.0);
        let (end, ..) = glb.pose(node, samples.last().unwrap().t);
        assert!((start.y - 1.25).abs() < 1e-5, "{start}"); // the paper preset's 1.25 m
        assert!(end.y.abs() < 1e-5, "{end}");
        // The mesh is the body's: one node scale = the paper's 8 cm length.
        assert!((glb.root.nodes[node].scale.unwrap()[0] - 0.08).abs() < 1e-7);
    }
}

/// Per node, (time, translation, rotation, scale) of every key as written (all of a node's
/// channels share their key times; a fall has no scale channel: its node's scale).
fn keys(glb: &Glb) -> Vec<Vec<(f32, Vec3, Quat, f32)>> {
    let anim = &glb.root.animations[0];
    let mut out = Vec::new();
    for node in 0..glb.root.nodes.len() {
        let channels: Vec<_> = anim
            .channels
            .iter()
            .filter(|c| c.target.node.value() == node)
            .collect();
        if channels.is_empty() {
            continue; // the root
        }
        let times = glb.floats(anim.samplers[channels[0].sampler.value()].input);
        let mut k: Vec<(f32, Vec3, Quat, f32)> = times
            .iter()
            .map(|&t| {
                (
                    t,
                    Vec3::ZERO,
                    Quat::IDENTITY,
                    glb.root.nodes[node].scale.unwrap()[0],
                )
            })
            .collect();
        for ch in channels {
            let s = &anim.samplers[ch.sampler.value()];
            assert_eq!(glb.floats(s.input), times, "channels share their key times");
            let out = glb.floats(s.output);
            use json::animation::Property;
            for (m, key) in k.iter_mut().enumerate() {
                match ch.target.path.as_ref().unwrap() {
                    Property::Translation => key.1 = Vec3::from_slice(&out[3 * m..]),
                    Property::Rotation => key.2 = Quat::from_slice(&out[4 * m..]),
                    Property::Scale => key.3 = out[3 * m],
                    Property::MorphTargetWeights => panic!("no morph targets are written"),
                }
            }
        }
        out.push(k);
    }
    out
}

/// Streaks (consecutive keys more than `metres` apart and faster than 10 m/s, which no
/// petal in a 1.5 m/s breeze reaches, with a scale above 0 at either end) and the largest
/// rotation between consecutive keys, degrees.
fn streaks_and_widest_rotation(glb: &Glb, metres: f32) -> (usize, f32) {
    let mut streaks = 0;
    let mut widest = 0.0f32;
    for node in keys(glb) {
        for w in node.windows(2) {
            let (a, b) = (w[0], w[1]);
            let d = a.1.distance(b.1);
            if d > metres && d > 10.0 * (b.0 - a.0) && (a.3 > 0.0 || b.3 > 0.0) {
                streaks += 1;
            }
            widest = widest.max(freefall_bake::reduce::rotation_angle(a.2, b.2).to_degrees());
        }
    }
    (streaks, widest)
}

#[test]
fn recycled_slots_never_streak_and_rotation_keys_stay_within_120_degrees() {
    let storm = common::recycling_storm();
    // The storm really recycles slots between two visible frames (what streaked before).
    let recycles = common::visible_recycles(&storm, 0.3);
    let raw = common::widest_raw_rotation(&storm);
    println!("{recycles} recycles, samples up to {raw:.1}° apart");
    assert!(recycles >= 3, "{recycles} recycles between visible frames");
    // ... and turns faster than 120° a frame (what the inserted keys are for).
    assert!(raw > 150.0, "{raw}°");
    let falls = common::paper_falls();
    for (bake, what) in [(&storm, "storm"), (&falls, "falls")] {
        for tolerance in [
            Tolerance::EXACT,
            Tolerance::default(),
            Tolerance::new(0.05, 20.0).unwrap(),
            Tolerance::new(1.0, 180.0).unwrap(),
        ] {
            let asset = GltfAsset::new(bake, tolerance).unwrap();
            let glb = parse_glb(&asset.glb().unwrap());
            let (streaks, widest) = streaks_and_widest_rotation(&glb, 0.3);
            println!(
                "{what} {tolerance:?}: {streaks} streaks, widest {widest:.1}°, {:?}",
                asset.stats()
            );
            assert_eq!(streaks, 0, "{what} {tolerance:?}");
            assert!(
                widest <= freefall_bake::reduce::MAX_KEY_ROTATION_DEGREES + 0.01,
                "{what} {tolerance:?}: {widest}°"
            );
        }
    }
}

#[test]
fn the_asset_has_texture_coordinates_timing_extras_and_one_root() {
    let storm = common::recycling_storm();
    let asset = GltfAsset::new(&storm, Tolerance::default()).unwrap();
    let bytes = asset.glb().unwrap();
    let glb = parse_glb(&bytes);
    let prim = &glb.root.meshes[0].primitives[0];
    let uv = prim
        .attributes
        .get(&json::validation::Checked::Valid(
            json::mesh::Semantic::TexCoords(0),
        ))
        .expect("TEXCOORD_0");
    let pos = prim
        .attributes
        .get(&json::validation::Checked::Valid(
            json::mesh::Semantic::Positions,
        ))
        .unwrap();
    assert_eq!(
        glb.root.accessors[uv.value()].count,
        glb.root.accessors[pos.value()].count
    );
    // The glTF JSON (parsed again without gltf-json) has the timing on the scene, the root
    // node and the animation.
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let doc: serde_json::Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let scene_nodes = doc["scenes"][0]["nodes"].as_array().unwrap();
    assert_eq!(scene_nodes.len(), 1, "one root node");
    let root = &doc["nodes"][scene_nodes[0].as_u64().unwrap() as usize];
    assert_eq!(
        root["children"].as_array().unwrap().len(),
        glb.root.nodes.len() - 1
    );
    for extras in [
        &doc["scenes"][0]["extras"],
        &root["extras"],
        &doc["animations"][0]["extras"],
    ] {
        let f = &extras["freefall"];
        assert_eq!(f["kind"], "storm");
        assert_eq!(f["fps"], 30.0);
        assert!((f["duration"].as_f64().unwrap() - 6.0).abs() < 1e-6, "{f}");
        assert_eq!(f["frame_start"], 1.0);
        assert_eq!(f["frame_end"], 180.0);
    }
    assert_eq!(asset.extras(), &doc["scenes"][0]["extras"]);
}
