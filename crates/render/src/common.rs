//! What every figure shares: output formats, errors, embedded fonts, colours, text,
//! and rendering a [`Figure`] to PNG, SVG or raw RGB pixels.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub(crate) use crate::palette::*;

/// Errors from drawing and encoding figures.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("{}: expected an output ending in {expected}", path.display())]
    UnknownFormat { path: PathBuf, expected: String },
    #[error("the embedded fonts could not be loaded: {0}")]
    Font(String),
    #[error("drawing the figure failed: {0}")]
    Draw(String),
    #[error("encoding the {format} failed: {message}")]
    Encode {
        format: &'static str,
        message: String,
    },
    #[error("nothing to draw: {0}")]
    Invalid(String),
    #[error("{0}: expected front, side, top, oblique or AZIMUTH:ELEVATION in degrees (elevation within -90..90)")]
    UnknownView(String),
}

pub type Result<T, E = RenderError> = std::result::Result<T, E>;

/// The drawing result of a figure on any plotters backend.
pub type FigureResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Output formats, chosen by a path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
    Gif,
}

impl Format {
    /// The format named by `path`'s extension (`.png`, `.svg`, `.gif`, any case).
    pub fn from_path(path: &Path) -> Result<Format> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match extension.as_str() {
            "png" => Ok(Format::Png),
            "svg" => Ok(Format::Svg),
            "gif" => Ok(Format::Gif),
            _ => Err(RenderError::UnknownFormat {
                path: path.to_path_buf(),
                expected: ".png, .svg or .gif".into(),
            }),
        }
    }

    /// The still-image format named by `path`: PNG or SVG.
    pub fn still_from_path(path: &Path) -> Result<Format> {
        match Format::from_path(path) {
            Ok(format @ (Format::Png | Format::Svg)) => Ok(format),
            _ => Err(RenderError::UnknownFormat {
                path: path.to_path_buf(),
                expected: ".png or .svg".into(),
            }),
        }
    }
}

/// A still figure: plain data that draws itself on any plotters drawing area.
pub trait Figure {
    /// The figure's size in pixels (width, height).
    fn size(&self) -> (u32, u32);
    /// Checks that there is something to draw.
    fn validate(&self) -> Result<()> {
        Ok(())
    }
    /// Draws the figure onto `area` (already sized to [`Figure::size`]).
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB>;
}

/// An RGB image in memory, 3 bytes a pixel, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl RgbImage {
    /// The colour at pixel (x, y), or None outside the image.
    pub fn pixel(&self, x: i32, y: i32) -> Option<[u8; 3]> {
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        Some([self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]])
    }

    /// How many pixels differ from `background`.
    pub fn count_unlike(&self, background: [u8; 3]) -> usize {
        self.pixels
            .chunks_exact(3)
            .filter(|p| *p != background)
            .count()
    }

    /// How many pixels are exactly `colour`.
    pub fn count_of(&self, colour: [u8; 3]) -> usize {
        self.pixels.chunks_exact(3).filter(|p| *p == colour).count()
    }

    /// The image resampled to `width` pixels wide, its height in proportion: each
    /// output pixel averages the source pixels it covers when shrinking (no aliasing),
    /// and interpolates between the nearest ones when enlarging.
    pub fn resized(&self, width: u32) -> Result<RgbImage> {
        if width == 0 || self.width == 0 || self.height == 0 {
            return Err(RenderError::Invalid(format!(
                "cannot resample a {}x{} image to a width of {width}",
                self.width, self.height
            )));
        }
        let height =
            ((self.height as f64 * width as f64 / self.width as f64).round() as u32).max(1);
        let columns = resampling_weights(self.width as usize, width as usize);
        let rows = resampling_weights(self.height as usize, height as usize);
        let (w, h) = (self.width as usize, self.height as usize);
        // Horizontally first (every source row), then vertically.
        let mut wide = vec![0f32; width as usize * h * 3];
        for y in 0..h {
            for (x, weights) in columns.iter().enumerate() {
                for channel in 0..3 {
                    wide[(y * width as usize + x) * 3 + channel] = weights
                        .iter()
                        .map(|&(i, wt)| wt * self.pixels[(y * w + i) * 3 + channel] as f32)
                        .sum();
                }
            }
        }
        let mut pixels = vec![0u8; width as usize * height as usize * 3];
        for (y, weights) in rows.iter().enumerate() {
            for x in 0..width as usize {
                for channel in 0..3 {
                    let value: f32 = weights
                        .iter()
                        .map(|&(i, wt)| wt * wide[(i * width as usize + x) * 3 + channel])
                        .sum();
                    pixels[(y * width as usize + x) * 3 + channel] =
                        value.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
        Ok(RgbImage {
            width,
            height,
            pixels,
        })
    }

    /// The image encoded as PNG.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        self.to_png_at(None)
    }

    /// PNG bytes that record `dpi` dots per inch (the pHYs chunk), so that a figure
    /// placed in a document takes `width / dpi` inches.
    pub fn to_png_at(&self, dpi: Option<u32>) -> Result<Vec<u8>> {
        let encode_error = |e: png::EncodingError| RenderError::Encode {
            format: "PNG",
            message: e.to_string(),
        };
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_compression(png::Compression::Default);
            encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
            if let Some(dpi) = dpi {
                // Dots per metre, as PNG records them.
                let per_metre = (dpi as f64 / 0.0254).round() as u32;
                encoder.set_pixel_dims(Some(png::PixelDimensions {
                    xppu: per_metre,
                    yppu: per_metre,
                    unit: png::Unit::Meter,
                }));
            }
            let mut writer = encoder.write_header().map_err(encode_error)?;
            writer
                .write_image_data(&self.pixels)
                .map_err(encode_error)?;
        }
        Ok(bytes)
    }
}

