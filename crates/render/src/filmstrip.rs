//! Filmstrips (the paper's Figure 3): rows of numbered postures at one scale.

use crate::common::*;
use crate::stick::{
    draw_scale_bar, draw_side_legend, draw_stick_panel, LengthUnit, StickPose, StickScale, View,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// One posture of a filmstrip and the caption under it (e.g. its frame number).
#[derive(Debug, Clone, PartialEq)]
pub struct FilmPanel {
    pub pose: StickPose,
    pub caption: String,
}

impl FilmPanel {
    /// Frame `index` of `clip` with `caption` under it.
    pub fn of_frame(clip: &choreo_motion::Clip, index: usize, caption: String) -> FilmPanel {
        FilmPanel {
            pose: StickPose::from_pose(&clip.skeleton, &clip.poses[index]),
            caption,
        }
    }

    /// A boundary row: the frames of `clip` from `around` before frame `k` (the first
    /// frame of a new run) to `around - 1` after it, each captioned by `caption`, and
    /// the index of the panel the boundary follows (frame `k - 1`; none for `k = 0`),
    /// as [`Filmstrip::boundary`] takes its rows. `around` is at least 1.
    pub fn around_boundary(
        clip: &choreo_motion::Clip,
        k: usize,
        around: usize,
        caption: impl Fn(usize) -> String,
    ) -> (Vec<FilmPanel>, Option<usize>) {
        let first = k.saturating_sub(around.max(1));
        let last = (k + around.max(1)).min(clip.frames());
        let panels = (first..last)
            .map(|i| FilmPanel::of_frame(clip, i, caption(i)))
            .collect();
        (panels, k.checked_sub(1).map(|before| before - first))
    }

    /// Panels numbered 1, 2, ... in order.
    pub fn numbered(poses: Vec<StickPose>) -> Vec<FilmPanel> {
        poses
            .into_iter()
            .enumerate()
            .map(|(i, pose)| FilmPanel {
                pose,
                caption: format!("{}", i + 1),
            })
            .collect()
    }
}

/// At most `at_most` (at least 1) of the indices `0..count`, evenly spaced: the middle
/// of each of as many equal parts; every index when they fit.
pub fn evenly_spaced(count: usize, at_most: usize) -> Vec<usize> {
    let shown = count.min(at_most.max(1));
    (0..shown)
        .map(|k| ((k as f64 + 0.5) * count as f64 / shown as f64).floor() as usize)
        .collect()
}

/// Where one panel's joints and bone tips land in a filmstrip image, and the panel's
/// rectangle (left, top, right, bottom; right and bottom excluded).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PanelPixels {
    pub points: Vec<(i32, i32)>,
    pub rect: [i32; 4],
}

/// A row of postures with a heading; long rows wrap onto further lines.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmRow {
    pub heading: String,
    pub panels: Vec<FilmPanel>,
    /// Spread the panels over the full width (first at the left, last at the right),
    /// as for a start and an end posture.
    pub spread: bool,
    /// Mark a boundary after this panel index (a dashed line between two panels).
    pub boundary_after: Option<usize>,
}

/// A filmstrip: rows of postures, every panel at the same scale and size.
#[derive(Debug, Clone, PartialEq)]
pub struct Filmstrip {
    pub title: String,
    pub rows: Vec<FilmRow>,
    pub view: View,
    /// At most this many panels per line: a longer row wraps onto lines of equal
    /// length (within one panel), never leaving a panel or two alone on a last line.
    pub columns: usize,
    /// One panel's size in pixels (without its caption).
    pub panel: (u32, u32),
    /// The label of the arrow from a spread row's start to its end (no arrow if None):
    /// "in-betweening" for a tween, the time between them for frames of a plain clip.
    pub arrow_label: Option<String>,
    /// The skeleton's length unit, for the scale bar.
    pub units: LengthUnit,
}

const TITLE: u32 = 58;
const HEADING: u32 = 34;
const CAPTION: u32 = 26;
const KEY: u32 = 64;
const MARGIN: u32 = 16;

impl Filmstrip {
    /// The paper's Figure 3: start and end postures on top, the tween's frames below
    /// (see [`FilmPanel::numbered`]).
    pub fn tween(
        title: impl Into<String>,
        start: FilmPanel,
        end: FilmPanel,
        frames: Vec<FilmPanel>,
    ) -> Filmstrip {
        let count = frames.len();
        Filmstrip {
            title: title.into(),
            rows: vec![
                FilmRow {
                    heading: "start and end postures".into(),
                    panels: vec![start, end],
                    spread: true,
                    boundary_after: None,
                },
                FilmRow {
                    heading: format!("{count} frames between them"),
                    panels: frames,
                    spread: false,
                    boundary_after: None,
                },
            ],
            view: View::OBLIQUE,
            columns: 8,
            panel: (180, 250),
            arrow_label: Some("in-betweening".into()),
            units: LengthUnit::unknown(),
        }
    }

