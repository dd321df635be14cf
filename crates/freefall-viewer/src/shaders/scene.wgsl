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

fn hash(p: vec2<f32>) -> f32 {
    return fract(sin(dot(p, vec2<f32>(127.1, 311.7))) * 43758.5453);
}

// Smooth value noise.
fn noise(p: vec2<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    return mix(mix(hash(i), hash(i + vec2<f32>(1.0, 0.0)), u.x),
               mix(hash(i + vec2<f32>(0.0, 1.0)), hash(i + vec2<f32>(1.0, 1.0)), u.x), u.y);
}

// The meadow's brightness variation at a ground point (x, z), shared by the level ground
// and the hills so the two match where they meet.
fn meadow(p: vec2<f32>) -> f32 {
    return 0.75 + 0.25 * noise(p * 0.35) + 0.1 * noise(p * 2.3);
}
