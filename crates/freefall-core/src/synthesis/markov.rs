//! The first-order Markov chain over the six primitive motions (thesis §4.2, Fig 4.3).
//!
//! # What a step means
//! The thesis estimates `p_ij = N_ij / N_i` from the primitive-motion sequences of observed
//! falls (Table 4.1, Table 6.1) but does not say what a step of the chain is. We step once
//! per primitive-motion *piece*: `p_ij` (j > i) is the chance that motion i gives way to
//! motion j, and the self-transition `p_ii` is the chance that motion i lasts until the
//! ground. Counting a fall that *ends* in i as one `i → i` event makes `p_ij = N_ij / N_i`
//! the exact maximum-likelihood estimate for this reading: every observed sequence has the
//! probability the chain gives it. A row with no observation at all is made absorbing
//! (`p_ii = 1`, the motion continues to the ground).
//!
//! # The default matrix (counts)
//! [`MarkovChain::thesis_default`] pools three sources ([`thesis_observations`]):
//! - **Table 4.1** (Razavi 2010, elliptical papers from 125 cm), each class weighted by its
//!   size, the area `A C √π` of its Fig 4.5 Gaussian ([`super::LANDING_CLASSES`]); a class listing
//!   several sequences (e.g. class 2: `L3 → L6, L3, L4 → L6`) splits its weight equally.
//! - **Table 6.1** (the thesis's own 126 drops): class sizes are not given, so each class
//!   has weight 1, split equally among its sequences.
//! - **The three falls of §6.2** (Figs 6.5–6.7, `docs/physics.md#observed-falls`): coin
//!   `L2`, leaf `L1 → L4 → L5`, paper `L4 → L6`, weight 1 each.
//!
//! The resulting weighted counts (rows: from, columns: to; the diagonal counts falls that
//! ended in that motion; rounded to 0.1):
//!
//! | from \ to | L1 | L2 | L3 | L4 | L5 | L6 | N_i |
//! |---|---|---|---|---|---|---|---|
//! | L1 SD | 147.4 | 1350.7 | 0 | 2.0 | 0 | 1350.7 | 2850.7 |
//! | L2 PF | 0 | 1352.7 | 0 | 0 | 0.5 | 377.5 | 1730.7 |
//! | L3 TC | 0 | 0 | 758.4 | 0 | 0 | 477.1 | 1235.5 |
//! | L4 PT | 0 | 0 | 0 | 988.7 | 1.0 | 758.9 | 1748.6 |
//! | L5 TH | 0 | 0 | 0 | 0 | 2.0 | 0 | 2.0 |
//! | L6 PS | 0 | 0 | 0 | 0 | 0 | 3095.0 | 3095.0 |
//!
//! First motions (the initial distribution): L1 2850.7, L2 380.0, L3 1235.5, L4 1746.6,
//! L5 0.5, L6 130.9 (total 6344.2). So `p_ij = N_ij / N_i` gives, rounded:
//! initial (0.449, 0.060, 0.195, 0.275, 0.0001, 0.021); from SD: stay 0.052, PF 0.474,
//! PT 0.0007, PS 0.474; from PF: stay 0.782, TH 0.0003, PS 0.218; from TC: stay 0.614,
//! PS 0.386; from PT: stay 0.565, TH 0.0006, PS 0.434; TH and PS absorbing. The unit test
//! `default_counts_match_the_doc_table` recomputes this table from the observation list.
//!
//! Because Razavi's papers dominate the pooled counts, the default chain is a chain *for
//! papers*: `L1 → L4` and `L4 → L5`, which the thesis saw for its leaf (Fig 6.6), get
//! probabilities below 1e-3. [`MarkovChain::leaf`] counts only the sources that include
//! leaves (Table 6.1, whose objects include two leaves, and the Fig 6.6 leaf); the `leaf`
//! preset uses it.

use rand::{Rng, RngExt};

use super::error::{MarkovError, SynthesisError};
use super::landing_distances::LANDING_CLASSES;
use super::reference_bodies::{mix_of, thesis_leaf, thesis_paper};
use super::sequence_class::TABLE_4_1;
use crate::phase_diagram::RegimeMix;
use crate::regime::Regime;

