//! The one error type of the motion crate: every message names the file, the line
//! where there is one, and what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where an error was found: a file and, for text formats, a 1-based line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub path: PathBuf,
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}", self.path.display(), line),
            None => write!(f, "{}", self.path.display()),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    /// A file's content is not what its format promises.
    #[error("{location}: {expected}")]
    Parse {
        location: Location,
        expected: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A request that the data cannot satisfy (an unknown joint, mismatched skeletons, ...).
    #[error("{0}")]
    Invalid(String),
}

impl MotionError {
    /// `expected` beyond [`MAX_MESSAGE_CHARS`] (a huge quoted token from a corrupt file)
    /// is shortened in the middle, keeping what was expected and how it ends.
    pub fn parse(path: &Path, line: Option<usize>, expected: impl Into<String>) -> Self {
        MotionError::Parse {
            location: Location {
                path: path.to_path_buf(),
                line,
            },
            expected: shorten(expected.into()),
        }
    }

    pub fn io(path: &Path, source: std::io::Error) -> Self {
        MotionError::Io {
            path: path.to_path_buf(),
            source: plain_io_error(source),
        }
    }
}

/// `source` in the commands' words: a missing file or folder is "no such file or
/// folder" (not the system's "No such file or directory (os error 2)"), whichever crate
/// met it; any other error is kept as it is.
pub fn plain_io_error(source: std::io::Error) -> std::io::Error {
    if source.kind() == std::io::ErrorKind::NotFound {
        std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder")
    } else {
        source
    }
}

pub type Result<T> = std::result::Result<T, MotionError>;

/// The longest "what was expected" part of a parse error, in characters.
pub const MAX_MESSAGE_CHARS: usize = 300;

fn shorten(text: String) -> String {
    let count = text.chars().count();
    if count <= MAX_MESSAGE_CHARS {
        return text;
    }
    let head: String = text.chars().take(200).collect();
    let tail: String = text.chars().skip(count - 80).collect();
    format!("{head}[... {} characters ...]{tail}", count - 280)
}
