//! Best-first search: plain A* and memory-bounded SMA* (simplified memory-bounded A*,
//! Russell 1992; Russell and Norvig ch. 4) over any [`SearchSpace`].
//!
//! SMA* keeps at most `node_limit` nodes. When memory is full it forgets the leaf
//! with the highest f (the shallowest among equals), backing its f up into its parent,
//! which regenerates it if it becomes the best again. With an admissible heuristic it
//! returns an optimal path whenever the limit can hold that path, and a valid path
//! (the best reachable within the memory) otherwise; it fails only if the limit
//! cannot hold a path from the start to a goal at all.

use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeSet, BinaryHeap, HashMap};
use std::hash::Hash;

/// A search problem.
pub trait SearchSpace {
    type State: Copy + Eq + Hash + std::fmt::Debug;
    /// Appends each successor of `state` with the step's cost (non-negative).
    fn successors(&self, state: &Self::State, out: &mut Vec<(Self::State, f64)>);
    /// A lower bound on the cost from `state` to a goal.
    fn heuristic(&self, state: &Self::State) -> f64;
    fn is_goal(&self, state: &Self::State) -> bool;
}

/// A found path.
#[derive(Debug, Clone)]
pub struct Found<S> {
    /// From the start to the goal, both included.
    pub path: Vec<S>,
    pub cost: f64,
    /// The most nodes held at once.
    pub peak_nodes: usize,
    pub expansions: usize,
}

/// f64 with a total order, for the open lists.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Plain A* with a closed set (optimal with a consistent heuristic).
pub fn astar<P: SearchSpace>(problem: &P, start: P::State) -> Option<Found<P::State>> {
    let mut best_g: HashMap<P::State, (f64, Option<P::State>)> = HashMap::new();
    let mut open = BinaryHeap::new();
    best_g.insert(start, (0.0, None));
    open.push(Reverse((Key(problem.heuristic(&start)), Key(0.0), 0usize)));
    let mut states = vec![start];
    let mut successors = Vec::new();
    let mut expansions = 0;
    while let Some(Reverse((_, Key(g), id))) = open.pop() {
        let state = states[id];
        if best_g.get(&state).is_some_and(|(best, _)| *best < g) {
            continue;
        }
        if problem.is_goal(&state) {
            let mut path = vec![state];
            let mut cursor = state;
            while let Some((_, Some(previous))) = best_g.get(&cursor) {
                path.push(*previous);
                cursor = *previous;
            }
            path.reverse();
            return Some(Found {
                path,
                cost: g,
                peak_nodes: best_g.len(),
                expansions,
            });
        }
        expansions += 1;
        successors.clear();
        problem.successors(&state, &mut successors);
        for &(next, cost) in &successors {
            let g_next = g + cost;
            if best_g.get(&next).is_none_or(|(best, _)| g_next < *best) {
                best_g.insert(next, (g_next, Some(state)));
                states.push(next);
                let f = g_next + problem.heuristic(&next);
                open.push(Reverse((Key(f), Key(g_next), states.len() - 1)));
            }
        }
    }
    None
}

struct Node<S> {
    state: S,
    g: f64,
    f: f64,
    parent: Option<usize>,
    depth: usize,
    children: Vec<usize>,
    /// The least f among forgotten children (infinite when none is forgotten).
    forgotten: f64,
    expanded: bool,
}

/// An entry of an ordered node list: (key, deeper first, node id).
type Entry = (Key, Reverse<usize>, usize);

struct Sma<S> {
    nodes: Vec<Option<Node<S>>>,
    free: Vec<usize>,
    live: usize,
    /// Candidates for expansion: (key, deeper first, id).
    open: BTreeSet<Entry>,
    /// Leaves, for forgetting: the last is the highest f, shallowest.
    leaves: BTreeSet<Entry>,
    /// Live nodes by state, with the best g among them.
    by_state: HashMap<S, Vec<usize>>,
}

