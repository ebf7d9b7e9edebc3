//! Animations: a GIF of a clip, or of two side by side (e.g. a variation raw and
//! smoothed), at one scale, following each figure's root.

use crate::common::*;
use crate::stick::{draw_side_legend, draw_stick_panel, StickPose, StickScale, View};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// One clip of an animation: its frames as stick figures.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedClip {
    pub label: String,
    pub frames: Vec<StickPose>,
}

/// An animation of one or more clips side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    pub title: String,
    pub clips: Vec<AnimatedClip>,
    /// Seconds per frame of the clips.
    pub frame_time: f64,
    pub view: View,
    /// Each clip's panel size in pixels.
    pub panel: (u32, u32),
    /// At most this many GIF frames per second (frames are skipped evenly above it).
    pub max_fps: f64,
    /// The clip frame number of the first frame (for captions, when a part is shown).
    pub first_frame: usize,
}

const TITLE: u32 = 44;
const CAPTION: u32 = 30;
const KEY: u32 = 30;

/// One frame of an animation as a still figure.
pub struct AnimationFrame<'a> {
    animation: &'a Animation,
    scale: StickScale,
    frame: usize,
}

impl Animation {
    /// The frames of a clip of `frames` frames to animate: `seconds` of them (at least
    /// one, at most all) centred on frame `centre` (the middle when none), moved to
    /// stay within the clip.
    pub fn window(
        frames: usize,
        frame_time: f64,
        seconds: f64,
        centre: Option<usize>,
    ) -> std::ops::Range<usize> {
        if frames == 0 {
            return 0..0;
        }
        let span = ((seconds / frame_time).round() as usize).clamp(1, frames);
        let centre = centre.unwrap_or(frames / 2);
        let start = centre.saturating_sub(span / 2).min(frames - span);
        start..start + span
    }

    pub fn new(title: impl Into<String>, clips: Vec<AnimatedClip>, frame_time: f64) -> Animation {
        Animation {
            title: title.into(),
            clips,
            frame_time,
            view: View::OBLIQUE,
            panel: (420, 460),
            max_fps: 25.0,
            first_frame: 0,
        }
    }

    /// How many clip frames each GIF frame advances.
    pub fn stride(&self) -> usize {
        let fps = 1.0 / self.frame_time;
        (fps / self.max_fps.max(1.0)).ceil().max(1.0) as usize
    }

    /// The longest clip's frame count.
    pub fn frames(&self) -> usize {
        self.clips.iter().map(|c| c.frames.len()).max().unwrap_or(0)
    }

    fn scale(&self) -> StickScale {
        StickScale::fit(
            self.clips.iter().flat_map(|c| c.frames.iter()),
            self.view,
            self.panel,
        )
    }

    /// Where every joint and bone tip of each clip lands at each of its frames, in its
    /// panel's pixels (inside 0..panel.0, 0..panel.1 when the frame fits every pose):
    /// `[clip][frame][point]`.
    pub fn panel_pixels(&self) -> Vec<Vec<Vec<(i32, i32)>>> {
        let scale = self.scale();
        self.clips
            .iter()
            .map(|clip| {
                clip.frames
                    .iter()
                    .map(|pose| scale.point_pixels(pose, self.panel))
                    .collect()
            })
            .collect()
    }

    /// Frame `frame` (a clip frame index) as a still figure.
    pub fn frame(&self, frame: usize) -> AnimationFrame<'_> {
        AnimationFrame {
            animation: self,
            scale: self.scale(),
            frame,
        }
    }

    fn validate(&self) -> Result<()> {
        if !(self.frame_time.is_finite() && self.frame_time > 0.0) {
            return Err(RenderError::Invalid(
                "the frame time must be positive".into(),
            ));
        }
        if self.clips.is_empty() || self.frames() == 0 {
            return Err(RenderError::Invalid("the animation has no frames".into()));
        }
        if self
            .clips
            .iter()
            .flat_map(|c| &c.frames)
            .any(|p| !p.is_drawable())
        {
            return Err(RenderError::Invalid(
                "a frame has no joints or non-finite positions".into(),
            ));
        }
        Ok(())
    }

    /// The animation as GIF bytes (looping), for the caller to write.
    pub fn render_gif(&self) -> Result<Vec<u8>> {
        self.validate()?;
        ensure_fonts()?;
        let scale = self.scale();
        let stride = self.stride();
        // GIF delays are whole centiseconds: each frame's delay is the rounded time of
        // the next frame less that of this one, so the delays add up to the clip's
        // time exactly (a 30 fps clip at stride 2 alternates 7, 7, 6 cs) instead of
        // drifting by the rounding of every frame.
        let shown_at_cs = |k: usize| (k as f64 * stride as f64 * self.frame_time * 100.0).round();
        let delay_cs = |k: usize| (shown_at_cs(k + 1) - shown_at_cs(k)).clamp(2.0, 65535.0) as u16;
        let first = AnimationFrame {
            animation: self,
            scale,
            frame: 0,
        };
        let (width, height) = first.size();
        let encode_error = |e: gif::EncodingError| RenderError::Encode {
            format: "GIF",
            message: e.to_string(),
        };
        let palette = Palette::new();
        let mut bytes = Vec::new();
        {
            let mut encoder =
                gif::Encoder::new(&mut bytes, width as u16, height as u16, &palette.rgb)
                    .map_err(encode_error)?;
            encoder
                .set_repeat(gif::Repeat::Infinite)
                .map_err(encode_error)?;
            for (k, frame) in (0..self.frames()).step_by(stride).enumerate() {
                let image = render_rgb(&AnimationFrame {
                    animation: self,
                    scale,
                    frame,
                })?;
                let indices = palette.index_image(&image.pixels);
                let mut gif_frame =
                    gif::Frame::from_indexed_pixels(width as u16, height as u16, &indices, None);
                gif_frame.delay = delay_cs(k);
                encoder.write_frame(&gif_frame).map_err(encode_error)?;
            }
        }
        Ok(bytes)
    }
}