/// Accepted distance of a row sum from 1 in [`MarkovChain::new`].
pub const ROW_SUM_TOLERANCE: f64 = 1e-6;

/// One observed fall: its primitive-motion sequence and how many falls it stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// Where it comes from (e.g. `"Table 4.1 class 2"`).
    pub source: &'static str,
    /// Number of falls it stands for (> 0, finite).
    pub weight: f64,
    /// The motions in the order they happened (non-decreasing levels).
    pub sequence: Vec<Regime>,
}

fn obs(source: &'static str, weight: f64, levels: &[u8]) -> Observation {
    Observation {
        source,
        weight,
        sequence: levels
            .iter()
            .map(|&l| Regime::from_level(l).expect("levels in the tables are 1..=6"))
            .collect(),
    }
}

/// Table 6.1 of the thesis (its own drops), weight 1 per class split among its sequences.
pub fn table_6_1_observations() -> Vec<Observation> {
    vec![
        obs("Table 6.1 class 1", 0.5, &[2, 5]),
        obs("Table 6.1 class 1", 0.5, &[2, 6]),
        obs("Table 6.1 class 2", 1.0, &[2]),
        obs("Table 6.1 class 3", 1.0, &[1, 4]),
        obs("Table 6.1 class 4", 0.5, &[3, 6]),
        obs("Table 6.1 class 4", 0.5, &[3]),
        obs("Table 6.1 class 5", 1.0, &[2, 6]),
        obs("Table 6.1 class 6", 0.5, &[4]),
        obs("Table 6.1 class 6", 0.5, &[5]),
    ]
}

/// Table 4.1 (Razavi 2010), each class weighted by its Fig 4.5 area, split among sequences.
pub fn table_4_1_observations() -> Vec<Observation> {
    const SOURCES: [&str; 7] = [
        "Table 4.1 class 1",
        "Table 4.1 class 2",
        "Table 4.1 class 3",
        "Table 4.1 class 4",
        "Table 4.1 class 5",
        "Table 4.1 class 6",
        "Table 4.1 class 7",
    ];
    TABLE_4_1
        .iter()
        .flat_map(|&(class, sequences)| {
            let weight = LANDING_CLASSES[class - 1].area() / sequences.len() as f64;
            sequences.iter().map(move |sequence| Observation {
                source: SOURCES[class - 1],
                weight,
                sequence: sequence.to_vec(),
            })
        })
        .collect()
}

/// The three falls of §6.2 (Figs 6.5–6.7), weight 1 each.
pub fn chapter_6_falls() -> Vec<Observation> {
    vec![
        obs("Fig 6.5 coin in water", 1.0, &[2]),
        obs("Fig 6.6 leaf in air", 1.0, &[1, 4, 5]),
        obs("Fig 6.7 paper in air", 1.0, &[4, 6]),
    ]
}

/// All sources of the default chain: Table 4.1, Table 6.1 and the §6.2 falls.
pub fn thesis_observations() -> Vec<Observation> {
    let mut all = table_4_1_observations();
    all.extend(table_6_1_observations());
    all.extend(chapter_6_falls());
    all
}

/// A first-order Markov chain over the six primitive motions: an initial distribution and an
/// upper-triangular transition matrix (Hypothesis 4.1), both indexed by `level − 1`, and
/// optionally the phase-diagram mix of the body its counts describe
/// ([`MarkovChain::reference`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MarkovChain {
    initial: [f64; 6],
    transition: [[f64; 6]; 6],
    reference: Option<RegimeMix>,
}

