//! Mappings from a variation's state to a source unit, over the labelled reference
//! states (unit `i` labels reference sample `i`).
//!
//! Ties (equal distances to several labelled states, or repeated labelled states, as
//! when a trajectory settles on a fixed point) are broken the same way by every
//! mapping: among the tied units, the one that continues the run (`previous + 1`,
//! unit 0 at the first position) if it is tied, else the lowest unit index. So a
//! variation from the reference's own initial condition replays the source exactly.

use crate::error::{ChaosError, Result};
use crate::system::StateAxis;
use kiddo::{Eytzinger, FlatVec, KdTree, SquaredEuclidean};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How a variation's sample picks a source unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Mapping {
    /// The nearest labelled reference state in 3-D (Bradley and Stuart 1998): the
    /// sample's Voronoi cell.
    #[default]
    Nearest,
    /// Dabby (1996): the unit with the smallest `x_i >= x'`, or the largest `x_i` when
    /// `x'` is above them all.
    Dabby,
    /// The unit with the nearest `x_i`.
    NearestX,
}

impl Mapping {
    /// The names [`Mapping::from_name`] accepts.
    pub const NAMES: &'static str = "nearest, dabby, nearest-x";
    /// Every mapping.
    pub const ALL: [Mapping; 3] = [Mapping::Nearest, Mapping::Dabby, Mapping::NearestX];

    pub fn from_name(name: &str) -> Result<Mapping> {
        match name {
            "nearest" => Ok(Mapping::Nearest),
            "dabby" => Ok(Mapping::Dabby),
            "nearest-x" => Ok(Mapping::NearestX),
            _ => Err(ChaosError::UnknownName {
                what: "mapping",
                got: name.to_string(),
                expected: Self::NAMES,
            }),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Mapping::Nearest => "nearest",
            Mapping::Dabby => "dabby",
            Mapping::NearestX => "nearest-x",
        }
    }
}

impl std::str::FromStr for Mapping {
    type Err = ChaosError;
    fn from_str(name: &str) -> Result<Mapping> {
        Mapping::from_name(name)
    }
}

