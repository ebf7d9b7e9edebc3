//! Measures `motion-graph` with changed settings beside `interp` on a corpus/test split.
//!
//! `cargo run --release --example motion_graph -- CORPUS,FILES TEST,FILES [KEY=VALUE...]`
//! where the lists are comma-separated files or folders (AMC read at 120 fps) and the
//! settings override options: path (path weight), ik (0/1), start, end (cost weights),
//! starts, goals (candidates), neighbours, transition, hold, skip (penalties), blend,
//! contact (seconds), velocity (seconds).

use choreo_eval::{evaluate, Interpolation, Protocol};
use choreo_motion::inbetween::Inbetween;
use choreo_motion::load::{load_clips, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::resample::resample;
use choreo_motion::Clip;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::graph_tween::{GraphTweenOptions, GraphTweener};
use std::path::PathBuf;

fn prepared(list: &str) -> Vec<Clip> {
    let paths: Vec<PathBuf> = list.split(',').map(PathBuf::from).collect();
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
    };
    load_clips(&paths, &options)
        .expect("clips load")
        .iter()
        .map(|c| resample(&reduce_to_main_joints(c).expect("reduces"), 30.0).expect("resamples"))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let corpus = prepared(&args[0]);
    let test = prepared(&args[1]);
    let mut graph_options = GraphOptions::default();
    let mut options = GraphTweenOptions::default();
    for setting in &args[2..] {
        let (key, value) = setting.split_once('=').expect("KEY=VALUE");
        let v: f64 = value.parse().expect("a number");
        match key {
            "path" => options.path_weight = v,
            "ik" => options.foot_ik = v != 0.0,
            "start" => options.start_weight = v,
            "end" => options.end_weight = v,
            "starts" => options.start_candidates = v as usize,
            "goals" => options.goal_candidates = v as usize,
            "blend" => options.transition_blend_s = v,
            "contact" => options.contact_blend_s = v,
            "neighbours" => graph_options.neighbours = v as usize,
            "transition" => graph_options.transition_penalty = v,
            "hold" => graph_options.hold_penalty = v,
            "skip" => graph_options.skip_penalty = v,
            "velocity" => graph_options.velocity_seconds = v,
            _ => panic!("unknown setting {key}"),
        }
    }
    let began = std::time::Instant::now();
    let method = GraphTweener::new(
        MotionGraph::learn(&corpus, &graph_options).expect("learns"),
        options,
    );
    eprintln!("learned in {:.2} s", began.elapsed().as_secs_f64());
    let methods: [&dyn Inbetween; 2] = [&Interpolation, &method];
    let report = evaluate(&methods, &corpus, &test, &Protocol::default()).expect("evaluates");
    println!("{}", report.markdown());
}
