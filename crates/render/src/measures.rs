//! Measures against a logarithmic parameter (a variation's initial-condition offset),
//! one curve a method: one block of panels a group (a system, mapping and unit), headed
//! by the group's name, its measures laid out [`MeasuresFigure::columns`] to a line,
//! each panel's y axis labelled with its measure and unit; flat reference lines (the
//! source, the corpus). The offset axis is ticked at whole decades only, every label
//! written the same way (10⁻³, 10⁻², ..., 1).

use crate::common::*;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// One curve: a measure at each parameter value (values <= 0 cannot go on the
/// logarithmic axis and are left out).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureCurve {
    /// The legend's label, e.g. "chaos, interp".
    pub label: String,
    /// Which series colour.
    pub colour: usize,
    /// Dashed (a baseline) or solid.
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

/// A flat line across a panel: a reference value.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceLine {
    pub label: String,
    pub value: f64,
    /// Grey when false, dotted black when true.
    pub dotted: bool,
}

/// One panel: a measure of one group.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurePanel {
    /// The measure's name (the panel's caption).
    pub measure: String,
    /// The y axis's label: what is measured and in which unit, e.g.
    /// "Fréchet distance (z-score²)".
    pub y_label: String,
    pub curves: Vec<MeasureCurve>,
    pub references: Vec<ReferenceLine>,
}

/// The panels of one group.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureRow {
    /// The group's label, e.g. "lorenz, nearest, frame" (the block's heading).
    pub label: String,
    pub panels: Vec<MeasurePanel>,
}

/// The blocks of measures against the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuresFigure {
    pub title: String,
    /// The parameter's name, under each block's bottom line of panels.
    pub x_label: String,
    pub rows: Vec<MeasureRow>,
    /// At most this many panels side by side (3: six measures in two lines).
    pub columns: usize,
    /// One panel's width and height, in pixels.
    pub panel_width: u32,
    pub panel_height: u32,
}

/// Text sizes in pixels: at the figure's own width (about 1.4k pixels across three
/// panels) placed 7 inches wide, the tick labels print at about 7 points.
const TITLE_SIZE: f64 = 28.0;
const LEGEND_SIZE: f64 = 21.0;
const HEADING_SIZE: f64 = 23.0;
const CAPTION_SIZE: f64 = 22.0;
const AXIS_LABEL_SIZE: f64 = 20.0;
const TICK_SIZE: f64 = 19.0;
/// A line of the legend and a group's heading band, in pixels.
const LEGEND_LINE: u32 = 32;
const HEADING_BAND: u32 = 40;
/// The figure's margin left and right.
const SIDE_MARGIN: u32 = 16;

/// A text's width in pixels, estimated (DejaVu Sans averages well under 0.6 em a
/// character), so that the size can be known before drawing.
fn text_width(text: &str, size: f64) -> i32 {
    (text.chars().count() as f64 * size * 0.6).ceil() as i32
}

