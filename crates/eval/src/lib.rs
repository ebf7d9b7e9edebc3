//! choreo-eval: in-betweening measured under the LAFAN1 protocol (Harvey et al.
//! 2020), adapted to our data.
//!
//! - [`Protocol`]: windows of 10 context, n transition and 1 target frames every 40
//!   frames at 30 fps, each centred and turned to face +Z at its last context frame.
//! - [`metrics`]: L2Q, L2P (z-scored with the training windows' statistics) and NPSS,
//!   over the n transition frames after forward kinematics.
//! - [`plausibility`]: foot skating, joint-range violations against the corpus, and
//!   the jumps at the transition's two ends against the corpus's per-frame change.
//! - [`ZeroVelocity`] and [`Interpolation`]: the two baselines, and the
//!   [`MethodRegistry`] that makes methods by name. Every method implements
//!   [`choreo_motion::inbetween::Inbetween`]; this crate depends on none of them (the
//!   binary registers choreo-tween's).
//! - [`evaluate()`]: every method at every length on the same windows, timed, into a
//!   [`Report`] (JSON through serde, markdown tables beside the published LAFAN1 ratios).
//! - [`intervals`]: how sure a ratio between two methods is (a paired bootstrap over
//!   the test windows).
//! - [`dance`]: whole clips judged as dance-generation papers do: kinetic and geometric
//!   features of fixed-length segments, FID_k, FID_g, Div_k, Div_g and EDGE's PFC.
//! - [`variation`]: chaotic variations of each source over offsets, systems, mappings,
//!   units and seeds, raw and smoothed by the methods handed in, beside the source and
//!   a random shuffle with as many boundaries ([`variation::evaluate_variations`]).
//!
//! ```
//! use choreo_eval::{evaluate, Interpolation, Protocol, ZeroVelocity};
//! use choreo_motion::inbetween::Inbetween;
//! use choreo_motion::synthetic::walking_clip;
//!
//! // The synthetic humanoid walking 200 frames at 30 fps: corpus and test on two headings.
//! let (corpus, test) = ([walking_clip(200, 0.0)], [walking_clip(200, 1.0)]);
//! let methods: [&dyn Inbetween; 2] = [&ZeroVelocity, &Interpolation];
//! let report = evaluate(&methods, &corpus, &test, &Protocol::default()).unwrap();
//! let zero = report.result("zero", 30).unwrap();
//! let interp = report.result("interp", 30).unwrap();
//! assert!(zero.l2p.unwrap() > interp.l2p.unwrap());
//! println!("{}", report.markdown());
//! ```

pub mod dance;
mod error;
mod evaluate;
pub mod intervals;
mod method;
pub mod metrics;
pub mod plausibility;
mod protocol;
mod report;
pub mod variation;

pub use error::{EvalError, Result};
pub use evaluate::{evaluate, evaluate_with, CorpusStatistics};
pub use method::{Interpolation, Learner, MethodRegistry, ZeroVelocity};
pub use protocol::{
    extract_windows, facing, normalise_window, prepare_clip, ExtractedWindow, Normalisation,
    Protocol,
};
pub use report::{
    DescribedReport, MethodResult, ProtocolSummary, Published, Report, ReportFile, TruthReference,
    WindowScore, LAFAN1_PUBLISHED, REPORT_UNITS,
};
