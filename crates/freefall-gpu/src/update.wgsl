// The freefall runtime's per-sub-step update on the GPU: a port of
// freefall_core::runtime's spawn (field.rs), kernel (sub.rs), tilt (tilt.rs), spawn RNG
// (rng.rs) and the f32 wind sampler (wind/field.rs, sample_batch_fast). Two entry points per
// sub-step: `choose_spawns` (one invocation per emitter: the spawn accumulator, the round-robin
// probe for free slots, the soft cap) marks the slots to spawn; `advance` (one invocation
// per slot) spawns the marked ones and advances every petal, writing the instance buffer the
// petal draw reads. The CPU runtime is the reference; gpu_update.rs says where they differ.

struct Field {
    seed_key: vec2<u32>,
    capacity: u32,
    emitter_count: u32,
    rest_duration: f32,
    fade_duration: f32,
    max_flight_time: f32,
    sample_rate: f32,
    noise_max_angle: f32,
    noise_reference_speed: f32,
    wind_refresh_interval: u32,
    count_alive: u32,
};

struct Wind {
    kind_and_sizes: vec4<u32>,
    uniform_velocity: vec4<f32>,
    to_cells: vec4<f32>,
    basis: vec4<f32>,
    profile: vec4<f32>,
};

// One sub-step (a 256-byte slot of a uniform buffer, bound with a dynamic offset).
struct Step {
    h: f32,
    // substep index modulo the refresh interval
    substep_mod: u32,
    // plane: U t / dx in cells as hi + lo f32 words; volume: (U t / dx) mod n0
    shift_hi: f32,
    shift_lo: f32,
    volume_shift: f32,
    pad0: f32,
    pad1: f32,
    pad2: f32,
};

struct Pose {
    offset: vec3<f32>,
    pad: f32,
    rotation: vec4<f32>,
};

struct Clip {
    first: u32,
    intervals: u32,
    duration: f32,
    kind: u32,
    loop_offset: vec3<f32>,
    pad: f32,
};

struct Kind {
    length: f32,
    first_clip: u32,
    clip_count: u32,
    pad: u32,
    tint: vec4<f32>,
};

struct Emitter {
    area_kind: u32,
    start: u32,
    count: u32,
    soft_cap: u32,
    mix_first: u32,
    mix_len: u32,
    size_jitter: f32,
    spawn_rate: f32,
    area_a: vec4<f32>,
    area_b: vec4<f32>,
};

struct MixEntry {
    cumulative: f32,
    kind: u32,
    pad0: u32,
    pad1: u32,
};

// Run-time state of an emitter: round-robin cursor, owed spawns as a double-f32
// (hi + lo, the CPU keeps an f64), live petals counted by the last `advance`.
struct EmitterRun {
    cursor: u32,
    owed_hi: f32,
    owed_lo: f32,
    alive: atomic<u32>,
};

// Per-petal state, 64 bytes: Placement, WindHold and Cursor of the core's runtime/kernel/state.rs.
struct Petal {
    base: vec3<f32>,
    timer: f32,
    wind: vec3<f32>,
    size: f32,
    // eq 5.11 tilt as (x, z, w); w = 0 marks a stale hold
    tilt: vec3<f32>,
    rate: f32,
    yaw_s: f32,
    yaw_c: f32,
    t: f32,
    clip: u32,
};

struct Instance {
    position: vec3<f32>,
    scale: f32,
    rotation: vec4<f32>,
    tint: vec4<f32>,
};

@group(0) @binding(0) var<uniform> field: Field;
@group(0) @binding(1) var<uniform> wind: Wind;
@group(0) @binding(2) var<uniform> sub: Step;
@group(0) @binding(3) var<storage, read> poses: array<Pose>;
@group(0) @binding(4) var<storage, read> clips: array<Clip>;
@group(0) @binding(5) var<storage, read> kinds: array<Kind>;
@group(0) @binding(6) var<storage, read> emitters: array<Emitter>;
@group(0) @binding(7) var<storage, read> kind_mix: array<MixEntry>;
@group(0) @binding(8) var<storage, read> nodes: array<vec4<f32>>;
// per emitter: this frame's spawn-rate increment rate·h (an exact f64) as hi + lo f32
@group(0) @binding(9) var<storage, read> increments: array<vec2<f32>>;
@group(0) @binding(10) var<storage, read_write> runs: array<EmitterRun>;
@group(0) @binding(11) var<storage, read_write> petals: array<Petal>;
// per slot: (phase, spawn count)
@group(0) @binding(12) var<storage, read_write> slots: array<vec2<u32>>;
@group(0) @binding(13) var<storage, read_write> instances: array<Instance>;

