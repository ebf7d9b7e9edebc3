//! ASF/AMC, the Acclaim formats of the CMU motion capture database.
//!
//! An ASF file describes a skeleton: `:units`, the `:root`, each bone's direction,
//! length, axis frame, degrees of freedom and limits in `:bonedata`, and the tree in
//! `:hierarchy`. An AMC file holds the motion: frame-number lines, then one line per
//! bone (`name v1 v2 ...`, the bones in any order). AMC files have no frame rate; CMU
//! recorded at 120 fps.
//!
//! Conversion to a [`Clip`] gives a BVH-like skeleton with world-aligned joint frames:
//! a joint at each bone's start, whose children sit at `direction * length`, with local
//! rotation `C * M * C^-1` (C from the bone's `axis`, M from the frame's values). Lengths
//! stay in the file's units (see [`Asf::meters_per_unit`]). See `docs/formats.md`.

use crate::bvh::{parse_number, read_bytes, without_byte_order_mark, MAX_MAGNITUDE};
use crate::clip::{forward_kinematics, Clip, Pose};
use crate::error::{MotionError, Result};
use crate::quat::{self, Axis};
use crate::skeleton::{Channel, Joint, Skeleton};
use glam::{DQuat, DVec3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::str::SplitWhitespace;

/// The frame rate AMC files are read at unless told otherwise (the CMU capture rate).
pub const DEFAULT_AMC_FPS: f64 = 120.0;

/// How the ASF (and, unless the AMC says otherwise, the AMC) gives angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    Degrees,
    Radians,
}

impl AngleUnit {
    fn to_radians(self, value: f64) -> f64 {
        match self {
            AngleUnit::Degrees => value.to_radians(),
            AngleUnit::Radians => value,
        }
    }
}

/// The ASF `:units` block.
#[derive(Debug, Clone, PartialEq)]
pub struct Units {
    pub mass: f64,
    /// The `length` scale: file lengths are inches times this (0.45 in CMU files).
    pub length: f64,
    pub angle: AngleUnit,
}

/// One degree of freedom of the root or a bone, as ASF names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    Tx,
    Ty,
    Tz,
    Rx,
    Ry,
    Rz,
}

impl Dof {
    fn parse(token: &str) -> Option<Dof> {
        match token.to_ascii_lowercase().as_str() {
            "tx" => Some(Dof::Tx),
            "ty" => Some(Dof::Ty),
            "tz" => Some(Dof::Tz),
            "rx" => Some(Dof::Rx),
            "ry" => Some(Dof::Ry),
            "rz" => Some(Dof::Rz),
            _ => None,
        }
    }

    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Rx | Dof::Ry | Dof::Rz)
    }

    /// The axis the degree of freedom moves or turns along.
    pub fn axis(self) -> Axis {
        match self {
            Dof::Tx | Dof::Rx => Axis::X,
            Dof::Ty | Dof::Ry => Axis::Y,
            Dof::Tz | Dof::Rz => Axis::Z,
        }
    }
}

/// The ASF `:root` block.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    /// The order of the six (or fewer) values on an AMC `root` line.
    pub order: Vec<Dof>,
    /// The order of the `orientation` rotations, first applied first.
    pub axis_order: [Axis; 3],
    /// The rest position, in file units.
    pub position: DVec3,
    /// The `orientation` angles by axis (X, Y, Z), in radians.
    pub orientation: DVec3,
}

/// One bone of `:bonedata`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    pub name: String,
    /// Unit direction from the bone's start to its end, in world axes at rest.
    pub direction: DVec3,
    /// In file units.
    pub length: f64,
    /// The `axis` angles by axis (X, Y, Z), in radians.
    pub axis: DVec3,
    /// The order of the `axis` rotations, first applied first.
    pub axis_order: [Axis; 3],
    /// The rotational degrees of freedom in AMC value order.
    pub dofs: Vec<Dof>,
    /// One `(min, max)` per dof, in radians (infinite where the file says `inf`).
    pub limits: Vec<(f64, f64)>,
    /// The parent bone, `None` for a child of the root.
    pub parent: Option<usize>,
}

/// A parsed ASF skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct Asf {
    pub path: PathBuf,
    pub name: String,
    pub units: Units,
    pub root: Root,
    /// In file order.
    pub bones: Vec<Bone>,
}

/// One AMC frame: root values in the root's `order`, then each bone's values in its
/// `dof` order (indexed like [`Asf::bones`]); angles in radians, lengths in file units.
#[derive(Debug, Clone, PartialEq)]
pub struct AmcFrame {
    pub root: Vec<f64>,
    pub bones: Vec<Vec<f64>>,
}

/// A parsed AMC motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Amc {
    pub frames: Vec<AmcFrame>,
    pub fully_specified: bool,
}

/// Composes rotations about `axes` with `angles`, the first listed applied first
/// (acting on column vectors: `XYZ` gives `Rz * Ry * Rx`).
fn first_applied_first(axes: &[Axis], angles: &[f64]) -> DQuat {
    axes.iter()
        .zip(angles)
        .fold(DQuat::IDENTITY, |q, (&axis, &angle)| {
            quat::axis_rotation(axis, angle) * q
        })
}

fn rotation_from_axis_angles(order: [Axis; 3], angles: DVec3) -> DQuat {
    let by_order = order.map(|axis| angles[axis.index()]);
    first_applied_first(&order, &by_order)
}

impl Bone {
    /// C: the bone's axis frame in world axes.
    pub fn axis_rotation(&self) -> DQuat {
        rotation_from_axis_angles(self.axis_order, self.axis)
    }

    /// The bone vector at rest, `direction * length`.
    pub fn vector(&self) -> DVec3 {
        self.direction * self.length
    }

    /// M: the rotation of one frame's values, in the bone's axis frame.
    pub fn motion_rotation(&self, values: &[f64]) -> DQuat {
        let axes: Vec<Axis> = self.dofs.iter().map(|d| d.axis()).collect();
        first_applied_first(&axes, values)
    }
}

impl Root {
    pub fn axis_rotation(&self) -> DQuat {
        rotation_from_axis_angles(self.axis_order, self.orientation)
    }

    /// The frame's root translation and rotation M (in the root's axis frame).
    pub fn motion(&self, values: &[f64]) -> (DVec3, DQuat) {
        let mut position = self.position;
        let mut axes = Vec::with_capacity(3);
        let mut angles = Vec::with_capacity(3);
        for (dof, &value) in self.order.iter().zip(values) {
            if dof.is_rotation() {
                axes.push(dof.axis());
                angles.push(value);
            } else {
                position[dof.axis().index()] = value;
            }
        }
        (position, first_applied_first(&axes, &angles))
    }
}

