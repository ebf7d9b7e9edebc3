//! A joint's transition graph pruned so that its structure can be read: the most
//! visited states and the likelier transitions between them.

use crate::model::JointModel;

/// What of a joint's graph to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pruning {
    /// Keep at most this many states, the most visited (ties to the lower number).
    pub max_states: usize,
    /// Drop transitions less likely than this.
    pub min_probability: f64,
    /// Keep transitions from a state to itself.
    pub self_loops: bool,
}

/// A pruned graph: kept states in the model's numbering, ascending, and transitions
/// between them by position in [`states`](Self::states).
#[derive(Debug, Clone, PartialEq)]
pub struct PrunedGraph {
    pub states: Vec<usize>,
    /// `(from, to, probability)`, positions in `states`.
    pub transitions: Vec<(usize, usize, f64)>,
    /// Transitions between kept states dropped for being below `min_probability`.
    pub weak: usize,
}

impl PrunedGraph {
    /// The kept states of `joint` (whose graph this is) as a figure draws them: each
    /// state's number, its point on the log map (radians) and its visits.
    pub fn kept_states<'a>(
        &'a self,
        joint: &'a JointModel,
    ) -> impl Iterator<Item = (usize, [f64; 3], f64)> + 'a {
        self.states.iter().map(|&s| {
            let state = &joint.states[s];
            (s, state.coordinates.to_array(), f64::from(state.count))
        })
    }
}

impl JointModel {
    /// The joint's graph pruned as `pruning` says.
    pub fn pruned_graph(&self, pruning: &Pruning) -> PrunedGraph {
        let mut states: Vec<usize> = (0..self.states.len()).collect();
        states.sort_by(|&a, &b| {
            self.states[b]
                .count
                .cmp(&self.states[a].count)
                .then(a.cmp(&b))
        });
        states.truncate(pruning.max_states);
        states.sort_unstable();
        let position_of = |state: usize| states.binary_search(&state).ok();
        let mut transitions = Vec::new();
        let mut weak = 0;
        for (from, outgoing) in self.edges.iter().enumerate() {
            let Some(a) = position_of(from) else { continue };
            for edge in outgoing {
                let Some(b) = position_of(edge.to as usize) else {
                    continue;
                };
                if a == b && !pruning.self_loops {
                    continue;
                }
                let probability = (-edge.cost).exp().clamp(0.0, 1.0);
                if probability < pruning.min_probability {
                    weak += 1;
                    continue;
                }
                transitions.push((a, b, probability));
            }
        }
        PrunedGraph {
            states,
            transitions,
            weak,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::{learn, LearnOptions};
    use choreo_motion::synthetic::dance_clip;

    #[test]
    fn keeps_the_most_visited_states_and_the_likely_transitions_between_them() {
        let corpus: Vec<_> = (0..2).map(|v| dance_clip(v, 300, 30.0)).collect();
        let model = learn(&corpus, &LearnOptions::default()).unwrap();
        let joint = model.joints.iter().max_by_key(|j| j.states.len()).unwrap();
        assert!(joint.states.len() > 4);
        let pruning = Pruning {
            max_states: 4,
            min_probability: 0.05,
            self_loops: false,
        };
        let graph = joint.pruned_graph(&pruning);
        assert_eq!(graph.states.len(), 4);
        assert!(graph.states.windows(2).all(|w| w[0] < w[1]));
        let least_kept = graph.states.iter().map(|&s| joint.states[s].count).min();
        let most_dropped = (0..joint.states.len())
            .filter(|s| !graph.states.contains(s))
            .map(|s| joint.states[s].count)
            .max();
        assert!(least_kept >= most_dropped);
        assert!(graph
            .transitions
            .iter()
            .all(|&(a, b, p)| a != b && a < 4 && b < 4 && p >= 0.05));
        let with_loops = joint.pruned_graph(&Pruning {
            self_loops: true,
            min_probability: 0.0,
            ..pruning
        });
        assert!(with_loops.transitions.iter().any(|&(a, b, _)| a == b));
        assert_eq!(with_loops.weak, 0);
    }
}