const DEAD: u32 = 0u;
const FALLING: u32 = 1u;
const RESTING: u32 = 2u;
const FADING: u32 = 3u;
// Marked by `choose_spawns`, spawned by `advance` in the same sub-sub.
const SPAWNING: u32 = 4u;
const SPAWN_PROBE: u32 = 64u;
const PI: f32 = 3.14159265358979323846;
const TAU: f32 = 6.28318530717958647692;
const F32_EPSILON: f32 = 1.1920929e-7;

// ---- 64-bit integers as (lo, hi) u32 pairs: just what SplitMix64 needs ----

fn add64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let lo = a.x + b.x;
    let carry = select(0u, 1u, lo < a.x);
    return vec2<u32>(lo, a.y + b.y + carry);
}

// a >> n for 0 < n < 32
fn shr64(a: vec2<u32>, n: u32) -> vec2<u32> {
    return vec2<u32>((a.x >> n) | (a.y << (32u - n)), a.y >> n);
}

// The full 64-bit product of two u32s, from 16-bit halves.
fn mul32x32(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    let mid = p01 + p10;
    let mid_carry = select(0u, 1u, mid < p01);
    let lo = p00 + (mid << 16u);
    let lo_carry = select(0u, 1u, lo < p00);
    let hi = p11 + (mid >> 16u) + (mid_carry << 16u) + lo_carry;
    return vec2<u32>(lo, hi);
}

// The low 64 bits of a 64 × 64-bit product (wrapping, as u64::wrapping_mul).
fn mul64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let low = mul32x32(a.x, b.x);
    return vec2<u32>(low.x, low.y + a.x * b.y + a.y * b.x);
}

// SplitMix64's finaliser (Steele, Lea & Flood 2014), as rng.rs's mix64.
fn mix64(z0: vec2<u32>) -> vec2<u32> {
    var z = mul64(z0 ^ shr64(z0, 30u), vec2<u32>(0x1ce4e5b9u, 0xbf58476du));
    z = mul64(z ^ shr64(z, 27u), vec2<u32>(0x133111ebu, 0x94d049bbu));
    return z ^ shr64(z, 31u);
}

// The spawn stream of (seed, slot, spawn count): rng.rs's SpawnRng::new.
fn rng_new(slot: u32, spawn: u32) -> vec2<u32> {
    let key = field.seed_key ^ mix64(vec2<u32>(spawn, slot) ^ vec2<u32>(0x84caa73bu, 0xbb67ae85u));
    return mix64(key);
}

// One uniform draw in [0, 1) with 24 random bits; advances `state`.
fn unit(state: ptr<function, vec2<u32>>) -> f32 {
    *state = add64(*state, vec2<u32>(0x7f4a7c15u, 0x9e3779b9u));
    let bits = mix64(*state);
    return f32(bits.y >> 8u) * (1.0 / 16777216.0);
}

// ---- double-f32 (hi + lo) for the owed-spawn accumulator (an f64 on the CPU) ----

fn two_sum(a: f32, b: f32) -> vec2<f32> {
    let s = a + b;
    let bb = s - a;
    return vec2<f32>(s, (a - (s - bb)) + (b - bb));
}

fn quick_two_sum(a: f32, b: f32) -> vec2<f32> {
    let s = a + b;
    return vec2<f32>(s, b - (s - a));
}

fn df_add(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let s = two_sum(a.x, b.x);
    let t = two_sum(a.y, b.y);
    var r = quick_two_sum(s.x, s.y + t.x);
    return quick_two_sum(r.x, r.y + t.y);
}

// a >= 1 for a normalised double-f32
fn df_at_least_one(a: vec2<f32>) -> bool {
    return a.x > 1.0 || (a.x == 1.0 && a.y >= 0.0);
}

// ---- small math shared with the CPU kernel ----

fn yaw_rotate(s: f32, c: f32, v: vec3<f32>) -> vec3<f32> {
    let cs = c * c - s * s;
    let sn = 2.0 * s * c;
    return vec3<f32>(cs * v.x + sn * v.z, v.y, -sn * v.x + cs * v.z);
}

// Hamilton product a * b of (x, y, z, w) quaternions, as glam writes it.
fn qmul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    );
}

