//! Gust and calm: a time envelope over any [`WindSource`].
//!
//! Real wind near the ground comes in spells: minutes of near calm, then gusts of several
//! seconds. The envelope switches between a calm and a gust state as a two-state Markov
//! process, so the time spent in each state (its dwell time) is exponentially distributed
//! with a chosen mean, and scales the inner source's mean wind and its fluctuations by the
//! factors of the current state, blended over a ramp so the wind never jumps.
//!
//! # Deterministic and query-order free
//!
//! The switch times are not drawn one after another (which would make the envelope at time
//! t depend on every earlier query). They come from *uniformisation* of the Markov process:
//! candidate events form a Poisson process of rate λ = 1/T_calm + 1/T_gust, generated in
//! fixed time blocks of length 1/λ from a generator seeded by (seed, block index); at each
//! event the new state is drawn *independently of the old one*, gust with probability
//! p = T_gust / (T_calm + T_gust). From calm the process then leaves at rate λ·p = 1/T_calm
//! and from gust at rate λ·(1 − p) = 1/T_gust, which is exactly the two-state chain with
//! exponential dwell times of means T_calm and T_gust (uniformisation: Jensen 1953; see
//! e.g. Ross, *Introduction to Probability Models*, §6.7). The state at t is the one drawn
//! at the last event before t, so evaluating it touches a few blocks around t only, and the
//! answer is the same whatever was asked before.
//!
//! # Smooth transitions
//!
//! The blend level g(t) ∈ [0, 1] (0 calm, 1 gust) is the state indicator s(t) averaged over
//! the past ramp time R with the weight k(u) = 6u(1 − u)/R (u = age / R):
//! g(t) = s(t − R) + Σ Δs_i · S((t − τ_i)/R) over the switches τ_i in (t − R, t], with the
//! smoothstep S(x) = x²(3 − 2x). A lone switch is a smoothstep ramp of length R; switches
//! closer together than R overlap linearly and g stays in [0, 1]. Since the weight is
//! continuous and vanishes at both ends, g is C1 (its slope is at most 1.5/R per switch in
//! the window).
//!
//! # Bounded cost
//!
//! Evaluating the level at t visits every candidate event in (t − R, t], about λ·R of them,
//! plus the few blocks before it that [`GustEnvelope::state_at`] looks back over. So the
//! configuration is refused where that count is unbounded in practice:
//!
//! - mean spells shorter than [`GustEnvelope::MIN_SPELL`] (a millisecond, below any frame
//!   time; it also keeps a block index exact, |t|/block < 2⁵³, for times up to
//!   ±9·10¹² s), and
//! - a ramp over more than [`GustEnvelope::MAX_EVENTS_PER_RAMP`] candidate events on average
//!   (λ·R ≤ 256: with the default 1.5 s ramp, spells of about 12 ms and longer).
//!
//! Within these bounds one [`GustEnvelope::level`] costs at most a few hundred block seeds
//! (tens of microseconds), whatever the time asked for. A time beyond the exact range is
//! still answered deterministically (its block index saturates).
//!
//! The envelope is a function of time only: the whole scene breathes together. A gust front
//! of a T-second gust in a U m/s wind is U·T long (30 m for 5 s at 6 m/s), larger than the
//! scenes a game shows.

use glam::Vec3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Exp};

use super::error::{finite, positive, WindError};
use super::source::WindSource;
use super::wind_sample::WindSample;

/// Factors a gust or calm state applies to the inner wind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GustStrength {
    /// Factor on the mean wind (`velocity − gust` of the inner sample), ≥ 0.
    pub mean: f32,
    /// Factor on the fluctuating part (`gust` of the inner sample), ≥ 0.
    pub fluctuation: f32,
}

impl GustStrength {
    /// Leaves the inner wind as it is.
    pub const UNCHANGED: GustStrength = GustStrength {
        mean: 1.0,
        fluctuation: 1.0,
    };
}

