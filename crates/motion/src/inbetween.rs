//! The in-betweening interface: one problem ([`Window`]) and the trait every method
//! implements ([`Inbetween`]).
//!
//! It lives here, below both the methods (choreo-tween) and the harness that judges them
//! (choreo-eval), so that neither depends on the other. Boundary smoothing takes any
//! method through the same trait.

use crate::Pose;
use crate::Skeleton;

/// One in-betweening problem, as a method sees it: the context frames (the last one is
/// the transition's start A), the target frame B, and how many frames to make between
/// them. Under the evaluation protocol the poses are already centred and turned to face
/// +Z at A.
pub struct Window<'a> {
    pub skeleton: &'a Skeleton,
    /// Seconds per frame (1/30 under the default protocol).
    pub frame_time: f64,
    /// The context frames, oldest first; `context.last()` is A. Ten under the protocol.
    pub context: &'a [Pose],
    /// The target frame B, which follows the last transition frame.
    pub target: &'a Pose,
    /// n: the number of frames to generate strictly between A and B.
    pub transition_frames: usize,
}

impl Window<'_> {
    /// The transition's start pose A (the last context frame).
    pub fn start(&self) -> Option<&Pose> {
        self.context.last()
    }
}

/// Why a method made no transition.
#[derive(Debug, thiserror::Error)]
pub enum InbetweenError {
    /// The window has no context frame, so no A.
    #[error("the window has no context frame (no start pose A)")]
    NoStart,
    /// A and B do not have the same joints.
    #[error("the start and target poses have different joint counts")]
    MismatchedPoses,
    /// The method's own error, kept with its source.
    #[error(transparent)]
    Method(Box<dyn std::error::Error + Send + Sync>),
}

/// An in-betweening method: makes the n frames strictly between A and B.
pub trait Inbetween: Send + Sync {
    /// The name the command line and reports use.
    fn name(&self) -> &str;
    /// The `window.transition_frames` frames between `window.start()` and
    /// `window.target`.
    fn inbetween(&self, window: &Window) -> Result<Vec<Pose>, InbetweenError>;
}
