//! Tweening: per-joint state paths searched on time-expanded transition graphs with the
//! Bayesian network's coupling, then reconstructed to frames.

use crate::error::{Result, TweenError};
use crate::glitch::context_rate;
use crate::learn::pose_distance;
use crate::model::{clamp_joint, range_bounds, JointModel, Model};
use crate::search::{astar, sma_star, Found, SearchSpace};
use choreo_motion::inbetween::Window;
use choreo_motion::quat::{align_to, angle_between, exp_map, log_map, slerp};
use choreo_motion::{Clip, Pose, Skeleton};
use glam::{DQuat, DVec3};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BinaryHeap;
use std::num::NonZero;

/// Tweening parameters. Defaults and their reasons are in `docs/algorithms.md`.
#[derive(Debug, Clone)]
pub struct TweenOptions {
    /// Weight of the network's `-ln P(child | parent)` in the score (default 1).
    pub network_weight: f64,
    /// Extra cost of taking an observed edge backwards (default 2 nats).
    pub reverse_penalty: f64,
    /// Extra cost of a move to one of the `nearby_count` nearest states (default 4 nats).
    pub nearby_penalty: f64,
    pub nearby_count: usize,
    /// Extra cost of jumping straight to the goal state, plus 2 nats per cell of angle
    /// (default 8 nats).
    pub jump_penalty: f64,
    /// SMA*'s node limit per joint search (default 20000).
    pub node_limit: usize,
    /// Coordinate-descent sweeps re-solving each joint given parent and children (default 2).
    pub sweeps: usize,
    /// Weight of the best path's offset from the straight path (default 0: measured
    /// worse than none on CMU ballet, see `docs/evaluation.md`).
    pub residual_weight: f64,
    /// Weight of a sampled path's offset (default 0.5): sampling is for variety.
    pub sample_residual_weight: f64,
    /// Gain on the context's velocity at A (default 1).
    pub velocity_gain: f64,
    /// Exponent of the velocity term's decay, at least 2 (default 3).
    pub velocity_decay: i32,
    /// Temperature of `sample` (default 1).
    pub temperature: f64,
    /// Weight of the search cost (per joint) against the duration prior when the length
    /// is free (default 0.05: larger weights made free-length tweens of nearby
    /// postures about 0.7 times as long as the real motion, see `docs/algorithms.md`).
    pub duration_cost_weight: f64,
}

impl Default for TweenOptions {
    fn default() -> Self {
        TweenOptions {
            network_weight: 1.0,
            reverse_penalty: 2.0,
            nearby_penalty: 4.0,
            nearby_count: 4,
            jump_penalty: 8.0,
            node_limit: 20_000,
            sweeps: 2,
            residual_weight: 0.0,
            sample_residual_weight: 0.5,
            velocity_gain: 1.0,
            velocity_decay: 3,
            temperature: 1.0,
            duration_cost_weight: 0.05,
        }
    }
}

/// The frames a tween reads up to A, A included: the motion it continues.
pub const CONTEXT_FRAMES: usize = 10;

/// The most frames asked for between A and B (`choreo tween --frames`, the studio's
/// tween): 33 s at 30 fps, 8 s at 120 fps, far longer than any transition (a smoothing
/// window grows to 1.5 s on each side), so that more can only be a mistyped length. The
/// per-joint search's time grows quickly with it: about 0.3 s for 300 frames, 30 s for
/// 1000 and more than 5 minutes for 3000 on the ballet corpus.
pub const MAX_FRAMES_BETWEEN: usize = 1000;

/// The context of a tween that leaves `poses` at frame `a`: up to [`CONTEXT_FRAMES`]
/// frames ending with A (fewer near the start). `a` must be a frame of `poses`.
///
/// ```
/// let skeleton = choreo_motion::synthetic::skeleton();
/// let poses = vec![choreo_motion::Pose::rest(&skeleton); 30];
/// assert_eq!(choreo_tween::context_before(&poses, 20).len(), 10);
/// assert_eq!(choreo_tween::context_before(&poses, 3).len(), 4);
/// ```
pub fn context_before(poses: &[Pose], a: usize) -> &[Pose] {
    &poses[(a + 1).saturating_sub(CONTEXT_FRAMES)..=a]
}

/// What to tween.
#[derive(Debug, Clone)]
pub struct TweenRequest<'a> {
    /// The poses' skeleton: its joints must be the model's.
    pub skeleton: &'a Skeleton,
    pub frame_time: f64,
    /// The frames up to and including A (at least A itself).
    pub context: &'a [Pose],
    /// B.
    pub target: &'a Pose,
    /// The number of frames strictly between A and B; `None` chooses it.
    pub frames: Option<usize>,
    /// Draw the paths at the options' temperature with this seed instead of the best.
    pub sample_seed: Option<u64>,
}

