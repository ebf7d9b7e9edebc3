//! `choreo vary`: a chaotic variation of a clip, written as BVH, with its map and
//! analysis on request.

use crate::cli::VaryArgs;
use crate::counted::counted;
use crate::output::{
    expect_extension, refuse_overwriting_inputs, write_atomically, BVH_FILE, JSON_MAP,
};
use anyhow::{bail, Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_chaos::{
    assemble_with_root, default_stride, default_variation_ic, offset_ic, spread_offsets, units_of,
    Analysis, DynamicalSystem, Mapping, System, UnitKind, Varier, Wrapping, MAX_VARIATION_FRAMES,
};
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{clip_format, find_asf, load_clip, ClipFormat};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Three comma-separated numbers.
fn parse_triple(flag: &str, text: &str) -> Result<[f64; 3]> {
    let values = parse_numbers(flag, text)?;
    match values[..] {
        [a, b, c] => Ok([a, b, c]),
        _ => bail!(
            "{flag} {text:?}: expected three comma-separated numbers, got {}",
            values.len()
        ),
    }
}

/// Comma-separated numbers (NaN and infinities pass here and are refused later, by name).
fn parse_numbers(flag: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(|part| {
            part.trim().parse::<f64>().with_context(|| {
                format!("{flag} {text:?}: expected comma-separated numbers, got {part:?}")
            })
        })
        .collect()
}

pub fn run(args: &VaryArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut inputs = vec![args.source.clone()];
    if clip_format(&args.source) == Some(ClipFormat::Amc) {
        if let Ok(asf) = find_asf(&args.source, &options) {
            inputs.push(asf);
        }
    }
    inputs.extend(args.smoothing.corpus.iter().cloned());
    let count_arg = args.count.map(|n| n as usize);
    let count = count_arg.unwrap_or(1);
    let named = |path: &Option<PathBuf>| -> Vec<Option<PathBuf>> {
        (1..=count)
            .map(|k| match count_arg {
                Some(_) => path.as_deref().map(|p| numbered(p, k)),
                None => path.clone(),
            })
            .collect()
    };
    let (bvh_paths, map_paths) = (named(&args.output), named(&args.map));
    for output in bvh_paths.iter().chain(&map_paths).flatten() {
        refuse_overwriting_inputs(output, &inputs)?;
    }
    if let (Some(bvh), Some(map)) = (&args.output, &args.map) {
        refuse_overwriting_inputs(map, std::slice::from_ref(bvh))
            .context("--map and -o name the same file")?;
    }
    if let Some(output) = &args.output {
        expect_extension(output, &BVH_FILE)?;
    }
    if let Some(map) = &args.map {
        expect_extension(map, &JSON_MAP)?;
    }

    // Parse everything before the (possibly long) work.
    let params = match &args.params {
        Some(text) => Some(parse_triple("--params", text)?),
        None => None,
    };
    let system = System::of_kind(args.system, params)?;
    let mapping = args.mapping;
    let unit_kind = args.unit;
    let integrator = args.integrator;
    let ref_ic = match &args.ref_ic {
        Some(text) => parse_triple("--ref-ic", text)?,
        None => system.default_initial_condition(),
    };
    // --count's x offsets, each variation's initial condition.
    let x_offsets: Option<Vec<f64>> = match (&args.ic, count_arg, &args.offsets) {
        (None, Some(count), Some(text)) => {
            let offsets = parse_numbers("--offsets", text)?;
            if offsets.len() != count {
                bail!(
                    "--offsets {text:?}: expected {count} offsets for --count {count}, got {}",
                    offsets.len()
                );
            }
            Some(offsets)
        }
        (None, Some(count), None) => Some(spread_offsets(count)),
        _ => None,
    };
    let ics: Vec<[f64; 3]> = match (&args.ic, &x_offsets) {
        (Some(text), _) => vec![parse_triple("--ic", text)?],
        (None, Some(offsets)) => offsets.iter().map(|dx| offset_ic(ref_ic, *dx)).collect(),
        (None, None) => vec![default_variation_ic(ref_ic)],
    };
    let offsets = match &args.sweep {
        Some(text) => Some(parse_numbers("--sweep", text)?),
        None => None,
    };

    let clip = load_clip(&args.source, &options)?;
    let units = units_of(&clip, &unit_kind)
        .with_context(|| format!("{}: nothing to vary", args.source.display()))?;
    let source_units = units.len();
    let length = args.length.unwrap_or(source_units);

    let mut wrapping = Wrapping::new(system, source_units);
    wrapping.reference_ic = ref_ic;
    wrapping.sampling.integrator = integrator;
    if let Some(step) = args.step {
        wrapping.sampling.step = step;
        wrapping.sampling.stride = default_stride(&system, step, source_units);
    }
    if let Some(stride) = args.stride {
        wrapping.sampling.stride = stride;
    }
    let varier = Varier::new(wrapping, source_units, mapping)?;

    if let Some(offsets) = offsets {
        let mut text = describe(&args.source, &wrapping, mapping, &unit_kind, source_units);
        text.push_str("\n| x offset | fraction kept | opening (units) | boundaries | distinct units | longest run |\n|---|---|---|---|---|---|\n");
        for row in varier.sweep(&offsets, length)? {
            let a = row.analysis;
            writeln!(
                text,
                "| {} | {:.3} | {} | {} | {} | {} |",
                row.x_offset,
                a.fraction_kept,
                a.opening,
                a.boundaries,
                a.distinct_units,
                a.longest_run
            )?;
        }
        // clap refuses --sweep with anything that writes or reports a variation.
        say_text!("{text}");
        return Ok(());
    }

    // Every variation is checked before the first is written, so that a refusal
    // leaves no partial set of numbered outputs behind.
    let mut variations = Vec::with_capacity(ics.len());
    for (k, &ic) in ics.iter().enumerate() {
        let variation = varier.vary(ic, length)?;
        let frames = variation.frames(&units);
        if frames > MAX_VARIATION_FRAMES {
            let which = match count_arg {
                Some(count) => format!(" (variation {} of {count}, nothing written)", k + 1),
                None => String::new(),
            };
            bail!(
                "{}: a variation of {} would hold {frames} frames{which}, expected at most \
                 {MAX_VARIATION_FRAMES} (ask for a shorter --length or a smaller --unit)",
                args.source.display(),
                counted(length, "unit", "units")
            );
        }
        variations.push(variation);
    }

    // The corpus is learned once, at the first variation it smooths, for all of them.
    let mut smoother = crate::smooth::smoother_if_asked(&args.smoothing, &options)?;
    for (k, (((ic, variation), bvh_path), map_path)) in ics
        .iter()
        .copied()
        .zip(&variations)
        .zip(&bvh_paths)
        .zip(&map_paths)
        .enumerate()
    {
        let assembled = assemble_with_root(&clip, &units, variation, args.root.path)?;
        let analysis = variation.analyse(source_units);
        let output_clip = match &mut smoother {
            Some(smoother) => smoother.smooth_at(
                &args.source.display().to_string(),
                &assembled.clip,
                &assembled.boundary_frames,
            )?,
            None => assembled.clip,
        };

        if let Some(path) = bvh_path {
            write_atomically(path, write_bvh(&output_clip).as_bytes())?;
            if let Some(offsets) = &x_offsets {
                // Which variation is which, to choose among them.
                say!(
                    "  x offset {}: {}, opening {} as the source, {} of {} units played",
                    offsets[k],
                    counted(analysis.boundaries, "boundary", "boundaries"),
                    counted(analysis.opening, "unit", "units"),
                    analysis.distinct_units,
                    source_units
                );
            }
        }
        if let Some(path) = map_path {
            let map = VariationMap::new(
                &args.source,
                &wrapping,
                ic,
                mapping,
                &unit_kind,
                &units,
                variation,
                &assembled.boundary_frames,
            );
            let map = match bvh_path {
                Some(bvh) => map.describing(bvh, output_clip.frames()),
                None => map,
            };
            write_atomically(path, map.to_json().as_bytes())?;
        }
        if args.report {
            let mut text = describe(&args.source, &wrapping, mapping, &unit_kind, source_units);
            text.push('\n');
            let opening_frames = assembled
                .unit_start_frames
                .get(analysis.opening)
                .copied()
                .unwrap_or(output_clip.frames());
            report(
                &mut text,
                &analysis,
                ic,
                output_clip.frames(),
                opening_frames,
                clip.frame_time,
            )?;
            say_text!("{text}");
        }
    }
    Ok(())
}

/// `path` with `_K` after its stem: `out.bvh` -> `out_3.bvh`.
fn numbered(path: &std::path::Path, k: usize) -> PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(ext) => format!("{stem}_{k}.{}", ext.to_string_lossy()),
        None => format!("{stem}_{k}"),
    };
    path.with_file_name(name)
}

