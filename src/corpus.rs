//! `choreo corpus build|learn|stats`, and loading a `--corpus` argument.

use crate::cli::{
    CorpusArgs, CorpusBuildArgs, CorpusCommand, CorpusLearnArgs, CorpusStatsArgs, TweenMethodArgs,
    TweenMethodName,
};
use crate::counted::counted;
use crate::output::{check_output, refuse_overwriting_inputs, write_atomically, MODEL_FILE};
use anyhow::{bail, Context, Result};
use choreo_motion::load::{find_clip_files, LoadOptions};
use choreo_motion::Clip;
use choreo_tween::graph::{MotionGraph, DEFAULT_GRAPH_FPS};
use choreo_tween::learn::{learn_with_progress, LearnOptions, LearnProgress};
use choreo_tween::model::Model;
use choreo_tween::stats::{edge_stats, joint_stats, planted_fractions};
use std::path::PathBuf;

pub fn run(args: &CorpusArgs) -> Result<()> {
    match &args.command {
        CorpusCommand::Build(args) => run_build(args),
        CorpusCommand::Learn(args) => run_learn(args),
        CorpusCommand::Stats(args) => run_stats(args),
    }
}

use choreo_tween::corpus::{graph_from, load_reduced, Tweening};

/// A model from a `--corpus` argument (choreo_tween::corpus::model_from), with a bar on
/// standard error while it learns when `progress` is true.
pub fn model_from(paths: &[PathBuf], options: &LoadOptions, progress: bool) -> Result<Model> {
    let bar = crate::progress::bar("learning", progress);
    let model = choreo_tween::corpus::model_from(paths, options, &mut |p: LearnProgress| {
        crate::progress::advance(&bar, p.done, p.total)
    });
    bar.finish_and_clear();
    Ok(model?)
}

/// Learns a model, with a bar on standard error when `show` is true.
fn learn_showing_progress(clips: &[Clip], options: &LearnOptions, show: bool) -> Result<Model> {
    let bar = crate::progress::bar("learning", show);
    let model = learn_with_progress(clips, options, &mut |p: LearnProgress| {
        crate::progress::advance(&bar, p.done, p.total)
    });
    bar.finish_and_clear();
    Ok(model?)
}

/// The tweening method `method` from a `--corpus` argument (a bar while a model learns)
/// for clips on `target` (their main joints): a motion graph is learned at `fps` (the
/// clip's rate when smoothing or tweening), and on `target`'s roles where it has fewer
/// than the corpus ([`choreo_tween::corpus::tweening_for`]).
pub fn tweening_from(
    paths: &[PathBuf],
    options: &LoadOptions,
    method: TweenMethodArgs,
    fps: f64,
    target: &choreo_motion::Skeleton,
) -> Result<Tweening> {
    if method.path_weight.is_some() && method.method != TweenMethodName::MotionGraph {
        bail!(
            "--path-weight is a setting of --method motion-graph, not of {}",
            method.method.name()
        );
    }
    let bar = crate::progress::bar("learning", true);
    let tweening = choreo_tween::corpus::tweening_for(
        paths,
        options,
        method.method.name(),
        fps,
        target,
        &mut |p: LearnProgress| crate::progress::advance(&bar, p.done, p.total),
    );
    bar.finish_and_clear();
    let mut tweening = tweening.with_context(|| format!("--corpus {}", shown_paths(paths)))?;
    if let (Some(weight), Tweening::Graph(tweener)) = (method.path_weight, &mut tweening) {
        tweener.options.path_weight = weight;
    }
    Ok(tweening)
}

/// Paths as an error names them: all of a few, else the first three and how many more.
pub fn shown_paths(paths: &[PathBuf]) -> String {
    const SHOWN: usize = 3;
    let mut names: Vec<String> = paths
        .iter()
        .take(SHOWN)
        .map(|p| p.display().to_string())
        .collect();
    if paths.len() > SHOWN {
        names.push(format!("and {} more", paths.len() - SHOWN));
    }
    names.join(" ")
}

