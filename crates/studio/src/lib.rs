//! choreo-studio: the workstation, `choreo studio`: a local web page to make, audition,
//! hand-shuffle, smooth and export variations.
//!
//! [`Studio`] does the work over the other crates (the same functions the `choreo`
//! commands call): pieces from the corpus roots or uploads ([`roots`] refuses every
//! path outside them), chaotic variations with their map and attractor, sequences of
//! moves shuffled by hand, smoothing by corpus-based tweens, tweens with what
//! `--explain` says, measures, and exports (BVH, map JSON, figures, the command line).
//! [`http`] serves one page, built into the binary, and a JSON API over it (see
//! `docs/studio.md`).
//!
//! ```
//! use choreo_studio::{PieceRequest, Studio, StudioConfig, VaryRequest};
//! use std::path::Path;
//!
//! let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet/bvh");
//! let studio = Studio::open(StudioConfig { corpus: vec![corpus], load: Default::default() })?;
//! let piece = studio.load_piece(&PieceRequest { root: 0, path: "01_plies_first.bvh".into() })?;
//! let variation = studio.vary(&VaryRequest {
//!     piece: piece.id.clone(),
//!     system: "lorenz".into(),
//!     params: None,
//!     ref_ic: None,
//!     ic: Some([9.99, 10.0, 10.0]),
//!     mapping: "nearest".into(),
//!     unit: "move".into(),
//!     length: None,
//!     root: None,
//! })?;
//! assert_eq!(variation.map.chosen.len(), piece.moves.len());
//! assert!(variation.command.starts_with("choreo vary "));
//! // Paths outside the corpus roots are refused.
//! assert!(studio.load_piece(&PieceRequest { root: 0, path: "../pieces.toml".into() }).is_err());
//! # Ok::<(), choreo_studio::StudioError>(())
//! ```

mod error;
pub mod http;
pub mod roots;
pub mod store;
pub mod view;
mod workshop;

pub use error::{Result, StudioError};
pub use workshop::*;
