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
//! use choreo_motion::{Channel, Joint, Pose, Skeleton};
//! use choreo_render::stick::{PoseFigure, StickPose, View};
//! use choreo_render::{render, render_rgb, Format};
//! use glam::DVec3;
//!
//! let joint = |name: &str, parent, offset| Joint {
//!     name: name.into(), parent, offset, channels: vec![Channel::Zrotation], end_site: None,
//! };
//! let skeleton = Skeleton::new(vec![
//!     joint("pelvis", None, DVec3::new(0.0, 90.0, 0.0)),
//!     joint("l_knee", Some(0), DVec3::new(10.0, -45.0, 0.0)),
//!     joint("r_knee", Some(0), DVec3::new(-10.0, -45.0, 0.0)),
//! ]).unwrap();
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
