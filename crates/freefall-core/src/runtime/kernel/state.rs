//! The per-petal hot state, stored a lane group of petals to a [`Quad`]: one array of
//! [`LANES`] per quantity (an array of structures of arrays), so the fast kernel loads each
//! quantity of a group with one aligned load into a lane register, with no transposes, and
//! the whole state is one stream for the hardware prefetcher and one slice to split among
//! threads. An airborne petal's hot state is 64 bytes (a quarter of a 256-byte quad) plus
//! its one-byte phase (its own array, which the cold code scans) and its 48-byte
//! `Instance`.
//!
//! [`Cursor`], [`Placement`] and [`WindHold`] are a petal's quantities as plain values:
//! what the scalar kernel, the spawning, the contact rules and the other cold code read and
//! write, one petal at a time, through [`Petals`] or [`Quad`]'s lane accessors.

use glam::{Quat, Vec3};

use super::lanes::LANES;
use super::pose::yaw_rotate_xz;
use crate::runtime::instance::Instance;

/// Where a petal is in its motion: 16 bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Cursor {
    /// Motion (clip) index in the library.
    pub(crate) clip: u32,
    /// Local time in the clip, seconds, in [0, duration).
    pub(crate) t: f32,
    /// Playback rate, 1/√s for size factor s (Froude similarity, see `PetalField`).
    pub(crate) rate: f32,
    /// Size factor s relative to the kind's reference body.
    pub(crate) size: f32,
}

/// The petal's frame and clock: 24 bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Placement {
    /// World position of the clip's offset zero, metres: the release point, moved by the
    /// clip's net displacement at each loop of the clip and by ∫ u dt, the wind's carry.
    pub(crate) base: Vec3,
    /// sin(ψ/2) of the yaw ψ about +y.
    pub(crate) yaw_sin_half: f32,
    /// cos(ψ/2) of the yaw ψ about +y.
    pub(crate) yaw_cos_half: f32,
    /// Seconds since the petal's current phase began.
    pub(crate) timer: f32,
}

impl Placement {
    /// The yaw as a quaternion about +y.
    #[inline]
    pub(crate) fn yaw(&self) -> Quat {
        Quat::from_xyzw(0.0, self.yaw_sin_half, 0.0, self.yaw_cos_half)
    }

    /// Rotates a vector by the yaw (cheaper than a general quaternion rotation).
    #[inline]
    pub(crate) fn yaw_rotate(&self, v: Vec3) -> Vec3 {
        let (x, z) = yaw_rotate_xz(self.yaw_sin_half, self.yaw_cos_half, v.x, v.z);
        Vec3::new(x, v.y, z)
    }
}

/// The wind a petal holds between refreshes: 24 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct WindHold {
    /// Wind velocity it is carried with, m/s.
    pub(crate) velocity: Vec3,
    /// Orientation perturbation of eq 5.11 as `[x, z, w]` (a tilt about a horizontal axis
    /// has no y component, see `tilt::gust_tilt`); w = +0.0 marks a stale hold
    /// ([`super::lanes::is_stale`]).
    pub(crate) tilt: [f32; 3],
}

impl WindHold {
    /// A hold that forces a wind sample at the next sub-step.
    pub(crate) const STALE: WindHold = WindHold {
        velocity: Vec3::ZERO,
        tilt: [0.0; 3],
    };

    /// Whether this hold must be refreshed before use ([`super::lanes::is_stale`]).
    #[inline]
    pub(crate) fn is_stale(&self) -> bool {
        super::lanes::is_stale(self.tilt[2])
    }
}

impl Default for WindHold {
    fn default() -> Self {
        WindHold::STALE
    }
}

/// The hot state of four consecutive slots (4k … 4k + 3): one array of four per field,
/// lane j for slot 4k + j. 256 bytes, four cache lines, 16-byte aligned so each quantity
/// of the group loads as one lane register. All zeros is four free slots with stale holds
/// (`Cursor`, `Placement` and `WindHold::STALE` are all zeros).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct Quad {
    /// [`Cursor::clip`].
    pub(crate) clip: [u32; LANES],
    /// [`Cursor::t`].
    pub(crate) t: [f32; LANES],
    /// [`Cursor::rate`].
    pub(crate) rate: [f32; LANES],
    /// [`Cursor::size`].
    pub(crate) size: [f32; LANES],
    /// [`Placement::base`], x, y and z.
    pub(crate) base: [[f32; LANES]; 3],
    /// [`Placement::yaw_sin_half`].
    pub(crate) yaw_sin_half: [f32; LANES],
    /// [`Placement::yaw_cos_half`].
    pub(crate) yaw_cos_half: [f32; LANES],
    /// [`Placement::timer`].
    pub(crate) timer: [f32; LANES],
    /// [`WindHold::velocity`], x, y and z.
    pub(crate) wind: [[f32; LANES]; 3],
    /// [`WindHold::tilt`]: x, z and w.
    pub(crate) tilt: [[f32; LANES]; 3],
}

