//! Drawing the petals with Bevy's renderer: one entity per petal slot, sharing its kind's
//! mesh and `StandardMaterial`, so Bevy batches them and they get the scene's lights and
//! shadows like any other mesh.

use bevy::app::{App, PostUpdate};
use bevy::asset::{Assets, Handle, RenderAssetUsages};
use bevy::camera::visibility::Visibility;
use bevy::ecs::component::Component;
use bevy::ecs::resource::Resource;
use bevy::ecs::schedule::IntoScheduleConfigs;
use bevy::ecs::system::{Commands, Query, Res, ResMut};
use bevy::light::NotShadowCaster;
use bevy::math::Vec3;
use bevy::mesh::{Indices, Mesh, Mesh3d, PrimitiveTopology};
use bevy::pbr::{MeshMaterial3d, StandardMaterial};
use bevy::render::render_resource::Face;
use bevy::transform::components::Transform;
use freefall::core::runtime::{Instance, PetalMesh};

use crate::convert::{from_ff, quat_from_ff};
use crate::plugin::FreefallSystems;
use crate::storm::PetalStorm;

/// The meshes and materials the petals are drawn with, one per kind (indexed by
/// `PetalKindId`). Created when the storm first has a field; change a material through
/// `Assets<StandardMaterial>` to restyle every petal of its kind.
#[derive(Resource, Debug, Default)]
pub struct PetalAssets {
    /// Each kind's cupped sheet: one unit long, as wide as the kind's aspect ratio.
    pub meshes: Vec<Handle<Mesh>>,
    /// Each kind's material (double-sided, its colour from the kind's spec).
    pub materials: Vec<Handle<StandardMaterial>>,
    /// Slots that have an entity so far.
    spawned: usize,
    cast_shadows: bool,
}

/// The petal entity of one slot of the storm's field.
///
/// Its `Transform` is the slot's petal (uniform scale: the petal's length, shrunk with its
/// fade, since one shared material has one opacity); it is `Visibility::Hidden` while the
/// slot is free.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct PetalSlot {
    slot: usize,
    /// The kind whose mesh and material the entity carries now.
    kind: u32,
}

impl PetalSlot {
    /// The slot (for [`crate::KillPetal`] and the field's per-slot queries).
    pub fn slot(&self) -> usize {
        self.slot
    }
}

pub(crate) fn build(app: &mut App, cast_shadows: bool) {
    app.insert_resource(PetalAssets {
        cast_shadows,
        ..PetalAssets::default()
    })
    .add_systems(
        PostUpdate,
        (spawn_petal_entities, write_petal_transforms)
            .chain()
            .in_set(FreefallSystems::Render),
    );
}

/// The runtime's petal sheet as a Bevy mesh.
fn petal_mesh(mesh: &PetalMesh) -> Mesh {
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
    let normals: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.normal).collect();
    // The sheet's coordinates run over −1..1; texture coordinates over 0..1.
    let uvs: Vec<[f32; 2]> = mesh
        .vertices
        .iter()
        .map(|v| [0.5 * (v.uv[0] + 1.0), 0.5 * (v.uv[1] + 1.0)])
        .collect();
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::RENDER_WORLD,
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_attribute(Mesh::ATTRIBUTE_UV_0, uvs)
    .with_inserted_indices(Indices::U16(mesh.indices.clone()))
}

/// Creates the kinds' assets once, then gives every new slot an entity.
fn spawn_petal_entities(
    mut commands: Commands,
    storm: Option<Res<PetalStorm>>,
    mut assets: ResMut<PetalAssets>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Some(storm) = storm else {
        return;
    };
    let capacity = storm.capacity();
    if capacity <= assets.spawned {
        return;
    }
    if assets.meshes.is_empty() {
        for look in storm.kinds() {
            assets
                .meshes
                .push(meshes.add(petal_mesh(&PetalMesh::build(look.outline, look.aspect))));
            assets.materials.push(materials.add(StandardMaterial {
                base_color: look.color,
                perceptual_roughness: 0.7,
                reflectance: 0.3,
                double_sided: true,
                cull_mode: None::<Face>,
                ..StandardMaterial::default()
            }));
        }
    }
    let (mesh, material) = (assets.meshes[0].clone(), assets.materials[0].clone());
    let start = assets.spawned;
    let cast_shadows = assets.cast_shadows;
    let batch = (start..capacity).map(move |slot| {
        (
            PetalSlot { slot, kind: 0 },
            Mesh3d(mesh.clone()),
            MeshMaterial3d(material.clone()),
            Transform::from_scale(Vec3::ZERO),
            Visibility::Hidden,
        )
    });
    if cast_shadows {
        commands.spawn_batch(batch);
    } else {
        commands.spawn_batch(batch.map(|b| (b, NotShadowCaster)));
    }
    assets.spawned = capacity;
}

/// The transform of an instance record: its pose, its length as the scale, shrunk by its
/// fade; `None` for a hidden (free or faded) slot.
fn petal_transform(instance: &Instance) -> Option<Transform> {
    let t = instance.to_transform();
    let size = t.scale * t.fade;
    if size.is_nan() || size <= 0.0 {
        return None;
    }
    Some(Transform {
        translation: from_ff(t.translation),
        rotation: quat_from_ff(t.rotation),
        scale: Vec3::splat(size),
    })
}

/// Copies the field's instances into the petal entities (in parallel), touching only those
/// that changed, so resting petals cost no transform propagation or upload.
fn write_petal_transforms(
    storm: Option<Res<PetalStorm>>,
    assets: Res<PetalAssets>,
    mut petals: Query<(
        &mut PetalSlot,
        &mut Transform,
        &mut Visibility,
        &mut Mesh3d,
        &mut MeshMaterial3d<StandardMaterial>,
    )>,
) {
    let Some(field) = storm.as_ref().and_then(|s| s.field()) else {
        return;
    };
    let (instances, kinds) = (field.instances(), field.slot_kinds());
    petals.par_iter_mut().for_each(
        |(mut slot, mut transform, mut visibility, mut mesh, mut material)| {
            let (Some(instance), Some(&kind)) = (instances.get(slot.slot), kinds.get(slot.slot))
            else {
                return;
            };
            match petal_transform(instance) {
                Some(t) => {
                    if *transform != t {
                        *transform = t;
                    }
                    if *visibility != Visibility::Inherited {
                        *visibility = Visibility::Inherited;
                    }
                    if slot.kind != kind {
                        if let (Some(m), Some(mat)) = (
                            assets.meshes.get(kind as usize),
                            assets.materials.get(kind as usize),
                        ) {
                            mesh.0 = m.clone();
                            material.0 = mat.clone();
                            slot.kind = kind;
                        }
                    }
                }
                None => {
                    if *visibility != Visibility::Hidden {
                        *visibility = Visibility::Hidden;
                    }
                }
            }
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_slot_has_no_transform_and_a_fading_petal_shrinks() {
        assert_eq!(petal_transform(&Instance::default()), None);
        let half = Instance {
            position: [1.0, 2.0, 3.0],
            scale: 0.02,
            rotation: [0.0, 0.0, 0.0, 1.0],
            tint: [1.0, 0.5, 0.5, 0.5],
        };
        let t = petal_transform(&half).expect("visible");
        assert_eq!(t.translation, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(t.scale, Vec3::splat(0.01));
    }
}