    /// Frames around a variation boundary, before (raw) and after smoothing; each row
    /// has its own captions (frame numbers) and the boundary's place in it.
    pub fn boundary(
        title: impl Into<String>,
        raw: (Vec<FilmPanel>, Option<usize>),
        smoothed: (Vec<FilmPanel>, Option<usize>),
    ) -> Filmstrip {
        Filmstrip {
            title: title.into(),
            rows: vec![
                FilmRow {
                    heading: "before smoothing (raw variation)".into(),
                    panels: raw.0,
                    spread: false,
                    boundary_after: raw.1,
                },
                FilmRow {
                    heading: "after smoothing".into(),
                    panels: smoothed.0,
                    spread: false,
                    boundary_after: smoothed.1,
                },
            ],
            view: View::OBLIQUE,
            columns: 10,
            panel: (160, 230),
            arrow_label: None,
            units: LengthUnit::unknown(),
        }
    }

    /// Panels per line: each row wraps onto as few lines as the `columns` setting
    /// allows, with its panels spread evenly over them (12 panels at most 10 a line
    /// are two lines of 6, not 10 and 2). A spread start and end keep a panel's width
    /// between them (for the arrow, and so that their captions never meet).
    pub fn columns_used(&self) -> usize {
        let most = self.columns.max(3);
        self.rows
            .iter()
            .map(|row| {
                let count = row.panels.len().max(1);
                if row.spread {
                    if count == 2 {
                        3
                    } else {
                        count.min(most)
                    }
                } else {
                    count.div_ceil(count.div_ceil(most))
                }
            })
            .max()
            .unwrap_or(1)
            .clamp(1, most)
    }

    fn columns(&self) -> usize {
        self.columns_used()
    }

    fn lines(&self, row: &FilmRow) -> usize {
        if row.spread {
            1
        } else {
            row.panels.len().div_ceil(self.columns()).max(1)
        }
    }

    /// The scale shared by every panel.
    pub(crate) fn scale(&self) -> StickScale {
        StickScale::fit(
            self.rows
                .iter()
                .flat_map(|r| r.panels.iter().map(|p| &p.pose)),
            self.view,
            self.panel,
        )
    }

