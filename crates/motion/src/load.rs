//! Loading clips by file extension: `.bvh`, or `.amc` with its ASF skeleton.

use crate::asf::{read_amc, read_asf, DEFAULT_AMC_FPS};
use crate::bvh::read_bvh;
use crate::clip::Clip;
use crate::error::{MotionError, Result};
use crate::up::{settle_up, UpAxis};
use std::path::{Path, PathBuf};

/// How to load clips whose files do not say everything.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadOptions {
    /// The ASF skeleton for AMC files that have none beside them (`--asf`).
    pub asf: Option<PathBuf>,
    /// The frame rate AMC files are read at (`--amc-fps`; default 120, the CMU rate).
    pub amc_fps: f64,
    /// Which way is up in the files (`--up`; default: Y, unless the figure stands
    /// along +Z in most of its frames); a Z-up clip is turned onto Y up as it is read.
    pub up: UpAxis,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            asf: None,
            amc_fps: DEFAULT_AMC_FPS,
            up: UpAxis::default(),
        }
    }
}

/// The two kinds of clip file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClipFormat {
    Bvh,
    Amc,
}

/// The format of a path by its extension (case-insensitive), if it is a clip file.
pub fn clip_format(path: &Path) -> Option<ClipFormat> {
    let extension = path.extension()?.to_string_lossy().to_ascii_lowercase();
    match extension.as_str() {
        "bvh" => Some(ClipFormat::Bvh),
        "amc" => Some(ClipFormat::Amc),
        _ => None,
    }
}

/// Loads one clip, named by its file stem.
pub fn load_clip(path: &Path, options: &LoadOptions) -> Result<Clip> {
    let mut clip = match clip_format(path) {
        Some(ClipFormat::Bvh) => read_bvh(path)?,
        Some(ClipFormat::Amc) => return load_amc(path, &find_asf(path, options)?, options),
        None => {
            return Err(MotionError::parse(
                path,
                None,
                "a motion file ending in .bvh or .amc",
            ))
        }
    };
    clip.name = clip_name(path);
    settle_up(&mut clip, options.up);
    Ok(clip)
}

/// Reads an AMC motion file with the ASF skeleton at `asf_path` (as [`load_clip`] does
/// with the one [`find_asf`] finds), at `options.amc_fps`; the clip is named after the
/// AMC file.
pub fn load_amc(path: &Path, asf_path: &Path, options: &LoadOptions) -> Result<Clip> {
    if clip_format(asf_path) == Some(ClipFormat::Amc) {
        return Err(MotionError::parse(
            asf_path,
            None,
            "an ASF skeleton for --asf, not an AMC motion file (the skeleton is the .asf file, e.g. 05.asf for 05_02.amc)",
        ));
    }
    let asf = read_asf(asf_path)?;
    let amc = read_amc(path, &asf)?;
    let mut clip = asf.clip(&amc, options.amc_fps, "")?;
    clip.name = clip_name(path);
    settle_up(&mut clip, options.up);
    Ok(clip)
}

