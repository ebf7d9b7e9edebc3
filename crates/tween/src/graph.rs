//! The whole-pose motion graph (after Kovar, Gleicher and Pighin 2002): every corpus
//! frame is a node; each node's edges are its natural successor, a hold (the same frame
//! again) and a skip (two frames on), both time warps, and transitions to the
//! successors of the `neighbours` corpus frames most similar to it in pose and velocity
//! (found with a kd-tree). Every edge costs what its blend would look like, in units
//! of the corpus's own median step between natural successors: a natural successor
//! costs 0, any other edge its kind's penalty plus the feature distance between the
//! frame it lands on and the frame that would have come naturally.

use crate::error::{Result, TweenError};
use crate::model::split_heading;
use choreo_motion::ik::{planted_feet, ContactThresholds, Leg};
use choreo_motion::stats::nearest_rank;
use choreo_motion::{global_positions, Clip, Pose, Skeleton};
use glam::{DQuat, DVec3};
use kiddo::SquaredEuclidean;
use serde::{Deserialize, Serialize};
use std::num::NonZero;
use std::path::Path;

/// The format tag of a motion-graph model file.
pub const GRAPH_FORMAT: &str = "choreo-motion-graph";
/// The motion-graph file format version; loading any other version is refused.
pub const GRAPH_FORMAT_VERSION: u32 = 1;
/// The working rate a motion graph is learned at unless told otherwise: the
/// evaluation's 30 fps (`choreo corpus learn --fps`).
pub const DEFAULT_GRAPH_FPS: f64 = 30.0;

/// Joints whose positions (in the root's heading frame) describe a pose.
pub const POSE_JOINTS: [&str; 9] = [
    "l_knee", "r_knee", "l_ankle", "r_ankle", "l_elbow", "r_elbow", "l_wrist", "r_wrist", "head",
];
/// Joints whose velocities describe a pose's motion (with the root's).
pub const VELOCITY_JOINTS: [&str; 4] = ["l_ankle", "r_ankle", "l_wrist", "r_wrist"];
/// Pose part: the pose joints' positions and the root's height.
pub const POSE_DIMS: usize = POSE_JOINTS.len() * 3 + 1;
/// The whole feature: the pose part, the velocity joints' and the root's velocities,
/// and the heading's turning rate.
pub const FEATURE_DIMS: usize = POSE_DIMS + VELOCITY_JOINTS.len() * 3 + 3 + 1;
/// The kd-tree key: ankles, wrists, root height, root velocity (a subset of the feature,
/// low-dimensional enough for a kd-tree; candidates are re-ranked on the whole feature).
const KEY_DIMS: usize = 16;
/// Keys per kd-tree leaf: 16 rather than kiddo's default of 32, which, in 16
/// dimensions, scans more keys per query (16 learned the Bandai Namco graph faster in
/// every A/B run; the tree and its answers are the same otherwise).
const KEY_LEAF: usize = 16;
/// The kd-tree of the transition targets' keys.
type KeyTree = kiddo::kd_tree::KdTree<
    f32,
    u32,
    kiddo::stem_strategies::Eytzinger,
    kiddo::leaf_strategies::VecOfArenas<f32, u32, KEY_DIMS, KEY_LEAF>,
    KEY_DIMS,
    KEY_LEAF,
>;

/// Learning parameters of the motion graph.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraphOptions {
    /// Transitions per node: to the successors of its nearest frames (default 8).
    pub neighbours: usize,
    /// Frames of the same clip nearer than this are not transition targets (default 10).
    pub exclusion_frames: usize,
    /// Seconds by which velocities are scaled into positions (default 0.1 s).
    pub velocity_seconds: f64,
    /// Penalty of a transition, a hold and a skip, in median successor steps
    /// (defaults 1, 0.5, 0.5).
    pub transition_penalty: f64,
    pub hold_penalty: f64,
    pub skip_penalty: f64,
    /// Planted-foot thresholds used to mark each corpus frame's contacts.
    pub contact_height: f64,
    pub contact_speed: f64,
}

