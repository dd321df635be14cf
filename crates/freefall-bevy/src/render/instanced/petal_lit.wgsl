// Petals drawn instanced from freefall's instance records, lit by bevy_pbr.
//
// Vertex buffer 0: the kind's mesh (position, normal, uv at locations 0..2); buffer 1 the
// records (see petal_instance.wgsl); group 2 the kind's look (material.rs). The look matches
// the entity path's StandardMaterial made from the same PetalLook: base colour (the
// record's tint times the texture), roughness, metallic, reflectance, emissive,
// double-sided, fog on, shadows received.

#import bevy_pbr::{
    mesh_view_bindings::view,
    mesh_types::MESH_FLAGS_SHADOW_RECEIVER_BIT,
    pbr_functions,
    pbr_types,
    view_transformations::position_world_to_clip,
}
#import freefall_bevy::petal_instance::{petal_rotation, petal_world_position, rotate_by}

// A kind's PetalLook (PetalMaterialUniform in material.rs).
struct PetalMaterial {
    emissive: vec4<f32>,
    roughness_metallic_reflectance: vec3<f32>,
}

@group(2) @binding(0) var<uniform> petal_material: PetalMaterial;
@group(2) @binding(1) var petal_texture: texture_2d<f32>;
@group(2) @binding(2) var petal_sampler: sampler;

struct Vertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(8) position_length: vec4<f32>,
    @location(9) rotation: vec4<f32>,
    @location(10) tint: vec4<f32>,
}

struct PetalVertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) world_position: vec4<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
}

@vertex
fn vertex(in: Vertex) -> PetalVertexOutput {
    let q = petal_rotation(in.rotation);
    let world = petal_world_position(in.position, in.position_length, q, in.tint);
    var out: PetalVertexOutput;
    out.world_position = vec4<f32>(world, 1.0);
    out.position = position_world_to_clip(world);
    out.world_normal = rotate_by(q, in.normal);
    out.color = in.tint.rgb;
    out.uv = in.uv;
    return out;
}

@fragment
fn fragment(in: PetalVertexOutput, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    var pbr_input = pbr_types::pbr_input_new();
    let texel = textureSample(petal_texture, petal_sampler, in.uv);
    let rmr = petal_material.roughness_metallic_reflectance;
    pbr_input.material.base_color = vec4<f32>(in.color * texel.rgb, 1.0);
    pbr_input.material.perceptual_roughness = rmr.x;
    pbr_input.material.metallic = rmr.y;
    pbr_input.material.reflectance = vec3<f32>(rmr.z);
    pbr_input.material.emissive = petal_material.emissive;
    pbr_input.material.flags = pbr_types::STANDARD_MATERIAL_FLAGS_ALPHA_MODE_OPAQUE
        | pbr_types::STANDARD_MATERIAL_FLAGS_DOUBLE_SIDED_BIT
        | pbr_types::STANDARD_MATERIAL_FLAGS_FOG_ENABLED_BIT;
    pbr_input.flags = MESH_FLAGS_SHADOW_RECEIVER_BIT;
    pbr_input.frag_coord = in.position;
    pbr_input.world_position = in.world_position;
    pbr_input.is_orthographic = view.clip_from_view[3].w == 1.0;
    pbr_input.V = pbr_functions::calculate_view(in.world_position, pbr_input.is_orthographic);
    pbr_input.world_normal = pbr_functions::prepare_world_normal(
        in.world_normal,
        true,
        is_front,
    );
    pbr_input.N = normalize(pbr_input.world_normal);
    var color = pbr_functions::apply_pbr_lighting(pbr_input);
    color = pbr_functions::main_pass_post_lighting_processing(pbr_input, color);
    return color;
}
