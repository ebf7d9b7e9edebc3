//! Draw a filmstrip (the paper's Figure 3) of a piece of the authored ballet corpus: its
//! start and end postures on top, the frames between below, at one scale.
//!
//! `cargo run --example draw_filmstrip -- [PIECE] [OUT.png|OUT.svg]`
//! (default: the first piece whose name contains "adagio", to `target/filmstrip.png`).

use choreo_corpus::vocabulary::load_corpus;
use choreo_corpus::{expand_piece, DEFAULT_SEED};
use choreo_render::filmstrip::{FilmPanel, Filmstrip};
use choreo_render::stick::{StickPose, View};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let wanted = args.first().map(String::as_str).unwrap_or("adagio");
    let output = PathBuf::from(
        args.get(1)
            .map(String::as_str)
            .unwrap_or("target/filmstrip.png"),
    );

    // The corpus is authored text in the repository; expanding a piece gives a clip.
    let corpus = load_corpus(&PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/corpus/ballet"
    )))?;
    let piece = corpus
        .pieces
        .iter()
        .find(|p| p.name.contains(wanted))
        .ok_or_else(|| format!("no piece of corpus/ballet is named like '{wanted}'"))?;
    let clip = expand_piece(&corpus, piece, DEFAULT_SEED)?.clip;

    // Two seconds from the middle of the piece: 12 evenly spaced frames between.
    let start = clip.frames() / 2;
    let end = (start + (2.0 * clip.fps()).round() as usize).min(clip.frames() - 1);
    let pose = |frame: usize| StickPose::from_pose(&clip.skeleton, &clip.poses[frame]);
    let between: Vec<FilmPanel> = (1..=12)
        .map(|k| {
            let frame = start + k * (end - start) / 13;
            FilmPanel {
                pose: pose(frame),
                caption: format!("{frame}"),
            }
        })
        .collect();
    let mut strip = Filmstrip::tween(
        format!("{}: frames {start} to {end}", piece.name),
        FilmPanel {
            pose: pose(start),
            caption: format!("start: frame {start}"),
        },
        FilmPanel {
            pose: pose(end),
            caption: format!("end: frame {end}"),
        },
        between,
    );
    strip.view = View::OBLIQUE;
    strip.columns = 12;

    // Render to bytes (PNG or SVG by the extension), then write.
    let bytes = choreo_render::render_for_path(&strip, &output)?;
    if let Some(folder) = output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)?;
    }
    std::fs::write(&output, bytes)?;
    println!("wrote {}", output.display());
    Ok(())
}
