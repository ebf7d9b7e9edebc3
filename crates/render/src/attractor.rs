//! The attractor: reference and variation trajectories, in 3-D and on the three planes,
//! with the states that label the source's units coloured by their order.

use crate::common::*;
use choreo_chaos::{sample_trajectory, ChaosError, DynamicalSystem, Sampling, StateAxis, Varier};
use plotters::coord::ranged3d::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The most states of one trajectory a panel draws (every stride-th state).
const MAX_DRAWN_STATES: usize = 20_000;
/// The most of the variation's samples a plane draws (every stride-th): past it the
/// crosses cover the plane (a 60 000-unit variation), and the legend says so.
pub const MAX_DRAWN_SAMPLES: usize = 2_000;

/// The trajectories' lines: light tints of the reference's and the variation's colours.
const REFERENCE_LINE: RGBColor = RGBColor(175, 175, 175);
const VARIATION_LINE: RGBColor = RGBColor(236, 178, 51);
/// The variation's samples: Okabe-Ito's reddish purple, which neither the orange
/// variation line nor the viridis unit states come near.
pub const SAMPLE_COLOUR: RGBColor = RGBColor(204, 121, 167);
/// The 3-D panel's tick length in pixels.
const TICK_3D: i32 = 8;

/// At most [`MAX_DRAWN_STATES`] of `points`, evenly strided from the first.
fn thinned(points: &[[f64; 3]]) -> impl Iterator<Item = &[f64; 3]> {
    let stride = points.len().div_ceil(MAX_DRAWN_STATES).max(1);
    points.iter().step_by(stride)
}

/// The longest median step between consecutive drawn states, as a fraction of the
/// states' bounding diagonal, that a line joins: past it (a long trajectory thinned to
/// states further apart than a turn of the attractor) the chords would cut across the
/// figure, so the states are drawn as dots.
pub const MAX_JOINED_STEP: f64 = 0.05;

/// Whether `states` (consecutive, as drawn) are close enough to join with a line
/// ([`MAX_JOINED_STEP`]).
pub fn joined_as_a_line(states: &[[f64; 3]]) -> bool {
    if states.len() < 3 {
        return true;
    }
    let axis = |k: usize| extent(states.iter().map(|s| s[k]));
    let diagonal = (0..3)
        .map(|k| {
            let (lo, hi) = axis(k);
            (hi - lo).powi(2)
        })
        .sum::<f64>()
        .sqrt();
    let mut steps: Vec<f64> = states
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let middle = steps.len() / 2;
    let (_, median, _) = steps.select_nth_unstable_by(middle, f64::total_cmp);
    *median <= MAX_JOINED_STEP * diagonal
}

/// A trajectory as the panels draw it ([`AttractorFigure::drawn_trajectories`]).
struct DrawnTrajectory {
    states: Vec<[f64; 3]>,
    /// Whether `states` are joined with a line ([`joined_as_a_line`]), else dots.
    joined: bool,
    colour: RGBColor,
}

/// The most states of each trajectory [`AttractorFigure::of_variation`] draws.
pub const MAX_TRAJECTORY_STATES: usize = 200_000;

/// A state that labels one source unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelledState {
    /// The unit's index in the source.
    pub unit: usize,
    pub state: [f64; 3],
}

/// Reference and variation trajectories of a 3-D system, and the labelled unit states.
#[derive(Debug, Clone, PartialEq)]
pub struct AttractorFigure {
    pub title: String,
    pub reference: Vec<[f64; 3]>,
    pub variation: Vec<[f64; 3]>,
    pub units: Vec<LabelledState>,
    /// The variation's sampled states (the ones that chose units), drawn as small marks.
    pub variation_samples: Vec<[f64; 3]>,
    pub axis_names: [String; 3],
    /// The 3-D panel's turn about the vertical axis and tilt (radians).
    pub yaw: f64,
    pub pitch: f64,
    pub size: (u32, u32),
}