impl<'a> TweenRequest<'a> {
    /// The tween from frame `a` of `clip` (with the frames up to it as the context, at
    /// most [`CONTEXT_FRAMES`]) to `target`, `frames` long or of a free length, the best
    /// path (no sampling). Panics where `a` is not a frame of `clip`.
    ///
    /// ```
    /// let clip = choreo_motion::synthetic::walking_clip(40, 0.0);
    /// let request = choreo_tween::TweenRequest::from_frame(&clip, 20, &clip.poses[35], Some(14));
    /// assert_eq!(request.context.len(), 10);
    /// assert_eq!(request.frame_time, clip.frame_time);
    /// ```
    pub fn from_frame(clip: &'a Clip, a: usize, target: &'a Pose, frames: Option<usize>) -> Self {
        TweenRequest {
            skeleton: &clip.skeleton,
            frame_time: clip.frame_time,
            context: context_before(&clip.poses, a),
            target,
            frames,
            sample_seed: None,
        }
    }

    /// Refuses a target posture taken from a clip on another body than A's: the tween
    /// plays B's rotations on A's skeleton, so both (on the main joints) must have the
    /// same joints and, bone by bone, rest directions within
    /// [`choreo_motion::MAX_REST_DIFFERENCE_DEG`] (as `choreo splice` requires).
    /// `from` and `to` name the clips in the message.
    pub fn check_target_body(from: (&str, &Clip), to: (&str, &Clip)) -> Result<()> {
        let ((from_name, from_clip), (to_name, to_clip)) = (from, to);
        if !from_clip.skeleton.same_topology(&to_clip.skeleton) {
            return Err(TweenError::SkeletonMismatch(format!(
                "{from_name} and {to_name} have different main joints ({} and {}); a tween needs one skeleton",
                from_clip.skeleton.len(),
                to_clip.skeleton.len()
            )));
        }
        if let Some((bone, degrees)) = from_clip
            .skeleton
            .rest_direction_mismatch(&to_clip.skeleton)
        {
            return Err(TweenError::SkeletonMismatch(format!(
                "{from_name} and {to_name} are on different bodies: their rest poses differ ({bone}'s bone points {degrees:.0} degrees apart, at most {}), so B's rotations would pose A's skeleton otherwise; take A and B from clips of one skeleton family",
                choreo_motion::MAX_REST_DIFFERENCE_DEG
            )));
        }
        Ok(())
    }

    /// The request for a harness window's in-between: exactly its transition frames,
    /// the path drawn with `sample_seed` when there is one.
    pub fn for_window(window: &Window<'a>, sample_seed: Option<u64>) -> Self {
        TweenRequest {
            skeleton: window.skeleton,
            frame_time: window.frame_time,
            context: window.context,
            target: window.target,
            frames: Some(window.transition_frames),
            sample_seed,
        }
    }

    /// Why the tween starts from rest, where it does: every method carries on A's
    /// velocity from the frame before it, and a context of A alone has none. The
    /// command line's note and the studio's explanation both say it.
    ///
    /// ```
    /// let clip = choreo_motion::synthetic::walking_clip(40, 0.0);
    /// let first = choreo_tween::TweenRequest::from_frame(&clip, 0, &clip.poses[35], None);
    /// assert!(first.from_rest_note().unwrap().ends_with("starts from rest at A"));
    /// let later = choreo_tween::TweenRequest::from_frame(&clip, 1, &clip.poses[35], None);
    /// assert_eq!(later.from_rest_note(), None);
    /// ```
    pub fn from_rest_note(&self) -> Option<&'static str> {
        (self.context.len() < 2).then_some(
            "with no frame before it to give the motion's velocity: the tween starts from rest at A",
        )
    }
}

/// One joint's searched path.
#[derive(Debug, Clone)]
pub struct JointPath {
    pub name: String,
    /// State indices at each posture step, A's state first and B's last.
    pub states: Vec<usize>,
    /// The path's transition cost (summed `-ln P`).
    pub transition_cost: f64,
    /// The network's weighted cost along it (against its parent).
    pub network_cost: f64,
}

/// A tween: A, the in-between frames, B.
#[derive(Debug, Clone)]
pub struct Tween {
    pub poses: Vec<Pose>,
    /// Posture steps T.
    pub steps: usize,
    pub paths: Vec<JointPath>,
    /// Total score of the paths.
    pub cost: f64,
}

/// A joint's move set beyond the observed edges, and the nearest-state tree.
struct JointIndex {
    /// Moves from each state: observed edges, reversed edges, moves to nearby states.
    moves: Vec<Vec<(u32, f64)>>,
    tree: Option<ImmutableKdTree<f64, 3>>,
}

