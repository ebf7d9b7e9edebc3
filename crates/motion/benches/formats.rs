//! Reading and writing the shared motion capture: a Bandai Namco BVH (22 joints, six
//! channels each), a CMU 100-joint BVH export, and a CMU ballet AMC take; and the
//! up-axis detection every read adds.
//! Needs the shared folder (`$CHOREO_MOCAP` or `../shared/mocap`); skips without it.

use choreo_motion::asf::{parse_amc, read_asf, DEFAULT_AMC_FPS};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

fn formats(c: &mut Criterion) {
    let Some(dir) = choreo_motion::mocap::mocap_dir() else {
        eprintln!("SKIPPED formats benchmarks: real motion capture not found");
        return;
    };
    for file in [
        "bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh",
        "cmu-ballet-bvh/005_02.bvh",
    ] {
        let path = dir.join(file);
        let text = std::fs::read_to_string(&path).expect("the shared BVH reads");
        let clip = parse_bvh(&text, &path).expect("the shared BVH parses");
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let mut group = c.benchmark_group(format!("bvh {name}"));
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_function("parse", |b| b.iter(|| parse_bvh(black_box(&text), &path)));
        group.bench_function("write", |b| b.iter(|| write_bvh(black_box(&clip))));
        // What `--up auto` adds to every read: which way the figure stands.
        group.bench_function("up detection", |b| {
            b.iter(|| choreo_motion::up::stands_along_z(black_box(&clip)))
        });
        group.finish();
    }
    let asf = read_asf(&dir.join("cmu-ballet/05.asf")).expect("05.asf reads");
    let amc_path = dir.join("cmu-ballet/05_02.amc");
    let text = std::fs::read_to_string(&amc_path).expect("05_02.amc reads");
    let mut group = c.benchmark_group("amc 05_02");
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("parse and convert", |b| {
        b.iter(|| {
            let amc = parse_amc(black_box(&text), &amc_path, &asf).expect("parses");
            asf.clip(&amc, DEFAULT_AMC_FPS, "05_02").expect("converts")
        })
    });
    group.finish();
}

criterion_group!(benches, formats);
criterion_main!(benches);
