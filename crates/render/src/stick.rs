//! Stick figures: a pose from forward kinematics drawn as bones and joint dots, left and
//! right sides in two colours, over the floor, from any view, at one scale per figure.

use crate::common::*;
use choreo_motion::root::BodyCentre;
use choreo_motion::{side_of, Pose, Side, Skeleton};
use glam::DVec3;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// A posture as plain data: joint positions in world space (Y up), each joint's
/// parent and side, plus bone tips (BVH end sites) that get a bone but no dot.
#[derive(Debug, Clone, PartialEq)]
pub struct StickPose {
    pub joints: Vec<DVec3>,
    pub parents: Vec<Option<usize>>,
    pub sides: Vec<Side>,
    /// (joint, tip position) for each end site.
    pub tips: Vec<(usize, DVec3)>,
}

/// The joints of a skeleton that a stick figure draws, the bones between them and each
/// one's side: worked out once per skeleton, then used for every pose drawn on it.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureJoints {
    /// The drawn joints, as skeleton indices in the skeleton's order: every joint but
    /// a rig's nodes above the body ([`BodyCentre::rig_nodes`]).
    pub joints: Vec<usize>,
    /// Each drawn joint's parent, as an index into `joints` (None for the figure's root).
    pub parents: Vec<Option<usize>>,
    /// Each drawn joint's side, by its name.
    pub sides: Vec<Side>,
}

impl FigureJoints {
    pub fn of(skeleton: &Skeleton) -> FigureJoints {
        let centre = BodyCentre::of(skeleton);
        let rig = centre.rig_nodes();
        let joints: Vec<usize> = (0..skeleton.len()).filter(|j| !rig.contains(j)).collect();
        let mut drawn_at = vec![None; skeleton.len()];
        for (k, &j) in joints.iter().enumerate() {
            drawn_at[j] = Some(k);
        }
        let parents = joints
            .iter()
            .map(|&j| skeleton.parent(j).and_then(|p| drawn_at[p]))
            .collect();
        let sides = joints
            .iter()
            .map(|&j| side_of(&skeleton.joints()[j].name))
            .collect();
        FigureJoints {
            joints,
            parents,
            sides,
        }
    }

    /// The stick figure of `pose` on `skeleton` (the skeleton this was made of),
    /// through forward kinematics.
    pub fn pose(&self, skeleton: &Skeleton, pose: &Pose) -> StickPose {
        let transforms = choreo_motion::forward_kinematics(skeleton, pose);
        let tips = self
            .joints
            .iter()
            .enumerate()
            .filter_map(|(k, &j)| {
                skeleton.joints()[j]
                    .end_site
                    .map(|offset| (k, transforms[j].position + transforms[j].rotation * offset))
            })
            .collect();
        StickPose {
            joints: self
                .joints
                .iter()
                .map(|&j| transforms[j].position)
                .collect(),
            parents: self.parents.clone(),
            sides: self.sides.clone(),
            tips,
        }
    }
}

impl StickPose {
    /// The stick figure of `pose` on `skeleton`, through forward kinematics.
    pub fn from_pose(skeleton: &Skeleton, pose: &Pose) -> StickPose {
        FigureJoints::of(skeleton).pose(skeleton, pose)
    }

    /// The stick figures of `poses` on `skeleton`, its figure worked out once.
    pub fn from_poses<'a>(
        skeleton: &Skeleton,
        poses: impl IntoIterator<Item = &'a Pose>,
    ) -> Vec<StickPose> {
        let figure = FigureJoints::of(skeleton);
        poses
            .into_iter()
            .map(|pose| figure.pose(skeleton, pose))
            .collect()
    }

    /// Every posture of a clip.
    pub fn from_clip(clip: &choreo_motion::Clip) -> Vec<StickPose> {
        StickPose::from_poses(&clip.skeleton, &clip.poses)
    }

    /// The joints, then the bone tips.
    pub fn points(&self) -> impl Iterator<Item = DVec3> + '_ {
        self.joints
            .iter()
            .copied()
            .chain(self.tips.iter().map(|(_, p)| *p))
    }

    /// Whether there is a joint and every coordinate is finite.
    pub fn is_drawable(&self) -> bool {
        !self.joints.is_empty()
            && self.points().all(|p| p.is_finite())
            && self.parents.len() == self.joints.len()
            && self.sides.len() == self.joints.len()
    }
}