fn describe(
    source: &std::path::Path,
    wrapping: &Wrapping,
    mapping: Mapping,
    unit_kind: &UnitKind,
    source_units: usize,
) -> String {
    let [a, b, c] = wrapping.system.params();
    let [x, y, z] = wrapping.reference_ic;
    let sampling = &wrapping.sampling;
    format!(
        "{}: {source_units} {} units; {} ({a}, {b}, {c}) from ({x}, {y}, {z}), {} h = {}, stride {} ({} time units); mapping {}",
        source.display(),
        unit_kind.name(),
        wrapping.system.name(),
        sampling.integrator.name(),
        sampling.step,
        sampling.stride,
        source_units as f64 * sampling.sample_interval(),
        mapping.name()
    )
}

fn report(
    text: &mut String,
    analysis: &Analysis,
    ic: [f64; 3],
    output_frames: usize,
    opening_frames: usize,
    frame_time: f64,
) -> Result<()> {
    let [x, y, z] = ic;
    writeln!(
        text,
        "variation from ({x}, {y}, {z}): {}, {}",
        counted(analysis.units, "unit", "units"),
        counted(output_frames, "frame", "frames")
    )?;
    writeln!(text, "fraction kept: {:.3}", analysis.fraction_kept)?;
    writeln!(
        text,
        "opening equal to the source: {} ({}, {:.3} s)",
        counted(analysis.opening, "unit", "units"),
        counted(opening_frames, "frame", "frames"),
        opening_frames as f64 * frame_time
    )?;
    writeln!(text, "boundaries: {}", analysis.boundaries)?;
    writeln!(
        text,
        "distinct source units: {} of {}",
        analysis.distinct_units, analysis.source_units
    )?;
    writeln!(
        text,
        "longest run: {}",
        counted(analysis.longest_run, "unit", "units")
    )?;
    Ok(())
}