impl<S: Copy + Eq + Hash> Sma<S> {
    fn node(&self, id: usize) -> &Node<S> {
        self.nodes[id].as_ref().expect("live node")
    }
    fn node_mut(&mut self, id: usize) -> &mut Node<S> {
        self.nodes[id].as_mut().expect("live node")
    }
    fn open_key(node: &Node<S>) -> Option<Key> {
        if !node.expanded {
            Some(Key(node.f))
        } else if node.forgotten.is_finite() {
            Some(Key(node.forgotten))
        } else {
            None
        }
    }
    /// Node `id`'s entries in the open list and among the leaves, where it belongs.
    fn entries(&self, id: usize) -> (Option<Entry>, Option<Entry>) {
        let node = self.node(id);
        let depth = Reverse(node.depth);
        let open = Self::open_key(node).map(|key| (key, depth, id));
        let leaf = node.children.is_empty().then_some((Key(node.f), depth, id));
        (open, leaf)
    }
    fn unlist(&mut self, id: usize) {
        let (open, leaf) = self.entries(id);
        if let Some(entry) = open {
            self.open.remove(&entry);
        }
        if let Some(entry) = leaf {
            self.leaves.remove(&entry);
        }
    }
    fn list(&mut self, id: usize) {
        let (open, leaf) = self.entries(id);
        if let Some(entry) = open {
            self.open.insert(entry);
        }
        if let Some(entry) = leaf {
            self.leaves.insert(entry);
        }
    }
    fn insert(&mut self, node: Node<S>) -> usize {
        let state = node.state;
        let id = if let Some(id) = self.free.pop() {
            self.nodes[id] = Some(node);
            id
        } else {
            self.nodes.push(Some(node));
            self.nodes.len() - 1
        };
        self.live += 1;
        self.by_state.entry(state).or_default().push(id);
        self.list(id);
        id
    }
    /// Recomputes f of an expanded node from its children and forgotten ones, upwards.
    fn back_up(&mut self, mut id: usize) {
        loop {
            let node = self.node(id);
            if !node.expanded {
                return;
            }
            let best_child = node
                .children
                .iter()
                .map(|&c| self.node(c).f)
                .fold(node.forgotten, f64::min);
            if best_child == node.f {
                return;
            }
            self.unlist(id);
            self.node_mut(id).f = best_child;
            self.list(id);
            match self.node(id).parent {
                Some(parent) => id = parent,
                None => return,
            }
        }
    }
    /// Forgets leaf `id`, backing its f into its parent.
    fn forget(&mut self, id: usize) {
        self.unlist(id);
        let node = self.nodes[id].take().expect("live node");
        self.live -= 1;
        self.free.push(id);
        if let Some(ids) = self.by_state.get_mut(&node.state) {
            ids.retain(|&other| other != id);
            if ids.is_empty() {
                self.by_state.remove(&node.state);
            }
        }
        if let Some(parent) = node.parent {
            self.unlist(parent);
            let p = self.node_mut(parent);
            p.children.retain(|&c| c != id);
            p.forgotten = p.forgotten.min(node.f);
            self.list(parent);
            self.back_up(parent);
        }
    }
}