/// A viewing direction: the camera's azimuth about the vertical axis (0 = in front,
/// on +Z looking toward -Z; 90 = on +X) and its elevation above the floor (90 = top).
/// The projection is orthographic, so sizes are true at any depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
}

impl View {
    pub const FRONT: View = View {
        azimuth_deg: 0.0,
        elevation_deg: 0.0,
    };
    pub const SIDE: View = View {
        azimuth_deg: 90.0,
        elevation_deg: 0.0,
    };
    pub const TOP: View = View {
        azimuth_deg: 0.0,
        elevation_deg: 90.0,
    };
    /// A three-quarter view from above, good for a single posture.
    pub const OBLIQUE: View = View {
        azimuth_deg: 35.0,
        elevation_deg: 20.0,
    };

    /// Parses `front`, `side`, `top`, `oblique`, or `AZIMUTH:ELEVATION` in degrees.
    pub fn parse(text: &str) -> Option<View> {
        match text.trim().to_ascii_lowercase().as_str() {
            "front" => Some(View::FRONT),
            "side" => Some(View::SIDE),
            "top" => Some(View::TOP),
            "oblique" => Some(View::OBLIQUE),
            other => {
                let (a, e) = other.split_once(':')?;
                let azimuth_deg: f64 = a.trim().parse().ok()?;
                let elevation_deg: f64 = e.trim().parse().ok()?;
                (azimuth_deg.is_finite() && (-90.0..=90.0).contains(&elevation_deg)).then_some(
                    View {
                        azimuth_deg,
                        elevation_deg,
                    },
                )
            }
        }
    }

    /// A short name: front, side, top, or "az 35°, el 20°".
    pub fn name(&self) -> String {
        match (self.azimuth_deg, self.elevation_deg) {
            (a, e) if a == 0.0 && e == 0.0 => "front".into(),
            (a, e) if a == 90.0 && e == 0.0 => "side".into(),
            (a, e) if a == 0.0 && e == 90.0 => "top".into(),
            (a, e) => format!("az {a:.0}°, el {e:.0}°"),
        }
    }

    /// The screen's right and up directions and the direction toward the camera.
    pub fn basis(&self) -> (DVec3, DVec3, DVec3) {
        let (a, e) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        let toward_camera = DVec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos());
        let right = DVec3::new(a.cos(), 0.0, -a.sin());
        let up = toward_camera.cross(right);
        (right, up, toward_camera)
    }

    /// A world point on the screen plane (right, up) and its depth toward the camera.
    pub fn project(&self, point: DVec3) -> (f64, f64, f64) {
        let (right, up, toward) = self.basis();
        (point.dot(right), point.dot(up), point.dot(toward))
    }
}

impl std::str::FromStr for View {
    type Err = RenderError;
    fn from_str(text: &str) -> Result<View> {
        View::parse(text).ok_or_else(|| RenderError::UnknownView(text.to_string()))
    }
}

/// What one skeleton length unit is, for scale bars.
#[derive(Debug, Clone, PartialEq)]
pub enum LengthUnit {
    /// A known length in metres (0.01 for a BVH in centimetres, 0.0254 / 0.45 for a
    /// CMU ASF): bars are labelled in centimetres or metres.
    Metres(f64),
    /// Unknown: bars are labelled in the skeleton's own units, by this name.
    Named(String),
}

impl LengthUnit {
    /// A unit nobody named: bars say "units".
    pub fn unknown() -> LengthUnit {
        LengthUnit::Named("units".into())
    }

    /// `mm`, `cm`, `m`, `in` or `ft` as lengths; any other word names a unit of
    /// unknown length.
    pub fn parse(text: &str) -> LengthUnit {
        match text.trim().to_ascii_lowercase().as_str() {
            "mm" => LengthUnit::Metres(0.001),
            "cm" => LengthUnit::Metres(0.01),
            "m" => LengthUnit::Metres(1.0),
            "in" | "inch" | "inches" => LengthUnit::Metres(0.0254),
            "ft" | "foot" | "feet" => LengthUnit::Metres(0.3048),
            _ => LengthUnit::Named(text.trim().to_string()),
        }
    }
}