impl Default for GraphOptions {
    fn default() -> Self {
        let contact = ContactThresholds::default();
        GraphOptions {
            neighbours: 8,
            exclusion_frames: 10,
            velocity_seconds: 0.1,
            transition_penalty: 1.0,
            hold_penalty: 0.5,
            skip_penalty: 0.5,
            contact_height: contact.height,
            contact_speed: contact.speed,
        }
    }
}

/// The kind of a graph edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EdgeKind {
    Successor,
    Hold,
    Skip,
    Transition,
}

/// One directed edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraphEdge {
    pub to: u32,
    pub cost: f32,
    pub kind: EdgeKind,
}

/// One corpus clip's nodes: `first..first + frames`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraphClip {
    pub name: String,
    pub first: usize,
    pub frames: usize,
}

/// The learned motion graph.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MotionGraph {
    pub format: String,
    pub format_version: u32,
    pub options: GraphOptions,
    /// The corpus's (reduced) skeleton.
    pub skeleton: Skeleton,
    /// Seconds per frame of every node (the working rate).
    pub frame_time: f64,
    /// The median body height of the corpus clips (skeleton units).
    pub body_height: f64,
    /// The median feature distance between natural successors: the unit of every cost.
    pub successor_step: f64,
    /// 99th percentile of every joint's local rotation change per frame (radians).
    pub frame_change_p99: f64,
    /// 99th percentile of the root's horizontal speed (skeleton units per second).
    pub root_speed_p99: f64,
    /// Per joint: the corpus's smallest and largest value of each log-map component of
    /// its local rotation (the root's tilt for the root).
    pub range_min: Vec<DVec3>,
    pub range_max: Vec<DVec3>,
    pub clips: Vec<GraphClip>,
    /// Every node's pose.
    pub poses: Vec<Pose>,
    /// Per node and leg (`Leg::main_legs` order): whether the foot is planted.
    pub contacts: Vec<Vec<bool>>,
    /// Per node: its outgoing edges.
    pub edges: Vec<Vec<GraphEdge>>,
}

/// Feature indices of the joints a skeleton names (the root where a name is missing).
#[derive(Debug, Clone)]
pub struct FeatureJoints {
    pose: Vec<usize>,
    velocity: Vec<usize>,
}

impl FeatureJoints {
    pub fn of(skeleton: &Skeleton) -> FeatureJoints {
        let find = |names: &[&str]| -> Vec<usize> {
            names
                .iter()
                .map(|n| skeleton.index_of(n).unwrap_or(0))
                .collect()
        };
        FeatureJoints {
            pose: find(&POSE_JOINTS),
            velocity: find(&VELOCITY_JOINTS),
        }
    }
}