impl MeasuresFigure {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        rows: Vec<MeasureRow>,
    ) -> Self {
        MeasuresFigure {
            title: title.into(),
            x_label: x_label.into(),
            rows,
            columns: 3,
            panel_width: 460,
            panel_height: 340,
        }
    }

    /// Panels side by side: the most any group has, at most `columns`.
    fn line_width(&self) -> usize {
        let most = self.rows.iter().map(|r| r.panels.len()).max().unwrap_or(0);
        most.clamp(1, self.columns.max(1))
    }

    /// Lines of panels a group takes.
    fn lines_of(&self, row: &MeasureRow) -> usize {
        row.panels.len().div_ceil(self.line_width()).max(1)
    }

    /// The decades the positive parameter values span.
    fn x_range(&self) -> std::ops::Range<f64> {
        let (lo, hi) = extent(
            self.rows
                .iter()
                .flat_map(|r| &r.panels)
                .flat_map(|p| &p.curves)
                .flat_map(|c| c.points.iter())
                .filter(|(x, _)| *x > 0.0)
                .map(|(x, _)| x.log10()),
        );
        // At least one decade wide, so that a single offset still has a labelled decade.
        let (lo, hi) = if hi - lo < 1.0 {
            let mid = (lo + hi) / 2.0;
            (mid - 0.5, mid + 0.5)
        } else {
            (lo, hi)
        };
        padded(lo, hi, 0.06)
    }

    /// Every legend entry, in first-seen order: the curves, then the reference lines.
    fn legend_entries(&self) -> Vec<(String, LegendLook)> {
        let mut entries: Vec<(String, LegendLook)> = Vec::new();
        let panels = || self.rows.iter().flat_map(|r| &r.panels);
        for curve in panels().flat_map(|p| &p.curves) {
            if !entries.iter().any(|(label, _)| *label == curve.label) {
                entries.push((
                    curve.label.clone(),
                    LegendLook::Curve {
                        colour: curve.colour,
                        dashed: curve.dashed,
                    },
                ));
            }
        }
        for line in panels().flat_map(|p| &p.references) {
            if !entries.iter().any(|(label, _)| *label == line.label) {
                entries.push((
                    line.label.clone(),
                    LegendLook::Reference {
                        dotted: line.dotted,
                    },
                ));
            }
        }
        entries
    }

    /// Each legend entry's position (x, line) for a figure `width` pixels wide.
    fn legend_layout(&self, width: i32) -> Vec<(String, LegendLook, i32, u32)> {
        let mut x = SIDE_MARGIN as i32;
        let mut line = 0;
        let mut placed = Vec::new();
        for (label, look) in self.legend_entries() {
            let item_width = 44 + text_width(&label, LEGEND_SIZE) + 24;
            if x + item_width > width - SIDE_MARGIN as i32 && x > SIDE_MARGIN as i32 {
                x = SIDE_MARGIN as i32;
                line += 1;
            }
            placed.push((label, look, x, line));
            x += item_width;
        }
        placed
    }

    fn legend_height(&self, width: i32) -> u32 {
        let lines = self
            .legend_layout(width)
            .last()
            .map_or(0, |(.., line)| line + 1);
        lines * LEGEND_LINE + 8
    }

    fn draw_legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let text = font(LEGEND_SIZE);
        let left = (HPos::Left, VPos::Center);
        let (width, _) = area.dim_in_pixel();
        for (label, look, x, line) in self.legend_layout(width as i32) {
            let y = (line * LEGEND_LINE + LEGEND_LINE / 2) as i32;
            match look {
                LegendLook::Curve { colour, dashed } => {
                    let colour = SERIES_COLOURS[colour % SERIES_COLOURS.len()];
                    if dashed {
                        for (a, b) in [(0, 8), (12, 20), (24, 32)] {
                            area.draw(&PathElement::new(
                                vec![(x + a, y), (x + b, y)],
                                colour.stroke_width(3),
                            ))?;
                        }
                    } else {
                        area.draw(&PathElement::new(
                            vec![(x, y), (x + 32, y)],
                            colour.stroke_width(3),
                        ))?;
                    }
                    area.draw(&Circle::new((x + 16, y), 4, colour.filled()))?;
                }
                LegendLook::Reference { dotted } => draw_reference_sample(area, (x, y), dotted)?,
            }
            draw_text(area, &label, (x + 42, y), &text, left)?;
        }
        Ok(())
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
enum LegendLook {
    Curve { colour: usize, dashed: bool },
    Reference { dotted: bool },
}

fn reference_style(dotted: bool) -> ShapeStyle {
    if dotted {
        BLACK.stroke_width(2)
    } else {
        REFERENCE_COLOUR.stroke_width(2)
    }
}

fn draw_reference_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    dotted: bool,
) -> FigureResult<DB> {
    if dotted {
        for a in (0..32).step_by(6) {
            area.draw(&PathElement::new(
                vec![(x + a, y), (x + a + 2, y)],
                reference_style(true),
            ))?;
        }
        Ok(())
    } else {
        area.draw(&PathElement::new(
            vec![(x, y), (x + 32, y)],
            reference_style(false),
        ))
    }
}

/// The whole decades within `range` (of log10 values); every other one, or fewer,
/// when there are more than `most`, so that the labels do not crowd.
fn decades(range: &std::ops::Range<f64>, most: usize) -> Vec<f64> {
    let all: Vec<f64> = ((range.start.ceil() as i64)..=(range.end.floor() as i64))
        .map(|k| k as f64)
        .collect();
    let step = all.len().div_ceil(most.max(1)).max(1);
    all.into_iter().step_by(step).collect()
}

