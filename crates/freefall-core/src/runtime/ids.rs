//! Typed indices of the runtime, each its own type so that one cannot be passed where
//! another count or index is meant (in `EmitterConfig::new(area, rate, budget, kind)` a
//! budget and a kind were both `usize` and swapped without a word): a petal kind of a
//! [`super::MotionLibrary`], an emitter and a slot of a [`super::PetalField`].

use std::fmt;

/// Defines an index newtype: the derives every id shares, its `index()` and a `Display`
/// that prints the bare index (as the error messages name it).
macro_rules! index_id {
    ($(#[$doc:meta])* $name:ident, $what:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(usize);

        impl $name {
            #[doc = concat!("The ", $what, "'s index, from 0.")]
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Display::fmt(&self.0, f)
            }
        }
    };
}

index_id!(
    /// Names a kind of a [`super::MotionLibrary`]: its index in
    /// [`super::MotionLibrary::kinds`]. Ids come from the library
    /// ([`super::MotionLibrary::add_kind`], [`super::MotionLibrary::add_synthesized`], or
    /// [`super::MotionLibrary::DEMO_PETAL`] and [`super::MotionLibrary::DEMO_CONFETTI`] for
    /// the demo library) or, for kinds kept by position, [`PetalKindId::new`]; a budget or a
    /// slot cannot stand in for one.
    ///
    /// ```
    /// use freefall_core::runtime::MotionLibrary;
    /// let demo = MotionLibrary::demo(2, 1);
    /// let kind = MotionLibrary::DEMO_CONFETTI;
    /// assert_eq!(demo.kinds()[kind.index()].name, "confetti");
    /// ```
    PetalKindId,
    "kind"
);

index_id!(
    /// Names an emitter of a [`super::PetalField`]: its index, in the order of
    /// [`super::FieldConfig::emitters`] and then of [`super::PetalField::add_emitter`]
    /// (which returns it). Removing an emitter shifts the ones after it down by one.
    EmitterId,
    "emitter"
);

index_id!(
    /// Names a slot of a [`super::PetalField`]: its index in
    /// [`super::PetalField::instances`] and [`super::PetalField::slot_kinds`], in
    /// `0..capacity()`. Each emitter owns a contiguous range of slot indices
    /// ([`super::PetalField::emitter_slots`]).
    SlotId,
    "slot"
);

impl PetalKindId {
    /// The kind at `index` of a library's kinds (the `index`-th added), for code that
    /// keeps kinds by position, e.g. a scene file. The library and the field check the id
    /// where it is used ([`super::RuntimeError::UnknownKind`] past the last kind); keeping
    /// the id `add_kind` returned is the usual way.
    pub const fn new(index: usize) -> Self {
        PetalKindId(index)
    }
}

impl EmitterId {
    /// The emitter at `index`: `FieldConfig::emitters[index]` for the emitters a field was
    /// built with. The field checks the id where it is used
    /// ([`super::RuntimeError::UnknownEmitter`] past the last emitter).
    pub const fn new(index: usize) -> Self {
        EmitterId(index)
    }
}

impl SlotId {
    /// The slot at `index`, e.g. of the instance `field.instances()[index]` or of an index
    /// in [`super::PetalField::emitter_slots`]. The field checks the id where it is used
    /// ([`super::RuntimeError::UnknownSlot`] at or past its capacity).
    pub const fn new(index: usize) -> Self {
        SlotId(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_print_and_order_as_their_indices() {
        assert_eq!(SlotId::new(42).to_string(), "42");
        assert_eq!(format!("{:?}", EmitterId::new(3)), "EmitterId(3)");
        assert!(PetalKindId::new(1) > PetalKindId::new(0));
        assert_eq!(SlotId::new(7).index(), 7);
    }
}