/// A model prepared for tweening.
pub struct Tweener {
    pub model: Model,
    pub options: TweenOptions,
    index: Vec<JointIndex>,
    children: Vec<Vec<usize>>,
}

fn nearest_states(
    joint: &JointModel,
    tree: Option<&ImmutableKdTree<f64, 3>>,
    v: DVec3,
    count: usize,
) -> Vec<u32> {
    let point = [v.x, v.y, v.z];
    if let (Some(tree), Some(n)) = (tree, NonZero::new(count)) {
        return tree
            .query(&point)
            .nearest_n::<SquaredEuclidean<f64>>(n)
            .execute()
            .into_iter()
            .map(|r| r.item)
            .collect();
    }
    let mut all: Vec<(f64, u32)> = joint
        .states
        .iter()
        .enumerate()
        .map(|(i, s)| ((s.coordinates - v).length_squared(), i as u32))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    all.into_iter().take(count).map(|a| a.1).collect()
}

impl Tweener {
    pub fn new(model: Model, options: TweenOptions) -> Tweener {
        let index = model
            .joints
            .iter()
            .map(|joint| {
                let points: Vec<[f64; 3]> = joint
                    .states
                    .iter()
                    .map(|s| [s.coordinates.x, s.coordinates.y, s.coordinates.z])
                    .collect();
                let tree = ImmutableKdTree::<f64, 3>::new_from_slice(&points).ok();
                let mut moves: Vec<Vec<(u32, f64)>> = joint
                    .edges
                    .iter()
                    .map(|edges| edges.iter().map(|e| (e.to, e.cost)).collect())
                    .collect();
                for (from, edges) in joint.edges.iter().enumerate() {
                    for e in edges {
                        let to = e.to as usize;
                        if !moves[to].iter().any(|m| m.0 as usize == from) {
                            let cost = joint.unseen_cost[to] + options.reverse_penalty;
                            moves[to].push((from as u32, cost));
                        }
                    }
                }
                for (from, list) in moves.iter_mut().enumerate() {
                    let near = nearest_states(
                        joint,
                        tree.as_ref(),
                        joint.states[from].coordinates,
                        options.nearby_count + 1,
                    );
                    for to in near {
                        if !list.iter().any(|m| m.0 == to) {
                            let cost = joint.unseen_cost[from] + options.nearby_penalty;
                            list.push((to, cost));
                        }
                    }
                }
                JointIndex { moves, tree }
            })
            .collect();
        let children = model.skeleton.children();
        Tweener {
            model,
            options,
            index,
            children,
        }
    }

    /// The state of a (searched) rotation: its cell if occupied, else the nearest state.
    pub fn state_of(&self, joint: usize, q: DQuat) -> usize {
        let model = &self.model.joints[joint];
        let v = model.coordinates_of(Model::searched_rotation(joint, q));
        let cell = (self.model.cell_degrees).to_radians();
        let key = [
            (v.x / cell).floor() as i32,
            (v.y / cell).floor() as i32,
            (v.z / cell).floor() as i32,
        ];
        if let Ok(i) = model.states.binary_search_by(|s| s.cell.cmp(&key)) {
            return i;
        }
        nearest_states(model, self.index[joint].tree.as_ref(), v, 1)
            .first()
            .map_or(0, |&i| i as usize)
    }

    fn jump_cost(&self, joint: usize, from: usize, goal: usize) -> f64 {
        let model = &self.model.joints[joint];
        let angle = angle_between(
            model.states[from].representative,
            model.states[goal].representative,
        );
        model.unseen_cost[from]
            + self.options.jump_penalty
            + 2.0 * angle / self.model.cell_degrees.to_radians()
    }

    /// Network cost at every step (1..=T) and state for `joint`, given the other paths.
    fn unary(&self, joint: usize, steps: usize, paths: &[Option<Vec<usize>>]) -> Vec<Vec<f64>> {
        let states = self.model.joints[joint].states.len();
        let w = self.options.network_weight;
        let mut unary = vec![vec![0.0; states]; steps + 1];
        if w == 0.0 {
            return unary;
        }
        if let (Some(parent), Some(table)) =
            (self.model.joints[joint].parent, &self.model.network[joint])
        {
            if let Some(parent_path) = &paths[parent] {
                for (t, row) in unary.iter_mut().enumerate().skip(1) {
                    for (s, value) in row.iter_mut().enumerate() {
                        *value += w * table.cost(parent_path[t], s);
                    }
                }
            }
        }
        for &child in &self.children[joint] {
            if let (Some(table), Some(child_path)) = (&self.model.network[child], &paths[child]) {
                for (t, row) in unary.iter_mut().enumerate().skip(1) {
                    for (s, value) in row.iter_mut().enumerate() {
                        *value += w * table.cost(s, child_path[t]);
                    }
                }
            }
        }
        unary
    }

