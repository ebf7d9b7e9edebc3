//! Prints the pieces of a corpus as a Markdown table (for `corpus/ballet/README.md`).
//!
//! `cargo run -p choreo-corpus --example corpus_table -- corpus/ballet`

use choreo_corpus::vocabulary::load_corpus;
use choreo_corpus::{expand_corpus, posture_count, DEFAULT_SEED};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let folder = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "corpus/ballet".into()),
    );
    let corpus = load_corpus(&folder)?;
    let pieces = expand_corpus(&corpus, DEFAULT_SEED)?;
    println!("| piece | what it is | counts | tempo | frames | seconds | postures |");
    println!("|---|---|---|---|---|---|---|");
    let (mut frames, mut seconds, mut postures, mut counts) = (0, 0.0, 0, 0.0);
    for (piece, source) in pieces.iter().zip(&corpus.pieces) {
        let p = posture_count(&piece.clip);
        println!(
            "| {} | {} | {} | {} | {} | {:.1} | {} |",
            source.name,
            source.description,
            piece.counts,
            source.tempo,
            piece.clip.frames(),
            piece.clip.duration_s(),
            p
        );
        frames += piece.clip.frames();
        seconds += piece.clip.duration_s();
        postures += p;
        counts += piece.counts;
    }
    println!(
        "| **{} pieces** | | {counts} | | {frames} | {seconds:.1} | {postures} |",
        pieces.len()
    );
    Ok(())
}
