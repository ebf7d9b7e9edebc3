//! choreo-render: the project's figures, drawn with plotters in an embedded font
//! (DejaVu Sans, registered from the `dejavu` crate's bytes; no system fonts).
//!
//! Every figure is plain data ([`stick::PoseFigure`], [`filmstrip::Filmstrip`],
//! [`attractor::AttractorFigure`], [`map::VariationMapFigure`],
//! [`angles::AngleTracesFigure`], [`graph::TransitionGraphFigure`]) implementing
//! [`Figure`]; [`render`] turns it into PNG or SVG bytes (or [`render_rgb`] into pixels),
//! and [`anim::Animation::render_gif`] makes a GIF. Writing the bytes is the caller's
//! job, so that the binary can write atomically and never onto an input.
//!
//! ```
//! use choreo_motion::{synthetic, Pose};
//! use choreo_render::stick::{PoseFigure, StickPose, View};
//! use choreo_render::{render, render_rgb, Format};
//!
//! let skeleton = synthetic::skeleton();
//! let pose = StickPose::from_pose(&skeleton, &Pose::rest(&skeleton));
//! let figure = PoseFigure::new("rest pose", pose, vec![View::FRONT, View::SIDE]);
//! let png = render(&figure, Format::Png).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! // Not blank: the bones and dots are drawn.
//! assert!(render_rgb(&figure).unwrap().count_unlike([255, 255, 255]) > 1000);
//! ```

mod common;

pub mod angles;
pub mod anim;
pub mod attractor;
pub mod filmstrip;
pub mod graph;
pub mod map;
pub mod measures;
pub mod palette;
pub mod stick;

pub use common::{
    render, render_for_path, render_png, render_png_with, render_rgb, render_svg, tick, Figure,
    FigureResult, Format, PngOptions, RenderError, Result, RgbImage,
};
