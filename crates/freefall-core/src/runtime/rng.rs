//! Counter-based random numbers for spawning: every draw is a pure function of
//! (field seed, petal index, spawn count, draw number), so results never depend on thread
//! order, chunking or how many other petals spawned first.
//!
//! The mixer is SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom
//! number generators", OOPSLA 2014), applied to a key built from the counters. It is used
//! only at spawn time; the per-frame kernel draws no random numbers at all.

/// SplitMix64 finaliser: a bijective 64-bit mix with full avalanche.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What a field's seed is XORed with before it is mixed into every spawn stream's key (the
/// fractional part of √2, as in SHA-2's first initial hash word: a constant with no
/// structure).
const SEED_SALT: u64 = 0x6A09_E667_F3BC_C909;

/// What the (petal, spawn count) counter is XORed with before it is mixed (√3's, SHA-2's
/// second word).
const COUNTER_SALT: u64 = 0xBB67_AE85_84CA_A73B;

/// The seed part of every spawn stream's key: the same for all petals of a field, so a GPU
/// backend computes it once.
#[inline]
pub(crate) fn seed_key(seed: u64) -> u64 {
    mix64(seed ^ SEED_SALT)
}

/// A stream of uniform draws keyed by (seed, petal, spawn count).
#[derive(Clone, Debug)]
pub(crate) struct SpawnRng {
    state: u64,
}

impl SpawnRng {
    /// The stream for the `spawn`-th spawn of petal `petal` in a field seeded with `seed`.
    pub(crate) fn new(seed: u64, petal: u32, spawn: u32) -> Self {
        let key = seed_key(seed) ^ mix64(((petal as u64) << 32 | spawn as u64) ^ COUNTER_SALT);
        SpawnRng { state: mix64(key) }
    }

    /// Next 64 random bits (SplitMix64 step).
    #[inline]
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix64(self.state)
    }

    /// Uniform in [0, 1), 24 random bits (exact in f32).
    #[inline]
    pub(crate) fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    #[test]
    fn same_key_same_stream_and_keys_differ() {
        let mut a = SpawnRng::new(7, 3, 1);
        let mut b = SpawnRng::new(7, 3, 1);
        let mut c = SpawnRng::new(7, 3, 2);
        let mut d = SpawnRng::new(7, 4, 1);
        let (xa, xb, xc, xd) = (a.next_u64(), b.next_u64(), c.next_u64(), d.next_u64());
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        assert_ne!(xa, xd);
    }

    #[test]
    fn unit_draws_are_in_range_with_mean_near_half() {
        let mut rng = SpawnRng::new(1, 0, 0);
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let u = rng.unit();
            assert!((0.0..1.0).contains(&u));
            sum += u as f64;
        }
        // Mean of U(0,1) is 1/2 with standard error 1/sqrt(12 n) ≈ 0.0009 here.
        assert_close!(sum / n as f64, 0.5, abs = 0.005);
    }
}
