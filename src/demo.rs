//! `choreo demo`: the main job on the authored corpus. A piece is varied by the Lorenz
//! attractor (nearest mapping, move units), its boundaries are smoothed by the default
//! tween method (choreo_tween::method::DEFAULT_METHOD) learned from the other pieces,
//! and the BVH files, the map, the model and a figure of every kind are written into
//! one folder.

use crate::cli::DemoArgs;
use crate::counted::counted;
use crate::output::{refuse_overwriting_inputs, write_atomically};
use anyhow::{bail, Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_chaos::{
    assemble, default_variation_ic, units_of, Mapping, System, UnitKind, Varier, Wrapping,
};
use choreo_corpus::vocabulary::corpus_from_sources;
use choreo_corpus::{bvh_files, BvhFile, DEFAULT_SEED};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use choreo_motion::load::{clip_format, find_asf, find_clip_files, load_clip, ClipFormat};
use choreo_motion::Clip;
use choreo_render::angles::{AngleCurve, AnglePanel, AngleTracesFigure, CurveKind};
use choreo_render::anim::{AnimatedClip, Animation};
use choreo_render::attractor::AttractorFigure;
use choreo_render::filmstrip::{evenly_spaced, FilmPanel, Filmstrip};
use choreo_render::graph::TransitionGraphFigure;
use choreo_render::map::VariationMapFigure;
use choreo_render::stick::{LengthUnit, PoseFigure, StickPose, View};
use choreo_render::{render_png, tick, Figure};
use choreo_tween::corpus::{reduce_all, tweening_learned, Tweening};
use choreo_tween::learn::{learn, most_unlike, LearnOptions};
use choreo_tween::method::DEFAULT_METHOD;
use choreo_tween::model::Model;
use choreo_tween::pruning::Pruning;
use choreo_tween::smooth::{smooth_with, BoundaryOutcomes, BoundaryReport};
use choreo_tween::TweenRequest;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The joint whose transition graph is drawn: a near-hinge, so the graph shows a chain.
const GRAPH_JOINT: &str = "r_knee";
/// Joints traced in the angle figure: the ones that jump most at the boundaries.
const TRACED_JOINTS: usize = 3;
/// Frames shown on each side of the boundary in its filmstrip.
const BOUNDARY_AROUND: usize = 5;
/// The tween's in-between frames (half a second at 30 fps: the free length the duration
/// prior picks for a single leg gesture is a few frames, too few to show the path).
const TWEEN_FRAMES: usize = 15;
/// Most in-between frames shown in the tween's filmstrip.
const TWEEN_PANELS: usize = 16;
/// The GIF's rate and the seconds it shows.
const GIF_FPS: f64 = 10.0;
const GIF_SECONDS: f64 = 8.0;

/// The folder's files, in the order they are written and printed.
struct Outputs {
    folder: PathBuf,
    inputs: Vec<PathBuf>,
    written: Vec<PathBuf>,
}

impl Outputs {
    fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let path = self.folder.join(name);
        refuse_overwriting_inputs(&path, &self.inputs)?;
        write_atomically(&path, bytes)?;
        self.written.push(path);
        Ok(())
    }

    fn figure<F: Figure>(&mut self, name: &str, figure: &F) -> Result<()> {
        let bytes = render_png(figure).with_context(|| format!("cannot draw {name}"))?;
        self.write(name, &bytes)
    }
}

/// Step timings on standard error, when asked for.
struct Timer {
    enabled: bool,
    start: Instant,
    step: Instant,
}

impl Timer {
    fn lap(&mut self, what: &str) {
        if self.enabled {
            let now = Instant::now();
            eprintln!(
                "{what:<28} {:>7.2} s  (total {:.2} s)",
                (now - self.step).as_secs_f64(),
                (now - self.start).as_secs_f64()
            );
            self.step = now;
        }
    }
}

/// The authored ballet corpus's sources, built into the program so that the demo
/// runs from any folder (and after `cargo install`).
const BALLET_VOCABULARY: &str = include_str!("../corpus/ballet/vocabulary.toml");
const BALLET_PIECES: &str = include_str!("../corpus/ballet/pieces.toml");
/// Where the repository keeps the built-in corpus expanded (the names in maps).
const BALLET_FOLDER: &str = "corpus/ballet";

