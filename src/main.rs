//! The `choreo` command: parse, dispatch, report. All the work is in the crates.

#[macro_use]
mod stdout;

mod cli;
mod convert;
mod corpus;
mod counted;
mod demo;
mod eval;
mod info;
mod output;
mod plot;
mod progress;
mod smooth;
mod splice;
mod studio;
mod tween;
mod vary;

use clap::Parser;

fn main() {
    let cli = parse_command_line();
    if let Err(error) = run(cli).and_then(|()| stdout::check()) {
        if error.downcast_ref::<Reported>().is_none() {
            report(&error);
        }
        std::process::exit(2);
    }
}

/// Prints `error` as every error is printed: `choreo: error: ` and one line, the chain
/// of causes joined by ": ", each said once (an error that already shows its cause is
/// not followed by it again).
fn report(error: &anyhow::Error) {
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
}

/// A command's failure whose errors it has already [`report`]ed: exit 2 with no more.
#[derive(Debug)]
struct Reported;

impl std::fmt::Display for Reported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("errors reported above")
    }
}

impl std::error::Error for Reported {}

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
        cli::Command::Splice(args) => splice::run(&args),
        cli::Command::Demo(args) => demo::run(&args),
        cli::Command::Studio(args) => studio::run(&args),
    }
}

/// How to load clips, from the shared reading flags.
fn load_options(args: &cli::AmcArgs) -> choreo_motion::load::LoadOptions {
    choreo_motion::load::LoadOptions {
        asf: args.asf.clone(),
        amc_fps: args.amc_fps,
        up: args.up,
    }
}

/// Parses the command line. A usage error (an unknown flag, a value that does not
/// parse) is reported like every other error: one line, exit code 2. Help and the
/// version still print in full.
fn parse_command_line() -> cli::Cli {
    match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => error.exit(),
        Err(error) => {
            let args: Vec<String> = std::env::args().collect();
            if error.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                eprintln!("choreo: error: {}", missing_subcommand(&args));
                std::process::exit(2);
            }
            if let Some(message) =
                triple_with_spaces(&args).or_else(|| flag_in_place_of_a_value(&args))
            {
                eprintln!("choreo: error: {message}");
                std::process::exit(2);
            }
            // Clap's first paragraph, on one line; the usage that follows is left out,
            // but not its "did you mean" (a tip in the next paragraph).
            let rendered = error.render().to_string();
            let paragraph = rendered.split("\n\n").next().unwrap_or_default();
            let words: Vec<&str> = paragraph.split_whitespace().collect();
            let message = words.join(" ");
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            let suggested = did_you_mean(&error);
            let help = help_command(&args);
            eprintln!("choreo: error: {message}{suggested} (see '{help}')");
            std::process::exit(2);
        }
    }
}

/// `; did you mean 'tween'?` where clap found a subcommand, flag or value like the
/// mistyped one (its `suggestions`), else nothing.
fn did_you_mean(error: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue};
    let mut similar: Vec<String> = Vec::new();
    for kind in [
        ContextKind::SuggestedSubcommand,
        ContextKind::SuggestedArg,
        ContextKind::SuggestedValue,
    ] {
        match error.get(kind) {
            Some(ContextValue::String(one)) => similar.push(one.clone()),
            Some(ContextValue::Strings(many)) => similar.extend(many.iter().cloned()),
            _ => {}
        }
    }
    if similar.is_empty() {
        return String::new();
    }
    let quoted: Vec<String> = similar.iter().map(|s| format!("'{s}'")).collect();
    format!("; did you mean {}?", quoted.join(" or "))
}

/// The command line's definition, built (its flags' settings resolved).
fn built_command() -> clap::Command {
    use clap::CommandFactory;
    let mut command = cli::Cli::command();
    command.build();
    command
}

/// The help to read for the subcommand the arguments name: `choreo studio --help`,
/// `choreo eval inbetween --help`, or `choreo --help` before any.
fn help_command(args: &[String]) -> String {
    let root = built_command();
    let (_, path) = deepest_subcommand(&root, args);
    std::iter::once("choreo")
        .chain(path)
        .chain(std::iter::once("--help"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The deepest subcommand the arguments name (`eval inbetween`), flags skipped, and
/// the names on the way to it.
fn deepest_subcommand<'a>(
    root: &'a clap::Command,
    args: &[String],
) -> (&'a clap::Command, Vec<&'a str>) {
    let mut command = root;
    let mut path = Vec::new();
    for arg in args.iter().skip(1) {
        match command.find_subcommand(arg) {
            Some(sub) => {
                path.push(sub.get_name());
                command = sub;
            }
            None if arg.starts_with('-') => continue,
            None => break,
        }
    }
    (command, path)
}

/// `choreo` or `choreo corpus` alone: which subcommands the command has, on one line
/// (`choreo demo` named first for a newcomer at the top level).
fn missing_subcommand(args: &[String]) -> String {
    let root = built_command();
    let (command, path) = deepest_subcommand(&root, args);
    let names: Vec<&str> = command
        .get_subcommands()
        .map(|sub| sub.get_name())
        .filter(|name| *name != "help")
        .collect();
    let list = match names.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    let path = std::iter::once("choreo")
        .chain(path)
        .collect::<Vec<_>>()
        .join(" ");
    if path == "choreo" {
        format!("expected a subcommand: {list}; start with 'choreo demo' (see 'choreo --help')")
    } else {
        format!("expected a subcommand of '{path}': {list} (see '{path} --help')")
    }
}

/// `--lengths --test F`: a flag whose value may start with a hyphen (`--lengths -5,15`
/// reaches the number's own check) took the next flag as its value, and clap then
/// blames the file after it. Says which flag went without its value instead.
fn flag_in_place_of_a_value(args: &[String]) -> Option<String> {
    let root = built_command();
    let (command, _) = deepest_subcommand(&root, args);
    let long = |token: &str| {
        let name = token.strip_prefix("--")?;
        command.get_arguments().find(|a| a.get_long() == Some(name))
    };
    args.windows(2).find_map(|pair| {
        let taker = long(&pair[0])?;
        let takes_a_hyphen_value =
            taker.is_allow_hyphen_values_set() && taker.get_action().takes_values();
        (takes_a_hyphen_value && long(&pair[1]).is_some()).then(|| {
            let value = taker
                .get_value_names()
                .and_then(|names| names.first())
                .map_or("VALUE".to_string(), |name| name.to_string());
            format!(
                "{} takes a value ({value}) but the flag {} followed it; give {} its value \
                 first (see '{}')",
                pair[0],
                pair[1],
                pair[0],
                help_command(args)
            )
        })
    })
}

/// `--ic 9.99 10 10` (a triple given with spaces): the advice clap cannot give.
fn triple_with_spaces(args: &[String]) -> Option<String> {
    const TRIPLES: [&str; 3] = ["--ic", "--ref-ic", "--params"];
    let is_number = |text: &String| !text.contains(',') && text.parse::<f64>().is_ok();
    let flag = args.iter().position(|a| TRIPLES.contains(&a.as_str()))?;
    let numbers: Vec<&String> = args[flag + 1..]
        .iter()
        .take(3)
        .take_while(|a| is_number(a))
        .collect();
    (numbers.len() >= 2).then(|| {
        let spaced: Vec<&str> = numbers.iter().map(|n| n.as_str()).collect();
        format!(
            "{} {}: expected the three numbers joined by commas, without spaces, e.g. {} {}",
            args[flag],
            spaced.join(" "),
            args[flag],
            spaced.join(",")
        )
    })
}
