//! A tweening method from a `--corpus` argument (`MODEL|FILES|DIRS`): one model file
//! (`.json`, a per-joint model or a motion graph), or motion files and folders learned
//! with the default options. The `choreo` commands and the studio both open their
//! corpus here.

use crate::error::{Result, TweenError};
use crate::graph::{GraphOptions, MotionGraph};
use crate::graph_tween::{GraphTweenOptions, GraphTweener};
use crate::learn::{learn_with_progress, LearnOptions, LearnProgress};
use crate::method::{literal_options, USER_METHODS};
use crate::model::Model;
use crate::tween::{TweenOptions, TweenRequest, Tweener};
use choreo_motion::inbetween::Inbetween;
use choreo_motion::load::{find_clip_files, load_clip, LoadOptions};
use choreo_motion::reduce::{reduce_to_joints, reduce_to_main_joints};
use choreo_motion::resample::resample;
use choreo_motion::{Clip, Pose, Skeleton};
use std::path::{Path, PathBuf};

/// Loads motion files (and the clips under folders) and reduces them to the main
/// joints. Errors name the file: one that cannot be reduced, or whose main joints
/// differ from the first file's.
pub fn load_reduced(paths: &[PathBuf], options: &LoadOptions) -> Result<Vec<Clip>> {
    let files = find_clip_files(paths)?;
    let mut clips: Vec<Clip> = Vec::with_capacity(files.len());
    for file in &files {
        let clip = load_clip(file, options)?;
        push_reduced(&mut clips, &files[0], file, &clip)?;
    }
    Ok(clips)
}

/// Clips already read, each with its file, reduced to the main joints in order, with
/// the errors of [`load_reduced`].
pub fn reduce_all(clips: &[(PathBuf, Clip)]) -> Result<Vec<Clip>> {
    let mut reduced = Vec::with_capacity(clips.len());
    for (file, clip) in clips {
        push_reduced(&mut reduced, &clips[0].0, file, clip)?;
    }
    Ok(reduced)
}

/// Appends `clip` (read from `file`) reduced to the main joints, refusing one whose
/// main joints differ from those of the first clip (read from `first_file`).
fn push_reduced(clips: &mut Vec<Clip>, first_file: &Path, file: &Path, clip: &Clip) -> Result<()> {
    let reduced = reduce_to_main_joints(clip).map_err(|source| TweenError::Reduce {
        path: file.to_path_buf(),
        source,
    })?;
    if let Some(first) = clips.first() {
        if !reduced.skeleton.same_topology(&first.skeleton) {
            return Err(TweenError::SkeletonMismatch(format!(
                "{}: its main joints ({}) differ from those of {} ({}); a corpus needs one skeleton",
                file.display(),
                reduced.skeleton.len(),
                first_file.display(),
                first.skeleton.len()
            )));
        }
    }
    clips.push(reduced);
    Ok(())
}

/// The model file of a `--corpus` argument, when it is one `.json` file.
fn single_model_file(paths: &[PathBuf]) -> Option<&Path> {
    match paths {
        [single]
            if single
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json")) =>
        {
            Some(single)
        }
        _ => None,
    }
}

/// A per-joint model from a `--corpus` argument, calling `progress` while it learns.
pub fn model_from(
    paths: &[PathBuf],
    options: &LoadOptions,
    progress: &mut dyn FnMut(LearnProgress),
) -> Result<Model> {
    if let Some(file) = single_model_file(paths) {
        return Model::load(file);
    }
    let clips = load_reduced(paths, options)?;
    learn_with_progress(&clips, &LearnOptions::default(), progress)
}

/// A motion graph from a `--corpus` argument: one motion-graph `.json` file, or motion
/// files and folders resampled to `fps` and learned with the default options.
pub fn graph_from(paths: &[PathBuf], options: &LoadOptions, fps: f64) -> Result<MotionGraph> {
    if let Some(file) = single_model_file(paths) {
        let text = std::fs::read_to_string(file).map_err(|source| TweenError::Io {
            path: file.to_path_buf(),
            source: choreo_motion::plain_io_error(source),
        })?;
        if MotionGraph::is_graph_json(&text) {
            return MotionGraph::from_json(&text, file);
        }
        if Model::is_per_joint_json(&text) {
            return Err(TweenError::ModelKind {
                path: file.to_path_buf(),
                message: "a per-joint model, not a motion graph; use --method hermite with it, or learn a graph with `choreo corpus learn`".into(),
            });
        }
        return Err(crate::model::not_a_model(&text, file));
    }
    learn_graph_at(load_reduced(paths, options)?, fps)
}