impl std::fmt::Display for Mapping {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Unit indices grouped by equal key: `members[starts[g]..starts[g + 1]]` are group
/// `g`'s units, ascending.
#[derive(Debug, Clone)]
struct Groups {
    starts: Vec<usize>,
    members: Vec<usize>,
}

impl Groups {
    fn units(&self, group: usize) -> &[usize] {
        &self.members[self.starts[group]..self.starts[group + 1]]
    }
}

/// The tie rule: `preferred` if it is among `candidates` (ascending), else the lowest.
fn break_tie(candidates: &[usize], preferred: usize) -> usize {
    if candidates.binary_search(&preferred).is_ok() {
        preferred
    } else {
        candidates[0]
    }
}

/// kiddo's immutable k-d tree, built once from a slice, with flat leaves of 32 points:
/// on trajectory data its nearest searches were faster than those of the
/// `ImmutableKdTree` alias (whose leaves are arenas) in a probe (docs/benchmarks.md).
type StateTree = KdTree<f64, u32, Eytzinger, FlatVec<f64, u32, 3, 32>, 3, 32>;

/// A mapping prepared over the labelled reference states.
pub struct Picker {
    mapping: Mapping,
    index: Index,
}

enum Index {
    /// Distinct labelled states in a k-d tree; group `g` holds the units at point `g`.
    Tree { tree: StateTree, groups: Groups },
    /// Distinct x values ascending; group `g` holds the units with `xs[g]`.
    SortedX { xs: Vec<f64>, groups: Groups },
}

/// `-0.0` and `0.0` are the same point.
fn canonical(value: f64) -> f64 {
    value + 0.0
}

impl Picker {
    /// Prepares `mapping` over `labels` (unit `i` labels `labels[i]`). The labels must be
    /// finite and there must be at least one.
    pub fn new(mapping: Mapping, labels: &[[f64; 3]]) -> Result<Picker> {
        if labels.is_empty() {
            return Err(ChaosError::EmptySource("no units to label".into()));
        }
        if labels.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ChaosError::NotFinite {
                what: "a labelled reference state".into(),
                value: f64::NAN,
            });
        }
        let index = match mapping {
            Mapping::Nearest => {
                // Sort by exact bits (then unit) and keep one point per distinct state.
                let mut keyed: Vec<([u64; 3], usize)> = labels
                    .iter()
                    .enumerate()
                    .map(|(unit, label)| (label.map(|v| canonical(v).to_bits()), unit))
                    .collect();
                keyed.par_sort_unstable();
                let mut points = Vec::new();
                let mut starts = Vec::new();
                for (position, (key, _)) in keyed.iter().enumerate() {
                    if position == 0 || keyed[position - 1].0 != *key {
                        points.push(key.map(f64::from_bits));
                        starts.push(position);
                    }
                }
                starts.push(keyed.len());
                let groups = Groups {
                    starts,
                    members: keyed.into_iter().map(|(_, unit)| unit).collect(),
                };
                let tree = StateTree::new_from_slice(&points)
                    .map_err(|e| ChaosError::Tree(e.to_string()))?;
                Index::Tree { tree, groups }
            }
            Mapping::Dabby | Mapping::NearestX => {
                let (firsts, groups) = group_by(labels.len(), |a, b| {
                    canonical(StateAxis::X.of(&labels[a]))
                        .total_cmp(&canonical(StateAxis::X.of(&labels[b])))
                });
                let xs = firsts
                    .iter()
                    .map(|&i| canonical(StateAxis::X.of(&labels[i])))
                    .collect();
                Index::SortedX { xs, groups }
            }
        };
        Ok(Picker { mapping, index })
    }

    pub fn mapping(&self) -> Mapping {
        self.mapping
    }

    /// The source unit of each sample, in order (ties favour continuing the run).
    /// The searches run in parallel; the tie rule, which looks at the previous
    /// choice, runs after them in order, so the result does not depend on threads.
    pub fn pick(&self, samples: &[[f64; 3]]) -> Vec<usize> {
        let mut chosen = Vec::with_capacity(samples.len());
        let mut preferred = 0;
        match &self.index {
            Index::Tree { tree, groups } => {
                let nearest: Vec<u32> = samples
                    .par_iter()
                    .with_min_len(1024)
                    .map(|sample| Self::nearest_point(tree, sample))
                    .collect();
                for point in nearest {
                    let unit = break_tie(groups.units(point as usize), preferred);
                    chosen.push(unit);
                    preferred = unit + 1;
                }
            }
            Index::SortedX { .. } => {
                for sample in samples {
                    let unit = self.pick_one(sample, preferred);
                    chosen.push(unit);
                    preferred = unit + 1;
                }
            }
        }
        chosen
    }

    /// The distinct labelled point nearest `sample`.
    fn nearest_point(tree: &StateTree, sample: &[f64; 3]) -> u32 {
        tree.query(&sample.map(canonical))
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute()
            .item
    }

    /// The unit for one sample; `preferred` wins a tie it is part of.
    pub fn pick_one(&self, sample: &[f64; 3], preferred: usize) -> usize {
        match &self.index {
            Index::Tree { tree, groups } => break_tie(
                groups.units(Self::nearest_point(tree, sample) as usize),
                preferred,
            ),
            Index::SortedX { xs, groups } => {
                let x = canonical(StateAxis::X.of(sample));
                let ceiling = xs.partition_point(|&v| v < x);
                let group = match self.mapping {
                    Mapping::Dabby => ceiling.min(xs.len() - 1),
                    _ => {
                        if ceiling == xs.len() {
                            xs.len() - 1
                        } else if ceiling == 0 {
                            0
                        } else {
                            let above = xs[ceiling] - x;
                            let below = x - xs[ceiling - 1];
                            if below < above {
                                ceiling - 1
                            } else if above < below {
                                ceiling
                            } else {
                                // Equidistant: both groups are tied.
                                let mut both: Vec<usize> = groups
                                    .units(ceiling - 1)
                                    .iter()
                                    .chain(groups.units(ceiling))
                                    .copied()
                                    .collect();
                                both.sort_unstable();
                                return break_tie(&both, preferred);
                            }
                        }
                    }
                };
                break_tie(groups.units(group), preferred)
            }
        }
    }
}

/// Sorts `0..count` by `compare` (then by index) and groups runs that compare equal.
/// Returns the first unit of each group and the groups.
fn group_by(
    count: usize,
    compare: impl Fn(usize, usize) -> std::cmp::Ordering,
) -> (Vec<usize>, Groups) {
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&a, &b| compare(a, b).then(a.cmp(&b)));
    let mut firsts = Vec::new();
    let mut starts = Vec::new();
    for (position, &unit) in order.iter().enumerate() {
        if position == 0 || compare(order[position - 1], unit) != std::cmp::Ordering::Equal {
            firsts.push(unit);
            starts.push(position);
        }
    }
    starts.push(order.len());
    (
        firsts,
        Groups {
            starts,
            members: order,
        },
    )
}

