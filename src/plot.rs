//! `choreo plot`: load the inputs, build the figure's plain data, render, write.

use crate::cli::{
    AmcArgs, AngleKindArg, BoundaryMarksArg, FigureOutput, LayoutArg, PlotAnglesArgs, PlotAnimArgs,
    PlotArgs, PlotAttractorArgs, PlotFigure, PlotFilmstripArgs, PlotGraphArgs, PlotMapArgs,
    PlotPoseArgs,
};
use crate::output;
use anyhow::{bail, Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_motion::anatomy::Hinge;
use choreo_motion::load::{clip_format, find_asf, ClipFormat};
use choreo_motion::main_joint_map;
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::{Clip, FrameRef};
use choreo_render::angles::{
    unwrap_to, AngleCurve, AnglePanel, AngleTracesFigure, BoundaryMarks, CurveKind,
};
use choreo_render::anim::{AnimatedClip, Animation};
use choreo_render::attractor::AttractorFigure;
use choreo_render::filmstrip::{evenly_spaced, FilmPanel, Filmstrip};
use choreo_render::graph::{GraphLayout, TransitionGraphFigure};
use choreo_render::map::VariationMapFigure;
use choreo_render::stick::{LengthUnit, PoseFigure, StickPose, View};
use choreo_render::{tick, Figure, Format, PngOptions};
use choreo_tween::pruning::Pruning;
use std::path::{Path, PathBuf};

pub fn run(args: PlotArgs) -> Result<()> {
    match args.figure {
        PlotFigure::Pose(args) => pose(args),
        PlotFigure::Filmstrip(args) => filmstrip(args),
        PlotFigure::Angles(args) => angles(args),
        PlotFigure::Anim(args) => anim(args),
        PlotFigure::Map(args) => map(args),
        PlotFigure::Attractor(args) => attractor(args),
        PlotFigure::Graph(args) => graph(args),
    }
}

fn map(args: PlotMapArgs) -> Result<()> {
    check_still_output(&args.output, &[&args.map])?;
    let map = VariationMap::read(&args.map)?;
    let title = args.output.title.clone().unwrap_or_else(|| {
        if map.is_splice() {
            let mut clips: Vec<String> = Vec::new();
            for source in &map.sources {
                let name = clip_name(Path::new(source));
                if !clips.contains(&name) {
                    clips.push(name);
                }
            }
            return format!(
                "Splice map: {} segments of {}",
                map.chosen.len(),
                clips.join(", ")
            );
        }
        format!(
            "Variation map: {} ({} from ({}), {} mapping)",
            source_name(&map, &args.map),
            map.system,
            map.ic.map(tick).join(", "),
            map.mapping
        )
    });
    let mut figure = VariationMapFigure::new(title, map.chosen.clone(), map.units.len());
    figure.unit_name = map.unit.clone();
    if map.is_splice() {
        figure.boundaries = map.splice_breaks();
    }
    write_figure(&figure, &args.output, std::slice::from_ref(&args.map))
}

fn source_name(map: &VariationMap, path: &Path) -> String {
    if map.source.is_empty() {
        clip_name(path)
    } else {
        clip_name(Path::new(&map.source))
    }
}

fn attractor(args: PlotAttractorArgs) -> Result<()> {
    check_still_output(&args.output, &[&args.map])?;
    let map = VariationMap::read(&args.map)?;
    if map.is_splice() {
        bail!(
            "{}: a splice's map (choreo splice --map) has no attractor: its order was chosen by hand",
            args.map.display()
        );
    }
    let where_ = || format!("{}", args.map.display());
    let varier = map.varier().with_context(where_)?;
    let variation = varier.vary(map.ic, map.chosen.len()).with_context(where_)?;
    if variation.chosen != map.chosen {
        bail!(
            "{}: the map's system, parameters and initial conditions do not give its chosen units again (a map before format version 1 does not record --step or --stride: was it made with others?)",
            args.map.display()
        );
    }
    let mut figure =
        AttractorFigure::of_variation(&varier, map.ic, map.chosen.len()).with_context(where_)?;
    if let Some(title) = args.output.title.clone() {
        figure.title = title;
    }
    write_figure(&figure, &args.output, std::slice::from_ref(&args.map))
}

/// Loads a motion clip (BVH, or AMC with its ASF).
fn load(path: &Path, amc: &AmcArgs) -> Result<Clip> {
    let clip = choreo_motion::load::load_clip(path, &crate::load_options(amc))?;
    if clip.poses.is_empty() {
        bail!("{}: expected at least one frame", path.display());
    }
    Ok(clip)
}

fn clip_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// A frame (a number from 0, as everywhere in choreo, or a time) checked against the clip.
fn frame_index(clip: &Clip, path: &Path, frame: FrameRef) -> Result<usize> {
    let index = frame.frame(clip.frame_time);
    if index >= clip.frames() {
        let last = clip.frames() - 1;
        match frame {
            FrameRef::Frame(_) => bail!(
                "{}: frame {index} is outside the clip's frames 0 to {last} (both included)",
                path.display()
            ),
            FrameRef::Seconds(_) => bail!(
                "{}: {frame} (frame {index}) is outside the clip's frames 0 to {last} (both included; 0 to {} s)",
                path.display(),
                tick(last as f64 * clip.frame_time)
            ),
        }
    }
    Ok(index)
}

/// A boundary's frame: the first frame of a new run, so after the clip's first.
fn boundary_index(clip: &Clip, path: &Path, boundary: FrameRef) -> Result<usize> {
    let k = frame_index(clip, path, boundary)?;
    if k == 0 {
        bail!("--boundary {boundary}: expected a frame after the first (the first frame of a new run)");
    }
    Ok(k)
}

/// A `--smoothed` clip is the clip after `choreo smooth`, which keeps its frame rate
/// and frame count: another clip would be drawn on the wrong time base.
fn check_smoothed(clip: &Clip, path: &Path, smoothed: &Clip, smoothed_path: &Path) -> Result<()> {
    let same_rate = (smoothed.frame_time - clip.frame_time).abs() <= 1e-6 * clip.frame_time;
    if !same_rate || smoothed.frames() != clip.frames() {
        bail!(
            "--smoothed {}: {} fps and {} frames, expected the same frame rate and frame count as {} ({} fps, {} frames): a smoothed clip keeps both",
            smoothed_path.display(),
            tick(smoothed.fps()),
            smoothed.frames(),
            path.display(),
            tick(clip.fps()),
            clip.frames()
        );
    }
    Ok(())
}

/// Checks the output's format, refuses to overwrite inputs, renders and writes.
fn write_figure<F: Figure>(figure: &F, output: &FigureOutput, inputs: &[PathBuf]) -> Result<()> {
    output::refuse_overwriting_inputs(&output.output, inputs)?;
    let bytes = match Format::still_from_path(&output.output)? {
        Format::Png => choreo_render::render_png_with(
            figure,
            PngOptions {
                width: output.width,
                dpi: output.dpi,
            },
        )?,
        _ => {
            refuse_png_options(output, "an SVG has no pixels to count")?;
            choreo_render::render_for_path(figure, &output.output)?
        }
    };
    output::write_atomically(&output.output, &bytes)?;
    Ok(())
}

/// --dpi and --width are for PNGs: refused, not ignored, for another output (`why`).
fn refuse_png_options(output: &FigureOutput, why: &str) -> Result<()> {
    if let Some(dpi) = output.dpi {
        bail!("--dpi {dpi}: expected a .png output ({why})");
    }
    if let Some(width) = output.width {
        bail!("--width {width}: expected a .png output ({why})");
    }
    Ok(())
}

/// The length unit of `clip`'s skeleton for scale bars: `--units` if given; an ASF's
/// own unit for an AMC; for a BVH (which does not say), millimetres, centimetres or
/// metres when the figure's height reads as a person's in them (said on the terminal),
/// else unknown.
fn length_unit(
    path: &Path,
    clip: &Clip,
    amc: &AmcArgs,
    units: Option<&LengthUnit>,
) -> Result<LengthUnit> {
    if let Some(units) = units {
        return Ok(units.clone());
    }
    if clip_format(path) == Some(ClipFormat::Amc) {
        let asf = choreo_motion::asf::read_asf(&find_asf(path, &crate::load_options(amc))?)?;
        return Ok(LengthUnit::Metres(asf.meters_per_unit()));
    }
    let height = clip.body_size();
    let unit = LengthUnit::from_figure_height(height);
    if let LengthUnit::Metres(metres) = unit {
        say!(
            "scale bar in {}: the figure stands {} units tall (--units to say otherwise)",
            match metres {
                m if m < 0.005 => "millimetres",
                m if m < 0.5 => "centimetres",
                _ => "metres",
            },
            tick((height * 10.0).round() / 10.0)
        );
    }
    Ok(unit)
}

/// Before any work: the output is a PNG or SVG and names none of the inputs.
fn check_still_output(output: &FigureOutput, inputs: &[&Path]) -> Result<()> {
    Format::still_from_path(&output.output)?;
    let inputs: Vec<PathBuf> = inputs.iter().map(|p| p.to_path_buf()).collect();
    output::refuse_overwriting_inputs(&output.output, &inputs)
}

fn pose(args: PlotPoseArgs) -> Result<()> {
    let (file, frame) = args
        .input
        .rsplit_once('@')
        .with_context(|| format!("{}: expected FILE@FRAME, e.g. dance.bvh@120", args.input))?;
    let frame: FrameRef = frame
        .parse()
        .map_err(|e: String| anyhow::anyhow!("{}: expected FILE@FRAME: {e}", args.input))?;
    let path = PathBuf::from(file);
    check_still_output(&args.output, &[&path])?;
    let clip = load(&path, &args.amc)?;
    let index = frame_index(&clip, &path, frame)?;
    let views = if args.views.is_empty() {
        vec![View::FRONT, View::SIDE]
    } else {
        args.views.clone()
    };
    let title = args.output.title.clone().unwrap_or_else(|| {
        format!(
            "{}, frame {index} ({:.2} s)",
            clip_name(&path),
            index as f64 * clip.frame_time
        )
    });
    let mut figure = PoseFigure::new(
        title,
        StickPose::from_pose(&clip.skeleton, &clip.poses[index]),
        views,
    );
    figure.units = length_unit(&path, &clip, &args.amc, args.units.as_ref())?;
    write_figure(&figure, &args.output, &[path])
}

fn filmstrip(args: PlotFilmstripArgs) -> Result<()> {
    let mut all_inputs = vec![args.input.as_path()];
    all_inputs.extend(args.smoothed.as_deref());
    check_still_output(&args.output, &all_inputs)?;
    let view = args.view;
    let clip = load(&args.input, &args.amc)?;
    let name = clip_name(&args.input);
    let mut inputs = vec![args.input.clone()];
    let mut strip = if let (Some(from), Some(to)) = (args.from, args.to) {
        let (a, b) = (
            frame_index(&clip, &args.input, from)?,
            frame_index(&clip, &args.input, to)?,
        );
        if b <= a + 1 {
            bail!("--from {from} --to {to}: expected the end at least two frames after the start");
        }
        let between = b - a - 1;
        // Evenly spaced frames strictly between a and b.
        let indices: Vec<usize> = evenly_spaced(between, args.frames)
            .into_iter()
            .map(|i| a + 1 + i)
            .collect();
        let shown = indices.len();
        let at = |i: usize| format!("{i} · {:.2} s", i as f64 * clip.frame_time);
        let frames = indices
            .iter()
            .map(|&i| FilmPanel::of_frame(&clip, i, at(i)))
            .collect();
        let title = args
            .output
            .title
            .clone()
            .unwrap_or_else(|| format!("{name}: frames {a} to {b}"));
        let mut strip = Filmstrip::tween(
            title,
            FilmPanel::of_frame(&clip, a, format!("start: frame {}", at(a))),
            FilmPanel::of_frame(&clip, b, format!("end: frame {}", at(b))),
            frames,
        );
        // Any clip's frames, not necessarily a tween: the arrow says how long between.
        strip.arrow_label = Some(format!("{:.2} s later", (b - a) as f64 * clip.frame_time));
        strip.rows[1].heading = if shown == between {
            format!("the {between} frames between them")
        } else {
            format!("{shown} of the {between} frames between them, evenly spaced")
        };
        strip
    } else {
        let boundary = args.boundary.with_context(|| {
            format!(
                "{}: expected which frames to draw: --from F --to G (the frames between two postures) or --boundary K (the frames around a boundary)",
                args.input.display()
            )
        })?;
        let k = boundary_index(&clip, &args.input, boundary)?;
        let row = |clip: &Clip, path: &Path| -> Result<(Vec<FilmPanel>, Option<usize>)> {
            if k >= clip.frames() {
                bail!(
                    "{}: frame {k} is outside the clip's frames 0 to {} (both included)",
                    path.display(),
                    clip.frames() - 1
                );
            }
            Ok(FilmPanel::around_boundary(clip, k, args.around, |i| {
                format!("{i}")
            }))
        };
        let raw = row(&clip, &args.input)?;
        let title = args
            .output
            .title
            .clone()
            .unwrap_or_else(|| format!("{name}: the boundary before frame {k}"));
        match &args.smoothed {
            Some(path) => {
                let smoothed_clip = load(path, &args.amc)?;
                check_smoothed(&clip, &args.input, &smoothed_clip, path)?;
                inputs.push(path.clone());
                let smoothed = row(&smoothed_clip, path)?;
                Filmstrip::boundary(title, raw, smoothed)
            }
            None => {
                let mut strip = Filmstrip::boundary(title, raw, (Vec::new(), None));
                strip.rows.truncate(1);
                let row = &mut strip.rows[0];
                if let (Some(first), Some(last)) = (row.panels.first(), row.panels.last()) {
                    row.heading = format!("frames {} to {}", first.caption, last.caption);
                }
                strip
            }
        }
    };
    strip.view = view;
    strip.units = length_unit(&args.input, &clip, &args.amc, args.units.as_ref())?;
    write_figure(&strip, &args.output, &inputs)
}

/// A joint's curves as `--angles` asks: a hinge joint's flexion (one curve), or its
/// Euler angles.
fn joint_curves(
    clip: &Clip,
    joint: usize,
    kind: CurveKind,
    angles: AngleKindArg,
) -> Vec<AngleCurve> {
    match (angles, Hinge::of(&clip.skeleton, joint)) {
        (AngleKindArg::Flexion, Some(hinge)) => vec![AngleCurve {
            label: "flexion".into(),
            degrees: hinge.flexion_degrees(clip),
            colour: 0,
            kind,
        }],
        _ => AngleCurve::euler(clip, joint, kind),
    }
}

/// How `plot angles` draws Euler angles (the figure's note, as its --angles help says).
const EULER_NOTE: &str = "Euler angles unwrapped over time (no jumps of a whole turn), each trace starting in (-180°, 180°]";
const EULER_NOTE_SMOOTHED: &str = "Euler angles unwrapped over time from a start in (-180°, 180°]; each smoothed angle shifted by whole turns to within 180° of the raw one at that frame";

fn angles(args: PlotAnglesArgs) -> Result<()> {
    let mut all_inputs = vec![args.input.as_path()];
    all_inputs.extend(args.smoothed.as_deref());
    all_inputs.extend(args.map.as_deref());
    check_still_output(&args.output, &all_inputs)?;
    let clip = load(&args.input, &args.amc)?;
    let mut inputs = vec![args.input.clone()];
    inputs.extend(args.map.clone());
    let mut clip = clip;
    // The input's own joint names and the main-joint role each plays (if its skeleton
    // has them): --joints takes either, a file's own name first.
    let file_names: Vec<String> = clip
        .skeleton
        .joints()
        .iter()
        .map(|j| j.name.clone())
        .collect();
    let roles: Vec<(String, &'static str)> = main_joint_map(&clip.skeleton)
        .map(|map| {
            map.into_iter()
                .map(|(role, j)| (file_names[j].clone(), role))
                .collect()
        })
        .unwrap_or_default();
    let mut on_main_joints = false;
    let smoothed = match &args.smoothed {
        Some(path) => {
            let mut smoothed = load(path, &args.amc)?;
            check_smoothed(&clip, &args.input, &smoothed, path)?;
            if !smoothed.skeleton.same_topology(&clip.skeleton) {
                // `choreo smooth` may write the main joints only: compare on those.
                let on_main = |clip: &Clip, path: &Path| {
                    reduce_to_main_joints(clip).with_context(|| {
                        format!(
                            "{}: the two clips have different skeletons ({} and {} joints), and this one cannot be reduced to the main joints to compare them",
                            path.display(),
                            clip.skeleton.len(),
                            smoothed.skeleton.len()
                        )
                    })
                };
                on_main_joints = true;
                let (raw_joints, smoothed_joints) = (clip.skeleton.len(), smoothed.skeleton.len());
                clip = on_main(&clip, &args.input)?;
                smoothed = on_main(&smoothed, path)?;
                if !smoothed.skeleton.same_topology(&clip.skeleton) {
                    bail!(
                        "{}: expected the same skeleton as {} (even on the main joints they differ)",
                        path.display(),
                        args.input.display()
                    );
                }
                say!(
                    "drawn on the {} main joints: {} has {raw_joints} joints, {} {smoothed_joints}",
                    clip.skeleton.len(),
                    args.input.display(),
                    path.display()
                );
            }
            inputs.push(path.clone());
            Some(smoothed)
        }
        None => None,
    };
    let mut panels = Vec::new();
    for name in &args.joints {
        // (the file's own name, its role): by the file's name first, else by role.
        let (own, role) = if file_names.contains(name) {
            let role = roles.iter().find(|(n, _)| n == name).map(|(_, role)| *role);
            (name.clone(), role)
        } else if let Some((own, role)) = roles.iter().find(|(_, role)| role == name) {
            (own.clone(), Some(*role))
        } else {
            let listed: Vec<String> = roles
                .iter()
                .map(|(own, role)| format!("{role} ({own})"))
                .collect();
            let roles_text = if listed.is_empty() {
                "no main-joint roles recognised".to_string()
            } else {
                format!("or the main-joint roles {}", listed.join(", "))
            };
            bail!(
                "{}: no joint named '{name}' (expected one of the file's joints {}; {roles_text})",
                args.input.display(),
                file_names.join(", ")
            );
        };
        let in_clip = if on_main_joints {
            role.map(str::to_string)
        } else {
            Some(own.clone())
        };
        let joint = in_clip
            .and_then(|n| clip.skeleton.index_of(&n))
            .with_context(|| {
                format!(
                    "{}: joint '{name}' is not one of the main joints the two clips are compared on ({})",
                    args.input.display(),
                    clip.skeleton.joint_names().join(", ")
                )
            })?;
        let raw_kind = if smoothed.is_some() {
            CurveKind::Raw
        } else {
            CurveKind::Single
        };
        let mut curves = joint_curves(&clip, joint, raw_kind, args.angles);
        if let Some(smoothed) = &smoothed {
            let mut after = joint_curves(smoothed, joint, CurveKind::Smoothed, args.angles);
            // On the raw traces' turn: the two differ by what smoothing changed only.
            for curve in &mut after {
                if let Some(raw) = curves.iter().find(|c| c.label == curve.label) {
                    unwrap_to(&mut curve.degrees, &raw.degrees);
                }
            }
            curves.extend(after);
        }
        let named = match role {
            Some(role) if role != own => format!("{own} ({role})"),
            _ => own.clone(),
        };
        let is_flexion = curves.iter().any(|c| c.label == "flexion");
        panels.push(AnglePanel {
            joint: if is_flexion {
                format!("{named} flexion, 0 = straight")
            } else {
                named
            },
            curves,
        });
    }
    let title = args.output.title.clone().unwrap_or_else(|| {
        let what = if smoothed.is_some() {
            ", before and after smoothing"
        } else {
            ""
        };
        format!("{}: joint angles{what}", clip_name(&args.input))
    });
    let euler = panels
        .iter()
        .flat_map(|p| &p.curves)
        .any(|c| c.label != "flexion");
    let mut figure = AngleTracesFigure::new(title, clip.frame_time, panels);
    if euler {
        figure.note = if smoothed.is_some() {
            EULER_NOTE_SMOOTHED.to_string()
        } else {
            EULER_NOTE.to_string()
        };
    }
    figure.boundary_marks = args.boundaries_as.map(|marks| match marks {
        BoundaryMarksArg::None => BoundaryMarks::None,
        BoundaryMarksArg::Lines => BoundaryMarks::Lines,
        BoundaryMarksArg::Ticks => BoundaryMarks::Ticks,
    });
    for &boundary in &args.boundaries {
        let k = boundary_index(&clip, &args.input, boundary)?;
        figure.mark_boundary_before(k);
    }
    if let Some(path) = &args.map {
        // The map's boundaries are 0-based output frames where a new run starts.
        let map = VariationMap::read(path)?;
        map.check_clip(path, &args.input, clip.frames())?;
        for &k in &map.boundaries {
            if k == 0 || k >= clip.frames() {
                bail!(
                    "{}: boundary frame {k} is outside {}'s {} frames (is it this clip's map?)",
                    path.display(),
                    args.input.display(),
                    clip.frames()
                );
            }
            figure.mark_boundary_before(k);
        }
    }
    write_figure(&figure, &args.output, &inputs)
}

fn anim(args: PlotAnimArgs) -> Result<()> {
    if !matches!(Format::from_path(&args.output.output), Ok(Format::Gif)) {
        bail!(
            "{}: expected an output ending in .gif",
            args.output.output.display()
        );
    }
    if !(args.fps.is_finite() && args.fps >= 1.0) {
        bail!("--fps {}: expected at least 1 frame per second", args.fps);
    }
    let view = args.view;
    let mut inputs = vec![args.input.clone()];
    inputs.extend(args.second.clone());
    output::refuse_overwriting_inputs(&args.output.output, &inputs)?;
    let clips: Vec<Clip> = inputs
        .iter()
        .map(|p| load(p, &args.amc))
        .collect::<Result<_>>()?;
    let frame_time = clips[0].frame_time;
    if let Some(other) = clips
        .iter()
        .zip(&inputs)
        .find(|(c, _)| (c.frame_time - frame_time).abs() > 1e-9)
    {
        bail!(
            "{}: frame time {} s differs from {}'s {} s",
            other.1.display(),
            other.0.frame_time,
            inputs[0].display(),
            frame_time
        );
    }
    let longest = clips.iter().map(|c| c.frames()).max().unwrap_or(0);
    let first = args.from.map_or(0, |f| f.frame(frame_time));
    let last = args.to.map_or(longest - 1, |f| f.frame(frame_time));
    if first > last || last >= longest {
        bail!(
            "--from {first} --to {last}: expected frames within 0 to {} (both included) with the first not after the last",
            longest - 1
        );
    }
    let labels = anim_labels(&inputs);
    let animated = clips
        .iter()
        .zip(labels)
        .map(|(clip, label)| AnimatedClip {
            label,
            // A shorter clip gives the frames it has.
            frames: StickPose::from_poses(
                &clip.skeleton,
                clip.poses.iter().skip(first).take(last + 1 - first),
            ),
        })
        .collect();
    let title = args.output.title.clone().unwrap_or_else(|| {
        inputs
            .iter()
            .map(|p| clip_name(p))
            .collect::<Vec<_>>()
            .join(" and ")
    });
    let mut animation = Animation::new(title, animated, frame_time);
    animation.first_frame = first;
    animation.view = view;
    animation.max_fps = args.fps;
    let bytes = animation.render_gif()?;
    output::write_atomically(&args.output.output, &bytes)?;
    Ok(())
}

/// Each clip's panel label: its file's stem, and for `choreo smooth`'s pair (OUT.bvh
/// and the input on the same joints, OUT.raw.bvh) which is raw and which smoothed.
fn anim_labels(inputs: &[PathBuf]) -> Vec<String> {
    let names: Vec<String> = inputs.iter().map(|p| clip_name(p)).collect();
    if let [first, second] = names.as_slice() {
        let raw_of = |raw: &str, smoothed: &str| raw.strip_suffix(".raw") == Some(smoothed);
        if raw_of(first, second) {
            return vec![format!("{first} (raw)"), format!("{second} (smoothed)")];
        }
        if raw_of(second, first) {
            return vec![format!("{first} (smoothed)"), format!("{second} (raw)")];
        }
    }
    names
}

fn graph(args: PlotGraphArgs) -> Result<()> {
    check_still_output(&args.output, &[&args.model])?;
    let layout = match args.layout {
        LayoutArg::Force => GraphLayout::Force {
            seed: args.seed,
            iterations: 300,
        },
        LayoutArg::Projection => GraphLayout::Projection,
    };
    if !(0.0..=1.0).contains(&args.min_probability) {
        bail!(
            "--min-probability {}: expected a probability in 0..1",
            args.min_probability
        );
    }
    if args.max_states < 2 {
        bail!("--max-states {}: expected at least 2", args.max_states);
    }
    let model = choreo_tween::model::Model::load(&args.model)?;
    // The model's joints are main-joint roles (r_knee); a corpus file's own name for
    // one (CMU's rtibia) is read as the reduction to the main joints read it.
    let wanted = if model.joints.iter().any(|j| j.name == args.joint) {
        Some(args.joint.clone())
    } else {
        choreo_motion::role_of_name(&model.skeleton, &args.joint).map(str::to_string)
    };
    let joint = wanted
        .and_then(|name| model.joints.iter().find(|j| j.name == name))
        .with_context(|| {
            let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
            format!(
                "{}: no joint named '{}' (expected one of the model's main-joint roles {}, or a file's own name for one of them, e.g. rtibia or RightLeg for r_knee)",
                args.model.display(),
                args.joint,
                names.join(", ")
            )
        })?;
    let pruned = joint.pruned_graph(&Pruning {
        max_states: args.max_states,
        min_probability: args.min_probability,
        self_loops: args.self_loops,
    });
    let weak = pruned.weak;
    let title = args.output.title.clone().unwrap_or_else(|| {
        format!(
            "Joint transition graph: {} ({} of {} states, cells of {}°)",
            joint.name,
            pruned.states.len(),
            joint.states.len(),
            tick(model.cell_degrees)
        )
    });
    let mut figure = TransitionGraphFigure::of_states(
        title,
        pruned.kept_states(joint),
        pruned.transitions.iter().copied(),
    );
    figure.layout = layout;
    figure.show_isolated = args.isolated;
    let mut left_out = Vec::new();
    if weak > 0 {
        left_out.push(format!(
            "{weak} transitions below p = {}",
            tick(args.min_probability)
        ));
    }
    if !args.self_loops {
        left_out.push("self-loops".to_string());
    }
    if !left_out.is_empty() {
        figure.note = format!("not drawn: {}", left_out.join(", "));
    }
    write_figure(&figure, &args.output, std::slice::from_ref(&args.model))
}