impl std::str::FromStr for LengthUnit {
    type Err = std::convert::Infallible;
    /// As [`LengthUnit::parse`]: every word names a unit.
    fn from_str(text: &str) -> std::result::Result<LengthUnit, Self::Err> {
        Ok(LengthUnit::parse(text))
    }
}

impl LengthUnit {
    /// The unit that makes a person of `height` skeleton units (the largest vertical
    /// extent of the joints over a clip: 1.5 to 1.9 m standing, up to about 2.4 m with
    /// the arms raised) a person: centimetres for 100 to 260, metres for 1 to 2.6,
    /// millimetres for 1000 to 2600; unknown otherwise (a child, a scaled rig).
    pub fn from_figure_height(height: f64) -> LengthUnit {
        [(0.01, 100.0), (1.0, 1.0), (0.001, 1000.0)]
            .into_iter()
            .find(|&(_, low)| height >= low && height <= 2.6 * low)
            .map_or_else(LengthUnit::unknown, |(metres, _)| {
                LengthUnit::Metres(metres)
            })
    }

    /// A round scale bar near `target` skeleton units: its length in skeleton units
    /// and its label ("50 cm", "1 m", "20 units").
    pub fn bar(&self, target: f64) -> (f64, String) {
        match self {
            LengthUnit::Metres(metres) => {
                let length = nice_step(target * metres);
                let label = if length >= 1.0 {
                    format!("{} m", tick(length))
                } else if length >= 0.01 {
                    format!("{} cm", tick(length * 100.0))
                } else {
                    format!("{} mm", tick(length * 1000.0))
                };
                (length / metres, label)
            }
            LengthUnit::Named(name) => {
                let length = nice_step(target);
                (length, format!("{} {name}", tick(length)))
            }
        }
    }
}

/// One scale for every panel of a figure: pixels per skeleton unit, and how panels
/// are framed. Views from the side frame each pose horizontally on its root and
/// vertically on a shared range that includes the floor; views from high above frame
/// every pose on one fixed floor frame, so that travel across the floor shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StickScale {
    pub view: View,
    pub pixels_per_unit: f64,
    /// Height of the floor (world Y).
    pub floor: f64,
    /// The screen point at every panel's centre: (horizontal, vertical); a horizontal
    /// of None centres each pose's root.
    pub centre: (Option<f64>, f64),
    /// The floor grid's centre (world X, Z) when the frame is fixed; else each root.
    pub floor_centre: Option<(f64, f64)>,
    /// A figure's typical height, for the floor grid's spacing.
    pub body_size: f64,
}