impl AttractorFigure {
    pub fn new(
        title: impl Into<String>,
        reference: Vec<[f64; 3]>,
        variation: Vec<[f64; 3]>,
        units: Vec<LabelledState>,
    ) -> AttractorFigure {
        AttractorFigure {
            title: title.into(),
            reference,
            variation,
            units,
            variation_samples: Vec::new(),
            axis_names: StateAxis::ALL.map(|axis| axis.name().into()),
            yaw: -0.95,
            pitch: 0.25,
            size: (1400, 1260),
        }
    }

    /// The figure of a variation (what `choreo plot attractor` draws and the studio
    /// exports): the reference and variation trajectories over the same span at every
    /// integration step (every k-th when that would pass [`MAX_TRAJECTORY_STATES`]), the
    /// variation's samples, and the labelled unit states, titled by the system, its
    /// parameters and both initial conditions.
    pub fn of_variation(
        varier: &Varier,
        ic: [f64; 3],
        length: usize,
    ) -> Result<AttractorFigure, ChaosError> {
        let wrapping = varier.wrapping();
        let system = wrapping.system;
        let units = varier.source_units();
        let stride = wrapping.sampling.stride;
        let steps = (units.max(length).max(1) - 1) * stride + 1;
        let every = steps.div_ceil(MAX_TRAJECTORY_STATES).max(1);
        let fine = Sampling {
            stride: every,
            ..wrapping.sampling
        };
        let span = |n: usize| (n.max(1) - 1) * stride / every + 1;
        let reference = sample_trajectory(&system, wrapping.reference_ic, &fine, span(units))?;
        let variation = sample_trajectory(&system, ic, &fine, span(length))?;
        let samples = sample_trajectory(&system, ic, &wrapping.sampling, length)?;
        let labelled = varier
            .labels()
            .iter()
            .enumerate()
            .map(|(unit, state)| LabelledState {
                unit,
                state: *state,
            })
            .collect();
        let triple = |v: [f64; 3]| v.map(tick).join(", ");
        let mut figure = AttractorFigure::new(
            format!(
                "{} ({}): reference from ({}), variation from ({})",
                system.name(),
                triple(system.params()),
                triple(wrapping.reference_ic),
                triple(ic)
            ),
            reference,
            variation,
            labelled,
        );
        figure.variation_samples = samples;
        Ok(figure)
    }

    /// Every how many of the variation's samples a plane draws ([`MAX_DRAWN_SAMPLES`]).
    fn sample_stride(&self) -> usize {
        self.variation_samples
            .len()
            .div_ceil(MAX_DRAWN_SAMPLES)
            .max(1)
    }

    fn axis_range(&self, axis: StateAxis) -> std::ops::Range<f64> {
        let (lo, hi) = extent(
            self.reference
                .iter()
                .chain(&self.variation)
                .chain(self.units.iter().map(|u| &u.state))
                .map(|s| axis.of(s)),
        );
        padded(lo, hi, 0.04)
    }

    fn unit_colour(&self, unit: usize) -> RGBColor {
        let last = self.units.iter().map(|u| u.unit).max().unwrap_or(0).max(1);
        viridis(unit as f64 / last as f64)
    }

    /// The radius of a unit state's dot: smaller when there are many.
    fn dot_radius(&self) -> i32 {
        match self.units.len() {
            0..=150 => 4,
            151..=600 => 3,
            _ => 2,
        }
    }

    /// Which units get a number beside their dot (about a dozen, evenly by order).
    fn labelled(&self) -> Vec<usize> {
        let count = self.units.len();
        let every = count.div_ceil(10).max(1);
        (0..count)
            .filter(|i| i % every == 0 || *i + 1 == count)
            .collect()
    }

    /// The reference and the variation as every panel draws them: thinned, and joined as
    /// a line or drawn as dots, worked out once for the four panels.
    fn drawn_trajectories(&self) -> [DrawnTrajectory; 2] {
        [
            (&self.reference, REFERENCE_LINE),
            (&self.variation, VARIATION_LINE),
        ]
        .map(|(states, colour)| {
            let states: Vec<[f64; 3]> = thinned(states).copied().collect();
            DrawnTrajectory {
                joined: joined_as_a_line(&states),
                states,
                colour,
            }
        })
    }