/// The built-in ballet corpus's pieces as BVH files, the same text as the committed
/// `corpus/ballet/bvh` files (`choreo corpus build` with the default seed).
pub fn built_in_ballet_files() -> Result<Vec<BvhFile>> {
    let corpus = corpus_from_sources(Path::new(BALLET_FOLDER), BALLET_VOCABULARY, BALLET_PIECES)?;
    Ok(bvh_files(&corpus, DEFAULT_SEED)?)
}

/// The corpus's pieces (path, clip), the files read and the corpus's name.
type Pieces = (Vec<(PathBuf, Clip)>, Vec<PathBuf>, String);

/// The pieces, each with its path (its name), the files read (to refuse writing onto
/// them) and the corpus's name for messages: from `--corpus DIR` (BVH or AMC files, read
/// as every command reads clips), else the built-in sources expanded as `choreo corpus
/// build` writes them (the same BVH text, read back, so the clips equal the committed
/// `corpus/ballet/bvh` files).
fn read_pieces(args: &DemoArgs) -> Result<Pieces> {
    match &args.corpus {
        Some(folder) => {
            let options = crate::load_options(&args.amc);
            let files = find_clip_files(std::slice::from_ref(folder))?;
            let pieces = files
                .iter()
                .map(|file| Ok((file.clone(), load_clip(file, &options)?)))
                .collect::<Result<_>>()?;
            let mut inputs = files.clone();
            for file in &files {
                if clip_format(file) == Some(ClipFormat::Amc) {
                    inputs.extend(find_asf(file, &options).ok());
                }
            }
            Ok((pieces, inputs, folder.display().to_string()))
        }
        None => {
            let bvh = Path::new(BALLET_FOLDER).join("bvh");
            let pieces = built_in_ballet_files()?
                .into_iter()
                .map(|file| {
                    let path = bvh.join(&file.file_name);
                    let clip = parse_bvh(&file.text, &path)?;
                    Ok((path, clip))
                })
                .collect::<Result<_>>()?;
            Ok((
                pieces,
                Vec::new(),
                format!("the built-in corpus ({})", bvh.display()),
            ))
        }
    }
}

