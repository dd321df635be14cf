//! Fuzzes the parameters of the directable wind: a `GustConfig` for `GustEnvelope::new`
//! and the three local sources (`RadialBlast`, `DustDevil`, `MovingWake`) in a `LocalWind`
//! over a uniform wind, all read from the input as raw floats (NaN, infinities, subnormals
//! and 1e38 included). Whatever the input: construction gives `Ok` or a `WindError`, never
//! a panic; an accepted envelope's level lies in [0, 1] at any time; an accepted local wind
//! gives finite samples at points of the world (within `MAX_EXTENT`). libFuzzer's `-timeout` catches an unbounded
//! evaluation (tiny gust spells could hang `level`).
#![no_main]

use freefall_core::glam::Vec3;
use freefall_core::wind::{
    DustDevil, GustConfig, GustEnvelope, GustStrength, LocalWind, MovingWake, RadialBlast,
    UniformWind, WindSample, WindSource,
};
use freefall_core::world::MAX_EXTENT;
use libfuzzer_sys::fuzz_target;

/// Reads little-endian numbers off the front of the input (zero once it runs out).
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn bytes<const N: usize>(&mut self) -> [u8; N] {
        let mut b = [0u8; N];
        let n = N.min(self.0.len());
        b[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        b
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.bytes())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.bytes())
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32())
    }
}

fuzz_target!(|data: &[u8]| {
    let mut r = Reader(data);
    let config = GustConfig {
        mean_calm: r.f64(),
        mean_gust: r.f64(),
        ramp: r.f64(),
        calm: GustStrength {
            mean: r.f32(),
            fluctuation: r.f32(),
        },
        gust: GustStrength {
            mean: r.f32(),
            fluctuation: r.f32(),
        },
        seed: u64::from_le_bytes(r.bytes()),
    };
    let times = [r.f64(), r.f64(), 0.0, 1e9, -1e9];
    if let Ok(envelope) = GustEnvelope::new(config) {
        for t in times {
            let g = envelope.level(t);
            assert!((0.0..=1.0).contains(&g), "level {g} at {t} for {config:?}");
            let _ = envelope.state_at(t);
        }
    }
    let blast = RadialBlast::new(r.vec3(), r.f32(), r.f32(), r.f32());
    let devil = DustDevil::new(r.vec3(), r.f32(), r.f32(), r.f32(), r.f32());
    let wake = MovingWake::new(r.vec3(), r.vec3(), r.f32(), r.f32(), r.f32(), r.f32());
    let trigger = r.f64();
    let mut wind = LocalWind::new(UniformWind {
        velocity: Vec3::new(1.0, 0.0, 0.5),
    });
    if let Ok(b) = blast {
        // A NaN trigger time is refused and leaves the blast untriggered.
        if b.trigger(trigger).is_err() {
            assert!(trigger.is_nan());
        }
        wind = wind.with(b);
    }
    if let Ok(d) = devil {
        wind = wind.with(d);
    }
    if let Ok(w) = wake {
        wind = wind.with(w);
    }
    let points = [r.vec3(), r.vec3(), Vec3::ZERO, Vec3::new(3.0, 1.0, -2.0)];
    let ground = [r.f32(), 0.0, -1.0, 1e3];
    let time = r.f64();
    let mut out = [WindSample::default(); 4];
    wind.sample(&points, time, &mut out);
    wind.sample_over_ground(&points, &ground, time, &mut out);
    for (p, s) in points.iter().zip(&out) {
        // The sources' domain: the world within MAX_EXTENT of the origin.
        if p.is_finite() && p.abs().max_element() <= MAX_EXTENT && time.is_finite() {
            assert!(
                s.velocity.is_finite() && s.gust.is_finite(),
                "{s:?} at {p} t = {time}"
            );
        }
    }
});