fn run_learn(args: &CorpusLearnArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let inputs = find_clip_files(&args.paths)?;
    check_output(&args.output, &MODEL_FILE, &inputs)?;
    if args.method == TweenMethodName::MotionGraph {
        if args.rate.is_some() || args.cell.is_some() {
            bail!(
                "--rate and --cell set the per-joint graphs of --method hermite or \
                 motionmind-literal; a motion graph takes every frame at --fps"
            );
        }
        let fps = args.fps.unwrap_or(DEFAULT_GRAPH_FPS);
        let graph = graph_from(&args.paths, &options, fps)?;
        write_atomically(&args.output, graph.to_json()?.as_bytes())?;
        say!(
            "{}: motion graph of {}, {} at {:.3} fps, {}",
            args.output.display(),
            counted(graph.clips.len(), "clip", "clips"),
            counted(graph.nodes(), "frame", "frames"),
            1.0 / graph.frame_time,
            counted(graph.edges.iter().map(Vec::len).sum(), "edge", "edges")
        );
        return Ok(());
    }
    if args.fps.is_some() {
        bail!(
            "--fps is the working rate of --method motion-graph; the per-joint graphs of \
             --method {} sample postures at --rate",
            args.method.name()
        );
    }
    let clips = load_reduced(&args.paths, &options)?;
    let defaults = LearnOptions::default();
    let learn_options = LearnOptions {
        posture_rate: args.rate.unwrap_or(defaults.posture_rate),
        cell_degrees: args.cell.unwrap_or(defaults.cell_degrees),
        ..defaults
    };
    let model = learn_showing_progress(&clips, &learn_options, true)?;
    write_atomically(&args.output, model.to_json()?.as_bytes())?;
    let states: usize = model.joints.iter().map(|j| j.states.len()).sum();
    say!(
        "{}: {}, {} at {} Hz, {}, {} ({} degree cells)",
        args.output.display(),
        counted(model.clips, "clip", "clips"),
        counted(model.postures, "posture", "postures"),
        model.posture_rate,
        counted(model.joints.len(), "joint", "joints"),
        counted(states, "state", "states"),
        model.cell_degrees
    );
    Ok(())
}

