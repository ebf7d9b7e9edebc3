//! Standard output that never loses work: what a command says there (`wrote PATH`,
//! tables, reports) is written with `say!`, which does not panic when the reader has
//! gone (`choreo plot ... | head -1`) or the output cannot be written (`> /dev/full`).
//! The command carries on and writes its files; a reader that closed the pipe is its
//! choice, but any other failure is reported when the command ends ([`check`]): exit 2.

use std::fmt;
use std::io::{self, Write};
use std::sync::Mutex;

/// The first failure to write to standard output, if any.
static FAILURE: Mutex<Option<io::Error>> = Mutex::new(None);

/// Writes `text` to standard output, unless an earlier write failed (then nothing more
/// is written: a report with lines missing in the middle would mislead).
pub fn write(text: fmt::Arguments) {
    let mut failure = FAILURE
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if failure.is_some() {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(error) = out.write_fmt(text).and_then(|()| out.flush()) {
        *failure = Some(error);
    }
}

/// The command's end: an error if standard output could not be written, other than
/// the reader having closed it.
pub fn check() -> anyhow::Result<()> {
    let failure = FAILURE
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    match failure.as_ref() {
        Some(error) if error.kind() != io::ErrorKind::BrokenPipe => {
            anyhow::bail!("cannot write to standard output: {error}")
        }
        _ => Ok(()),
    }
}

/// `println!` through [`write()`].
macro_rules! say {
    () => {
        $crate::stdout::write(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::stdout::write(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` through [`write()`].
macro_rules! say_text {
    ($($arg:tt)*) => {
        $crate::stdout::write(format_args!($($arg)*))
    };
}