    /// One joint's search given the other joints' paths (`None` where not yet known).
    pub fn joint_problem(
        &self,
        joint: usize,
        start: usize,
        goal: usize,
        steps: usize,
        paths: &[Option<Vec<usize>>],
    ) -> JointProblem<'_> {
        let unary = self.unary(joint, steps, paths);
        self.problem(joint, start, goal, steps, unary)
    }

    fn problem(
        &self,
        joint: usize,
        start: usize,
        goal: usize,
        steps: usize,
        unary: Vec<Vec<f64>>,
    ) -> JointProblem<'_> {
        let moves = &self.index[joint].moves;
        let n = moves.len();
        // Reverse Dijkstra from the goal over the move set, every state also able to jump.
        let mut distance: Vec<f64> = (0..n).map(|s| self.jump_cost(joint, s, goal)).collect();
        distance[goal] = 0.0;
        let mut reverse: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for (from, list) in moves.iter().enumerate() {
            for &(to, cost) in list {
                reverse[to as usize].push((from as u32, cost));
            }
        }
        let mut heap: BinaryHeap<std::cmp::Reverse<(OrderedCost, usize)>> = (0..n)
            .map(|s| std::cmp::Reverse((OrderedCost(distance[s]), s)))
            .collect();
        while let Some(std::cmp::Reverse((OrderedCost(d), s))) = heap.pop() {
            if d > distance[s] {
                continue;
            }
            for &(from, cost) in &reverse[s] {
                let candidate = d + cost;
                if candidate < distance[from as usize] {
                    distance[from as usize] = candidate;
                    heap.push(std::cmp::Reverse((OrderedCost(candidate), from as usize)));
                }
            }
        }
        let min_move = moves
            .iter()
            .flatten()
            .map(|m| m.1)
            .fold(f64::INFINITY, f64::min)
            .max(0.0);
        let mut suffix = vec![0.0; steps + 2];
        for t in (1..=steps).rev() {
            let least = if t == steps {
                unary[t][goal]
            } else {
                unary[t].iter().copied().fold(f64::INFINITY, f64::min)
            };
            suffix[t] = suffix[t + 1] + least;
        }
        let jump: Vec<f64> = (0..n).map(|s| self.jump_cost(joint, s, goal)).collect();
        JointProblem {
            moves,
            jump,
            goal,
            start,
            steps,
            unary,
            distance,
            min_move: if min_move.is_finite() { min_move } else { 0.0 },
            suffix,
        }
    }

    fn transition_cost(&self, joint: usize, goal: usize, from: usize, to: usize) -> f64 {
        let moves = &self.index[joint].moves[from];
        let mut best = moves
            .iter()
            .filter(|m| m.0 as usize == to)
            .map(|m| m.1)
            .fold(f64::INFINITY, f64::min);
        if to == goal {
            best = best.min(self.jump_cost(joint, from, goal));
        }
        best
    }

    /// The best (or sampled) state paths of all joints over `steps` posture steps.
    pub fn search(
        &self,
        starts: &[usize],
        goals: &[usize],
        steps: usize,
        sweeps: usize,
        rng: Option<&mut ChaCha8Rng>,
    ) -> (Vec<Vec<usize>>, f64) {
        let joints = self.model.joints.len();
        let mut paths: Vec<Option<Vec<usize>>> = vec![None; joints];
        let mut rng = rng;
        for sweep in 0..=sweeps {
            for joint in 0..joints {
                let unary = self.unary(joint, steps, &paths);
                let problem = self.problem(joint, starts[joint], goals[joint], steps, unary);
                let path = match rng.as_deref_mut() {
                    Some(rng) => problem.sample(rng, self.options.temperature),
                    None => problem.solve(self.options.node_limit),
                };
                paths[joint] = Some(path);
                // A sampled draw is made once, in tree order, without sweeps.
                let _ = sweep;
            }
            if rng.is_some() {
                break;
            }
        }
        let paths: Vec<Vec<usize>> = paths.into_iter().map(Option::unwrap_or_default).collect();
        let cost = self.score(&paths, goals);
        (paths, cost)
    }

    /// The total score of a set of paths: transitions plus the weighted network.
    pub fn score(&self, paths: &[Vec<usize>], goals: &[usize]) -> f64 {
        let mut total = 0.0;
        for (joint, path) in paths.iter().enumerate() {
            total += self
                .path_costs(joint, path, goals[joint], paths)
                .iter()
                .sum::<f64>();
        }
        total
    }

    /// (transition cost, network cost) of one joint's path.
    fn path_costs(
        &self,
        joint: usize,
        path: &[usize],
        goal: usize,
        paths: &[Vec<usize>],
    ) -> [f64; 2] {
        let transitions = path
            .windows(2)
            .map(|w| self.transition_cost(joint, goal, w[0], w[1]))
            .sum();
        let network = match (self.model.joints[joint].parent, &self.model.network[joint]) {
            (Some(parent), Some(table)) => {
                (1..path.len())
                    .map(|t| table.cost(paths[parent][t], path[t]))
                    .sum::<f64>()
                    * self.options.network_weight
            }
            _ => 0.0,
        };
        [transitions, network]
    }

    fn steps_for(&self, frames: usize, frame_time: f64) -> usize {
        let duration = (frames + 1) as f64 * frame_time;
        ((duration * self.model.posture_rate).round() as usize).max(1)
    }

    /// Refuses a request on another skeleton, without A, with non-finite poses or a bad
    /// frame time; returns A.
    fn check<'r>(&self, request: &'r TweenRequest) -> Result<&'r Pose> {
        let joints = self.model.joints.len();
        check_same_skeleton(request.skeleton, &self.model.skeleton)?;
        let Some(a) = request.context.last() else {
            return Err(TweenError::InvalidParameter("no frame A given".into()));
        };
        let b = request.target;
        for pose in request.context.iter().chain([b]) {
            if pose.rotations.len() != joints || !pose.is_finite() {
                return Err(TweenError::SkeletonMismatch(
                    "a pose has missing or non-finite values".into(),
                ));
            }
        }
        if !(request.frame_time > 0.0 && request.frame_time.is_finite()) {
            return Err(TweenError::InvalidParameter(
                "frame time must be positive".into(),
            ));
        }
        Ok(a)
    }

    /// The poses of [`Tweener::tween`] alone. When the searched paths are weighted 0
    /// (fixed length, not sampled: the default, and every boundary smoothing) the
    /// frames are the velocity-aware curve from A to B whatever the paths, so the search
    /// is skipped; the frames are the same.
    pub fn poses(&self, request: &TweenRequest) -> Result<Vec<Pose>> {
        let residual = if request.sample_seed.is_some() {
            self.options.sample_residual_weight
        } else {
            self.options.residual_weight
        };
        let Some(frames) = request.frames.filter(|_| residual == 0.0) else {
            return Ok(self.tween(request)?.poses);
        };
        let a = self.check(request)?;
        let b = request.target;
        let paths: Vec<Vec<usize>> = (0..self.model.joints.len())
            .map(|j| {
                vec![
                    self.state_of(j, a.rotations[j]),
                    self.state_of(j, b.rotations[j]),
                ]
            })
            .collect();
        Ok(self.reconstruct(request, &paths, frames, 0.0))
    }

    /// Tweens between the request's A (the context's last frame) and B.
    pub fn tween(&self, request: &TweenRequest) -> Result<Tween> {
        let joints = self.model.joints.len();
        let a = self.check(request)?;
        let b = request.target;
        let starts: Vec<usize> = (0..joints)
            .map(|j| self.state_of(j, a.rotations[j]))
            .collect();
        let goals: Vec<usize> = (0..joints)
            .map(|j| self.state_of(j, b.rotations[j]))
            .collect();
        let frames = match request.frames {
            Some(n) => n,
            None => self.choose_frames(a, b, &starts, &goals, request.frame_time),
        };
        let steps = self.steps_for(frames, request.frame_time);
        let mut rng = request.sample_seed.map(ChaCha8Rng::seed_from_u64);
        let (paths, cost) = self.search(&starts, &goals, steps, self.options.sweeps, rng.as_mut());
        let residual = if request.sample_seed.is_some() {
            self.options.sample_residual_weight
        } else {
            self.options.residual_weight
        };
        let poses = self.reconstruct(request, &paths, frames, residual);
        let joint_paths = paths
            .iter()
            .enumerate()
            .map(|(j, path)| {
                let [transition_cost, network_cost] = self.path_costs(j, path, goals[j], &paths);
                JointPath {
                    name: self.model.joints[j].name.clone(),
                    states: path.clone(),
                    transition_cost,
                    network_cost,
                }
            })
            .collect();
        Ok(Tween {
            poses,
            steps,
            paths: joint_paths,
            cost,
        })
    }

    /// The free length: the frame count minimising the duration prior's cost plus the
    /// search cost per joint.
    fn choose_frames(
        &self,
        a: &Pose,
        b: &Pose,
        starts: &[usize],
        goals: &[usize],
        frame_time: f64,
    ) -> usize {
        let distance = pose_distance(&a.rotations, &b.rotations);
        let prior = &self.model.duration;
        let expected = prior.expected_s(distance);
        let lowest = ((0.5 * expected / frame_time).floor() as usize).saturating_sub(1);
        let highest = ((2.0 * expected / frame_time).ceil() as usize).max(lowest + 1);
        let mut search_cost: std::collections::BTreeMap<usize, f64> = Default::default();
        let joints = self.model.joints.len() as f64;
        let mut best = (f64::INFINITY, lowest);
        for frames in lowest..=highest {
            let steps = self.steps_for(frames, frame_time);
            let cost = *search_cost
                .entry(steps)
                .or_insert_with(|| self.search(starts, goals, steps, 0, None).1);
            let duration = (frames + 1) as f64 * frame_time;
            let score =
                prior.cost(distance, duration) + self.options.duration_cost_weight * cost / joints;
            if score < best.0 {
                best = (score, frames);
            }
        }
        best.1
    }

    /// Frames from paths: a velocity-aware interpolation from A to B, plus the searched
    /// path's offset from the straight path between its end states, clamped to the
    /// corpus's range; the first frame is A and the last B exactly.
    fn reconstruct(
        &self,
        request: &TweenRequest,
        paths: &[Vec<usize>],
        frames: usize,
        residual: f64,
    ) -> Vec<Pose> {
        let a = request
            .context
            .last()
            .cloned()
            .unwrap_or_else(|| request.target.clone());
        let b = request.target;
        let previous = request
            .context
            .len()
            .checked_sub(2)
            .map(|i| &request.context[i]);
        let ft = request.frame_time;
        let duration = (frames + 1) as f64 * ft;
        let gain = self.options.velocity_gain;
        let decay = self.options.velocity_decay.max(2);
        let shape = |u: f64| u * (1.0 - u).powi(decay);
        let mut poses = Vec::with_capacity(frames + 2);
        poses.push(a.clone());
        let root_velocity =
            previous.map_or(DVec3::ZERO, |p| (a.root_position - p.root_position) / ft) * gain;
        let joint_data: Vec<(DQuat, DVec3, DVec3, Vec<DVec3>)> = (0..a.rotations.len())
            .map(|j| {
                let qa = a.rotations[j];
                let qb = align_to(b.rotations[j], qa);
                let chord = log_map(qa.inverse() * qb);
                let omega = previous
                    .map_or(DVec3::ZERO, |p| context_rate(j, p.rotations[j], qa) / ft)
                    * gain;
                let path = &paths[j];
                let reps: Vec<DQuat> = path
                    .iter()
                    .map(|&s| self.model.joints[j].states[s].representative)
                    .collect();
                let steps = reps.len().saturating_sub(1).max(1);
                let offsets: Vec<DVec3> = reps
                    .iter()
                    .enumerate()
                    .map(|(k, &rep)| {
                        let straight =
                            slerp(reps[0], reps[reps.len() - 1], k as f64 / steps as f64);
                        log_map(straight.inverse() * align_to(rep, straight))
                    })
                    .collect();
                (qa, chord, omega, offsets)
            })
            .collect();
        for i in 1..=frames {
            let u = i as f64 / (frames + 1) as f64;
            let mut pose = a.clone();
            let root_chord = b.root_position - a.root_position;
            pose.root_position = a.root_position
                + root_chord * u
                + (root_velocity * duration - root_chord) * shape(u);
            for (j, (qa, chord, omega, offsets)) in joint_data.iter().enumerate() {
                let tangent = *chord * u + (*omega * duration - *chord) * shape(u);
                let base = *qa * exp_map(tangent);
                let offset = catmull_rom(offsets, u) * residual;
                let q = (base * exp_map(offset)).normalize();
                pose.rotations[j] = self.clamp_to_range(j, q, a.rotations[j], b.rotations[j]);
            }
            for (t, (ta, tb)) in pose
                .translations
                .iter_mut()
                .zip(a.translations.iter().zip(&b.translations))
            {
                *t = ta.lerp(*tb, u);
            }
            poses.push(pose);
        }
        poses.push(b.clone());
        poses
    }

    /// Clamps a rotation's grid coordinates into the corpus's range for the joint,
    /// widened to include A's and B's ([`range_bounds`]).
    fn clamp_to_range(&self, joint: usize, q: DQuat, qa: DQuat, qb: DQuat) -> DQuat {
        let model = &self.model.joints[joint];
        let bounds = range_bounds(joint, model.range_min, model.range_max, qa, qb);
        clamp_joint(joint, q, bounds)
    }

    /// Whether a pose's rotations are all within the corpus's range (widened by A and B).
    pub fn within_range(&self, pose: &Pose, a: &Pose, b: &Pose, tolerance: f64) -> bool {
        (0..self.model.joints.len()).all(|j| {
            let model = &self.model.joints[j];
            let v = log_map(Model::searched_rotation(j, pose.rotations[j]));
            let va = log_map(Model::searched_rotation(j, a.rotations[j]));
            let vb = log_map(Model::searched_rotation(j, b.rotations[j]));
            let lo = model.range_min.min(va).min(vb) - DVec3::splat(tolerance);
            let hi = model.range_max.max(va).max(vb) + DVec3::splat(tolerance);
            v.cmpge(lo).all() && v.cmple(hi).all()
        })
    }
}

