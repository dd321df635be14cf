//! The lifecycle phase of a slot, one byte per slot.

/// Lifecycle phase of a slot: one byte per slot in its own stream, which the cold code
/// scans and the fast kernel reads four slots at a time ([`super::lanes::phase_lanes`]).
///
/// The public [`crate::runtime::Phase`] is this without [`Life::Lifted`], a state no one
/// outside a sub-step sees.
#[repr(u8)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum Life {
    /// Free slot, invisible, waiting for its emitter.
    #[default]
    Free = 0,
    /// Airborne: plays its motion, carried by the wind.
    Falling = 1,
    /// Landed, lying flat at full opacity.
    Resting = 2,
    /// Fading out (after resting, or after `max_flight_time` in the air). `Resting` with
    /// its lowest bit set, which [`super::lanes::settled_lanes`] relies on.
    Fading = 3,
    /// Picked up by the wind in this sub-step (its hold carries the lift velocity): the
    /// field turns it into `Falling` with a kick right after the kernel, so no one outside
    /// the sub-step sees it.
    Lifted = 4,
}