impl MarkovChain {
    /// Validates and builds a chain: every entry finite and ≥ 0, the initial distribution and
    /// every row summing to 1 within [`ROW_SUM_TOLERANCE`], nothing below the diagonal.
    ///
    /// ```
    /// use freefall_core::synthesis::MarkovChain;
    /// let mut p = [[0.0; 6]; 6];
    /// for (i, row) in p.iter_mut().enumerate() { row[i] = 1.0; }
    /// p[0] = [0.5, 0.5, 0.0, 0.0, 0.0, 0.0];
    /// let chain = MarkovChain::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], p).unwrap();
    /// assert_eq!(chain.transition()[0][1], 0.5);
    /// p[3][1] = 0.5; p[3][3] = 0.5; // tumbling back to fluttering: forbidden
    /// assert!(MarkovChain::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], p).is_err());
    /// ```
    pub fn new(initial: [f64; 6], transition: [[f64; 6]; 6]) -> Result<Self, MarkovError> {
        check_row("initial", 0, &initial)?;
        for (i, row) in transition.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(MarkovError::BadEntry {
                        what: "transition",
                        row: i,
                        col: j,
                        value,
                    });
                }
                if j < i && value > 0.0 {
                    return Err(MarkovError::NotUpperTriangular {
                        from: Regime::ALL[i],
                        to: Regime::ALL[j],
                        value,
                    });
                }
            }
            check_row("transition", i, row)?;
        }
        Ok(MarkovChain {
            initial,
            transition,
            reference: None,
        })
    }

    /// Estimates a chain by counting (§4.2, `p_ij = N_ij / N_i`; see the module docs for how
    /// the end of a fall counts). Rows without observations become absorbing.
    pub fn from_observations(observations: &[Observation]) -> Result<Self, MarkovError> {
        let (initial_counts, counts) = count_transitions(observations)?;
        let total: f64 = initial_counts.iter().sum();
        let initial = initial_counts.map(|c| c / total);
        let mut transition = [[0.0; 6]; 6];
        for (i, row) in counts.iter().enumerate() {
            let n_i: f64 = row.iter().sum();
            if n_i > 0.0 {
                for j in 0..6 {
                    transition[i][j] = row[j] / n_i;
                }
            } else {
                transition[i][i] = 1.0;
            }
        }
        MarkovChain::new(initial, transition)
    }

    /// The default chain, counted from Table 4.1 (weighted), Table 6.1 and the §6.2 falls
    /// (see the module docs for the counts). Its [`reference`](MarkovChain::reference) is the
    /// thesis's paper ellipse in air (the `paper` preset), the body Razavi's counts, which
    /// dominate, were measured on.
    pub fn thesis_default() -> Self {
        MarkovChain::from_observations(&thesis_observations())
            .expect("the thesis tables are valid observations")
            .with_reference(mix_of(thesis_paper()))
    }

    /// A chain for leaves: Table 6.1 (whose objects include two leaves) and the Fig 6.6 leaf
    /// (`L1 → L4 → L5`), weight 1 each. Razavi's paper-only Table 4.1 is left out. Its
    /// reference is the thesis's leaf in air (the `leaf` preset).
    pub fn leaf() -> Self {
        let mut o = table_6_1_observations();
        o.push(obs("Fig 6.6 leaf in air", 1.0, &[1, 4, 5]));
        MarkovChain::from_observations(&o)
            .expect("the thesis tables are valid observations")
            .with_reference(mix_of(thesis_leaf()))
    }

    /// The same chain, declared to describe a body whose phase-diagram mix is `reference`
    /// (e.g. `FallParams::from_body(..)?.regime_mix`): the synthesizer then moves every other
    /// body away from these counts by the ratio of its mix to this one
    /// ([`MarkovChain::tilted`]).
    pub fn with_reference(mut self, reference: RegimeMix) -> Self {
        self.reference = Some(reference);
        self
    }

    /// The phase-diagram mix of the body the counts describe; `None` for a chain made by
    /// [`MarkovChain::new`] or [`MarkovChain::from_observations`] without
    /// [`MarkovChain::with_reference`], which the synthesizer uses as it is for every body.
    pub fn reference(&self) -> Option<&RegimeMix> {
        self.reference.as_ref()
    }

    /// Initial distribution, indexed by `level − 1`.
    pub fn initial(&self) -> &[f64; 6] {
        &self.initial
    }

    /// Transition matrix `p[i][j]`, indexed by `level − 1`.
    pub fn transition(&self) -> &[[f64; 6]; 6] {
        &self.transition
    }

    /// `P[next = to | current = from]`.
    pub fn probability(&self, from: Regime, to: Regime) -> f64 {
        self.transition[from.index()][to.index()]
    }

    /// The chain limited to levels `1..=max_level` (§1.4.1, eq 4.1): entries above the limit
    /// are dropped and each row renormalised; a row left with no mass becomes absorbing. The
    /// initial distribution is renormalised too; if it has no mass left this is an error.
    ///
    /// # Errors
    /// [`SynthesisError::InvalidParameter`] for a level outside 1..=6 (it was clamped into
    /// the range without a word), [`SynthesisError::NoInitialState`] when no level up to
    /// `max_level` can start a fall.
    pub fn restricted(&self, max_level: u8) -> Result<MarkovChain, SynthesisError> {
        if !(1..=6).contains(&max_level) {
            return Err(crate::InvalidParameter::new(
                "max_level",
                max_level,
                "a motion level in 1..=6 (thesis eq 4.1)",
            )
            .into());
        }
        let k = usize::from(max_level);
        let mut initial = [0.0; 6];
        initial[..k].copy_from_slice(&self.initial[..k]);
        let total: f64 = initial.iter().sum();
        if total <= 0.0 {
            return Err(SynthesisError::NoInitialState { max_level });
        }
        initial.iter_mut().for_each(|p| *p /= total);
        let mut transition = [[0.0; 6]; 6];
        for (i, (out, row)) in transition.iter_mut().zip(&self.transition).enumerate() {
            let n: f64 = row[..k].iter().sum();
            if i < k && n > 0.0 {
                for (o, p) in out[..k].iter_mut().zip(&row[..k]) {
                    *o = p / n;
                }
            } else {
                out[i] = 1.0;
            }
        }
        Ok(MarkovChain {
            initial,
            transition,
            reference: self.reference,
        })
    }

    /// The chain with every motion's probability multiplied by `ratio` (indexed by
    /// `level − 1`; each finite and > 0) and renormalised: the initial distribution becomes
    /// `p_j r_j / Σ p_k r_k` and so does every row, `p_ij r_j / Σ_k p_ik r_k` (the chance to go
    /// on to j, or for `j = i` to last to the ground, scaled by how much likelier j is). This
    /// is how a body's place on the phase diagram shapes its fall: `ratio` is its
    /// [`RegimeMix::likelihood_ratio`] against the chain's reference (see
    /// [`super::Synthesizer`]). Ratios of 1 give the chain itself; the result stays
    /// stochastic and upper triangular, and keeps the reference.
    ///
    /// ```
    /// use freefall_core::synthesis::MarkovChain;
    /// use freefall_core::Regime;
    /// let c = MarkovChain::thesis_default();
    /// let mut more_flutter = [1.0; 6];
    /// more_flutter[Regime::Fluttering.index()] = 10.0;
    /// let t = c.tilted(&more_flutter).unwrap();
    /// assert!(t.initial()[1] > 5.0 * c.initial()[1]);
    /// assert_eq!(c.tilted(&[1.0; 6]).unwrap(), c);
    /// assert!(c.tilted(&[0.0; 6]).is_err());
    /// ```
    ///
    /// # Errors
    /// [`MarkovError::BadEntry`] when a ratio is not finite and positive.
    pub fn tilted(&self, ratio: &[f64; 6]) -> Result<MarkovChain, MarkovError> {
        for (i, &r) in ratio.iter().enumerate() {
            if !(r.is_finite() && r > 0.0) {
                return Err(MarkovError::BadEntry {
                    what: "likelihood ratio",
                    row: i,
                    col: i,
                    value: r,
                });
            }
        }
        if ratio.iter().all(|&r| r == 1.0) {
            return Ok(self.clone());
        }
        let tilt = |row: &[f64; 6]| {
            let mut out = [0.0; 6];
            for j in 0..6 {
                out[j] = row[j] * ratio[j];
            }
            let total: f64 = out.iter().sum();
            out.map(|p| p / total)
        };
        let mut transition = self.transition;
        for row in transition.iter_mut() {
            *row = tilt(row);
        }
        let chain = MarkovChain::new(tilt(&self.initial), transition)?;
        Ok(MarkovChain {
            reference: self.reference,
            ..chain
        })
    }

    /// Draws one fall's sequence of primitive motions: a first motion from the initial
    /// distribution, then transitions until a self-transition (the motion lasts to the
    /// ground). Levels strictly increase, so the sequence has at most six motions.
    pub fn sample_sequence<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<Regime> {
        let mut state = draw(&self.initial, rng);
        let mut seq = vec![Regime::ALL[state]];
        loop {
            let next = draw(&self.transition[state], rng);
            if next <= state {
                // Self-transition (below-diagonal entries are zero by construction).
                return seq;
            }
            state = next;
            seq.push(Regime::ALL[state]);
        }
    }
}

