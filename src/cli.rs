//! The command line, as clap definitions only: no logic here.

use clap::{Parser, Subcommand};

/// choreo: chaotic variations of dance, and corpus-based in-betweening.
#[derive(Debug, Parser)]
#[command(name = "choreo", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {}