impl StickScale {
    /// A scale that fits every pose of `poses` into a panel of `panel` pixels.
    pub fn fit<'a>(
        poses: impl IntoIterator<Item = &'a StickPose> + Clone,
        view: View,
        panel: (u32, u32),
    ) -> StickScale {
        let floor = extent(
            poses
                .clone()
                .into_iter()
                .flat_map(|p| p.points().map(|q| q.y)),
        )
        .0;
        let floor = if floor.is_finite() { floor } else { 0.0 };
        let high_view = view.elevation_deg.abs() > 45.0;
        let mut half_width = 0.0f64;
        let (mut u_lo, mut u_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut v_lo, mut v_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut x_lo, mut x_hi, mut z_lo, mut z_hi) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut body_size = 0.0f64;
        for pose in poses {
            if pose.joints.is_empty() {
                continue;
            }
            let root = pose.joints[0];
            let (u0, _, _) = view.project(root);
            let (lo, hi) = extent(pose.points().map(|p| p.y));
            body_size = body_size.max(hi - lo);
            (x_lo, x_hi, z_lo, z_hi) = (
                x_lo.min(root.x),
                x_hi.max(root.x),
                z_lo.min(root.z),
                z_hi.max(root.z),
            );
            for point in pose.points() {
                let (u, v, _) = view.project(point);
                half_width = half_width.max((u - u0).abs());
                (u_lo, u_hi, v_lo, v_hi) = (u_lo.min(u), u_hi.max(u), v_lo.min(v), v_hi.max(v));
            }
            if !high_view {
                // The floor under the root is part of the picture.
                let (_, v_floor, _) = view.project(DVec3::new(root.x, floor, root.z));
                (v_lo, v_hi) = (v_lo.min(v_floor), v_hi.max(v_floor));
            }
        }
        let body_size = if body_size > 0.0 { body_size } else { 1.0 };
        let usable = (panel.0 as f64 * 0.86, panel.1 as f64 * 0.86);
        if !v_lo.is_finite() {
            return StickScale {
                view,
                pixels_per_unit: usable.0.min(usable.1) / body_size,
                floor,
                centre: (None, 0.0),
                floor_centre: None,
                body_size,
            };
        }
        let least = body_size * 0.25;
        let height = (v_hi - v_lo).max(least);
        let vertical = (v_lo + v_hi) / 2.0;
        if high_view {
            // One floor frame for every panel: the whole travel fits.
            let width = (u_hi - u_lo).max(least);
            StickScale {
                view,
                pixels_per_unit: (usable.0 / width).min(usable.1 / height),
                floor,
                centre: (Some((u_lo + u_hi) / 2.0), vertical),
                floor_centre: Some(((x_lo + x_hi) / 2.0, (z_lo + z_hi) / 2.0)),
                body_size,
            }
        } else {
            let half_width = half_width.max(least);
            StickScale {
                view,
                pixels_per_unit: (usable.0 / (2.0 * half_width)).min(usable.1 / height),
                floor,
                centre: (None, vertical),
                floor_centre: None,
                body_size,
            }
        }
    }

    /// Where `pose` maps into a panel of `panel` pixels: world point to pixel.
    pub fn framing(&self, pose: &StickPose, panel: (u32, u32)) -> PanelFraming {
        let root = pose.joints.first().copied().unwrap_or(DVec3::ZERO);
        let (u0, _, _) = self.view.project(root);
        PanelFraming {
            view: self.view,
            pixels_per_unit: self.pixels_per_unit,
            centre_world: (self.centre.0.unwrap_or(u0), self.centre.1),
            centre_pixel: (panel.0 as f64 / 2.0, panel.1 as f64 / 2.0),
        }
    }

    /// Whether every panel shares one floor frame (views from high above).
    pub fn fixed_floor(&self) -> bool {
        self.floor_centre.is_some()
    }

    /// Where every point of `pose` (joints, then bone tips) lands in a panel of
    /// `panel` pixels.
    pub fn point_pixels(&self, pose: &StickPose, panel: (u32, u32)) -> Vec<(i32, i32)> {
        let framing = self.framing(pose, panel);
        pose.points().map(|p| framing.pixel(p)).collect()
    }
}

/// The map from world points to one panel's pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PanelFraming {
    pub view: View,
    pub pixels_per_unit: f64,
    pub centre_world: (f64, f64),
    pub centre_pixel: (f64, f64),
}

impl PanelFraming {
    /// The pixel (in panel coordinates) where a world point lands.
    pub fn pixel(&self, point: DVec3) -> (i32, i32) {
        let (u, v, _) = self.view.project(point);
        (
            (self.centre_pixel.0 + (u - self.centre_world.0) * self.pixels_per_unit).round() as i32,
            (self.centre_pixel.1 - (v - self.centre_world.1) * self.pixels_per_unit).round() as i32,
        )
    }
}

/// Joints whose bone is shorter than this fraction of the body's size get no dot.
pub(crate) const DOT_MIN_BONE: f64 = 0.04;

/// The colour of a side's bones and joint dots.
pub fn side_colour(side: Side) -> RGBColor {
    match side {
        Side::Left => LEFT_COLOUR,
        Side::Right => RIGHT_COLOUR,
        Side::Centre => CENTRE_COLOUR,
    }
}

