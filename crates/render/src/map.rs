//! The variation map: which source unit plays at each output position.

use crate::common::*;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Output position against chosen source unit, with runs and boundaries.
#[derive(Debug, Clone, PartialEq)]
pub struct VariationMapFigure {
    pub title: String,
    /// The source unit chosen at each output position.
    pub sources: Vec<usize>,
    /// How many units the source has.
    pub unit_count: usize,
    /// Output positions where a new run starts (a jump in the source).
    pub boundaries: Vec<usize>,
    /// What a unit is ("frame", "move", "chunk").
    pub unit_name: String,
    pub size: (u32, u32),
}

impl VariationMapFigure {
    /// A map whose boundaries are the places where the next unit is not the source's
    /// next one.
    pub fn new(
        title: impl Into<String>,
        sources: Vec<usize>,
        unit_count: usize,
    ) -> VariationMapFigure {
        let boundaries = (1..sources.len())
            .filter(|&i| sources[i] != sources[i - 1] + 1)
            .collect();
        VariationMapFigure {
            title: title.into(),
            sources,
            unit_count,
            boundaries,
            unit_name: "unit".into(),
            size: (1400, 800),
        }
    }

    /// Runs as (first output position, one past the last).
    pub fn runs(&self) -> Vec<(usize, usize)> {
        let mut starts: Vec<usize> = std::iter::once(0)
            .chain(self.boundaries.iter().copied())
            .filter(|&b| b < self.sources.len())
            .collect();
        starts.sort_unstable();
        starts.dedup();
        starts
            .iter()
            .enumerate()
            .map(|(k, &s)| (s, starts.get(k + 1).copied().unwrap_or(self.sources.len())))
            .collect()
    }
}

impl Figure for VariationMapFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn validate(&self) -> Result<()> {
        if self.sources.is_empty() {
            return Err(RenderError::Invalid("the variation map is empty".into()));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let count = self.sources.len();
        let units = self
            .unit_count
            .max(self.sources.iter().max().map_or(0, |m| m + 1));
        let runs = self.runs();
        let subtitle = format!(
            "{count} output {name}s from {units} source {name}s: {} runs, {} boundaries",
            runs.len(),
            self.boundaries.len(),
            name = self.unit_name
        );
        let body = titled(area, &self.title, 26.0)?;
        let mut chart = ChartBuilder::on(&body)
            .caption(subtitle, font(19.0))
            .margin(18)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..(count as f64 - 0.5), -0.5..(units as f64 - 0.5))?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(250, 250, 250))
            .bold_line_style(RGBColor(225, 225, 225))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .x_desc(format!("output position ({})", self.unit_name))
            .y_desc(format!("chosen source {}", self.unit_name))
            .label_style(font(17.0))
            .axis_desc_style(font(20.0))
            .draw()?;

        // Boundaries first, under everything.
        let last = units as f64 - 0.5;
        let boundary_style = BOUNDARY_COLOUR.mix(0.5).stroke_width(1);
        chart
            .draw_series(self.boundaries.iter().map(|&b| {
                PathElement::new(
                    vec![(b as f64 - 0.5, -0.5), (b as f64 - 0.5, last)],
                    boundary_style,
                )
            }))?
            .label("boundary (a jump in the source)")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 30, y)], BOUNDARY_COLOUR.stroke_width(2))
            });

        // The source order: the identity.
        let diagonal = REFERENCE_COLOUR.mix(0.6).stroke_width(1);
        let diagonal_end = (count.min(units) as f64) - 1.0;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, 0.0), (diagonal_end, diagonal_end)],
                8,
                6,
                diagonal,
            ))?
            .label("source order")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], diagonal));

        // Runs: thick segments in two alternating colours.
        let thick = (self.size.0 as f64 / count.max(1) as f64).clamp(2.0, 6.0) as u32;
        for (k, &(start, end)) in runs.iter().enumerate() {
            let colour = if k % 2 == 0 {
                SERIES_COLOURS[0]
            } else {
                SERIES_COLOURS[1]
            };
            let points: Vec<(f64, f64)> = (start..end)
                .map(|i| (i as f64, self.sources[i] as f64))
                .collect();
            if points.len() == 1 {
                chart.draw_series(std::iter::once(Circle::new(
                    points[0],
                    thick.max(3),
                    colour.filled(),
                )))?;
            } else {
                chart.draw_series(LineSeries::new(points, colour.stroke_width(thick)))?;
            }
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())?
            .label("runs (alternating colours)")
            .legend(|(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (14, 0)], SERIES_COLOURS[0].stroke_width(4))
                    + PathElement::new(vec![(16, 0), (30, 0)], SERIES_COLOURS[1].stroke_width(4))
            });
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(180, 180, 180))
            .label_font(font(17.0))
            .legend_area_size(44)
            .draw()?;
        Ok(())
    }
}
