//! A new variation of a 60 s piece with its map, attractor and player view, in the
//! studio (what one move of the offset slider costs the server). The piece is three
//! pieces of the authored corpus end to end, 1800 frames at 30 fps, uploaded as BVH.

use choreo_motion::bvh::{read_bvh, write_bvh};
use choreo_studio::{Studio, StudioConfig, UploadRequest, VaryRequest};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn sixty_second_piece() -> String {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet/bvh");
    let names = [
        "41_enchainement_croise.bvh",
        "01_plies_first.bvh",
        "02_plies_second.bvh",
        "03_plies_fifth.bvh",
    ];
    let mut clip = read_bvh(&folder.join(names[0])).unwrap();
    for name in &names[1..] {
        clip.poses
            .extend(read_bvh(&folder.join(name)).unwrap().poses);
    }
    clip.poses.truncate(1800);
    assert_eq!(clip.frames(), 1800, "60 s at 30 fps");
    write_bvh(&clip)
}

fn vary_sixty_seconds(c: &mut Criterion) {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet/bvh");
    let studio = Studio::open(StudioConfig {
        corpus: vec![folder],
        load: Default::default(),
    })
    .unwrap();
    let piece = studio
        .upload(&UploadRequest {
            name: "sixty.bvh".into(),
            text: sixty_second_piece(),
            asf: None,
            amc_fps: None,
        })
        .unwrap();
    let mut group = c.benchmark_group("studio");
    group.sample_size(10);
    for unit in ["frame", "move"] {
        let mut offset = 1e-3;
        group.bench_function(
            format!("vary 60 s piece, {unit} units, with map and attractor"),
            |b| {
                b.iter(|| {
                    offset *= 1.01; // a new setting each time, as the slider sends
                    let answer = studio
                        .vary(&VaryRequest {
                            piece: piece.id.clone(),
                            system: "lorenz".into(),
                            params: None,
                            ref_ic: None,
                            ic: Some([10.0 - offset, 10.0, 10.0]),
                            mapping: "nearest".into(),
                            unit: unit.into(),
                            length: None,
                            root: None,
                        })
                        .unwrap();
                    // Encoding the answer is part of the server's work.
                    serde_json::to_vec(&answer).unwrap().len()
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, vary_sixty_seconds);
criterion_main!(benches);