/// Parameters of a [`GustEnvelope`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GustConfig {
    /// Mean duration of a calm spell, seconds (> 0).
    pub mean_calm: f64,
    /// Mean duration of a gust, seconds (> 0).
    pub mean_gust: f64,
    /// Length of the smoothstep ramp between the states, seconds (> 0).
    pub ramp: f64,
    /// Factors in the calm state.
    pub calm: GustStrength,
    /// Factors in the gust state.
    pub gust: GustStrength,
    /// Seed of the switch times; the same seed gives the same envelope.
    pub seed: u64,
}

impl Default for GustConfig {
    /// Calm spells of 12 s on average with a fifth of the mean wind and a quarter of its
    /// fluctuations, gusts of 4 s with 1.4 × the mean wind and twice the fluctuations, and a
    /// 1.5 s ramp: a scene that is mostly quiet with a gust every quarter minute or so.
    fn default() -> Self {
        GustConfig {
            mean_calm: 12.0,
            mean_gust: 4.0,
            ramp: 1.5,
            calm: GustStrength {
                mean: 0.2,
                fluctuation: 0.25,
            },
            gust: GustStrength {
                mean: 1.4,
                fluctuation: 2.0,
            },
            seed: 0,
        }
    }
}

/// Which spell the wind is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GustState {
    /// A calm spell.
    Calm,
    /// A gust.
    Gust,
}

/// The gust/calm envelope: a deterministic two-state Markov process of time, with smooth
/// transitions (module docs: how and why). Build one with [`GustEnvelope::new`], wrap a
/// source with [`GustEnvelope::over`].
#[derive(Clone, Debug, PartialEq)]
pub struct GustEnvelope {
    config: GustConfig,
    /// Rate of candidate events, 1/s.
    rate: f64,
    /// Probability that a candidate event sets the gust state.
    p_gust: f64,
    /// Block length, seconds (1 / rate: one event per block on average).
    block: f64,
}

/// Blocks looked back for the last event before a time. Each is empty with probability
/// e⁻¹, so all 64 are with e⁻⁶⁴ ≈ 10⁻²⁸; the fallback (a state drawn from the oldest block's
/// seed) keeps even that case deterministic.
const LOOKBACK: i64 = 64;

impl GustEnvelope {
    /// The shortest mean spell (calm or gust) accepted, seconds: one millisecond (module
    /// docs, "Bounded cost").
    pub const MIN_SPELL: f64 = 1e-3;

    /// The most candidate events one ramp may span on average, λ·R with
    /// λ = 1/T_calm + 1/T_gust: the bound on the work of one [`GustEnvelope::level`]
    /// (module docs, "Bounded cost").
    pub const MAX_EVENTS_PER_RAMP: f64 = 256.0;