const _: () = assert!(std::mem::size_of::<Quad>() == 256);

impl Quad {
    /// Lane `j`'s cursor.
    #[inline]
    pub(crate) fn cursor(&self, j: usize) -> Cursor {
        Cursor {
            clip: self.clip[j],
            t: self.t[j],
            rate: self.rate[j],
            size: self.size[j],
        }
    }

    /// Sets lane `j`'s cursor.
    #[inline]
    pub(crate) fn set_cursor(&mut self, j: usize, c: &Cursor) {
        self.clip[j] = c.clip;
        self.t[j] = c.t;
        self.rate[j] = c.rate;
        self.size[j] = c.size;
    }

    /// Lane `j`'s placement.
    #[inline]
    pub(crate) fn placement(&self, j: usize) -> Placement {
        Placement {
            base: Vec3::new(self.base[0][j], self.base[1][j], self.base[2][j]),
            yaw_sin_half: self.yaw_sin_half[j],
            yaw_cos_half: self.yaw_cos_half[j],
            timer: self.timer[j],
        }
    }

    /// Sets lane `j`'s placement.
    #[inline]
    pub(crate) fn set_placement(&mut self, j: usize, p: &Placement) {
        (self.base[0][j], self.base[1][j], self.base[2][j]) = (p.base.x, p.base.y, p.base.z);
        self.yaw_sin_half[j] = p.yaw_sin_half;
        self.yaw_cos_half[j] = p.yaw_cos_half;
        self.timer[j] = p.timer;
    }

    /// Lane `j`'s wind hold.
    #[inline]
    pub(crate) fn hold(&self, j: usize) -> WindHold {
        WindHold {
            velocity: Vec3::new(self.wind[0][j], self.wind[1][j], self.wind[2][j]),
            tilt: [self.tilt[0][j], self.tilt[1][j], self.tilt[2][j]],
        }
    }

    /// Sets lane `j`'s wind hold.
    #[inline]
    pub(crate) fn set_hold(&mut self, j: usize, h: &WindHold) {
        let v = h.velocity;
        (self.wind[0][j], self.wind[1][j], self.wind[2][j]) = (v.x, v.y, v.z);
        (self.tilt[0][j], self.tilt[1][j], self.tilt[2][j]) = (h.tilt[0], h.tilt[1], h.tilt[2]);
    }

    /// Copies lane `from` of `src` into lane `to` of `self`.
    fn copy_lane(&mut self, to: usize, src: &Quad, from: usize) {
        self.set_cursor(to, &src.cursor(from));
        self.set_placement(to, &src.placement(from));
        self.set_hold(to, &src.hold(from));
    }
}

/// The hot state of every slot, four to a [`Quad`] (the last one padded with free lanes):
/// slot i is lane i % 4 of quad i / 4. Cold code reads and writes one petal's fields as
/// values ([`Cursor`], [`Placement`], [`WindHold`]); the kernel works on whole quads.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Petals {
    quads: Vec<Quad>,
}

impl Petals {
    /// Number of quads for `n` slots.
    fn quads_for(n: usize) -> usize {
        n.div_ceil(LANES)
    }

    /// State for `n` free slots, or `None` if the memory is not there.
    pub(crate) fn try_new(n: usize) -> Option<Self> {
        let mut quads = Vec::new();
        quads.try_reserve_exact(Self::quads_for(n)).ok()?;
        quads.resize(Self::quads_for(n), Quad::default());
        Some(Petals { quads })
    }

    /// Every slot free again.
    pub(crate) fn clear(&mut self) {
        self.quads.fill(Quad::default());
    }

    /// The quads, for the kernel.
    pub(crate) fn quads_mut(&mut self) -> &mut [Quad] {
        &mut self.quads
    }

    /// Slot `i`'s cursor.
    #[inline]
    pub(crate) fn cursor(&self, i: usize) -> Cursor {
        self.quads[i / LANES].cursor(i % LANES)
    }

    /// Sets slot `i`'s cursor.
    pub(crate) fn set_cursor(&mut self, i: usize, c: &Cursor) {
        self.quads[i / LANES].set_cursor(i % LANES, c);
    }

    /// Slot `i`'s placement.
    #[inline]
    pub(crate) fn placement(&self, i: usize) -> Placement {
        self.quads[i / LANES].placement(i % LANES)
    }

    /// Sets slot `i`'s placement.
    pub(crate) fn set_placement(&mut self, i: usize, p: &Placement) {
        self.quads[i / LANES].set_placement(i % LANES, p);
    }

    /// Changes slot `i`'s placement with `f`.
    pub(crate) fn update_placement(&mut self, i: usize, f: impl FnOnce(&mut Placement)) {
        let mut p = self.placement(i);
        f(&mut p);
        self.set_placement(i, &p);
    }

