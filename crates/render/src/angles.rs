//! Joint-angle traces over time, boundaries marked, before and after smoothing.

use crate::common::*;
use choreo_motion::Clip;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// The room on the right for each panel's legend, in pixels.
const LEGEND_WIDTH: u32 = 250;

/// One curve: an angle (degrees) per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleCurve {
    /// e.g. "Z rotation".
    pub label: String,
    pub degrees: Vec<f64>,
    /// Which series colour (the same component keeps its colour before and after).
    pub colour: usize,
    pub kind: CurveKind,
}

impl AngleCurve {
    /// A joint's three Euler-angle curves of one clip (unwrapped, in the joint's own
    /// channel order), labelled by axis and drawn as `kind`.
    pub fn euler(clip: &Clip, joint: usize, kind: CurveKind) -> Vec<AngleCurve> {
        let (order, traces) = clip.euler_traces(joint);
        traces
            .into_iter()
            .enumerate()
            .map(|(k, degrees)| AngleCurve {
                label: format!("{} rotation", order[k].name()),
                degrees,
                colour: k,
                kind,
            })
            .collect()
    }
}

/// Shifts each of `degrees` by whole turns to lie within 180 degrees of `reference` at
/// the same frame (frames beyond the reference's are left as they are): a smoothed
/// trace drawn on the raw trace's turn, so that the two differ only by what smoothing
/// changed, never by the whole turns two separate unwrappings can wind apart.
pub fn unwrap_to(degrees: &mut [f64], reference: &[f64]) {
    for (angle, &raw) in degrees.iter_mut().zip(reference) {
        if angle.is_finite() && raw.is_finite() {
            *angle += ((raw - *angle) / 360.0).round() * 360.0;
        }
    }
}

/// Whether a curve is the only version, or the raw or smoothed one of a pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// Drawn solid, labelled plainly.
    Single,
    /// Drawn dashed and lighter.
    Raw,
    /// Drawn solid.
    Smoothed,
}

/// How boundaries are marked on the traces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryMarks {
    /// Not drawn.
    None,
    /// A thin line across each panel.
    Lines,
    /// A short tick at the top of each panel (a rug: many boundaries stay readable).
    Ticks,
}

impl BoundaryMarks {
    /// Lines for a few boundaries, ticks above this many (lines would hide the traces).
    pub const MOST_LINES: usize = 40;

    /// Lines for up to [`Self::MOST_LINES`] boundaries, else ticks.
    pub fn for_count(boundaries: usize) -> BoundaryMarks {
        if boundaries > Self::MOST_LINES {
            BoundaryMarks::Ticks
        } else {
            BoundaryMarks::Lines
        }
    }
}

/// The boundary marks' colour: a neutral grey that no trace colour is near.
pub const BOUNDARY_MARK_COLOUR: RGBColor = RGBColor(96, 96, 96);

/// The curves of one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct AnglePanel {
    /// The panel's heading (the joint and what is measured), above its plot.
    pub joint: String,
    pub curves: Vec<AngleCurve>,
}

/// Stacked panels of joint-angle traces sharing a time axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleTracesFigure {
    pub title: String,
    /// Seconds per frame.
    pub frame_time: f64,
    pub panels: Vec<AnglePanel>,
    /// Times (seconds) of variation boundaries.
    pub boundaries_s: Vec<f64>,
    /// How they are marked (default: [`BoundaryMarks::for_count`] when drawn).
    pub boundary_marks: Option<BoundaryMarks>,
    /// A line under the title saying how the angles are drawn (empty: none).
    pub note: String,
    /// The width and one panel's height in pixels.
    pub width: u32,
    pub panel_height: u32,
}

/// A panel's heading band above its plot, in pixels.
const HEADING_BAND: u32 = 30;
/// The note's band under the title, in pixels.
const NOTE_BAND: u32 = 26;

impl AngleTracesFigure {
    pub fn new(
        title: impl Into<String>,
        frame_time: f64,
        panels: Vec<AnglePanel>,
    ) -> AngleTracesFigure {
        AngleTracesFigure {
            title: title.into(),
            frame_time,
            panels,
            boundaries_s: Vec::new(),
            boundary_marks: None,
            note: String::new(),
            width: 1400,
            panel_height: 330,
        }
    }

    /// Marks a boundary before frame `k` (the first frame of a new run): halfway
    /// between frames `k - 1` and `k`, in seconds.
    pub fn mark_boundary_before(&mut self, k: usize) {
        self.boundaries_s.push((k as f64 - 0.5) * self.frame_time);
    }

    fn duration(&self) -> f64 {
        let frames = self
            .panels
            .iter()
            .flat_map(|p| p.curves.iter().map(|c| c.degrees.len()))
            .max()
            .unwrap_or(1);
        (frames.max(2) - 1) as f64 * self.frame_time
    }

    /// How the boundaries are marked, if at all.
    fn marks(&self) -> BoundaryMarks {
        if self.boundaries_s.is_empty() {
            return BoundaryMarks::None;
        }
        self.boundary_marks
            .unwrap_or_else(|| BoundaryMarks::for_count(self.boundaries_s.len()))
    }
}