    /// Where every joint and bone tip of each panel lands in the image, and the panel's
    /// own rectangle: `[row][panel]`.
    pub fn joint_pixels(&self) -> Vec<Vec<PanelPixels>> {
        let scale = self.scale();
        let (pw, ph) = (self.panel.0 as i32, self.panel.1 as i32);
        self.rows
            .iter()
            .zip(self.placements())
            .map(|(row, places)| {
                row.panels
                    .iter()
                    .zip(places)
                    .map(|(panel, (x, y))| {
                        let points = scale
                            .point_pixels(&panel.pose, self.panel)
                            .into_iter()
                            .map(|(px, py)| (x + px, y + py))
                            .collect();
                        PanelPixels {
                            points,
                            rect: [x, y, x + pw, y + ph],
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Each panel's top-left pixel (row, panel index) -> (x, y).
    fn placements(&self) -> Vec<Vec<(i32, i32)>> {
        let columns = self.columns();
        let mut y = TITLE;
        let mut out = Vec::new();
        for row in &self.rows {
            y += HEADING;
            let count = row.panels.len();
            let places = (0..count)
                .map(|i| {
                    let (line, column) = if row.spread && count > 1 {
                        (0, i * (columns - 1) / (count - 1))
                    } else {
                        (i / columns, i % columns)
                    };
                    (
                        (MARGIN + column as u32 * self.panel.0) as i32,
                        (y + line as u32 * (self.panel.1 + CAPTION)) as i32,
                    )
                })
                .collect();
            out.push(places);
            y += self.lines(row) as u32 * (self.panel.1 + CAPTION);
        }
        out
    }
}

/// The narrowest figure whose key row (the sides' legend and the view note) and title
/// fit without overlapping; a strip of few panels is widened to it.
const MIN_WIDTH: u32 = 820;

impl Figure for Filmstrip {
    fn size(&self) -> (u32, u32) {
        let lines: u32 = self
            .rows
            .iter()
            .map(|r| HEADING + self.lines(r) as u32 * (self.panel.1 + CAPTION))
            .sum();
        (
            (2 * MARGIN + self.columns() as u32 * self.panel.0).max(MIN_WIDTH),
            TITLE + lines + KEY,
        )
    }

    fn validate(&self) -> Result<()> {
        let panels: Vec<&FilmPanel> = self.rows.iter().flat_map(|r| &r.panels).collect();
        if panels.is_empty() {
            return Err(RenderError::Invalid(
                "a filmstrip needs at least one posture".into(),
            ));
        }
        if panels.iter().any(|p| !p.pose.is_drawable()) {
            return Err(RenderError::Invalid(
                "a posture has no joints or non-finite positions".into(),
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let (width, height) = area.dim_in_pixel();
        draw_title(area, &self.title, 26.0, TITLE)?;
        let scale = self.scale();
        let placements = self.placements();
        let (pw, ph) = (self.panel.0 as i32, self.panel.1 as i32);
        for (row, places) in self.rows.iter().zip(&placements) {
            if let Some(&(_, y)) = places.first() {
                draw_text(
                    area,
                    &row.heading,
                    (MARGIN as i32, y - HEADING as i32 / 2),
                    &bold(19.0),
                    (HPos::Left, VPos::Center),
                )?;
                area.draw(&PathElement::new(
                    vec![
                        (MARGIN as i32, y - 2),
                        (width as i32 - MARGIN as i32, y - 2),
                    ],
                    ShapeStyle::from(&FLOOR_COLOUR).stroke_width(1),
                ))?;
            }
            for (panel, &(x, y)) in row.panels.iter().zip(places) {
                let sub = area.clone().shrink((x, y), self.panel);
                draw_stick_panel(&sub, &panel.pose, &scale)?;
                draw_text(
                    area,
                    &panel.caption,
                    (x + pw / 2, y + ph + CAPTION as i32 / 2 - 2),
                    &font(18.0),
                    (HPos::Center, VPos::Center),
                )?;
            }
            if let (true, 2, Some(label)) =
                (row.spread, row.panels.len(), self.arrow_label.as_deref())
            {
                // An arrow from start to end.
                let (a, b) = (places[0], places[1]);
                let y = a.1 + ph / 2;
                let (x0, x1) = (a.0 + pw + 20, b.0 - 20);
                if x1 > x0 + 40 {
                    let style = ShapeStyle::from(&REFERENCE_COLOUR).stroke_width(2);
                    area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?;
                    area.draw(&Polygon::new(
                        vec![(x1, y), (x1 - 14, y - 7), (x1 - 14, y + 7)],
                        REFERENCE_COLOUR.filled(),
                    ))?;
                    draw_text(
                        area,
                        label,
                        ((x0 + x1) / 2, y - 16),
                        &font(18.0).color(&REFERENCE_COLOUR),
                        (HPos::Center, VPos::Bottom),
                    )?;
                }
            }
            if let Some(after) = row.boundary_after {
                if after + 1 < row.panels.len() {
                    let (a, b) = (places[after], places[after + 1]);
                    // Between the two panels, or where a line ends and where the next
                    // begins when the boundary falls at a wrap.
                    let marks = if a.1 == b.1 {
                        vec![((a.0 + pw + b.0) / 2, a.1)]
                    } else {
                        vec![(a.0 + pw - 2, a.1), (b.0 + 2, b.1)]
                    };
                    let style = ShapeStyle::from(&BOUNDARY_COLOUR).stroke_width(2);
                    for (x, top) in marks {
                        let mut y = top + 4;
                        while y < top + ph {
                            area.draw(&PathElement::new(
                                vec![(x, y), (x, (y + 8).min(top + ph))],
                                style,
                            ))?;
                            y += 14;
                        }
                        draw_text(
                            area,
                            "boundary",
                            (x.clamp(40, width as i32 - 40), top + ph + 4),
                            &font(15.0).color(&BOUNDARY_COLOUR),
                            (HPos::Center, VPos::Top),
                        )?;
                    }
                }
            }
        }
        // The key: the sides' colours, then the scale bar and the view.
        let key_y = height as i32 - KEY as i32 + 16;
        draw_side_legend(area, (MARGIN as i32, key_y), 17.0)?;
        let bar_y = key_y + 30;
        draw_scale_bar(area, &scale, (MARGIN as i32 + 6, bar_y), &self.units, 17.0)?;
        let frame = if scale.fixed_floor() {
            "one scale and one floor frame for every panel"
        } else {
            "one scale for every panel"
        };
        draw_text(
            area,
            &format!("{} view, {frame}", self.view.name()),
            (width as i32 - MARGIN as i32, bar_y),
            &font(17.0),
            (HPos::Right, VPos::Center),
        )?;
        Ok(())
    }
}
