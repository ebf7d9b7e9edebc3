//! Draws filmstrips of corpus pieces (front and side views) to PNG, to look at them.
//!
//! `cargo run -p choreo-corpus --example draw_pieces -- corpus/ballet OUT_DIR [PIECE ...]`

use choreo_corpus::vocabulary::load_corpus;
use choreo_corpus::{expand_piece, DEFAULT_SEED};
use choreo_motion::global_positions;
use plotters::prelude::*;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let folder = PathBuf::from(args.first().map(String::as_str).unwrap_or("corpus/ballet"));
    let out = PathBuf::from(
        args.get(1)
            .map(String::as_str)
            .unwrap_or("target/corpus-figures"),
    );
    std::fs::create_dir_all(&out)?;
    let corpus = load_corpus(&folder)?;
    let wanted: Vec<&String> = args.iter().skip(2).collect();
    for piece in &corpus.pieces {
        if !wanted.is_empty() && !wanted.iter().any(|w| piece.name.contains(w.as_str())) {
            continue;
        }
        let expanded = expand_piece(&corpus, piece, DEFAULT_SEED)?;
        let clip = &expanded.clip;
        // One panel per keyframe (at most 16), where the postures are reached.
        let times: Vec<f64> = expanded
            .keyframe_times
            .iter()
            .copied()
            .step_by(expanded.keyframe_times.len().div_ceil(16))
            .collect();
        let panels = times.len();
        let (cell_w, cell_h) = (170u32, 240u32);
        let path = out.join(format!("{}.png", piece.name));
        let root =
            BitMapBackend::new(&path, (cell_w * panels as u32, cell_h * 2)).into_drawing_area();
        root.fill(&WHITE)?;
        let rows = root.split_evenly((2, panels));
        for panel in 0..panels {
            let frame = ((times[panel] * 30.0).round() as usize).min(clip.frames() - 1);
            let positions = global_positions(&clip.skeleton, &clip.poses[frame]);
            let centre = positions[0];
            for (view, area) in [(0, &rows[panel]), (1, &rows[panels + panel])] {
                let scale = 1.05;
                let project = |p: glam::DVec3| -> (i32, i32) {
                    // Front view looks along -Z (the dancer faces us: her left is our right);
                    // side view looks along +X (the dancer faces right).
                    let h = if view == 0 {
                        p.x - centre.x
                    } else {
                        p.z - centre.z
                    };
                    (
                        (cell_w as f64 / 2.0 + h * scale) as i32,
                        (cell_h as f64 - 12.0 - p.y * scale) as i32,
                    )
                };
                area.draw(&PathElement::new(
                    vec![(0, cell_h as i32 - 12), (cell_w as i32, cell_h as i32 - 12)],
                    BLACK.mix(0.3),
                ))?;
                for (index, joint) in clip.skeleton.joints().iter().enumerate() {
                    let colour = match choreo_motion::side_of(&joint.name) {
                        choreo_motion::Side::Left => RED,
                        choreo_motion::Side::Right => BLUE,
                        choreo_motion::Side::Centre => BLACK,
                    };
                    if let Some(parent) = joint.parent {
                        area.draw(&PathElement::new(
                            vec![project(positions[parent]), project(positions[index])],
                            colour.stroke_width(3),
                        ))?;
                    }
                    if let Some(end) = joint.end_site {
                        let world =
                            choreo_motion::forward_kinematics(&clip.skeleton, &clip.poses[frame]);
                        let tip = world[index].position + world[index].rotation * end;
                        area.draw(&PathElement::new(
                            vec![project(positions[index]), project(tip)],
                            colour.stroke_width(2),
                        ))?;
                    }
                }
                let planted = expanded.planted[frame];
                for (leg, toe) in [(0usize, 17usize), (1, 21)] {
                    if planted[leg] {
                        area.draw(&Circle::new(project(positions[toe]), 4, GREEN.filled()))?;
                    }
                }
            }
        }
        root.present()?;
        println!("{}", path.display());
    }
    Ok(())
}
