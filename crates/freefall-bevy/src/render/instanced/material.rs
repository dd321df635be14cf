//! Each kind's [`PetalLook`] on the instanced path: a bind group (group 2) with its
//! parameters as a uniform and its base colour texture (or Bevy's white fallback image
//! until it is loaded), rebuilt only when a look or a texture's readiness changes.

use bevy::asset::AssetId;
use bevy::ecs::resource::Resource;
use bevy::ecs::system::lifetimeless::{Read, SRes};
use bevy::ecs::system::{Res, ResMut, SystemParamItem};
use bevy::image::Image;
use bevy::math::{Vec3, Vec4};
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_phase::{
    PhaseItem, RenderCommand, RenderCommandResult, TrackedRenderPass,
};
use bevy::render::render_resource::binding_types::{sampler, texture_2d, uniform_buffer};
use bevy::render::render_resource::{
    BindGroup, BindGroupEntries, BindGroupLayoutDescriptor, BindGroupLayoutEntries, PipelineCache,
    SamplerBindingType, ShaderStages, ShaderType, TextureSampleType, UniformBuffer,
};
use bevy::render::renderer::{RenderDevice, RenderQueue};
use bevy::render::texture::{FallbackImage, GpuImage};

use super::PetalKindBatch;
use crate::look::PetalLook;

/// The bind group index of the petal material in `petal_lit.wgsl`.
pub(super) const MATERIAL_GROUP: usize = 2;

/// A look's parameters as the shader reads them (`PetalMaterial` in `petal_lit.wgsl`).
#[derive(ShaderType, Clone, Copy, Debug, PartialEq)]
pub(super) struct PetalMaterialUniform {
    /// Emitted light, linear RGB; w: the exposure weight (0, as `StandardMaterial`'s).
    emissive: Vec4,
    /// Perceptual roughness, metallic, reflectance.
    roughness_metallic_reflectance: Vec3,
}

/// One kind's look as extracted into the render world.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ExtractedLook {
    uniform: PetalMaterialUniform,
    texture: Option<AssetId<Image>>,
}

impl ExtractedLook {
    pub(super) fn of(look: &PetalLook) -> Self {
        let e = look.emissive;
        ExtractedLook {
            uniform: PetalMaterialUniform {
                emissive: Vec4::new(e.red, e.green, e.blue, 0.0),
                roughness_metallic_reflectance: Vec3::new(
                    look.perceptual_roughness,
                    look.metallic,
                    look.reflectance,
                ),
            },
            texture: look.base_color_texture.as_ref().map(|h| h.id()),
        }
    }
}

/// The layout of the material group: the uniform, the base colour texture and its sampler.
pub(super) fn layout() -> BindGroupLayoutDescriptor {
    BindGroupLayoutDescriptor::new(
        "freefall petal material layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::FRAGMENT,
            (
                uniform_buffer::<PetalMaterialUniform>(false),
                texture_2d(TextureSampleType::Float { filterable: true }),
                sampler(SamplerBindingType::Filtering),
            ),
        ),
    )
}

/// Each kind's material bind group (render world), and what it was built from.
#[derive(Resource, Default)]
pub(super) struct PetalMaterials {
    groups: Vec<BindGroup>,
    /// The looks and whether each one's texture was on the GPU then.
    built_from: Vec<(ExtractedLook, bool)>,
    /// Kept alive with the bind groups that use them.
    buffers: Vec<UniformBuffer<PetalMaterialUniform>>,
}

/// Rebuilds the bind groups when a look changed or a texture arrived.
pub(super) fn prepare_petal_materials(
    looks: Res<super::ExtractedPetals>,
    images: Res<RenderAssets<GpuImage>>,
    fallback: Res<FallbackImage>,
    cache: Res<PipelineCache>,
    pipeline: Option<Res<super::PetalPipeline>>,
    (device, queue): (Res<RenderDevice>, Res<RenderQueue>),
    mut materials: ResMut<PetalMaterials>,
) {
    let Some(pipeline) = pipeline else {
        return;
    };
    let state: Vec<(ExtractedLook, bool)> = looks
        .looks
        .iter()
        .map(|look| {
            let ready = look.texture.is_some_and(|id| images.get(id).is_some());
            (look.clone(), ready)
        })
        .collect();
    if state == materials.built_from {
        return;
    }
    let layout = cache.get_bind_group_layout(&pipeline.material_layout);
    let materials = &mut *materials;
    materials.groups.clear();
    materials.buffers.clear();
    for (look, ready) in &state {
        let image = match look.texture {
            Some(id) if *ready => images.get(id).unwrap_or(&fallback.d2),
            _ => &fallback.d2,
        };
        let mut buffer = UniformBuffer::from(look.uniform);
        buffer.set_label(Some("freefall petal material"));
        buffer.write_buffer(&device, &queue);
        let Some(binding) = buffer.binding() else {
            // Not on the GPU (cannot happen after `write_buffer`): try again next frame.
            materials.built_from.clear();
            return;
        };
        materials.groups.push(device.create_bind_group(
            "freefall petal material",
            &layout,
            &BindGroupEntries::sequential((binding, &image.texture_view, &image.sampler)),
        ));
        materials.buffers.push(buffer);
    }
    materials.built_from = state;
}

/// Binds a kind's material group.
pub(super) struct SetPetalMaterial;

impl<P: PhaseItem> RenderCommand<P> for SetPetalMaterial {
    type Param = SRes<PetalMaterials>;
    type ViewQuery = ();
    type ItemQuery = Read<PetalKindBatch>;

    fn render<'w>(
        _item: &P,
        _view: (),
        batch: Option<&'w PetalKindBatch>,
        materials: SystemParamItem<'w, '_, Self::Param>,
        pass: &mut TrackedRenderPass<'w>,
    ) -> RenderCommandResult {
        let materials = materials.into_inner();
        let Some(group) = batch.and_then(|b| materials.groups.get(b.kind as usize)) else {
            return RenderCommandResult::Skip;
        };
        pass.set_bind_group(MATERIAL_GROUP, group, &[]);
        RenderCommandResult::Success
    }
}
