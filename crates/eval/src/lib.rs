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
//! - [`dance`]: whole clips judged as dance-generation papers do: kinetic and geometric
//!   features of fixed-length segments, FID_k, FID_g, Div_k, Div_g and EDGE's PFC.
//! - [`variation`]: chaotic variations of each source over offsets, systems, mappings,
//!   units and seeds, raw and smoothed by the methods handed in, beside the source and
//!   a random shuffle with as many boundaries ([`variation::evaluate_variations`]).
//!
//! ```
//! use choreo_eval::{evaluate, Interpolation, Protocol, ZeroVelocity};
//! use choreo_motion::inbetween::Inbetween;
//! use choreo_motion::{Channel, Clip, Joint, Pose, Skeleton};
//! use glam::{DQuat, DVec3};
//!
//! // A root and a swinging limb, 200 frames at 30 fps.
//! let joint = |name: &str, parent, offset| Joint {
//!     name: String::from(name), parent, offset, end_site: None,
//!     channels: vec![Channel::Xposition, Channel::Yposition, Channel::Zposition,
//!                    Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
//! };
//! let skeleton = Skeleton::new(vec![
//!     joint("pelvis", None, DVec3::new(0.0, 90.0, 0.0)),
//!     joint("l_hip", Some(0), DVec3::new(10.0, 0.0, 0.0)),
//!     joint("l_knee", Some(1), DVec3::new(0.0, -45.0, 0.0)),
//! ]).unwrap();
//! let clip = |phase: f64| Clip {
//!     name: format!("swing {phase}"),
//!     skeleton: skeleton.clone(),
//!     frame_time: 1.0 / 30.0,
//!     poses: (0..200).map(|t| {
//!         let mut pose = Pose::rest(&skeleton);
//!         pose.root_position.z = 1.5 * t as f64;
//!         pose.rotations[1] = DQuat::from_rotation_x((0.2 * t as f64 + phase).sin());
//!         pose
//!     }).collect(),
//! };
//! let methods: [&dyn Inbetween; 2] = [&ZeroVelocity, &Interpolation];
//! let report = evaluate(&methods, &[clip(0.0)], &[clip(1.0)], &Protocol::default()).unwrap();
//! let zero = report.result("zero", 30).unwrap();
//! let interp = report.result("interp", 30).unwrap();
//! assert!(zero.l2p.unwrap() > interp.l2p.unwrap());
//! println!("{}", report.markdown());
//! ```

pub mod dance;
mod error;
mod evaluate;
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
    MethodResult, ProtocolSummary, Published, Report, TruthReference, LAFAN1_PUBLISHED,
};
