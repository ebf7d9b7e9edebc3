//! The learned model: per-joint quantizers and transition graphs, the body's Bayesian
//! network, the duration prior and the corpus's ranges and per-frame change.

use crate::error::{Result, TweenError};
use choreo_motion::quat::{align_to, exp_map, log_map};
use choreo_motion::Skeleton;
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The model file format version; loading any other version is refused.
pub const FORMAT_VERSION: u32 = 1;

/// One discrete joint state: an occupied grid cell.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct State {
    /// The cell's integer coordinates on the joint's log map.
    pub cell: [i32; 3],
    /// The mean of the corpus rotations that fell in the cell (searched part: for the
    /// pelvis the heading-free tilt, for other joints the local rotation).
    pub representative: DQuat,
    /// `log_map(reference^-1 * representative)`, the point the nearest-state tree holds.
    pub coordinates: DVec3,
    /// How many corpus postures fell in the cell.
    pub count: u32,
}

/// One directed edge of a joint transition graph.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Edge {
    pub to: u32,
    /// Observed transitions from the source state to `to`.
    pub count: u32,
    /// `-ln P(to | from)` with additive smoothing.
    pub cost: f64,
}

/// A joint's quantizer and transition graph.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct JointModel {
    pub name: String,
    pub parent: Option<usize>,
    /// The corpus's mean rotation of the joint: the origin of its log-map grid.
    pub reference: DQuat,
    pub states: Vec<State>,
    /// Outgoing edges per state, sorted by target; every state has a self-loop.
    pub edges: Vec<Vec<Edge>>,
    /// `-ln` of the smoothed probability of a transition never observed, per state.
    pub unseen_cost: Vec<f64>,
    /// The corpus's range of the joint: per coordinate of `log_map(q)` (of the searched
    /// rotation, not centred, as the evaluation judges joint limits), minimum and maximum.
    pub range_min: DVec3,
    pub range_max: DVec3,
    /// 99th percentile of the joint's angular speed in the corpus (radians per second,
    /// measured between frames sampled at [`crate::learn::CHANGE_RATE`]).
    pub speed_p99: f64,
}

/// `P(child state | parent state)` for one (parent, child) pair, smoothed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ConditionalTable {
    pub parent: usize,
    pub child: usize,
    /// Per parent state: the child states seen with it and their counts, sorted.
    pub rows: Vec<Vec<(u32, u32)>>,
    /// Per parent state: the number of postures.
    pub totals: Vec<u32>,
    /// The additive smoothing constant.
    pub smoothing: f64,
    /// The number of child states (the smoothing's denominator).
    pub child_states: usize,
}

impl ConditionalTable {
    /// `-ln P(child | parent)`.
    pub fn cost(&self, parent_state: usize, child_state: usize) -> f64 {
        let row = &self.rows[parent_state];
        let count = match row.binary_search_by_key(&(child_state as u32), |e| e.0) {
            Ok(i) => row[i].1 as f64,
            Err(_) => 0.0,
        };
        let total = self.totals[parent_state] as f64;
        -((count + self.smoothing) / (total + self.smoothing * self.child_states as f64)).ln()
    }

    /// The number of stored (parent, child) entries.
    pub fn entries(&self) -> usize {
        self.rows.iter().map(Vec::len).sum()
    }
}

/// The slowest context a speed-aware duration prior reads (radians a second): a context
/// at rest reads as this.
pub const MIN_PRIOR_SPEED: f64 = 1e-3;

/// The duration prior: `ln(duration_s) ~ N(intercept + slope * ln(distance), sigma^2)`,
/// fitted on corpus posture pairs, where distance is the mean joint angle between them.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct DurationPrior {
    pub intercept: f64,
    pub slope: f64,
    pub sigma: f64,
    /// The shortest and longest duration the fit saw (seconds).
    pub min_s: f64,
    pub max_s: f64,
    /// The slope on ln(speed into A), the mean joint angle a second between the frame
    /// before A and A; 0 (and not written) for a prior on the distance alone, as
    /// `hermite`'s. Read through [`DurationPrior::at_speed`].
    #[serde(default, skip_serializing_if = "is_zero")]
    pub speed_slope: f64,
}

fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

impl DurationPrior {
    /// The prior for a transition whose context moves at `speed` (radians a second,
    /// [`DurationPrior::speed_slope`]): the speed's term folded into the intercept.
    pub fn at_speed(&self, speed: f64) -> DurationPrior {
        if self.speed_slope == 0.0 {
            return *self;
        }
        DurationPrior {
            intercept: self.intercept + self.speed_slope * speed.max(MIN_PRIOR_SPEED).ln(),
            speed_slope: 0.0,
            ..*self
        }
    }

    /// The most likely duration in seconds for a pose distance (mean joint angle, radians).
    pub fn expected_s(&self, distance: f64) -> f64 {
        (self.intercept + self.slope * distance.max(1e-4).ln())
            .exp()
            .clamp(self.min_s, self.max_s)
    }

    /// `-ln p(ln duration)` up to a constant: a normal in log-duration, whose mode is
    /// the fitted median duration (the density in seconds would favour shorter ones
    /// by a factor `exp(-sigma^2)`).
    pub fn cost(&self, distance: f64, duration_s: f64) -> f64 {
        let mean = self.intercept + self.slope * distance.max(1e-4).ln();
        let z = (duration_s.max(1e-6).ln() - mean) / self.sigma;
        0.5 * z * z
    }
}

/// Everything learned from a corpus.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Model {
    pub format_version: u32,
    /// The reduced skeleton of the corpus's first clip (names and tree of the joints).
    pub skeleton: Skeleton,
    /// Postures per second the graphs were learned at.
    pub posture_rate: f64,
    /// Grid cell size in degrees.
    pub cell_degrees: f64,
    /// Transition smoothing constant.
    pub transition_smoothing: f64,
    pub joints: Vec<JointModel>,
    /// One table per non-root joint, indexed by the child joint (`None` for the root).
    pub network: Vec<Option<ConditionalTable>>,
    pub duration: DurationPrior,
    /// 99th percentile of every joint's angular speed between frames (radians per
    /// second, all joints pooled, sampled at [`crate::learn::CHANGE_RATE`]): times a
    /// frame time, the corpus's 99th percentile of per-frame change.
    pub frame_change_p99: f64,
    /// Corpus postures and clips learned from.
    pub postures: usize,
    pub clips: usize,
}

/// Splits a pelvis rotation into heading (a rotation about the vertical Y) and tilt:
/// `q = heading * tilt`.
pub fn split_heading(q: DQuat) -> (DQuat, DQuat) {
    let q = if q.w < 0.0 { -q } else { q };
    let twist = DQuat::from_xyzw(0.0, q.y, 0.0, q.w);
    let heading = if twist.length() < 1e-9 {
        DQuat::IDENTITY
    } else {
        twist.normalize()
    };
    (heading, (heading.inverse() * q).normalize())
}

/// How far inside the corpus's range a clamp puts a joint (radians), so that the
/// round trip through the exp and log maps cannot leave it a rounding error outside.
pub const RANGE_INSET: f64 = 1e-9;

/// The log-map bounds joint `joint` of a tween from A to B is clamped into: the corpus's
/// range `lo..=hi` (inset by [`RANGE_INSET`]) widened to include A's and B's values (the
/// tween leaves an unusual A and reaches an unusual B without a jump). The root's
/// bounds are of its tilt ([`Model::searched_rotation`]).
pub fn range_bounds(joint: usize, lo: DVec3, hi: DVec3, a: DQuat, b: DQuat) -> (DVec3, DVec3) {
    let inset = ((hi - lo) * 0.5).min(DVec3::splat(RANGE_INSET));
    let va = log_map(Model::searched_rotation(joint, a));
    let vb = log_map(Model::searched_rotation(joint, b));
    ((lo + inset).min(va).min(vb), (hi - inset).max(va).max(vb))
}

