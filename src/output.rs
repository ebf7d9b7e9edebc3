//! Writing outputs safely: through a temporary file in the same folder, renamed into
//! place, so that a killed command leaves the old output or none, never a partial
//! one; and never onto one of the command's inputs.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A kind of file a command writes: the extension its path must end in, and what the
/// refusal calls it.
pub struct OutputFormat {
    pub extension: &'static str,
    pub what: &'static str,
}

pub const BVH_FILE: OutputFormat = OutputFormat {
    extension: "bvh",
    what: "the BVH file to write",
};
pub const JSON_REPORT: OutputFormat = OutputFormat {
    extension: "json",
    what: "the report to write",
};
pub const JSON_MAP: OutputFormat = OutputFormat {
    extension: "json",
    what: "the map to write",
};
pub const MODEL_FILE: OutputFormat = OutputFormat {
    extension: "json",
    what: "the model file to write, which --corpus reads by its .json",
};

/// Refuses `output` unless it can be written as `format`: not a folder, not one of
/// `inputs` ([`refuse_overwriting_inputs`]), ending in the format's extension
/// ([`expect_extension`]).
pub fn check_output(output: &Path, format: &OutputFormat, inputs: &[PathBuf]) -> Result<()> {
    refuse_overwriting_inputs(output, inputs)?;
    expect_extension(output, format)
}

/// Refuses an output path that does not end in `.EXTENSION` (any case): a BVH written
/// as `out.png`, or a model as `model.txt` that `--corpus` would then not read as one.
pub fn expect_extension(output: &Path, format: &OutputFormat) -> Result<()> {
    let OutputFormat { extension, what } = format;
    let matches = output
        .extension()
        .is_some_and(|e| e.to_string_lossy().eq_ignore_ascii_case(extension));
    if !matches {
        bail!(
            "{}: expected a path ending in .{extension} ({what})",
            output.display()
        );
    }
    Ok(())
}

/// Refuses `output` if it is a folder (or ends in `/`), or names the same file as any
/// of `inputs`.
pub fn refuse_overwriting_inputs(output: &Path, inputs: &[PathBuf]) -> Result<()> {
    refuse_a_folder(output)?;
    let canonical_output = canonical_or_absolute(output);
    for input in inputs {
        if canonical_or_absolute(input) == canonical_output {
            bail!(
                "{}: refusing to write the output onto an input file",
                output.display()
            );
        }
    }
    Ok(())
}

/// Refuses an output path that names a folder: an existing one, or any path ending in
/// a separator (`out/`).
fn refuse_a_folder(output: &Path) -> Result<()> {
    let ends_in_separator = output
        .as_os_str()
        .to_string_lossy()
        .ends_with(std::path::is_separator);
    if output.is_dir() || ends_in_separator {
        bail!(
            "{}: a folder; expected the path of a file to write (such as {})",
            output.display(),
            output.join("NAME").display()
        );
    }
    Ok(())
}

fn canonical_or_absolute(path: &Path) -> PathBuf {
    if let Ok(canonical) = path.canonicalize() {
        return canonical;
    }
    // The file does not exist yet: canonicalise its folder.
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    let folder = parent
        .and_then(|p| p.canonicalize().ok())
        .or_else(|| std::env::current_dir().ok())
        .unwrap_or_default();
    folder.join(path.file_name().unwrap_or_default())
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, synced, then
/// renamed; then says `wrote PATH` on standard output (every command that writes a
/// file says so, through here).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically_quietly(path, bytes)?;
    say!("wrote {}", path.display());
    Ok(())
}

/// [`write_atomically`] without the `wrote PATH` line (for files a command keeps for
/// itself, such as a cache).
pub fn write_atomically_quietly(path: &Path, bytes: &[u8]) -> Result<()> {
    refuse_a_folder(path)?;
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&folder)
        .with_context(|| format!("{}: cannot create the folder", folder.display()))?;
    let file_name = path
        .file_name()
        .with_context(|| format!("{}: expected a file name", path.display()))?;
    let temporary = folder.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> std::io::Result<()> {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if let Err(error) = result {
        let _ = std::fs::remove_file(&temporary);
        return Err(error).with_context(|| format!("{}: cannot write", path.display()));
    }
    Ok(())
}

/// Writes `value` as pretty JSON (ending in a newline) through [`write_atomically`].
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .with_context(|| format!("{}: cannot write the report as JSON", path.display()))?;
    text.push('\n');
    write_atomically(path, text.as_bytes())
}
