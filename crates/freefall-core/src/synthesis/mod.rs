//! Motion synthesis (thesis §3.4 and chapter 4): from a body, a fluid and a release to one
//! smooth trajectory that ends lying on the ground.
//!
//! - [`max_level`], [`sequence_count`]: which primitive motions a body may show (phase
//!   diagram level, eq 4.1, and the empirical rule for plates).
//! - [`MarkovChain`]: the Markov chain over primitive motions and its default matrix, counted
//!   from the thesis's tables (§4.2; [`thesis_observations`]).
//! - [`next_glide`], [`chaotic_scale`]: glide left or right at every turning point (§3.4.1,
//!   Table 3.1), the chaotic rescaling by Box–Muller (§3.4.3).
//! - [`motion_scale`], [`MotionScale`], [`flutter_swing`]: real frequencies, sizes and drifts
//!   of each motion (§4.4.1): swings and circles from the APW model's fluttering, drifts from
//!   the landing-distance Gaussians of Fig 4.5 ([`LANDING_CLASSES`], [`landing_distance_cdf`])
//!   of the fall's Table 4.1 class ([`landing_classes`]).
//! - [`model_descent`]: how fast each motion descends in the APW model; a fall's pieces share
//!   its mean, eq 2.15's U, in those proportions (`descent_speeds.rs`).
//! - [`RotationPattern`], [`choose_pattern`]: rotation patterns A–F (§4.4.2, Fig 4.6).
//! - [`BLEND_FRACTION`]: C0/C1 splicing of segments by the motion graph (§4.3, eqs 4.8–4.9).
//! - [`Trajectory`]: the result, cheap to sample per frame.
//! - [`Synthesizer`] puts it together; [`Preset`]: coin, leaf, petal, paper, confetti.
//!
//! How each rule was read from the thesis (and where physics overrides it) is written at the
//! top of the source file that implements it (`synthesis/markov.rs`, `amplitude.rs`,
//! `landing_distances.rs`, `sequence_class.rs`, `rotation_patterns.rs`, `motion_graph.rs`, …);
//! `cargo doc --document-private-items` renders them.

mod amplitude;
mod descent_speeds;
mod error;
mod fall_params;
mod landing_distances;
mod levels;
mod markov;
mod motion_graph;
mod presets;
mod reference_bodies;
mod rotation_patterns;
mod search_tree;
mod sequence_class;
mod synthesizer;
mod trajectory;

pub use amplitude::{
    deviation_class, flutter_swing, motion_scale, plate_tumbling_glide, spatial_deviation,
    tumbling_amplitude, tumbling_deviation, tumbling_equivalent_inertia, Extent, FlutterSwing,
    MotionScale, ANCHOR_TURN_RATE, APW_CRITICAL_INERTIA, APW_FLUTTER, APW_TUMBLING_GLIDE,
    APW_TUMBLING_PERIOD, CHAOTIC_PEAK_SPEED, DEVIATION_COEFFICIENT, DISK_STROUHAL,
    DISK_TUMBLING_GLIDE, MAX_TURN_RATE, ORBIT_SPEED_RATIO, TUMBLING_D1, TUMBLING_D2,
    TUMBLING_RATE_COEFFICIENT,
};
pub use descent_speeds::{
    model_descent, APW_CHAOTIC_DESCENT, APW_FLUTTER_DESCENT, APW_TUMBLING_DESCENT,
    BROADSIDE_DESCENT,
};
pub use error::{MarkovError, SynthesisError};
pub use fall_params::{FallParams, MIN_MIX_SHARE};
pub use landing_distances::{
    landing_distance_cdf, landing_distance_density, ClassGaussian, LANDING_CLASSES,
    LANDING_REFERENCE_HEIGHT,
};
pub use levels::{max_level, sequence_count};
pub use markov::{
    chapter_6_falls, count_transitions, table_4_1_observations, table_6_1_observations,
    thesis_observations, MarkovChain, Observation, ROW_SUM_TOLERANCE,
};
pub use motion_graph::BLEND_FRACTION;
pub use presets::Preset;
pub use rotation_patterns::{choose_pattern, BodyAxis, RotationPattern, V1_FROUDE, V2_FROUDE};
pub use search_tree::{
    chaotic_scale, is_near_vertical, next_glide, CHAOTIC_LOG10_SIGMA, NEAR_VERTICAL_TILT,
};
pub use sequence_class::landing_classes;
pub use synthesizer::{Release, Synthesizer, DEFAULT_SAMPLE_RATE, MAX_SEGMENTS};
pub use trajectory::{Piece, Trajectory, TrajectorySample, MAX_SAMPLES, MAX_SAMPLE_RATE};