/// A C1 cardinal (Catmull-Rom) spline through evenly spaced values, at u in [0, 1].
fn catmull_rom(values: &[DVec3], u: f64) -> DVec3 {
    let n = values.len();
    if n < 2 {
        return values.first().copied().unwrap_or(DVec3::ZERO);
    }
    let segments = (n - 1) as f64;
    let x = (u.clamp(0.0, 1.0) * segments).min(segments - 1e-12);
    let k = x.floor() as usize;
    let s = x - k as f64;
    let tangent = |i: usize| -> DVec3 {
        if i == 0 {
            values[1] - values[0]
        } else if i == n - 1 {
            values[n - 1] - values[n - 2]
        } else {
            (values[i + 1] - values[i - 1]) * 0.5
        }
    };
    let (p0, p1, m0, m1) = (values[k], values[k + 1], tangent(k), tangent(k + 1));
    let s2 = s * s;
    let s3 = s2 * s;
    p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + m0 * (s3 - 2.0 * s2 + s)
        + p1 * (-2.0 * s3 + 3.0 * s2)
        + m1 * (s3 - s2)
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct OrderedCost(f64);
impl Eq for OrderedCost {}
impl PartialOrd for OrderedCost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrderedCost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// One joint's search on the time-expanded graph (state, step).
pub struct JointProblem<'a> {
    moves: &'a [Vec<(u32, f64)>],
    jump: Vec<f64>,
    pub goal: usize,
    pub start: usize,
    pub steps: usize,
    unary: Vec<Vec<f64>>,
    distance: Vec<f64>,
    min_move: f64,
    suffix: Vec<f64>,
}