/// The feature of a frame given its global positions, root, and the previous frame's.
/// `scale` is one over the body height.
#[allow(clippy::too_many_arguments)]
pub fn feature(
    joints: &FeatureJoints,
    pose: &Pose,
    positions: &[DVec3],
    previous: (&Pose, &[DVec3]),
    frame_time: f64,
    scale: f64,
    velocity_seconds: f64,
    out: &mut Vec<f64>,
) {
    let (heading, _) = split_heading(pose.rotations[0]);
    let unturn = heading.inverse();
    let floor = DVec3::new(pose.root_position.x, 0.0, pose.root_position.z);
    for &j in &joints.pose {
        let v = unturn * (positions[j] - floor) * scale;
        out.extend([v.x, v.y, v.z]);
    }
    out.push(pose.root_position.y * scale);
    let velocity = velocity_seconds / frame_time * scale;
    let (previous_pose, previous_positions) = previous;
    for &j in &joints.velocity {
        let v = unturn * (positions[j] - previous_positions[j]) * velocity;
        out.extend([v.x, v.y, v.z]);
    }
    let root = unturn * (pose.root_position - previous_pose.root_position) * velocity;
    out.extend([root.x, root.y, root.z]);
    let (previous_heading, _) = split_heading(previous_pose.rotations[0]);
    let turn = (previous_heading.inverse() * heading).normalize();
    let yaw = 2.0 * turn.y.atan2(turn.w);
    let yaw = (yaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    // A turn at the body's reach (half its height) moves like a joint.
    out.push(yaw * 0.5 * velocity_seconds / frame_time);
}

/// Features of consecutive frames (the first frame's velocity is its forward difference).
pub fn features_of(
    joints: &FeatureJoints,
    skeleton: &Skeleton,
    poses: &[Pose],
    frame_time: f64,
    body_height: f64,
    velocity_seconds: f64,
) -> Vec<f64> {
    let positions: Vec<Vec<DVec3>> = poses
        .iter()
        .map(|p| global_positions(skeleton, p))
        .collect();
    let mut out = Vec::with_capacity(poses.len() * FEATURE_DIMS);
    let scale = 1.0 / body_height;
    for t in 0..poses.len() {
        if t == 0 && poses.len() > 1 {
            // Forward difference, written as the feature of frame 0 with frame 1's step.
            let mut tmp = Vec::with_capacity(FEATURE_DIMS);
            feature(
                joints,
                &poses[1],
                &positions[1],
                (&poses[0], &positions[0]),
                frame_time,
                scale,
                velocity_seconds,
                &mut tmp,
            );
            let mut own = Vec::with_capacity(FEATURE_DIMS);
            feature(
                joints,
                &poses[0],
                &positions[0],
                (&poses[0], &positions[0]),
                frame_time,
                scale,
                velocity_seconds,
                &mut own,
            );
            own[POSE_DIMS..].copy_from_slice(&tmp[POSE_DIMS..]);
            out.extend(own);
            continue;
        }
        let p = t.saturating_sub(1);
        feature(
            joints,
            &poses[t],
            &positions[t],
            (&poses[p], &positions[p]),
            frame_time,
            scale,
            velocity_seconds,
            &mut out,
        );
    }
    out
}

/// The kd-tree key, in single precision (it only ranks candidates, which are then
/// re-ranked on the whole feature in double precision; f32 halves the tree's work).
fn key_of(feature: &[f64]) -> [f32; KEY_DIMS] {
    // Ankles (pose joints 2, 3), wrists (6, 7), root height, root velocity.
    let mut key = [0.0; KEY_DIMS];
    let mut k = 0;
    for joint in [2usize, 3, 6, 7] {
        for (slot, &v) in key[k..k + 3]
            .iter_mut()
            .zip(&feature[joint * 3..joint * 3 + 3])
        {
            *slot = v as f32;
        }
        k += 3;
    }
    key[k] = feature[POSE_DIMS - 1] as f32;
    let root_velocity = POSE_DIMS + VELOCITY_JOINTS.len() * 3;
    for (slot, &v) in key[k + 1..k + 4]
        .iter_mut()
        .zip(&feature[root_velocity..root_velocity + 3])
    {
        *slot = v as f32;
    }
    key
}

/// Nodes per chunk of the learning's parallel work (every node's edges are its own, so
/// the graph is the same whatever the chunks and threads).
const LEARN_CHUNK: usize = 256;

/// `work` run on the chunks `0..LEARN_CHUNK`, `LEARN_CHUNK..2 * LEARN_CHUNK`, ... of
/// `0..items` by as many threads as the machine has cores, each taking the next chunk
/// when done with one (a busy core holds no share back); the chunks' results in order.
fn in_chunks_in_parallel<R: Send>(
    items: usize,
    work: impl Fn(std::ops::Range<usize>) -> Vec<R> + Sync,
) -> Vec<R> {
    let chunks = items.div_ceil(LEARN_CHUNK);
    let threads = std::thread::available_parallelism()
        .map_or(1, NonZero::get)
        .min(chunks);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let run = || {
        let mut done = Vec::new();
        loop {
            let chunk = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if chunk >= chunks {
                return done;
            }
            let range = chunk * LEARN_CHUNK..((chunk + 1) * LEARN_CHUNK).min(items);
            done.push((chunk, work(range)));
        }
    };
    let mut done: Vec<(usize, Vec<R>)> = if threads <= 1 {
        run()
    } else {
        std::thread::scope(|scope| {
            // A thread the system refuses leaves its chunks to the others.
            let helpers: Vec<_> = (1..threads)
                .filter_map(|_| std::thread::Builder::new().spawn_scoped(scope, run).ok())
                .collect();
            let mut done = run();
            for helper in helpers {
                done.extend(
                    helper
                        .join()
                        .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                );
            }
            done
        })
    };
    done.sort_unstable_by_key(|(chunk, _)| *chunk);
    done.into_iter().flat_map(|(_, results)| results).collect()
}

/// Euclidean distance between two features (or their first `dims` components).
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Every node's distance to `query` over the first `query.len()` components of its
/// feature (`features` holds `FEATURE_DIMS` per node), each exactly as [`distance`]
/// sums it; four nodes at a time, so that their sums, each in order, overlap.
pub fn distances_to(features: &[f64], query: &[f64]) -> Vec<f64> {
    let dims = query.len().min(FEATURE_DIMS);
    let query = &query[..dims];
    let mut out = Vec::with_capacity(features.len() / FEATURE_DIMS);
    let mut quads = features.chunks_exact(4 * FEATURE_DIMS);
    for quad in &mut quads {
        let mut sums = [0.0f64; 4];
        for (d, &q) in query.iter().enumerate() {
            for (k, sum) in sums.iter_mut().enumerate() {
                let x = quad[k * FEATURE_DIMS + d] - q;
                *sum += x * x;
            }
        }
        out.extend(sums.map(f64::sqrt));
    }
    for feature in quads.remainder().chunks_exact(FEATURE_DIMS) {
        out.push(distance(&feature[..dims], query));
    }
    out
}

impl MotionGraph {
    /// Learns the graph from clips reduced to the main joints, all on one skeleton and
    /// at one frame rate (the working rate). Clips shorter than two frames are skipped.
    pub fn learn(clips: &[Clip], options: &GraphOptions) -> Result<MotionGraph> {
        let clips: Vec<&Clip> = clips.iter().filter(|c| c.frames() >= 2).collect();
        let Some(first) = clips.first() else {
            return Err(TweenError::EmptyCorpus(
                "no clip with two frames or more".into(),
            ));
        };
        if options.neighbours == 0
            || options.velocity_seconds.is_nan()
            || options.velocity_seconds < 0.0
        {
            return Err(TweenError::InvalidParameter(
                "a motion graph needs at least one neighbour and a non-negative velocity scale"
                    .into(),
            ));
        }
        let skeleton = first.skeleton.clone();
        let frame_time = first.frame_time;
        for clip in &clips {
            if !clip.skeleton.same_topology(&skeleton) {
                return Err(TweenError::SkeletonMismatch(format!(
                    "clip {} has other joints than clip {}",
                    clip.name, first.name
                )));
            }
            if (clip.frame_time - frame_time).abs() > 1e-4 * frame_time {
                return Err(TweenError::InvalidParameter(format!(
                    "clip {} is at {:.3} fps, clip {} at {:.3}: a motion graph is learned at one rate",
                    clip.name,
                    clip.fps(),
                    first.name,
                    first.fps()
                )));
            }
            if clip
                .poses
                .iter()
                .any(|p| !p.is_finite() || p.rotations.len() != skeleton.len())
            {
                return Err(TweenError::SkeletonMismatch(format!(
                    "clip {} has a pose with missing or non-finite values",
                    clip.name
                )));
            }
        }
        let mut heights: Vec<f64> = clips.iter().map(|c| c.body_size()).collect();
        let body_height = nearest_rank(&mut heights, 0.5).unwrap_or(0.0).max(1e-9);
        let joints = FeatureJoints::of(&skeleton);
        let legs = Leg::main_legs(&skeleton);
        let thresholds = ContactThresholds {
            height: options.contact_height,
            speed: options.contact_speed,
        };
        let mut graph_clips = Vec::new();
        let mut poses = Vec::new();
        let mut features = Vec::new();
        let mut contacts = Vec::new();
        for clip in &clips {
            graph_clips.push(GraphClip {
                name: clip.name.clone(),
                first: poses.len(),
                frames: clip.frames(),
            });
            features.extend(features_of(
                &joints,
                &skeleton,
                &clip.poses,
                frame_time,
                body_height,
                options.velocity_seconds,
            ));
            let positions = clip.global_positions();
            contacts.extend(planted_feet(
                &positions,
                &legs,
                frame_time,
                clip.body_size(),
                thresholds,
            ));
            poses.extend(clip.poses.iter().cloned());
        }
        let nodes = poses.len();
        let f = |i: usize| &features[i * FEATURE_DIMS..(i + 1) * FEATURE_DIMS];
        let clip_of: Vec<usize> = graph_clips
            .iter()
            .enumerate()
            .flat_map(|(c, clip)| std::iter::repeat_n(c, clip.frames))
            .collect();
        let successor = |i: usize| -> Option<usize> {
            let clip = &graph_clips[clip_of[i]];
            (i + 1 < clip.first + clip.frames).then_some(i + 1)
        };
        let mut steps: Vec<f64> = (0..nodes)
            .filter_map(|i| successor(i).map(|s| distance(f(i), f(s))))
            .collect();
        let successor_step = nearest_rank(&mut steps, 0.5).unwrap_or(0.0).max(1e-9);
        let mut changes = Vec::new();
        let mut speeds = Vec::new();
        for i in 0..nodes {
            if let Some(s) = successor(i) {
                for (a, b) in poses[i].rotations.iter().zip(&poses[s].rotations).skip(1) {
                    changes.push(choreo_motion::quat::angle_between(*a, *b));
                }
                let step = poses[s].root_position - poses[i].root_position;
                speeds.push(step.with_y(0.0).length() / frame_time);
            }
        }
        let frame_change_p99 = nearest_rank(&mut changes, 0.99).unwrap_or(0.0);
        let mut range_min = vec![DVec3::splat(f64::INFINITY); skeleton.len()];
        let mut range_max = vec![DVec3::splat(f64::NEG_INFINITY); skeleton.len()];
        for pose in &poses {
            for (j, q) in pose.rotations.iter().enumerate() {
                let q = if j == 0 { split_heading(*q).1 } else { *q };
                let v = choreo_motion::quat::log_map(q);
                range_min[j] = range_min[j].min(v);
                range_max[j] = range_max[j].max(v);
            }
        }
        let root_speed_p99 = nearest_rank(&mut speeds, 0.99).unwrap_or(0.0);

        // Transition targets: frames with a successor, keyed for the kd-tree.
        let targets: Vec<usize> = (0..nodes).filter(|&i| successor(i).is_some()).collect();
        let keys: Vec<[f32; KEY_DIMS]> = targets.iter().map(|&i| key_of(f(i))).collect();
        let tree = KeyTree::new_from_slice(&keys)
            .map_err(|e| TweenError::InvalidParameter(format!("cannot index the corpus: {e}")))?;
        let candidates = NonZero::new(
            (options.neighbours * 4 + 2 * options.exclusion_frames + 1).min(targets.len()),
        )
        .unwrap_or(NonZero::<usize>::MIN);
        let unit = 1.0 / successor_step;
        let edges_of = |i: usize, found: &[u32]| -> Vec<GraphEdge> {
            let mut out = Vec::with_capacity(options.neighbours + 3);
            let expected = successor(i).unwrap_or(i);
            let cost =
                |penalty: f64, to: usize| (penalty + distance(f(expected), f(to)) * unit) as f32;
            if let Some(s) = successor(i) {
                out.push(GraphEdge {
                    to: s as u32,
                    cost: 0.0,
                    kind: EdgeKind::Successor,
                });
                if let Some(s2) = successor(s) {
                    out.push(GraphEdge {
                        to: s2 as u32,
                        cost: cost(options.skip_penalty, s2),
                        kind: EdgeKind::Skip,
                    });
                }
                out.push(GraphEdge {
                    to: i as u32,
                    cost: cost(options.hold_penalty, i),
                    kind: EdgeKind::Hold,
                });
            } else {
                // A clip's last frame: held at the cost of a typical step.
                out.push(GraphEdge {
                    to: i as u32,
                    cost: (options.hold_penalty + 1.0) as f32,
                    kind: EdgeKind::Hold,
                });
            }
            let mut ranked: Vec<(f64, usize)> = found
                .iter()
                .map(|&n| targets[n as usize])
                .filter(|&j| clip_of[j] != clip_of[i] || j.abs_diff(i) > options.exclusion_frames)
                .map(|j| (distance(f(i), f(j)), j))
                .collect();
            ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (d, j) in ranked.into_iter().take(options.neighbours) {
                let to = successor(j).unwrap_or(j);
                out.push(GraphEdge {
                    to: to as u32,
                    cost: (options.transition_penalty + d * unit) as f32,
                    kind: EdgeKind::Transition,
                });
            }
            out
        };
        let edges = in_chunks_in_parallel(nodes, |range| {
            range
                .map(|i| {
                    let found: Vec<u32> = tree
                        .query(&key_of(f(i)))
                        .nearest_n::<SquaredEuclidean<f32>>(candidates)
                        .execute()
                        .into_iter()
                        .map(|n| n.item)
                        .collect();
                    edges_of(i, &found)
                })
                .collect()
        });
        Ok(MotionGraph {
            format: GRAPH_FORMAT.into(),
            format_version: GRAPH_FORMAT_VERSION,
            options: options.clone(),
            skeleton,
            frame_time,
            body_height,
            successor_step,
            frame_change_p99,
            root_speed_p99,
            range_min,
            range_max,
            clips: graph_clips,
            poses,
            contacts,
            edges,
        })
    }

    pub fn nodes(&self) -> usize {
        self.poses.len()
    }

    /// The clip a node belongs to, and the node's frame in it.
    pub fn locate(&self, node: usize) -> (usize, usize) {
        let clip = self
            .clips
            .partition_point(|c| c.first + c.frames <= node)
            .min(self.clips.len().saturating_sub(1));
        (clip, node - self.clips[clip].first)
    }

    /// The node's natural successor, if it is not its clip's last frame.
    pub fn successor(&self, node: usize) -> Option<usize> {
        let (clip, frame) = self.locate(node);
        (frame + 1 < self.clips[clip].frames).then_some(node + 1)
    }

    /// The node's natural predecessor, if it is not its clip's first frame.
    pub fn predecessor(&self, node: usize) -> Option<usize> {
        let (_, frame) = self.locate(node);
        (frame > 0).then(|| node - 1)
    }

    /// Every node's feature (recomputed from the poses; not stored in the file).
    pub fn features(&self) -> Vec<f64> {
        let joints = FeatureJoints::of(&self.skeleton);
        self.clips
            .iter()
            .flat_map(|clip| {
                features_of(
                    &joints,
                    &self.skeleton,
                    &self.poses[clip.first..clip.first + clip.frames],
                    self.frame_time,
                    self.body_height,
                    self.options.velocity_seconds,
                )
            })
            .collect()
    }

    /// Writes the graph as JSON (an error only if a number is not finite).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| {
            TweenError::InvalidParameter(format!("the motion graph cannot be written: {e}"))
        })
    }

    /// Whether JSON text is a motion-graph file (by its format tag).
    pub fn is_graph_json(text: &str) -> bool {
        #[derive(Deserialize)]
        struct Header {
            format: Option<String>,
        }
        serde_json::from_str::<Header>(text)
            .is_ok_and(|h| h.format.as_deref() == Some(GRAPH_FORMAT))
    }

    /// Reads a motion graph from JSON text; `path` names it in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<MotionGraph> {
        let graph: MotionGraph =
            crate::model::read_versioned_json(text, path, GRAPH_FORMAT_VERSION)?;
        graph.validate(path)?;
        Ok(graph)
    }

    fn validate(&self, path: &Path) -> Result<()> {
        let bad = |message: String| TweenError::Malformed {
            path: path.to_path_buf(),
            line: 1,
            message,
        };
        if self.format != GRAPH_FORMAT {
            return Err(bad(format!(
                "format {:?}, expected {GRAPH_FORMAT:?}",
                self.format
            )));
        }
        let nodes = self.poses.len();
        if nodes == 0 || self.edges.len() != nodes || self.contacts.len() != nodes {
            return Err(bad(
                "poses, edges and contacts must have one entry per node".into(),
            ));
        }
        if !(self.frame_time > 0.0 && self.body_height > 0.0 && self.successor_step > 0.0) {
            return Err(bad(
                "frame time, body height and successor step must be positive".into(),
            ));
        }
        let mut next = 0;
        for clip in &self.clips {
            if clip.first != next || clip.frames == 0 {
                return Err(bad(format!(
                    "clip {} does not follow the one before",
                    clip.name
                )));
            }
            next += clip.frames;
        }
        if next != nodes {
            return Err(bad("the clips do not cover the nodes".into()));
        }
        if self.range_min.len() != self.skeleton.len()
            || self.range_max.len() != self.skeleton.len()
        {
            return Err(bad("ranges must have one entry per joint".into()));
        }
        let legs = Leg::main_legs(&self.skeleton).len();
        for (node, (pose, out)) in self.poses.iter().zip(&self.edges).enumerate() {
            if pose.rotations.len() != self.skeleton.len() || !pose.is_finite() {
                return Err(bad(format!("node {node} has a pose of another skeleton")));
            }
            if out.is_empty()
                || out
                    .iter()
                    .any(|e| e.to as usize >= nodes || e.cost.is_nan() || e.cost < 0.0)
            {
                return Err(bad(format!(
                    "node {node} has an edge to no node or a negative cost"
                )));
            }
            if self.contacts[node].len() != legs {
                return Err(bad(format!(
                    "node {node} has contacts for another number of legs"
                )));
            }
        }
        Ok(())
    }

    /// Reads a motion-graph file.
    pub fn load(path: &Path) -> Result<MotionGraph> {
        let text = std::fs::read_to_string(path).map_err(|source| TweenError::Io {
            path: path.to_path_buf(),
            source: choreo_motion::plain_io_error(source),
        })?;
        MotionGraph::from_json(&text, path)
    }
}

