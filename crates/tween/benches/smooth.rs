//! Smoothing 100 boundaries of a variation: CMU ballet takes at 30 fps cut into chunks of
//! 20 frames and played in a shuffled order (101 runs, 2020 frames), each run continued
//! on the floor, smoothed by `hermite` (the command line's default) with the window grown
//! until each boundary is within the corpus p99, the model learned from the takes. On
//! synthetic takes when the shared motion capture is absent.

use choreo_motion::root::RootPath;
use choreo_motion::synthetic::dance_clip;
use choreo_motion::Clip;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::smooth::smooth;
use choreo_tween::{TweenOptions, Tweener};
use criterion::{criterion_group, criterion_main, Criterion};

/// The takes: CMU ballet at 30 fps, or synthetic ones.
fn takes() -> (&'static str, Vec<Clip>) {
    let cmu = choreo_motion::mocap::mocap_dir().and_then(|dir| {
        let options = choreo_motion::load::LoadOptions {
            asf: None,
            amc_fps: 120.0,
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
    let tweener = Tweener::new(
        learn(&takes, &LearnOptions::default()).unwrap(),
        TweenOptions::default(),
    );
    let (clip, boundaries) = variation(&takes);
    let mut group = c.benchmark_group("smooth");
    group.sample_size(10);
    group.bench_function(format!("100 boundaries, hermite ({name})"), |bench| {
        bench.iter(|| smooth(&tweener, &clip, Some(&boundaries), None).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench_smooth);
criterion_main!(benches);
