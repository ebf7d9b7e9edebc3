//! A joint transition graph (the paper's Figure 1): states as numbered nodes, observed
//! transitions as edges whose width and shade show their probability.

use crate::common::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// A state of the joint.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphNode {
    /// The number drawn in the node.
    pub label: String,
    /// A point that places the state: e.g. the log map of its rotation (radians).
    pub point: Option<[f64; 3]>,
    /// How often the corpus visits the state (node area grows with it).
    pub visits: f64,
}

/// A directed transition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraphEdge {
    pub from: usize,
    pub to: usize,
    /// The transition's probability, in [0, 1].
    pub probability: f64,
}

/// How nodes are placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GraphLayout {
    /// The two principal axes of the nodes' points (similar states sit together).
    Projection,
    /// A force layout (Fruchterman-Reingold) started from the projection, or from seeded
    /// positions when nodes have no points.
    Force { seed: u64, iterations: usize },
}

#[derive(Debug, Clone, PartialEq)]
pub struct TransitionGraphFigure {
    pub title: String,
    pub nodes: Vec<GraphNode>,
    pub edges: Vec<GraphEdge>,
    pub layout: GraphLayout,
    /// Draw nodes with no edge.
    pub show_isolated: bool,
    /// A note for the subtitle (e.g. which edges were left out).
    pub note: String,
    pub size: (u32, u32),
}

impl TransitionGraphFigure {
    pub fn new(
        title: impl Into<String>,
        nodes: Vec<GraphNode>,
        edges: Vec<GraphEdge>,
    ) -> TransitionGraphFigure {
        TransitionGraphFigure {
            title: title.into(),
            nodes,
            edges,
            layout: GraphLayout::Force {
                seed: 7,
                iterations: 300,
            },
            show_isolated: false,
            note: String::new(),
            size: (1300, 1200),
        }
    }

    /// A graph given as plain data: each state as its number (drawn in the node), its
    /// point and its visits; each transition as `(from, to, probability)` between
    /// positions in `states`.
    pub fn of_states(
        title: impl Into<String>,
        states: impl IntoIterator<Item = (usize, [f64; 3], f64)>,
        transitions: impl IntoIterator<Item = (usize, usize, f64)>,
    ) -> TransitionGraphFigure {
        let nodes = states
            .into_iter()
            .map(|(number, point, visits)| GraphNode {
                label: format!("{number}"),
                point: Some(point),
                visits,
            })
            .collect();
        let edges = transitions
            .into_iter()
            .map(|(from, to, probability)| GraphEdge {
                from,
                to,
                probability,
            })
            .collect();
        TransitionGraphFigure::new(title, nodes, edges)
    }

    /// Which nodes are drawn.
    fn shown(&self) -> Vec<bool> {
        let mut connected = vec![self.show_isolated; self.nodes.len()];
        for e in &self.edges {
            if e.from != e.to {
                connected[e.from] = true;
                connected[e.to] = true;
            }
        }
        connected
    }

    /// The side of the square the nodes are placed in, in pixels (as `draw` lays out
    /// the figure: the title band, then the plot's margins).
    fn plot_side(&self) -> f64 {
        let (width, height) = self.size;
        let title = if self.title.is_empty() { 0 } else { 49 };
        (width.saturating_sub(80)).min(height.saturating_sub(title + 160)) as f64
    }

    /// A node's radius before it grows with its visits, in pixels.
    fn base_radius(side: f64, shown_count: usize) -> f64 {
        (side / (shown_count.max(1) as f64).sqrt() / 7.0).clamp(7.0, 20.0)
    }

    /// Whether the projection layout's states lie on one line (a hinge joint's states
    /// differ by one angle): their second principal axis spreads them by less than 1%
    /// of the first.
    pub fn states_on_a_line(&self) -> bool {
        self.layout == GraphLayout::Projection
            && project_points(&self.nodes).is_some_and(|projection| projection.on_a_line)
    }