impl Asf {
    pub fn bone_index(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    /// Metres per file length unit, assuming the CMU convention that file lengths
    /// are inches times `units.length` (0.0254 / 0.45 = 0.056444 for CMU files).
    pub fn meters_per_unit(&self) -> f64 {
        0.0254 / self.units.length
    }

    /// Bones in depth-first order from the root, following `:hierarchy` order.
    fn depth_first_bones(&self) -> Vec<usize> {
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.bones.len() + 1];
        for (index, bone) in self.bones.iter().enumerate() {
            children[bone.parent.map_or(0, |p| p + 1)].push(index);
        }
        let mut order = Vec::with_capacity(self.bones.len());
        let mut stack: Vec<usize> = children[0].iter().rev().copied().collect();
        while let Some(bone) = stack.pop() {
            order.push(bone);
            stack.extend(children[bone + 1].iter().rev());
        }
        order
    }

    /// The BVH-like skeleton: joint 0 `root` (six channels) and a joint per bone at the
    /// bone's start, in depth-first order. A bone with dofs gets three rotation channels
    /// (`Zrotation Yrotation Xrotation`), one without none; a leaf bone's end is its
    /// `End Site`. Returns the skeleton and, for each bone, its joint index.
    pub fn skeleton(&self) -> (Skeleton, Vec<usize>) {
        let rotation = vec![Channel::Zrotation, Channel::Yrotation, Channel::Xrotation];
        let mut joints = vec![Joint {
            name: "root".to_string(),
            parent: None,
            offset: self.root.position,
            channels: [
                vec![Channel::Xposition, Channel::Yposition, Channel::Zposition],
                rotation.clone(),
            ]
            .concat(),
            end_site: None,
        }];
        let mut joint_of_bone = vec![0usize; self.bones.len()];
        let mut has_children = vec![false; self.bones.len()];
        for bone in &self.bones {
            if let Some(parent) = bone.parent {
                has_children[parent] = true;
            }
        }
        for bone_index in self.depth_first_bones() {
            let bone = &self.bones[bone_index];
            let (parent, offset) = match bone.parent {
                None => (0, DVec3::ZERO),
                Some(p) => (joint_of_bone[p], self.bones[p].vector()),
            };
            joint_of_bone[bone_index] = joints.len();
            joints.push(Joint {
                name: bone.name.clone(),
                parent: Some(parent),
                offset,
                channels: if bone.dofs.is_empty() {
                    Vec::new()
                } else {
                    rotation.clone()
                },
                end_site: (!has_children[bone_index]).then(|| bone.vector()),
            });
        }
        // Parents precede children and names are unique by construction.
        let skeleton = Skeleton::from_parents_first(joints);
        (skeleton, joint_of_bone)
    }

    /// The clip of an AMC motion at `fps` frames per second, named `name`.
    pub fn clip(&self, amc: &Amc, fps: f64, name: &str) -> Result<Clip> {
        if !(fps.is_finite() && fps > 0.0 && fps <= 1e6) {
            return Err(MotionError::Invalid(format!(
                "an AMC frame rate must be a positive number of frames per second, got {fps}"
            )));
        }
        let (skeleton, joint_of_bone) = self.skeleton();
        let root_axis = self.root.axis_rotation();
        let bone_axes: Vec<DQuat> = self.bones.iter().map(|b| b.axis_rotation()).collect();
        let poses = amc
            .frames
            .iter()
            .map(|frame| {
                let mut pose = Pose::rest(&skeleton);
                let (position, motion) = self.root.motion(&frame.root);
                pose.root_position = position;
                pose.rotations[0] = (root_axis * motion * root_axis.inverse()).normalize();
                for (index, bone) in self.bones.iter().enumerate() {
                    let c = bone_axes[index];
                    let m = bone.motion_rotation(&frame.bones[index]);
                    pose.rotations[joint_of_bone[index]] = (c * m * c.inverse()).normalize();
                }
                pose
            })
            .collect();
        Ok(Clip {
            name: name.to_string(),
            skeleton,
            frame_time: 1.0 / fps,
            poses,
        })
    }

    /// Global positions of the root and of each bone's end in one frame, computed the
    /// Acclaim way in each bone's own axis frame:
    /// `world_from_bone = world_from_parent * C_parent^-1 * C_bone * M_bone`,
    /// `end = start + world_from_bone * C_bone^-1 * direction * length`.
    /// Independent of [`Asf::clip`], so each checks the other.
    pub fn bone_ends(&self, frame: &AmcFrame) -> (DVec3, Vec<DVec3>) {
        let root_axis = self.root.axis_rotation();
        let (root_position, root_motion) = self.root.motion(&frame.root);
        let root_frame = root_axis * root_motion;
        let mut world_from_bone = vec![DQuat::IDENTITY; self.bones.len()];
        let mut ends = vec![DVec3::ZERO; self.bones.len()];
        for index in self.depth_first_bones() {
            let bone = &self.bones[index];
            let c = bone.axis_rotation();
            let (parent_frame, parent_axis, start) = match bone.parent {
                None => (root_frame, root_axis, root_position),
                Some(p) => (world_from_bone[p], self.bones[p].axis_rotation(), ends[p]),
            };
            let frame_rotation = parent_frame
                * parent_axis.inverse()
                * c
                * bone.motion_rotation(&frame.bones[index]);
            world_from_bone[index] = frame_rotation;
            ends[index] = start + frame_rotation * (c.inverse() * bone.vector());
        }
        (root_position, ends)
    }
}

/// Reads an ASF file.
pub fn read_asf(path: &Path) -> Result<Asf> {
    parse_asf(&read_acclaim_text(path, "an ASF text file")?, path)
}

/// Reads an AMC file against its skeleton.
pub fn read_amc(path: &Path, asf: &Asf) -> Result<Amc> {
    parse_amc(&read_acclaim_text(path, "an AMC text file")?, path, asf)
}