/// The light grid lines of a logarithmic axis: 2 to 9 times each decade, within `range`.
fn minor_decades(range: &std::ops::Range<f64>) -> Vec<f64> {
    ((range.start.floor() as i64)..=(range.end.floor() as i64))
        .flat_map(|k| (2..10).map(move |m| k as f64 + (m as f64).log10()))
        .filter(|v| range.contains(v))
        .collect()
}

/// `10^k` written as a power of ten, `10⁻³`, the same way for every decade (`1` for
/// 10^0, `10` for 10^1).
pub fn decade(k: f64) -> String {
    let k = k.round() as i64;
    match k {
        0 => "1".into(),
        1 => "10".into(),
        _ => {
            const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
            let mut text = String::from("10");
            if k < 0 {
                text.push('⁻');
            }
            for digit in k.unsigned_abs().to_string().bytes() {
                text.push(DIGITS[(digit - b'0') as usize]);
            }
            text
        }
    }
}

/// The offset axis (log10 of the offset): ticked and gridded at the whole decades
/// given, lightly at 2 to 9 times each.
struct DecadeAxis {
    range: std::ops::Range<f64>,
    decades: Vec<f64>,
    minor: Vec<f64>,
}

impl Ranged for DecadeAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.range.end - self.range.start;
        if span <= 0.0 {
            return (limit.0 + limit.1) / 2;
        }
        let t = (value - self.range.start) / span;
        limit.0 + (t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.decades.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.clone()
    }
}

impl Figure for MeasuresFigure {
    fn size(&self) -> (u32, u32) {
        let width = self.panel_width * self.line_width() as u32 + 2 * SIDE_MARGIN;
        let lines: usize = self.rows.iter().map(|r| self.lines_of(r)).sum();
        let title = if self.title.is_empty() {
            0
        } else {
            (TITLE_SIZE * 1.9).round() as u32
        };
        (
            width,
            title
                + self.legend_height(width as i32)
                + (HEADING_BAND * self.rows.len() as u32)
                + self.panel_height * lines.max(1) as u32
                + 8,
        )
    }