/// A motion graph of `clips` (reduced to the main joints) resampled to `fps`, learned
/// with the default options.
fn learn_graph_at(clips: Vec<Clip>, fps: f64) -> Result<MotionGraph> {
    let clips = clips
        .into_iter()
        .map(|clip| {
            if (clip.fps() - fps).abs() <= 1e-4 * fps {
                Ok(clip)
            } else {
                resample(&clip, fps).map_err(TweenError::from)
            }
        })
        .collect::<Result<Vec<_>>>()?;
    MotionGraph::learn(&clips, &GraphOptions::default())
}

/// How much corpus a method learned: its clips, and the postures (a motion graph's
/// frames) it holds at their rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorpusSize {
    pub clips: usize,
    pub postures: usize,
    /// Postures per second.
    pub rate: f64,
}

/// A prepared tweening method of either kind.
pub enum Tweening {
    Graph(Box<GraphTweener>),
    PerJoint(Box<Tweener>),
}

impl Tweening {
    /// The skeleton the method was learned on: the clips it tweens must have its joints.
    pub fn skeleton(&self) -> &choreo_motion::Skeleton {
        match self {
            Tweening::Graph(t) => &t.graph.skeleton,
            Tweening::PerJoint(t) => &t.model.skeleton,
        }
    }

    /// Refuses clips on `skeleton` unless it is the method's, saying which joints differ.
    pub fn check_skeleton(&self, skeleton: &choreo_motion::Skeleton) -> Result<()> {
        crate::tween::check_same_skeleton(skeleton, self.skeleton())
    }

    pub fn as_method(&self) -> &dyn Inbetween {
        match self {
            Tweening::Graph(t) => t.as_ref(),
            Tweening::PerJoint(t) => t.as_ref(),
        }
    }

    /// Refuses a path weight outside 0 to 1, or one for a per-joint model.
    fn check_path_weight(&self, path_weight: Option<f64>) -> Result<()> {
        match (path_weight, self) {
            (None, _) => Ok(()),
            (Some(w), Tweening::Graph(_)) if (0.0..=1.0).contains(&w) => Ok(()),
            (Some(w), Tweening::Graph(_)) => Err(TweenError::InvalidParameter(format!(
                "path weight {w}: expected a weight from 0 to 1"
            ))),
            (Some(_), Tweening::PerJoint(t)) => Err(TweenError::InvalidParameter(format!(
                "a path weight is a setting of motion-graph, not of {}",
                t.name()
            ))),
        }
    }