impl Default for MarkovChain {
    fn default() -> Self {
        MarkovChain::thesis_default()
    }
}

fn check_row(what: &'static str, row: usize, values: &[f64; 6]) -> Result<(), MarkovError> {
    for (col, &value) in values.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0) {
            return Err(MarkovError::BadEntry {
                what,
                row,
                col,
                value,
            });
        }
    }
    let sum: f64 = values.iter().sum();
    if (sum - 1.0).abs() > ROW_SUM_TOLERANCE {
        return Err(MarkovError::RowSum {
            what,
            row,
            sum,
            tolerance: ROW_SUM_TOLERANCE,
        });
    }
    Ok(())
}

/// Weighted first-motion counts and transition counts (diagonal: falls ending in that motion).
pub fn count_transitions(
    observations: &[Observation],
) -> Result<([f64; 6], [[f64; 6]; 6]), MarkovError> {
    if observations.is_empty() {
        return Err(MarkovError::NoObservations);
    }
    let mut initial = [0.0; 6];
    let mut counts = [[0.0; 6]; 6];
    for (index, o) in observations.iter().enumerate() {
        if !(o.weight.is_finite() && o.weight > 0.0) {
            return Err(MarkovError::BadObservation {
                index,
                reason: "weight must be positive and finite",
            });
        }
        let (Some(first), Some(last)) = (o.sequence.first(), o.sequence.last()) else {
            return Err(MarkovError::BadObservation {
                index,
                reason: "empty sequence",
            });
        };
        if o.sequence.windows(2).any(|w| w[1] <= w[0]) {
            return Err(MarkovError::BadObservation {
                index,
                reason: "levels must strictly increase (Hypothesis 4.1)",
            });
        }
        initial[first.index()] += o.weight;
        for w in o.sequence.windows(2) {
            counts[w[0].index()][w[1].index()] += o.weight;
        }
        counts[last.index()][last.index()] += o.weight;
    }
    Ok((initial, counts))
}

