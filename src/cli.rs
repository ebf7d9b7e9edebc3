//! The command line, as clap definitions only: no logic here.

use choreo_motion::reduce::JointSelection;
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
    /// Joints to keep: `main` (the main-joint roles, named by role), `all`, or the
    /// file's joint names separated by commas (the root is always kept). Dropped
    /// joints fold into the kept ones; kept joints keep their global positions.
    #[arg(long, value_name = "main|all|NAME,...", default_value = "all")]
    pub joints: JointSelection,
    /// Resample to N frames per second (slerp; the duration is kept).
    #[arg(long, value_name = "N")]
    pub fps: Option<f64>,
    #[command(flatten)]
    pub amc: AmcArgs,
}