impl SearchSpace for JointProblem<'_> {
    type State = (u32, u32);
    fn successors(&self, &(state, step): &(u32, u32), out: &mut Vec<((u32, u32), f64)>) {
        let step = step as usize;
        if step >= self.steps {
            return;
        }
        let next = step + 1;
        let last = next == self.steps;
        let mut reaches_goal = f64::INFINITY;
        for &(to, cost) in &self.moves[state as usize] {
            if to as usize == self.goal {
                reaches_goal = reaches_goal.min(cost);
            } else if !last {
                out.push(((to, next as u32), cost + self.unary[next][to as usize]));
            }
        }
        let to_goal = reaches_goal.min(self.jump[state as usize]);
        out.push((
            (self.goal as u32, next as u32),
            to_goal + self.unary[next][self.goal],
        ));
    }
    fn heuristic(&self, &(state, step): &(u32, u32)) -> f64 {
        let step = step as usize;
        if step >= self.steps {
            return 0.0;
        }
        let remaining = (self.steps - step) as f64;
        self.distance[state as usize].max(remaining * self.min_move) + self.suffix[step + 1]
    }
    fn is_goal(&self, &(state, step): &(u32, u32)) -> bool {
        step as usize == self.steps && state as usize == self.goal
    }
}

impl JointProblem<'_> {
    /// SMA* with the node limit; plain A* (then the jump) if the limit could not hold a path.
    pub fn solve(&self, node_limit: usize) -> Vec<usize> {
        let start = (self.start as u32, 0);
        let found: Option<Found<(u32, u32)>> =
            sma_star(self, start, node_limit).or_else(|| astar(self, start));
        match found {
            Some(found) => found.path.iter().map(|s| s.0 as usize).collect(),
            None => {
                let mut path = vec![self.start];
                path.extend(std::iter::repeat_n(self.goal, self.steps));
                path
            }
        }
    }

    /// The exact optimum by dynamic programming (for checking the searches).
    pub fn optimum(&self) -> f64 {
        let n = self.moves.len();
        let mut best = vec![f64::INFINITY; n];
        best[self.start] = 0.0;
        let mut out = Vec::new();
        for step in 0..self.steps {
            let mut next = vec![f64::INFINITY; n];
            for (state, &g) in best.iter().enumerate() {
                if !g.is_finite() {
                    continue;
                }
                out.clear();
                self.successors(&(state as u32, step as u32), &mut out);
                for &((to, _), cost) in &out {
                    next[to as usize] = next[to as usize].min(g + cost);
                }
            }
            best = next;
        }
        best[self.goal]
    }

    /// Draws a path with probability proportional to exp(-cost / temperature)
    /// (forward filtering, backward sampling on the time-expanded graph).
    pub fn sample(&self, rng: &mut ChaCha8Rng, temperature: f64) -> Vec<usize> {
        let n = self.moves.len();
        let tau = temperature.max(1e-6);
        // log_future[t][s]: log of the summed weight of completions from (s, t).
        let mut log_future = vec![vec![f64::NEG_INFINITY; n]; self.steps + 1];
        log_future[self.steps][self.goal] = 0.0;
        let mut out = Vec::new();
        for step in (0..self.steps).rev() {
            for state in 0..n {
                out.clear();
                self.successors(&(state as u32, step as u32), &mut out);
                let terms: Vec<f64> = out
                    .iter()
                    .map(|&((to, t), cost)| -cost / tau + log_future[t as usize][to as usize])
                    .collect();
                log_future[step][state] = log_sum_exp(&terms);
            }
        }
        let mut path = vec![self.start];
        let mut state = self.start;
        for step in 0..self.steps {
            out.clear();
            self.successors(&(state as u32, step as u32), &mut out);
            let weights: Vec<f64> = out
                .iter()
                .map(|&((to, t), cost)| -cost / tau + log_future[t as usize][to as usize])
                .collect();
            let top = weights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let probabilities: Vec<f64> = weights.iter().map(|w| (w - top).exp()).collect();
            let choice = draw_weighted(rng, &probabilities);
            state = out[choice].0 .0 as usize;
            path.push(state);
        }
        path
    }
}

