//! The command line, as clap definitions only: no logic here.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// choreo: chaotic variations of dance, and corpus-based in-betweening.
#[derive(Debug, Parser)]
#[command(name = "choreo", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print each clip's joints, frames, frame rate and duration.
    Info(InfoArgs),
    /// Convert a BVH or AMC clip to BVH.
    Convert(ConvertArgs),
    /// Work with corpora: learn a MotionMind model, print its graphs' figures.
    #[command(subcommand)]
    Corpus(CorpusCommand),
    /// Corpus-based in-betweening from one posture to another (MotionMind).
    Tween(TweenArgs),
    /// Replace the jarring boundaries of a clip by corpus-based tweens.
    Smooth(SmoothArgs),
}

#[derive(Debug, Subcommand)]
pub enum CorpusCommand {
    /// Learn a MotionMind model (graphs, network, priors) from motion files.
    Learn(CorpusLearnArgs),
    /// Print each joint's states, edges, strongly connected components, mean
    /// out-degree and conditional table size.
    Stats(CorpusStatsArgs),
}

#[derive(Debug, Args)]
pub struct CorpusLearnArgs {
    /// Motion files (.bvh, .amc) or folders of them.
    #[arg(required = true, value_name = "FILES|DIRS")]
    pub paths: Vec<PathBuf>,
    /// The model file to write (JSON).
    #[arg(short, long, value_name = "MODEL.json")]
    pub output: PathBuf,
    /// Postures per second sampled from the clips.
    #[arg(long, value_name = "HZ", default_value_t = 10.0)]
    pub rate: f64,
    /// Grid cell size on each joint's log map, in degrees.
    #[arg(long, value_name = "DEG", default_value_t = 10.0)]
    pub cell: f64,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct CorpusStatsArgs {
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(required = true, value_name = "MODEL|FILES|DIRS")]
    pub paths: Vec<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct TweenArgs {
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(long, required = true, num_args = 1.., value_name = "MODEL|FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    /// Posture A: FILE@FRAME (frames from 0; the frames before it are the context).
    #[arg(long, value_name = "FILE@FRAME")]
    pub from: String,
    /// Posture B: FILE@FRAME.
    #[arg(long, value_name = "FILE@FRAME")]
    pub to: String,
    /// Frames strictly between A and B (default: chosen from the corpus).
    #[arg(long, value_name = "N")]
    pub frames: Option<usize>,
    /// Draw the path at a temperature instead of taking the most probable one.
    #[arg(long, requires = "seed")]
    pub sample: bool,
    /// The seed of --sample.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Print T and each joint's path of states and its cost.
    #[arg(long)]
    pub explain: bool,
    /// The BVH file to write (A, the tween, B).
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct SmoothArgs {
    /// The clip to smooth (.bvh or .amc).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(long, required = true, num_args = 1.., value_name = "MODEL|FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    /// The BVH file to write.
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// The map `choreo vary` wrote; its `boundaries` (output frame indices) are smoothed.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// Frames replaced on each side of a boundary (default: grown until the jump is
    /// within the corpus's 99th percentile).
    #[arg(long, value_name = "K")]
    pub window: Option<usize>,
    #[command(flatten)]
    pub amc: AmcArgs,
}

/// How to read AMC files (shared by every command that loads clips).
#[derive(Debug, Args)]
pub struct AmcArgs {
    /// The ASF skeleton for AMC files that have none beside them.
    #[arg(long, value_name = "FILE")]
    pub asf: Option<PathBuf>,
    /// The frame rate AMC files are read at (they do not say; CMU recorded at 120).
    #[arg(long, value_name = "N", default_value_t = 120.0)]
    pub amc_fps: f64,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Motion files (.bvh, .amc) or folders to search for them.
    #[arg(required = true, value_name = "FILE|DIR")]
    pub paths: Vec<PathBuf>,
    /// Print a JSON array of {path, name, joints, frames, fps, duration_s}.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The clip to convert (.bvh or .amc).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// The BVH file to write.
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    #[command(flatten)]
    pub amc: AmcArgs,
}
