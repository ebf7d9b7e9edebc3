//! Smoothing 100 boundaries of a variation: CMU ballet takes at 30 fps cut into chunks of
//! 20 frames and played in a shuffled order (101 runs, 2020 frames), each run continued
//! on the floor, smoothed by `motion-graph` (the command line's default, through
//! `Tweening::smoothing_method` as `choreo smooth` does) and by `hermite`, with the window
//! grown until each boundary is within the corpus p99, the model learned from the takes.
//! On synthetic takes when the shared motion capture is absent.

use choreo_motion::root::RootPath;
use choreo_motion::synthetic::dance_clip;
use choreo_motion::Clip;
use choreo_tween::corpus::Tweening;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::smooth::smooth_with;
use choreo_tween::{GraphTweenOptions, GraphTweener, TweenOptions, Tweener};
use criterion::{criterion_group, criterion_main, Criterion};

/// The takes: CMU ballet at 30 fps, or synthetic ones.
fn takes() -> (&'static str, Vec<Clip>) {
    let cmu = choreo_motion::mocap::mocap_dir().and_then(|dir| {
        let options = choreo_motion::load::LoadOptions {
            asf: None,
            amc_fps: 120.0,
            up: Default::default(),
        };
        let clips = choreo_motion::load::load_clips(&[dir.join("cmu-ballet")], &options).ok()?;
        clips
            .iter()
            .map(|c| {
                let reduced = choreo_motion::reduce::reduce_to_main_joints(c).ok()?;
                choreo_motion::resample::resample(&reduced, 30.0).ok()
            })
            .collect::<Option<Vec<Clip>>>()
    });
    match cmu {
        Some(takes) => ("cmu-ballet", takes),
        None => (
            "synthetic",
            (0..6).map(|v| dance_clip(v, 900, 30.0)).collect(),
        ),
    }
}

/// 101 runs of 20 frames from the takes in a shuffled order: 100 boundaries.
fn variation(takes: &[Clip]) -> (Clip, Vec<usize>) {
    const RUN: usize = 20;
    let chunks: Vec<&[choreo_motion::Pose]> = takes
        .iter()
        .flat_map(|t| t.poses.chunks(RUN).filter(|c| c.len() == RUN))
        .collect();
    let runs = 101;
    let mut clip = takes[0].clone();
    clip.poses = (0..runs)
        .flat_map(|k| chunks[(k * 37 + 11) % chunks.len()].iter().cloned())
        .collect();
    let boundaries: Vec<usize> = (1..runs).map(|k| k * RUN).collect();
    RootPath::Continue.apply(&clip.skeleton, &mut clip.poses, &boundaries);
    (clip, boundaries)
}

fn bench_smooth(c: &mut Criterion) {
    let (name, takes) = takes();
    let methods = [
        (
            "motion-graph",
            Tweening::Graph(Box::new(GraphTweener::new(
                MotionGraph::learn(&takes, &GraphOptions::default()).unwrap(),
                GraphTweenOptions::default(),
            ))),
        ),
        (
            "hermite",
            Tweening::PerJoint(Box::new(Tweener::new(
                learn(&takes, &LearnOptions::default()).unwrap(),
                TweenOptions::default(),
            ))),
        ),
    ];
    let (clip, boundaries) = variation(&takes);
    let mut group = c.benchmark_group("smooth");
    group.sample_size(10);
    for (method, tweening) in &methods {
        let smoothing = tweening.smoothing_method();
        group.bench_function(format!("100 boundaries, {method} ({name})"), |bench| {
            bench.iter(|| {
                smooth_with(&smoothing, tweening.change_p99(), &clip, &boundaries, None).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_smooth);
criterion_main!(benches);
