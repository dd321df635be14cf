//! Local wind sources as components: a blast, a dust devil or a moving body's wake at an
//! entity, following it ([`LocalWindSource`]); the storm blows them over its wind.

use std::collections::HashMap;
use std::sync::Arc;

use bevy::ecs::component::Component;
use bevy::ecs::entity::Entity;
use bevy::ecs::reflect::ReflectComponent;
use bevy::math::Vec3;
use bevy::reflect::Reflect;
use bevy::transform::components::Transform;
use freefall::core::wind::{DustDevil, LocalWind, MovingWake, RadialBlast, WindSource};

use crate::convert::to_ff;
use crate::error::StormError;

/// A local wind source at its entity (`docs/physics.md#local-sources`): its position follows
/// the entity's `GlobalTransform` every frame, and despawning the entity (or removing the
/// component) removes it. The storm's wind blows underneath (`Wind`), the sources add to it.
#[derive(Component, Clone, Copy, Debug, PartialEq, Reflect)]
#[reflect(Component)]
#[require(Transform)]
pub enum LocalWindSource {
    /// A radial outflow ([`RadialBlast`]) from the entity, blowing from the frame it is
    /// added (a jump landing, an explosion): peak volume flux `flux` m³/s, core radius
    /// `core_radius` m, decaying over `decay_time` s (may be infinite: a steady fan).
    RadialBlast {
        /// Peak volume flux Q₀, m³/s.
        flux: f32,
        /// Core radius, m.
        core_radius: f32,
        /// Decay time τ, s.
        decay_time: f32,
    },
    /// A vertical vortex with an updraft ([`DustDevil`]) standing on the entity.
    DustDevil {
        /// Circulation Γ, m²/s.
        circulation: f32,
        /// Core radius, m.
        core_radius: f32,
        /// Updraft in the core, m/s.
        updraft: f32,
        /// Height of the column, m.
        height: f32,
    },
    /// The wake of the entity moving through the air ([`MovingWake`]): its velocity is the
    /// entity's, from its motion between frames.
    MovingWake {
        /// The body's half width, m.
        half_width: f32,
        /// The body's length, m.
        length: f32,
        /// How far behind the wake reaches, m.
        reach: f32,
        /// Vertical wind as a share of the wake's speed (picks leaves up).
        lift: f32,
    },
}

/// A source the storm holds, with what moving it needs.
#[derive(Clone)]
pub(crate) enum Placed {
    Blast(Arc<RadialBlast>),
    Devil(Arc<DustDevil>),
    Wake(Arc<MovingWake>, Vec3),
}

impl LocalWindSource {
    /// The core source at `at` (world, m), triggered at field time `time` for a blast.
    pub(crate) fn place(&self, at: Vec3, time: f64) -> Result<Placed, StormError> {
        let p = to_ff(at);
        Ok(match *self {
            LocalWindSource::RadialBlast {
                flux,
                core_radius,
                decay_time,
            } => {
                let blast = Arc::new(RadialBlast::new(p, flux, core_radius, decay_time)?);
                blast.trigger(time)?;
                Placed::Blast(blast)
            }
            LocalWindSource::DustDevil {
                circulation,
                core_radius,
                updraft,
                height,
            } => Placed::Devil(Arc::new(DustDevil::new(
                p,
                circulation,
                core_radius,
                updraft,
                height,
            )?)),
            LocalWindSource::MovingWake {
                half_width,
                length,
                reach,
                lift,
            } => Placed::Wake(
                Arc::new(MovingWake::new(
                    p,
                    freefall::core::glam::Vec3::ZERO,
                    half_width,
                    length,
                    reach,
                    lift,
                )?),
                at,
            ),
        })
    }
}

impl Placed {
    /// Moves the source to `at`, `dt` seconds after its last position (a wake takes its
    /// velocity from the move).
    ///
    /// # Errors
    /// [`StormError::Wind`] (and the source stays where it was) for a position off the
    /// world, or a wake moved so fast its wind would pass the core's speed bound.
    pub(crate) fn follow(&mut self, at: Vec3, dt: f32) -> Result<(), StormError> {
        match self {
            Placed::Blast(b) => b.set_position(to_ff(at))?,
            Placed::Devil(d) => d.set_position(to_ff(at))?,
            Placed::Wake(w, last) => {
                w.set_position(to_ff(at))?;
                if dt > 0.0 {
                    w.set_velocity(to_ff((at - *last) / dt))?;
                }
                *last = at;
            }
        }
        Ok(())
    }
}

/// `base` with every source of `placed` blowing over it (in entity order, so the sum is the
/// same whatever order they were added in).
pub(crate) fn combine(
    base: &Arc<dyn WindSource>,
    placed: &HashMap<Entity, Placed>,
) -> Arc<dyn WindSource> {
    if placed.is_empty() {
        return base.clone();
    }
    let mut entities: Vec<&Entity> = placed.keys().collect();
    entities.sort();
    let mut wind = LocalWind::new(base.clone());
    for e in entities {
        wind = match &placed[e] {
            Placed::Blast(b) => wind.with(b.clone()),
            Placed::Devil(d) => wind.with(d.clone()),
            Placed::Wake(w, _) => wind.with(w.clone()),
        };
    }
    Arc::new(wind)
}
