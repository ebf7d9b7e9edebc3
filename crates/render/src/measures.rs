//! Measures against a logarithmic parameter (a variation's initial-condition offset),
//! one curve a method: a grid of panels, one measure a column and one group (a system,
//! mapping and unit) a row, with flat reference lines (the source, the corpus).

use crate::common::*;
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
    /// The measure's name (the column's header).
    pub measure: String,
    pub curves: Vec<MeasureCurve>,
    pub references: Vec<ReferenceLine>,
}

/// A row of panels for one group.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureRow {
    /// The group's label, e.g. "lorenz, nearest, frame".
    pub label: String,
    pub panels: Vec<MeasurePanel>,
}

/// The grid of measures against the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuresFigure {
    pub title: String,
    /// The parameter's name, under the bottom row.
    pub x_label: String,
    pub rows: Vec<MeasureRow>,
    /// One panel's width and height, in pixels.
    pub panel_width: u32,
    pub panel_height: u32,
}

/// The legend band's height above the panels.
const LEGEND_HEIGHT: u32 = 64;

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
            panel_width: 420,
            panel_height: 300,
        }
    }

    fn columns(&self) -> usize {
        self.rows.iter().map(|r| r.panels.len()).max().unwrap_or(0)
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
        padded(lo, hi, 0.05)
    }

    /// Every distinct curve label with its look, in first-seen order.
    fn legend(&self) -> Vec<(String, usize, bool)> {
        let mut seen: Vec<(String, usize, bool)> = Vec::new();
        for curve in self
            .rows
            .iter()
            .flat_map(|r| &r.panels)
            .flat_map(|p| &p.curves)
        {
            if !seen.iter().any(|(label, ..)| *label == curve.label) {
                seen.push((curve.label.clone(), curve.colour, curve.dashed));
            }
        }
        seen
    }

    fn draw_legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let text = font(16.0);
        let left = (HPos::Left, VPos::Center);
        let (width, _) = area.dim_in_pixel();
        let mut x = 20;
        let mut y = 16;
        let mut entries: Vec<(String, LegendLook)> = self
            .legend()
            .into_iter()
            .map(|(label, colour, dashed)| (label, LegendLook::Curve { colour, dashed }))
            .collect();
        let mut references: Vec<(String, bool)> = Vec::new();
        for line in self
            .rows
            .iter()
            .flat_map(|r| &r.panels)
            .flat_map(|p| &p.references)
        {
            if !references.iter().any(|(l, _)| *l == line.label) {
                references.push((line.label.clone(), line.dotted));
            }
        }
        entries.extend(
            references
                .into_iter()
                .map(|(label, dotted)| (label, LegendLook::Reference { dotted })),
        );
        for (label, look) in entries {
            let item_width = 50 + 9 * label.len() as i32;
            if x + item_width > width as i32 - 10 {
                x = 20;
                y += 24;
            }
            match look {
                LegendLook::Curve { colour, dashed } => {
                    let colour = SERIES_COLOURS[colour % SERIES_COLOURS.len()];
                    if dashed {
                        for (a, b) in [(0, 8), (12, 20), (24, 30)] {
                            area.draw(&PathElement::new(
                                vec![(x + a, y), (x + b, y)],
                                colour.stroke_width(2),
                            ))?;
                        }
                    } else {
                        area.draw(&PathElement::new(
                            vec![(x, y), (x + 30, y)],
                            colour.stroke_width(3),
                        ))?;
                    }
                }
                LegendLook::Reference { dotted } => draw_reference_sample(area, (x, y), dotted)?,
            }
            draw_text(area, &label, (x + 38, y), &text, left)?;
            x += item_width;
        }
        Ok(())
    }
}

/// How a legend entry is drawn.
enum LegendLook {
    Curve { colour: usize, dashed: bool },
    Reference { dotted: bool },
}

fn reference_style(dotted: bool) -> ShapeStyle {
    if dotted {
        BLACK.stroke_width(1)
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
        for a in (0..30).step_by(5) {
            area.draw(&PathElement::new(
                vec![(x + a, y), (x + a + 2, y)],
                reference_style(true),
            ))?;
        }
        Ok(())
    } else {
        area.draw(&PathElement::new(
            vec![(x, y), (x + 30, y)],
            reference_style(false),
        ))
    }
}

/// `10^k` as a short label.
fn decade(value: f64) -> String {
    let rounded = value.round();
    if (value - rounded).abs() < 1e-6 {
        format!("1e{}", rounded as i64)
    } else {
        tick(10f64.powf(value))
    }
}

impl Figure for MeasuresFigure {
    fn size(&self) -> (u32, u32) {
        let columns = self.columns().max(1) as u32;
        let rows = self.rows.len().max(1) as u32;
        (
            self.panel_width * columns + 60,
            52 + LEGEND_HEIGHT + self.panel_height * rows,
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
        let body = titled(area, &self.title, 24.0)?;
        let (legend, grid) = body.split_vertically(LEGEND_HEIGHT);
        self.draw_legend(&legend)?;
        let grid = grid.margin(0, 0, 60, 0);
        let columns = self.columns().max(1);
        let cells = grid.split_evenly((self.rows.len().max(1), columns));
        let x_range = self.x_range();
        for (r, row) in self.rows.iter().enumerate() {
            for (c, panel) in row.panels.iter().enumerate() {
                let region = &cells[r * columns + c];
                let values = panel
                    .curves
                    .iter()
                    .flat_map(|curve| curve.points.iter())
                    .filter(|(x, _)| *x > 0.0)
                    .map(|(_, y)| *y)
                    .chain(panel.references.iter().map(|l| l.value));
                let (lo, hi) = extent(values);
                let y_range = padded(lo.min(0.0).max(if lo > 0.0 { 0.0 } else { lo }), hi, 0.08);
                let last = r + 1 == self.rows.len();
                let caption = if r == 0 {
                    panel.measure.clone()
                } else {
                    String::new()
                };
                let mut builder = ChartBuilder::on(region);
                builder
                    .margin(8)
                    .x_label_area_size(if last { 44 } else { 22 })
                    .y_label_area_size(58);
                if !caption.is_empty() {
                    builder.caption(caption, bold(18.0));
                }
                let mut chart = builder.build_cartesian_2d(x_range.clone(), y_range)?;
                let mut mesh = chart.configure_mesh();
                mesh.light_line_style(RGBColor(250, 250, 250))
                    .bold_line_style(RGBColor(228, 228, 228))
                    .x_label_formatter(&|v| decade(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .label_style(font(14.0))
                    .axis_desc_style(font(16.0))
                    .x_labels(6)
                    .y_labels(5);
                if last {
                    mesh.x_desc(self.x_label.as_str());
                }
                if c == 0 {
                    mesh.y_desc(row.label.as_str());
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
                            7,
                            4,
                            colour.stroke_width(2),
                        ))?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?;
                    }
                    chart
                        .draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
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