/// SMA* holding at most `node_limit` nodes (at least 2).
pub fn sma_star<P: SearchSpace>(
    problem: &P,
    start: P::State,
    node_limit: usize,
) -> Option<Found<P::State>> {
    let node_limit = node_limit.max(2);
    let mut sma: Sma<P::State> = Sma {
        nodes: Vec::new(),
        free: Vec::new(),
        live: 0,
        open: BTreeSet::new(),
        leaves: BTreeSet::new(),
        by_state: HashMap::new(),
    };
    sma.insert(Node {
        state: start,
        g: 0.0,
        f: problem.heuristic(&start),
        parent: None,
        depth: 0,
        children: Vec::new(),
        forgotten: f64::INFINITY,
        expanded: false,
    });
    let mut peak = 1;
    let mut expansions = 0;
    let mut successors = Vec::new();
    while let Some(&(key, _, id)) = sma.open.first() {
        if !key.0.is_finite() {
            return None;
        }
        let (state, g, f, depth, expanded) = {
            let n = sma.node(id);
            (n.state, n.g, n.f, n.depth, n.expanded)
        };
        if !expanded && problem.is_goal(&state) {
            let mut path = vec![state];
            let mut cursor = sma.node(id).parent;
            while let Some(p) = cursor {
                path.push(sma.node(p).state);
                cursor = sma.node(p).parent;
            }
            path.reverse();
            return Some(Found {
                path,
                cost: g,
                peak_nodes: peak,
                expansions,
            });
        }
        expansions += 1;
        successors.clear();
        problem.successors(&state, &mut successors);
        // Children take at least this node's backed-up f (pathmax), so that values
        // learned before forgetting survive regeneration.
        let own_f = f.max(g + problem.heuristic(&state));
        let live_children: Vec<P::State> = sma
            .node(id)
            .children
            .iter()
            .map(|&c| sma.node(c).state)
            .collect();
        let mut candidates: Vec<(P::State, f64, f64)> = successors
            .iter()
            .filter(|(s, _)| !live_children.contains(s))
            .map(|&(s, cost)| {
                let g_child = g + cost;
                (s, g_child, (g_child + problem.heuristic(&s)).max(own_f))
            })
            // A live copy of the state reached as cheaply makes this one redundant.
            .filter(|(s, g_child, _)| {
                sma.by_state.get(s).is_none_or(|ids| {
                    ids.iter()
                        .all(|&other| sma.node(other).g > *g_child + 1e-12)
                })
            })
            .collect();
        candidates.sort_by(|a, b| a.2.total_cmp(&b.2));
        sma.unlist(id);
        {
            let node = sma.node_mut(id);
            node.expanded = true;
            node.forgotten = f64::INFINITY;
        }
        sma.list(id);
        let mut forgotten = f64::INFINITY;
        for (index, &(s, g_child, f_child)) in candidates.iter().enumerate() {
            if sma.live >= node_limit {
                // Room only by forgetting a worse leaf that is not this node.
                let victim = sma
                    .leaves
                    .iter()
                    .rev()
                    .find(|&&(_, _, leaf)| leaf != id)
                    .copied();
                // Worse means a higher f, or an equal f and shallower (so that
                // ties make progress in depth and the search cannot cycle).
                match victim {
                    Some((Key(victim_f), Reverse(victim_depth), victim_id))
                        if victim_f > f_child
                            || (victim_f == f_child && victim_depth < depth + 1) =>
                    {
                        sma.forget(victim_id);
                    }
                    _ => {
                        forgotten = candidates[index..]
                            .iter()
                            .map(|c| c.2)
                            .fold(f64::INFINITY, f64::min);
                        break;
                    }
                }
            }
            sma.unlist(id);
            let child = sma.insert(Node {
                state: s,
                g: g_child,
                f: f_child,
                parent: Some(id),
                depth: depth + 1,
                children: Vec::new(),
                forgotten: f64::INFINITY,
                expanded: false,
            });
            sma.node_mut(id).children.push(child);
            sma.list(id);
            peak = peak.max(sma.live);
        }
        sma.unlist(id);
        {
            let node = sma.node_mut(id);
            node.forgotten = node.forgotten.min(forgotten);
            if node.children.is_empty() && !forgotten.is_finite() {
                // A dead end, or no room for any path through it.
                node.f = f64::INFINITY;
            }
        }
        sma.list(id);
        sma.back_up(id);
        // A node that can never lead anywhere is forgotten at once (unless it is the root).
        let node = sma.node(id);
        if node.children.is_empty() && !node.f.is_finite() {
            node.parent?;
            sma.forget(id);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid with obstacles; moves to 4 neighbours, cost 1 (diagonals 1.4).
    struct Grid {
        size: i32,
        walls: Vec<(i32, i32)>,
        goal: (i32, i32),
    }
    impl SearchSpace for Grid {
        type State = (i32, i32);
        fn successors(&self, s: &(i32, i32), out: &mut Vec<((i32, i32), f64)>) {
            for (dx, dy, c) in [
                (1, 0, 1.0),
                (-1, 0, 1.0),
                (0, 1, 1.0),
                (0, -1, 1.0),
                (1, 1, 1.4),
                (-1, 1, 1.4),
            ] {
                let n = (s.0 + dx, s.1 + dy);
                if n.0 >= 0
                    && n.1 >= 0
                    && n.0 < self.size
                    && n.1 < self.size
                    && !self.walls.contains(&n)
                {
                    out.push((n, c));
                }
            }
        }
        fn heuristic(&self, s: &(i32, i32)) -> f64 {
            (((s.0 - self.goal.0).pow(2) + (s.1 - self.goal.1).pow(2)) as f64).sqrt() * 0.99
        }
        fn is_goal(&self, s: &(i32, i32)) -> bool {
            *s == self.goal
        }
    }

    fn grid() -> Grid {
        let walls = (0..7)
            .map(|y| (4, y))
            .chain((2..9).map(|y| (7, y)))
            .collect();
        Grid {
            size: 10,
            walls,
            goal: (9, 0),
        }
    }

    fn valid(grid: &Grid, path: &[(i32, i32)]) -> bool {
        path.first() == Some(&(0, 0))
            && path.last() == Some(&grid.goal)
            && path.windows(2).all(|w| {
                let mut out = Vec::new();
                grid.successors(&w[0], &mut out);
                out.iter().any(|(s, _)| *s == w[1])
            })
    }

    #[test]
    fn generous_limit_matches_astar() {
        let grid = grid();
        let plain = astar(&grid, (0, 0)).unwrap();
        let bounded = sma_star(&grid, (0, 0), 100_000).unwrap();
        assert!(
            (plain.cost - bounded.cost).abs() < 1e-9,
            "{} vs {}",
            plain.cost,
            bounded.cost
        );
        assert!(valid(&grid, &bounded.path));
    }

    #[test]
    fn tight_limit_still_finds_a_valid_path_within_memory() {
        let grid = grid();
        let plain = astar(&grid, (0, 0)).unwrap();
        for limit in [40, 60, 100] {
            let bounded = sma_star(&grid, (0, 0), limit).unwrap();
            assert!(valid(&grid, &bounded.path), "limit {limit}");
            assert!(
                bounded.peak_nodes <= limit,
                "{} > {limit}",
                bounded.peak_nodes
            );
            assert!(bounded.cost >= plain.cost - 1e-9);
        }
    }
}
