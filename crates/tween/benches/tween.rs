//! A 30-frame tween at 30 fps on a model of synthetic takes, and, when the shared
//! motion capture is present, on the CMU ballet takes and on the Bandai Namco split of
//! the evaluation (learned from every style but "normal", tweening "normal" takes), by
//! the `hermite` method, the motion graph (`motion-graph`) and its mean of the 8 best
//! paths (`motion-graph-mean`, an ablation), and the fit of the cubic's root profile
//! that the first tween of each length makes; preparing a motion graph for tweening
//! (`GraphTweener::new`: reverse edges, floors, the median per-frame change); a
//! free-length motion-graph tween (the first of a tweener fits the duration prior);
//! learning the 14 CMU takes (both models)
//! and the motion graph of all 174 Bandai Namco clips.

use choreo_motion::synthetic::dance_clip;
use choreo_motion::Clip;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::profile::{CubicProfile, FittedRotations};
use choreo_tween::{GraphTweenOptions, GraphTweener};
use choreo_tween::{TweenOptions, TweenRequest, Tweener};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};

fn cmu() -> Option<Vec<Clip>> {
    let dir = choreo_motion::mocap::mocap_dir()?;
    reduced_at_30_fps(&[dir.join("cmu-ballet")])
}

/// The Bandai Namco split: (every style but "normal", the "normal" takes).
fn bandai() -> Option<(Vec<Clip>, Vec<Clip>)> {
    let dir = choreo_motion::mocap::mocap_dir()?.join("bandai-namco-1/data");
    let files = choreo_motion::load::find_clip_files(&[dir]).ok()?;
    let (normal, styled): (Vec<_>, Vec<_>) = files
        .into_iter()
        .partition(|f| f.to_string_lossy().contains("_normal_"));
    Some((reduced_at_30_fps(&styled)?, reduced_at_30_fps(&normal)?))
}

fn reduced_at_30_fps(paths: &[std::path::PathBuf]) -> Option<Vec<Clip>> {
    let options = choreo_motion::load::LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    let clips = choreo_motion::load::load_clips(paths, &options).ok()?;
    clips
        .iter()
        .map(|c| {
            let reduced = choreo_motion::reduce::reduce_to_main_joints(c).ok()?;
            choreo_motion::resample::resample(&reduced, 30.0).ok()
        })
        .collect()
}

fn bench_tween(c: &mut Criterion) {
    let synthetic: Vec<Clip> = (0..6).map(|v| dance_clip(v, 900, 30.0)).collect();
    // (name, the corpus, the takes A and B come from)
    let mut sets = vec![("synthetic", synthetic.clone(), synthetic)];
    if let Some(takes) = cmu() {
        sets.push(("cmu-ballet", takes.clone(), takes));
    }
    if let Some((styled, normal)) = bandai() {
        sets.push(("bandai-namco, styles -> normal", styled, normal));
    }
    for (name, corpus, tested) in sets {
        let tweener = Tweener::new(
            learn(&corpus, &LearnOptions::default()).unwrap(),
            TweenOptions::default(),
        );
        let motion_graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
        c.bench_function(
            &format!("root profile fit for 30 frames ({name})"),
            |bench| bench.iter(|| CubicProfile::learn(&motion_graph, 31, FittedRotations::NONE)),
        );
        let upper_body = FittedRotations {
            upper_body: true,
            ..FittedRotations::NONE
        };
        c.bench_function(
            &format!("root and upper-body profile fit for 15 frames ({name})"),
            |bench| bench.iter(|| CubicProfile::learn(&motion_graph, 16, upper_body)),
        );
        c.bench_function(&format!("motion-graph tweener setup ({name})"), |bench| {
            bench.iter_batched(
                || motion_graph.clone(),
                |graph| GraphTweener::new(graph, GraphTweenOptions::default()),
                BatchSize::LargeInput,
            )
        });
        let mean = GraphTweener::new(motion_graph.clone(), GraphTweenOptions::mean_of_paths());
        let graph = GraphTweener::new(motion_graph.clone(), GraphTweenOptions::default());
        let (x, y) = (&tested[0], &tested[tested.len() - 1]);
        let a = x.frames() / 2;
        let b = y.frames() / 3;
        let request = TweenRequest {
            skeleton: &x.skeleton,
            frame_time: x.frame_time,
            context: &x.poses[a - 9..=a],
            target: &y.poses[b],
            frames: Some(30),
            sample_seed: None,
        };
        c.bench_function(&format!("tween 30 frames ({name})"), |bench| {
            bench.iter(|| tweener.tween(&request).unwrap())
        });
        c.bench_function(&format!("motion-graph tween 30 frames ({name})"), |bench| {
            bench.iter(|| graph.tween(&request).unwrap())
        });
        let free = TweenRequest {
            frames: None,
            ..request
        };
        // The first free-length tween also fits the duration prior: a fresh tweener each
        // time; the rest reuse it.
        c.bench_function(
            &format!("motion-graph first free-length tween ({name})"),
            |bench| {
                bench.iter_batched(
                    || GraphTweener::new(motion_graph.clone(), GraphTweenOptions::default()),
                    |fresh| fresh.tween(&free).unwrap(),
                    BatchSize::LargeInput,
                )
            },
        );
        c.bench_function(
            &format!("motion-graph free-length tween ({name})"),
            |bench| bench.iter(|| graph.tween(&free).unwrap()),
        );
        c.bench_function(
            &format!("motion-graph-mean tween 30 frames ({name})"),
            |bench| bench.iter(|| mean.tween(&request).unwrap()),
        );
    }
    if let Some(takes) = cmu() {
        c.bench_function("learn 14 CMU takes (reduced, 30 fps)", |bench| {
            bench.iter(|| learn(&takes, &LearnOptions::default()).unwrap())
        });
        c.bench_function(
            "motion-graph learn 14 CMU takes (reduced, 30 fps)",
            |bench| bench.iter(|| MotionGraph::learn(&takes, &GraphOptions::default()).unwrap()),
        );
    }
    if let Some((styled, normal)) = bandai() {
        let all: Vec<Clip> = styled.into_iter().chain(normal).collect();
        let mut group = c.benchmark_group("slow");
        group.sample_size(10);
        group.bench_function(
            format!(
                "motion-graph learn {} Bandai Namco clips (reduced, 30 fps)",
                all.len()
            ),
            |bench| bench.iter(|| MotionGraph::learn(&all, &GraphOptions::default()).unwrap()),
        );
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_tween
}
criterion_main!(benches);
