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
    /// Measure methods under the LAFAN1 protocol.
    Eval(EvalArgs),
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

#[derive(Debug, Args)]
pub struct EvalArgs {
    #[command(subcommand)]
    pub command: EvalCommand,
}

#[derive(Debug, Subcommand)]
pub enum EvalCommand {
    /// In-betweening methods on the windows of the test clips, against the baselines:
    /// L2Q, L2P, NPSS, foot skating, range violations, end jumps and time.
    Inbetween(InbetweenArgs),
}

#[derive(Debug, Args)]
pub struct InbetweenArgs {
    /// Training clips or folders: what methods learn from, and the normalisation
    /// statistics, joint ranges and per-frame change percentiles.
    #[arg(long, required = true, num_args = 1.., value_name = "FILE|DIR")]
    pub corpus: Vec<PathBuf>,
    /// Test clips or folders: the windows to measure on.
    #[arg(long, required = true, num_args = 1.., value_name = "FILE|DIR")]
    pub test: Vec<PathBuf>,
    /// Transition lengths n, in frames at 30 fps.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "5,15,30",
        value_name = "N,N,..."
    )]
    pub lengths: Vec<usize>,
    /// Methods to measure.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "zero,interp",
        value_name = "NAME,..."
    )]
    pub methods: Vec<String>,
    /// Write the report as JSON here.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub amc: AmcArgs,
}