/// A clip's name: its file's stem.
fn clip_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The ASF skeleton of an AMC file: the ASF named by the AMC's prefix before `_` in
/// its folder (`05_01.amc` uses `05.asf`), else the only ASF in its folder, else
/// `options.asf`.
pub fn find_asf(amc: &Path, options: &LoadOptions) -> Result<PathBuf> {
    // A mistyped --asf is an error even where an AMC does not need it.
    if let Some(asf) = options.asf.as_ref().filter(|asf| !asf.is_file()) {
        return Err(MotionError::io(
            asf,
            std::io::Error::from(std::io::ErrorKind::NotFound),
        ));
    }
    let folder = match amc.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let stem = amc
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let by_prefix = stem.split_once('_').map(|(prefix, _)| {
        let candidate = folder.join(format!("{prefix}.asf"));
        let upper = folder.join(format!("{prefix}.ASF"));
        if upper.is_file() && !candidate.is_file() {
            upper
        } else {
            candidate
        }
    });
    if let Some(candidate) = by_prefix.as_ref().filter(|c| c.is_file()) {
        return Ok(candidate.clone());
    }
    let mut in_folder: Vec<PathBuf> = std::fs::read_dir(&folder)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.is_file() && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("asf"))
                })
                .collect()
        })
        .unwrap_or_default();
    if in_folder.len() == 1 {
        return Ok(in_folder.remove(0));
    }
    if let Some(asf) = &options.asf {
        return Ok(asf.clone());
    }
    let found = if in_folder.is_empty() {
        "there is no ASF in its folder".to_string()
    } else {
        format!("its folder has {} ASF files", in_folder.len())
    };
    let looked_for = match &by_prefix {
        Some(candidate) => format!("there is no {} (named by its prefix)", candidate.display()),
        None => "its name has no prefix before '_' to name one".to_string(),
    };
    Err(MotionError::parse(
        amc,
        None,
        format!("an ASF skeleton for this AMC: {looked_for} and {found}; pass --asf FILE"),
    ))
}

/// The clip files among `paths`: files as given, folders searched recursively for
/// `.bvh` and `.amc` files (sorted). A folder without any is an error ("no clips").
pub fn find_clip_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found = Vec::new();
            collect_clip_files(path, &mut found)?;
            if found.is_empty() {
                return Err(MotionError::parse(
                    path,
                    None,
                    "a folder with clips (.bvh or .amc files), found no clips",
                ));
            }
            found.sort();
            files.extend(found);
        } else if path.is_file() {
            files.push(path.clone());
        } else {
            return Err(MotionError::io(
                path,
                std::io::Error::from(std::io::ErrorKind::NotFound),
            ));
        }
    }
    if files.is_empty() {
        return Err(MotionError::Invalid(
            "no clips: give motion files or folders".into(),
        ));
    }
    Ok(files)
}

fn collect_clip_files(folder: &Path, found: &mut Vec<PathBuf>) -> Result<()> {
    let entries = std::fs::read_dir(folder).map_err(|e| MotionError::io(folder, e))?;
    for entry in entries {
        let path = entry.map_err(|e| MotionError::io(folder, e))?.path();
        if path.is_dir() {
            collect_clip_files(&path, found)?;
        } else if clip_format(&path).is_some() {
            found.push(path);
        }
    }
    Ok(())
}

