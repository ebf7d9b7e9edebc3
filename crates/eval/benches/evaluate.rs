//! The harness's own cost on the CMU ballet split (corpus takes 02-10, test 11-14):
//! learning the corpus statistics, and evaluating both baselines at the three default
//! lengths. Loading and preparing the clips is outside the timings.

use choreo_eval::{
    evaluate_with, prepare_clip, CorpusStatistics, Interpolation, Protocol, ZeroVelocity,
};
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::Clip;
use criterion::{criterion_group, criterion_main, Criterion};

fn load(
    dir: &std::path::Path,
    takes: std::ops::RangeInclusive<u32>,
    protocol: &Protocol,
) -> Vec<Clip> {
    let options = LoadOptions {
        asf: Some(dir.join("05.asf")),
        amc_fps: 120.0,
        up: Default::default(),
    };
    takes
        .map(|take| {
            let clip =
                load_clip(&dir.join(format!("05_{take:02}.amc")), &options).expect("a CMU take");
            prepare_clip(&clip, protocol).expect("a prepared take")
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let Some(mocap) = choreo_motion::mocap::mocap_dir() else {
        eprintln!("SKIPPED eval benchmarks: real motion capture not found");
        return;
    };
    let dir = mocap.join("cmu-ballet");
    let protocol = Protocol::default();
    let corpus = load(&dir, 2..=10, &protocol);
    let test = load(&dir, 11..=14, &protocol);
    let mut group = c.benchmark_group("eval_cmu_ballet");
    group.sample_size(10);
    group.bench_function("learn_statistics", |b| {
        b.iter(|| CorpusStatistics::learn(&corpus, &protocol).expect("statistics"))
    });
    let statistics = CorpusStatistics::learn(&corpus, &protocol).expect("statistics");
    let methods: [&dyn choreo_motion::inbetween::Inbetween; 2] = [&ZeroVelocity, &Interpolation];
    group.bench_function("evaluate_zero_interp_5_15_30", |b| {
        b.iter(|| {
            evaluate_with(&methods, &corpus, &test, &protocol, &statistics).expect("a report")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