fn log_sum_exp(terms: &[f64]) -> f64 {
    let top = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return f64::NEG_INFINITY;
    }
    top + terms.iter().map(|t| (t - top).exp()).sum::<f64>().ln()
}

/// An index drawn with probability in proportion to `weights` (not negative, not all
/// zero); the last where rounding leaves the draw beyond them all.
pub(crate) fn draw_weighted<R: Rng + ?Sized>(rng: &mut R, weights: &[f64]) -> usize {
    let mut draw = rng.gen::<f64>() * weights.iter().sum::<f64>();
    for (i, w) in weights.iter().enumerate() {
        if draw < *w {
            return i;
        }
        draw -= w;
    }
    weights.len() - 1
}

/// Refuses a clip on `clip`'s skeleton for a model on `model`'s unless their joints and
/// parents are the same, saying how they differ ([`skeleton_difference`]).
pub(crate) fn check_same_skeleton(
    clip: &choreo_motion::Skeleton,
    model: &choreo_motion::Skeleton,
) -> Result<()> {
    if clip.same_topology(model) {
        Ok(())
    } else {
        Err(TweenError::SkeletonMismatch(skeleton_difference(
            clip, model,
        )))
    }
}

/// Why a clip's skeleton is not the model's, in words: the joint counts and the
/// joints only one of them has (both are usually on the main joints already, so the
/// advice is about the skeletons they came from).
pub(crate) fn skeleton_difference(
    clip: &choreo_motion::Skeleton,
    model: &choreo_motion::Skeleton,
) -> String {
    let names = |s: &choreo_motion::Skeleton| -> Vec<String> {
        s.joints().iter().map(|j| j.name.clone()).collect()
    };
    let (ours, theirs) = (names(clip), names(model));
    let only = |a: &[String], b: &[String]| -> Vec<String> {
        a.iter().filter(|n| !b.contains(n)).cloned().collect()
    };
    let (clip_only, model_only) = (only(&ours, &theirs), only(&theirs, &ours));
    let mut text = format!(
        "the clip's {} joints are not the model's {}",
        ours.len(),
        theirs.len()
    );
    if !model_only.is_empty() {
        text.push_str(&format!("; the clip lacks {}", model_only.join(", ")));
    }
    if !clip_only.is_empty() {
        text.push_str(&format!("; the model lacks {}", clip_only.join(", ")));
    }
    if clip_only.is_empty() && model_only.is_empty() {
        text.push_str("; the same joints hang from other parents");
    }
    let main = |names: &[String]| {
        names.iter().all(|n| {
            choreo_motion::MAIN_JOINTS
                .iter()
                .any(|m| m.name == n.as_str())
        })
    };
    if main(&ours) && main(&theirs) {
        text.push_str(" (both are on the main joints: learn the model from clips with the same joints, or smooth clips of the skeleton it was learned from)");
    } else {
        text.push_str(" (reduce both to the main joints)");
    }
    text
}