/// Clips the segment a-b to the rectangle [0, w] x [0, h] (Liang-Barsky).
fn clip_segment(a: (f64, f64), b: (f64, f64), w: f64, h: f64) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some({
        (
            (a.0 + t0 * dx, a.1 + t0 * dy),
            (a.0 + t1 * dx, a.1 + t1 * dy),
        )
    })
}

/// Draws one posture into `area` (a panel): the floor grid, bones far to near, then
/// joint dots. Returns the framing used, so callers can find joints' pixels.
pub(crate) fn draw_stick_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pose: &StickPose,
    scale: &StickScale,
) -> std::result::Result<PanelFraming, DrawingAreaErrorKind<DB::ErrorType>> {
    let panel = area.dim_in_pixel();
    let framing = scale.framing(pose, panel);
    let (w, h) = (panel.0 as f64, panel.1 as f64);
    let thickness = (panel.0.min(panel.1) as f64 / 75.0).clamp(1.5, 5.0);

    // Floor: a grid on the floor plane, around the root, or over the whole panel
    // around the fixed frame's centre.
    let root = pose.joints.first().copied().unwrap_or(DVec3::ZERO);
    let (centre_x, centre_z, reach, step, inset) = match scale.floor_centre {
        Some((x, z)) => {
            // About eight squares across the panel, a margin between panels.
            let across = w.max(h) / scale.pixels_per_unit;
            let panel_reach = (w.hypot(h) / 2.0) / scale.pixels_per_unit;
            let tilt = scale.view.elevation_deg.to_radians().sin().abs().max(0.5);
            (x, z, panel_reach / tilt, nice_step(across / 8.0), 6.0)
        }
        None => {
            let step = nice_step(scale.body_size / 4.0);
            (root.x, root.z, scale.body_size * 0.6, step, 0.0)
        }
    };
    let lines = (reach / step).ceil().clamp(1.0, 200.0) as i64;
    let (cx, cz) = (
        (centre_x / step).round() * step,
        (centre_z / step).round() * step,
    );
    let floor_style = ShapeStyle::from(&FLOOR_COLOUR).stroke_width(1);
    let floor_segment = |a: DVec3, b: DVec3| -> FigureResult<DB> {
        let shift = |p: (i32, i32)| (p.0 as f64 - inset, p.1 as f64 - inset);
        if let Some((p, q)) = clip_segment(
            shift(framing.pixel(a)),
            shift(framing.pixel(b)),
            w - 1.0 - 2.0 * inset,
            h - 1.0 - 2.0 * inset,
        ) {
            let back = |p: (f64, f64)| ((p.0 + inset) as i32, (p.1 + inset) as i32);
            area.draw(&PathElement::new(vec![back(p), back(q)], floor_style))?;
        }
        Ok(())
    };
    let y = scale.floor;
    let half = lines as f64 * step;
    for k in -lines..=lines {
        let offset = k as f64 * step;
        floor_segment(
            DVec3::new(cx + offset, y, cz - half),
            DVec3::new(cx + offset, y, cz + half),
        )?;
        floor_segment(
            DVec3::new(cx - half, y, cz + offset),
            DVec3::new(cx + half, y, cz + offset),
        )?;
    }

    // Bones, far ones first.
    let (_, _, toward) = scale.view.basis();
    let mut bones: Vec<(f64, DVec3, DVec3, Side)> = Vec::new();
    for (child, parent) in pose.parents.iter().enumerate() {
        if let Some(parent) = *parent {
            let (a, b) = (pose.joints[parent], pose.joints[child]);
            bones.push(((a + b).dot(toward), a, b, pose.sides[child]));
        }
    }
    for &(joint, tip) in &pose.tips {
        let a = pose.joints[joint];
        bones.push(((a + tip).dot(toward), a, tip, pose.sides[joint]));
    }
    bones.sort_by(|x, y| x.0.total_cmp(&y.0));
    for (_, a, b, side) in &bones {
        let style = ShapeStyle::from(&side_colour(*side)).stroke_width(thickness.round() as u32);
        area.draw(&PathElement::new(
            vec![framing.pixel(*a), framing.pixel(*b)],
            style,
        ))?;
    }

    // Joint dots, far ones first; joints very close to their parent (fingers, twist
    // bones) get none, so that hands do not turn into blobs.
    let dotted: Vec<bool> = (0..pose.joints.len())
        .map(|i| match pose.parents[i] {
            None => true,
            Some(p) => (pose.joints[i] - pose.joints[p]).length() >= DOT_MIN_BONE * scale.body_size,
        })
        .collect();
    let radius = (thickness * 1.3).round().max(2.0) as i32;
    let mut order: Vec<usize> = (0..pose.joints.len()).collect();
    order.sort_by(|&i, &j| {
        pose.joints[i]
            .dot(toward)
            .total_cmp(&pose.joints[j].dot(toward))
    });
    for i in order {
        if !dotted[i] {
            continue;
        }
        let colour = side_colour(pose.sides[i]);
        area.draw(&Circle::new(
            framing.pixel(pose.joints[i]),
            radius,
            colour.filled(),
        ))?;
    }
    Ok(framing)
}

