//! `choreo demo`: the main flow on the authored corpus, as the commands a user would run
//! (corpus build, corpus learn, vary, smooth, plot), then a summary of the boundaries.

use crate::cli::{Cli, DemoArgs};
use anyhow::{bail, Context, Result};
use choreo_motion::{quat, Clip};
use clap::Parser;
use std::path::Path;

/// Runs one choreo command line, as typed.
fn step(words: &[String]) -> Result<()> {
    let cli =
        Cli::try_parse_from(std::iter::once("choreo".to_string()).chain(words.iter().cloned()))
            .map_err(|e| {
                let text = e.to_string();
                anyhow::anyhow!("{}", text.lines().next().unwrap_or("bad arguments"))
            })?;
    crate::run(cli)
}

fn words(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

fn path(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

/// The largest rotation of any joint between frames `k - 1` and `k`, in degrees.
fn jump_at(clip: &Clip, k: usize) -> f64 {
    let (a, b) = (&clip.poses[k - 1], &clip.poses[k]);
    a.rotations
        .iter()
        .zip(&b.rotations)
        .map(|(p, q)| quat::angle_between(*p, *q).to_degrees())
        .fold(0.0, f64::max)
}

#[derive(serde::Deserialize)]
struct Boundaries {
    boundaries: Vec<usize>,
}

pub fn run(args: &DemoArgs) -> Result<()> {
    if !args.corpus.is_dir() {
        bail!(
            "{}: expected the authored corpus folder (run from the repository, or pass --corpus)",
            args.corpus.display()
        );
    }
    let out = &args.out;
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create the folder", out.display()))?;
    let corpus_dir = path(out, "corpus");
    let model = path(out, "model.json");
    let source = path(out, &format!("corpus/{}.bvh", args.piece));
    let varied = path(out, "varied.bvh");
    let smoothed = path(out, "smoothed.bvh");
    let map = path(out, "map.json");
    let corpus = args.corpus.display().to_string();

    step(&words(&["corpus", "build", &corpus, "-o", &corpus_dir]))?;
    if !Path::new(&source).is_file() {
        bail!(
            "{source}: the corpus has no piece '{}' (see {corpus_dir})",
            args.piece
        );
    }
    step(&words(&["corpus", "learn", &corpus_dir, "-o", &model]))?;
    step(&words(&["vary", &source, "-o", &varied, "--map", &map]))?;
    println!("wrote {varied} and {map}");
    step(&words(&[
        "smooth", &varied, "--corpus", &model, "--map", &map, "-o", &smoothed,
    ]))?;
    println!("wrote {smoothed}");

    let boundaries: Vec<usize> =
        serde_json::from_str::<Boundaries>(&std::fs::read_to_string(&map)?)
            .with_context(|| format!("{map}: expected the variation map"))?
            .boundaries;
    let options = choreo_motion::load::LoadOptions {
        asf: None,
        amc_fps: 120.0,
    };
    let raw_clip = choreo_motion::load::load_clip(Path::new(&varied), &options)?;
    let smooth_clip = choreo_motion::load::load_clip(Path::new(&smoothed), &options)?;
    let first = boundaries
        .iter()
        .copied()
        .find(|&b| b > 0 && b < raw_clip.frames())
        .unwrap_or(raw_clip.frames() / 2);
    let (from, to) = (
        first.saturating_sub(15),
        (first + 15).min(smooth_clip.frames() - 1),
    );
    let at = |k: usize| k.to_string();
    let plots: Vec<Vec<String>> = vec![
        words(&[
            "plot",
            "pose",
            &format!("{smoothed}@{first}"),
            "--view",
            "front",
            "--view",
            "side",
            "--view",
            "oblique",
            "-o",
            &path(out, "pose.png"),
        ]),
        words(&[
            "plot",
            "filmstrip",
            &smoothed,
            "--from",
            &at(from),
            "--to",
            &at(to),
            "--frames",
            "12",
            "-o",
            &path(out, "filmstrip.png"),
        ]),
        words(&[
            "plot",
            "filmstrip",
            &varied,
            "--boundary",
            &at(first),
            "--smoothed",
            &smoothed,
            "-o",
            &path(out, "filmstrip_boundary.png"),
        ]),
        words(&[
            "plot",
            "angles",
            &varied,
            "--smoothed",
            &smoothed,
            "--map",
            &map,
            "--joints",
            "r_hip,r_knee,l_shoulder",
            "-o",
            &path(out, "angles.png"),
        ]),
        words(&["plot", "map", &map, "-o", &path(out, "map.png")]),
        words(&["plot", "attractor", &map, "-o", &path(out, "attractor.png")]),
        words(&[
            "plot",
            "graph",
            &model,
            "--joint",
            "l_knee",
            "-o",
            &path(out, "graph.png"),
        ]),
        words(&[
            "plot",
            "anim",
            &varied,
            &smoothed,
            "--from",
            &at(from),
            "--to",
            &at((to + 30).min(smooth_clip.frames() - 1)),
            "--fps",
            "15",
            "-o",
            &path(out, "anim.gif"),
        ]),
    ];
    for plot in &plots {
        step(plot)?;
    }

    let inside: Vec<usize> = boundaries
        .iter()
        .copied()
        .filter(|&b| b > 0 && b < raw_clip.frames() && b < smooth_clip.frames())
        .collect();
    let largest = |clip: &Clip| inside.iter().map(|&k| jump_at(clip, k)).fold(0.0, f64::max);
    println!(
        "summary: {} boundaries; the largest joint jump at a boundary: {:.1} degrees before smoothing, {:.1} after",
        inside.len(),
        largest(&raw_clip),
        largest(&smooth_clip)
    );
    Ok(())
}