    /// Slot `i`'s wind hold.
    pub(crate) fn hold(&self, i: usize) -> WindHold {
        self.quads[i / LANES].hold(i % LANES)
    }

    /// Sets slot `i`'s wind hold.
    pub(crate) fn set_hold(&mut self, i: usize, h: &WindHold) {
        self.quads[i / LANES].set_hold(i % LANES, h);
    }

    /// Quads allocated (tests of constant memory).
    #[cfg(test)]
    pub(crate) fn allocated_quads(&self) -> usize {
        self.quads.capacity()
    }

    /// Removes the `n` slots from `at` of the `len` there are: the later ones move down by
    /// `n`, and the quads no longer needed are dropped.
    pub(crate) fn remove(&mut self, len: usize, at: usize, n: usize) {
        for from in at + n..len {
            let to = from - n;
            let src = self.quads[from / LANES];
            self.quads[to / LANES].copy_lane(to % LANES, &src, from % LANES);
        }
        let left = len - n;
        self.quads.truncate(Self::quads_for(left));
        // The unused lanes of the last quad are free, as after `try_new`.
        let free = Quad::default();
        for i in left..Self::quads_for(left) * LANES {
            self.quads[i / LANES].copy_lane(i % LANES, &free, 0);
        }
    }

    /// Inserts `extra` free slots before slot `at` of the `len` there are. The memory is
    /// reserved first: on failure the state is as it was.
    pub(crate) fn try_insert(&mut self, len: usize, at: usize, extra: usize) -> Option<()> {
        let quads = Self::quads_for(len + extra);
        self.quads
            .try_reserve_exact(quads.saturating_sub(self.quads.len()))
            .ok()?;
        self.quads.resize(quads, Quad::default());
        // Move slots at.. up by `extra`, last first, then free the gap.
        for i in (at..len).rev() {
            let (to, from) = (i + extra, i);
            let src = self.quads[from / LANES];
            self.quads[to / LANES].copy_lane(to % LANES, &src, from % LANES);
        }
        let free = Quad::default();
        for i in at..at + extra {
            self.quads[i / LANES].copy_lane(i % LANES, &free, 0);
        }
        Some(())
    }
}

/// The instance a free slot shows: zero size, fully transparent.
pub(crate) const HIDDEN: Instance = Instance {
    position: [0.0; 3],
    scale: 0.0,
    rotation: [0.0, 0.0, 0.0, 1.0],
    tint: [0.0; 4],
};

#[cfg(test)]
mod tests {
    use super::*;

    /// A distinct cursor, placement and hold for slot label `k`.
    fn petal(k: u32) -> (Cursor, Placement, WindHold) {
        let f = k as f32;
        (
            Cursor {
                clip: k,
                t: f + 0.25,
                rate: f + 0.5,
                size: f + 0.75,
            },
            Placement {
                base: Vec3::new(f, -f, 2.0 * f),
                yaw_sin_half: f + 0.1,
                yaw_cos_half: f + 0.2,
                timer: f + 0.3,
            },
            WindHold {
                velocity: Vec3::new(3.0 * f, f - 1.0, 0.5),
                tilt: [f, f + 1.0, f + 2.0],
            },
        )
    }

    #[test]
    fn inserting_slots_moves_every_field_of_the_slots_after() {
        // Every split of 4 and not of 4: at and extra from 0 to 6 in a field of 7.
        for at in 0..=7 {
            for extra in 0..=6 {
                let len = 7;
                let mut petals = Petals::try_new(len).unwrap();
                for i in 0..len {
                    let (c, p, h) = petal(i as u32 + 1);
                    petals.set_cursor(i, &c);
                    petals.set_placement(i, &p);
                    petals.set_hold(i, &h);
                }
                petals.try_insert(len, at, extra).unwrap();
                for i in 0..len + extra {
                    let got = (petals.cursor(i), petals.placement(i), petals.hold(i));
                    let expect = if i < at {
                        petal(i as u32 + 1)
                    } else if i < at + extra {
                        (Cursor::default(), Placement::default(), WindHold::STALE)
                    } else {
                        petal((i - extra) as u32 + 1)
                    };
                    assert_eq!(got, expect, "at {at} extra {extra} slot {i}");
                }
            }
        }
    }

    #[test]
    fn yaw_rotate_matches_quaternion_rotation() {
        for k in 0..16 {
            let psi = k as f32 * 0.7 - 3.0;
            let (s, c) = (0.5 * psi).sin_cos();
            let p = Placement {
                yaw_sin_half: s,
                yaw_cos_half: c,
                ..Default::default()
            };
            let v = Vec3::new(0.3, -1.2, 2.0);
            let expect = Quat::from_rotation_y(psi) * v;
            assert!((p.yaw_rotate(v) - expect).length() < 1e-5);
            // Same rotation: equal up to sign (acos-based angle_between is too coarse in f32).
            assert!(p.yaw().dot(Quat::from_rotation_y(psi)).abs() > 1.0 - 1e-6);
        }
    }
}