/// For each of `to` output samples, the source samples (of `from`) it draws on and
/// their weights (adding up to 1): the overlap of the output pixel's footprint with
/// each source pixel when shrinking, linear interpolation when enlarging.
fn resampling_weights(from: usize, to: usize) -> Vec<Vec<(usize, f32)>> {
    let ratio = from as f64 / to as f64;
    (0..to)
        .map(|k| {
            let mut weights: Vec<(usize, f32)> = if ratio >= 1.0 {
                let (start, end) = (k as f64 * ratio, (k + 1) as f64 * ratio);
                (start.floor() as usize..(end.ceil() as usize).min(from))
                    .map(|i| {
                        let overlap = end.min(i as f64 + 1.0) - start.max(i as f64);
                        (i, (overlap / ratio) as f32)
                    })
                    .filter(|&(_, wt)| wt > 0.0)
                    .collect()
            } else {
                let centre = ((k as f64 + 0.5) * ratio - 0.5).clamp(0.0, (from - 1) as f64);
                let i = centre.floor() as usize;
                let f = centre - i as f64;
                let mut pair = vec![(i, (1.0 - f) as f32)];
                if i + 1 < from && f > 0.0 {
                    pair.push((i + 1, f as f32));
                }
                pair
            };
            let total: f32 = weights.iter().map(|(_, wt)| wt).sum();
            for (_, wt) in &mut weights {
                *wt /= total;
            }
            weights
        })
        .collect()
}

/// The font family every figure uses: DejaVu Sans, embedded.
pub(crate) const FONT: &str = "sans-serif";

/// Registers the embedded DejaVu Sans fonts with plotters (once per process).
pub(crate) fn ensure_fonts() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let faces = [
                (FontStyle::Normal, "regular", dejavu::sans::regular()),
                (FontStyle::Bold, "bold", dejavu::sans::bold()),
                (FontStyle::Italic, "oblique", dejavu::sans::oblique()),
                (FontStyle::Oblique, "oblique", dejavu::sans::oblique()),
            ];
            for (style, name, bytes) in faces {
                plotters::style::register_font(FONT, style, bytes)
                    .map_err(|_| format!("DejaVu Sans {name} is not a readable font"))?;
            }
            Ok(())
        })
        .clone()
        .map_err(RenderError::Font)
}

fn draw_error<E: std::error::Error + Send + Sync>(error: DrawingAreaErrorKind<E>) -> RenderError {
    RenderError::Draw(error.to_string())
}

/// Renders `figure` to raw RGB pixels.
pub fn render_rgb<F: Figure>(figure: &F) -> Result<RgbImage> {
    ensure_fonts()?;
    figure.validate()?;
    let (width, height) = figure.size();
    let mut pixels = vec![255u8; width as usize * height as usize * 3];
    {
        let area = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        area.fill(&WHITE).map_err(draw_error)?;
        figure.draw(&area).map_err(draw_error)?;
        area.present().map_err(draw_error)?;
    }
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}

/// Renders `figure` as PNG bytes.
pub fn render_png<F: Figure>(figure: &F) -> Result<Vec<u8>> {
    render_rgb(figure)?.to_png()
}

/// Renders `figure` as an SVG document.
pub fn render_svg<F: Figure>(figure: &F) -> Result<String> {
    ensure_fonts()?;
    figure.validate()?;
    let mut document = String::new();
    {
        let area = SVGBackend::with_string(&mut document, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(draw_error)?;
        figure.draw(&area).map_err(draw_error)?;
        area.present().map_err(draw_error)?;
    }
    Ok(document)
}

/// How a PNG is written: its width in pixels and the resolution it records.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PngOptions {
    /// The image's width in pixels: the figure is drawn at its own size (its layout
    /// and text sizes unchanged) and resampled to this width, its height in
    /// proportion, as a document would scale it (None: the figure's own width).
    pub width: Option<u32>,
    /// Dots per inch recorded in the file (see [`RgbImage::to_png_at`]).
    pub dpi: Option<u32>,
}

