//! Picking 10^6 units over a 10^6-state reference with the `nearest` mapping.
//!
//! `cargo bench -p choreo-chaos --bench mapping`
//!
//! Besides wall-clock times (which a busy machine inflates), one benchmark reports the
//! process's CPU time (summed over its threads, from `/proc/self/task/*/schedstat`) for
//! the whole pick on a single rayon thread.

use choreo_chaos::{sample_trajectory, Mapping, Picker, Sampling, System, Varier, Wrapping};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

const STATES: usize = 1_000_000;

/// CPU time of every thread of this process so far (Linux), or zero elsewhere.
fn process_cpu_time() -> Duration {
    let nanoseconds: u64 = std::fs::read_dir("/proc/self/task")
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|task| std::fs::read_to_string(task.path().join("schedstat")).ok())
        .filter_map(|text| text.split_whitespace().next()?.parse::<u64>().ok())
        .sum();
    Duration::from_nanos(nanoseconds)
}

fn bench_nearest(c: &mut Criterion) {
    let system = System::default();
    // h = 0.01, stride 1: 10^6 states over 10^4 time units of Lorenz (10, 28, 8/3).
    let sampling = Sampling::default();
    let labels = sample_trajectory(&system, [1.0, 1.0, 1.0], &sampling, STATES).unwrap();
    let samples = sample_trajectory(&system, [1.001, 1.0, 1.0], &sampling, STATES).unwrap();
    let mut group = c.benchmark_group("chaos");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function(
        "nearest: build the tree over 10^6 states and pick 10^6 units",
        |b| {
            b.iter(|| {
                let picker = Picker::new(Mapping::Nearest, black_box(&labels)).unwrap();
                black_box(picker.pick(black_box(&samples)))
            })
        },
    );
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.bench_function(
        "nearest, one thread, CPU time: build the tree and pick 10^6 units",
        |b| {
            b.iter_custom(|iterations| {
                let start = process_cpu_time();
                for _ in 0..iterations {
                    one_thread.install(|| {
                        let picker = Picker::new(Mapping::Nearest, black_box(&labels)).unwrap();
                        black_box(picker.pick(black_box(&samples)));
                    });
                }
                process_cpu_time() - start
            })
        },
    );
    let picker = Picker::new(Mapping::Nearest, &labels).unwrap();
    group.bench_function("nearest: pick 10^6 units (tree built)", |b| {
        b.iter(|| black_box(picker.pick(black_box(&samples))))
    });
    group.bench_function(
        "whole variation: integrate both trajectories, build, pick",
        |b| {
            let wrapping = Wrapping {
                system,
                reference_ic: [1.0, 1.0, 1.0],
                sampling,
            };
            b.iter(|| {
                let varier = Varier::new(wrapping, STATES, Mapping::Nearest).unwrap();
                black_box(varier.vary([1.001, 1.0, 1.0], STATES).unwrap())
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench_nearest);
criterion_main!(benches);