/// Draws a horizontal scale bar of a round length in `units` at `at` (its left end).
pub(crate) fn draw_scale_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &StickScale,
    at: (i32, i32),
    units: &LengthUnit,
    text_size: f64,
) -> FigureResult<DB> {
    let (length, label) = units.bar(scale.body_size / 4.0);
    let pixels = (length * scale.pixels_per_unit).round() as i32;
    let style = ShapeStyle::from(&TEXT_COLOUR).stroke_width(2);
    area.draw(&PathElement::new(vec![at, (at.0 + pixels, at.1)], style))?;
    for x in [at.0, at.0 + pixels] {
        area.draw(&PathElement::new(vec![(x, at.1 - 4), (x, at.1 + 4)], style))?;
    }
    draw_text(
        area,
        &label,
        (at.0 + pixels + 8, at.1),
        &font(text_size),
        (HPos::Left, VPos::Center),
    )
}

/// Draws the left/right colour key at `at` (top-left corner).
pub(crate) fn draw_side_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    text_size: f64,
) -> FigureResult<DB> {
    let mut x = at.0;
    for (label, colour) in [
        ("left", LEFT_COLOUR),
        ("right", RIGHT_COLOUR),
        ("centre", CENTRE_COLOUR),
    ] {
        let r = (text_size * 0.3).round() as i32;
        area.draw(&PathElement::new(
            vec![(x, at.1), (x + 3 * r, at.1)],
            ShapeStyle::from(&colour).stroke_width(3),
        ))?;
        area.draw(&Circle::new((x + 3 * r, at.1), r, colour.filled()))?;
        x += 4 * r + 4;
        draw_text(
            area,
            label,
            (x, at.1),
            &font(text_size),
            (HPos::Left, VPos::Center),
        )?;
        x += (text_size * 0.62 * label.len() as f64) as i32 + 2 * r + 8;
    }
    Ok(())
}

/// One posture seen from one or more views, side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFigure {
    pub title: String,
    pub pose: StickPose,
    pub views: Vec<View>,
    /// The skeleton's length unit, for the scale bar.
    pub units: LengthUnit,
    /// Each view's panel size in pixels.
    pub panel: (u32, u32),
}

/// Height of the title band, caption band and key band of a pose figure, in pixels.
const POSE_TITLE: u32 = 56;
const POSE_CAPTION: u32 = 34;
const POSE_KEY: u32 = 40;

impl PoseFigure {
    pub fn new(title: impl Into<String>, pose: StickPose, views: Vec<View>) -> PoseFigure {
        PoseFigure {
            title: title.into(),
            pose,
            views,
            units: LengthUnit::unknown(),
            panel: (480, 600),
        }
    }

    /// The scale shared by the figure's panels.
    fn scales(&self) -> Vec<StickScale> {
        // One pixels-per-unit across views: the smallest that fits them all.
        let fitted: Vec<StickScale> = self
            .views
            .iter()
            .map(|view| StickScale::fit([&self.pose], *view, self.panel))
            .collect();
        let shared = fitted
            .iter()
            .map(|s| s.pixels_per_unit)
            .fold(f64::INFINITY, f64::min);
        fitted
            .into_iter()
            .map(|s| StickScale {
                pixels_per_unit: shared,
                ..s
            })
            .collect()
    }

