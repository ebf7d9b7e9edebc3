//! How long the figures take: a filmstrip to PNG and to SVG, and a 60-frame GIF of two
//! clips side by side, on a synthetic walking figure of the 22 main joints.

use choreo_motion::synthetic;
use choreo_render::anim::{AnimatedClip, Animation};
use choreo_render::filmstrip::{FilmPanel, Filmstrip};
use choreo_render::stick::StickPose;
use choreo_render::{render_png, render_svg};
use criterion::{criterion_group, criterion_main, Criterion};

fn figures(c: &mut Criterion) {
    let clip = synthetic::walking_clip(120, 0.0);
    let poses = StickPose::from_clip(&clip);
    let panel = |i: usize| FilmPanel {
        pose: poses[i].clone(),
        caption: format!("{}", i + 1),
    };
    let strip = Filmstrip::tween(
        "bench",
        panel(0),
        panel(17),
        FilmPanel::numbered(poses[1..17].to_vec()),
    );
    c.bench_function("filmstrip_png_16_frames", |b| {
        b.iter(|| render_png(&strip).unwrap())
    });
    c.bench_function("filmstrip_svg_16_frames", |b| {
        b.iter(|| render_svg(&strip).unwrap())
    });
    let mut animation = Animation::new(
        "bench",
        vec![
            AnimatedClip {
                label: "a".into(),
                frames: poses[..60].to_vec(),
            },
            AnimatedClip {
                label: "b".into(),
                frames: poses[60..].to_vec(),
            },
        ],
        clip.frame_time,
    );
    animation.max_fps = 30.0;
    let mut group = c.benchmark_group("anim");
    group.sample_size(10);
    group.bench_function("gif_two_clips_60_frames", |b| {
        b.iter(|| animation.render_gif().unwrap())
    });
    group.finish();
}

criterion_group!(benches, figures);
criterion_main!(benches);
