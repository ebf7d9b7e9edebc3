//! Reduction to the main joints and resampling of a real 100-joint take.
//! `CHOREO_MOCAP=... cargo bench -p choreo-motion --bench reduce`

use choreo_motion::bvh::read_bvh;
use choreo_motion::mocap::mocap_dir;
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::resample::resample;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let Some(dir) = mocap_dir() else {
        eprintln!("SKIPPED: real motion capture not found (set CHOREO_MOCAP)");
        return;
    };
    let Ok(clip) = read_bvh(&dir.join("cmu-ballet-bvh/005_03.bvh")) else {
        eprintln!("SKIPPED: cmu-ballet-bvh/005_03.bvh unreadable");
        return;
    };
    c.bench_function(
        "reduce_to_main_joints 005_03 (100 joints, 216 frames)",
        |b| b.iter(|| reduce_to_main_joints(&clip).map(|r| r.frames())),
    );
    let Ok(reduced) = reduce_to_main_joints(&clip) else {
        return;
    };
    c.bench_function("resample 005_03 main joints 60 -> 30 fps", |b| {
        b.iter(|| resample(&reduced, 30.0).map(|r| r.frames()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