/// Loads every clip among `paths` (see [`find_clip_files`]), in order.
pub fn load_clips(paths: &[PathBuf], options: &LoadOptions) -> Result<Vec<Clip>> {
    find_clip_files(paths)?
        .iter()
        .map(|path| load_clip(path, options))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const BVH: &str = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n0 0 0\n0 0 10\n";
    const ASF: &str = ":units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    name leg\n    direction 0 -1 0\n    length 5\n    axis 0 0 0 XYZ\n    dof rx\n  end\n:hierarchy\n  begin\n    root leg\n  end\n";
    const AMC: &str = ":DEGREES\n1\nroot 0 5 0 0 0 0\nleg 10\n2\nroot 0 5 0 0 0 0\nleg 20\n3\nroot 0 5 0 0 0 0\nleg 30\n";

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("choreo-load-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn loads_by_extension_and_names_by_stem() {
        let dir = temp_dir("ext");
        std::fs::write(dir.join("walk.BVH"), BVH).unwrap();
        std::fs::write(dir.join("07.asf"), ASF).unwrap();
        std::fs::write(dir.join("07_02.amc"), AMC).unwrap();
        std::fs::write(dir.join("notes.txt"), "x").unwrap();
        let options = LoadOptions::default();
        let bvh = load_clip(&dir.join("walk.BVH"), &options).unwrap();
        assert_eq!((bvh.name.as_str(), bvh.frames()), ("walk", 2));
        let amc = load_clip(&dir.join("07_02.amc"), &options).unwrap();
        assert_eq!(
            (amc.name.as_str(), amc.frames(), amc.fps()),
            ("07_02", 3, 120.0)
        );
        let slow = LoadOptions {
            amc_fps: 30.0,
            ..LoadOptions::default()
        };
        assert_eq!(
            load_clip(&dir.join("07_02.amc"), &slow).unwrap().fps(),
            30.0
        );
        // An AMC read with the ASF it is given, as with the one found beside it.
        std::fs::write(
            dir.join("elsewhere.asf"),
            ASF.replace("length 5", "length 7"),
        )
        .unwrap();
        let given = load_amc(&dir.join("07_02.amc"), &dir.join("elsewhere.asf"), &options).unwrap();
        assert_eq!((given.name.as_str(), given.frames()), ("07_02", 3));
        assert_ne!(
            given.skeleton, amc.skeleton,
            "the given ASF's bone is longer"
        );
        let message = load_amc(&dir.join("07_02.amc"), &dir.join("07_02.amc"), &options)
            .unwrap_err()
            .to_string();
        assert!(message.contains("not an AMC motion file"), "{message}");
        let message = load_clip(&dir.join("notes.txt"), &options)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("notes.txt") && message.contains(".bvh or .amc"),
            "{message}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn amc_finds_its_asf_by_prefix_then_alone_then_by_option() {
        let dir = temp_dir("asf");
        std::fs::write(dir.join("07.asf"), ASF).unwrap();
        std::fs::write(dir.join("other.asf"), ASF).unwrap();
        std::fs::write(dir.join("07_02.amc"), AMC).unwrap();
        std::fs::write(dir.join("take.amc"), AMC).unwrap();
        let options = LoadOptions::default();
        assert_eq!(
            find_asf(&dir.join("07_02.amc"), &options).unwrap(),
            dir.join("07.asf")
        );
        // Two ASF files and no prefix match: an error that says to pass --asf ...
        let message = find_asf(&dir.join("take.amc"), &options)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("take.amc") && message.contains("--asf"),
            "{message}"
        );
        // ... or the one given.
        let given = LoadOptions {
            asf: Some(dir.join("other.asf")),
            ..LoadOptions::default()
        };
        assert_eq!(
            find_asf(&dir.join("take.amc"), &given).unwrap(),
            dir.join("other.asf")
        );
        // A mistyped --asf is refused even where the AMC has its own beside it.
        let mistyped = LoadOptions {
            asf: Some(dir.join("0.asf")),
            ..LoadOptions::default()
        };
        let message = find_asf(&dir.join("07_02.amc"), &mistyped)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("0.asf") && message.contains("no such file or folder"),
            "{message}"
        );
        std::fs::remove_file(dir.join("07.asf")).unwrap();
        assert_eq!(
            find_asf(&dir.join("07_02.amc"), &options).unwrap(),
            dir.join("other.asf")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn finds_clip_files_recursively_sorted() {
        let dir = temp_dir("find");
        std::fs::create_dir_all(dir.join("b/c")).unwrap();
        std::fs::create_dir_all(dir.join("empty")).unwrap();
        std::fs::write(dir.join("b/c/z.bvh"), BVH).unwrap();
        std::fs::write(dir.join("b/a.bvh"), BVH).unwrap();
        std::fs::write(dir.join("b/readme.md"), "x").unwrap();
        let files = find_clip_files(&[dir.join("b")]).unwrap();
        assert_eq!(files, [dir.join("b/a.bvh"), dir.join("b/c/z.bvh")]);
        let message = find_clip_files(&[dir.join("empty")])
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("empty") && message.contains("no clips"),
            "{message}"
        );
        assert!(find_clip_files(&[dir.join("missing.bvh")]).is_err());
        let clips = load_clips(&[dir.join("b")], &LoadOptions::default()).unwrap();
        assert_eq!(clips.len(), 2);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