/// Renders `figure` as PNG bytes at the width and resolution `options` ask for.
pub fn render_png_with<F: Figure>(figure: &F, options: PngOptions) -> Result<Vec<u8>> {
    let image = render_rgb(figure)?;
    let image = match options.width {
        Some(width) if width != image.width => image.resized(width)?,
        _ => image,
    };
    image.to_png_at(options.dpi)
}

/// Renders `figure` in `format` (PNG or SVG) as bytes, for the caller to write.
pub fn render<F: Figure>(figure: &F, format: Format) -> Result<Vec<u8>> {
    match format {
        Format::Png => render_png(figure),
        Format::Svg => Ok(render_svg(figure)?.into_bytes()),
        Format::Gif => Err(RenderError::Invalid(
            "a still figure is written as PNG or SVG; GIF is for animations".into(),
        )),
    }
}

/// Renders `figure` in the format that `path`'s extension names (PNG or SVG).
/// Writing the bytes (atomically) is the caller's job.
pub fn render_for_path<F: Figure>(figure: &F, path: &Path) -> Result<Vec<u8>> {
    render(figure, Format::still_from_path(path)?)
}

/// A text style in the embedded font.
pub(crate) fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&TEXT_COLOUR)
}

/// A bold text style in the embedded font.
pub(crate) fn bold(size: f64) -> TextStyle<'static> {
    (FONT, size)
        .into_font()
        .style(FontStyle::Bold)
        .color(&TEXT_COLOUR)
}

/// Draws `text` anchored at `at` (pixels of `area`).
pub(crate) fn draw_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    at: (i32, i32),
    style: &TextStyle,
    anchor: (HPos, VPos),
) -> FigureResult<DB> {
    area.draw(&Text::new(
        text.to_string(),
        at,
        style.pos(Pos::new(anchor.0, anchor.1)),
    ))
}

/// Draws a figure title in bold `size`, centred in the top band `band` pixels high.
pub(crate) fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
    band: u32,
) -> FigureResult<DB> {
    let (width, _) = area.dim_in_pixel();
    draw_text(
        area,
        title,
        (width as i32 / 2, (band / 2) as i32),
        &bold(size),
        (HPos::Center, VPos::Center),
    )
}

/// Draws a figure title centred at the top and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
) -> std::result::Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let band = (size * 1.9).round() as u32;
    draw_title(area, title, size, band)?;
    Ok(area.margin(band, 0, 0, 0))
}

/// A "nice" round step (1, 2 or 5 times a power of ten) near `raw`.
pub(crate) fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let power = 10f64.powf(raw.log10().floor());
    let fraction = raw / power;
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.5 {
        2.0
    } else if fraction < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * power
}

/// A tick label: a number with at most three decimals and no trailing zeros.
pub fn tick(value: f64) -> String {
    let text = format!("{value:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

/// A range padded by `fraction` of its span each side (never empty).
pub(crate) fn padded(lo: f64, hi: f64, fraction: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && hi >= lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let span = (hi - lo).max(1e-9);
    let pad = span * fraction;
    (lo - pad)..(hi + pad)
}

/// The smallest and largest of `values` (finite ones only).
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("b.svg")).unwrap(), Format::Svg);
        assert_eq!(Format::from_path(Path::new("b.gif")).unwrap(), Format::Gif);
        let error = Format::from_path(Path::new("b.jpg"))
            .unwrap_err()
            .to_string();
        assert!(error.contains("b.jpg") && error.contains(".png"), "{error}");
        assert!(Format::still_from_path(Path::new("b.gif")).is_err());
    }

    #[test]
    fn fonts_register_from_embedded_bytes() {
        ensure_fonts().unwrap();
        let (w, h) = font(20.0).font.box_size("Filmstrip").unwrap();
        assert!(w > 40 && h > 10, "{w}x{h}");
    }

    #[test]
    fn resampling_keeps_flat_colours_and_averages_when_shrinking() {
        let (width, height) = (300u32, 100u32);
        let mut pixels = Vec::new();
        for _y in 0..height {
            for x in 0..width {
                // Alternating black and white columns: grey when halved.
                let v = if x % 2 == 0 { 0 } else { 255 };
                pixels.extend([v, v, 200]);
            }
        }
        let image = RgbImage {
            width,
            height,
            pixels,
        };
        let half = image.resized(150).unwrap();
        assert_eq!((half.width, half.height), (150, 50));
        assert!(half
            .pixels
            .chunks(3)
            .all(|p| (p[0] as i32 - 128).abs() <= 1 && p[2] == 200));
        let double = image.resized(600).unwrap();
        assert_eq!((double.width, double.height), (600, 200));
        assert!(double.pixels.chunks(3).all(|p| p[2] == 200));
        assert!(image.resized(0).is_err());
    }

    #[test]
    fn nice_steps_are_round() {
        assert_eq!(nice_step(0.23), 0.2);
        assert_eq!(nice_step(4.0), 5.0);
        assert_eq!(nice_step(80.0), 100.0);
    }
}