// tilt.rs: tanh from Lambert's continued fraction, |error| < 1e-5.
fn tanh_approx(x0: f32) -> f32 {
    let x = clamp(x0, -6.3, 6.3);
    let y = x * x;
    let p = 34459425.0 + y * (4729725.0 + y * (135135.0 + y * (990.0 + y)));
    let q = 34459425.0 + y * (16216200.0 + y * (945945.0 + y * (13860.0 + y * 45.0)));
    return clamp(x * p / q, -1.0, 1.0);
}

// tilt.rs: the eq 5.11 tilt of a gust as (x, z, w).
fn gust_tilt(gust: vec3<f32>) -> vec3<f32> {
    let horizontal = sqrt(gust.x * gust.x + gust.z * gust.z);
    if horizontal <= 1e-12 {
        return vec3<f32>(0.0, 0.0, 1.0);
    }
    let angle = field.noise_max_angle * tanh_approx(length(gust) / field.noise_reference_speed);
    let a = 0.5 * angle;
    let y = a * a;
    let sn = a * (1.0 - y * (1.0 / 6.0) * (1.0 - y * (1.0 / 20.0) * (1.0 - y * (1.0 / 42.0)
        * (1.0 - y * (1.0 / 72.0) * (1.0 - y * (1.0 / 110.0))))));
    let cs = 1.0 - y * (1.0 / 2.0) * (1.0 - y * (1.0 / 12.0) * (1.0 - y * (1.0 / 30.0)
        * (1.0 - y * (1.0 / 56.0) * (1.0 - y * (1.0 / 90.0)))));
    let k = sn / horizontal;
    return vec3<f32>(gust.z * k, -gust.x * k, cs);
}

// motion_library.rs's pose: lerp of the offset, nlerp of the rotation.
fn pose(clip: Clip, t: f32, offset: ptr<function, vec3<f32>>) -> vec4<f32> {
    let f = t * field.sample_rate;
    let i = min(u32(f), clip.intervals - 1u);
    let a = f - f32(i);
    let s0 = poses[clip.first + i];
    let s1 = poses[clip.first + i + 1u];
    *offset = s0.offset + (s1.offset - s0.offset) * a;
    return normalize(s0.rotation + (s1.rotation - s0.rotation) * a);
}

// ---- the wind: wind/field.rs's f32 fast path ----

fn node(i: i32, j: i32, k: i32) -> vec3<f32> {
    let n = vec3<i32>(wind.kind_and_sizes.yzw);
    let w = vec3<i32>(((i % n.x) + n.x) % n.x, ((j % n.y) + n.y) % n.y, ((k % n.z) + n.z) % n.z);
    return nodes[u32(w.x + n.x * (w.y + n.y * w.z))].xyz;
}

fn floor_frac(x: f32, f: ptr<function, f32>) -> i32 {
    let fl = floor(x);
    *f = clamp(x - fl, 0.0, 1.0);
    return i32(fl);
}

// a + (b − a) t, as sample.rs's lerp3 (WGSL's mix rounds differently)
fn lerp3(a: vec3<f32>, b: vec3<f32>, t: f32) -> vec3<f32> {
    return a + (b - a) * t;
}

fn bilinear(x: f32, y: f32, k: i32) -> vec3<f32> {
    var fx: f32;
    var fy: f32;
    let i = floor_frac(x, &fx);
    let j = floor_frac(y, &fy);
    let a = lerp3(node(i, j, k), node(i + 1, j, k), fx);
    let b = lerp3(node(i, j + 1, k), node(i + 1, j + 1, k), fx);
    return lerp3(a, b, fy);
}

struct WindSample {
    velocity: vec3<f32>,
    gust: vec3<f32>,
};