pub fn run(args: &DemoArgs) -> Result<()> {
    let mut timer = Timer {
        enabled: args.timings,
        start: Instant::now(),
        step: Instant::now(),
    };
    let (pieces, files, corpus_label) = read_pieces(args)?;
    let piece = piece_name(&args.piece);
    let piece_index = pieces
        .iter()
        .position(|(path, _)| path.file_stem().is_some_and(|s| s == piece))
        .with_context(|| {
            format!("{corpus_label}: no piece named '{piece}' (expected a file {piece}.bvh or {piece}.amc there)")
        })?;
    let piece_path = pieces[piece_index].0.clone();
    let mut outputs = Outputs {
        folder: args.out.clone(),
        inputs: files,
        written: Vec::new(),
    };

    // The corpus: every other piece, reduced to the main joints (the piece itself is
    // left out, so the model smooths motion it has not seen).
    let mut corpus = reduce_all(&pieces)?;
    let source = corpus.remove(piece_index);
    if corpus.is_empty() {
        bail!(
            "{corpus_label}: expected other pieces beside {} to learn from",
            piece
        );
    }
    timer.lap("read the corpus");
    let tweening = tweening_learned(DEFAULT_METHOD, &corpus, source.fps(), &mut |_| {})?;
    let model_json = tweening.model_json()?;
    timer.lap("learn the model");

    // The variation: Lorenz, nearest mapping, move units, the default initial conditions.
    let system = System::from_name("lorenz", None)?;
    let mapping = Mapping::Nearest;
    let unit_kind = UnitKind::parse("move")?;
    let units = units_of(&source, &unit_kind)
        .with_context(|| format!("{}: nothing to vary", piece_path.display()))?;
    let wrapping = Wrapping::new(system, units.len());
    let ref_ic = wrapping.reference_ic;
    let ic = default_variation_ic(ref_ic);
    let varier = Varier::new(wrapping, units.len(), mapping)?;
    let variation = varier.vary(ic, units.len())?;
    let assembled = assemble(&source, &units, &variation)?;
    let raw = assembled.clip;
    let boundaries = assembled.boundary_frames;
    timer.lap("vary");
    let (smoothed, reports) = smooth_with(
        &tweening.smoothing_method(),
        tweening.change_p99(),
        &raw,
        &boundaries,
        None,
    )
    .with_context(|| format!("cannot smooth the variation of {}", piece))?;
    timer.lap("smooth");

    outputs.write("source.bvh", write_bvh(&source).as_bytes())?;
    outputs.write("variation.bvh", write_bvh(&raw).as_bytes())?;
    outputs.write("smoothed.bvh", write_bvh(&smoothed).as_bytes())?;
    let map = VariationMap::new(
        &piece_path,
        &wrapping,
        ic,
        mapping,
        &unit_kind,
        &units,
        &variation,
        &boundaries,
    )
    .describing(Path::new("variation.bvh"), raw.frames());
    outputs.write("map.json", map.to_json().as_bytes())?;
    outputs.write("model.json", model_json.as_bytes())?;
    timer.lap("write BVH and JSON");

    // The boundary shown in figures: the largest jump.
    let largest = reports
        .iter()
        .max_by(|a, b| a.before.total_cmp(&b.before))
        .cloned();

    outputs.figure(
        "filmstrip_tween.png",
        &tween_filmstrip(&tweening, &source, piece)?,
    )?;
    timer.lap("filmstrip of a tween");
    if let Some(report) = &largest {
        outputs.figure(
            "filmstrip_boundary.png",
            &boundary_filmstrip(&raw, &smoothed, report.frame, piece),
        )?;
    } else {
        say!("no boundaries in the variation: no filmstrip_boundary.png");
    }
    timer.lap("filmstrip of a boundary");
    let middle = source.frames() / 2;
    let mut pose_figure = PoseFigure::new(
        format!(
            "{}, frame {} ({:.2} s)",
            piece,
            middle + 1,
            middle as f64 * source.frame_time
        ),
        StickPose::from_pose(&source.skeleton, &source.poses[middle]),
        vec![View::FRONT, View::SIDE, View::TOP],
    );
    pose_figure.units = LengthUnit::from_figure_height(source.body_size());
    outputs.figure("pose.png", &pose_figure)?;
    timer.lap("pose");
    outputs.figure(
        "attractor.png",
        &AttractorFigure::of_variation(&varier, ic, variation.len())?,
    )?;
    timer.lap("attractor");
    let mut map_figure = VariationMapFigure::new(
        format!(
            "Variation map: {} (lorenz from ({}), nearest mapping)",
            piece,
            ic.map(tick).join(", ")
        ),
        variation.chosen.clone(),
        units.len(),
    );
    map_figure.unit_name = unit_kind.name();
    outputs.figure("map.png", &map_figure)?;
    timer.lap("map");
    outputs.figure(
        "angles.png",
        &angle_figure(&raw, &smoothed, &boundaries, &reports, piece),
    )?;
    timer.lap("angles");
    // The paper's Figure 1 is a per-joint graph: the default method's own model when it
    // is per-joint, else one learned from the same pieces for the figure.
    let learned;
    let per_joint = match &tweening {
        Tweening::PerJoint(t) => &t.model,
        Tweening::Graph(_) => {
            learned = learn(&corpus, &LearnOptions::default())?;
            &learned
        }
    };
    outputs.figure("graph.png", &graph_figure(per_joint, GRAPH_JOINT)?)?;
    timer.lap("graph");
    let gif = animation(&raw, &smoothed, largest.as_ref().map(|r| r.frame), piece).render_gif()?;
    outputs.write("anim.gif", &gif)?;
    timer.lap("animation");

    // The summary, against the corpus's 99th percentile of per-frame change.
    let threshold = tweening.change_p99() * raw.frame_time;
    let before = reports.iter().map(|r| r.before).fold(0.0, f64::max);
    let after = reports.iter().map(|r| r.after).fold(0.0, f64::max);
    let within = reports.iter().filter(|r| r.after <= r.threshold).count();
    let outcomes = BoundaryOutcomes::of(boundaries.len(), &reports);
    say!(
        "{}: {}, variation of {} ({:.1} s) with {} (as `choreo vary --report` counts them): {} smoothed by one tween each, {} merged into an earlier one's tween, {} left as they are (no jump a tween would soften)",
        piece,
        counted(units.len(), "move unit", "move units"),
        counted(raw.frames(), "frame", "frames"),
        raw.duration_s(),
        counted(boundaries.len(), "boundary", "boundaries"),
        outcomes.smoothed,
        outcomes.merged,
        outcomes.left,
    );
    let size = tweening.corpus_size();
    say!(
        "model: {DEFAULT_METHOD}, {} from {} at {} Hz; corpus p99 per-frame change {:.2} degrees",
        counted(size.postures, "posture", "postures"),
        counted(size.clips, "other piece", "other pieces"),
        tick(size.rate),
        threshold.to_degrees()
    );
    say!(
        "largest joint jump at a boundary: before smoothing {:.2} degrees ({:.2} x p99), after {:.2} degrees ({:.2} x p99); {within} of {} within p99",
        before.to_degrees(),
        before / threshold,
        after.to_degrees(),
        after / threshold,
        counted(reports.len(), "boundary", "boundaries")
    );
    let speed_p99 = choreo_tween::smooth::root_speed_quantile(&corpus, 0.99);
    let fastest = reports
        .iter()
        .map(|r| choreo_tween::smooth::fastest_root_speed(&smoothed, r))
        .fold(0.0, f64::max);
    say!(
        "root's horizontal speed across the boundaries: at most {fastest:.3} units/s (corpus p99 {speed_p99:.3})"
    );
    let hold = |clip: &Clip| choreo_eval::dance::longest_hold_s(&clip.poses, clip.frame_time, 0.25);
    say!(
        "longest held pose (no joint above 0.25 rad/s): smoothed {:.2} s, variation {:.2} s, source {:.2} s",
        hold(&smoothed),
        hold(&raw),
        hold(&source)
    );
    say!(
        "{} files in {}",
        outputs.written.len(),
        outputs.folder.display()
    );
    Ok(())
}

