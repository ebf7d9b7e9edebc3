//! `choreo eval inbetween`: in-betweening methods measured under the LAFAN1 protocol;
//! `choreo eval variation`: whole variations measured with the dance-generation measures.

use crate::cli::{EvalArgs, EvalCommand, InbetweenArgs, VariationArgs};
use crate::counted::counted;
use crate::output;
use crate::progress;
use anyhow::{bail, Context, Result};
use choreo_chaos::System;
use choreo_eval::dance::Segmentation;
use choreo_eval::variation::{
    evaluate_variations, VariationProgress, VariationProtocol, VariationReport, VariationRow,
};
use choreo_eval::{evaluate, intervals, prepare_clip, MethodRegistry, Protocol, ReportFile};
use choreo_motion::inbetween::{Inbetween, InbetweenError};
use choreo_motion::load::{find_clip_files, load_clip, LoadOptions};
use choreo_motion::Clip;
use choreo_render::measures::{
    MeasureCurve, MeasurePanel, MeasureRow, MeasuresFigure, ReferenceLine,
};
use choreo_render::{Format, PngOptions};
use std::path::PathBuf;

/// The bootstrap's seed: a report's intervals are the same every time it is made.
const BOOTSTRAP_SEED: u64 = 1998;

pub fn run(args: EvalArgs) -> Result<()> {
    match args.command {
        EvalCommand::Inbetween(args) => inbetween(args),
        EvalCommand::Variation(args) => variation(args),
    }
}

/// The baselines and choreo-tween's methods, by name: as they tween (`eval inbetween`),
/// or as they smooth (`eval variation`: choreo_tween::method::learn_smoothing_method,
/// the in-betweens `choreo smooth` makes).
pub fn methods(smoothing: bool) -> MethodRegistry {
    let mut registry = MethodRegistry::with_baselines();
    let learn = if smoothing {
        choreo_tween::method::learn_smoothing_method
    } else {
        choreo_tween::method::learn_method
    };
    for name in choreo_tween::method::METHOD_NAMES {
        registry.register(
            name,
            Box::new(move |corpus: &[Clip]| {
                learn(name, corpus).map_err(|error| InbetweenError::Method(Box::new(error)))
            }),
        );
    }
    registry
}

fn inbetween(args: InbetweenArgs) -> Result<()> {
    let registry = methods(false);
    registry.check(&args.methods)?;
    refuse_repeated("--methods", &args.methods)?;
    refuse_repeated("--lengths", &args.lengths)?;
    if args.bootstrap.is_some() {
        if let Some(missing) = args.relative_to.iter().find(|r| !args.methods.contains(r)) {
            bail!(
                "--relative-to {missing}: not among the measured methods (--methods {}); \
                 the bootstrap's ratios are to a method measured on the same windows",
                args.methods.join(",")
            );
        }
    }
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
        output::check_output(json, &output::JSON_REPORT, &inputs)?;
    }
    let corpus = load_and_prepare(&corpus_files, &options, &protocol)?;
    let test = load_and_prepare(&test_files, &options, &protocol)?;
    refuse_repeats_and_leaks(&corpus_files, &corpus, &test_files, &test)?;

    let methods = registry.learn_all(&args.methods, &corpus)?;
    let method_refs: Vec<&dyn Inbetween> = methods.iter().map(|m| m.as_ref()).collect();
    let mut report = evaluate(&method_refs, &corpus, &test, &protocol)?;
    report.protocol.corpus = corpus_files
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    report.protocol.test = test_files.iter().map(|p| p.display().to_string()).collect();

    say_text!("{}", report.markdown());
    if args.npss_by_joint {
        say_text!("{}", report.npss_by_joint_markdown());
    }
    if let Some(count) = args.worst_windows {
        say_text!("{}", report.worst_windows_markdown(count));
    }
    if args.by_clip {
        say_text!("{}", report.by_clip_markdown());
    }
    let bootstrap = args.bootstrap.map(|resamples| {
        intervals::Bootstrap::of(
            &report,
            &args.relative_to,
            resamples as usize,
            BOOTSTRAP_SEED,
        )
    });
    if let Some(bootstrap) = &bootstrap {
        say_text!("{}", bootstrap.markdown());
    }
    if let Some(json) = &args.json {
        output::write_json(json, &ReportFile::new(&report, bootstrap.as_ref()))?;
    }
    Ok(())
}

/// Refuses a list that names one value twice (it would be measured twice).
fn refuse_repeated<T: PartialEq + std::fmt::Display>(flag: &str, values: &[T]) -> Result<()> {
    for (k, value) in values.iter().enumerate() {
        if values[..k].contains(value) {
            bail!("{flag} names {value} twice; expected each once");
        }
    }
    Ok(())
}

