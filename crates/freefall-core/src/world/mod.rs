//! The world around the petals: the ground they land on and the colliders they rest on or
//! slide off.
//!
//! - [`Ground`]: height and surface normal at horizontal positions (batched), with the
//!   built-ins [`FlatGround`] (a level ground at any height), [`SlopedGround`] (a tilted
//!   plane) and [`Heightfield`] (a bilinear grid of heights).
//! - [`Collider`]: a sphere, capsule or oriented box, and [`Contact`], the nearest point of
//!   its surface to a point inside it.
//!
//! Frame: world, right-handed, y up, metres. A leaf module: nothing here imports the
//! runtime; [`crate::runtime::PetalField`] holds a ground and colliders and calls these.
//! The contact rules (landing, resting, sliding) are in `docs/physics.md`, section
//! "Ground and colliders".
//!
//! ```
//! use freefall_core::glam::{Vec2, Vec3};
//! use freefall_core::world::{Collider, Ground, Heightfield};
//! // A 3 × 2 grid of heights, 1 m apart, its corner at x = 0, z = 0.
//! let hills = Heightfield::new(Vec2::ZERO, 1.0, 3, 2, &[0.0, 1.0, 0.0, 0.0, 1.0, 2.0])?;
//! assert_eq!(hills.height(Vec2::new(0.5, 0.0)), 0.5); // halfway up the first cell
//! let table = Collider::cuboid(Vec3::new(0.0, 0.5, 0.0), Vec3::new(1.0, 0.05, 0.5));
//! let contact = table.contact(Vec3::new(0.2, 0.54, 0.0)).expect("inside the top");
//! assert!((contact.point.y - 0.55).abs() < 1e-6 && contact.normal == Vec3::Y);
//! # Ok::<(), freefall_core::world::WorldError>(())
//! ```

mod collider;
mod error;
mod ground;
mod heightfield;

pub use collider::{Collider, Contact};
pub use error::WorldError;
pub use ground::{FlatGround, Ground, SlopedGround};
pub use heightfield::Heightfield;