/// `corpus stats` of a motion graph: its size, its edges by kind and their costs.
fn graph_stats(graph: &MotionGraph, json: bool) -> Result<()> {
    let rows: Vec<serde_json::Value> = edge_stats(graph)
        .into_iter()
        .map(|s| serde_json::json!({"kind": format!("{:?}", s.kind).to_lowercase(), "edges": s.edges, "mean_cost": s.mean_cost}))
        .collect();
    let planted = planted_fractions(graph);
    if json {
        let value = serde_json::json!({
            "format": graph.format, "format_version": graph.format_version,
            "clips": graph.clips.len(), "nodes": graph.nodes(), "fps": 1.0 / graph.frame_time,
            "body_height": graph.body_height, "successor_step": graph.successor_step,
            "frame_change_p99_deg": graph.frame_change_p99.to_degrees(),
            "root_speed_p99": graph.root_speed_p99, "planted_fraction": planted, "edges": rows,
        });
        say!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    say!(
        "motion graph (format {} v{}): {}, {} at {:.3} fps; body height {:.1}; corpus p99 per-frame change {:.2} degrees at {} fps; root speed p99 {:.1}/s",
        graph.format,
        graph.format_version,
        counted(graph.clips.len(), "clip", "clips"),
        counted(graph.nodes(), "frame", "frames"),
        1.0 / graph.frame_time,
        graph.body_height,
        graph.frame_change_p99.to_degrees(),
        choreo_render::tick(1.0 / graph.frame_time),
        graph.root_speed_p99
    );
    let planted: Vec<String> = planted.iter().map(|p| format!("{:.2}", p)).collect();
    say!(
        "feet planted in fractions {} of frames (left, right)",
        planted.join(", ")
    );
    say!(
        "{:<11} {:>8} {:>10}  (costs in median successor steps, {:.4})",
        "edges",
        "count",
        "mean cost",
        graph.successor_step
    );
    for row in rows {
        say!(
            "{:<11} {:>8} {:>10.3}",
            row["kind"].as_str().unwrap_or(""),
            row["edges"],
            row["mean_cost"].as_f64().unwrap_or(0.0)
        );
    }
    Ok(())
}

fn run_stats(args: &CorpusStatsArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let is_graph_file = match args.paths.as_slice() {
        [single]
            if single
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json")) =>
        {
            let text = std::fs::read_to_string(single)
                .map_err(choreo_motion::plain_io_error)
                .with_context(|| single.display().to_string())?;
            MotionGraph::is_graph_json(&text)
        }
        _ => args.method == TweenMethodName::MotionGraph,
    };
    if is_graph_file {
        return graph_stats(
            &graph_from(&args.paths, &options, DEFAULT_GRAPH_FPS)?,
            args.json,
        );
    }
    let model = model_from(&args.paths, &options, false)?;
    let stats = joint_stats(&model);
    // The model keeps the change as a speed, measured between frames at CHANGE_RATE:
    // said per frame at that rate, as the motion graph's and the smoothing summary's.
    let rate = choreo_tween::learn::CHANGE_RATE;
    if args.json {
        // The motion graph's header fields where the two kinds share them.
        let value = serde_json::json!({
            "format_version": model.format_version,
            "clips": model.clips, "postures": model.postures,
            "posture_rate": model.posture_rate, "cell_degrees": model.cell_degrees,
            "fps": rate, "frame_change_p99_deg": (model.frame_change_p99 / rate).to_degrees(),
            "joints": stats,
        });
        say!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    say!(
        "{}, {} at {} Hz, {} degree cells; corpus p99 per-frame change {:.2} degrees at {} fps",
        counted(model.clips, "clip", "clips"),
        counted(model.postures, "posture", "postures"),
        model.posture_rate,
        model.cell_degrees,
        (model.frame_change_p99 / rate).to_degrees(),
        choreo_render::tick(rate)
    );
    say!(
        "{:<12} {:>6} {:>6} {:>5} {:>8} {:>9}  {:<24} components (sizes)",
        "joint",
        "states",
        "edges",
        "sccs",
        "largest",
        "out-deg",
        "table P(joint|parent)",
    );
    for s in &stats {
        let table = s.table.as_ref().map_or("-".to_string(), |t| {
            format!(
                "{}x{} ({} seen, {})",
                t.rows, t.columns, t.observed_entries, t.parent
            )
        });
        let sizes: Vec<String> = s.components.iter().take(8).map(|c| c.to_string()).collect();
        let more = if s.components.len() > 8 {
            format!(" +{} more", s.components.len() - 8)
        } else {
            String::new()
        };
        say!(
            "{:<12} {:>6} {:>6} {:>5} {:>8} {:>9.2}  {:<24} {}{}",
            s.name,
            s.states,
            s.edges,
            s.components.len(),
            s.components.first().copied().unwrap_or(0),
            s.mean_out_degree,
            table,
            sizes.join(" "),
            more
        );
    }
    Ok(())
}

fn run_build(args: &CorpusBuildArgs) -> Result<()> {
    let corpus = choreo_corpus::vocabulary::load_corpus(&args.folder)?;
    let files = choreo_corpus::bvh_files(&corpus, args.seed)?;
    let inputs = [
        args.folder.join(choreo_corpus::vocabulary::VOCABULARY_FILE),
        args.folder.join(choreo_corpus::vocabulary::PIECES_FILE),
    ];
    let mut seconds = 0.0;
    let mut postures = 0;
    for file in &files {
        let path = args.output.join(&file.file_name);
        refuse_overwriting_inputs(&path, &inputs)?;
        write_atomically(&path, file.text.as_bytes())?;
        seconds += file.duration_s;
        postures += file.postures;
    }
    say!(
        "{}: {}, {} at {} Hz, {seconds:.1} s at {} fps",
        args.output.display(),
        counted(files.len(), "clip", "clips"),
        counted(postures, "posture", "postures"),
        choreo_corpus::POSTURE_RATE,
        choreo_corpus::FPS
    );
    Ok(())
}
