//! The `choreo` command: parse, dispatch, report. All the work is in the crates.

mod cli;
mod convert;
mod corpus;
mod demo;
mod eval;
mod info;
mod output;
mod plot;
mod smooth;
mod tween;
mod vary;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(error) = run(cli) {
        // One line: the chain of causes joined by ": ", each said once (an error
        // that already shows its cause is not followed by it again).
        let mut message = String::new();
        for cause in error.chain() {
            let text = cause.to_string();
            if !message.contains(&text) {
                if !message.is_empty() {
                    message.push_str(": ");
                }
                message.push_str(&text);
            }
        }
        let message = message.replace('\n', " ");
        eprintln!("choreo: error: {message}");
        std::process::exit(2);
    }
}

fn run(cli: cli::Cli) -> anyhow::Result<()> {
    match cli.command {
        cli::Command::Info(args) => info::run(&args),
        cli::Command::Convert(args) => convert::run(&args),
        cli::Command::Corpus(args) => corpus::run(&args),
        cli::Command::Plot(args) => plot::run(args),
        cli::Command::Vary(args) => vary::run(&args),
        cli::Command::Eval(args) => eval::run(args),
        cli::Command::Tween(args) => tween::run(&args),
        cli::Command::Smooth(args) => smooth::run(&args),
        cli::Command::Demo(args) => demo::run(&args),
    }
}

/// How to load clips, from the shared AMC flags.
fn load_options(args: &cli::AmcArgs) -> choreo_motion::load::LoadOptions {
    choreo_motion::load::LoadOptions {
        asf: args.asf.clone(),
        amc_fps: args.amc_fps,
    }
}
