//! How a petal kind's surface looks: its texture and the PBR parameters both rendering
//! modes draw it with.

use bevy::asset::Handle;
use bevy::color::LinearRgba;
use bevy::image::Image;
use freefall::core::InvalidParameter;

use crate::error::StormError;

/// The surface of a petal kind ([`crate::PetalKindSpec::look`]), drawn the same in both
/// [`crate::PetalRendering`]s: with `Entities` it becomes the kind's `StandardMaterial`,
/// with `Instanced` the instanced shader's per-kind parameters. The default is the plugin's
/// plain look: the kind's colour, no texture, perceptual roughness 0.7, reflectance 0.3,
/// not metallic, not glowing.
///
/// Petals are thin sheets seen from both sides, so they are always drawn double-sided and
/// opaque (no alpha blending: thousands of overlapping translucent petals would need
/// sorting every frame, which the instanced draw does not do); a fading petal shrinks
/// instead of turning transparent.
///
/// ```
/// use bevy::prelude::*;
/// use freefall_bevy::freefall::core::synthesis::Preset;
/// use freefall_bevy::{PetalKindSpec, PetalLook};
///
/// // A glossy, faintly glowing petal with a texture of its veins (any `Handle<Image>`, e.g.
/// // from `asset_server.load("camellia.png")`; here the default handle).
/// let spec = PetalKindSpec {
///     look: PetalLook {
///         base_color_texture: Some(Handle::default()),
///         perceptual_roughness: 0.35,
///         emissive: LinearRgba::rgb(0.05, 0.0, 0.01),
///         ..PetalLook::default()
///     },
///     ..PetalKindSpec::new(Preset::petal(), Color::srgb(0.8, 0.1, 0.2))
/// };
/// assert_eq!(spec.look.metallic, 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PetalLook {
    /// A texture multiplied into the kind's colour, over the petal mesh's UVs (u along the
    /// petal's length, v across its width, the whole 0..1 square mapped onto its outline);
    /// `None`: the colour alone. Until the image is loaded the petals are drawn without it.
    pub base_color_texture: Option<Handle<Image>>,
    /// Perceptual roughness, 0 (mirror) to 1 (matte).
    pub perceptual_roughness: f32,
    /// Metallic, 0 (dielectric, every petal and leaf) to 1.
    pub metallic: f32,
    /// Specular reflectance of a dielectric, 0 to 1 (0.5 is 4 %).
    pub reflectance: f32,
    /// Light the petal emits, linear RGB (each ≥ 0; alpha unused), as `StandardMaterial`'s
    /// `emissive`.
    pub emissive: LinearRgba,
}

impl Default for PetalLook {
    /// The plugin's plain look: roughness 0.7, reflectance 0.3, no texture, metal or glow.
    fn default() -> Self {
        PetalLook {
            base_color_texture: None,
            perceptual_roughness: 0.7,
            metallic: 0.0,
            reflectance: 0.3,
            emissive: LinearRgba::BLACK,
        }
    }
}

impl PetalLook {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`StormError::InvalidParameter`] for a roughness, metallic or reflectance outside
    /// 0..=1, or an emissive channel that is not finite and ≥ 0.
    pub(crate) fn check(&self) -> Result<(), StormError> {
        for (name, value) in [
            ("perceptual_roughness", self.perceptual_roughness),
            ("metallic", self.metallic),
            ("reflectance", self.reflectance),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(StormError::from(InvalidParameter::new(
                    name,
                    value,
                    "between 0 and 1",
                )));
            }
        }
        let e = self.emissive;
        if let Some(&bad) = [e.red, e.green, e.blue]
            .iter()
            .find(|c| !(c.is_finite() && **c >= 0.0))
        {
            return Err(StormError::from(InvalidParameter::new(
                "emissive",
                bad,
                "finite channels >= 0",
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_look_is_valid_and_out_of_range_parameters_are_refused() {
        assert!(PetalLook::default().check().is_ok());
        let refused = |look: PetalLook| match look.check() {
            Err(StormError::InvalidParameter(p)) => p.name,
            other => panic!("{other:?}"),
        };
        let plain = PetalLook::default;
        assert_eq!(
            refused(PetalLook {
                perceptual_roughness: 1.5,
                ..plain()
            }),
            "perceptual_roughness"
        );
        assert_eq!(
            refused(PetalLook {
                metallic: f32::NAN,
                ..plain()
            }),
            "metallic"
        );
        assert_eq!(
            refused(PetalLook {
                reflectance: -0.1,
                ..plain()
            }),
            "reflectance"
        );
        assert_eq!(
            refused(PetalLook {
                emissive: LinearRgba::rgb(0.0, f32::INFINITY, 0.0),
                ..plain()
            }),
            "emissive"
        );
    }
}
