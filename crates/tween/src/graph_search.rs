//! Exact-length A* on a [`MotionGraph`]: a path of exactly `steps` edges from a start
//! node (one of the candidates matching A, each with its start cost) to any node,
//! which pays its end cost (how far its pose is from B).
//!
//! The search runs on the time-expanded graph, states (node, step). Its heuristic is
//! `h(v) = min(D(v), e*)`, where `G` is the set of the `goal_candidates` nodes of
//! lowest end cost, `e*` the lowest end cost of any node outside `G`, and `D(v)` the
//! cheapest cost of any path (of any length) from `v` to a node `g` of `G` plus `g`'s
//! end cost, found by a backward Dijkstra from `G` stopped once its radius reaches `e*`
//! (a node it did not settle has `D(v) >= e*`, so `min(D(v), e*) = e*` there).
//!
//! **Admissible**: a completion from (v, t) ends at some node u after exactly
//! `steps - t` edges, at cost `c(v -> u) + end(u)`. If u is in G that is at least
//! `D(v)` (D minimises over paths of any length, a superset), and if u is not in G it is
//! at least `end(u) >= e*`, since edge costs are non-negative. Either way it is at least
//! `min(D(v), e*) = h(v)`. **Consistent**: `D(v) <= c(v, w) + D(w)` for every edge (a
//! shortest-path distance) and taking the minimum with a constant keeps that, so A*
//! with a closed set returns an optimal path (tested against exhaustive dynamic
//! programming on small graphs).
//!
//! **Memory bound**: at most `node_limit` states are held. If the bound is reached
//! before a path is complete, the fallback is the best start candidate followed along
//! its clip's natural successors for `steps` edges (holding the clip's last frame): a
//! piece of real corpus motion, which the warp then bends onto A and B. Every request
//! therefore gets a path; `GraphPath::fallback` says when it is the fallback.

use crate::graph::{EdgeKind, MotionGraph};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

/// A hasher for the search's state ids (node * layers + step): one multiply and a
/// fold, several times cheaper than the default SipHash, which dominated the search's
/// time. Not DoS-resistant, and need not be: the ids come from the graph, not a user.
#[derive(Default)]
struct StateHasher(u64);

impl Hasher for StateHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(self.0 ^ b as u64);
        }
    }
    fn write_u64(&mut self, id: u64) {
        let h = (id ^ self.0).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = h ^ (h >> 32);
    }
}

type StateMap<V> = HashMap<u64, V, BuildHasherDefault<StateHasher>>;

/// A searched path.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphPath {
    /// `steps + 1` nodes.
    pub nodes: Vec<usize>,
    /// Start cost + edge costs + end cost.
    pub cost: f64,
    /// Whether the memory bound was hit and this is the fallback.
    pub fallback: bool,
    /// States held at the peak.
    pub peak_states: usize,
}

/// Reverse adjacency of a graph, for the heuristic's backward Dijkstra.
#[derive(Debug, Clone)]
pub struct ReverseEdges {
    offsets: Vec<u32>,
    sources: Vec<(u32, f32)>,
}

