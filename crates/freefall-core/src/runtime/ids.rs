//! Typed indices of the runtime, each its own type so that one cannot be passed where
//! another count or index is meant (in `EmitterConfig::new(area, rate, budget, kind)` a
//! budget and a kind were both `usize` and swapped without a word). Today: the petal kind
//! of a [`super::MotionLibrary`].

use std::fmt;

/// Names a kind of a [`super::MotionLibrary`]: its index in
/// [`super::MotionLibrary::kinds`]. Ids come from the library
/// ([`super::MotionLibrary::add_kind`], [`super::MotionLibrary::add_synthesized`], or
/// [`super::MotionLibrary::DEMO_PETAL`] and [`super::MotionLibrary::DEMO_CONFETTI`] for the
/// demo library), never from a bare number, so a budget or a slot cannot stand in for one.
///
/// ```
/// use freefall_core::runtime::MotionLibrary;
/// let demo = MotionLibrary::demo(2, 1);
/// let kind = MotionLibrary::DEMO_CONFETTI;
/// assert_eq!(demo.kinds()[kind.index()].name, "confetti");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PetalKindId(usize);

/// Prints the bare index, as the error messages name a kind.
impl fmt::Display for PetalKindId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl PetalKindId {
    /// The kind's index in [`super::MotionLibrary::kinds`], from 0.
    pub const fn index(self) -> usize {
        self.0
    }

    /// The kind at `index` of a library's kinds; the library hands ids out, so this stays
    /// inside the crate.
    pub(crate) const fn new(index: usize) -> Self {
        PetalKindId(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_print_and_order_as_their_indices() {
        assert_eq!(PetalKindId::new(42).to_string(), "42");
        assert_eq!(format!("{:?}", PetalKindId::new(3)), "PetalKindId(3)");
        assert!(PetalKindId::new(1) > PetalKindId::new(0));
        assert_eq!(PetalKindId::new(7).index(), 7);
    }
}