fn sample_wind(p: vec3<f32>) -> WindSample {
    var out = WindSample(vec3<f32>(0.0), vec3<f32>(0.0));
    let kind = wind.kind_and_sizes.x;
    if kind == 1u {
        out.velocity = wind.uniform_velocity.xyz;
        return out;
    }
    let h = p.y;
    if kind == 0u || !(h > wind.profile.x) {
        return out;
    }
    let e_u = vec3<f32>(wind.basis.x, 0.0, wind.basis.y);
    let e_v = vec3<f32>(wind.basis.z, 0.0, wind.basis.w);
    let y = p.x * wind.to_cells.z + p.z * wind.to_cells.w;
    var g: vec3<f32>;
    var scale = 1.0;
    var mean: f32;
    if kind == 2u {
        // Plane: the pattern at height h moves with U(h) = s U(h_ref), s the log-law ratio.
        let s = (log(h) - wind.profile.z) * wind.profile.w;
        let n0 = f32(wind.kind_and_sizes.y);
        let sh = s * sub.shift_hi;
        let shift = (sh - floor(sh / n0) * n0) + s * sub.shift_lo;
        let x = p.x * wind.to_cells.x + p.z * wind.to_cells.y - shift;
        g = bilinear(x, y, 0);
        scale = s;
        mean = wind.profile.y * s;
    } else {
        let x = p.x * wind.to_cells.x + p.z * wind.to_cells.y - sub.volume_shift;
        var fz: f32;
        let k = floor_frac(h * wind.profile.y, &fz);
        g = lerp3(bilinear(x, y, k), bilinear(x, y, k + 1), fz);
        mean = wind.profile.w * (log(h) - wind.profile.z);
    }
    out.gust = (e_u * g.x + e_v * g.y + vec3<f32>(0.0, 1.0, 0.0) * g.z) * scale;
    out.velocity = out.gust + e_u * mean;
    return out;
}

// ---- spawning ----

@compute @workgroup_size(64)
fn choose_spawns(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = id.x;
    if e >= field.emitter_count {
        return;
    }
    let em = emitters[e];
    let alive = atomicLoad(&runs[e].alive);
    atomicStore(&runs[e].alive, 0u);
    var owed = df_add(vec2<f32>(runs[e].owed_hi, runs[e].owed_lo), increments[e]);
    if df_at_least_one(owed) {
        var room = 0xffffffffu;
        if em.soft_cap > 0u {
            room = select(0u, em.soft_cap - alive, em.soft_cap > alive);
        }
        var cursor = runs[e].cursor;
        let probes = min(SPAWN_PROBE, em.count);
        loop {
            if !df_at_least_one(owed) {
                break;
            }
            var found = false;
            var rel = 0u;
            if room > 0u {
                for (var k = 0u; k < probes; k++) {
                    let r = (cursor + k) % em.count;
                    if slots[em.start + r].x == DEAD {
                        rel = r;
                        found = true;
                        break;
                    }
                }
            }
            if !found {
                // Full near the cursor: keep at most one petal owed (no burst later).
                owed = vec2<f32>(1.0, 0.0);
                break;
            }
            slots[em.start + rel].x = SPAWNING;
            room -= 1u;
            cursor = (rel + 1u) % em.count;
            owed = df_add(owed, vec2<f32>(-1.0, 0.0));
        }
        runs[e].cursor = cursor;
    }
    runs[e].owed_hi = owed.x;
    runs[e].owed_lo = owed.y;
}

fn emitter_of(slot: u32) -> u32 {
    var e = 0u;
    for (var k = 1u; k < field.emitter_count; k++) {
        if emitters[k].start <= slot {
            e = k;
        }
    }
    return e;
}

fn pick_kind(em: Emitter, u: f32) -> u32 {
    for (var k = 0u; k + 1u < em.mix_len; k++) {
        let m = kind_mix[em.mix_first + k];
        if u < m.cumulative {
            return m.kind;
        }
    }
    return kind_mix[em.mix_first + em.mix_len - 1u].kind;
}

// field.rs's spawn_one for a steady spawn (no kind override, no throw).
fn spawn(slot: u32, em: Emitter) -> Petal {
    let count = slots[slot].y;
    slots[slot].y = count + 1u;
    var rng = rng_new(slot, count);
    var release: vec3<f32>;
    if em.area_kind == 0u {
        let lo = vec3<f32>(em.area_a.x, max(em.area_a.y, 0.0), em.area_a.z);
        let ux = unit(&rng);
        let uy = unit(&rng);
        let uz = unit(&rng);
        release = lo + (em.area_b.xyz - lo) * vec3<f32>(ux, uy, uz);
    } else {
        let r = em.area_a.w * sqrt(unit(&rng));
        let phi = TAU * unit(&rng);
        release = em.area_a.xyz + vec3<f32>(r * cos(phi), 0.0, r * sin(phi));
    }
    let kind_id = pick_kind(em, unit(&rng));
    let kind = kinds[kind_id];
    let pick = min(u32(unit(&rng) * f32(kind.clip_count)), kind.clip_count - 1u);
    let clip_index = kind.first_clip + pick;
    let size = 1.0 + em.size_jitter * (2.0 * unit(&rng) - 1.0);
    let half_yaw = PI * unit(&rng);
    let yaw_s = sin(half_yaw);
    let yaw_c = cos(half_yaw);
    let clip = clips[clip_index];
    let drop = -clip.loop_offset.y * size;
    var span = clip.duration;
    if drop > release.y {
        span = clip.duration * (1.0 - release.y / drop);
    }
    let t0 = min(unit(&rng) * span, clip.duration * (1.0 - F32_EPSILON));
    var offset: vec3<f32>;
    let rotation = pose(clip, t0, &offset);
    var p: Petal;
    p.base = release - yaw_rotate(yaw_s, yaw_c, offset * size);
    p.timer = 0.0;
    p.wind = vec3<f32>(0.0);
    p.size = size;
    p.tilt = vec3<f32>(0.0);
    p.rate = 1.0 / sqrt(size);
    p.yaw_s = yaw_s;
    p.yaw_c = yaw_c;
    p.t = t0;
    p.clip = clip_index;
    let yaw = vec4<f32>(0.0, yaw_s, 0.0, yaw_c);
    instances[slot] = Instance(release, kind.length * size, qmul(yaw, rotation), kind.tint);
    return p;
}

