//! `choreo info`: what each clip holds.

use crate::cli::InfoArgs;
use crate::counted::counted;
use anyhow::Result;
use choreo_motion::load::{find_clip_files, load_clip};
use serde::Serialize;

#[derive(Serialize)]
struct ClipInfo {
    path: String,
    name: String,
    joints: usize,
    frames: usize,
    fps: f64,
    duration_s: f64,
}

pub fn run(args: &InfoArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut infos = Vec::new();
    for path in find_clip_files(&args.paths)? {
        let clip = load_clip(&path, &options)?;
        infos.push(ClipInfo {
            path: path.display().to_string(),
            name: clip.name.clone(),
            joints: clip.skeleton.len(),
            frames: clip.frames(),
            fps: clip.fps(),
            duration_s: clip.duration_s(),
        });
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&infos)?);
    } else {
        for info in &infos {
            println!(
                "{}: {}, {} at {:.3} fps, {:.3} s",
                info.path,
                counted(info.joints, "joint", "joints"),
                counted(info.frames, "frame", "frames"),
                info.fps,
                info.duration_s
            );
        }
    }
    Ok(())
}
