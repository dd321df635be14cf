//! Fuzzes what a caller hands the glTF writer: an `Appearance` (name, outline, aspect, tint),
//! the recording's length and rate, and the reduction tolerance, read from the input as raw
//! bytes and floats. A small field (a few petals of the demo library) is recorded with
//! `Bake::record` and written with `GltfAsset::new` and `glb()`. Whatever the input: `Ok`
//! or a `BakeError`, never a panic; a written file's JSON never holds `null` for a number
//! (a NaN aspect or tint would be written as `null`).
#![no_main]

use freefall_bake::{Appearance, Bake, GltfAsset, Tolerance};
use freefall_core::glam::Vec3;
use freefall_core::runtime::{EmitterArea, EmitterConfig, FieldConfig, MeshOutline, MotionLibrary, PetalField};
use libfuzzer_sys::fuzz_target;

/// Whether a JSON value holds `null` anywhere (a name may well hold the text "null").
fn has_null(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => true,
        serde_json::Value::Array(a) => a.iter().any(has_null),
        serde_json::Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 32 {
        return;
    }
    let f32_at = |k: usize| f32::from_le_bytes([data[k], data[k + 1], data[k + 2], data[k + 3]]);
    let outline = match data[0] % 3 {
        0 => MeshOutline::Disk,
        1 => MeshOutline::Rectangle,
        _ => MeshOutline::Ellipse,
    };
    let petals = 1 + usize::from(data[1] % 8);
    let appearance = Appearance {
        name: String::from_utf8_lossy(&data[32..data.len().min(96)]).into_owned(),
        outline,
        aspect: f32_at(2),
        tint: [f32_at(6), f32_at(10), f32_at(14)],
    };
    // Keep the recording short: at most 2 s at up to 240 frames per second is refused or
    // fast; longer ones are refused by the recorder's own bounds or take too long.
    let seconds = f32_at(18);
    let fps = f32_at(22);
    if !(seconds.abs() <= 2.0 && fps.abs() <= 240.0) {
        return;
    }
    let tolerance = match Tolerance::new(f32_at(26), f32_at(28)) {
        Ok(t) => t,
        Err(_) => return,
    };
    let area = EmitterArea::Disk {
        center: Vec3::new(0.0, 1.5, 0.0),
        radius: 0.5,
    };
    let config = FieldConfig::new(7, vec![EmitterConfig::new(area, 20.0, petals, MotionLibrary::DEMO_PETAL)]);
    let Ok(mut field) = PetalField::new(config, MotionLibrary::demo(1, 1)) else {
        return;
    };
    let Ok(bake) = Bake::record(&mut field, seconds, fps, appearance, |_, _| {}) else {
        return;
    };
    if let Ok(asset) = GltfAsset::new(&bake, tolerance) {
        if let Ok(glb) = asset.glb() {
            // The JSON chunk follows the 12-byte header and its own 8-byte chunk header.
            let len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]) as usize;
            let json: serde_json::Value =
                serde_json::from_slice(&glb[20..20 + len]).expect("the JSON chunk parses");
            assert!(!has_null(&json), "null in the glTF JSON");
        }
    }
});