    /// The method smoothing uses ([`crate::smooth::SmoothingMethod`]): a motion graph's
    /// tweens kept within the corpus's 99th percentile of per-frame change where a
    /// fallback allows; a per-joint model as it is.
    pub fn smoothing_method(&self) -> crate::smooth::SmoothingMethod<'_> {
        crate::smooth::SmoothingMethod {
            tweening: self,
            path_weight: None,
        }
    }

    /// As [`Tweening::smoothing_method`], a motion graph's path weighted `path_weight`
    /// (0 to 1) where given; an error for a per-joint model, which has no such weight.
    pub fn smoothing_method_weighted(
        &self,
        path_weight: Option<f64>,
    ) -> Result<crate::smooth::SmoothingMethod<'_>> {
        self.check_path_weight(path_weight)?;
        Ok(crate::smooth::SmoothingMethod {
            tweening: self,
            path_weight,
        })
    }

    /// A tween for `request` (poses A..=B) and what `choreo tween --explain` prints
    /// about it: which corpus frames a motion-graph path borrowed, or T and each joint's
    /// path of states and its cost.
    pub fn tween_explained(&self, request: &TweenRequest) -> Result<(Vec<Pose>, String)> {
        self.tween_explained_weighted(request, None)
    }

    /// As [`Tweening::tween_explained`], a motion graph's path weighted `path_weight`
    /// (0 to 1) where given; an error for a per-joint model.
    pub fn tween_explained_weighted(
        &self,
        request: &TweenRequest,
        path_weight: Option<f64>,
    ) -> Result<(Vec<Pose>, String)> {
        self.check_path_weight(path_weight)?;
        let fps = 1.0 / request.frame_time;
        let mut text = String::new();
        let poses = match self {
            Tweening::Graph(tweener) => {
                let options = tweener.options_with_path_weight(path_weight);
                let tween = tweener.tween_with(request, &options)?;
                text.push_str(&format!(
                    "{} between A and B at {fps:.3} fps; path of {} at {:.3} fps, cost {:.3}{}\n",
                    counted(tween.poses.len() - 2, "frame", "frames"),
                    counted(tween.path.nodes.len(), "corpus frame", "corpus frames"),
                    1.0 / tweener.graph.frame_time,
                    tween.path.cost,
                    if tween.path.fallback {
                        " (the memory bound was hit: the best start played on)"
                    } else {
                        ""
                    }
                ));
                let runs = |text: &mut String, borrowed: &[crate::Borrowed]| {
                    for run in borrowed {
                        text.push_str(&format!(
                            "path frames {:>3}..={:<3} borrow {} frames {}..={}\n",
                            run.from_frame, run.to_frame, run.clip, run.first, run.last
                        ));
                    }
                };
                if tween.averaged.is_empty() {
                    runs(&mut text, &tween.borrowed);
                } else {
                    text.push_str(&format!(
                        "the mean of the {} best distinct paths, each played and warped onto A and B:\n",
                        tween.averaged.len()
                    ));
                    for (i, path) in tween.averaged.iter().enumerate() {
                        text.push_str(&format!(
                            "path {} (weight {:.3}, cost {:.3}):\n",
                            i + 1,
                            path.weight,
                            path.cost
                        ));
                        runs(&mut text, &path.borrowed);
                    }
                }
                tween.poses
            }
            Tweening::PerJoint(tweener) => {
                let tween = tweener.tween(request)?;
                text.push_str(&format!(
                    "T = {} at {} Hz; {} between A and B at {fps:.3} fps; score {:.3}\n",
                    counted(tween.steps, "posture step", "posture steps"),
                    tweener.model.posture_rate,
                    counted(tween.poses.len() - 2, "frame", "frames"),
                    tween.cost
                ));
                for path in &tween.paths {
                    let states: Vec<String> = path.states.iter().map(|s| s.to_string()).collect();
                    text.push_str(&format!(
                        "{:<12} transitions {:>7.3}  network {:>7.3}  states {}\n",
                        path.name,
                        path.transition_cost,
                        path.network_cost,
                        states.join(" ")
                    ));
                }
                tween.poses
            }
        };
        Ok((poses, text))
    }

    /// How much corpus the method learned.
    pub fn corpus_size(&self) -> CorpusSize {
        match self {
            Tweening::PerJoint(t) => CorpusSize {
                clips: t.model.clips,
                postures: t.model.postures,
                rate: t.model.posture_rate,
            },
            Tweening::Graph(t) => CorpusSize {
                clips: t.graph.clips.len(),
                postures: t.graph.nodes(),
                rate: 1.0 / t.graph.frame_time,
            },
        }
    }

    /// The method's model file, as `choreo corpus learn` writes it: the motion graph or
    /// the per-joint model.
    pub fn model_json(&self) -> Result<String> {
        match self {
            Tweening::Graph(t) => t.graph.to_json(),
            Tweening::PerJoint(t) => t.model.to_json(),
        }
    }

    /// The corpus's 99th percentile of any joint's angular speed (radians per second).
    pub fn change_p99(&self) -> f64 {
        match self {
            Tweening::Graph(t) => t.graph.frame_change_p99 / t.graph.frame_time,
            Tweening::PerJoint(t) => t.model.frame_change_p99,
        }
    }
}

