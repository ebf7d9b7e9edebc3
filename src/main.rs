//! The `choreo` command: parse, dispatch, report. All the work is in the crates.

mod cli;
mod output;
mod plot;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(error) = run(cli) {
        // One line: the chain of causes joined by ": ".
        let message = format!("{error:#}").replace('\n', " ");
        eprintln!("choreo: error: {message}");
        std::process::exit(2);
    }
}

fn run(cli: cli::Cli) -> anyhow::Result<()> {
    match cli.command {
        cli::Command::Plot(args) => plot::run(args),
    }
}