/// The bounds of [`range_bounds`] that recede through a tween: A's excess over the
/// corpus's range shrinks by `rate` radians a step and B's grows at that rate only in the
/// steps before B, so the joint leaves an unusual A and reaches an unusual B no faster
/// than `rate` allows, and is inside the corpus's range everywhere else. Where A and B
/// are both beyond the same bound (a held unusual pose), the bound also moves linearly
/// from A's excess to B's. Made once per joint and tween ([`RecedingRange::new`]), read
/// per frame ([`RecedingRange::at`]).
#[derive(Debug, Clone, Copy)]
pub struct RecedingRange {
    /// The corpus's range, inset by [`RANGE_INSET`].
    lo: DVec3,
    hi: DVec3,
    /// How far A and B lie below `lo` (0 where they do not).
    below: (DVec3, DVec3),
    /// How far A and B lie above `hi`.
    above: (DVec3, DVec3),
}

impl RecedingRange {
    /// Joint `joint`'s corpus range `lo..=hi` and its rotations at A and B (the root's
    /// bounds are of its tilt, [`Model::searched_rotation`]).
    pub fn new(joint: usize, (lo, hi): (DVec3, DVec3), (a, b): (DQuat, DQuat)) -> RecedingRange {
        let inset = ((hi - lo) * 0.5).min(DVec3::splat(RANGE_INSET));
        let (lo, hi) = (lo + inset, hi - inset);
        let va = log_map(Model::searched_rotation(joint, a));
        let vb = log_map(Model::searched_rotation(joint, b));
        RecedingRange {
            lo,
            hi,
            below: ((lo - va).max(DVec3::ZERO), (lo - vb).max(DVec3::ZERO)),
            above: ((va - hi).max(DVec3::ZERO), (vb - hi).max(DVec3::ZERO)),
        }
    }

    /// The bounds at frame `k` of a tween of `last` steps (A at 0, B at `last`).
    pub fn at(&self, (k, last): (usize, usize), rate: f64) -> (DVec3, DVec3) {
        let from_a = k as f64 * rate;
        let to_b = last.saturating_sub(k) as f64 * rate;
        let u = if last == 0 {
            0.0
        } else {
            k as f64 / last as f64
        };
        let allowed = |(ea, eb): (DVec3, DVec3)| {
            let both = ea.cmpgt(DVec3::ZERO) & eb.cmpgt(DVec3::ZERO);
            let held = DVec3::select(both, ea.lerp(eb, u), DVec3::ZERO);
            held.max(ea - DVec3::splat(from_a))
                .max(eb - DVec3::splat(to_b))
                .max(DVec3::ZERO)
        };
        (self.lo - allowed(self.below), self.hi + allowed(self.above))
    }
}

/// Joint `joint`'s rotation with its log map (the root's: its tilt's, the heading kept)
/// clamped into `(lower, upper)`.
pub fn clamp_joint(joint: usize, q: DQuat, (lower, upper): (DVec3, DVec3)) -> DQuat {
    let (heading, clamped_part) = if joint == 0 {
        split_heading(q)
    } else {
        (DQuat::IDENTITY, q)
    };
    let v = log_map(clamped_part);
    let clamped = v.clamp(lower, upper);
    if clamped == v {
        return q;
    }
    align_to((heading * exp_map(clamped)).normalize(), q)
}

impl JointModel {
    /// The grid coordinates of a (searched) rotation.
    pub fn coordinates_of(&self, q: DQuat) -> DVec3 {
        log_map(self.reference.inverse() * align_to(q, self.reference))
    }
}

impl Model {
    /// The searched part of joint `joint`'s rotation (the tilt for the root).
    pub fn searched_rotation(joint: usize, q: DQuat) -> DQuat {
        if joint == 0 {
            split_heading(q).1
        } else {
            q
        }
    }

