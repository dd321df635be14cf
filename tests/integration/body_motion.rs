//! Body-specific motion: how a body's place on its phase diagram moves its fall away from the
//! body the Markov chain was counted on.
//!
//! The default chain describes the thesis's paper (its reference, Razavi's counts); the
//! synthesizer tilts it by the likelihood ratio of a body's diagram mix against the paper's
//! (`freefall::core::synthesis::Synthesizer` module docs). Checked here: a plate in the
//! fluttering region flutters more than anything else, a body in the paper's own region
//! falls as the paper does, and bodies given the same seed draw unrelated falls. The
//! published experiments are in `experiments.rs`.

use freefall::core::body::{Body, Fluid, Shape};
use freefall::core::synthesis::{FallParams, MarkovChain, Preset, Release, Synthesizer};
use freefall::core::Regime;
use freefall::db::Database;
use std::collections::BTreeMap;

/// Share of the fall time spent in each motion (indexed by level − 1) over seeds `1..=seeds`
/// from `height`.
pub(crate) fn time_shares(params: &FallParams, height: f64, seeds: u64) -> [f64; 6] {
    let synth = Synthesizer::new(Database::builtin().segment_set());
    let mut time = [0.0f64; 6];
    for seed in 1..=seeds {
        let t = synth
            .synthesize_params(params, &Release::from_height(height), seed)
            .expect("synthesizes");
        for p in t.pieces() {
            time[p.regime.index()] += f64::from(p.end - p.start);
        }
    }
    let total: f64 = time.iter().sum();
    time.map(|x| x / total)
}

fn params(body: &Body, fluid: &Fluid) -> FallParams {
    FallParams::from_body(body, fluid).expect("a falling body")
}

/// A 9 × 5 cm card, 0.3 mm, 900 kg/m³ (falls in air).
fn card() -> Body {
    Body::new(
        Shape::Rectangle {
            length: 0.09,
            width: 0.05,
        },
        0.0003,
        900.0,
    )
    .unwrap()
}

/// A 2 × 1 cm aluminium ellipse, 0.1 mm thick (falls in water).
fn plate() -> Body {
    Body::new(
        Shape::Ellipse {
            length: 0.02,
            width: 0.01,
        },
        0.0001,
        2700.0,
    )
    .unwrap()
}

#[test]
fn a_plate_in_the_fluttering_region_flutters() {
    // A 2 × 1 cm aluminium ellipse, 0.1 mm thick, in water: Re ≈ 410, Fr ≈ 0.12, deep in the
    // fluttering region of the plate diagram (Belmonte et al. 1998: strips flutter below
    // Fr_c = 0.67), where the reference paper (Fr ≈ 1.6) has no share.
    let p = params(&plate(), &Fluid::WATER_20C);
    assert_eq!(p.main_regime, Regime::Fluttering);
    let m = time_shares(&p, 1.0, 200);
    let flutter = m[Regime::Fluttering.index()];
    assert!(
        m.iter().all(|&s| s <= flutter),
        "fluttering is the largest share: {m:?}"
    );
    let prior = FallParams {
        regime_mix: None,
        ..p
    };
    let m0 = time_shares(&prior, 1.0, 200);
    assert!(
        flutter > m0[Regime::Fluttering.index()] + 0.3,
        "{m:?} vs the chain alone {m0:?}"
    );
}

#[test]
fn a_body_in_the_references_region_moves_only_where_the_diagram_says() {
    // A 9 × 5 cm card in air (Re ≈ 4.9e3, Fr ≈ 2.1) lies, like the paper (Re ≈ 1.1e3,
    // Fr ≈ 1.6), deep in the tumbling region, but 0.66 decade further from the steady-descent
    // edge at Re ≈ 100: only steady descent is made rarer than the paper's counts have it.
    let card = params(&card(), &Fluid::AIR_20C);
    let paper = Preset::paper();
    let reference = MarkovChain::thesis_default();
    let ratio = card
        .regime_mix
        .unwrap()
        .likelihood_ratio(reference.reference().unwrap());
    let sd = Regime::SteadyDescent.index();
    assert!(ratio[sd] < 0.8, "{ratio:?}");
    for (i, r) in ratio.iter().enumerate().filter(|(i, _)| *i != sd) {
        assert!((r - 1.0).abs() < 0.03, "{}: {ratio:?}", Regime::ALL[i]);
    }
    let a = time_shares(&card, 3.0, 300);
    let b = time_shares(&params(&paper.body, &paper.fluid), 3.0, 300);
    assert!(a[sd] < b[sd], "steady descent: card {a:?} paper {b:?}");
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(
            (x - y).abs() < 0.08,
            "{}: card {a:?} paper {b:?}",
            Regime::ALL[i]
        );
    }
}