    /// Node positions in the unit square [0, 1]^2.
    pub fn positions(&self) -> Vec<(f64, f64)> {
        let n = self.nodes.len();
        let projected = project_points(&self.nodes);
        let on_a_line = projected.as_ref().is_some_and(|p| p.on_a_line);
        let start: Vec<(f64, f64)> = match projected {
            Some(projection) => projection.points,
            None => {
                let seed = match self.layout {
                    GraphLayout::Force { seed, .. } => seed,
                    GraphLayout::Projection => 0,
                };
                let mut state = seed ^ 0x9E37_79B9_7F4A_7C15;
                (0..n)
                    .map(|_| (unit_random(&mut state), unit_random(&mut state)))
                    .collect()
            }
        };
        let shown = self.shown();
        match self.layout {
            GraphLayout::Projection => {
                // A projection keeps its metric, but no state may hide another: nodes
                // closer than two of the largest radii (and a gap) are moved apart.
                let count = shown.iter().filter(|s| **s).count();
                let side = self.plot_side().max(1.0);
                let apart = 2.0 * 1.3 * Self::base_radius(side, count) / side * 1.15;
                let positions = normalise(start, &shown, true);
                let positions = if on_a_line {
                    staggered(positions, &shown, apart)
                } else {
                    pushed_apart(positions, &shown, apart)
                };
                normalise(positions, &shown, true)
            }
            // A force layout fills the square.
            GraphLayout::Force { iterations, .. } => normalise(
                force_layout(start, &self.edges, &shown, iterations),
                &shown,
                false,
            ),
        }
    }
}

/// States on one line, kept at their places along it (x), each lifted into the first
/// lane (0, then 1, -1, 2, -2, ...) where it is `apart` from the last state placed
/// there, so that neighbours closer than a node's width stagger rather than overlap.
fn staggered(positions: Vec<(f64, f64)>, shown: &[bool], apart: f64) -> Vec<(f64, f64)> {
    let mut order: Vec<usize> = (0..positions.len()).filter(|&i| shown[i]).collect();
    order.sort_by(|&a, &b| positions[a].0.total_cmp(&positions[b].0));
    let mut lanes: Vec<(i64, f64)> = Vec::new();
    let mut placed = positions.clone();
    for i in order {
        let x = positions[i].0;
        let lane = (0..)
            .map(|k: i64| if k % 2 == 1 { (k + 1) / 2 } else { -(k / 2) })
            .find(|lane| {
                lanes
                    .iter()
                    .filter(|(l, _)| l == lane)
                    .all(|(_, last)| x - last >= apart)
            })
            .unwrap_or(0);
        lanes.push((lane, x));
        // Lanes a little further apart than the nodes need, so that edges between
        // them do not run flat along a line of nodes.
        placed[i] = (x, 0.5 + lane as f64 * apart.max(0.09));
    }
    placed
}

