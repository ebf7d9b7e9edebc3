//! choreo-tween: corpus-based in-betweening after MotionMind (Bradley and Stuart).
//!
//! [`learn`](learn::learn) turns corpus clips (reduced to the main joints) into a
//! [`Model`](model::Model): per joint a quantizer (occupied cells of a grid on the log map, each
//! represented by the mean of its corpus rotations) and a transition graph (edges
//! between the states of consecutive postures, weighted by `-ln P`), the body's Bayesian
//! network (`P(child state | parent state)` along the skeleton tree from the pelvis),
//! a duration prior, and the corpus's ranges and per-frame change.
//! A [`Tweener`] searches, for every joint, a path of states from A's to B's of one
//! common length (SMA* on a time-expanded graph, coupled through the network by
//! coordinate descent), and turns the paths into frames that start exactly at A and end
//! exactly at B; it is also an [`Inbetween`](choreo_motion::inbetween::Inbetween)
//! method ([`method`]). [`smooth`] replaces jarring boundaries of a clip by tweens, or
//! by any method's in-betweens.
//!
//! ```
//! use choreo_tween::learn::{learn, LearnOptions};
//! use choreo_motion::synthetic::dance_clip;
//! use choreo_tween::{TweenOptions, TweenRequest, Tweener};
//!
//! let corpus: Vec<_> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
//! let model = learn(&corpus, &LearnOptions::default()).unwrap();
//! let tweener = Tweener::new(model, TweenOptions::default());
//! let take = dance_clip(7, 120, 30.0);
//! let tween = tweener
//!     .tween(&TweenRequest {
//!         skeleton: &take.skeleton,
//!         frame_time: take.frame_time,
//!         context: &take.poses[0..10],
//!         target: &take.poses[100],
//!         frames: Some(15),
//!         sample_seed: None,
//!     })
//!     .unwrap();
//! assert_eq!(tween.poses.len(), 17);
//! assert_eq!(tween.poses[0], take.poses[9]);
//! assert_eq!(tween.poses[16], take.poses[100]);
//! ```

pub mod corpus;
mod error;
mod glitch;
pub mod graph;
pub mod graph_search;
mod graph_tween;
pub mod learn;
pub mod method;
pub mod model;
pub mod profile;
pub mod pruning;
pub mod seams;
pub mod search;
pub mod smooth;
pub mod stats;
mod tween;

pub use error::{Result, TweenError};
pub use graph_tween::{
    mean_around, AveragedPath, Borrowed, GraphTween, GraphTweenOptions, GraphTweener, PathSource,
};
pub use tween::{
    context_before, JointPath, JointProblem, Tween, TweenOptions, TweenRequest, Tweener,
    CONTEXT_FRAMES, MAX_FRAMES_BETWEEN,
};
