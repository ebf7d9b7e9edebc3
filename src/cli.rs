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
    /// Make a chaotic variation of a clip: its units replayed in the order a chaotic
    /// trajectory picks them (see docs/variation.md).
    Vary(Box<VaryArgs>),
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
pub struct VaryArgs {
    /// The clip to vary (.bvh or .amc).
    #[arg(value_name = "SOURCE")]
    pub source: PathBuf,
    /// The BVH file to write (not needed with --sweep).
    #[arg(short, long, value_name = "OUT.bvh", required_unless_present = "sweep")]
    pub output: Option<PathBuf>,
    /// The dynamical system.
    #[arg(long, value_name = "lorenz|rossler", default_value = "lorenz")]
    pub system: String,
    /// The system's parameters (Lorenz sigma,r,b default 10,28,8/3; Rossler a,b,c default 0.2,0.2,5.7).
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub params: Option<String>,
    /// The reference trajectory's initial condition (default 1,1,1).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub ref_ic: Option<String>,
    /// The variation's initial condition (default: the reference's with x - 0.001).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub ic: Option<String>,
    /// How a variation state picks a source unit.
    #[arg(
        long,
        value_name = "nearest|dabby|nearest-x",
        default_value = "nearest"
    )]
    pub mapping: String,
    /// What a unit is: one frame, one move (cut at the body's stillest moments; move:S
    /// sets the shortest move in seconds, default 0.5), or chunks of K frames.
    #[arg(long, value_name = "frame|move|chunk:K", default_value = "frame")]
    pub unit: String,
    /// The variation's length in units (default: the source's number of units).
    #[arg(long, value_name = "M")]
    pub length: Option<usize>,
    /// Also write the map of the variation as JSON.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// Print the analysis: fraction kept, opening, boundaries, distinct units, longest run.
    #[arg(long)]
    pub report: bool,
    /// Print the analysis for each of these offsets of the x initial condition
    /// (comma-separated, e.g. 1e-4,1e-3,1e-2,0.1,1) instead of writing a variation.
    #[arg(long, value_name = "OFFSETS", allow_hyphen_values = true)]
    pub sweep: Option<String>,
    /// The integrator: fixed-step RK4, or adaptive Dopri5 sampled at the same times.
    #[arg(long, value_name = "rk4|dopri5", default_value = "rk4")]
    pub integrator: String,
    /// The step h (default 0.01).
    #[arg(long, value_name = "H")]
    pub step: Option<f64>,
    /// Steps between two units' states (default: the units spread over 40 time units
    /// of Lorenz, 600 of Rossler).
    #[arg(long, value_name = "STEPS")]
    pub stride: Option<usize>,
    #[command(flatten)]
    pub amc: AmcArgs,
}