    fn draw_plane<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (a, b): (StateAxis, StateAxis),
        trajectories: &[DrawnTrajectory],
    ) -> FigureResult<DB> {
        let name = |axis: StateAxis| self.axis_names[axis.index()].as_str();
        let caption = format!("{}–{} plane", name(a), name(b));
        let mut chart = ChartBuilder::on(area)
            .caption(caption, font(22.0))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(62)
            .build_cartesian_2d(self.axis_range(a), self.axis_range(b))?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(248, 248, 248))
            .bold_line_style(RGBColor(225, 225, 225))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .x_desc(name(a))
            .y_desc(name(b))
            .label_style(font(16.0))
            .axis_desc_style(font(19.0))
            .x_labels(6)
            .y_labels(6)
            .draw()?;
        for trajectory in trajectories {
            let points = trajectory.states.iter().map(|p| (a.of(p), b.of(p)));
            let colour = trajectory.colour;
            if trajectory.joined {
                chart.draw_series(LineSeries::new(points, colour.stroke_width(1)))?;
            } else {
                chart.draw_series(points.map(|p| Circle::new(p, 1, colour.filled())))?;
            }
        }
        let stride = self.sample_stride();
        chart.draw_series(
            self.variation_samples
                .iter()
                .step_by(stride)
                .map(|s| Cross::new((a.of(s), b.of(s)), 3, SAMPLE_COLOUR.stroke_width(2))),
        )?;
        chart.draw_series(self.units.iter().map(|u| {
            Circle::new(
                (a.of(&u.state), b.of(&u.state)),
                self.dot_radius(),
                self.unit_colour(u.unit).filled(),
            )
        }))?;
        for i in self.labelled() {
            let u = &self.units[i];
            chart.draw_series(std::iter::once(Text::new(
                format!("{}", u.unit),
                (a.of(&u.state), b.of(&u.state)),
                font(14.0).pos(Pos::new(HPos::Left, VPos::Bottom)),
            )))?;
        }
        Ok(())
    }

    fn draw_3d<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        trajectories: &[DrawnTrajectory],
    ) -> FigureResult<DB> {
        // Chart axes: (state x, state z, state y), so the third state variable is up.
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("3-D ({} up)", self.axis_names[StateAxis::Z.index()]),
                font(22.0),
            )
            .margin(16)
            .build_cartesian_3d(
                self.axis_range(StateAxis::X),
                self.axis_range(StateAxis::Z),
                self.axis_range(StateAxis::Y),
            )?;
        chart.with_projection(|mut projection| {
            projection.yaw = self.yaw;
            projection.pitch = self.pitch;
            projection.scale = 0.85;
            projection.into_matrix()
        });
        chart
            .configure_axes()
            .light_grid_style(RGBColor(246, 246, 246))
            .bold_grid_style(RGBColor(215, 215, 215))
            .label_style(font(14.0))
            .tick_size(TICK_3D)
            .max_light_lines(1)
            .x_formatter(&|v| tick(*v))
            .y_formatter(&|v| tick(*v))
            .z_formatter(&|v| tick(*v))
            .draw()?;
        for trajectory in trajectories {
            let points = trajectory
                .states
                .iter()
                .map(|p| (StateAxis::X.of(p), StateAxis::Z.of(p), StateAxis::Y.of(p)));
            let colour = trajectory.colour;
            if trajectory.joined {
                chart.draw_series(LineSeries::new(points, colour.stroke_width(1)))?;
            } else {
                chart.draw_series(points.map(|p| Circle::new(p, 1, colour.filled())))?;
            }
        }
        chart.draw_series(self.units.iter().map(|u| {
            Circle::new(
                (
                    StateAxis::X.of(&u.state),
                    StateAxis::Z.of(&u.state),
                    StateAxis::Y.of(&u.state),
                ),
                self.dot_radius(),
                self.unit_colour(u.unit).filled(),
            )
        }))?;
        self.name_3d_axes(&chart)
    }

    /// Each axis's name beside the 3-D box's edge that carries its tick labels (the
    /// edge plotters chooses: on the back walls, nearest the viewer, then lowest on
    /// the screen), beyond the labels, on the side they are drawn.
    fn name_3d_axes<DB: DrawingBackend>(
        &self,
        chart: &ChartContext<DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>,
    ) -> FigureResult<DB> {
        let coord = chart.as_coord_spec();
        // As the chart was built: state x, z (up) and y.
        let ranges = [
            self.axis_range(StateAxis::X),
            self.axis_range(StateAxis::Z),
            self.axis_range(StateAxis::Y),
        ];
        let depth = |p: [f64; 3]| coord.projected_depth(&p[0], &p[1], &p[2]);
        let pixel = |p: [f64; 3]| coord.translate(&(p[0], p[1], p[2]));
        let start = ranges.clone().map(|r| r.start);
        // Each back wall's position along its axis.
        let back: [f64; 3] = std::array::from_fn(|i| {
            let mut other = start;
            other[i] = ranges[i].end;
            if depth(start) >= depth(other) {
                ranges[i].start
            } else {
                ranges[i].end
            }
        });
        let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
        let middle = (
            (x_pixels.start + x_pixels.end) / 2,
            (y_pixels.start + y_pixels.end) / 2,
        );
        // Chart axes (x, y, z) are the state's (x, z, y): z is up.
        let names = [
            self.axis_names[StateAxis::X.index()].as_str(),
            self.axis_names[StateAxis::Z.index()].as_str(),
            self.axis_names[StateAxis::Y.index()].as_str(),
        ];
        for (axis, name) in names.iter().enumerate() {
            let mut edges: Vec<([f64; 3], [f64; 3])> = Vec::new();
            for i in (0..3).filter(|&i| i != axis) {
                let j = 3 - axis - i;
                for end in [ranges[j].start, ranges[j].end] {
                    let mut a = [0.0; 3];
                    a[i] = back[i];
                    a[j] = end;
                    a[axis] = ranges[axis].start;
                    let mut b = a;
                    b[axis] = ranges[axis].end;
                    edges.push((a, b));
                }
            }
            let Some((a, b)) = edges
                .into_iter()
                .min_by_key(|&(a, b)| (depth(a) + depth(b), pixel(a).1 + pixel(b).1))
            else {
                continue;
            };
            // The side plotters puts the tick labels on (as its draw_axis_ticks does).
            let (begin, end) = (pixel(a), pixel(b));
            let along = (end.0 - begin.0, end.1 - begin.1);
            let x_dir = if begin.0 < middle.0 { -1 } else { 1 };
            let y_dir = if begin.1 < middle.1 { -1 } else { 1 };
            let sideways = (x_dir * along.0).abs() < (y_dir * along.1).abs();
            let mid: [f64; 3] = std::array::from_fn(|k| (a[k] + b[k]) / 2.0);
            let (offset, anchor) = if sideways {
                (
                    (x_dir * (3 * TICK_3D + 44), 0),
                    Pos::new(
                        if x_dir < 0 { HPos::Right } else { HPos::Left },
                        VPos::Center,
                    ),
                )
            } else {
                (
                    (0, y_dir * (3 * TICK_3D + 22)),
                    Pos::new(
                        HPos::Center,
                        if y_dir < 0 { VPos::Bottom } else { VPos::Top },
                    ),
                )
            };
            let label = EmptyElement::at((mid[0], mid[1], mid[2]))
                + Text::new(name.to_string(), offset, font(19.0).pos(anchor));
            chart.plotting_area().draw(&label)?;
        }
        Ok(())
    }

    fn draw_key<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let (width, height) = area.dim_in_pixel();
        let y = height as i32 / 2;
        let mut x = 30;
        for (label, colour) in [
            ("reference trajectory", REFERENCE_COLOUR),
            ("variation trajectory", VARIATION_COLOUR),
        ] {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 40, y)],
                colour.stroke_width(3),
            ))?;
            draw_text(
                area,
                label,
                (x + 50, y),
                &font(19.0),
                (HPos::Left, VPos::Center),
            )?;
            x += 300;
        }
        if !self.variation_samples.is_empty() {
            area.draw(&Cross::new((x + 10, y), 5, SAMPLE_COLOUR.stroke_width(2)))?;
            draw_text(
                area,
                "variation samples",
                (x + 24, y),
                &font(19.0),
                (HPos::Left, VPos::Center),
            )?;
            let stride = self.sample_stride();
            if stride > 1 {
                draw_text(
                    area,
                    &format!("(every {} drawn)", ordinal(stride)),
                    (x + 24, y + 20),
                    &font(15.0),
                    (HPos::Left, VPos::Center),
                )?;
            }
            x += 230;
        }
        draw_text(
            area,
            "unit states by order in the source: first",
            (x, y),
            &font(19.0),
            (HPos::Left, VPos::Center),
        )?;
        let bar_x = x + 380;
        let bar_width = (width as i32 - bar_x - 80).clamp(60, 200);
        for i in 0..bar_width {
            let colour = viridis(i as f64 / (bar_width - 1) as f64);
            area.draw(&PathElement::new(
                vec![(bar_x + i, y - 9), (bar_x + i, y + 9)],
                colour.stroke_width(1),
            ))?;
        }
        draw_text(
            area,
            "last",
            (bar_x + bar_width + 8, y),
            &font(19.0),
            (HPos::Left, VPos::Center),
        )
    }
}