    /// Checks `config` and builds the envelope.
    ///
    /// # Errors
    /// [`WindError::NotPositive`] / [`WindError::NonFinite`] for a mean duration or ramp
    /// that is not a finite positive number, [`WindError::SpellTooShort`] for a mean
    /// duration under [`GustEnvelope::MIN_SPELL`], [`WindError::RampTooLong`] for a ramp
    /// over more than [`GustEnvelope::MAX_EVENTS_PER_RAMP`] candidate events,
    /// [`WindError::NegativeSpeed`] for a negative or [`WindError::NonFinite`] for a
    /// non-finite strength factor.
    pub fn new(config: GustConfig) -> Result<Self, WindError> {
        let tc = positive("mean_calm", config.mean_calm)?;
        let tg = positive("mean_gust", config.mean_gust)?;
        let ramp = positive("ramp", config.ramp)?;
        for (name, value) in [("mean_calm", tc), ("mean_gust", tg)] {
            if value < Self::MIN_SPELL {
                return Err(WindError::SpellTooShort {
                    name,
                    value,
                    min: Self::MIN_SPELL,
                });
            }
        }
        for (name, v) in [
            ("calm.mean", config.calm.mean),
            ("calm.fluctuation", config.calm.fluctuation),
            ("gust.mean", config.gust.mean),
            ("gust.fluctuation", config.gust.fluctuation),
        ] {
            finite(name, f64::from(v))?;
            if v < 0.0 {
                return Err(WindError::NegativeSpeed {
                    name,
                    value: f64::from(v),
                });
            }
        }
        // tc, tg ≥ MIN_SPELL: the rate is at most 2000/s, finite and positive.
        let rate = 1.0 / tc + 1.0 / tg;
        let events = rate * ramp;
        if events > Self::MAX_EVENTS_PER_RAMP {
            return Err(WindError::RampTooLong {
                ramp,
                events,
                max: Self::MAX_EVENTS_PER_RAMP,
            });
        }
        Ok(GustEnvelope {
            config,
            rate,
            // tg / (tc + tg) without the sum overflowing for huge spells.
            p_gust: 1.0 / (1.0 + tc / tg),
            block: 1.0 / rate,
        })
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &GustConfig {
        &self.config
    }

    /// Wraps `inner` so its samples are scaled by this envelope.
    pub fn over<W: WindSource>(self, inner: W) -> Gusty<W> {
        Gusty {
            inner,
            envelope: self,
        }
    }

    /// Calls `f(time, state)` for every candidate event of block `j`, in time order.
    fn for_each_event(&self, j: i64, mut f: impl FnMut(f64, GustState)) {
        let mut rng = StdRng::seed_from_u64(block_seed(self.config.seed, j));
        let exp = Exp::new(self.rate).expect("rate is finite and positive");
        let start = j as f64 * self.block;
        let mut offset = 0.0;
        loop {
            offset += exp.sample(&mut rng);
            if offset >= self.block {
                break;
            }
            let gust = rng.random::<f64>() < self.p_gust;
            f(
                start + offset,
                if gust {
                    GustState::Gust
                } else {
                    GustState::Calm
                },
            );
        }
    }

    /// The block holding `t`; saturates at the ends of `i64` (times far beyond the exact
    /// range, module docs).
    fn block_of(&self, t: f64) -> i64 {
        (t / self.block).floor() as i64
    }

    /// The blocks [`GustEnvelope::level`] visits for `t`: those of (t − R, t]. That is at
    /// most λ·R + 1 ≤ [`GustEnvelope::MAX_EVENTS_PER_RAMP`] + 1 blocks; the floor keeps the
    /// bound where t − R overflowed or the block indices saturated.
    fn ramp_blocks(&self, t: f64) -> std::ops::RangeInclusive<i64> {
        let last = self.block_of(t);
        let first = self
            .block_of(t - self.config.ramp)
            .max(last.saturating_sub(Self::MAX_EVENTS_PER_RAMP as i64 + 2));
        first..=last
    }

    /// The state at time `t` (seconds): the one set by the last switch at or before `t`.
    /// A non-finite `t` is calm.
    pub fn state_at(&self, t: f64) -> GustState {
        if !t.is_finite() {
            return GustState::Calm;
        }
        let j0 = self.block_of(t);
        let oldest = j0.saturating_sub(LOOKBACK);
        for j in (oldest..=j0).rev() {
            let mut last = None;
            self.for_each_event(j, |tau, s| {
                if tau <= t {
                    last = Some(s);
                }
            });
            if let Some(s) = last {
                return s;
            }
        }
        let mut rng = StdRng::seed_from_u64(block_seed(self.config.seed, oldest));
        if rng.random::<f64>() < self.p_gust {
            GustState::Gust
        } else {
            GustState::Calm
        }
    }

    /// The blend level at time `t`: 0 in a settled calm, 1 in a settled gust, C1 in between
    /// (module docs). A non-finite `t` gives 0.
    pub fn level(&self, t: f64) -> f64 {
        if !t.is_finite() {
            return 0.0;
        }
        let ramp = self.config.ramp;
        let from = t - ramp;
        let mut prev = indicator(self.state_at(from));
        let mut g = prev;
        for j in self.ramp_blocks(t) {
            self.for_each_event(j, |tau, s| {
                if tau > from && tau <= t {
                    let now = indicator(s);
                    g += (now - prev) * smoothstep((t - tau) / ramp);
                    prev = now;
                }
            });
        }
        g.clamp(0.0, 1.0)
    }

    /// The factors in force at time `t`: calm and gust strengths blended by
    /// [`GustEnvelope::level`].
    pub fn strength_at(&self, t: f64) -> GustStrength {
        let g = self.level(t) as f32;
        let (c, s) = (self.config.calm, self.config.gust);
        GustStrength {
            mean: c.mean + (s.mean - c.mean) * g,
            fluctuation: c.fluctuation + (s.fluctuation - c.fluctuation) * g,
        }
    }
}

fn indicator(s: GustState) -> f64 {
    match s {
        GustState::Calm => 0.0,
        GustState::Gust => 1.0,
    }
}

fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// SplitMix64's finaliser over (seed, block): a well-mixed seed per block, so neighbouring
/// blocks and seeds give unrelated streams.
fn block_seed(seed: u64, block: i64) -> u64 {
    let mut z = seed ^ (block as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A [`WindSource`] scaled by a [`GustEnvelope`]: each inner sample's mean part
/// (`velocity − gust`) is multiplied by the current `mean` factor and its `gust` part by the
/// `fluctuation` factor. The envelope is evaluated once per batch (it depends on time
/// only); sampling allocates nothing.
#[derive(Clone, Debug)]
pub struct Gusty<W> {
    inner: W,
    envelope: GustEnvelope,
}

impl<W> Gusty<W> {
    /// The wrapped source.
    pub fn inner(&self) -> &W {
        &self.inner
    }

    /// The envelope.
    pub fn envelope(&self) -> &GustEnvelope {
        &self.envelope
    }

    /// Replaces the envelope (e.g. from a game's gust/calm controls); cheap.
    pub fn set_envelope(&mut self, envelope: GustEnvelope) {
        self.envelope = envelope;
    }
}

impl<W: WindSource> Gusty<W> {
    /// Scales the inner wind's samples by the envelope at `time`.
    fn apply(&self, time: f64, out: &mut [WindSample]) {
        let k = self.envelope.strength_at(time);
        for o in out.iter_mut() {
            let mean = o.velocity - o.gust;
            o.gust *= k.fluctuation;
            o.velocity = mean * k.mean + o.gust;
        }
    }
}

impl<W: WindSource> WindSource for Gusty<W> {
    fn sample(&self, positions: &[Vec3], time: f64, out: &mut [WindSample]) {
        self.inner.sample(positions, time, out);
        self.apply(time, out);
    }

    fn sample_over_ground(
        &self,
        positions: &[Vec3],
        ground: &[f32],
        time: f64,
        out: &mut [WindSample],
    ) {
        self.inner.sample_over_ground(positions, ground, time, out);
        self.apply(time, out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::source::SineGusts;
    use super::*;

    fn envelope(seed: u64) -> GustEnvelope {
        GustEnvelope::new(GustConfig {
            mean_calm: 10.0,
            mean_gust: 3.0,
            ramp: 1.0,
            seed,
            ..GustConfig::default()
        })
        .unwrap()
    }

    /// The switches (time, new state) in [0, blocks·block), state changes only.
    fn switches(e: &GustEnvelope, blocks: i64) -> Vec<(f64, GustState)> {
        let mut out = Vec::new();
        let mut prev = e.state_at(-1e-9);
        for j in 0..blocks {
            e.for_each_event(j, |t, s| {
                if s != prev {
                    out.push((t, s));
                    prev = s;
                }
            });
        }
        out
    }

    /// Kolmogorov–Smirnov distance of `x` from the exponential law of mean `mean`.
    fn ks_exponential(x: &mut [f64], mean: f64) -> f64 {
        x.sort_by(f64::total_cmp);
        let n = x.len() as f64;
        x.iter()
            .enumerate()
            .map(|(i, &v)| {
                let cdf = 1.0 - (-v / mean).exp();
                (cdf - i as f64 / n).abs().max((i as f64 + 1.0) / n - cdf)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn dwell_times_are_exponential_with_the_chosen_means() {
        let e = envelope(42);
        // Blocks of 1/λ = 30/13 s: 2·10⁵ of them ≈ 4.6·10⁵ s ≈ 3.5·10⁴ spells of each kind.
        let sw = switches(&e, 200_000);
        let (mut calm, mut gust) = (Vec::new(), Vec::new());
        for w in sw.windows(2) {
            let d = w[1].0 - w[0].0;
            match w[0].1 {
                GustState::Calm => calm.push(d),
                GustState::Gust => gust.push(d),
            }
        }
        assert!(calm.len() > 20_000 && gust.len() > 20_000, "{}", calm.len());
        for (d, mean) in [(&mut calm, 10.0), (&mut gust, 3.0)] {
            let m = d.iter().sum::<f64>() / d.len() as f64;
            // 2 % is over 3 standard errors (1/√n ≈ 0.6 %).
            assert!((m / mean - 1.0).abs() < 0.02, "mean {m} vs {mean}");
            let n = d.len() as f64;
            let ks = ks_exponential(d, mean);
            // 1 % critical value of the one-sample KS test, 1.63/√n.
            assert!(ks < 1.63 / n.sqrt(), "KS {ks} over {n} dwell times");
        }
        // And the state agrees with the switches (state_at sees the same process).
        for w in sw.windows(2).take(2000) {
            let mid = 0.5 * (w[0].0 + w[1].0);
            assert_eq!(e.state_at(mid), w[0].1);
            assert_eq!(
                e.state_at(w[0].0),
                w[0].1,
                "a switch takes effect at its time"
            );
        }
    }

    #[test]
    fn level_is_c1_across_switches_and_settles() {
        let e = envelope(7);
        let r = e.config().ramp;
        let sw = switches(&e, 3000);
        let h = 1e-5;
        let mut checked = 0;
        for (t, s) in sw.iter().copied().take(500) {
            for edge in [t, t + r] {
                let (a, b, c) = (e.level(edge - h), e.level(edge), e.level(edge + h));
                assert!((c - a).abs() < 2.0 * 1.5 / r * h + 1e-12, "jump at {edge}");
                // One-sided slopes agree: the second difference is O(h²), not O(h).
                let second = (c - 2.0 * b + a).abs();
                assert!(
                    second < 50.0 * h * h / (r * r) + 1e-12,
                    "kink at {edge}: {second}"
                );
                checked += 1;
            }
            // Settled where no switch is within a ramp behind.
            let prev = sw.iter().rfind(|w| w.0 < t).map(|w| w.0);
            if prev.is_none_or(|p| t - p > r) {
                assert_eq!(e.level(t - 1e-9), indicator(e.state_at(t - 1e-9)));
            }
            let next = sw.iter().find(|w| w.0 > t).map(|w| w.0);
            if next.is_some_and(|n| n - t > r + 0.01) {
                assert_eq!(e.level(t + r + 0.005), indicator(s));
                // Halfway up the ramp of a lone switch the smoothstep is at one half.
                let half = e.level(t + 0.5 * r);
                let start = 1.0 - indicator(s);
                if e.level(t - 1e-9) == start {
                    assert!((half - 0.5).abs() < 1e-12);
                }
            }
        }
        assert_eq!(checked, 1000);
        let all = (0..20_000).map(|i| e.level(i as f64 * 0.1));
        assert!(all.clone().all(|g| (0.0..=1.0).contains(&g)));
    }

    #[test]
    fn same_seed_same_envelope_and_query_order_does_not_matter() {
        let times: Vec<f64> = (0..3000).map(|i| -500.0 + i as f64 * 0.731).collect();
        let (a, b) = (envelope(3), envelope(3));
        let forward: Vec<f64> = times.iter().map(|&t| a.level(t)).collect();
        let backward: Vec<f64> = times.iter().rev().map(|&t| b.level(t)).collect();
        let shuffled: Vec<(usize, f64)> = (0..times.len())
            .map(|i| (i * 1237) % times.len())
            .map(|i| (i, a.level(times[i])))
            .collect();
        for (i, (f, r)) in forward.iter().zip(backward.iter().rev()).enumerate() {
            assert_eq!(f.to_bits(), r.to_bits(), "t = {}", times[i]);
        }
        for (i, g) in shuffled {
            assert_eq!(g.to_bits(), forward[i].to_bits());
        }
        let other = envelope(4);
        assert!(times.iter().any(|&t| other.level(t) != a.level(t)));
        assert!(forward.contains(&0.0) && forward.contains(&1.0));
    }

    #[test]
    fn gusty_scales_mean_and_fluctuation() {
        let inner = SineGusts {
            mean: Vec3::new(3.0, 0.0, 1.0),
            amplitude: 0.8,
            wavelength: 7.0,
        };
        let e = envelope(11);
        let sw = switches(&e, 1000);
        let t = sw
            .windows(2)
            .find(|w| w[0].1 == GustState::Gust && w[1].0 - w[0].0 > 2.0)
            .map(|w| w[0].0 + 1.5)
            .unwrap();
        let g = e.clone().over(inner);
        let ps = [Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.0, 0.5, 9.0)];
        let (mut plain, mut scaled) = ([WindSample::default(); 2], [WindSample::default(); 2]);
        inner.sample(&ps, t, &mut plain);
        g.sample(&ps, t, &mut scaled);
        let k = e.config().gust;
        assert_eq!(e.level(t), 1.0);
        for (p, s) in plain.iter().zip(&scaled) {
            assert!((s.gust - p.gust * k.fluctuation).length() < 1e-6);
            let mean = s.velocity - s.gust;
            assert!((mean - inner.mean * k.mean).length() < 1e-5);
        }
    }

    #[test]
    fn gusty_spectral_field_is_calm_in_a_calm_spell() {
        use super::super::field::{WindField, WindFieldConfig};
        let field = WindField::generate(&WindFieldConfig {
            size: 16,
            ..WindFieldConfig::default()
        })
        .unwrap();
        let e = envelope(5);
        let sw = switches(&e, 1000);
        let t = sw
            .windows(2)
            .find(|w| w[0].1 == GustState::Calm && w[1].0 - w[0].0 > 3.0)
            .map(|w| w[0].0 + 2.0)
            .unwrap();
        let ps = [
            Vec3::new(3.0, 1.5, -2.0),
            Vec3::new(7.5, 4.0, 1.0),
            Vec3::NAN,
        ];
        let (mut plain, mut calm) = ([WindSample::default(); 3], [WindSample::default(); 3]);
        WindSource::sample(&field, &ps, t, &mut plain);
        let gusty = e.over(field);
        gusty.sample(&ps, t, &mut calm);
        let k = gusty.envelope().config().calm;
        for (p, c) in plain.iter().zip(&calm).take(2) {
            assert!((c.gust - p.gust * k.fluctuation).length() < 1e-6);
            let mean = (p.velocity - p.gust) * k.mean;
            assert!((c.velocity - c.gust - mean).length() < 1e-5);
            assert!(c.velocity.length() < p.velocity.length());
        }
        assert_eq!(calm[2], WindSample::default(), "no NaN from a bad position");
    }

    #[test]
    fn bad_configs_are_refused() {
        let ok = GustConfig::default();
        for bad in [
            GustConfig {
                mean_calm: 0.0,
                ..ok
            },
            GustConfig {
                mean_gust: f64::NAN,
                ..ok
            },
            GustConfig { ramp: -1.0, ..ok },
            GustConfig {
                gust: GustStrength {
                    mean: -1.0,
                    fluctuation: 1.0,
                },
                ..ok
            },
            GustConfig {
                calm: GustStrength {
                    mean: 1.0,
                    fluctuation: f32::INFINITY,
                },
                ..ok
            },
        ] {
            assert!(GustEnvelope::new(bad).is_err(), "{bad:?}");
        }
        let e = GustEnvelope::new(ok).unwrap();
        assert_eq!(e.level(f64::NAN), 0.0);
        assert_eq!(e.state_at(f64::INFINITY), GustState::Calm);
    }

    /// Spells of 1e-9 s would take 361 s for one `level`, a 1e12 s ramp would never return
    /// and 1e-30 s spells would span all of i64 in blocks, so they are refused; at the
    /// accepted extremes every time visits a bounded number of blocks.
    #[test]
    fn configs_that_force_unbounded_spells_are_refused() {
        let ok = GustConfig::default();
        for (bad, short) in [
            (
                GustConfig {
                    mean_calm: 1e-9,
                    ..ok
                },
                true,
            ),
            (
                GustConfig {
                    mean_calm: 1e-30,
                    ..ok
                },
                true,
            ),
            (
                GustConfig {
                    mean_gust: 1e-9,
                    ..ok
                },
                true,
            ),
            (GustConfig { ramp: 1e12, ..ok }, false),
            (
                GustConfig {
                    mean_calm: 1e-3,
                    mean_gust: 1e-3,
                    ramp: 0.2,
                    ..ok
                },
                false,
            ),
        ] {
            match GustEnvelope::new(bad) {
                Err(WindError::SpellTooShort { min, .. }) if short => {
                    assert_eq!(min, GustEnvelope::MIN_SPELL)
                }
                Err(e @ WindError::RampTooLong { .. }) if !short => {
                    let msg = e.to_string();
                    assert!(msg.len() < 160, "{msg}");
                }
                other => panic!("{bad:?}: {other:?}"),
            }
        }
        // The accepted extremes: the shortest spells with the longest ramp they allow, a
        // vanishing ramp, and spells far longer than any time.
        let shortest = GustConfig {
            mean_calm: GustEnvelope::MIN_SPELL,
            mean_gust: GustEnvelope::MIN_SPELL,
            ramp: GustEnvelope::MAX_EVENTS_PER_RAMP * GustEnvelope::MIN_SPELL / 2.0,
            ..ok
        };
        let endless = GustConfig {
            mean_calm: 1e300,
            mean_gust: f64::MAX,
            ramp: 1e300,
            ..ok
        };
        for config in [shortest, GustConfig { ramp: 1e-300, ..ok }, endless] {
            let e = GustEnvelope::new(config).unwrap();
            assert!((0.0..=1.0).contains(&e.p_gust), "{config:?}");
            for t in [
                0.0,
                10.0,
                -1.5,
                1e6,
                -1e9,
                9e12,
                1e20,
                -1e20,
                f64::MAX,
                f64::MIN,
            ] {
                let range = e.ramp_blocks(t);
                let blocks = range.end().abs_diff(*range.start()) + 1;
                assert!(
                    blocks as f64 <= GustEnvelope::MAX_EVENTS_PER_RAMP + 4.0,
                    "{config:?} at {t}: {blocks} blocks"
                );
                let g = e.level(t);
                assert!((0.0..=1.0).contains(&g), "{config:?} at {t}: {g}");
                e.state_at(t);
            }
        }
    }
}