impl ReverseEdges {
    pub fn of(graph: &MotionGraph) -> ReverseEdges {
        let n = graph.nodes();
        let mut counts = vec![0u32; n + 1];
        for out in &graph.edges {
            for e in out {
                counts[e.to as usize + 1] += 1;
            }
        }
        for i in 0..n {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut sources = vec![(0u32, 0f32); counts[n] as usize];
        for (from, out) in graph.edges.iter().enumerate() {
            for e in out {
                let slot = &mut fill[e.to as usize];
                sources[*slot as usize] = (from as u32, e.cost);
                *slot += 1;
            }
        }
        ReverseEdges {
            offsets: counts,
            sources,
        }
    }

    fn arriving_at(&self, node: usize) -> &[(u32, f32)] {
        &self.sources[self.offsets[node] as usize..self.offsets[node + 1] as usize]
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Key(f64);
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Eq for Key {}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// An open-list entry: (f, deeper first, final?, state, g).
type OpenEntry = Reverse<(Key, Reverse<usize>, bool, u64, Key)>;

/// One search.
pub struct ExactLengthSearch<'a> {
    pub graph: &'a MotionGraph,
    pub reverse: &'a ReverseEdges,
    /// (node, start cost) of the allowed start nodes.
    pub starts: &'a [(usize, f64)],
    /// Every node's end cost.
    pub end_costs: &'a [f64],
    pub steps: usize,
    pub goal_candidates: usize,
    pub node_limit: usize,
}

impl ExactLengthSearch<'_> {
    /// The heuristic of every node (see the module's proof).
    pub fn heuristic(&self) -> Vec<f64> {
        let n = self.graph.nodes();
        let mut order: Vec<usize> = (0..n).collect();
        let goals = self.goal_candidates.clamp(1, n);
        let e_star = if goals < n {
            order.select_nth_unstable_by(goals, |&a, &b| {
                self.end_costs[a].total_cmp(&self.end_costs[b])
            });
            self.end_costs[order[goals]]
        } else {
            f64::INFINITY
        };
        let mut h = vec![e_star; n];
        let mut heap = BinaryHeap::new();
        for &g in &order[..goals] {
            let cost = self.end_costs[g];
            if cost < h[g] {
                h[g] = cost;
                heap.push(Reverse((Key(cost), g)));
            }
        }
        while let Some(Reverse((Key(d), v))) = heap.pop() {
            if d > h[v] {
                continue;
            }
            for &(from, cost) in self.reverse.arriving_at(v) {
                let candidate = d + cost as f64;
                if candidate < h[from as usize] {
                    h[from as usize] = candidate;
                    heap.push(Reverse((Key(candidate), from as usize)));
                }
            }
        }
        h
    }

    /// The optimal path, or the fallback if the memory bound is hit.
    pub fn run(&self) -> GraphPath {
        let h = self.heuristic();
        self.run_with(&h)
    }

    pub fn run_with(&self, h: &[f64]) -> GraphPath {
        let steps = self.steps;
        let layer = steps as u64 + 1;
        let id = |node: usize, t: usize| node as u64 * layer + t as u64;
        // state -> (g, parent state)
        let mut best: StateMap<(f64, u64)> = StateMap::default();
        // (f, deeper first, final?, state, g)
        let mut open: BinaryHeap<OpenEntry> = BinaryHeap::new();
        const NONE: u64 = u64::MAX;
        for &(node, cost) in self.starts {
            let state = id(node, 0);
            if best.get(&state).is_none_or(|b| cost < b.0) {
                best.insert(state, (cost, NONE));
                let f = if steps == 0 {
                    cost + self.end_costs[node]
                } else {
                    cost + h[node]
                };
                open.push(Reverse((Key(f), Reverse(0), steps == 0, state, Key(cost))));
            }
        }
        let mut peak = best.len();
        while let Some(Reverse((Key(f), _, is_final, state, Key(g)))) = open.pop() {
            let (node, t) = ((state / layer) as usize, (state % layer) as usize);
            if is_final {
                let mut nodes = vec![node];
                let mut cursor = state;
                while let Some(&(_, parent)) = best.get(&cursor) {
                    if parent == NONE {
                        break;
                    }
                    nodes.push((parent / layer) as usize);
                    cursor = parent;
                }
                nodes.reverse();
                return GraphPath {
                    nodes,
                    cost: f,
                    fallback: false,
                    peak_states: peak,
                };
            }
            if best.get(&state).is_some_and(|b| b.0 < g) {
                continue;
            }
            for edge in &self.graph.edges[node] {
                let to = edge.to as usize;
                let g2 = g + edge.cost as f64;
                let next = id(to, t + 1);
                if best.get(&next).is_some_and(|b| b.0 <= g2) {
                    continue;
                }
                best.insert(next, (g2, state));
                let last = t + 1 == steps;
                let f2 = if last {
                    g2 + self.end_costs[to]
                } else {
                    g2 + h[to]
                };
                open.push(Reverse((Key(f2), Reverse(t + 1), last, next, Key(g2))));
            }
            peak = peak.max(best.len());
            if best.len() > self.node_limit {
                return self.fallback(peak);
            }
        }
        self.fallback(peak)
    }

    fn fallback(&self, peak: usize) -> GraphPath {
        let &(start, start_cost) = self
            .starts
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or(&(0, 0.0));
        let mut nodes = vec![start];
        let mut cost = start_cost;
        for _ in 0..self.steps {
            let here = *nodes.last().unwrap_or(&start);
            let edge = self.graph.edges[here]
                .iter()
                .find(|e| e.kind == EdgeKind::Successor)
                .or_else(|| {
                    self.graph.edges[here]
                        .iter()
                        .find(|e| e.kind == EdgeKind::Hold)
                })
                .copied();
            let (to, c) = edge.map_or((here, 0.0), |e| (e.to as usize, e.cost as f64));
            cost += c;
            nodes.push(to);
        }
        cost += self.end_costs[*nodes.last().unwrap_or(&start)];
        GraphPath {
            nodes,
            cost,
            fallback: true,
            peak_states: peak,
        }
    }

    /// The exact optimum by dynamic programming over the time-expanded graph (for
    /// checking the search).
    pub fn optimum(&self) -> f64 {
        let n = self.graph.nodes();
        let mut cost = vec![f64::INFINITY; n];
        for &(node, c) in self.starts {
            cost[node] = cost[node].min(c);
        }
        for _ in 0..self.steps {
            let mut next = vec![f64::INFINITY; n];
            for (node, &g) in cost.iter().enumerate() {
                if g.is_finite() {
                    for e in &self.graph.edges[node] {
                        let to = e.to as usize;
                        next[to] = next[to].min(g + e.cost as f64);
                    }
                }
            }
            cost = next;
        }
        cost.iter()
            .zip(self.end_costs)
            .map(|(g, e)| g + e)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Up to `count` best paths with distinct starts: after each, the start candidates of
/// the same clip within `separation` frames of its start are removed.
pub fn distinct_paths(
    search: &ExactLengthSearch,
    count: usize,
    separation: usize,
) -> Vec<GraphPath> {
    let h = search.heuristic();
    let mut starts: Vec<(usize, f64)> = search.starts.to_vec();
    let mut paths = Vec::new();
    while paths.len() < count && !starts.is_empty() {
        let round = ExactLengthSearch {
            starts: &starts,
            ..*search
        };
        let path = round.run_with(&h);
        let first = path.nodes[0];
        let (clip, frame) = search.graph.locate(first);
        starts.retain(|&(s, _)| {
            let (c, f) = search.graph.locate(s);
            c != clip || f.abs_diff(frame) > separation
        });
        paths.push(path);
    }
    paths
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::GraphOptions;
    use choreo_motion::synthetic::dance_clip;

    fn small_graph() -> MotionGraph {
        let corpus: Vec<_> = (0..3).map(|v| dance_clip(v, 40, 30.0)).collect();
        MotionGraph::learn(
            &corpus,
            &GraphOptions {
                neighbours: 3,
                ..GraphOptions::default()
            },
        )
        .unwrap()
    }

    #[test]
    fn a_star_finds_the_exhaustive_optimum_of_every_length() {
        let graph = small_graph();
        let reverse = ReverseEdges::of(&graph);
        let n = graph.nodes();
        for (trial, steps) in [1usize, 2, 5, 9, 17].into_iter().enumerate() {
            // Pseudo-random but fixed end costs and starts.
            let end_costs: Vec<f64> = (0..n)
                .map(|i| ((i * 37 + trial * 11) % 23) as f64 * 0.3)
                .collect();
            let starts: Vec<(usize, f64)> = (0..5)
                .map(|k| ((k * 29 + trial * 7) % n, k as f64 * 0.2))
                .collect();
            for goal_candidates in [1, 4, 64] {
                let search = ExactLengthSearch {
                    graph: &graph,
                    reverse: &reverse,
                    starts: &starts,
                    end_costs: &end_costs,
                    steps,
                    goal_candidates,
                    node_limit: 1_000_000,
                };
                let found = search.run();
                assert!(!found.fallback);
                assert_eq!(found.nodes.len(), steps + 1);
                let optimum = search.optimum();
                assert!(
                    (found.cost - optimum).abs() < 1e-4,
                    "steps {steps}: {} vs {optimum}",
                    found.cost
                );
                // The path's own cost is what it reports.
                let mut cost = starts.iter().find(|s| s.0 == found.nodes[0]).unwrap().1;
                for w in found.nodes.windows(2) {
                    cost += graph.edges[w[0]]
                        .iter()
                        .filter(|e| e.to as usize == w[1])
                        .map(|e| e.cost as f64)
                        .fold(f64::INFINITY, f64::min);
                }
                cost += end_costs[found.nodes[steps]];
                assert!((cost - found.cost).abs() < 1e-4);
                // The heuristic never overestimates: at most the optimum from a start.
                let h = search.heuristic();
                for &(s, c) in &starts {
                    let alone = ExactLengthSearch {
                        starts: &[(s, 0.0)],
                        ..search
                    };
                    assert!(
                        h[s] <= alone.optimum() + 1e-9,
                        "h {} > {}",
                        h[s],
                        alone.optimum() + c - c
                    );
                }
            }
        }
    }

    #[test]
    fn the_memory_bound_gives_the_documented_fallback() {
        let graph = small_graph();
        let reverse = ReverseEdges::of(&graph);
        let end_costs: Vec<f64> = (0..graph.nodes()).map(|i| (i % 7) as f64).collect();
        let starts = [(3usize, 0.5), (50, 0.1)];
        let search = ExactLengthSearch {
            graph: &graph,
            reverse: &reverse,
            starts: &starts,
            end_costs: &end_costs,
            steps: 12,
            goal_candidates: 8,
            node_limit: 5,
        };
        let path = search.run();
        assert!(path.fallback);
        assert_eq!(path.nodes.len(), 13);
        // The best start, then its clip's natural successors.
        assert_eq!(path.nodes[0], 50);
        assert_eq!(path.nodes[1], 51);
    }

    #[test]
    fn distinct_paths_start_apart() {
        let graph = small_graph();
        let reverse = ReverseEdges::of(&graph);
        let end_costs: Vec<f64> = (0..graph.nodes()).map(|i| (i % 5) as f64).collect();
        let starts: Vec<(usize, f64)> = (0..graph.nodes()).step_by(4).map(|s| (s, 0.0)).collect();
        let search = ExactLengthSearch {
            graph: &graph,
            reverse: &reverse,
            starts: &starts,
            end_costs: &end_costs,
            steps: 6,
            goal_candidates: 16,
            node_limit: 1_000_000,
        };
        let paths = distinct_paths(&search, 4, 5);
        assert_eq!(paths.len(), 4);
        assert!(paths.windows(2).all(|w| w[0].cost <= w[1].cost + 1e-9));
        for (i, p) in paths.iter().enumerate() {
            for q in &paths[i + 1..] {
                let (a, b) = (graph.locate(p.nodes[0]), graph.locate(q.nodes[0]));
                assert!(a.0 != b.0 || a.1.abs_diff(b.1) > 5);
            }
        }
    }
}
