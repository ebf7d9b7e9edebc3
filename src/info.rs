//! `choreo info`: what each clip holds.

use crate::cli::InfoArgs;
use crate::counted::counted;
use anyhow::Result;
use choreo_motion::load::{find_clip_files, load_clip};
use choreo_motion::up::{settle_up, UpAxis};
use serde::Serialize;

#[derive(Serialize)]
struct ClipInfo {
    path: String,
    name: String,
    joints: usize,
    frames: usize,
    fps: f64,
    duration_s: f64,
    /// The file's vertical axis as read: "y", or "z" (turned onto Y up).
    up: &'static str,
}

/// Describes every clip it can read (with --json, always one JSON array, empty where
/// none could be read); then reports each path or file it cannot, one line each on
/// stderr, and fails (exit 2) if there was any, so that one bad file does not hide the
/// rest of a folder.
pub fn run(args: &InfoArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    // Read as the file is, then turned as --up says, to say which it was.
    let as_in_the_file = choreo_motion::load::LoadOptions {
        up: UpAxis::Y,
        ..options.clone()
    };
    let mut infos = Vec::new();
    let mut errors: Vec<anyhow::Error> = Vec::new();
    for path in &args.paths {
        let files = match find_clip_files(std::slice::from_ref(path)) {
            Ok(files) => files,
            Err(error) => {
                errors.push(error.into());
                continue;
            }
        };
        for file in files {
            match load_clip(&file, &as_in_the_file) {
                Ok(mut clip) => infos.push(ClipInfo {
                    up: if settle_up(&mut clip, options.up) {
                        "z"
                    } else {
                        "y"
                    },
                    path: file.display().to_string(),
                    name: clip.name.clone(),
                    joints: clip.skeleton.len(),
                    frames: clip.frames(),
                    fps: clip.fps(),
                    duration_s: clip.duration_s(),
                }),
                Err(error) => errors.push(error.into()),
            }
        }
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&infos)?);
    } else {
        for info in &infos {
            let up = match info.up {
                "z" => ", Z up in the file (read turned onto Y up; --up y keeps it)",
                _ => "",
            };
            say!(
                "{}: {}, {} at {:.3} fps, {:.3} s{up}",
                info.path,
                counted(info.joints, "joint", "joints"),
                counted(info.frames, "frame", "frames"),
                info.fps,
                info.duration_s
            );
        }
    }
    if errors.is_empty() {
        return Ok(());
    }
    for error in &errors {
        crate::report(error);
    }
    Err(crate::Reported.into())
}
