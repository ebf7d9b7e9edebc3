//! The studio's one error type: every message is the one line the CLI would print.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};

#[derive(Debug, thiserror::Error)]
pub enum StudioError {
    /// A file, setting or upload the crates refused (the crate's own message).
    #[error(transparent)]
    Motion(#[from] choreo_motion::MotionError),
    #[error(transparent)]
    Chaos(#[from] choreo_chaos::ChaosError),
    #[error(transparent)]
    Tween(#[from] choreo_tween::TweenError),
    #[error(transparent)]
    Render(#[from] choreo_render::RenderError),
    /// A request the studio will not serve: a path outside the corpus roots, a request
    /// addressed to another host (403).
    #[error("{0}")]
    Refused(String),
    /// A request body that is not the call's JSON (400).
    #[error("{0}")]
    BadRequest(String),
    /// A setting or upload the studio cannot use: an unknown method, a length or frame
    /// out of range, skeletons that differ (422, as the crates' own refusals).
    #[error("{0}")]
    Invalid(String),
    /// Something the request names that the studio does not hold (a piece, a result).
    #[error("{0}")]
    NotFound(String),
    /// An upload beyond the limits.
    #[error("{0}")]
    TooLarge(String),
}

pub type Result<T, E = StudioError> = std::result::Result<T, E>;

/// A name a request gave, as an error message echoes it: quoted, and cut to its first
/// 80 characters, so that a hostile name does not come back whole.
pub fn echoed(name: &str) -> String {
    const SHOWN: usize = 80;
    match name.char_indices().nth(SHOWN) {
        Some((cut, _)) => format!("{:?}... ({} bytes)", &name[..cut], name.len()),
        None => format!("{name:?}"),
    }
}

impl StudioError {
    /// The HTTP status of this error.
    pub fn status(&self) -> StatusCode {
        match self {
            StudioError::NotFound(_) => StatusCode::NOT_FOUND,
            StudioError::TooLarge(_) => StatusCode::PAYLOAD_TOO_LARGE,
            StudioError::Refused(_) => StatusCode::FORBIDDEN,
            StudioError::BadRequest(_) => StatusCode::BAD_REQUEST,
            // A setting the studio cannot use, and what the crates refused.
            _ => StatusCode::UNPROCESSABLE_ENTITY,
        }
    }

    /// The message on one line, as `choreo` prints it after `choreo: error: `.
    pub fn one_line(&self) -> String {
        self.to_string().replace('\n', " ")
    }
}

impl IntoResponse for StudioError {
    fn into_response(self) -> Response {
        let body = serde_json::json!({ "error": self.one_line() });
        (self.status(), axum::Json(body)).into_response()
    }
}

#[cfg(test)]
mod tests {
    use super::echoed;

    #[test]
    fn a_long_name_is_cut_and_a_short_one_kept() {
        assert_eq!(echoed("r3"), "\"r3\"");
        let long = "é".repeat(10_000);
        assert_eq!(
            echoed(&long),
            format!("{:?}... (20000 bytes)", "é".repeat(80))
        );
    }
}
