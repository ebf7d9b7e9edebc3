//! Measures `motionmind` beside `zero` and `interp` on a corpus/test split.
//!
//! `cargo run --release --example evaluate_motionmind -- CORPUS,FILES TEST,FILES [KEY=VALUE...]`
//! where the lists are comma-separated files or folders and the optional settings
//! override tween options (residual, gain, decay, network, cell, rate, sweeps).

use choreo_eval::{evaluate, Interpolation, Protocol, ZeroVelocity};
use choreo_motion::inbetween::Inbetween;
use choreo_motion::load::{load_clips, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::resample::resample;
use choreo_motion::Clip;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::{TweenOptions, Tweener};
use std::path::PathBuf;

fn prepared(list: &str) -> Vec<Clip> {
    let paths: Vec<PathBuf> = list.split(',').map(PathBuf::from).collect();
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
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
    let mut learn_options = LearnOptions::default();
    let mut options = TweenOptions::default();
    for setting in &args[2..] {
        let (key, value) = setting.split_once('=').expect("KEY=VALUE");
        let v: f64 = value.parse().expect("a number");
        match key {
            "residual" => options.residual_weight = v,
            "sampled" => options.sample_residual_weight = v,
            "gain" => options.velocity_gain = v,
            "decay" => options.velocity_decay = v as i32,
            "network" => options.network_weight = v,
            "sweeps" => options.sweeps = v as usize,
            "cell" => learn_options.cell_degrees = v,
            "rate" => learn_options.posture_rate = v,
            _ => panic!("unknown setting {key}"),
        }
    }
    let began = std::time::Instant::now();
    let motionmind = Tweener::new(learn(&corpus, &learn_options).expect("learns"), options);
    eprintln!("learned in {:.2} s", began.elapsed().as_secs_f64());
    let methods: [&dyn Inbetween; 3] = [&ZeroVelocity, &Interpolation, &motionmind];
    let report = evaluate(&methods, &corpus, &test, &Protocol::default()).expect("evaluates");
    println!("{}", report.markdown());
}