    fn validate(&self) -> Result<()> {
        let drawable = self
            .rows
            .iter()
            .flat_map(|r| &r.panels)
            .flat_map(|p| &p.curves)
            .any(|c| c.points.iter().any(|(x, y)| *x > 0.0 && y.is_finite()));
        if !drawable {
            return Err(RenderError::Invalid(
                "no measure at a positive parameter value to draw".into(),
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let body = titled(area, &self.title, TITLE_SIZE)?;
        let (width, _) = body.dim_in_pixel();
        let (legend, mut rest) = body.split_vertically(self.legend_height(width as i32));
        self.draw_legend(&legend)?;
        let columns = self.line_width();
        let x_range = self.x_range();
        let bold_x = decades(&x_range, (self.panel_width / 70).max(2) as usize);
        let light_x = minor_decades(&x_range);
        for row in &self.rows {
            let lines = self.lines_of(row);
            let (block, below) =
                rest.split_vertically(HEADING_BAND + self.panel_height * lines as u32);
            rest = below;
            let (heading, panels) = block.split_vertically(HEADING_BAND);
            draw_text(
                &heading,
                &row.label,
                (SIDE_MARGIN as i32, (HEADING_BAND / 2 + 4) as i32),
                &bold(HEADING_SIZE),
                (HPos::Left, VPos::Center),
            )?;
            heading.draw(&PathElement::new(
                vec![
                    (SIDE_MARGIN as i32, HEADING_BAND as i32 - 2),
                    ((width - SIDE_MARGIN) as i32, HEADING_BAND as i32 - 2),
                ],
                FLOOR_COLOUR.stroke_width(1),
            ))?;
            let panels = panels.margin(0, 0, SIDE_MARGIN, SIDE_MARGIN);
            let cells = panels.split_evenly((lines, columns));
            for (i, panel) in row.panels.iter().enumerate() {
                let region = &cells[i];
                let values = panel
                    .curves
                    .iter()
                    .flat_map(|curve| curve.points.iter())
                    .filter(|(x, _)| *x > 0.0)
                    .map(|(_, y)| *y)
                    .chain(panel.references.iter().map(|l| l.value));
                let (lo, hi) = extent(values);
                let y_range = padded(lo.min(0.0), hi, 0.08);
                // The x axis's name under the block's bottom line of panels only.
                let bottom = i / columns + 1 == lines || i + columns >= row.panels.len();
                let mut builder = ChartBuilder::on(region);
                builder
                    .margin_top(6)
                    .margin_bottom(if bottom { 4 } else { 12 })
                    .margin_left(4)
                    .margin_right(18)
                    .x_label_area_size(if bottom { 58 } else { 34 })
                    .y_label_area_size(86)
                    .caption(&panel.measure, bold(CAPTION_SIZE));
                let mut chart = builder.build_cartesian_2d(
                    DecadeAxis {
                        range: x_range.clone(),
                        decades: bold_x.clone(),
                        minor: light_x.clone(),
                    },
                    y_range,
                )?;
                let mut mesh = chart.configure_mesh();
                mesh.light_line_style(RGBColor(244, 244, 244))
                    .bold_line_style(RGBColor(222, 222, 222))
                    .x_label_formatter(&|v| decade(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .label_style(font(TICK_SIZE))
                    .axis_desc_style(font(AXIS_LABEL_SIZE))
                    .y_labels(5)
                    .y_desc(panel.y_label.as_str());
                if bottom {
                    mesh.x_desc(self.x_label.as_str());
                }
                mesh.draw()?;
                for line in &panel.references {
                    if !line.value.is_finite() {
                        continue;
                    }
                    let ends = vec![(x_range.start, line.value), (x_range.end, line.value)];
                    if line.dotted {
                        chart.draw_series(DashedLineSeries::new(
                            ends,
                            2,
                            4,
                            reference_style(true),
                        ))?;
                    } else {
                        chart.draw_series(LineSeries::new(ends, reference_style(false)))?;
                    }
                }
                for curve in &panel.curves {
                    let colour = SERIES_COLOURS[curve.colour % SERIES_COLOURS.len()];
                    let points: Vec<(f64, f64)> = curve
                        .points
                        .iter()
                        .filter(|(x, y)| *x > 0.0 && y.is_finite())
                        .map(|(x, y)| (x.log10(), *y))
                        .collect();
                    if curve.dashed {
                        chart.draw_series(DashedLineSeries::new(
                            points.clone(),
                            8,
                            5,
                            colour.stroke_width(3),
                        ))?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(3)))?;
                    }
                    chart
                        .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> MeasuresFigure {
        let curve = |label: &str, colour, dashed, scale: f64| MeasureCurve {
            label: label.into(),
            colour,
            dashed,
            points: [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
                .iter()
                .enumerate()
                .map(|(i, &x)| (x, scale * (i as f64 + 1.0)))
                .collect(),
        };
        let panel = |measure: &str| MeasurePanel {
            measure: measure.into(),
            y_label: format!("{measure} (units)"),
            curves: vec![
                curve("chaos, raw", 0, false, 1.0),
                curve("shuffle, raw", 0, true, 2.0),
            ],
            references: vec![ReferenceLine {
                label: "source".into(),
                value: 1.5,
                dotted: false,
            }],
        };
        MeasuresFigure::new(
            "measures",
            "offset",
            vec![MeasureRow {
                label: "lorenz".into(),
                panels: vec![panel("FID_k"), panel("Div_k")],
            }],
        )
    }

    #[test]
    fn draws_every_panel() {
        let image = render_rgb(&figure()).unwrap();
        let (width, height) = figure().size();
        assert_eq!((image.width, image.height), (width, height));
        // Both series colours' strokes and the grey reference are drawn.
        let colour = SERIES_COLOURS[0];
        assert!(image.count_of([colour.0, colour.1, colour.2]) > 500);
        assert!(image.count_of([REFERENCE_COLOUR.0, REFERENCE_COLOUR.1, REFERENCE_COLOUR.2]) > 300);
    }

    #[test]
    fn nothing_to_draw_is_refused() {
        let mut empty = figure();
        for panel in &mut empty.rows[0].panels {
            for curve in &mut panel.curves {
                curve.points.retain(|(x, _)| *x <= 0.0);
            }
        }
        assert!(render_rgb(&empty).is_err());
    }
}