// ---- the per-petal update: sub.rs's advance_batch and fly ----

@compute @workgroup_size(256)
fn advance(@builtin(global_invocation_id) id: vec3<u32>) {
    let slot = id.x;
    if slot >= field.capacity {
        return;
    }
    var life = slots[slot].x;
    if life == DEAD {
        return;
    }
    let e = emitter_of(slot);
    var p: Petal;
    if life == SPAWNING {
        p = spawn(slot, emitters[e]);
        life = FALLING;
    } else {
        p = petals[slot];
    }
    let h = sub.h;
    if life == FALLING {
        let interval = field.wind_refresh_interval;
        let due = (slot % interval + sub.substep_mod) % interval == 0u || p.tilt.z == 0.0;
        if due {
            var w = sample_wind(instances[slot].position);
            let finite = all(abs(w.velocity) <= vec3<f32>(3.4e38)) && all(abs(w.gust) <= vec3<f32>(3.4e38));
            if !finite {
                w = WindSample(vec3<f32>(0.0), vec3<f32>(0.0));
            }
            p.wind = w.velocity;
            if field.noise_max_angle > 0.0 {
                p.tilt = gust_tilt(w.gust);
            } else {
                p.tilt = vec3<f32>(0.0, 0.0, 1.0);
            }
        }
        p.base += p.wind * h;
        let clip = clips[p.clip];
        p.t += h * p.rate;
        if p.t >= clip.duration {
            let loops = floor(p.t / clip.duration);
            p.t -= loops * clip.duration;
            if !(p.t >= 0.0 && p.t < clip.duration) {
                p.t = 0.0;
            }
            p.base += yaw_rotate(p.yaw_s, p.yaw_c, clip.loop_offset * (p.size * loops));
        }
        var offset: vec3<f32>;
        let motion_rotation = pose(clip, p.t, &offset);
        var position = p.base + yaw_rotate(p.yaw_s, p.yaw_c, offset * p.size);
        let yaw = vec4<f32>(0.0, p.yaw_s, 0.0, p.yaw_c);
        let tilt = vec4<f32>(p.tilt.x, 0.0, p.tilt.y, p.tilt.z);
        var rotation = qmul(tilt, qmul(yaw, motion_rotation));
        p.timer += h;
        if position.y <= 0.0 {
            position.y = 0.0;
            rotation = yaw;
            life = RESTING;
            p.timer = 0.0;
        } else if p.timer >= field.max_flight_time {
            life = FADING;
            p.timer = 0.0;
        }
        instances[slot].position = position;
        instances[slot].rotation = rotation;
    } else if life == RESTING {
        p.timer += h;
        if p.timer >= field.rest_duration {
            life = FADING;
            p.timer -= field.rest_duration;
        }
    } else if life == FADING {
        p.timer += h;
        if p.timer >= field.fade_duration {
            life = DEAD;
            p.timer = 0.0;
            instances[slot] = Instance(vec3<f32>(0.0), 0.0, vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(0.0));
        } else {
            let alpha = kinds[clips[p.clip].kind].tint.w;
            instances[slot].tint.w = alpha * (1.0 - p.timer / field.fade_duration);
        }
    }
    petals[slot] = p;
    slots[slot].x = life;
    if field.count_alive != 0u && life != DEAD {
        atomicAdd(&runs[e].alive, 1u);
    }
}