/// Refuses a file given twice (in `--corpus` or in `--test`: its windows would count
/// twice) and a test take that is also a corpus take, by path or by content (a copy: the
/// same motion, as loaded and prepared): the protocol measures takes held out of the
/// corpus, and a method that has learned the test take scores as if it had not.
fn refuse_repeats_and_leaks(
    corpus_files: &[PathBuf],
    corpus: &[Clip],
    test_files: &[PathBuf],
    test: &[Clip],
) -> Result<()> {
    let canonical = |files: &[PathBuf]| -> Vec<PathBuf> {
        files
            .iter()
            .map(|path| path.canonicalize().unwrap_or_else(|_| path.clone()))
            .collect()
    };
    let (corpus_paths, test_paths) = (canonical(corpus_files), canonical(test_files));
    for (flag, files, paths) in [
        ("--corpus", corpus_files, &corpus_paths),
        ("--test", test_files, &test_paths),
    ] {
        for (k, path) in paths.iter().enumerate() {
            if let Some(j) = paths[..k].iter().position(|earlier| earlier == path) {
                bail!(
                    "{flag} names {} twice (also as {}): each take counts once; give it once",
                    files[k].display(),
                    files[j].display()
                );
            }
        }
    }
    // The clips' names are their files' stems: compare what they hold.
    let same_motion = |a: &Clip, b: &Clip| {
        a.frame_time == b.frame_time && a.skeleton == b.skeleton && a.poses == b.poses
    };
    for (k, (path, clip)) in test_paths.iter().zip(test).enumerate() {
        let in_corpus = |j: &usize| corpus_paths[*j] == *path || same_motion(&corpus[*j], clip);
        if let Some(j) = (0..corpus.len()).find(in_corpus) {
            let how = if corpus_paths[j] == *path {
                "is also in"
            } else {
                "has the same content as"
            };
            bail!(
                "--test {} {how} --corpus ({}): the test takes must be held out of the corpus (a method that learned a take is not measured on it); remove it from one of them",
                test_files[k].display(),
                corpus_files[j].display()
            );
        }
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

fn variation(args: VariationArgs) -> Result<()> {
    let registry = methods(true);
    registry.check(&args.smooth_methods)?;
    refuse_repeated("--smooth-methods", &args.smooth_methods)?;
    let offsets = parse_offsets(&args.offsets)?;
    let protocol = VariationProtocol {
        offsets,
        systems: args
            .systems
            .iter()
            .map(|&kind| System::of_kind(kind, None))
            .collect::<Result<_, _>>()?,
        mappings: args.mappings.clone(),
        units: args.units.clone(),
        seeds: args.seeds,
        segmentation: Segmentation {
            length_s: args.segment,
            hop_s: args.hop,
        },
        half_window: args.half_window,
        ..VariationProtocol::default()
    };
    protocol.validate()?;
    let options = crate::load_options(&args.amc);
    let source_files = find_clip_files(&args.sources)?;
    let corpus_files = find_clip_files(&args.corpus)?;
    let inputs: Vec<PathBuf> = corpus_files.iter().chain(&source_files).cloned().collect();
    for output in args.json.iter().chain(&args.plot) {
        output::refuse_overwriting_inputs(output, &inputs)?;
    }
    if let Some(json) = &args.json {
        output::expect_extension(json, &output::JSON_REPORT)?;
    }
    let figure_format = args
        .plot
        .as_deref()
        .map(Format::still_from_path)
        .transpose()?;
    // --dpi and --width are for a PNG plot: refused, not ignored, otherwise.
    if figure_format != Some(Format::Png) {
        let what = match &args.plot {
            Some(plot) => format!("{} is not a .png", plot.display()),
            None => "there is no --plot".to_string(),
        };
        if let Some(dpi) = args.dpi {
            bail!("--dpi {dpi}: expected a .png --plot ({what})");
        }
        if let Some(width) = args.width {
            bail!("--width {width}: expected a .png --plot ({what})");
        }
    }
    let prepare = Protocol {
        fps: protocol.fps,
        ..Protocol::default()
    };
    let corpus = load_and_prepare(&corpus_files, &options, &prepare)?;
    let sources = load_and_prepare(&source_files, &options, &prepare)?;
    let names: Vec<String> = source_files
        .iter()
        .map(|p| p.display().to_string())
        .collect();

    let methods = registry.learn_all(&args.smooth_methods, &corpus)?;
    let method_refs: Vec<&dyn Inbetween> = methods.iter().map(|m| m.as_ref()).collect();
    let bar = progress::bar("measuring variations", !args.quiet);
    let mut report = evaluate_variations(
        &sources,
        &names,
        &corpus,
        &method_refs,
        &protocol,
        &mut |p: VariationProgress| progress::advance(&bar, p.done, p.total),
    )?;
    bar.finish_and_clear();
    report.corpus_files = corpus_files
        .iter()
        .map(|p| p.display().to_string())
        .collect();

    say_text!("{}", report.markdown());
    if let Some(json) = &args.json {
        output::write_json(json, &ReportFile::new(&report, None))?;
    }
    if let (Some(path), Some(format)) = (&args.plot, figure_format) {
        let figure = measures_figure(&report);
        let bytes = match format {
            Format::Png => choreo_render::render_png_with(
                &figure,
                PngOptions {
                    width: args.width,
                    dpi: args.dpi,
                },
            )?,
            _ => choreo_render::render(&figure, format)?,
        };
        output::write_atomically(path, &bytes)?;
    }
    Ok(())
}

/// Comma-separated offsets, at least one, each a finite number.
fn parse_offsets(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect();
    if parts.is_empty() {
        bail!("--offsets {text:?}: expected at least one comma-separated number");
    }
    parts
        .iter()
        .map(|part| match part.parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(value),
            _ => bail!("--offsets {text:?}: expected finite numbers, got {part:?}"),
        })
        .collect()
}

/// The measures against the offset: a row per (system, mapping, unit), a column per
/// measure, a curve per (chaos or shuffle, method); the source and the corpus as lines.
fn measures_figure(report: &VariationReport) -> MeasuresFigure {
    type Pick = fn(&VariationRow) -> Option<f64>;
    // (caption, y axis: what and in which unit, the value, the corpus's own). FID and
    // Div are of z-scored features (docs/evaluation.md), PFC of speeds in body heights
    // a second, the jump a ratio of rotation changes.
    let measures: [(&str, &str, Pick, Option<f64>); 6] = [
        ("FID_k (kinetic)", "FID (z-score²)", |r| r.fid_k, None),
        ("FID_g (geometric)", "FID (z-score²)", |r| r.fid_g, None),
        (
            "Div_k (kinetic)",
            "mean pair distance (z-score)",
            |r| r.div_k,
            report.corpus.div_k,
        ),
        (
            "Div_g (geometric)",
            "mean pair distance (z-score)",
            |r| r.div_g,
            report.corpus.div_g,
        ),
        (
            "PFC (foot contact)",
            "PFC ((body heights/s)²)",
            |r| r.pfc,
            report.corpus.pfc,
        ),
        (
            "boundary jump",
            "p99 jump / corpus p99 (ratio)",
            |r| r.jump_p99_ratio,
            None,
        ),
    ];
    let source = report.rows.iter().find(|r| r.kind == "source");
    let mut versions = vec!["raw".to_string()];
    versions.extend(report.methods.iter().cloned());
    let mut groups: Vec<(String, String, String)> = Vec::new();
    for row in report.rows.iter().filter(|r| r.kind == "chaos") {
        let key = (
            row.system.clone().unwrap_or_default(),
            row.mapping.clone().unwrap_or_default(),
            row.unit.clone().unwrap_or_default(),
        );
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    let rows = groups
        .iter()
        .map(|(system, mapping, unit)| {
            let in_group = |r: &&VariationRow| {
                r.system.as_deref() == Some(system)
                    && r.mapping.as_deref() == Some(mapping)
                    && r.unit.as_deref() == Some(unit)
            };
            let panels = measures
                .iter()
                .map(|(name, y_label, pick, corpus)| {
                    let mut curves = Vec::new();
                    for kind in ["chaos", "shuffle"] {
                        for (colour, version) in versions.iter().enumerate() {
                            let points = report
                                .rows
                                .iter()
                                .filter(in_group)
                                .filter(|r| r.kind == kind && &r.method == version)
                                .filter_map(|r| Some((r.offset?, pick(r)?)))
                                .collect();
                            curves.push(MeasureCurve {
                                label: format!("{kind}, {version}"),
                                colour,
                                dashed: kind == "shuffle",
                                points,
                            });
                        }
                    }
                    let mut references = Vec::new();
                    if let Some(value) = source.and_then(pick) {
                        references.push(ReferenceLine {
                            label: "source".into(),
                            value,
                            dotted: false,
                        });
                    }
                    if let Some(value) = corpus {
                        references.push(ReferenceLine {
                            label: "corpus".into(),
                            value: *value,
                            dotted: true,
                        });
                    }
                    MeasurePanel {
                        measure: name.to_string(),
                        y_label: y_label.to_string(),
                        curves,
                        references,
                    }
                })
                .collect();
            MeasureRow {
                label: format!("{system}, {mapping} mapping, {unit} units"),
                panels,
            }
        })
        .collect();
    MeasuresFigure::new(
        format!(
            "Variations of {} against a corpus of {} ({})",
            counted(report.sources.len(), "source", "sources"),
            counted(report.corpus.clips, "clip", "clips"),
            counted(report.protocol.seeds, "seed", "seeds")
        ),
        "initial-condition offset",
        rows,
    )
}
