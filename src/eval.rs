//! `choreo eval inbetween`: in-betweening methods measured under the LAFAN1 protocol.

use crate::cli::{EvalArgs, EvalCommand, InbetweenArgs};
use crate::output;
use anyhow::{Context, Result};
use choreo_eval::{evaluate, prepare_clip, MethodRegistry, Protocol};
use choreo_motion::inbetween::{Inbetween, InbetweenError};
use choreo_motion::load::{find_clip_files, load_clip, LoadOptions};
use choreo_motion::Clip;
use std::path::PathBuf;

pub fn run(args: EvalArgs) -> Result<()> {
    match args.command {
        EvalCommand::Inbetween(args) => inbetween(args),
    }
}

/// The baselines and choreo-tween's methods, by name.
pub fn methods() -> MethodRegistry {
    let mut registry = MethodRegistry::with_baselines();
    for name in choreo_tween::method::METHOD_NAMES {
        registry.register(
            name,
            Box::new(move |corpus: &[Clip]| {
                choreo_tween::method::learn_method(name, corpus)
                    .map_err(|error| InbetweenError::Method(Box::new(error)))
            }),
        );
    }
    registry
}

fn inbetween(args: InbetweenArgs) -> Result<()> {
    let registry = methods();
    registry.check(&args.methods)?;
    let protocol = Protocol {
        lengths: args.lengths.clone(),
        ..Protocol::default()
    };
    protocol.validate()?;
    let options = crate::load_options(&args.amc);
    let corpus_files = find_clip_files(&args.corpus)?;
    let test_files = find_clip_files(&args.test)?;
    if let Some(json) = &args.json {
        let inputs: Vec<PathBuf> = corpus_files.iter().chain(&test_files).cloned().collect();
        output::refuse_overwriting_inputs(json, &inputs)?;
    }
    let corpus = load_and_prepare(&corpus_files, &options, &protocol)?;
    let test = load_and_prepare(&test_files, &options, &protocol)?;

    let methods: Vec<Box<dyn Inbetween>> = args
        .methods
        .iter()
        .map(|name| registry.learn(name, &corpus))
        .collect::<Result<_, _>>()?;
    let method_refs: Vec<&dyn Inbetween> = methods.iter().map(|m| m.as_ref()).collect();
    let mut report = evaluate(&method_refs, &corpus, &test, &protocol)?;
    report.protocol.corpus = corpus_files
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    report.protocol.test = test_files.iter().map(|p| p.display().to_string()).collect();

    print!("{}", report.markdown());
    if let Some(json) = &args.json {
        let mut text =
            serde_json::to_string_pretty(&report).context("cannot write the report as JSON")?;
        text.push('\n');
        output::write_atomically(json, text.as_bytes())?;
    }
    Ok(())
}

/// Loads each file and puts it in the protocol's form (main joints, protocol rate).
fn load_and_prepare(
    files: &[PathBuf],
    options: &LoadOptions,
    protocol: &Protocol,
) -> Result<Vec<Clip>> {
    files
        .iter()
        .map(|path| {
            let clip = load_clip(path, options)?;
            prepare_clip(&clip, protocol).with_context(|| {
                format!("{}: cannot prepare the clip for evaluation", path.display())
            })
        })
        .collect()
}