    /// Where each joint lands in the rendered image, for each view (image pixels).
    pub fn joint_pixels(&self) -> Vec<Vec<(i32, i32)>> {
        self.scales()
            .iter()
            .enumerate()
            .map(|(v, scale)| {
                let framing = scale.framing(&self.pose, self.panel);
                let x0 = (v as u32 * self.panel.0) as i32;
                self.pose
                    .joints
                    .iter()
                    .map(|p| {
                        let (x, y) = framing.pixel(*p);
                        (x0 + x, POSE_TITLE as i32 + y)
                    })
                    .collect()
            })
            .collect()
    }
}

impl Figure for PoseFigure {
    fn size(&self) -> (u32, u32) {
        (
            self.panel.0 * self.views.len().max(1) as u32,
            POSE_TITLE + self.panel.1 + POSE_CAPTION + POSE_KEY,
        )
    }

    fn validate(&self) -> Result<()> {
        if self.views.is_empty() {
            return Err(RenderError::Invalid(
                "a pose figure needs at least one view".into(),
            ));
        }
        if !self.pose.is_drawable() {
            return Err(RenderError::Invalid(
                "the pose has no joints or non-finite positions".into(),
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> FigureResult<DB> {
        let (width, height) = area.dim_in_pixel();
        draw_title(area, &self.title, 26.0, POSE_TITLE)?;
        let scales = self.scales();
        for (v, scale) in scales.iter().enumerate() {
            let x0 = (v as u32 * self.panel.0) as i32;
            let panel = area.clone().shrink((x0, POSE_TITLE as i32), self.panel);
            draw_stick_panel(&panel, &self.pose, scale)?;
            draw_text(
                area,
                &format!("{} view", scale.view.name()),
                (
                    x0 + self.panel.0 as i32 / 2,
                    (POSE_TITLE + self.panel.1) as i32 + POSE_CAPTION as i32 / 2,
                ),
                &font(20.0),
                (HPos::Center, VPos::Center),
            )?;
            if v > 0 {
                area.draw(&PathElement::new(
                    vec![
                        (x0, POSE_TITLE as i32 + 10),
                        (x0, (POSE_TITLE + self.panel.1) as i32 - 10),
                    ],
                    ShapeStyle::from(&FLOOR_COLOUR).stroke_width(1),
                ))?;
            }
        }
        let key_y = height as i32 - POSE_KEY as i32 / 2;
        draw_side_legend(area, (16, key_y), 18.0)?;
        if let Some(scale) = scales.first() {
            draw_scale_bar(area, scale, (width as i32 - 260, key_y), &self.units, 18.0)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bars_speak_the_skeletons_unit() {
        // A CMU ASF unit is 1/0.45 inch: a bar near 8 units is 50 cm, 8.86 units long.
        let asf = LengthUnit::Metres(0.0254 / 0.45);
        let (length, label) = asf.bar(8.0);
        assert_eq!(label, "50 cm");
        assert!((length - 0.5 / (0.0254 / 0.45)).abs() < 1e-9);
        assert_eq!(LengthUnit::Metres(0.01).bar(42.0).1, "50 cm");
        assert_eq!(LengthUnit::Metres(1.0).bar(1.2).1, "1 m");
        assert_eq!(LengthUnit::unknown().bar(42.0).1, "50 units");
        assert_eq!(LengthUnit::parse("cm"), LengthUnit::Metres(0.01));
        assert_eq!(
            LengthUnit::parse("hands"),
            LengthUnit::Named("hands".into())
        );
    }

    #[test]
    fn a_persons_height_tells_centimetres_from_metres() {
        assert_eq!(
            LengthUnit::from_figure_height(172.0),
            LengthUnit::Metres(0.01)
        );
        assert_eq!(
            LengthUnit::from_figure_height(1.72),
            LengthUnit::Metres(1.0)
        );
        assert_eq!(
            LengthUnit::from_figure_height(1720.0),
            LengthUnit::Metres(0.001)
        );
        // CMU ASF units (about 30 for a dancer) say nothing on their own.
        assert_eq!(LengthUnit::from_figure_height(30.5), LengthUnit::unknown());
    }
}
