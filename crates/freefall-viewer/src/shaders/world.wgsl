// The world's meshes: the hills (vertex alpha 1: the meadow colour and pattern of the level
// ground) and the colliders (their own colour), lit by the sun along the vertex normal,
// fogged like the ground.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.world_pos = v.position;
    out.normal = v.normal;
    out.color = v.color;
    out.clip = scene.view_proj * vec4<f32>(v.position, 1.0);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    var base = in.color.rgb;
    if (in.color.a > 0.5) {
        base = scene.ground_color.rgb * meadow(in.world_pos.xz);
    }
    let ndl = max(dot(n, scene.sun_dir.xyz), 0.0);
    // Sky light from above, less on faces turned away from it.
    let ambient = scene.sky_zenith.rgb * 0.35 * (0.6 + 0.4 * n.y);
    var color = base * (ambient + scene.sun_color.rgb * ndl);
    color = apply_fog(color, in.world_pos);
    return vec4<f32>(color, 1.0);
}