/// The nearest labelled state by exhaustive search (for tests and checks): the lowest
/// unit among the nearest, and its squared distance.
pub fn nearest_brute_force(labels: &[[f64; 3]], sample: &[f64; 3]) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (unit, label) in labels.iter().enumerate() {
        let d: f64 = (0..3).map(|a| (label[a] - sample[a]).powi(2)).sum();
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((unit, d));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels_on_x(xs: &[f64]) -> Vec<[f64; 3]> {
        xs.iter().map(|&x| [x, 0.0, 0.0]).collect()
    }

    #[test]
    fn dabby_takes_the_ceiling_or_the_largest() {
        let labels = labels_on_x(&[3.0, 1.0, 2.0]);
        let picker = Picker::new(Mapping::Dabby, &labels).unwrap();
        assert_eq!(picker.pick_one(&[1.5, 9.0, 9.0], 0), 2);
        assert_eq!(picker.pick_one(&[2.0, 0.0, 0.0], 0), 2);
        assert_eq!(picker.pick_one(&[0.0, 0.0, 0.0], 0), 1);
        assert_eq!(picker.pick_one(&[3.5, 0.0, 0.0], 0), 0);
    }

    #[test]
    fn nearest_x_takes_the_nearest_x() {
        let labels = labels_on_x(&[3.0, 1.0, 2.0]);
        let picker = Picker::new(Mapping::NearestX, &labels).unwrap();
        assert_eq!(picker.pick_one(&[1.4, 9.0, 9.0], 0), 1);
        assert_eq!(picker.pick_one(&[1.6, 0.0, 0.0], 0), 2);
        assert_eq!(picker.pick_one(&[-5.0, 0.0, 0.0], 0), 1);
        assert_eq!(picker.pick_one(&[7.0, 0.0, 0.0], 0), 0);
        // Halfway between 1 and 2: a tie, won by the preferred unit, else the lowest.
        assert_eq!(picker.pick_one(&[1.5, 0.0, 0.0], 2), 2);
        assert_eq!(picker.pick_one(&[1.5, 0.0, 0.0], 0), 1);
    }

    #[test]
    fn repeated_labels_favour_continuing_the_run() {
        // A trajectory stuck on a fixed point labels several units with one state.
        let labels = vec![
            [0.0, 0.0, 0.0],
            [5.0, 5.0, 5.0],
            [5.0, 5.0, 5.0],
            [-0.0, 0.0, 0.0],
        ];
        for mapping in Mapping::ALL {
            let picker = Picker::new(mapping, &labels).unwrap();
            assert_eq!(picker.pick(&labels), vec![0, 1, 2, 3], "{mapping:?}");
            assert_eq!(picker.pick_one(&[5.0, 5.0, 5.0], 7), 1, "{mapping:?}");
        }
    }

    #[test]
    fn empty_labels_are_an_error() {
        assert!(matches!(
            Picker::new(Mapping::Nearest, &[]),
            Err(ChaosError::EmptySource(_))
        ));
    }

    #[test]
    fn nearest_agrees_with_brute_force_on_ten_thousand_random_queries() {
        use crate::integrate::{sample_trajectory, Sampling};
        use crate::system::Lorenz;
        use rand::{Rng, SeedableRng};
        let sampling = Sampling {
            stride: 2,
            ..Sampling::default()
        };
        let labels =
            sample_trajectory(&Lorenz::default(), [1.0, 1.0, 1.0], &sampling, 5000).unwrap();
        let picker = Picker::new(Mapping::Nearest, &labels).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut agreed = 0;
        for q in 0..10_000 {
            let query = if q % 2 == 0 {
                // Anywhere in and around the attractor's box.
                [
                    rng.gen_range(-30.0..30.0),
                    rng.gen_range(-35.0..35.0),
                    rng.gen_range(-5.0..60.0),
                ]
            } else {
                // Close to a labelled state: the hard case between near neighbours.
                let near = labels[rng.gen_range(0..labels.len())];
                near.map(|v| v + rng.gen_range(-0.5..0.5))
            };
            let unit = picker.pick_one(&query, usize::MAX);
            let (best, best_distance) = nearest_brute_force(&labels, &query).unwrap();
            let distance: f64 = (0..3).map(|a| (labels[unit][a] - query[a]).powi(2)).sum();
            assert!(
                distance <= best_distance * (1.0 + 1e-12),
                "query {query:?}: {unit} vs {best}"
            );
            agreed += usize::from(unit == best);
        }
        assert_eq!(agreed, 10_000);
    }

    #[test]
    fn nearest_on_a_grid_with_duplicates_and_ties_finds_a_nearest() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let labels: Vec<[f64; 3]> = (0..2000)
            .map(|_| [0; 3].map(|_: i32| f64::from(rng.gen_range(-5..=5))))
            .collect();
        let picker = Picker::new(Mapping::Nearest, &labels).unwrap();
        for _ in 0..10_000 {
            let query = [0; 3].map(|_: i32| f64::from(rng.gen_range(-14..=14)) * 0.5);
            let unit = picker.pick_one(&query, 0);
            let (best, best_distance) = nearest_brute_force(&labels, &query).unwrap();
            let distance: f64 = (0..3).map(|a| (labels[unit][a] - query[a]).powi(2)).sum();
            assert_eq!(distance, best_distance, "query {query:?}: {unit} vs {best}");
            // Among repeated labels, the lowest unit (the preferred 0 is one unit only).
            let lowest_same = labels.iter().position(|l| *l == labels[unit]).unwrap();
            assert!(unit == lowest_same || unit == 0);
        }
    }
}