/// The primitive-motion sequence of each seed in `1..=seeds` for a preset from `height`.
fn sequences(preset: &Preset, height: f64, seeds: u64) -> Vec<Vec<Regime>> {
    let synth = Synthesizer::new(Database::builtin().segment_set()).with_markov(preset.markov());
    (1..=seeds)
        .map(|seed| {
            synth
                .synthesize(
                    &preset.body,
                    &preset.fluid,
                    &Release::from_height(height),
                    seed,
                )
                .unwrap()
                .pieces()
                .iter()
                .map(|p| p.regime)
                .collect()
        })
        .collect()
}

#[test]
fn the_same_seed_gives_different_bodies_unrelated_falls() {
    // Petal, paper and confetti share one region (tumbling) and so one chain: their
    // sequences come from nearly the same distribution and some seeds coincide by chance.
    // Unrelated random streams coincide as often as independent draws do: Σ_s p_A(s) p_B(s),
    // estimated from each body's own sequence frequencies. A shared stream would make
    // every seed coincide.
    let n = 300u64;
    let runs: Vec<(&str, Vec<Vec<Regime>>)> = ["petal", "paper", "confetti"]
        .iter()
        .map(|&name| (name, sequences(&Preset::by_name(name).unwrap(), 3.0, n)))
        .collect();
    fn frequencies(seqs: &[Vec<Regime>]) -> BTreeMap<&[Regime], f64> {
        let mut f: BTreeMap<&[Regime], f64> = BTreeMap::new();
        for s in seqs {
            *f.entry(s.as_slice()).or_default() += 1.0 / seqs.len() as f64;
        }
        f
    }
    for i in 0..runs.len() {
        for j in i + 1..runs.len() {
            let (fa, fb) = (frequencies(&runs[i].1), frequencies(&runs[j].1));
            let chance: f64 = fa
                .iter()
                .map(|(s, p)| p * fb.get(s).copied().unwrap_or(0.0))
                .sum();
            let same = runs[i]
                .1
                .iter()
                .zip(&runs[j].1)
                .filter(|(a, b)| a == b)
                .count() as f64;
            let expected = chance * n as f64;
            let sd = (expected * (1.0 - chance)).sqrt();
            assert!(
                (same - expected).abs() < 4.0 * sd + 2.0,
                "{} and {}: {same} of {n} seeds share a sequence, {expected:.1} by chance",
                runs[i].0,
                runs[j].0
            );
        }
    }
}

/// Prints the mixes quoted in `docs/physics.md#reference-body`:
/// `cargo test --test integration body_motion::print_mixes -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_mixes() {
    let mut bodies: Vec<(&str, FallParams)> = ["petal", "paper", "confetti"]
        .iter()
        .map(|&name| {
            let preset = Preset::by_name(name).unwrap();
            (name, params(&preset.body, &preset.fluid))
        })
        .collect();
    bodies.push(("card", params(&card(), &Fluid::AIR_20C)));
    bodies.push(("plate", params(&plate(), &Fluid::WATER_20C)));
    for (name, p) in bodies {
        for (label, q) in [
            (
                "chain alone",
                FallParams {
                    regime_mix: None,
                    ..p
                },
            ),
            ("default", p),
        ] {
            let m = time_shares(&q, 3.0, 1000);
            println!(
                "| {name} | {label} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                m[0], m[1], m[2], m[3], m[4], m[5]
            );
        }
    }
}
