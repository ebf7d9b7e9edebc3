//! Typed errors of choreo-tween.

use std::path::PathBuf;

/// Everything that can go wrong learning, loading or using a model.
#[derive(Debug, thiserror::Error)]
pub enum TweenError {
    /// The corpus gave nothing to learn from.
    #[error("empty corpus: {0}")]
    EmptyCorpus(String),
    /// Clips or poses whose skeletons do not match the model's.
    #[error("skeleton mismatch: {0}")]
    SkeletonMismatch(String),
    /// A parameter out of its range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// A model file written by another format version.
    #[error("{path}: model format version {found}, expected {expected}")]
    Version {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    /// A model file that ends early.
    #[error("{path}: the model file is truncated (it ends before the model does)")]
    Truncated { path: PathBuf },
    /// A model file that is not a model.
    #[error("{path}:{line}: expected a choreo-tween model ({message})")]
    Malformed {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// An in-betweening method's own error (smoothing with any method).
    #[error(transparent)]
    Inbetween(#[from] choreo_motion::inbetween::InbetweenError),
    /// A corpus file that cannot be read (the motion crate's message).
    #[error(transparent)]
    Motion(#[from] choreo_motion::MotionError),
    /// A corpus clip that cannot be reduced to the main joints.
    #[error("{path}: cannot reduce to the main joints: {source}")]
    Reduce {
        path: PathBuf,
        #[source]
        source: choreo_motion::MotionError,
    },
    /// A JSON file that is neither kind of model (a variation map, say).
    #[error("{path}: not a choreo model (neither a motion graph nor a per-joint model); expected a model written by `choreo corpus learn`")]
    NotAModel { path: PathBuf },
    /// A model file of the other kind than the method needs.
    #[error("{path}: {message}")]
    ModelKind { path: PathBuf, message: String },
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

pub type Result<T> = std::result::Result<T, TweenError>;