impl AngleTracesFigure {
    /// The panel's key, in the room right of its plot.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        region: &DrawingArea<DB, Shift>,
        panel: &AnglePanel,
    ) -> FigureResult<DB> {
        let (width, _) = region.dim_in_pixel();
        let x = width as i32 - LEGEND_WIDTH as i32 + 16;
        let mut y = HEADING_BAND as i32 + 16;
        let text = font(16.0);
        let left = (HPos::Left, VPos::Center);
        let marks = self.marks();
        if marks != BoundaryMarks::None {
            let (style, bottom) = match marks {
                BoundaryMarks::Ticks => (BOUNDARY_MARK_COLOUR.stroke_width(2), y - 1),
                _ => (BOUNDARY_MARK_COLOUR.mix(0.6).stroke_width(1), y + 8),
            };
            region.draw(&PathElement::new(
                vec![(x + 15, y - 8), (x + 15, bottom)],
                style,
            ))?;
            let label = format!("boundary ({})", self.boundaries_s.len());
            draw_text(region, &label, (x + 40, y), &text, left)?;
            y += 22;
        }
        for curve in &panel.curves {
            let colour = SERIES_COLOURS[curve.colour % SERIES_COLOURS.len()];
            let label = match curve.kind {
                CurveKind::Single => curve.label.clone(),
                CurveKind::Raw => format!("{} (raw)", curve.label),
                CurveKind::Smoothed => format!("{} (smoothed)", curve.label),
            };
            if curve.kind == CurveKind::Raw {
                let style = colour.mix(0.75).stroke_width(2);
                for (a, b) in [(0, 8), (12, 20), (24, 30)] {
                    region.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], style))?;
                }
            } else {
                region.draw(&PathElement::new(
                    vec![(x, y), (x + 30, y)],
                    colour.stroke_width(2),
                ))?;
            }
            draw_text(region, &label, (x + 40, y), &text, left)?;
            y += 22;
        }
        Ok(())
    }
}

impl Figure for AngleTracesFigure {
    fn size(&self) -> (u32, u32) {
        let note = if self.note.is_empty() { 0 } else { NOTE_BAND };
        (
            self.width,
            56 + note + self.panel_height * self.panels.len().max(1) as u32,
        )
    }

    fn validate(&self) -> Result<()> {
        if !(self.frame_time.is_finite() && self.frame_time > 0.0) {
            return Err(RenderError::Invalid(
                "the frame time must be positive".into(),
            ));
        }
        if self.panels.is_empty()
            || self
                .panels
                .iter()
                .all(|p| p.curves.iter().all(|c| c.degrees.is_empty()))
        {
            return Err(RenderError::Invalid("no joint-angle curve to draw".into()));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let body = titled(area, &self.title, 26.0)?;
        let body = if self.note.is_empty() {
            body
        } else {
            let (width, _) = body.dim_in_pixel();
            draw_text(
                &body,
                &self.note,
                (width as i32 / 2, (NOTE_BAND / 2) as i32 - 4),
                &font(17.0),
                (HPos::Center, VPos::Center),
            )?;
            body.margin(NOTE_BAND, 0, 0, 0)
        };
        let rows = body.split_evenly((self.panels.len(), 1));
        let duration = self.duration();
        for (index, (panel, region)) in self.panels.iter().zip(&rows).enumerate() {
            let (lo, hi) = extent(panel.curves.iter().flat_map(|c| c.degrees.iter().copied()));
            let last = index + 1 == self.panels.len();
            let mut chart = ChartBuilder::on(region)
                .margin_left(14)
                .margin_right(LEGEND_WIDTH)
                .margin_top(HEADING_BAND + 4)
                .margin_bottom(4)
                .x_label_area_size(if last { 52 } else { 26 })
                .y_label_area_size(80)
                .build_cartesian_2d(0.0..duration, padded(lo, hi, 0.08))?;
            let mut mesh = chart.configure_mesh();
            mesh.light_line_style(RGBColor(250, 250, 250))
                .bold_line_style(RGBColor(225, 225, 225))
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .y_desc("angle (degrees)")
                .label_style(font(16.0))
                .axis_desc_style(font(19.0))
                .y_labels(6);
            if last {
                mesh.x_desc("time (s)");
            }
            mesh.draw()?;
            // The heading above the plot, from its left edge: a joint's name of any
            // length is never clipped as a rotated y label would be.
            draw_text(
                region,
                &panel.joint,
                (14 + 80, (HEADING_BAND / 2 + 6) as i32),
                &bold(18.0),
                (HPos::Left, VPos::Center),
            )?;
            let range = padded(lo, hi, 0.08);
            let (bottom, boundary) = match self.marks() {
                BoundaryMarks::None => (range.end, BOUNDARY_MARK_COLOUR.stroke_width(0)),
                BoundaryMarks::Lines => {
                    (range.start, BOUNDARY_MARK_COLOUR.mix(0.6).stroke_width(1))
                }
                BoundaryMarks::Ticks => (
                    range.end - 0.07 * (range.end - range.start),
                    BOUNDARY_MARK_COLOUR.stroke_width(2),
                ),
            };
            if self.marks() != BoundaryMarks::None {
                chart.draw_series(
                    self.boundaries_s
                        .iter()
                        .map(|&t| PathElement::new(vec![(t, bottom), (t, range.end)], boundary)),
                )?;
            }
            for curve in &panel.curves {
                let colour = SERIES_COLOURS[curve.colour % SERIES_COLOURS.len()];
                let points: Vec<(f64, f64)> = curve
                    .degrees
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (i as f64 * self.frame_time, *d))
                    .collect();
                if curve.kind == CurveKind::Raw {
                    let style = colour.mix(0.75).stroke_width(2);
                    chart.draw_series(DashedLineSeries::new(points, 7, 4, style))?;
                } else {
                    chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
                }
            }
            self.draw_legend(region, panel)?;
        }
        Ok(())
    }
}
