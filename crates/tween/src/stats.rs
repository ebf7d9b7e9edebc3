//! Figures of a model's graphs: states, edges, strongly connected components, degrees,
//! conditional table sizes.

use crate::model::Model;
use serde::Serialize;

/// One joint's figures.
#[derive(Debug, Clone, Serialize)]
pub struct JointStats {
    pub name: String,
    pub states: usize,
    /// Observed edges, self-loops included.
    pub edges: usize,
    /// Sizes of the strongly connected components over observed edges, largest first.
    pub components: Vec<usize>,
    pub mean_out_degree: f64,
    /// The conditional table P(this | parent): parent states x own states, and the
    /// entries seen in the corpus (`None` for the root).
    pub table: Option<TableStats>,
}

#[derive(Debug, Clone, Serialize)]
pub struct TableStats {
    pub parent: String,
    pub rows: usize,
    pub columns: usize,
    pub observed_entries: usize,
}

/// The figures of every joint.
pub fn joint_stats(model: &Model) -> Vec<JointStats> {
    model
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let adjacency: Vec<Vec<usize>> = joint
                .edges
                .iter()
                .map(|edges| edges.iter().map(|e| e.to as usize).collect())
                .collect();
            let mut components = strongly_connected_components(&adjacency);
            components.sort_unstable_by(|a, b| b.cmp(a));
            let edges: usize = joint.edges.iter().map(Vec::len).sum();
            JointStats {
                name: joint.name.clone(),
                states: joint.states.len(),
                edges,
                components,
                mean_out_degree: edges as f64 / joint.states.len().max(1) as f64,
                table: model.network[j].as_ref().map(|t| TableStats {
                    parent: model.joints[t.parent].name.clone(),
                    rows: t.rows.len(),
                    columns: t.child_states,
                    observed_entries: t.entries(),
                }),
            }
        })
        .collect()
}

/// Sizes of the strongly connected components (Tarjan's algorithm, iterative).
pub fn strongly_connected_components(adjacency: &[Vec<usize>]) -> Vec<usize> {
    let n = adjacency.len();
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut sizes = Vec::new();
    let mut counter = 0;
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work = vec![(root, 0usize)];
        index[root] = counter;
        low[root] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut next)) = work.last_mut() {
            if let Some(&w) = adjacency[v].get(*next) {
                *next += 1;
                if index[w] == usize::MAX {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                work.pop();
                if let Some(&(parent, _)) = work.last() {
                    low[parent] = low[parent].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut size = 0;
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        size += 1;
                        if w == v {
                            break;
                        }
                    }
                    sizes.push(size);
                }
            }
        }
    }
    sizes
}

/// One kind of a motion graph's edges: how many there are and their mean cost (0 when
/// there are none).
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeKindStats {
    pub kind: crate::graph::EdgeKind,
    pub edges: usize,
    pub mean_cost: f64,
}

/// A motion graph's edges by kind, in the order successor, hold, skip, transition.
pub fn edge_stats(graph: &crate::graph::MotionGraph) -> Vec<EdgeKindStats> {
    use crate::graph::EdgeKind;
    [
        EdgeKind::Successor,
        EdgeKind::Hold,
        EdgeKind::Skip,
        EdgeKind::Transition,
    ]
    .into_iter()
    .map(|kind| {
        let costs: Vec<f64> = graph
            .edges
            .iter()
            .flatten()
            .filter(|e| e.kind == kind)
            .map(|e| e.cost as f64)
            .collect();
        let mean_cost = if costs.is_empty() {
            0.0
        } else {
            costs.iter().sum::<f64>() / costs.len() as f64
        };
        EdgeKindStats {
            kind,
            edges: costs.len(),
            mean_cost,
        }
    })
    .collect()
}

/// For each leg of a motion graph (left, right), the fraction of its frames on which
/// that foot is planted.
pub fn planted_fractions(graph: &crate::graph::MotionGraph) -> Vec<f64> {
    (0..graph.contacts.first().map_or(0, Vec::len))
        .map(|l| graph.contacts.iter().filter(|c| c[l]).count() as f64 / graph.nodes() as f64)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_of_a_small_graph() {
        // 0 <-> 1 -> 2 <-> 3, 4 alone.
        let adjacency = vec![vec![1], vec![0, 2], vec![3], vec![2], vec![]];
        let mut sizes = strongly_connected_components(&adjacency);
        sizes.sort_unstable();
        assert_eq!(sizes, vec![1, 2, 2]);
    }
}
