//! The name a field gives each of its colliders.

/// Names a collider of a [`crate::runtime::PetalField`] (from
/// [`crate::runtime::PetalField::add_collider`]) until it is
/// removed. Handles are never reused within a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ColliderHandle(u64);

impl ColliderHandle {
    /// The handle of a field's `count`-th collider (counted from 0 over its lifetime).
    pub(crate) const fn from_count(count: u64) -> Self {
        ColliderHandle(count)
    }
}