/// `count` and the noun for that many (`1 frame`, `2 frames`), for what is printed.
pub(crate) fn counted(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// Whether [`tweening_from`] learns `method` at the rate it is given (a motion graph
/// works at the clip's rate; a per-joint model at its own posture rate).
pub fn learns_at_rate(method: &str) -> bool {
    method == "motion-graph"
}

/// The tweening method called `method` (one of [`USER_METHODS`]) from a `--corpus`
/// argument; a motion graph is learned at `fps` (the rate of the clip it will tween),
/// a per-joint model calls `progress` while it learns.
pub fn tweening_from(
    paths: &[PathBuf],
    options: &LoadOptions,
    method: &str,
    fps: f64,
    progress: &mut dyn FnMut(LearnProgress),
) -> Result<Tweening> {
    tweening_with(
        method,
        || graph_from(paths, options, fps),
        || model_from(paths, options, progress),
    )
}

/// As [`tweening_from`], for clips on `target`'s main joints: where `target` has fewer
/// roles than the corpus clips (a rig without toes or a third spine joint), the corpus
/// is learned on `target`'s roles ([`onto_roles_of`]), so that a clip of such a rig
/// can be tweened and smoothed with a corpus of a fuller one. A model file is used as
/// it is.
pub fn tweening_for(
    paths: &[PathBuf],
    options: &LoadOptions,
    method: &str,
    fps: f64,
    target: &Skeleton,
    progress: &mut dyn FnMut(LearnProgress),
) -> Result<Tweening> {
    if single_model_file(paths).is_some() {
        return tweening_from(paths, options, method, fps, progress);
    }
    let clips = onto_roles_of(load_reduced(paths, options)?, target)?;
    tweening_learned(method, &clips, fps, progress)
}

/// Corpus clips (on the main joints) on `target`'s main joints when `target` has a
/// subset of their roles that reduces to its very joints and parents: each clip keeps
/// the roles `target` has, the dropped joints' rotations folded into the kept ones
/// ([`reduce_to_joints`]). Otherwise the clips as they are (a skeleton check then says
/// what differs).
pub fn onto_roles_of(clips: Vec<Clip>, target: &Skeleton) -> Result<Vec<Clip>> {
    let Some(first) = clips.first() else {
        return Ok(clips);
    };
    let names: Vec<&str> = target.joints().iter().map(|j| j.name.as_str()).collect();
    let fewer = names.len() < first.skeleton.len()
        && names.iter().all(|n| first.skeleton.index_of(n).is_some());
    if !fewer {
        return Ok(clips);
    }
    let fits = |clip: &Clip| clip.skeleton.same_topology(target);
    let mut reduced = Vec::with_capacity(clips.len());
    for clip in &clips {
        let mut on_roles = reduce_to_joints(clip, &names)?;
        if !fits(&on_roles) {
            return Ok(clips);
        }
        // A dropped joint with length leaves its child a per-frame translation: the
        // corpus's bone geometry, which the tweens must not carry onto the clip's
        // bones. The rotations hold the postures; each bone keeps its rest length.
        for pose in &mut on_roles.poses {
            pose.translations.clear();
        }
        reduced.push(on_roles);
    }
    Ok(reduced)
}

/// As [`tweening_from`], learned from clips already read and reduced to the main joints
/// (the demo's pieces, which are not files).
pub fn tweening_learned(
    method: &str,
    clips: &[Clip],
    fps: f64,
    progress: &mut dyn FnMut(LearnProgress),
) -> Result<Tweening> {
    tweening_with(
        method,
        || learn_graph_at(clips.to_vec(), fps),
        || learn_with_progress(clips, &LearnOptions::default(), progress),
    )
}

/// The method called `method` on the motion graph or per-joint model it needs.
fn tweening_with(
    method: &str,
    graph: impl FnOnce() -> Result<MotionGraph>,
    model: impl FnOnce() -> Result<Model>,
) -> Result<Tweening> {
    Ok(match method {
        "motion-graph" => Tweening::Graph(Box::new(GraphTweener::new(
            graph()?,
            GraphTweenOptions::default(),
        ))),
        "hermite" => Tweening::PerJoint(Box::new(Tweener::new(model()?, TweenOptions::default()))),
        "motionmind-literal" => {
            Tweening::PerJoint(Box::new(Tweener::new(model()?, literal_options())))
        }
        _ => {
            return Err(TweenError::InvalidParameter(format!(
                "no tween method is called '{method}' (expected one of {})",
                USER_METHODS.join(", ")
            )))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::method::{DEFAULT_METHOD, METHOD_NAMES};

    #[test]
    fn every_method_a_user_picks_is_made_here_and_known_to_the_harness() {
        assert!(USER_METHODS.contains(&DEFAULT_METHOD));
        for name in USER_METHODS {
            assert!(METHOD_NAMES.contains(&name), "{name}");
            // An empty folder: the method is known, and the corpus is refused by name.
            let empty = tempfile::tempdir().unwrap();
            let error = tweening_from(
                &[empty.path().to_path_buf()],
                &LoadOptions::default(),
                name,
                30.0,
                &mut |_| {},
            )
            .err()
            .unwrap();
            assert!(
                !matches!(error, TweenError::InvalidParameter(_)),
                "{name}: {error}"
            );
        }
        let unknown = tweening_from(&[], &LoadOptions::default(), "magic", 30.0, &mut |_| {});
        assert!(unknown.err().unwrap().to_string().contains("hermite"));
    }
}
