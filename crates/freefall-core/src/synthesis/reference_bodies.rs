//! The bodies the Markov chains' counts were measured on (§4.2): a chain describes how *those*
//! bodies fall, and the synthesizer moves other bodies away from it by their places on the
//! phase diagram ([`super::MarkovChain::reference`]).
//!
//! - The default chain is dominated by Razavi's (2010) ~6 300 drops of elliptical papers
//!   (Table 4.1), whose landing distances Fig 4.5 fits, and the thesis's own paper
//!   (Fig 6.7): the thesis's 8 × 2 cm paper ellipse, 80 g/m² paper (0.1 mm, 800 kg/m³), in
//!   air at 20 °C — the `paper` preset.
//! - The leaf chain counts Table 6.1 and the Fig 6.6 leaf: the thesis's 7.3 × 4.2 cm leaf,
//!   0.3 mm, 700 kg/m³, in air — the `leaf` preset.

use crate::body::{Body, Fluid, Shape};
use crate::phase_diagram::RegimeMix;

/// The thesis's paper ellipse in air (the `paper` preset's body and fluid).
pub(crate) fn thesis_paper() -> (Body, Fluid) {
    let ellipse = Shape::Ellipse {
        length: 0.08,
        width: 0.02,
    };
    let body = Body::new(ellipse, 0.0001, 800.0).expect("the reference paper is a thin plate");
    (body, Fluid::AIR_20C)
}

/// The thesis's leaf in air (the `leaf` preset's body and fluid).
pub(crate) fn thesis_leaf() -> (Body, Fluid) {
    let ellipse = Shape::Ellipse {
        length: 0.073,
        width: 0.042,
    };
    let body = Body::new(ellipse, 0.0003, 700.0).expect("the reference leaf is a thin plate");
    (body, Fluid::AIR_20C)
}

/// The phase-diagram mix of a reference body.
pub(crate) fn mix_of((body, fluid): (Body, Fluid)) -> RegimeMix {
    body.dimensionless(&fluid)
        .ok()
        .and_then(|d| d.regime_mix().ok())
        .expect("the reference bodies fall and lie on their diagram")
}

/// The Froude number of the reference paper ([`thesis_paper`]), which Fig 4.5's tumbling
/// glide belongs to ([`super::amplitude::plate_tumbling_glide`]).
pub(crate) fn thesis_paper_froude() -> f64 {
    let (body, fluid) = thesis_paper();
    body.dimensionless(&fluid)
        .expect("the reference paper falls")
        .froude
}