    /// Writes the model as JSON (an error only if a number is not finite).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self)
            .map_err(|e| TweenError::InvalidParameter(format!("the model cannot be written: {e}")))
    }

    /// Reads a model from JSON text; `path` names it in errors, and a motion graph's
    /// file (the default method's model) is refused as the other kind of model.
    pub fn from_json(text: &str, path: &Path) -> Result<Model> {
        let model: Model = read_versioned_json(text, path, FORMAT_VERSION).map_err(|error| {
            if crate::graph::MotionGraph::is_graph_json(text) {
                TweenError::ModelKind {
                    path: path.to_path_buf(),
                    message: "a motion graph, not a per-joint model; this needs a per-joint \
                              model (learn one with `choreo corpus learn --method hermite`)"
                        .into(),
                }
            } else if Model::is_per_joint_json(text) {
                error
            } else {
                not_a_model(text, path)
            }
        })?;
        model.validate(path)?;
        Ok(model)
    }

    /// Whether JSON text claims to be a per-joint model: it has a `format_version` and
    /// is not a motion graph (a model of another version or a damaged one included).
    pub fn is_per_joint_json(text: &str) -> bool {
        #[derive(Deserialize)]
        struct Header {
            #[serde(rename = "format_version")]
            _format_version: serde::de::IgnoredAny,
        }
        serde_json::from_str::<Header>(text).is_ok()
            && !crate::graph::MotionGraph::is_graph_json(text)
    }

    /// Reads a model file.
    pub fn load(path: &Path) -> Result<Model> {
        let text = std::fs::read_to_string(path).map_err(|source| TweenError::Io {
            path: path.to_path_buf(),
            source: choreo_motion::plain_io_error(source),
        })?;
        Model::from_json(&text, path)
    }

    /// Checks the indices inside a deserialised model so that later use cannot panic.
    fn validate(&self, path: &Path) -> Result<()> {
        let bad = |message: String| TweenError::Malformed {
            path: path.to_path_buf(),
            line: 1,
            message,
        };
        // Deserialising checked the skeleton (one root, parents first, as `Skeleton::new`
        // does), so what follows may index by its parents.
        if self.joints.is_empty() || self.joints.len() != self.skeleton.len() {
            return Err(bad("joints do not match the skeleton".into()));
        }
        if self.network.len() != self.joints.len() {
            return Err(bad("network does not match the joints".into()));
        }
        if !(self.posture_rate > 0.0 && self.cell_degrees > 0.0) {
            return Err(bad("posture rate and cell size must be positive".into()));
        }
        for (index, joint) in self.joints.iter().enumerate() {
            let states = joint.states.len();
            if states == 0 || joint.edges.len() != states || joint.unseen_cost.len() != states {
                return Err(bad(format!("joint {} has inconsistent states", joint.name)));
            }
            if joint.parent != self.skeleton.parent(index) {
                return Err(bad(format!("joint {} has the wrong parent", joint.name)));
            }
            if joint
                .edges
                .iter()
                .flatten()
                .any(|e| e.to as usize >= states)
            {
                return Err(bad(format!("joint {} has an edge to no state", joint.name)));
            }
        }
        for (child, table) in self.network.iter().enumerate() {
            match (table, self.joints[child].parent) {
                (None, None) => {}
                (Some(table), Some(parent)) => {
                    let ok = table.parent == parent
                        && table.child == child
                        && table.rows.len() == self.joints[parent].states.len()
                        && table.totals.len() == table.rows.len()
                        && table.child_states == self.joints[child].states.len()
                        && table
                            .rows
                            .iter()
                            .flatten()
                            .all(|e| (e.0 as usize) < table.child_states);
                    if !ok {
                        return Err(bad(format!("the table of joint {child} is inconsistent")));
                    }
                }
                _ => return Err(bad(format!("joint {child} has a table mismatch"))),
            }
        }
        Ok(())
    }
}

