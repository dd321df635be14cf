//! The plugin's error type.

use freefall::core::runtime::RuntimeError;
use freefall::core::synthesis::SynthesisError;
use freefall::core::wind::WindError;
use freefall::core::world::WorldError;
use freefall::core::InvalidParameter;

/// What can go wrong building or driving a [`crate::PetalStorm`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StormError {
    /// The runtime refused a configuration, a burst or a kill.
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
    /// A wind configuration could not be built.
    #[error(transparent)]
    Wind(#[from] WindError),
    /// A ground or collider shape is invalid (a heightfield of the wrong size, a height
    /// that is not finite, a radius ≤ 0).
    #[error(transparent)]
    World(#[from] WorldError),
    /// A petal kind's falls could not be synthesized.
    #[error(transparent)]
    Synthesis(#[from] SynthesisError),
    /// A value given in Bevy's types was out of range (the core's one shape and message).
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    /// A [`crate::BurstPetals`] named an entity that has no registered [`crate::PetalEmitter`].
    #[error("entity {0} is not a petal emitter of the storm")]
    UnknownEmitter(bevy::ecs::entity::Entity),
    /// The storm has no field yet: no [`crate::PetalEmitter`] has been spawned.
    #[error("the storm has no emitter yet")]
    NoField,
}