/// Moves shown nodes closer than `apart` away from each other along the line between
/// them (half each), a few rounds, leaving every other node where it is.
fn pushed_apart(mut positions: Vec<(f64, f64)>, shown: &[bool], apart: f64) -> Vec<(f64, f64)> {
    let chosen: Vec<usize> = (0..positions.len()).filter(|&i| shown[i]).collect();
    for _ in 0..200 {
        let mut moved = false;
        for (k, &a) in chosen.iter().enumerate() {
            for &b in &chosen[k + 1..] {
                let (dx, dy) = (
                    positions[b].0 - positions[a].0,
                    positions[b].1 - positions[a].1,
                );
                let distance = (dx * dx + dy * dy).sqrt();
                if distance >= apart {
                    continue;
                }
                // Coinciding states part vertically.
                let (ux, uy) = if distance > 1e-12 {
                    (dx / distance, dy / distance)
                } else {
                    (0.0, 1.0)
                };
                let push = (apart - distance) / 2.0 + 1e-9;
                positions[a].0 -= ux * push;
                positions[a].1 -= uy * push;
                positions[b].0 += ux * push;
                positions[b].1 += uy * push;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    positions
}

/// splitmix64, in [0, 1).
fn unit_random(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// The nodes' points on their two principal axes, and whether the second is empty.
struct Projection {
    points: Vec<(f64, f64)>,
    /// The second axis's spread is under 1% of the first's: the points lie on a line
    /// (or at one point).
    on_a_line: bool,
}

/// The nodes' points on their two principal axes (power iteration on the 3x3
/// covariance), or None if some node has no point.
fn project_points(nodes: &[GraphNode]) -> Option<Projection> {
    let points: Vec<[f64; 3]> = nodes.iter().map(|n| n.point).collect::<Option<_>>()?;
    if points.is_empty() {
        return Some(Projection {
            points: Vec::new(),
            on_a_line: false,
        });
    }
    let count = points.len() as f64;
    let mean: [f64; 3] = std::array::from_fn(|k| points.iter().map(|p| p[k]).sum::<f64>() / count);
    let centred: Vec<[f64; 3]> = points
        .iter()
        .map(|p| std::array::from_fn(|k| p[k] - mean[k]))
        .collect();
    let mut covariance = [[0.0f64; 3]; 3];
    for p in &centred {
        for i in 0..3 {
            for j in 0..3 {
                covariance[i][j] += p[i] * p[j];
            }
        }
    }
    let principal = |matrix: &[[f64; 3]; 3], start: [f64; 3]| -> [f64; 3] {
        let mut v = start;
        for _ in 0..100 {
            let next: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| matrix[i][j] * v[j]).sum());
            let norm = next.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-15 {
                return v;
            }
            v = next.map(|x| x / norm);
        }
        v
    };
    let first = principal(&covariance, [1.0, 0.7, 0.3]);
    let variance: f64 = (0..3)
        .map(|i| first[i] * (0..3).map(|j| covariance[i][j] * first[j]).sum::<f64>())
        .sum();
    let mut deflated = covariance;
    for i in 0..3 {
        for j in 0..3 {
            deflated[i][j] -= variance * first[i] * first[j];
        }
    }
    let mut second = principal(&deflated, [0.3, 1.0, 0.7]);
    // Keep the second axis orthogonal to the first.
    let along: f64 = (0..3).map(|k| second[k] * first[k]).sum();
    second = std::array::from_fn(|k| second[k] - along * first[k]);
    let dot = |p: &[f64; 3], axis: &[f64; 3]| (0..3).map(|k| p[k] * axis[k]).sum::<f64>();
    let points: Vec<(f64, f64)> = centred
        .iter()
        .map(|p| (dot(p, &first), dot(p, &second)))
        .collect();
    let spread = |pick: fn(&(f64, f64)) -> f64| points.iter().map(|p| pick(p).powi(2)).sum::<f64>();
    let on_a_line = spread(|p| p.1) <= 1e-4 * spread(|p| p.0);
    Some(Projection { points, on_a_line })
}

/// Fruchterman-Reingold on the shown nodes, with a cooling schedule; deterministic.
fn force_layout(
    mut positions: Vec<(f64, f64)>,
    edges: &[GraphEdge],
    shown: &[bool],
    iterations: usize,
) -> Vec<(f64, f64)> {
    let positions_shown: Vec<usize> = (0..positions.len()).filter(|&i| shown[i]).collect();
    if positions_shown.len() < 2 {
        return positions;
    }
    positions = normalise(positions, shown, true);
    let k = (1.0 / positions_shown.len() as f64).sqrt();
    let mut temperature = 0.1;
    for _ in 0..iterations {
        let mut moves = vec![(0.0f64, 0.0f64); positions.len()];
        for (a_index, &a) in positions_shown.iter().enumerate() {
            for &b in &positions_shown[a_index + 1..] {
                let (dx, dy) = (
                    positions[a].0 - positions[b].0,
                    positions[a].1 - positions[b].1,
                );
                let distance = (dx * dx + dy * dy).sqrt().max(1e-4);
                let push = k * k / distance;
                let (ux, uy) = (dx / distance, dy / distance);
                moves[a].0 += ux * push;
                moves[a].1 += uy * push;
                moves[b].0 -= ux * push;
                moves[b].1 -= uy * push;
            }
        }
        for e in edges {
            if e.from == e.to || e.from >= positions.len() || e.to >= positions.len() {
                continue;
            }
            let (dx, dy) = (
                positions[e.from].0 - positions[e.to].0,
                positions[e.from].1 - positions[e.to].1,
            );
            let distance = (dx * dx + dy * dy).sqrt().max(1e-4);
            let pull = distance * distance / k * (0.3 + e.probability.clamp(0.0, 1.0));
            let (ux, uy) = (dx / distance, dy / distance);
            moves[e.from].0 -= ux * pull;
            moves[e.from].1 -= uy * pull;
            moves[e.to].0 += ux * pull;
            moves[e.to].1 += uy * pull;
        }
        for &i in &positions_shown {
            let (mx, my) = moves[i];
            let length = (mx * mx + my * my).sqrt();
            if length > 0.0 {
                let step = length.min(temperature);
                positions[i].0 += mx / length * step;
                positions[i].1 += my / length * step;
            }
            // Gentle gravity keeps components from drifting apart.
            positions[i].0 += (0.5 - positions[i].0) * 0.01;
            positions[i].1 += (0.5 - positions[i].1) * 0.01;
        }
        temperature = (temperature * 0.985).max(0.002);
    }
    positions
}

/// Scales the shown nodes' positions into [0, 1]^2, keeping the aspect ratio or not.
fn normalise(positions: Vec<(f64, f64)>, shown: &[bool], keep_aspect: bool) -> Vec<(f64, f64)> {
    let chosen = || {
        positions
            .iter()
            .zip(shown)
            .filter(|(_, s)| **s)
            .map(|(p, _)| *p)
    };
    let (x_lo, x_hi) = extent(chosen().map(|p| p.0));
    let (y_lo, y_hi) = extent(chosen().map(|p| p.1));
    if !x_lo.is_finite() {
        return positions;
    }
    let (x_span, y_span) = if keep_aspect {
        let span = (x_hi - x_lo).max(y_hi - y_lo).max(1e-12);
        (span, span)
    } else {
        ((x_hi - x_lo).max(1e-12), (y_hi - y_lo).max(1e-12))
    };
    let (x_pad, y_pad) = (
        (x_span - (x_hi - x_lo)) / 2.0,
        (y_span - (y_hi - y_lo)) / 2.0,
    );
    positions
        .iter()
        .map(|p| ((p.0 - x_lo + x_pad) / x_span, (p.1 - y_lo + y_pad) / y_span))
        .collect()
}

/// The shade of an edge of probability `p`: light grey to dark blue.
fn edge_colour(p: f64) -> RGBColor {
    let t = p.clamp(0.0, 1.0).sqrt();
    let mix = |light: f64, dark: f64| (light + (dark - light) * t).round() as u8;
    RGBColor(mix(205.0, 8.0), mix(205.0, 48.0), mix(215.0, 107.0))
}

impl Figure for TransitionGraphFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn validate(&self) -> Result<()> {
        if self.nodes.is_empty() {
            return Err(RenderError::Invalid("the graph has no states".into()));
        }
        if let Some(e) = self
            .edges
            .iter()
            .find(|e| e.from >= self.nodes.len() || e.to >= self.nodes.len())
        {
            return Err(RenderError::Invalid(format!(
                "an edge {} -> {} names a state beyond the {} states",
                e.from,
                e.to,
                self.nodes.len()
            )));
        }
        if !self.shown().iter().any(|s| *s) {
            return Err(RenderError::Invalid(
                "the graph has no transition between distinct states".into(),
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let body = titled(area, &self.title, 26.0)?;
        let shown = self.shown();
        let shown_count = shown.iter().filter(|s| **s).count();
        let loops = self.edges.iter().filter(|e| e.from == e.to).count();
        let layout_name = match self.layout {
            GraphLayout::Projection if self.states_on_a_line() => {
                "states on one line (one axis of rotation): placed along it, staggered where they would overlap".to_string()
            }
            GraphLayout::Projection => {
                "nodes placed by the principal axes of their rotations' log maps".to_string()
            }
            GraphLayout::Force { seed, .. } => format!("force layout (seed {seed})"),
        };
        let loops_text = if loops > 0 {
            format!(" ({loops} self-loops, drawn as rings)")
        } else {
            String::new()
        };
        let note = if self.note.is_empty() {
            String::new()
        } else {
            format!("; {}", self.note)
        };
        // Two lines: what is drawn, then how it is placed.
        let subtitle = format!(
            "{shown_count} states, {} transitions{loops_text}{note}",
            self.edges.len()
        );
        let (width, height) = body.dim_in_pixel();
        for (line, text) in [subtitle, layout_name].iter().enumerate() {
            draw_text(
                &body,
                text,
                (width as i32 / 2, 10 + 24 * line as i32),
                &font(18.0),
                (HPos::Center, VPos::Center),
            )?;
        }
        let plot = body.margin(64, 96, 40, 40);
        let (pw, ph) = plot.dim_in_pixel();
        let side = pw.min(ph) as f64;
        let offset = ((pw as f64 - side) / 2.0, (ph as f64 - side) / 2.0);
        let positions = self.positions();
        let pixel = |i: usize| {
            (
                (offset.0 + positions[i].0 * side) as i32,
                (offset.1 + (1.0 - positions[i].1) * side) as i32,
            )
        };
        let max_visits = self
            .nodes
            .iter()
            .map(|n| n.visits)
            .fold(0.0f64, f64::max)
            .max(1e-12);
        let radius = |i: usize| -> f64 {
            Self::base_radius(side, shown_count)
                * (0.7 + 0.6 * (self.nodes[i].visits / max_visits).sqrt())
        };

        // Edges, weakest first so that strong ones lie on top.
        let mut order: Vec<&GraphEdge> = self.edges.iter().collect();
        order.sort_by(|a, b| a.probability.total_cmp(&b.probability));
        for e in order {
            let colour = edge_colour(e.probability);
            let width = (1.0 + 4.0 * e.probability.clamp(0.0, 1.0)).round() as u32;
            let (a, b) = (pixel(e.from), pixel(e.to));
            if e.from == e.to {
                let r = radius(e.from);
                plot.draw(&Circle::new(
                    (a.0, a.1 - r as i32),
                    (r * 0.7) as i32,
                    colour.stroke_width(width),
                ))?;
                continue;
            }
            let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
            let length = (dx * dx + dy * dy).sqrt().max(1.0);
            let (ux, uy) = (dx / length, dy / length);
            // Offset to the right of the direction, so that a <-> b show as two lines.
            let shift = 3.0;
            let (sx, sy) = (-uy * shift, ux * shift);
            let start = (
                a.0 as f64 + ux * radius(e.from) + sx,
                a.1 as f64 + uy * radius(e.from) + sy,
            );
            let tip = (
                b.0 as f64 - ux * radius(e.to) + sx,
                b.1 as f64 - uy * radius(e.to) + sy,
            );
            plot.draw(&PathElement::new(
                vec![
                    (start.0 as i32, start.1 as i32),
                    (tip.0 as i32, tip.1 as i32),
                ],
                colour.stroke_width(width),
            ))?;
            let head = 7.0 + width as f64;
            let base = (tip.0 - ux * head, tip.1 - uy * head);
            plot.draw(&Polygon::new(
                vec![
                    (tip.0 as i32, tip.1 as i32),
                    (
                        (base.0 - uy * head * 0.45) as i32,
                        (base.1 + ux * head * 0.45) as i32,
                    ),
                    (
                        (base.0 + uy * head * 0.45) as i32,
                        (base.1 - ux * head * 0.45) as i32,
                    ),
                ],
                colour.filled(),
            ))?;
        }

        // Nodes, numbered.
        for (i, node) in self.nodes.iter().enumerate() {
            if !shown[i] {
                continue;
            }
            let r = radius(i);
            let at = pixel(i);
            plot.draw(&Circle::new(at, r as i32, RGBColor(255, 247, 222).filled()))?;
            plot.draw(&Circle::new(
                at,
                r as i32,
                RGBColor(120, 90, 20).stroke_width(2),
            ))?;
            let size = (r * 0.95).clamp(10.0, 18.0);
            draw_text(
                &plot,
                &node.label,
                at,
                &font(size),
                (HPos::Center, VPos::Center),
            )?;
        }

        // Key: edge shade and width by probability.
        let key_y = height as i32 - 28;
        let mut x = 40;
        draw_text(
            &body,
            "transition probability:",
            (x, key_y),
            &font(18.0),
            (HPos::Left, VPos::Center),
        )?;
        x += 210;
        for p in [0.05f64, 0.25, 0.5, 1.0] {
            let width = (1.0 + 4.0 * p).round() as u32;
            body.draw(&PathElement::new(
                vec![(x, key_y), (x + 44, key_y)],
                edge_colour(p).stroke_width(width),
            ))?;
            draw_text(
                &body,
                &format!("{p}"),
                (x + 52, key_y),
                &font(17.0),
                (HPos::Left, VPos::Center),
            )?;
            x += 110;
        }
        draw_text(
            &body,
            "node area: visits in the corpus",
            (x + 20, key_y),
            &font(18.0),
            (HPos::Left, VPos::Center),
        )
    }
}