/// Why JSON text that claims to be neither kind of model is refused: it ends early, it
/// is not JSON, or it is JSON of something else (a variation map, `{}`).
pub(crate) fn not_a_model(text: &str, path: &Path) -> TweenError {
    match serde_json::from_str::<serde::de::IgnoredAny>(text) {
        Err(error) if error.is_eof() => TweenError::Truncated {
            path: path.to_path_buf(),
        },
        Err(error) => TweenError::Malformed {
            path: path.to_path_buf(),
            line: error.line(),
            message: error.to_string(),
        },
        Ok(_) => TweenError::NotAModel {
            path: path.to_path_buf(),
        },
    }
}

/// Reads a JSON file whose `format_version` must be `expected`: the version is checked
/// first, so that another version's layout is reported as such; a file cut short is
/// `Truncated`, anything else unreadable `Malformed` at its line. `path` names it.
pub(crate) fn read_versioned_json<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
    expected: u32,
) -> Result<T> {
    #[derive(Deserialize)]
    struct Header {
        format_version: u32,
    }
    match serde_json::from_str::<Header>(text) {
        Ok(header) if header.format_version != expected => {
            return Err(TweenError::Version {
                path: path.to_path_buf(),
                found: header.format_version,
                expected,
            })
        }
        Err(error) if error.is_eof() => {
            return Err(TweenError::Truncated {
                path: path.to_path_buf(),
            })
        }
        _ => {}
    }
    serde_json::from_str(text).map_err(|error| {
        if error.is_eof() {
            TweenError::Truncated {
                path: path.to_path_buf(),
            }
        } else {
            TweenError::Malformed {
                path: path.to_path_buf(),
                line: error.line(),
                message: error.to_string(),
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_widening_recedes_at_the_rate_and_a_shared_excess_is_kept() {
        let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
        let inside = DQuat::IDENTITY;
        // A bends joint 1 by 1.3 rad about X, 0.3 beyond the range; B is inside.
        let bent = exp_map(DVec3::new(1.3, 0.0, 0.0));
        let rate = 0.1;
        let upper_x = |a: DQuat, b: DQuat, k: usize| {
            RecedingRange::new(1, (lo, hi), (a, b))
                .at((k, 10), rate)
                .1
                .x
        };
        assert!(
            (upper_x(bent, inside, 0) - 1.3).abs() < 1e-9,
            "A itself is allowed"
        );
        assert!(
            (upper_x(bent, inside, 1) - 1.2).abs() < 1e-9,
            "0.1 a step back in"
        );
        assert!((upper_x(bent, inside, 4) - (1.0 - RANGE_INSET)).abs() < 1e-12);
        assert!((upper_x(bent, inside, 9) - (1.0 - RANGE_INSET)).abs() < 1e-12);
        // Reaching an unusual B: inside until 3 steps before it, then out by 0.1 a step.
        assert!((upper_x(inside, bent, 6) - (1.0 - RANGE_INSET)).abs() < 1e-12);
        assert!((upper_x(inside, bent, 8) - 1.1).abs() < 1e-9);
        assert!(
            (upper_x(inside, bent, 10) - 1.3).abs() < 1e-9,
            "B itself is allowed"
        );
        // A held unusual pose (A and B both beyond): the bound moves from A's to B's.
        let further = exp_map(DVec3::new(1.5, 0.0, 0.0));
        assert!((upper_x(bent, further, 5) - 1.4).abs() < 1e-9);
        assert!((upper_x(bent, further, 2) - 1.34).abs() < 1e-9);
        // The other side and components stay the corpus's range, inset.
        let (lower, upper) = RecedingRange::new(1, (lo, hi), (bent, inside)).at((5, 10), rate);
        assert_eq!(lower, lo + DVec3::splat(RANGE_INSET));
        assert_eq!(upper.y, 1.0 - RANGE_INSET);
        // With no rate (a corpus that never moves) it is the constant widening.
        let constant = range_bounds(1, lo, hi, bent, inside);
        let receding = RecedingRange::new(1, (lo, hi), (bent, inside));
        assert_eq!(receding.at((5, 10), 0.0), constant);
    }
}
