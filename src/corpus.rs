//! `choreo corpus build|learn|stats`, and loading a `--corpus` argument.

use crate::cli::{CorpusArgs, CorpusBuildArgs, CorpusCommand, CorpusLearnArgs, CorpusStatsArgs};
use crate::output::{refuse_overwriting_inputs, write_atomically};
use anyhow::{bail, Context, Result};
use choreo_motion::load::{find_clip_files, load_clip, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::Clip;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::stats::joint_stats;
use choreo_tween::Model;
use std::path::PathBuf;

pub fn run(args: &CorpusArgs) -> Result<()> {
    match &args.command {
        CorpusCommand::Build(args) => run_build(args),
        CorpusCommand::Learn(args) => run_learn(args),
        CorpusCommand::Stats(args) => run_stats(args),
    }
}

/// Loads motion files and reduces them to the main joints. Errors name the file: one
/// that cannot be reduced, or whose main joints differ from the first file's.
pub fn load_reduced(paths: &[PathBuf], options: &LoadOptions) -> Result<Vec<Clip>> {
    let files = find_clip_files(paths)?;
    let mut clips: Vec<Clip> = Vec::with_capacity(files.len());
    for file in &files {
        let clip = load_clip(file, options)?;
        let reduced = reduce_to_main_joints(&clip)
            .with_context(|| format!("{}: cannot reduce to the main joints", file.display()))?;
        if let Some(first) = clips.first() {
            if !reduced.skeleton.same_topology(&first.skeleton) {
                bail!(
                    "{}: its main joints ({}) differ from those of {} ({}); a corpus needs one skeleton",
                    file.display(),
                    reduced.skeleton.len(),
                    files[0].display(),
                    first.skeleton.len()
                );
            }
        }
        clips.push(reduced);
    }
    Ok(clips)
}

/// A model from a `--corpus` argument: one `.json` model file, or motion files and
/// folders learned with the default options.
pub fn model_from(paths: &[PathBuf], options: &LoadOptions, progress: bool) -> Result<Model> {
    if let [single] = paths {
        if single
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            return Ok(Model::load(single)?);
        }
    }
    let clips = load_reduced(paths, options)?;
    let learn_options = LearnOptions {
        progress,
        ..LearnOptions::default()
    };
    Ok(learn(&clips, &learn_options)?)
}

fn run_learn(args: &CorpusLearnArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let inputs = find_clip_files(&args.paths)?;
    refuse_overwriting_inputs(&args.output, &inputs)?;
    let clips = load_reduced(&args.paths, &options)?;
    let learn_options = LearnOptions {
        posture_rate: args.rate,
        cell_degrees: args.cell,
        progress: true,
        ..LearnOptions::default()
    };
    let model = learn(&clips, &learn_options)?;
    write_atomically(&args.output, model.to_json()?.as_bytes())?;
    let states: usize = model.joints.iter().map(|j| j.states.len()).sum();
    println!(
        "{}: {} clips, {} postures at {} Hz, {} joints, {} states ({} degree cells)",
        args.output.display(),
        model.clips,
        model.postures,
        model.posture_rate,
        model.joints.len(),
        states,
        model.cell_degrees
    );
    Ok(())
}

fn run_stats(args: &CorpusStatsArgs) -> Result<()> {
    let model = model_from(&args.paths, &crate::load_options(&args.amc), false)?;
    let stats = joint_stats(&model);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&stats)?);
        return Ok(());
    }
    println!(
        "{} clips, {} postures at {} Hz, {} degree cells; corpus p99 per-frame change {:.1} deg/s",
        model.clips,
        model.postures,
        model.posture_rate,
        model.cell_degrees,
        model.frame_change_p99.to_degrees()
    );
    println!(
        "{:<12} {:>6} {:>6} {:>5} {:>8} {:>9}  {:<24} components (sizes)",
        "joint", "states", "edges", "sccs", "largest", "out-deg", "table P(joint|parent)",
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
        println!(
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
    let corpus = choreo_corpus::load_corpus(&args.folder)?;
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
    println!(
        "{}: {} clips, {postures} postures at {} Hz, {seconds:.1} s at {} fps",
        args.output.display(),
        files.len(),
        choreo_corpus::POSTURE_RATE,
        choreo_corpus::FPS
    );
    Ok(())
}
