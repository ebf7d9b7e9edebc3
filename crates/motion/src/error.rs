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
    /// is shortened in the middle, keeping what was expected and how it ends; control
    /// and invisible characters a file held (a terminal's escape sequence, a byte order
    /// mark, a direction override) are shown escaped, `\u{1b}`, so that the one line
    /// says what was found and cannot restyle or reorder the terminal's text.
    pub fn parse(path: &Path, line: Option<usize>, expected: impl Into<String>) -> Self {
        MotionError::Parse {
            location: Location {
                path: path.to_path_buf(),
                line,
            },
            expected: shorten(escape_invisible(&expected.into())),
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

/// `text` with its control characters and the invisible format characters (zero-width
/// spaces and joiners, direction marks and overrides, the byte order mark) escaped.
fn escape_invisible(text: &str) -> String {
    let invisible = |c: char| {
        c.is_control()
            || matches!(c, '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2060}'..='\u{2069}' | '\u{feff}')
    };
    if !text.chars().any(invisible) {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if invisible(c) {
                format!("\\u{{{:x}}}", c as u32)
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn shorten(text: String) -> String {
    let count = text.chars().count();
    if count <= MAX_MESSAGE_CHARS {
        return text;
    }
    let head: String = text.chars().take(200).collect();
    let tail: String = text.chars().skip(count - 80).collect();
    format!("{head}[... {} characters ...]{tail}", count - 280)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_found_token_with_escape_sequences_or_invisible_characters_is_shown_escaped() {
        let error = MotionError::parse(
            Path::new("take.bvh"),
            Some(1),
            "'HIERARCHY', found '\u{1}\u{1b}[31mRED\u{202e}txt\u{feff}'",
        );
        assert_eq!(
            error.to_string(),
            r"take.bvh:1: 'HIERARCHY', found '\u{1}\u{1b}[31mRED\u{202e}txt\u{feff}'"
        );
        // Ordinary text, accents too, is left as it is.
        let plain =
            MotionError::parse(Path::new("pas.bvh"), Some(2), "a number, found 'développé'");
        assert_eq!(plain.to_string(), "pas.bvh:2: a number, found 'développé'");
    }
}