/// The turn about the vertical that takes heading `from` to heading `to`.
pub fn heading_change(from: DQuat, to: DQuat) -> DQuat {
    (split_heading(from).0.inverse() * split_heading(to).0).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_sums_as_distance_does() {
        let corpus: Vec<_> = (0..2)
            .map(|v| choreo_motion::synthetic::dance_clip(v, 23, 30.0))
            .collect();
        let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
        let features = graph.features();
        let query = &features[7 * FEATURE_DIMS..8 * FEATURE_DIMS];
        for dims in [FEATURE_DIMS, POSE_DIMS] {
            let fast = distances_to(&features, &query[..dims]);
            let plain: Vec<f64> = features
                .chunks_exact(FEATURE_DIMS)
                .map(|f| distance(&f[..dims], &query[..dims]))
                .collect();
            assert_eq!(fast.len(), graph.nodes());
            assert!(fast
                .iter()
                .zip(&plain)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn parallel_chunks_come_back_in_order_whatever_their_size() {
        for items in [0, 1, LEARN_CHUNK - 1, LEARN_CHUNK, 5 * LEARN_CHUNK + 17] {
            let squares = in_chunks_in_parallel(items, |range| range.map(|i| i * i).collect());
            assert_eq!(squares, (0..items).map(|i| i * i).collect::<Vec<_>>());
        }
    }
}
