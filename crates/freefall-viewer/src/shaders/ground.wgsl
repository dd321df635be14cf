// Ground: a large square at y = 0 with a soft meadow pattern, lit by the sun, fogged.

const HALF_SIZE: f32 = 300.0;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    // Two triangles: (0,1,2), (2,1,3) over the corners of the square.
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, -1.0),
        vec2<f32>(1.0, -1.0), vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, 1.0));
    let c = corners[index] * HALF_SIZE;
    var out: VertexOut;
    out.world_pos = vec3<f32>(c.x, 0.0, c.y);
    out.clip = scene.view_proj * vec4<f32>(out.world_pos, 1.0);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let variation = meadow(in.world_pos.xz);
    let ndl = max(scene.sun_dir.y, 0.0);
    let ambient = scene.sky_zenith.rgb * 0.35;
    var color = scene.ground_color.rgb * variation * (ambient + scene.sun_color.rgb * ndl);
    color = apply_fog(color, in.world_pos);
    return vec4<f32>(color, 1.0);
}
