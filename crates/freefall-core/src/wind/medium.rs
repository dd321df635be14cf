//! Wind per fluid: the air's wind must not carry a coin falling in water.
//!
//! [`FluidWind`] holds one [`WindSource`] per [`Medium`]: the air's wind (e.g. a gusty
//! spectral field with local sources) and the water's current (still by default). A caller
//! that steps objects in several fluids picks, per object, the source of the medium its
//! fluid belongs to ([`Medium::of`]) and samples it for the objects in that medium only.

use std::sync::Arc;

use glam::Vec3;

use super::source::{StillAir, WindSource};
use super::wind_sample::WindSample;
use crate::body::Fluid;

/// The kind of fluid a wind source blows in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Medium {
    /// A gas: air.
    #[default]
    Air,
    /// A liquid: water.
    Water,
}

impl Medium {
    /// Densities at or above this (kg/m³) are liquids. Gases at ordinary pressures lie far
    /// below it (air 1.2, even SF₆ 6), liquids far above (light oils ≈ 700, water ≈ 1000).
    pub const LIQUID_DENSITY: f64 = 100.0;

    /// The medium of `fluid`, by its density ([`Medium::LIQUID_DENSITY`]). A non-finite
    /// density counts as air ([`Fluid::new`] refuses those anyway).
    pub fn of(fluid: &Fluid) -> Medium {
        if fluid.density >= Self::LIQUID_DENSITY {
            Medium::Water
        } else {
            Medium::Air
        }
    }
}

/// One wind source per medium: the air's wind and the water's current. Cloning shares the
/// sources (they are behind `Arc`s), as a [`crate::runtime::PetalField`] snapshot does.
#[derive(Clone)]
pub struct FluidWind {
    air: Arc<dyn WindSource>,
    water: Arc<dyn WindSource>,
}

impl FluidWind {
    /// `air` blows in air; water is still.
    pub fn new(air: impl WindSource + 'static) -> Self {
        FluidWind {
            air: Arc::new(air),
            water: Arc::new(StillAir),
        }
    }

    /// Replaces the water's current (e.g. a [`super::UniformWind`] as a steady stream).
    pub fn with_water(mut self, current: impl WindSource + 'static) -> Self {
        self.water = Arc::new(current);
        self
    }

    /// Replaces the air's wind.
    pub fn set_air(&mut self, wind: impl WindSource + 'static) {
        self.air = Arc::new(wind);
    }

    /// Replaces the air's wind with a shared one.
    pub fn set_shared_air(&mut self, wind: Arc<dyn WindSource>) {
        self.air = wind;
    }

    /// Replaces the water's current with a shared one.
    pub fn set_shared_water(&mut self, current: Arc<dyn WindSource>) {
        self.water = current;
    }

    /// The air's wind, shared.
    pub fn air(&self) -> &Arc<dyn WindSource> {
        &self.air
    }

    /// The water's current, shared.
    pub fn water(&self) -> &Arc<dyn WindSource> {
        &self.water
    }

    /// Replaces the water's current.
    pub fn set_water(&mut self, current: impl WindSource + 'static) {
        self.water = Arc::new(current);
    }

    /// The source that blows in `medium`.
    pub fn get(&self, medium: Medium) -> &dyn WindSource {
        match medium {
            Medium::Air => &*self.air,
            Medium::Water => &*self.water,
        }
    }

    /// Samples the source of `medium` ([`WindSource::sample`]'s contract).
    pub fn sample(&self, medium: Medium, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        self.get(medium).sample(positions, time, out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::source::UniformWind;
    use super::*;

    #[test]
    fn each_fluid_gets_its_own_wind() {
        assert_eq!(Medium::of(&Fluid::AIR_20C), Medium::Air);
        assert_eq!(Medium::of(&Fluid::WATER_20C), Medium::Water);
        assert_eq!(Medium::of(&Fluid::WATER_25C), Medium::Water);
        let air = UniformWind {
            velocity: Vec3::new(5.0, 0.0, 0.0),
        };
        let fw = FluidWind::new(air);
        let ps = [Vec3::new(0.0, 1.0, 0.0); 2];
        let mut out = [WindSample::default(); 2];
        // A coin in water is not carried by the air's wind.
        fw.sample(Medium::of(&Fluid::WATER_25C), &ps, 1.0, &mut out);
        assert!(out.iter().all(|s| *s == WindSample::default()));
        fw.sample(Medium::Air, &ps, 1.0, &mut out);
        assert!(out.iter().all(|s| s.velocity == air.velocity));
        let current = UniformWind {
            velocity: Vec3::new(0.0, 0.0, 0.2),
        };
        let fw = fw.with_water(current);
        fw.sample(Medium::Water, &ps, 1.0, &mut out);
        assert!(out.iter().all(|s| s.velocity == current.velocity));
    }
}