impl Figure for AttractorFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn validate(&self) -> Result<()> {
        if self.reference.is_empty() && self.variation.is_empty() {
            return Err(RenderError::Invalid(
                "the attractor has no trajectory".into(),
            ));
        }
        let finite = self
            .reference
            .iter()
            .chain(&self.variation)
            .chain(self.units.iter().map(|u| &u.state))
            .all(|s| s.iter().all(|v| v.is_finite()));
        if !finite {
            return Err(RenderError::Invalid(
                "a trajectory has non-finite states".into(),
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let body = titled(area, &self.title, 26.0)?;
        let (_, height) = body.dim_in_pixel();
        let (panels, key) = body.split_vertically(height - 50);
        let quarters = panels.split_evenly((2, 2));
        let trajectories = self.drawn_trajectories();
        self.draw_3d(&quarters[0], &trajectories)?;
        self.draw_plane(&quarters[1], (StateAxis::X, StateAxis::Y), &trajectories)?;
        self.draw_plane(&quarters[2], (StateAxis::X, StateAxis::Z), &trajectories)?;
        self.draw_plane(&quarters[3], (StateAxis::Y, StateAxis::Z), &trajectories)?;
        self.draw_key(&key)
    }
}

/// `2nd`, `3rd`, `31st`, `12th`: how the legend counts a stride.
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_chaos::System;

    #[test]
    fn a_plane_draws_at_most_its_share_of_samples() {
        let mut figure = AttractorFigure::new("t", Vec::new(), Vec::new(), Vec::new());
        figure.variation_samples = vec![[0.0; 3]; MAX_DRAWN_SAMPLES];
        assert_eq!(figure.sample_stride(), 1);
        figure.variation_samples = vec![[0.0; 3]; 60_000];
        assert_eq!(figure.sample_stride(), 30);
    }

    #[test]
    fn strides_are_counted_as_ordinals() {
        let said: Vec<String> = [2, 3, 4, 11, 12, 13, 21, 22, 23, 30, 101, 111]
            .map(ordinal)
            .to_vec();
        assert_eq!(
            said,
            [
                "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd", "30th",
                "101st", "111th"
            ]
        );
    }

    #[test]
    fn a_trajectory_thinned_past_its_turns_is_drawn_as_dots() {
        let lorenz = System::default();
        let fine = Sampling::default();
        let states = sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &fine, 4000).unwrap();
        assert!(
            joined_as_a_line(&states),
            "every step of 0.01 time units joins"
        );
        let coarse: Vec<[f64; 3]> = states.iter().step_by(40).copied().collect();
        assert!(
            !joined_as_a_line(&coarse),
            "every 0.4 time units cuts across"
        );
        assert!(joined_as_a_line(&states[..2]));
    }
}