/// A `--piece` name without its clip extension, if it has one (`41_x.bvh` is `41_x`).
fn piece_name(name: &str) -> &str {
    let path = Path::new(name);
    match (clip_format(path), path.file_stem().and_then(|s| s.to_str())) {
        (Some(_), Some(stem)) => stem,
        _ => name,
    }
}

/// The paper's Figure 3: a tween from a posture a quarter into the piece to
/// the posture most unlike it in the following three seconds.
fn tween_filmstrip(tweening: &Tweening, source: &Clip, piece: &str) -> Result<Filmstrip> {
    let frames = source.frames();
    if frames < 20 {
        bail!("{piece}: {frames} frames is too short to tween within");
    }
    let a = frames / 4;
    let reach = (3.0 / source.frame_time).round() as usize;
    let b = most_unlike(&source.poses, a, a + 2..a + reach).unwrap_or(frames - 1);
    let request = TweenRequest::from_frame(source, a, &source.poses[b], Some(TWEEN_FRAMES));
    // The poses A..=B and what the search found.
    let (poses, found) = match tweening {
        Tweening::Graph(t) => {
            let tween = t.tween(&request)?;
            let found = format!(
                "a path of {} corpus frames; cost {:.1}",
                tween.path.nodes.len(),
                tween.path.cost
            );
            (tween.poses, found)
        }
        Tweening::PerJoint(t) => {
            let tween = t.tween(&request)?;
            let found = format!("{} posture steps; cost {:.1}", tween.steps, tween.cost);
            (tween.poses, found)
        }
    };
    let between = &poses[1..poses.len() - 1];
    let indices = evenly_spaced(between.len(), TWEEN_PANELS);
    let shown = indices.len();
    let panels = indices
        .into_iter()
        .map(|i| FilmPanel {
            pose: StickPose::from_pose(&source.skeleton, &between[i]),
            caption: format!("{}", i + 1),
        })
        .collect();
    let mut strip = Filmstrip::tween(
        format!(
            "A corpus tween in {piece}: frame {} to frame {}",
            a + 1,
            b + 1
        ),
        FilmPanel::of_frame(source, a, format!("start: frame {}", a + 1)),
        FilmPanel::of_frame(source, b, format!("end: frame {}", b + 1)),
        panels,
    );
    let shown_text = if shown == between.len() {
        format!("the tween's {} frames", between.len())
    } else {
        format!(
            "{shown} of the tween's {} frames, evenly spaced",
            between.len()
        )
    };
    strip.rows[1].heading = format!("{shown_text} ({found})");
    strip.units = LengthUnit::from_figure_height(source.body_size());
    Ok(strip)
}

