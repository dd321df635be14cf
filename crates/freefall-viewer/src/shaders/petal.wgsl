// Instanced petals: a cupped sheet per instance, two-sided, wrap-diffuse lighting with light
// transmitted through the sheet when it is lit from behind.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    // Per instance (freefall_core::runtime::Instance, 48 bytes).
    @location(3) position_scale: vec4<f32>,
    @location(4) rotation: vec4<f32>,
    @location(5) tint: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tint: vec4<f32>,
};

// Rotates v by the unit quaternion q = (x, y, z, w).
fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// A well-mixed hash of the instance index in [0, 1) (PCG-style), for per-petal variation.
fn hash01(i: u32) -> f32 {
    var h = i * 747796405u + 2891336453u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return f32(h) / 4294967296.0;
}

@vertex
fn vs_main(in: VertexIn, @builtin(instance_index) instance: u32) -> VertexOut {
    var out: VertexOut;
    let size = in.position_scale.w * scene.eye.w;
    // The runtime lays a resting petal with its centre on the surface it rests on (the ground,
    // a hill, the table top) and its up axis along that surface's normal. Lift every petal
    // along its own up axis by the depth of its cup plus 2-5 mm, a different height per
    // petal: a resting petal's whole sheet stays a few millimetres off whatever it rests on
    // and overlapping petals lie on different layers, so nothing z-fights. An airborne petal
    // moves by as much along its normal, which does not show.
    let h = hash01(instance);
    let up = rotate(in.rotation, vec3<f32>(0.0, 1.0, 0.0));
    let lift = scene.params.w * size + 0.002 + 0.003 * h;
    let world = in.position_scale.xyz + rotate(in.rotation, in.position * size) + up * lift;
    out.clip = scene.view_proj * vec4<f32>(world, 1.0);
    out.world_pos = world;
    out.normal = rotate(in.rotation, in.normal);
    out.uv = in.uv;
    // No two petals quite the same colour: ±8 % brightness, a touch warmer or cooler.
    let shade = 0.92 + 0.16 * hash01(instance ^ 0x9e3779b9u);
    let warm = 0.06 * (h - 0.5);
    out.tint = vec4<f32>(in.tint.rgb * shade * vec3<f32>(1.0 + warm, 1.0, 1.0 - warm), in.tint.a);
    return out;
}

// 4x4 ordered-dither threshold in (0, 1) for fading without sorting.
fn dither(frag: vec2<f32>) -> f32 {
    let p = vec2<u32>(frag) % vec2<u32>(4u, 4u);
    let m = array<f32, 16>(0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0,
                           3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    return (m[p.y * 4u + p.x] + 0.5) / 16.0;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if (in.tint.a < dither(in.clip.xy) || (scene.outline.x > 0.5 && dot(in.uv, in.uv) > 1.0)) {
        discard;
    }
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let l = scene.sun_dir.xyz;
    let v = normalize(scene.eye.xyz - in.world_pos);
    let ndl = dot(n, l);
    // Soft (wrapped) diffuse: light reaches a little past the terminator.
    let diffuse = max((ndl + 0.35) / 1.35, 0.0);
    // Transmission: the sun behind the sheet shows through it, strongest looking into the sun.
    let back = max(-ndl, 0.0);
    let into_sun = pow(max(dot(-v, l), 0.0), 4.0);
    let transmitted = back * (0.35 + 0.9 * into_sun);
    // Light through a petal is deeper in colour than light reflected off it.
    let albedo = in.tint.rgb;
    let through = albedo * albedo;
    // Hemisphere ambient: sky above, ground bounce below.
    let ambient = mix(scene.ground_color.rgb, scene.sky_zenith.rgb, 0.5 + 0.5 * n.y) * 0.55;
    // Paler towards the base (uv.x = -1) and a faint central vein.
    let base = 1.0 - 0.18 * smoothstep(0.2, -1.0, in.uv.x);
    let vein = 1.0 - 0.08 * (1.0 - smoothstep(0.0, 0.08, abs(in.uv.y)));
    let sheen = 0.06 * pow(max(dot(reflect(-l, n), v), 0.0), 12.0);
    var color = albedo * (ambient + scene.sun_color.rgb * diffuse) * base * vein
        + through * scene.sun_color.rgb * transmitted
        + scene.sun_color.rgb * sheen;
    color = apply_fog(color, in.world_pos);
    return vec4<f32>(color, 1.0);
}
