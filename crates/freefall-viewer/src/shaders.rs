//! WGSL sources of the scene passes, each prefixed with the shared uniform block
//! (`shaders/scene.wgsl`), and their naga validation test (no GPU needed).

/// The shared uniform block and fog helper every scene shader uses.
const SCENE_COMMON: &str = include_str!("shaders/scene.wgsl");

/// One scene shader's name and its WGSL body (without the shared block).
#[derive(Clone, Copy, Debug)]
pub struct ShaderSource {
    /// Label for wgpu and error messages.
    pub name: &'static str,
    /// The shader file's own text.
    pub body: &'static str,
}

impl ShaderSource {
    /// The complete WGSL: shared block followed by the body.
    pub fn wgsl(&self) -> String {
        format!("{SCENE_COMMON}\n{}", self.body)
    }
}

/// Instanced petals.
pub const PETAL: ShaderSource = ShaderSource {
    name: "petal",
    body: include_str!("shaders/petal.wgsl"),
};
/// Sky gradient.
pub const SKY: ShaderSource = ShaderSource {
    name: "sky",
    body: include_str!("shaders/sky.wgsl"),
};
/// Ground plane.
pub const GROUND: ShaderSource = ShaderSource {
    name: "ground",
    body: include_str!("shaders/ground.wgsl"),
};
/// Hills and colliders (lit triangle meshes).
pub const WORLD: ShaderSource = ShaderSource {
    name: "world",
    body: include_str!("shaders/world.wgsl"),
};
/// Trails and wind arrows.
pub const LINES: ShaderSource = ShaderSource {
    name: "lines",
    body: include_str!("shaders/lines.wgsl"),
};

/// Every scene shader.
pub const ALL: [ShaderSource; 5] = [PETAL, SKY, GROUND, WORLD, LINES];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shader_parses_and_validates_with_naga() {
        for shader in ALL {
            let module = naga::front::wgsl::parse_str(&shader.wgsl()).unwrap_or_else(|e| {
                panic!("{}: {}", shader.name, e.emit_to_string(&shader.wgsl()))
            });
            let mut validator = naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::default(),
            );
            validator
                .validate(&module)
                .unwrap_or_else(|e| panic!("{}: {e:?}", shader.name));
            let entries: Vec<_> = module
                .entry_points
                .iter()
                .map(|e| e.name.as_str())
                .collect();
            assert!(
                entries.contains(&"vs_main") && entries.contains(&"fs_main"),
                "{entries:?}"
            );
        }
    }

    #[test]
    fn uniform_block_matches_the_rust_layout() {
        let module = naga::front::wgsl::parse_str(&SKY.wgsl()).unwrap();
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Scene"))
            .expect("Scene struct");
        let size = ty.inner.size(module.to_ctx());
        assert_eq!(
            size as usize,
            std::mem::size_of::<crate::scene_renderer::SceneUniforms>()
        );
    }
}
