//! The evaluation's error type.

/// What can go wrong when evaluating.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A method name that no method answers to.
    #[error("unknown method '{name}'; known methods: {}", known.join(", "))]
    UnknownMethod { name: String, known: Vec<String> },
    /// Clips that cannot be evaluated together, or a protocol that makes no sense.
    #[error("{0}")]
    Invalid(String),
    /// A method that could not be learned.
    #[error("{method}: {source}")]
    Learn {
        method: String,
        #[source]
        source: choreo_motion::inbetween::InbetweenError,
    },
    /// An error from the motion crate (loading, reducing, resampling).
    #[error(transparent)]
    Motion(#[from] choreo_motion::MotionError),
}

pub type Result<T> = std::result::Result<T, EvalError>;
