// Shared per-frame uniforms. Every scene shader starts with this block (concatenated on the
// Rust side, see shaders.rs), so the layout is declared exactly once.
struct Scene {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // xyz: eye position (m); w: size exaggeration of the petals (1 = true size).
    eye: vec4<f32>,
    // xyz: unit vector towards the sun; w: unused.
    sun_dir: vec4<f32>,
    sun_color: vec4<f32>,
    sky_zenith: vec4<f32>,
    sky_horizon: vec4<f32>,
    ground_color: vec4<f32>,
    // x: fog density (1/m); y: viewport width (px); z: viewport height (px); w: how far the
    // petal mesh dips below its centre (mesh units, the depth of its cup).
    params: vec4<f32>,
    // x: 1 where the petal mesh is a bounding rectangle to be cut to its inscribed ellipse
    // (|uv| <= 1; the sparse mesh of a software adapter), else 0; yzw: unused.
    outline: vec4<f32>,
};

@group(0) @binding(0) var<uniform> scene: Scene;

// Blend towards the horizon colour with distance (exponential fog).
fn apply_fog(color: vec3<f32>, world_pos: vec3<f32>) -> vec3<f32> {
    let d = distance(world_pos, scene.eye.xyz);
    let f = 1.0 - exp(-d * scene.params.x);
    return mix(color, scene.sky_horizon.rgb, clamp(f, 0.0, 1.0));
}

// A well-mixed hash of a lattice point in [0, 1) (PCG-style integer steps): a few integer
// operations, where the usual fract(sin(·)) costs a sine, which a software rasterizer
// evaluates as a polynomial on every ground pixel, eight times over.
fn lattice_hash(c: vec2<i32>) -> f32 {
    let q = bitcast<vec2<u32>>(c);
    var h = (q.x * 1597334677u) ^ (q.y * 3812015801u);
    h = h * 747796405u + 2891336453u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

// Smooth value noise.
fn noise(p: vec2<f32>) -> f32 {
    let cell = floor(p);
    let f = p - cell;
    let i = vec2<i32>(cell);
    let u = f * f * (3.0 - 2.0 * f);
    return mix(mix(lattice_hash(i), lattice_hash(i + vec2<i32>(1, 0)), u.x),
               mix(lattice_hash(i + vec2<i32>(0, 1)), lattice_hash(i + vec2<i32>(1, 1)), u.x), u.y);
}

// The meadow's brightness variation at a ground point (x, z), shared by the level ground
// and the hills so the two match where they meet.
fn meadow(p: vec2<f32>) -> f32 {
    return 0.75 + 0.25 * noise(p * 0.35) + 0.1 * noise(p * 2.3);
}