/// The frames around boundary `k` (the first frame of a new run), raw and smoothed.
fn boundary_filmstrip(raw: &Clip, smoothed: &Clip, k: usize, piece: &str) -> Filmstrip {
    let row = |clip: &Clip| {
        FilmPanel::around_boundary(clip, k, BOUNDARY_AROUND, |i| format!("{}", i + 1))
    };
    let mut strip = Filmstrip::boundary(
        format!(
            "Variation of {piece}: the boundary before frame {}, the largest jump",
            k + 1
        ),
        row(raw),
        row(smoothed),
    );
    strip.units = LengthUnit::from_figure_height(raw.body_size());
    strip
}

/// The joints that jump most at the boundaries, traced raw and smoothed.
fn angle_figure(
    raw: &Clip,
    smoothed: &Clip,
    boundaries: &[usize],
    reports: &[BoundaryReport],
    piece: &str,
) -> AngleTracesFigure {
    let panels = raw
        .joints_by_jump_at(reports.iter().map(|r| r.frame))
        .into_iter()
        .take(TRACED_JOINTS)
        .map(|joint| {
            let mut curves = AngleCurve::euler(raw, joint, CurveKind::Raw);
            curves.extend(AngleCurve::euler(smoothed, joint, CurveKind::Smoothed));
            AnglePanel {
                joint: raw.skeleton.joints()[joint].name.clone(),
                curves,
            }
        })
        .collect();
    let mut figure = AngleTracesFigure::new(
        format!("Variation of {piece}: joint angles before and after smoothing"),
        raw.frame_time,
        panels,
    );
    for &k in boundaries {
        figure.mark_boundary_before(k);
    }
    figure
}

/// The paper's Figure 1: one joint's states and observed transitions, pruned as
/// `choreo plot graph` does by default (the most visited states, no self-loops, no
/// transitions below p = 0.05) so that the structure shows.
fn graph_figure(model: &Model, joint_name: &str) -> Result<TransitionGraphFigure> {
    const MAX_STATES: usize = 40;
    const MIN_PROBABILITY: f64 = 0.05;
    let Some(joint) = model.joints.iter().find(|j| j.name == joint_name) else {
        bail!("the model has no joint named {joint_name}");
    };
    let pruned = joint.pruned_graph(&Pruning {
        max_states: MAX_STATES,
        min_probability: MIN_PROBABILITY,
        self_loops: false,
    });
    let weak = pruned.weak;
    let mut figure = TransitionGraphFigure::of_states(
        format!(
            "Joint transition graph: {joint_name} ({} of {} states, cells of {}°, {} Hz postures)",
            pruned.states.len(),
            joint.states.len(),
            tick(model.cell_degrees),
            tick(model.posture_rate)
        ),
        pruned.kept_states(joint),
        pruned.transitions.iter().copied(),
    );
    figure.note = format!(
        "not drawn: {weak} transitions below p = {}, self-loops",
        tick(MIN_PROBABILITY)
    );
    Ok(figure)
}

/// Raw and smoothed side by side, a few seconds around the largest boundary.
fn animation(raw: &Clip, smoothed: &Clip, around: Option<usize>, piece: &str) -> Animation {
    let window = Animation::window(raw.frames(), raw.frame_time, GIF_SECONDS, around);
    let frames = |clip: &Clip| StickPose::from_clip(clip)[window.clone()].to_vec();
    let mut animation = Animation::new(
        format!(
            "Variation of {piece}, {:.1} to {:.1} s",
            window.start as f64 * raw.frame_time,
            window.end as f64 * raw.frame_time
        ),
        vec![
            AnimatedClip {
                label: "raw".into(),
                frames: frames(raw),
            },
            AnimatedClip {
                label: "smoothed".into(),
                frames: frames(smoothed),
            },
        ],
        raw.frame_time,
    );
    animation.view = View::OBLIQUE;
    animation.panel = (320, 360);
    animation.max_fps = GIF_FPS;
    animation
}