/// Reads an ASF or AMC file as text. Bytes that are not UTF-8 are allowed in a
/// comment (after `#`: HDM05's AMC files begin with `#!OML:ASF` and a Windows path
/// holding a Latin-1 `ü`), read there as U+FFFD; anywhere else they are an error
/// naming the file and line.
fn read_acclaim_text(path: &Path, kind: &str) -> Result<String> {
    let bytes = read_bytes(path, kind)?;
    let bytes = match String::from_utf8(bytes) {
        Ok(text) => return Ok(text),
        Err(error) => error.into_bytes(),
    };
    let mut text = String::with_capacity(bytes.len());
    for (index, line) in bytes.split(|&b| b == b'\n').enumerate() {
        if index > 0 {
            text.push('\n');
        }
        let code_end = line.iter().position(|&b| b == b'#').unwrap_or(line.len());
        let code = std::str::from_utf8(&line[..code_end]).map_err(|_| {
            MotionError::parse(
                path,
                Some(index + 1),
                format!("{kind} (found bytes that are not UTF-8 outside a comment)"),
            )
        })?;
        text.push_str(code);
        text.push_str(&String::from_utf8_lossy(&line[code_end..]));
    }
    Ok(text)
}

/// Reads an ASF and an AMC and converts them to a clip named after the AMC's stem.
pub fn read_asf_amc(asf_path: &Path, amc_path: &Path, fps: f64) -> Result<Clip> {
    let asf = read_asf(asf_path)?;
    let amc = read_amc(amc_path, &asf)?;
    let name = amc_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    asf.clip(&amc, fps, &name)
}

/// Lines without comments, with their 1-based numbers, skipping blank ones.
fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n').enumerate().filter_map(|(index, line)| {
        let line = line.split('#').next().unwrap_or("").trim();
        (!line.is_empty()).then_some((index + 1, line))
    })
}

fn axis_order(token: &str) -> Option<[Axis; 3]> {
    let axes: Vec<Axis> = token
        .chars()
        .map(|c| match c.to_ascii_uppercase() {
            'X' => Some(Axis::X),
            'Y' => Some(Axis::Y),
            'Z' => Some(Axis::Z),
            _ => None,
        })
        .collect::<Option<Vec<Axis>>>()?;
    match axes[..] {
        [a, b, c] if a != b && b != c && a != c => Some([a, b, c]),
        _ => None,
    }
}

struct AsfParser<'a> {
    path: &'a Path,
    line: usize,
}

impl AsfParser<'_> {
    fn error(&self, expected: impl Into<String>) -> MotionError {
        MotionError::parse(self.path, Some(self.line), expected)
    }

    fn number(&self, token: Option<&str>, what: &str) -> Result<f64> {
        let token = token.ok_or_else(|| self.error(format!("{what} (the line ends early)")))?;
        parse_number(token).map_err(|problem| self.error(format!("{what}, found {problem}")))
    }

    fn vec3<'t>(&self, words: &mut impl Iterator<Item = &'t str>, what: &str) -> Result<DVec3> {
        Ok(DVec3::new(
            self.number(words.next(), what)?,
            self.number(words.next(), what)?,
            self.number(words.next(), what)?,
        ))
    }

    fn limit(&self, token: &str) -> Result<f64> {
        let token = token.trim_matches(|c| c == '(' || c == ')' || c == ',');
        match token.to_ascii_lowercase().as_str() {
            "inf" | "+inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            _ => parse_number(token)
                .map_err(|problem| self.error(format!("a limit, found {problem}"))),
        }
    }
}

#[derive(Default)]
struct BoneDraft {
    name: Option<String>,
    direction: Option<DVec3>,
    length: Option<f64>,
    axis: Option<(DVec3, [Axis; 3])>,
    dofs: Vec<Dof>,
    limits: Vec<f64>,
    begin_line: usize,
}

/// The `:keyword` section an ASF line belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AsfSection {
    /// Before the first keyword, or in a section whose lines are not read
    /// (`:name`, `:version`, `:documentation`, unknown ones).
    Unread,
    Units,
    Root,
    BoneData,
    Hierarchy,
}

impl AsfSection {
    /// The section a `:keyword` line opens (`keyword` in lower case, without the colon).
    fn opened_by(keyword: &str) -> AsfSection {
        match keyword {
            "units" => AsfSection::Units,
            "root" => AsfSection::Root,
            "bonedata" => AsfSection::BoneData,
            "hierarchy" => AsfSection::Hierarchy,
            _ => AsfSection::Unread,
        }
    }
}

/// The root before its lines are read: no dofs, XYZ, at the origin.
fn unread_root() -> Root {
    Root {
        order: Vec::new(),
        axis_order: Axis::ALL,
        position: DVec3::ZERO,
        orientation: DVec3::ZERO,
    }
}

/// What has been read of an ASF file: one method per section, then [`AsfReader::finish`].
/// Angles are kept as written until the end, since `:units` may come after them.
struct AsfReader<'a> {
    at: AsfParser<'a>,
    section: AsfSection,
    name: String,
    units: Units,
    root: Option<Root>,
    root_orientation_raw: DVec3,
    bones: Vec<Bone>,
    bone_axis_raw: Vec<DVec3>,
    limits_raw: Vec<Vec<f64>>,
    /// The bone between its `begin` and `end`.
    draft: Option<BoneDraft>,
    /// Whether the previous line was a bone's `limits` (continued by `(min max)` lines).
    in_limits: bool,
    hierarchy_open: bool,
    hierarchy_done: bool,
    /// Per bone: `None` until :hierarchy names it, then its parent (`None` for the root).
    parents: Vec<Option<Option<usize>>>,
    index_of: HashMap<String, usize>,
}

impl<'a> AsfReader<'a> {
    fn new(path: &'a Path) -> Self {
        AsfReader {
            at: AsfParser { path, line: 1 },
            section: AsfSection::Unread,
            name: String::new(),
            units: Units {
                mass: 1.0,
                length: 1.0,
                angle: AngleUnit::Degrees,
            },
            root: None,
            root_orientation_raw: DVec3::ZERO,
            bones: Vec::new(),
            bone_axis_raw: Vec::new(),
            limits_raw: Vec::new(),
            draft: None,
            in_limits: false,
            hierarchy_open: false,
            hierarchy_done: false,
            parents: Vec::new(),
            index_of: HashMap::new(),
        }
    }

    /// A `:keyword` line: closes the section before it and opens the next.
    fn open_section(&mut self, keyword: &str, words: SplitWhitespace<'_>) -> Result<()> {
        if self.draft.is_some() {
            return Err(self
                .at
                .error("'end' closing the bone before the next section"));
        }
        let keyword = keyword.to_ascii_lowercase();
        match keyword.as_str() {
            "name" => self.name = words.collect::<Vec<_>>().join(" "),
            "root" => self.root = Some(unread_root()),
            "hierarchy" => self.parents = vec![None; self.bones.len()],
            _ => {}
        }
        self.section = AsfSection::opened_by(&keyword);
        Ok(())
    }

