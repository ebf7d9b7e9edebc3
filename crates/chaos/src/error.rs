//! The errors of chaotic variation: every bad parameter gets its own variant.

/// What went wrong while building a variation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChaosError {
    /// A parameter, an initial condition or the step is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NotFinite { what: String, value: f64 },
    /// A parameter outside its allowed range (a non-positive step, a zero stride ...).
    #[error("{what}: expected {expected}, got {got}")]
    OutOfRange {
        what: String,
        expected: String,
        got: String,
    },
    /// The trajectory left the escape radius (or stopped being finite): the system's
    /// parameters or initial condition do not give a bounded attractor.
    #[error(
        "the {system} trajectory from ({}, {}, {}) diverges: it leaves the bound |state| <= {bound:e} \
         at time {} (sample {sample}); choose parameters or an initial condition with a bounded attractor",
        short(*x), short(*y), short(*z), short(*time)
    )]
    Diverged {
        system: String,
        x: f64,
        y: f64,
        z: f64,
        bound: f64,
        time: f64,
        sample: usize,
    },
    /// The adaptive integrator gave up (step-size underflow, stiffness, too many steps).
    #[error("the Dopri5 integration failed: {0}")]
    Integration(String),
    /// A variation of zero units was asked for.
    #[error("the variation's length M must be at least 1 unit, got 0")]
    ZeroLength,
    /// The source has nothing to vary.
    #[error("the source is empty: {0}")]
    EmptySource(String),
    /// An unknown name (system, mapping, unit kind).
    #[error("unknown {what} {got:?}: expected one of {expected}")]
    UnknownName {
        what: &'static str,
        got: String,
        expected: &'static str,
    },
    /// A splice segment that does not parse or does not fit its clip.
    #[error("{segment}: {problem}")]
    Segment { segment: String, problem: String },
    /// Clips that cannot be brought onto one skeleton and frame time.
    #[error("{0}")]
    Skeletons(String),
    /// The k-d tree could not be built.
    #[error("the k-d tree could not be built: {0}")]
    Tree(String),
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, ChaosError>;

/// `value` if it is finite, else a [`ChaosError::NotFinite`] naming `what`.
pub(crate) fn require_finite(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ChaosError::NotFinite {
            what: what.to_string(),
            value,
        })
    }
}

/// A number as a message shows it: in full where that is short, else in scientific
/// notation (an initial condition of 1e300 is not 301 digits).
fn short(x: f64) -> String {
    let magnitude = x.abs();
    if magnitude != 0.0 && !(1e-4..1e9).contains(&magnitude) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}
