//! choreo-corpus: the authored ballet corpus, and its expansion into clips.
//!
//! A corpus folder (the default is `corpus/ballet`) holds `vocabulary.toml`, named
//! postures of the legs, arms and torso as joint angles in degrees, and movements made
//! of beats; and `pieces.toml`, short enchainements of steps with counts, sides and
//! turns. [`expand_corpus`] turns each piece into a [`choreo_motion::Clip`] at 30 fps on
//! [`ballet_skeleton`](skeleton::ballet_skeleton), with eased timing, planted feet that neither slide nor leave
//! the floor, jumps, turns, and a small seeded variability.
//!
//! ```
//! use choreo_corpus::skeleton::ballet_skeleton;
//! use choreo_corpus::vocabulary::load_corpus;
//! use choreo_corpus::{expand_piece, DEFAULT_SEED};
//! use std::path::Path;
//!
//! let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet");
//! let corpus = load_corpus(&folder).unwrap();
//! let piece = expand_piece(&corpus, &corpus.pieces[0], DEFAULT_SEED).unwrap();
//! assert_eq!(piece.clip.skeleton, ballet_skeleton());
//! assert!(piece.clip.duration_s() > 4.0);
//! ```

pub mod anatomy;
mod error;
mod expand;
mod keyframes;
mod legs;
pub mod skeleton;
pub mod vocabulary;

pub use error::CorpusError;
pub use expand::{
    bvh_files, expand_corpus, expand_piece, posture_count, BvhFile, ExpandedPiece, DEFAULT_SEED,
    FPS, POSTURE_RATE,
};