/// Index drawn from a discrete distribution (falls back to the last non-zero entry when
/// rounding leaves the uniform draw above the cumulative sum).
fn draw<R: Rng + ?Sized>(p: &[f64; 6], rng: &mut R) -> usize {
    let u: f64 = rng.random();
    let mut acc = 0.0;
    let mut last = 0;
    for (i, &pi) in p.iter().enumerate() {
        if pi > 0.0 {
            acc += pi;
            last = i;
            if u < acc {
                return i;
            }
        }
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeded_rng;
    use crate::test_support::assert_close;

    #[test]
    fn default_counts_match_the_doc_table() {
        let (initial, counts) = count_transitions(&thesis_observations()).unwrap();
        let doc_rows = [
            [147.4, 1350.7, 0.0, 2.0, 0.0, 1350.7],
            [0.0, 1352.7, 0.0, 0.0, 0.5, 377.5],
            [0.0, 0.0, 758.4, 0.0, 0.0, 477.1],
            [0.0, 0.0, 0.0, 988.7, 1.0, 758.9],
            [0.0, 0.0, 0.0, 0.0, 2.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 3095.0],
        ];
        for i in 0..6 {
            for j in 0..6 {
                assert_close!(
                    counts[i][j],
                    doc_rows[i][j],
                    abs = 0.06,
                    "N[{i}][{j}] = {}",
                    counts[i][j]
                );
            }
        }
        let doc_initial = [2850.7, 380.0, 1235.5, 1746.6, 0.5, 130.9];
        for i in 0..6 {
            assert_close!(
                initial[i],
                doc_initial[i],
                abs = 0.06,
                "initial {i} {}",
                initial[i]
            );
        }
    }

    #[test]
    fn default_chain_is_stochastic_and_upper_triangular() {
        let c = MarkovChain::thesis_default();
        for (i, row) in c.transition().iter().enumerate() {
            assert_close!(row.iter().sum::<f64>(), 1.0, abs = 1e-12);
            assert!(row[..i].iter().all(|&p| p == 0.0));
        }
        // Table 4.1 class 1 (pure tumbling) outweighs tumbling → spiral (classes 2, 4).
        assert!(c.probability(Regime::Tumbling, Regime::Spiral) > 0.3);
        assert_eq!(c.probability(Regime::Spiral, Regime::Spiral), 1.0);
    }

    #[test]
    fn hypothesis_4_1_holds_for_sampled_sequences() {
        let c = MarkovChain::thesis_default();
        let mut rng = seeded_rng(7);
        for _ in 0..5000 {
            let s = c.sample_sequence(&mut rng);
            assert!(!s.is_empty() && s.len() <= 6);
            assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
        }
    }

    #[test]
    fn restriction_to_fluttering_keeps_only_sd_and_pf() {
        // The coin (disk, main regime fluttering, k = 2).
        let c = MarkovChain::thesis_default().restricted(2).unwrap();
        let mut rng = seeded_rng(1);
        let mut ends_fluttering = 0;
        for _ in 0..2000 {
            let s = c.sample_sequence(&mut rng);
            assert!(s.iter().all(|r| r.level() <= 2));
            ends_fluttering += usize::from(*s.last().unwrap() == Regime::Fluttering);
        }
        // P(end in PF) = 1 − P(start SD)·P(SD→SD | k=2) ≈ 1 − 0.88·0.098 ≈ 0.91.
        assert!(ends_fluttering > 1700, "{ends_fluttering}");
        for row in c.transition() {
            assert_close!(row.iter().sum::<f64>(), 1.0, abs = 1e-12);
        }
    }

    #[test]
    fn leaf_chain_reaches_sd_tumbling_helix() {
        let c = MarkovChain::leaf();
        let p = c.initial()[0]
            * c.probability(Regime::SteadyDescent, Regime::Tumbling)
            * c.probability(Regime::Tumbling, Regime::Helix);
        assert!(p > 0.05, "{p}");
    }

    #[test]
    fn tilting_scales_every_next_motion_and_keeps_a_valid_chain() {
        let c = MarkovChain::thesis_default();
        let (t, pf) = (Regime::Tumbling, Regime::Fluttering);
        let mut ratio = [1.0; 6];
        ratio[t.index()] = 4.0;
        let f = c.tilted(&ratio).unwrap();
        let i = t.index();
        // Odds of tumbling against any other motion grow by exactly 4, in the initial
        // distribution and in every row that can reach it; other odds are kept.
        let odds = |p: &[f64; 6], a: usize, b: usize| p[a] / p[b];
        assert_close!(
            odds(f.initial(), i, 0),
            4.0 * odds(c.initial(), i, 0),
            rel = 1e-12
        );
        assert_close!(
            odds(f.initial(), 1, 0),
            odds(c.initial(), 1, 0),
            rel = 1e-12
        );
        let sd = Regime::SteadyDescent.index();
        assert_close!(
            odds(&f.transition()[sd], i, sd),
            4.0 * odds(&c.transition()[sd], i, sd),
            rel = 1e-12
        );
        // Tumbling's own row: lasting to the ground is 4× likelier against going on.
        let ps = Regime::Spiral.index();
        assert_close!(
            odds(&f.transition()[i], i, ps),
            4.0 * odds(&c.transition()[i], i, ps),
            rel = 1e-12
        );
        // The fluttering row cannot reach tumbling and keeps its odds.
        assert_close!(f.probability(pf, pf), c.probability(pf, pf), rel = 1e-12);
        assert_eq!(f.reference(), c.reference());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut r = [1.0; 6];
            r[2] = bad;
            assert!(c.tilted(&r).is_err(), "{bad}");
        }
        // Sampled: the share of falls starting in tumbling is the tilted initial entry.
        let mut rng = seeded_rng(3);
        let starts = (0..4000)
            .filter(|_| f.sample_sequence(&mut rng)[0] == t)
            .count();
        let expected = 4000.0 * f.initial()[i];
        assert!(
            (starts as f64 - expected).abs() < 0.05 * expected,
            "{starts}"
        );
    }

    #[test]
    fn the_default_chains_describe_the_thesis_paper_and_leaf() {
        let paper = MarkovChain::thesis_default();
        let leaf = MarkovChain::leaf();
        // Both reference bodies tumble on the plate diagram (Fr ≈ 1.6 and 1.5).
        assert_eq!(paper.reference().unwrap().main(), Regime::Tumbling);
        assert_eq!(leaf.reference().unwrap().main(), Regime::Tumbling);
        let plain = MarkovChain::from_observations(&thesis_observations()).unwrap();
        assert!(plain.reference().is_none());
        assert_eq!(plain.transition(), paper.transition());
        assert_eq!(paper.restricted(4).unwrap().reference(), paper.reference());
    }

    #[test]
    fn invalid_matrices_are_typed_errors() {
        let id = {
            let mut p = [[0.0; 6]; 6];
            for (i, row) in p.iter_mut().enumerate() {
                row[i] = 1.0;
            }
            p
        };
        let init = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut bad = id;
        bad[0][0] = 0.9;
        assert!(matches!(
            MarkovChain::new(init, bad),
            Err(MarkovError::RowSum { row: 0, .. })
        ));
        let mut bad = id;
        bad[1][1] = f64::NAN;
        assert!(matches!(
            MarkovChain::new(init, bad),
            Err(MarkovError::BadEntry { row: 1, col: 1, .. })
        ));
        let mut bad = id;
        bad[2] = [0.0, 0.0, 1.5, -0.5, 0.0, 0.0];
        assert!(matches!(
            MarkovChain::new(init, bad),
            Err(MarkovError::BadEntry { .. })
        ));
        let mut bad = id;
        bad[5] = [0.0, 0.0, 0.0, 0.5, 0.0, 0.5];
        assert!(matches!(
            MarkovChain::new(init, bad),
            Err(MarkovError::NotUpperTriangular { .. })
        ));
        assert!(matches!(
            MarkovChain::new([0.5, 0.0, 0.0, 0.0, 0.0, 0.0], id),
            Err(MarkovError::RowSum {
                what: "initial",
                ..
            })
        ));
        assert!(MarkovChain::from_observations(&[]).is_err());
        let down = vec![obs("x", 1.0, &[4, 2])];
        assert!(matches!(
            MarkovChain::from_observations(&down),
            Err(MarkovError::BadObservation { .. })
        ));
    }

    #[test]
    fn a_level_outside_one_to_six_is_refused_not_clamped() {
        let c = MarkovChain::thesis_default();
        for bad in [0u8, 7, 255] {
            assert!(
                matches!(c.restricted(bad), Err(SynthesisError::InvalidParameter(ref p)) if p.name == "max_level"),
                "{bad}"
            );
        }
        assert!(c.restricted(6).is_ok() && c.restricted(1).is_ok());
    }

    #[test]
    fn restriction_without_initial_mass_is_an_error() {
        let mut p = [[0.0; 6]; 6];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let c = MarkovChain::new([0.0, 0.0, 0.0, 0.0, 0.0, 1.0], p).unwrap();
        assert!(matches!(
            c.restricted(2),
            Err(SynthesisError::NoInitialState { max_level: 2 })
        ));
    }
}
