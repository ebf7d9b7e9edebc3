//! The corpus roots: the only folders (and single files) whose clips the API reads.
//!
//! A piece is named by a root's index and a path relative to it. Absolute paths, `..`,
//! and any symbolic link on the way are refused, and the resolved file must still lie
//! under the root's canonical path (an AMC's ASF too); listing does not follow links
//! either.

use crate::error::{echoed, Result, StudioError};
use choreo_motion::load::clip_format;
use serde::Serialize;
use std::path::{Component, Path, PathBuf};

/// Clip files a root lists at most (a guard against huge trees).
pub const MAX_LISTED: usize = 5000;

/// One root: a folder, or a single clip file given on the command line.
#[derive(Debug, Clone)]
pub struct Root {
    /// As given (shown in the page and in reproducing commands).
    pub given: PathBuf,
    /// Canonical, for the containment check.
    canonical: PathBuf,
    is_file: bool,
}

/// A clip file under a root, as the page lists it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ListedPiece {
    pub root: usize,
    /// Relative to the root, `/`-separated (empty for a root that is a file).
    pub path: String,
    /// The file stem.
    pub name: String,
}

#[derive(Debug, Clone, Default)]
pub struct Roots {
    roots: Vec<Root>,
}

impl Roots {
    /// Roots from folders and clip files; each must exist.
    pub fn new(paths: &[PathBuf]) -> Result<Roots> {
        let mut roots = Vec::new();
        for given in paths {
            let canonical = given.canonicalize().map_err(|e| {
                StudioError::Invalid(format!(
                    "{}: cannot open a corpus root: {e}",
                    given.display()
                ))
            })?;
            roots.push(Root {
                given: given.clone(),
                is_file: canonical.is_file(),
                canonical,
            });
        }
        Ok(Roots { roots })
    }

    pub fn roots(&self) -> &[Root] {
        &self.roots
    }

    /// Every clip file under the roots (BVH and AMC; links are not followed), sorted.
    pub fn list(&self) -> Vec<ListedPiece> {
        let mut pieces = Vec::new();
        for (index, root) in self.roots.iter().enumerate() {
            if root.is_file {
                pieces.push(ListedPiece {
                    root: index,
                    path: String::new(),
                    name: stem(&root.given),
                });
                continue;
            }
            let mut found = Vec::new();
            walk(&root.canonical, &mut found);
            found.sort();
            for file in found.into_iter().take(MAX_LISTED) {
                let Ok(relative) = file.strip_prefix(&root.canonical) else {
                    continue;
                };
                let parts: Vec<String> = relative
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                pieces.push(ListedPiece {
                    root: index,
                    path: parts.join("/"),
                    name: stem(&file),
                });
            }
        }
        pieces
    }

    /// Root `root`, or why there is none.
    fn root(&self, root: usize) -> Result<&Root> {
        self.roots.get(root).ok_or_else(|| {
            StudioError::NotFound(format!(
                "corpus root {root}: there are {} roots",
                self.roots.len()
            ))
        })
    }

    /// The file a request names, refused unless it is a clip file inside the root.
    pub fn resolve(&self, root: usize, relative: &str) -> Result<PathBuf> {
        let refuse = |why: &str| {
            Err(StudioError::Refused(format!(
                "{}: refused, {why}; expected a clip path relative to a corpus root",
                echoed(relative)
            )))
        };
        let base = self.root(root)?;
        if base.is_file {
            if !relative.is_empty() {
                return refuse("the root is a single file");
            }
            return Ok(base.given.clone());
        }
        if relative.is_empty() {
            return refuse("empty path");
        }
        if relative.contains('\0') || relative.contains('\\') {
            return refuse("the path holds a NUL or a backslash");
        }
        let path = Path::new(relative);
        if path.is_absolute() || relative.starts_with('/') {
            return refuse("absolute paths are not served");
        }
        let mut resolved = base.canonical.clone();
        for component in path.components() {
            match component {
                Component::Normal(part) => {
                    resolved.push(part);
                    let metadata = std::fs::symlink_metadata(&resolved).map_err(|_| {
                        StudioError::NotFound(format!(
                            "{}: no such file under corpus root {}",
                            relative,
                            base.given.display()
                        ))
                    })?;
                    if metadata.file_type().is_symlink() {
                        return refuse("symbolic links are not followed");
                    }
                }
                Component::CurDir => {}
                _ => return refuse("`..` and prefixes are not allowed"),
            }
        }
        let canonical = resolved
            .canonicalize()
            .map_err(|e| StudioError::NotFound(format!("{relative}: {e}")))?;
        if !canonical.starts_with(&base.canonical) || !canonical.is_file() {
            return refuse("not a file inside the root");
        }
        if clip_format(&canonical).is_none() {
            return refuse("not a .bvh or .amc file");
        }
        // Shown as the user gave the root, so that commands reproduce from the same place.
        Ok(base.given.join(path))
    }

    /// The path to read the ASF skeleton from that an AMC under `root` reads
    /// ([`choreo_motion::load::find_asf`]): refused unless it is a file inside the root
    /// and no symbolic link, and then its canonical path, the one checked. The ASF the
    /// operator named (`choreo studio --asf`) and one beside a root that is a single file
    /// are the operator's own, read as they are.
    pub fn check_skeleton(
        &self,
        root: usize,
        asf: &Path,
        operator_asf: Option<&Path>,
    ) -> Result<PathBuf> {
        let base = self.root(root)?;
        if base.is_file || operator_asf == Some(asf) {
            return Ok(asf.to_path_buf());
        }
        let name = asf.file_name().map(|n| n.to_string_lossy().into_owned());
        let refuse = |why: &str| {
            Err(StudioError::Refused(format!(
                "{}: the AMC's skeleton refused, {why}; expected an ASF inside the corpus root",
                echoed(name.as_deref().unwrap_or(""))
            )))
        };
        match std::fs::symlink_metadata(asf) {
            Ok(metadata) if metadata.file_type().is_symlink() => {
                return refuse("symbolic links are not followed")
            }
            Ok(_) => {}
            Err(_) => return refuse("no such file"),
        }
        match asf.canonicalize() {
            Ok(canonical) if canonical.starts_with(&base.canonical) => Ok(canonical),
            _ => refuse("not a file inside the root"),
        }
    }
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Clip files under `folder`, not following links.
fn walk(folder: &Path, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        let path = entry.path();
        if kind.is_dir() {
            walk(&path, found);
        } else if kind.is_file() && clip_format(&path).is_some() {
            found.push(path);
        }
        if found.len() > MAX_LISTED {
            return;
        }
    }
}