/// A fixed 256-colour palette: the figures' own colours exactly, greys, and a 6x6x6
/// cube for anti-aliased text; deterministic and fast.
struct Palette {
    rgb: Vec<u8>,
    exact: Vec<([u8; 3], u8)>,
}

impl Palette {
    fn new() -> Palette {
        let mut colours: Vec<[u8; 3]> = Vec::new();
        for c in [
            WHITE,
            BLACK,
            LEFT_COLOUR,
            RIGHT_COLOUR,
            CENTRE_COLOUR,
            FLOOR_COLOUR,
            TEXT_COLOUR,
            REFERENCE_COLOUR,
        ] {
            colours.push([c.0, c.1, c.2]);
        }
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    colours.push([r * 51, g * 51, b * 51]);
                }
            }
        }
        while colours.len() < 256 {
            let level = ((colours.len() - 224) * 255 / 31).min(255) as u8;
            colours.push([level; 3]);
        }
        let exact = colours[..8]
            .iter()
            .enumerate()
            .map(|(i, c)| (*c, i as u8))
            .collect();
        Palette {
            rgb: colours.iter().flatten().copied().collect(),
            exact,
        }
    }

    fn index(&self, p: [u8; 3]) -> u8 {
        if let Some((_, i)) = self.exact.iter().find(|(c, _)| *c == p) {
            return *i;
        }
        let cube = |v: u8| (v as u32 + 25) / 51;
        let (r, g, b) = (cube(p[0]), cube(p[1]), cube(p[2]));
        let cube_index = 8 + (r * 36 + g * 6 + b) as usize;
        let cube_colour = [r as u8 * 51, g as u8 * 51, b as u8 * 51];
        let mean = (p[0] as u32 + p[1] as u32 + p[2] as u32) / 3;
        let grey_slot = ((mean * 31 + 127) / 255) as usize;
        let grey_index = 224 + grey_slot;
        let grey_level = (grey_slot * 255 / 31) as u8;
        let distance = |c: [u8; 3]| -> u32 {
            (0..3)
                .map(|k| (c[k] as i32 - p[k] as i32).pow(2) as u32)
                .sum()
        };
        if distance([grey_level; 3]) < distance(cube_colour) {
            grey_index as u8
        } else {
            cube_index as u8
        }
    }

    fn index_image(&self, pixels: &[u8]) -> Vec<u8> {
        pixels
            .chunks_exact(3)
            .map(|p| self.index([p[0], p[1], p[2]]))
            .collect()
    }
}

impl Figure for AnimationFrame<'_> {
    fn size(&self) -> (u32, u32) {
        let a = self.animation;
        (
            a.panel.0 * a.clips.len().max(1) as u32,
            TITLE + a.panel.1 + CAPTION + KEY,
        )
    }

    fn validate(&self) -> Result<()> {
        self.animation.validate()
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let a = self.animation;
        let (width, height) = area.dim_in_pixel();
        draw_title(area, &a.title, 22.0, TITLE)?;
        for (c, clip) in a.clips.iter().enumerate() {
            let x0 = (c as u32 * a.panel.0) as i32;
            let panel = area.clone().shrink((x0, TITLE as i32), a.panel);
            // A shorter clip holds its last frame.
            let index = self.frame.min(clip.frames.len().saturating_sub(1));
            if let Some(pose) = clip.frames.get(index) {
                draw_stick_panel(&panel, pose, &self.scale)?;
            }
            draw_text(
                area,
                &format!(
                    "{}: frame {}, {:.2} s",
                    clip.label,
                    a.first_frame + index,
                    (a.first_frame + index) as f64 * a.frame_time
                ),
                (
                    x0 + a.panel.0 as i32 / 2,
                    (TITLE + a.panel.1) as i32 + CAPTION as i32 / 2,
                ),
                &font(17.0),
                (HPos::Center, VPos::Center),
            )?;
        }
        draw_side_legend(area, (12, height as i32 - KEY as i32 / 2), 15.0)?;
        draw_text(
            area,
            &format!("{} view", a.view.name()),
            (width as i32 - 12, height as i32 - KEY as i32 / 2),
            &font(15.0),
            (HPos::Right, VPos::Center),
        )
    }
}