    /// A line inside the current section, whose first word is `first`.
    fn read_line<'t>(&mut self, first: &'t str, words: SplitWhitespace<'t>) -> Result<()> {
        match self.section {
            AsfSection::Unread => Ok(()),
            AsfSection::Units => self.units_line(first, words),
            AsfSection::Root => self.root_line(first, words),
            AsfSection::BoneData => self.bone_line(first, words),
            AsfSection::Hierarchy => self.hierarchy_line(first, words),
        }
    }

    fn units_line(&mut self, first: &str, mut words: SplitWhitespace<'_>) -> Result<()> {
        let value = words.next();
        match first.to_ascii_lowercase().as_str() {
            "mass" => self.units.mass = self.at.number(value, "a mass unit")?,
            "length" => {
                self.units.length = self.at.number(value, "a length scale")?;
                if self.units.length <= 0.0 {
                    return Err(self.at.error(format!(
                        "a positive length scale, found {}",
                        self.units.length
                    )));
                }
            }
            "angle" => {
                self.units.angle = match value.map(|v| v.to_ascii_lowercase()).as_deref() {
                    Some("deg") | Some("degrees") => AngleUnit::Degrees,
                    Some("rad") | Some("radians") => AngleUnit::Radians,
                    _ => return Err(self.at.error("'angle deg' or 'angle rad'")),
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn root_line(&mut self, first: &str, mut words: SplitWhitespace<'_>) -> Result<()> {
        let at = &self.at;
        let root = self.root.get_or_insert_with(unread_root);
        match first.to_ascii_lowercase().as_str() {
            "order" => {
                let mut order = Vec::new();
                for word in words {
                    let dof = Dof::parse(word).ok_or_else(|| {
                        at.error(format!("a root dof (TX TY TZ RX RY RZ), found '{word}'"))
                    })?;
                    if order.contains(&dof) {
                        return Err(
                            at.error(format!("each root dof once, found a second '{word}'"))
                        );
                    }
                    order.push(dof);
                }
                root.order = order;
            }
            "axis" => {
                let word = words.next().unwrap_or("");
                root.axis_order = axis_order(word).ok_or_else(|| {
                    at.error(format!("a root axis order like XYZ, found '{word}'"))
                })?;
            }
            "position" => root.position = at.vec3(&mut words, "a root position coordinate")?,
            "orientation" => {
                self.root_orientation_raw = at.vec3(&mut words, "a root orientation angle")?;
            }
            other => {
                return Err(at.error(format!(
                    "order, axis, position or orientation in :root, found '{other}'"
                )))
            }
        }
        Ok(())
    }

    fn bone_line<'t>(&mut self, first: &'t str, mut words: SplitWhitespace<'t>) -> Result<()> {
        let keyword = first.to_ascii_lowercase();
        if keyword == "begin" {
            if self.draft.is_some() {
                return Err(self.at.error("'end' before the next 'begin'"));
            }
            self.draft = Some(BoneDraft {
                begin_line: self.at.line,
                ..BoneDraft::default()
            });
            self.in_limits = false;
            return Ok(());
        }
        let at = &self.at;
        let Some(bone) = self.draft.as_mut() else {
            return Err(at.error(format!("'begin' opening a bone, found '{first}'")));
        };
        if self.in_limits && first.starts_with('(') {
            for word in std::iter::once(first).chain(words) {
                for part in word.split(['(', ')', ',']).filter(|p| !p.is_empty()) {
                    bone.limits.push(at.limit(part)?);
                }
            }
            return Ok(());
        }
        self.in_limits = false;
        match keyword.as_str() {
            "id" | "bodymass" | "cofmass" => {}
            "name" => {
                let bone_name = words
                    .next()
                    .ok_or_else(|| at.error("a bone name after 'name'"))?;
                if bone_name.eq_ignore_ascii_case("root") {
                    return Err(at.error("a bone name other than 'root'"));
                }
                bone.name = Some(bone_name.to_string());
            }
            "direction" => bone.direction = Some(at.vec3(&mut words, "a direction component")?),
            "length" => {
                let length = at.number(words.next(), "a bone length")?;
                if length < 0.0 {
                    return Err(at.error(format!("a bone length of 0 or more, found {length}")));
                }
                bone.length = Some(length);
            }
            "axis" => {
                let angles = at.vec3(&mut words, "an axis angle")?;
                let word = words.next().unwrap_or("");
                let order = axis_order(word).ok_or_else(|| {
                    at.error(format!(
                        "an axis order like XYZ after the axis angles, found '{word}'"
                    ))
                })?;
                bone.axis = Some((angles, order));
            }
            "dof" => {
                for word in words {
                    let dof = Dof::parse(word)
                        .filter(|d| d.is_rotation())
                        .ok_or_else(|| {
                            at.error(format!(
                                "a rotational dof (rx, ry, rz), found '{word}' \
                                 (bone translation dofs are not supported)"
                            ))
                        })?;
                    if bone.dofs.contains(&dof) {
                        return Err(at.error(format!("each dof once, found a second '{word}'")));
                    }
                    bone.dofs.push(dof);
                }
            }
            "limits" => {
                self.in_limits = true;
                for word in words {
                    for part in word.split(['(', ')', ',']).filter(|p| !p.is_empty()) {
                        bone.limits.push(at.limit(part)?);
                    }
                }
            }
            "end" => return self.end_bone(),
            other => {
                return Err(at.error(format!(
                    "a bone field (id, name, direction, length, axis, dof, limits, end), \
                     found '{other}'"
                )))
            }
        }
        Ok(())
    }

    /// A bone's `end`: checks the draft and adds the bone.
    fn end_bone(&mut self) -> Result<()> {
        let Some(done) = self.draft.take() else {
            return Ok(());
        };
        let path = self.at.path;
        let fail = |what: &str| {
            MotionError::parse(
                path,
                Some(done.begin_line),
                format!("{what} in the bone that begins here"),
            )
        };
        let bone_name = done.name.clone().ok_or_else(|| fail("a name"))?;
        if self.index_of.contains_key(&bone_name) {
            return Err(MotionError::parse(
                path,
                Some(done.begin_line),
                format!("a unique bone name, found a second '{bone_name}'"),
            ));
        }
        let direction = done.direction.ok_or_else(|| fail("a direction"))?;
        let length = done.length.ok_or_else(|| fail("a length"))?;
        // The bone becomes a BVH offset, which readers bound like any number.
        if (direction * length).abs().max_element() > MAX_MAGNITUDE {
            return Err(fail(&format!(
                "a bone vector (direction * length) within {MAX_MAGNITUDE:e}"
            )));
        }
        let (axis, axis_order) = done.axis.ok_or_else(|| fail("an axis"))?;
        if !done.limits.is_empty() && done.limits.len() != 2 * done.dofs.len() {
            return Err(self.at.error(format!(
                "one (min max) limit per dof in bone '{bone_name}': {} dofs, {} numbers",
                done.dofs.len(),
                done.limits.len()
            )));
        }
        self.index_of.insert(bone_name.clone(), self.bones.len());
        self.bone_axis_raw.push(axis);
        self.limits_raw.push(done.limits);
        self.bones.push(Bone {
            name: bone_name,
            direction,
            length,
            axis: DVec3::ZERO,
            axis_order,
            dofs: done.dofs,
            limits: Vec::new(),
            parent: None,
        });
        Ok(())
    }

    fn hierarchy_line(&mut self, first: &str, words: SplitWhitespace<'_>) -> Result<()> {
        let keyword = first.to_ascii_lowercase();
        if keyword == "begin" {
            self.hierarchy_open = true;
            return Ok(());
        }
        if keyword == "end" {
            self.hierarchy_open = false;
            self.hierarchy_done = true;
            return Ok(());
        }
        let at = &self.at;
        if !self.hierarchy_open {
            return Err(at.error(format!("'begin' opening the hierarchy, found '{first}'")));
        }
        let bone_index = |name: &str| {
            self.index_of
                .get(name)
                .copied()
                .ok_or_else(|| at.error(format!("a bone defined in :bonedata, found '{name}'")))
        };
        let parent = if first.eq_ignore_ascii_case("root") {
            None
        } else {
            Some(bone_index(first)?)
        };
        for child in words {
            let child_index = bone_index(child)?;
            if self.parents[child_index].is_some() {
                return Err(at.error(format!("one parent for bone '{child}', found a second")));
            }
            self.parents[child_index] = Some(parent);
        }
        Ok(())
    }

    /// The end of the file: checks that nothing is left open or missing, converts the
    /// angles to radians and links the bones to their parents.
    fn finish(self) -> Result<Asf> {
        let AsfReader {
            at,
            name,
            units,
            root,
            root_orientation_raw,
            mut bones,
            bone_axis_raw,
            limits_raw,
            draft,
            hierarchy_done,
            parents,
            ..
        } = self;
        let path = at.path;
        if draft.is_some() {
            return Err(at.error("'end' closing the last bone (the file is truncated)"));
        }
        let mut root = root.ok_or_else(|| at.error("a :root section"))?;
        if root.order.is_empty() {
            return Err(at.error("an 'order' line in :root"));
        }
        if !hierarchy_done {
            return Err(at.error("a :hierarchy section closed by 'end' (the file is truncated)"));
        }
        let angle = units.angle;
        root.orientation = root_orientation_raw.map(|a| angle.to_radians(a));
        for (index, bone) in bones.iter_mut().enumerate() {
            bone.axis = bone_axis_raw[index].map(|a| angle.to_radians(a));
            bone.limits = limits_raw[index]
                .chunks(2)
                .map(|pair| (angle.to_radians(pair[0]), angle.to_radians(pair[1])))
                .collect();
            // A bone defined after :hierarchy is not in it.
            bone.parent = parents.get(index).copied().flatten().ok_or_else(|| {
                MotionError::parse(path, None, format!("bone '{}' in :hierarchy", bone.name))
            })?;
        }
        check_reaches_root(&bones, path)?;
        Ok(Asf {
            path: path.to_path_buf(),
            name,
            units,
            root,
            bones,
        })
    }
}

/// Every bone must reach the root (no cycles).
fn check_reaches_root(bones: &[Bone], path: &Path) -> Result<()> {
    for bone in bones {
        let mut steps = 0;
        let mut current = bone.parent;
        while let Some(parent) = current {
            steps += 1;
            if steps > bones.len() {
                return Err(MotionError::parse(
                    path,
                    None,
                    format!("a tree in :hierarchy (bone '{}' is in a cycle)", bone.name),
                ));
            }
            current = bones[parent].parent;
        }
    }
    Ok(())
}

/// Parses ASF text; `path` names the file in errors.
pub fn parse_asf(text: &str, path: &Path) -> Result<Asf> {
    let text = without_byte_order_mark(text);
    let mut reader = AsfReader::new(path);
    if text.trim().is_empty() {
        return Err(reader.at.error("an ASF skeleton (the file is empty)"));
    }
    for (line_number, line) in content_lines(text) {
        reader.at.line = line_number;
        let mut words = line.split_whitespace();
        let Some(first) = words.next() else { continue };
        match first.strip_prefix(':') {
            Some(keyword) => reader.open_section(keyword, words)?,
            None => reader.read_line(first, words)?,
        }
    }
    reader.finish()
}

/// Parses AMC text against its skeleton; `path` names the file in errors.
///
/// Angles are in degrees when the file says `:DEGREES`, radians when it says
/// `:RADIANS`, else in the ASF's angle unit. In a `:FULLY-SPECIFIED` file every frame
/// must give every bone with dofs; otherwise a missing bone keeps its previous values.
pub fn parse_amc(text: &str, path: &Path, asf: &Asf) -> Result<Amc> {
    let text = without_byte_order_mark(text);
    let fail = |line: usize, expected: String| MotionError::parse(path, Some(line), expected);
    if text.trim().is_empty() {
        return Err(fail(1, "AMC motion frames (the file is empty)".into()));
    }
    let asf_name = asf.path.display().to_string();
    let index_of: HashMap<&str, usize> = asf
        .bones
        .iter()
        .enumerate()
        .map(|(i, b)| (b.name.as_str(), i))
        .collect();
    let mut angle = asf.units.angle;
    let mut fully_specified = false;
    let mut frames: Vec<AmcFrame> = Vec::new();
    // The frame being read: its number line and which bones it has given.
    let mut current: Option<(usize, usize, AmcFrame, Vec<bool>, bool)> = None;
    let root_rotation: Vec<bool> = asf.root.order.iter().map(|d| d.is_rotation()).collect();
    let rotations_of = |dofs: &[Dof]| dofs.iter().map(|d| d.is_rotation()).collect::<Vec<bool>>();
    let mut values = Vec::new();

    let finish = |frame: (usize, usize, AmcFrame, Vec<bool>, bool),
                  frames: &mut Vec<AmcFrame>,
                  fully_specified: bool|
     -> Result<()> {
        let (line, number, data, seen, root_seen) = frame;
        if fully_specified {
            if !root_seen {
                return Err(fail(
                    line,
                    format!("a 'root' line in frame {number} (the file is :FULLY-SPECIFIED)"),
                ));
            }
            let missing = asf
                .bones
                .iter()
                .zip(&seen)
                .find(|(bone, seen)| !**seen && !bone.dofs.is_empty());
            if let Some((bone, _)) = missing {
                return Err(fail(
                    line,
                    format!(
                        "a line for bone '{}' in frame {number} (the file is :FULLY-SPECIFIED)",
                        bone.name
                    ),
                ));
            }
        }
        frames.push(data);
        Ok(())
    };

    for (line_number, line) in content_lines(text) {
        let mut words = line.split_whitespace();
        let Some(first) = words.next() else { continue };
        if let Some(flag) = first.strip_prefix(':') {
            if !frames.is_empty() || current.is_some() {
                return Err(fail(line_number, format!("bone lines or a frame number, found the header flag '{first}' after the first frame")));
            }
            match flag.to_ascii_uppercase().as_str() {
                "FULLY-SPECIFIED" => fully_specified = true,
                "DEGREES" => angle = AngleUnit::Degrees,
                "RADIANS" => angle = AngleUnit::Radians,
                _ => {}
            }
            continue;
        }
        let rest: Vec<&str> = words.collect();
        if rest.is_empty() && first.chars().all(|c| c.is_ascii_digit()) {
            let number: usize = first
                .parse()
                .map_err(|_| fail(line_number, format!("a frame number, found '{first}'")))?;
            if let Some((_, previous, ..)) = &current {
                match previous.checked_add(1) {
                    Some(expected) if expected == number => {}
                    Some(expected) => {
                        return Err(fail(
                            line_number,
                            format!("frame number {expected}, found {number}"),
                        ))
                    }
                    None => {
                        return Err(fail(
                            line_number,
                            format!("a frame number after {previous}, found {number}"),
                        ))
                    }
                }
            }
            if let Some(done) = current.take() {
                finish(done, &mut frames, fully_specified)?;
            }
            // A frame not fully given keeps the previous frame's values.
            let data = match frames.last() {
                Some(previous) if !fully_specified => previous.clone(),
                _ => AmcFrame {
                    root: vec![0.0; asf.root.order.len()],
                    bones: asf.bones.iter().map(|b| vec![0.0; b.dofs.len()]).collect(),
                },
            };
            current = Some((
                line_number,
                number,
                data,
                vec![false; asf.bones.len()],
                false,
            ));
            continue;
        }
        let Some((_, number, data, seen, root_seen)) = current.as_mut() else {
            return Err(fail(
                line_number,
                format!("a frame number before the first bone line, found '{first}'"),
            ));
        };
        let (target, rotations): (&mut Vec<f64>, Vec<bool>) = if first.eq_ignore_ascii_case("root")
        {
            if *root_seen {
                return Err(fail(
                    line_number,
                    format!("one 'root' line in frame {number}, found a second"),
                ));
            }
            *root_seen = true;
            (&mut data.root, root_rotation.clone())
        } else {
            let index = *index_of.get(first).ok_or_else(|| {
                fail(
                    line_number,
                    format!("a bone that {asf_name} defines, found '{first}'"),
                )
            })?;
            if seen[index] {
                return Err(fail(
                    line_number,
                    format!("one line for bone '{first}' in frame {number}, found a second"),
                ));
            }
            seen[index] = true;
            (&mut data.bones[index], rotations_of(&asf.bones[index].dofs))
        };
        if rest.len() != rotations.len() {
            return Err(fail(
                line_number,
                format!(
                    "{} values for '{first}' (its dofs in {asf_name}), found {}",
                    rotations.len(),
                    rest.len()
                ),
            ));
        }
        values.clear();
        for word in &rest {
            let value = parse_number(word).map_err(|problem| {
                fail(
                    line_number,
                    format!("a number for '{first}', found {problem}"),
                )
            })?;
            values.push(value);
        }
        for ((slot, value), is_rotation) in target.iter_mut().zip(&values).zip(rotations) {
            *slot = if is_rotation {
                angle.to_radians(*value)
            } else {
                *value
            };
        }
    }
    match current.take() {
        Some(done) => finish(done, &mut frames, fully_specified)?,
        None => {
            return Err(fail(
                content_lines(text).last().map_or(1, |(n, _)| n),
                "at least one frame (a frame number line, then bone lines)".into(),
            ))
        }
    }
    Ok(Amc {
        frames,
        fully_specified,
    })
}

/// The largest distance between the clip's joints (and End Sites) and the Acclaim
/// bone ends of [`Asf::bone_ends`], over all frames: a check of the conversion.
pub fn max_conversion_error(asf: &Asf, amc: &Amc, clip: &Clip) -> f64 {
    let (_, joint_of_bone) = asf.skeleton();
    let mut worst = 0.0f64;
    for (frame, pose) in amc.frames.iter().zip(&clip.poses) {
        let (root, ends) = asf.bone_ends(frame);
        let world = forward_kinematics(&clip.skeleton, pose);
        worst = worst.max((world[0].position - root).length());
        for (index, bone) in asf.bones.iter().enumerate() {
            let joint = &world[joint_of_bone[index]];
            let end = joint.position + joint.rotation * bone.vector();
            worst = worst.max((end - ends[index]).length());
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASF: &str = "# a comment
:version 1.10
:name test
:units
  mass 1.0
  length 0.45
  angle deg
:documentation
   free text
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name hip
     direction 1 0 0
     length 2
     axis 0 0 0 XYZ
  end
  begin
     id 2
     name thigh
     direction 0 -1 0
     length 10
     axis 0 0 30 XYZ
    dof rx ry rz
    limits (-160.0 20.0)
           (-70.0 70.0)
           (-inf inf)
  end
  begin
     id 3
     name shin
     direction 0 -1 0
     length 8
     axis 0 0 30 XYZ
    dof rx
    limits (-10.0 170.0)
  end
:hierarchy
  begin
    root hip
    hip thigh
    thigh shin
  end
";

    const AMC: &str = ":FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 0 90 0
shin 30
thigh 10 20 30
2
thigh 0 0 0
root 1 2 3 0 0 0
shin 0
";

    fn asf() -> Asf {
        parse_asf(ASF, Path::new("t.asf")).unwrap()
    }

    fn amc_error(text: &str) -> String {
        match parse_amc(text, Path::new("t_01.amc"), &asf()) {
            Ok(_) => panic!("expected an error for:\n{text}"),
            Err(e) => e.to_string(),
        }
    }

    fn asf_error(text: &str) -> String {
        match parse_asf(text, Path::new("t.asf")) {
            Ok(_) => panic!("expected an error for:\n{text}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn reads_units_root_bones_limits_and_hierarchy() {
        let asf = asf();
        assert_eq!(asf.name, "test");
        assert_eq!(asf.units.length, 0.45);
        assert_eq!(asf.units.angle, AngleUnit::Degrees);
        assert_eq!(asf.root.order.len(), 6);
        assert_eq!(asf.bones.len(), 3);
        let thigh = &asf.bones[1];
        assert_eq!(thigh.parent, Some(0));
        assert_eq!(thigh.dofs, [Dof::Rx, Dof::Ry, Dof::Rz]);
        assert_eq!(thigh.limits.len(), 3);
        assert!((thigh.limits[0].0 + 160f64.to_radians()).abs() < 1e-12);
        assert_eq!(thigh.limits[2], (f64::NEG_INFINITY, f64::INFINITY));
        assert!((thigh.axis.z - 30f64.to_radians()).abs() < 1e-12);
        assert_eq!(asf.bones[0].parent, None);
        let (skeleton, joint_of_bone) = asf.skeleton();
        let names: Vec<&str> = skeleton.joint_names();
        assert_eq!(names, ["root", "hip", "thigh", "shin"]);
        assert_eq!(joint_of_bone, [1, 2, 3]);
        assert_eq!(skeleton.joints()[2].offset, DVec3::new(2.0, 0.0, 0.0));
        assert_eq!(
            skeleton.joints()[3].end_site,
            Some(DVec3::new(0.0, -8.0, 0.0))
        );
        assert!(skeleton.joints()[1].channels.is_empty());
        assert_eq!(skeleton.joints()[3].channels.len(), 3);
    }

    #[test]
    fn amc_lines_in_any_order_convert_like_the_acclaim_formulation() {
        let asf = asf();
        let amc = parse_amc(AMC, Path::new("t_01.amc"), &asf).unwrap();
        assert!(amc.fully_specified);
        assert_eq!(amc.frames.len(), 2);
        assert!((amc.frames[0].bones[1][2] - 30f64.to_radians()).abs() < 1e-12);
        let clip = asf.clip(&amc, DEFAULT_AMC_FPS, "t_01").unwrap();
        assert_eq!(clip.frame_time, 1.0 / 120.0);
        assert!(max_conversion_error(&asf, &amc, &clip) < 1e-12);
        // Frame 2 is the rest pose: the shin ends 18 below the hip's end.
        let world = crate::global_positions(&clip.skeleton, &clip.poses[1]);
        assert!(
            (world[3] - DVec3::new(3.0, -8.0, 3.0)).length() < 1e-12,
            "{world:?}"
        );
        // Frame 1 turns the root 90 degrees about Y: the hip bone points along -Z.
        let world = crate::global_positions(&clip.skeleton, &clip.poses[0]);
        assert!(
            (world[2] - DVec3::new(1.0, 2.0, 1.0)).length() < 1e-12,
            "{world:?}"
        );
    }

    #[test]
    fn a_leading_byte_order_mark_is_skipped() {
        let asf_with_mark = parse_asf(&format!("\u{feff}{ASF}"), Path::new("t.asf")).unwrap();
        assert_eq!(asf_with_mark, asf());
        let amc = parse_amc(AMC, Path::new("t_01.amc"), &asf()).unwrap();
        let amc_with_mark =
            parse_amc(&format!("\u{feff}{AMC}"), Path::new("t_01.amc"), &asf()).unwrap();
        assert_eq!(amc_with_mark, amc);
    }

    #[test]
    fn latin1_bytes_in_a_comment_are_read_elsewhere_refused() {
        let dir = std::env::temp_dir().join(format!("choreo-latin1-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // HDM05's AMC files begin so: a path with a Latin-1 `ü` (byte 0xfc).
        let mut amc = b"#!OML:ASF X:\\f\xfcr Bonn\\Daniel.ASF\n".to_vec();
        amc.extend_from_slice(AMC.as_bytes());
        let path = dir.join("t_01.amc");
        std::fs::write(&path, &amc).unwrap();
        let read = read_amc(&path, &asf()).unwrap();
        assert_eq!(read, parse_amc(AMC, &path, &asf()).unwrap());

        let mut asf_bytes = ASF.as_bytes().to_vec();
        let name_line = ASF.lines().position(|l| l.contains("name thigh")).unwrap();
        let at = ASF.find("name thigh").unwrap() + "name thi".len();
        asf_bytes[at] = 0xfc;
        let path = dir.join("t.asf");
        std::fs::write(&path, &asf_bytes).unwrap();
        let message = read_asf(&path).unwrap_err().to_string();
        let expected = format!(
            "t.asf:{}: an ASF text file (found bytes that are not UTF-8 outside a comment)",
            name_line + 1
        );
        assert!(message.ends_with(&expected), "{message}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_one_dof_bone_bends_about_its_own_axis() {
        // The shin's axis frame is turned 30 degrees about Z, so its rx turns about
        // the world axis (cos 30, sin 30, 0), not world X.
        let asf = asf();
        let text = "1\nroot 0 0 0 0 0 0\nthigh 0 0 0\nshin 90\n";
        let amc = parse_amc(text, Path::new("t_01.amc"), &asf).unwrap();
        let clip = asf.clip(&amc, 60.0, "t").unwrap();
        let expected = DQuat::from_axis_angle(
            DVec3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0),
            90f64.to_radians(),
        );
        assert!(quat::angle_between(clip.poses[0].rotations[3], expected) < 1e-12);
    }

    #[test]
    fn radians_apply_when_the_file_says_so() {
        let asf = asf();
        let text = AMC
            .replace(":DEGREES", ":RADIANS")
            .replace("shin 30", "shin 0.5");
        let amc = parse_amc(&text, Path::new("t_01.amc"), &asf).unwrap();
        assert_eq!(amc.frames[0].bones[2][0], 0.5);
        let rad = parse_asf(
            &ASF.replace("angle deg", "angle rad")
                .replace("axis 0 0 30", "axis 0 0 0.5"),
            Path::new("t.asf"),
        )
        .unwrap();
        assert_eq!(rad.bones[1].axis.z, 0.5);
        let amc = parse_amc(&AMC.replace(":DEGREES\n", ""), Path::new("t_01.amc"), &rad).unwrap();
        assert_eq!(amc.frames[0].bones[2][0], 30.0);
    }

    #[test]
    fn partly_specified_frames_keep_previous_values() {
        let text = "1\nroot 1 2 3 0 0 0\nthigh 10 0 0\nshin 5\n2\nshin 7\n";
        let amc = parse_amc(text, Path::new("t_01.amc"), &asf()).unwrap();
        assert_eq!(amc.frames[1].root, amc.frames[0].root);
        assert_eq!(amc.frames[1].bones[1], amc.frames[0].bones[1]);
        assert!((amc.frames[1].bones[2][0] - 7f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn malformed_amc_gives_file_and_line() {
        let cases = [
            (
                String::new(),
                "t_01.amc:1: AMC motion frames (the file is empty)".to_string(),
            ),
            (
                AMC.replace("shin 30", "knee 30"),
                "t_01.amc:5: a bone that t.asf defines, found 'knee'".into(),
            ),
            (
                AMC.replace("shin 30", "shin 30 40"),
                "t_01.amc:5: 1 values for 'shin'".into(),
            ),
            (
                AMC.replace("shin 30", "shin"),
                "t_01.amc:5: 1 values for 'shin'".into(),
            ),
            (
                AMC.replace("shin 30", "shin thirty"),
                "t_01.amc:5: a number for 'shin', found 'thirty'".into(),
            ),
            (
                AMC.replace("shin 30", "shin NaN"),
                "not a finite number".into(),
            ),
            (
                AMC.replace("shin 30", "shin 1e308"),
                "beyond the plausible magnitude".into(),
            ),
            (
                AMC.replace("shin 0\n", ""),
                "t_01.amc:7: a line for bone 'shin' in frame 2 (the file is :FULLY-SPECIFIED)"
                    .into(),
            ),
            (
                AMC.replace("\n2\n", "\n3\n"),
                "t_01.amc:7: frame number 2, found 3".into(),
            ),
            (
                AMC.replace("thigh 0 0 0", "shin 0"),
                "one line for bone 'shin' in frame 2".into(),
            ),
            (
                AMC.replace("1\nroot", "root"),
                "t_01.amc:3: a frame number before the first bone line".into(),
            ),
            (
                ":FULLY-SPECIFIED\n:DEGREES\n".into(),
                "at least one frame".into(),
            ),
        ];
        for (text, expected) in cases {
            let message = amc_error(&text);
            assert!(
                message.contains(expected.as_str()),
                "expected '{expected}' in '{message}'"
            );
            assert!(message.starts_with("t_01.amc:"), "{message}");
        }
    }

    #[test]
    fn malformed_asf_gives_file_and_line() {
        let cases = [
            (
                String::new(),
                "t.asf:1: an ASF skeleton (the file is empty)".to_string(),
            ),
            (
                ASF.replace("length 10", "length ten"),
                "t.asf:27: a bone length, found 'ten'".into(),
            ),
            (
                ASF.replace("axis 0 0 30 XYZ", "axis 0 0 30 XYQ"),
                "an axis order like XYZ".into(),
            ),
            (
                ASF.replace("dof rx ry rz", "dof rx tx"),
                "a rotational dof".into(),
            ),
            (
                ASF.replace("(-10.0 170.0)", "(-10.0)"),
                "one (min max) limit per dof".into(),
            ),
            (
                ASF.replace("thigh shin\n", "thigh knee\n"),
                "a bone defined in :bonedata, found 'knee'".into(),
            ),
            (
                ASF.replace("    thigh shin\n", ""),
                "bone 'shin' in :hierarchy".into(),
            ),
            (
                ASF[..ASF.find(":hierarchy").unwrap()].to_string(),
                "a :hierarchy section".into(),
            ),
            (
                ASF[..ASF.find("     name shin").unwrap()].to_string(),
                "'end' closing the last bone".into(),
            ),
            (
                ASF.replace("angle deg", "angle grad"),
                "'angle deg' or 'angle rad'".into(),
            ),
            (
                ASF.replace("name shin", "name thigh"),
                "a unique bone name".into(),
            ),
            (
                ASF.replace("hip thigh\n", "hip thigh\n    shin hip\n"),
                "one parent for bone 'hip'".into(),
            ),
        ];
        for (text, expected) in cases {
            let message = asf_error(&text);
            assert!(
                message.contains(expected.as_str()),
                "expected '{expected}' in '{message}'"
            );
            assert!(message.starts_with("t.asf"), "{message}");
        }
    }

    #[test]
    fn a_hierarchy_cycle_is_an_error() {
        let text = ASF.replace(
            "    root hip\n    hip thigh\n",
            "    shin hip\n    hip thigh\n",
        );
        assert!(asf_error(&text).contains("cycle"), "{}", asf_error(&text));
    }

    #[test]
    fn huge_frame_numbers_do_not_overflow() {
        let max = usize::MAX;
        let text = format!("{max}\nroot 0 0 0 0 0 0\nthigh 0 0 0\nshin 0\n{max}\nshin 1\n");
        assert!(amc_error(&text).contains(&format!("a frame number after {max}, found {max}")));
        let text = "99999999999999999999999\nroot 0 0 0 0 0 0\n";
        assert!(amc_error(text).contains("a frame number, found"));
    }

    proptest::proptest! {
        #[test]
        fn garbled_lines_never_panic(line in 0usize..60, junk in "[a-z0-9 .:()#-]{0,12}") {
            for source in [ASF, AMC] {
                let mut lines: Vec<&str> = source.lines().collect();
                let at = line % lines.len();
                lines[at] = &junk;
                let text = lines.join("\n");
                if source == ASF {
                    let _ = parse_asf(&text, Path::new("t.asf"));
                } else {
                    let _ = parse_amc(&text, Path::new("t_01.amc"), &asf());
                }
            }
        }

        #[test]
        fn truncated_files_never_panic(cut in 0usize..ASF.len(), amc_cut in 0usize..AMC.len()) {
            let _ = parse_asf(&ASF[..cut], Path::new("t.asf"));
            let _ = parse_amc(&AMC[..amc_cut], Path::new("t_01.amc"), &asf());
        }
    }
}
