//! How long the default method's free-length tweens (no frame count asked) take against
//! the real motion: pairs A, B in held-out takes, B a random 3 to 15 (or LO to HI) frames
//! after A at the harness's 30 fps, the context the 9 frames before A; the tween's
//! duration over the real one (its median, geometric mean, 10th and 90th percentiles and
//! mean absolute logarithm), and how often each length was chosen. WEIGHT and TURN set
//! `duration_cost_weight` and `duration_turn_weight` (defaults 0.05 and 0.5).
//! `docs/algorithms.md` (the free length) reads it.
//!
//! ```text
//! cargo run --release --example free_length -- CORPUS,FILE,... TEST,FILE,... [LO HI [WEIGHT [TURN]]]
//! ```
use choreo_eval::{prepare_clip, Protocol};
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::Clip;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::{GraphTweenOptions, GraphTweener, TweenRequest};
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Pairs drawn.
const PAIRS: usize = 200;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: free_length CORPUS,FILE,... TEST,FILE,... [LO HI [WEIGHT [TURN]]]");
        std::process::exit(2);
    }
    let protocol = Protocol::default();
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    let load = |list: &str| -> Vec<Clip> {
        list.split(',')
            .map(|p| {
                prepare_clip(&load_clip(&PathBuf::from(p), &options).unwrap(), &protocol).unwrap()
            })
            .collect()
    };
    let (lo, hi): (usize, usize) = match (args.get(2), args.get(3)) {
        (Some(lo), Some(hi)) => (lo.parse().unwrap(), hi.parse().unwrap()),
        _ => (3, 15),
    };
    let corpus = load(&args[0]);
    // Takes long enough for 10 context frames and the longest gap.
    let test: Vec<Clip> = load(&args[1])
        .into_iter()
        .filter(|c| c.frames() > hi + 11)
        .collect();
    let tweener = GraphTweener::new(
        MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap(),
        GraphTweenOptions {
            duration_cost_weight: args.get(4).map_or(0.05, |w| w.parse().unwrap()),
            duration_turn_weight: args.get(5).map_or(0.5, |w| w.parse().unwrap()),
            ..GraphTweenOptions::default()
        },
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut ratios = Vec::with_capacity(PAIRS);
    let mut chosen: BTreeMap<usize, usize> = BTreeMap::new();
    for _ in 0..PAIRS {
        let take = &test[rng.gen_range(0..test.len())];
        let gap = rng.gen_range(lo..=hi);
        let a = rng.gen_range(10..take.frames() - gap);
        let tween = tweener
            .tween(&TweenRequest::from_frame(
                take,
                a,
                &take.poses[a + gap],
                None,
            ))
            .unwrap();
        let steps = tween.poses.len() - 1;
        *chosen.entry(steps).or_insert(0) += 1;
        ratios.push(steps as f64 / gap as f64);
    }
    ratios.sort_by(f64::total_cmp);
    let n = ratios.len();
    let geometric_mean = (ratios.iter().map(|r| r.ln()).sum::<f64>() / n as f64).exp();
    let log_error = ratios.iter().map(|r| r.ln().abs()).sum::<f64>() / n as f64;
    println!(
        "{n} pairs {lo}-{hi} frames apart: tween duration / real duration median {:.2}, geometric mean {geometric_mean:.2}, 10th percentile {:.2}, 90th {:.2}; mean |ln ratio| {log_error:.3}",
        ratios[n / 2],
        ratios[n / 10],
        ratios[n * 9 / 10]
    );
    println!("steps from A to B chosen (steps: pairs): {chosen:?}");
}
