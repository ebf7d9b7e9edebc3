//! BVH (Biovision hierarchy) reading and writing.
//!
//! Reading accepts any rotation order per joint, any subset of the six channels on
//! any joint (each channel at most once), `End Site` blocks (named or not), LF or CRLF
//! line ends, tabs or spaces, and a leading UTF-8 byte order mark. Position channels
//! replace the matching components of the joint's `OFFSET` (the root's included; a
//! root without position channels stays at its offset). The `Frame Time` is kept
//! exactly as written.
//!
//! Writing keeps each joint's channels in their order, writes `End Site` blocks and
//! the frame time with Rust's shortest round-trip formatting, and converts rotations
//! back to Euler angles that stay continuous from frame to frame (no 360-degree flips).
//! See `docs/formats.md` for the conventions.

use crate::clip::{Clip, Pose};
use crate::error::{MotionError, Result};
use crate::quat::{self, Axis};
use crate::skeleton::{Channel, Joint, Skeleton};
use glam::{DQuat, DVec3};
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

/// Numbers beyond this magnitude (in a position, angle or frame time) are rejected as
/// corrupt: no real capture has them, and they would overflow later arithmetic.
pub const MAX_MAGNITUDE: f64 = 1e7;

/// Reads a BVH file. A file that is not UTF-8 text is an error naming the file.
pub fn read_bvh(path: &Path) -> Result<Clip> {
    parse_bvh(&read_text(path, "a BVH text file")?, path)
}

/// The largest motion file the readers take (2 GiB): about 10^6 frames of a
/// 22-joint, 132-channel BVH or of a 31-bone CMU AMC. Larger files (or endless ones,
/// like a device) are refused before they can exhaust memory.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// Reads a text file; bytes that are not UTF-8 are an error naming the file.
pub(crate) fn read_text(path: &Path, kind: &str) -> Result<String> {
    read_text_at_most(path, kind, MAX_FILE_BYTES)
}

fn read_text_at_most(path: &Path, kind: &str, max_bytes: u64) -> Result<String> {
    String::from_utf8(read_bytes_at_most(path, kind, max_bytes)?).map_err(|_| {
        MotionError::parse(
            path,
            None,
            format!("{kind} (found bytes that are not UTF-8)"),
        )
    })
}

/// Reads a file of at most [`MAX_FILE_BYTES`] bytes.
pub(crate) fn read_bytes(path: &Path, kind: &str) -> Result<Vec<u8>> {
    read_bytes_at_most(path, kind, MAX_FILE_BYTES)
}

fn read_bytes_at_most(path: &Path, kind: &str, max_bytes: u64) -> Result<Vec<u8>> {
    use std::io::Read as _;
    let file = std::fs::File::open(path).map_err(|e| MotionError::io(path, e))?;
    let mut bytes = Vec::new();
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| MotionError::io(path, e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(MotionError::parse(
            path,
            None,
            format!("{kind} of at most {max_bytes} bytes (the file is larger)"),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod file_size_tests {
    use super::*;

    #[test]
    fn files_beyond_the_size_limit_are_refused_naming_the_file() {
        let dir = std::env::temp_dir().join(format!("choreo-size-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.bvh");
        std::fs::write(&path, "HIERARCHY\n").unwrap();
        let error = read_text_at_most(&path, "a BVH text file", 9).unwrap_err();
        assert!(
            error
                .to_string()
                .ends_with("big.bvh: a BVH text file of at most 9 bytes (the file is larger)"),
            "{error}"
        );
        assert_eq!(
            read_text_at_most(&path, "a BVH text file", 10).unwrap(),
            "HIERARCHY\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// `text` without a leading UTF-8 byte order mark (U+FEFF, which some Windows tools
/// write): it is invisible, and no format's first word.
pub(crate) fn without_byte_order_mark(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Walks whitespace-separated tokens line by line, remembering 1-based line numbers.
struct Tokens<'a> {
    lines: Vec<&'a str>,
    /// Index of the line the current tokens come from.
    line: usize,
    current: std::str::SplitWhitespace<'a>,
    path: &'a Path,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str, path: &'a Path) -> Tokens<'a> {
        let lines: Vec<&str> = text.split('\n').collect();
        let current = lines.first().copied().unwrap_or("").split_whitespace();
        Tokens {
            lines,
            line: 0,
            current,
            path,
        }
    }

    /// The leading white space of the line being read, in characters.
    fn indentation(&self) -> usize {
        let line = self.lines.get(self.line).copied().unwrap_or("");
        line.len() - line.trim_start().len()
    }

    /// The 1-based number of the line being read (the last line at the end).
    fn line_number(&self) -> usize {
        self.line.min(self.lines.len().saturating_sub(1)) + 1
    }

    fn next(&mut self) -> Option<&'a str> {
        loop {
            if let Some(token) = self.current.next() {
                return Some(token);
            }
            if self.line + 1 >= self.lines.len() {
                return None;
            }
            self.line += 1;
            self.current = self.lines[self.line].split_whitespace();
        }
    }

    fn error(&self, expected: impl Into<String>) -> MotionError {
        MotionError::parse(self.path, Some(self.line_number()), expected)
    }

    /// The next token, or an error saying what was expected at the end of the file.
    fn expect_any(&mut self, expected: &str) -> Result<&'a str> {
        match self.next() {
            Some(token) => Ok(token),
            None => Err(self.error(format!("{expected} (the file ends early)"))),
        }
    }

    fn expect_word(&mut self, word: &str) -> Result<()> {
        let token = self.expect_any(&format!("'{word}'"))?;
        if token.eq_ignore_ascii_case(word) {
            Ok(())
        } else {
            Err(self.error(format!("'{word}', found '{token}'")))
        }
    }

    fn expect_number(&mut self, what: &str) -> Result<f64> {
        let token = self.expect_any(what)?;
        parse_number(token).map_err(|problem| self.error(format!("{what}, found {problem}")))
    }
}

/// Parses a finite number of sane magnitude; on failure describes what was found.
pub(crate) fn parse_number(token: &str) -> std::result::Result<f64, String> {
    match token.parse::<f64>() {
        Ok(value) if !value.is_finite() => Err(format!("'{token}' (not a finite number)")),
        Ok(value) if value.abs() > MAX_MAGNITUDE => Err(format!(
            "'{token}' (beyond the plausible magnitude {MAX_MAGNITUDE:e})"
        )),
        Ok(value) => Ok(value),
        Err(_) => Err(format!("'{token}'")),
    }
}

/// Parses BVH text; `path` names the file in errors and gives the clip its name (the stem).
pub fn parse_bvh(text: &str, path: &Path) -> Result<Clip> {
    let text = without_byte_order_mark(text);
    if text.trim().is_empty() {
        return Err(MotionError::parse(
            path,
            Some(1),
            "a BVH file starting with HIERARCHY (the file is empty)",
        ));
    }
    let mut tokens = Tokens::new(text, path);
    let skeleton = parse_hierarchy(&mut tokens)?;

    tokens.expect_word("MOTION")?;
    let frames_token = tokens.expect_any("'Frames:'")?;
    let count_token = match frames_token
        .strip_prefix("Frames:")
        .or_else(|| frames_token.strip_prefix("frames:"))
    {
        Some("") => tokens.expect_any("the number of frames after 'Frames:'")?,
        Some(rest) => rest,
        None => return Err(tokens.error(format!("'Frames:', found '{frames_token}'"))),
    };
    let declared_frames: usize = count_token.parse().map_err(|_| {
        tokens.error(format!(
            "a whole number of frames after 'Frames:', found '{count_token}'"
        ))
    })?;
    if declared_frames == 0 {
        return Err(tokens.error("at least one frame ('Frames: 0' declares none)"));
    }
    tokens.expect_word("Frame")?;
    let time_token = tokens.expect_any("'Time:'")?;
    let frame_time = match time_token
        .strip_prefix("Time:")
        .or_else(|| time_token.strip_prefix("time:"))
    {
        Some("") => tokens.expect_number("the frame time in seconds")?,
        Some(rest) => parse_number(rest)
            .map_err(|p| tokens.error(format!("the frame time in seconds, found {p}")))?,
        None => return Err(tokens.error(format!("'Time:', found '{time_token}'"))),
    };
    if frame_time <= 0.0 {
        return Err(tokens.error(format!("a positive frame time, found {frame_time}")));
    }
    let header_line = tokens.line;
    if let Some(extra) = tokens.current.next() {
        return Err(tokens.error(format!(
            "the end of the line after the frame time, found '{extra}'"
        )));
    }

    let poses = parse_frames(
        &tokens.lines,
        header_line + 1,
        declared_frames,
        &skeleton,
        path,
    )?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(Clip {
        name,
        skeleton,
        frame_time,
        poses,
    })
}

fn parse_hierarchy(tokens: &mut Tokens) -> Result<Skeleton> {
    tokens.expect_word("HIERARCHY")?;
    tokens.expect_word("ROOT")?;
    let mut joints: Vec<Joint> = Vec::new();
    // Open joints and, for each, whether OFFSET has been seen.
    let mut open: Vec<(usize, bool)> = Vec::new();
    fn begin_joint(
        tokens: &mut Tokens,
        joints: &mut Vec<Joint>,
        names: &mut HashSet<String>,
        parent: Option<usize>,
    ) -> Result<usize> {
        let first = tokens.expect_any("a joint name")?;
        if first == "{" || first == "}" {
            return Err(tokens.error(format!("a joint name, found '{first}'")));
        }
        // A name may hold spaces (the rest of its line), and the brace may end the line.
        let mut words = vec![first];
        words.extend(tokens.current.by_ref());
        let brace_on_line = words.len() > 1 && words.last() == Some(&"{");
        if brace_on_line {
            words.pop();
        }
        let name = words.join(" ");
        if !names.insert(name.clone()) {
            return Err(tokens.error(format!("a unique joint name, found a second '{name}'")));
        }
        if !brace_on_line {
            tokens.expect_word("{")?;
        }
        joints.push(Joint {
            name,
            parent,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        });
        Ok(joints.len() - 1)
    }
    let mut names = HashSet::new();
    let root_indentation = tokens.indentation();
    let root = begin_joint(tokens, &mut joints, &mut names, None)?;
    open.push((root, false));
    // Each open joint's indentation, and the first line whose indentation says a '}'
    // is missing before it (a JOINT, or a '}', no deeper than the open joint's line),
    // with that joint: where the fault is, when the braces only notice it at MOTION.
    let mut indentations = vec![root_indentation];
    let mut missing_brace: Option<(usize, usize)> = None;

    while let Some(&(joint, has_offset)) = open.last() {
        let token = tokens.expect_any("'}' closing the hierarchy")?;
        let upper = token.to_ascii_uppercase();
        let top_indentation = indentations.last().copied().unwrap_or(0);
        let shallow = match upper.as_str() {
            "JOINT" => tokens.indentation() <= top_indentation,
            "}" => tokens.indentation() < top_indentation,
            _ => false,
        };
        let indented = indentations.get(1).is_some_and(|&i| i > root_indentation);
        if shallow && indented && missing_brace.is_none() && open.len() > 1 {
            missing_brace = Some((tokens.line_number(), joint));
        }
        match upper.as_str() {
            "OFFSET" => {
                let offset = read_vec3(tokens, "an OFFSET coordinate")?;
                joints[joint].offset = offset;
                if let Some(top) = open.last_mut() {
                    top.1 = true;
                }
            }
            "CHANNELS" => {
                let count_token = tokens.expect_any("the number of channels")?;
                let count: usize =
                    count_token
                        .parse()
                        .ok()
                        .filter(|n| *n <= 6)
                        .ok_or_else(|| {
                            tokens.error(format!(
                                "a channel count from 0 to 6, found '{count_token}'"
                            ))
                        })?;
                let mut channels = Vec::with_capacity(count);
                for _ in 0..count {
                    let name = tokens.expect_any("a channel name")?;
                    let channel = Channel::from_bvh_name(name).ok_or_else(|| {
                        tokens.error(format!(
                            "a channel name (Xposition ... Zrotation), found '{name}'"
                        ))
                    })?;
                    if channels.contains(&channel) {
                        return Err(tokens.error(format!(
                            "each channel once per joint, found a second '{name}'"
                        )));
                    }
                    channels.push(channel);
                }
                joints[joint].channels = channels;
            }
            "JOINT" => {
                if !has_offset {
                    return Err(tokens.error(format!(
                        "OFFSET of joint '{}' before its children",
                        joints[joint].name
                    )));
                }
                let indentation = tokens.indentation();
                let child = begin_joint(tokens, &mut joints, &mut names, Some(joint))?;
                open.push((child, false));
                indentations.push(indentation);
            }
            "END" => {
                tokens.expect_word("Site")?;
                // Some exporters name the end site (`End Site Tip`): the name is the
                // rest of the line before `{`, and is ignored, as Blender does.
                let site_line = tokens.line;
                loop {
                    let token = tokens.expect_any("'{'")?;
                    if token == "{" {
                        break;
                    }
                    if tokens.line != site_line {
                        return Err(tokens.error(format!("'{{', found '{token}'")));
                    }
                }
                tokens.expect_word("OFFSET")?;
                let offset = read_vec3(tokens, "an End Site OFFSET coordinate")?;
                tokens.expect_word("}")?;
                if joints[joint].end_site.is_some() {
                    return Err(
                        tokens.error(format!("one End Site in joint '{}'", joints[joint].name))
                    );
                }
                joints[joint].end_site = Some(offset);
            }
            "}" => {
                if !has_offset {
                    return Err(
                        tokens.error(format!("an OFFSET in joint '{}'", joints[joint].name))
                    );
                }
                open.pop();
                indentations.pop();
            }
            "MOTION" => {
                if let Some((line, unclosed)) = missing_brace {
                    return Err(MotionError::parse(
                        tokens.path,
                        Some(line),
                        format!(
                            "'}}' closing joint '{}' before this line (by the indentation; the braces stay open until MOTION at line {})",
                            joints[unclosed].name,
                            tokens.line_number()
                        ),
                    ));
                }
                return Err(tokens.error(format!(
                    "'}}' closing joint '{}' before MOTION (the hierarchy is truncated)",
                    joints[joint].name
                )));
            }
            _ => {
                return Err(tokens.error(format!(
                    "OFFSET, CHANNELS, JOINT, End Site or '}}' in joint '{}', found '{token}'",
                    joints[joint].name
                )))
            }
        }
    }
    Skeleton::new(joints).map_err(|e| tokens.error(e.to_string()))
}

fn read_vec3(tokens: &mut Tokens, what: &str) -> Result<DVec3> {
    Ok(DVec3::new(
        tokens.expect_number(what)?,
        tokens.expect_number(what)?,
        tokens.expect_number(what)?,
    ))
}

/// Reads every frame line to the end of the file. More complete frames than `Frames:`
/// declares are kept (a count one short is a common exporter slip, and Blender's
/// importer reads them too); fewer are a truncated file.
fn parse_frames(
    lines: &[&str],
    first_line: usize,
    declared_frames: usize,
    skeleton: &Skeleton,
    path: &Path,
) -> Result<Vec<Pose>> {
    let channel_count: usize = skeleton.joints().iter().map(|j| j.channels.len()).sum();
    let with_translations = skeleton.has_joint_translations();
    let mut poses = Vec::with_capacity(declared_frames.min(lines.len()));
    let mut values = Vec::with_capacity(channel_count);
    let mut index = first_line;
    while index < lines.len() {
        let line = lines[index];
        index += 1;
        if line.trim().is_empty() {
            continue;
        }
        values.clear();
        for token in line.split_whitespace() {
            let value = parse_number(token).map_err(|problem| {
                MotionError::parse(
                    path,
                    Some(index),
                    format!("a number in frame {}, found {problem}", poses.len() + 1),
                )
            })?;
            values.push(value);
        }
        if values.len() != channel_count {
            let frame = poses.len() + 1;
            let beyond = if frame > declared_frames {
                format!("; a frame past the {declared_frames} that 'Frames:' declares")
            } else {
                String::new()
            };
            return Err(MotionError::parse(
                path,
                Some(index),
                format!(
                    "{channel_count} values in frame {frame} (one per channel{beyond}), found {}",
                    values.len()
                ),
            ));
        }
        poses.push(pose_from_values(skeleton, &values, with_translations));
    }
    if poses.len() < declared_frames {
        return Err(MotionError::parse(
            path,
            Some(lines.iter().rposition(|l| !l.trim().is_empty()).map_or(1, |i| i + 1)),
            format!(
                "{declared_frames} frames as 'Frames:' declares, found {} (the motion is truncated)",
                poses.len()
            ),
        ));
    }
    Ok(poses)
}

fn pose_from_values(skeleton: &Skeleton, values: &[f64], with_translations: bool) -> Pose {
    let mut pose = Pose::rest(skeleton);
    let mut cursor = 0;
    let mut axes = [Axis::X; 3];
    let mut angles = [0.0f64; 3];
    for (index, joint) in skeleton.joints().iter().enumerate() {
        let mut translation = joint.offset;
        let mut rotation_count = 0;
        for channel in &joint.channels {
            let value = values[cursor];
            cursor += 1;
            if channel.is_position() {
                translation[channel.axis().index()] = value;
            } else {
                // The reader admits each channel once, so at most three rotations.
                axes[rotation_count] = channel.axis();
                angles[rotation_count] = value.to_radians();
                rotation_count += 1;
            }
        }
        pose.rotations[index] =
            quat::quat_from_euler(&axes[..rotation_count], &angles[..rotation_count]).normalize();
        if index == 0 {
            pose.root_position = translation;
        } else if with_translations {
            pose.translations[index] = translation;
        }
    }
    pose
}

/// Writes a clip as BVH text.
///
/// Each joint keeps its channels in their order. Rotations become Euler angles in that
/// order, each frame's angles chosen nearest the previous frame's so that they never
/// jump by 360 degrees. A joint with fewer than three rotation channels (or none) gets
/// the angles of its rotation about those axes only: exact for motion that was read
/// from such a file, a projection otherwise. Position channels take the root's position
/// or the joint's translation; joints are written depth first, the order BVH implies.
pub fn write_bvh(clip: &Clip) -> String {
    let skeleton = &clip.skeleton;
    let order = depth_first_order(skeleton);
    let children = skeleton.children();
    let mut out = String::new();
    out.push_str("HIERARCHY\n");
    write_joint(&mut out, skeleton, &children, 0, 0);
    out.push_str("MOTION\n");
    let _ = writeln!(out, "Frames: {}", clip.poses.len());
    let _ = writeln!(out, "Frame Time: {}", clip.frame_time);

    let plans: Vec<RotationPlan> = skeleton.joints().iter().map(RotationPlan::new).collect();
    let mut previous: Vec<Option<[f64; 3]>> = vec![None; skeleton.len()];
    let mut line = String::new();
    for pose in &clip.poses {
        line.clear();
        for &joint_index in &order {
            let joint = &skeleton.joints()[joint_index];
            if joint.channels.is_empty() {
                continue;
            }
            let translation = pose.local_translation(skeleton, joint_index);
            let angles =
                plans[joint_index].angles(pose.rotations[joint_index], &mut previous[joint_index]);
            for channel in &joint.channels {
                let value = if channel.is_position() {
                    translation[channel.axis().index()]
                } else {
                    angles[channel.axis().index()].to_degrees()
                };
                if !line.is_empty() {
                    line.push(' ');
                }
                push_number(&mut line, value);
            }
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// How a joint's rotation becomes the angles of its rotation channels.
struct RotationPlan {
    /// Three distinct axes: the joint's rotation axes in channel order, then the others.
    order: [Axis; 3],
}

impl RotationPlan {
    fn new(joint: &Joint) -> RotationPlan {
        let mut order: Vec<Axis> = joint.rotation_order();
        for axis in Axis::ALL {
            if !order.contains(&axis) {
                order.push(axis);
            }
        }
        RotationPlan {
            order: [order[0], order[1], order[2]],
        }
    }

    /// Angles in radians indexed by axis (0 = X), continuous with `previous`.
    fn angles(&self, rotation: DQuat, previous: &mut Option<[f64; 3]>) -> [f64; 3] {
        let in_order = quat::euler_from_quat(self.order, rotation, *previous);
        *previous = Some(in_order);
        let mut by_axis = [0.0; 3];
        for (axis, angle) in self.order.iter().zip(in_order) {
            by_axis[axis.index()] = angle;
        }
        by_axis
    }
}

fn depth_first_order(skeleton: &Skeleton) -> Vec<usize> {
    let children = skeleton.children();
    let mut order = Vec::with_capacity(skeleton.len());
    let mut stack = vec![0usize];
    while let Some(joint) = stack.pop() {
        order.push(joint);
        stack.extend(children[joint].iter().rev());
    }
    order
}

fn write_joint(
    out: &mut String,
    skeleton: &Skeleton,
    children: &[Vec<usize>],
    joint_index: usize,
    depth: usize,
) {
    // Iterative, so that deep skeletons cannot overflow the stack.
    enum Step {
        Open(usize, usize),
        Close(usize, usize),
    }
    let mut stack = vec![Step::Open(joint_index, depth)];
    while let Some(step) = stack.pop() {
        match step {
            Step::Open(index, depth) => {
                let joint = &skeleton.joints()[index];
                let indent = "\t".repeat(depth);
                let keyword = if joint.parent.is_none() {
                    "ROOT"
                } else {
                    "JOINT"
                };
                let _ = writeln!(out, "{indent}{keyword} {}", joint.name);
                let _ = writeln!(out, "{indent}{{");
                let _ = writeln!(out, "{indent}\tOFFSET {}", vec3_text(joint.offset));
                let names: Vec<&str> = joint.channels.iter().map(|c| c.bvh_name()).collect();
                if names.is_empty() {
                    let _ = writeln!(out, "{indent}\tCHANNELS 0");
                } else {
                    let _ = writeln!(
                        out,
                        "{indent}\tCHANNELS {} {}",
                        names.len(),
                        names.join(" ")
                    );
                }
                stack.push(Step::Close(index, depth));
                for &child in children[index].iter().rev() {
                    stack.push(Step::Open(child, depth + 1));
                }
            }
            Step::Close(index, depth) => {
                let joint = &skeleton.joints()[index];
                let indent = "\t".repeat(depth);
                if let Some(end) = joint.end_site {
                    let _ = writeln!(out, "{indent}\tEnd Site");
                    let _ = writeln!(out, "{indent}\t{{");
                    let _ = writeln!(out, "{indent}\t\tOFFSET {}", vec3_text(end));
                    let _ = writeln!(out, "{indent}\t}}");
                }
                let _ = writeln!(out, "{indent}}}");
            }
        }
    }
}

/// Offsets exactly (shortest round-trip text), so a skeleton survives unchanged.
fn vec3_text(v: DVec3) -> String {
    format!(
        "{} {} {}",
        clean_zero(v.x),
        clean_zero(v.y),
        clean_zero(v.z)
    )
}

fn clean_zero(value: f64) -> f64 {
    if value == 0.0 {
        0.0
    } else {
        value
    }
}

/// Motion values to 6 decimals (a micro-degree, a micro-unit), trailing zeros trimmed.
fn push_number(out: &mut String, value: f64) {
    let start = out.len();
    let _ = write!(out, "{:.6}", value);
    if out[start..].contains('.') {
        let trimmed = out[start..]
            .trim_end_matches('0')
            .trim_end_matches('.')
            .len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clip::global_positions;

    const SMALL: &str = "HIERARCHY
ROOT hips
{
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT knee
  {
    OFFSET 0 -40 0
    CHANNELS 3 Yrotation Xrotation Zrotation
    End Site
    {
      OFFSET 0 -45 0
    }
  }
  JOINT spine
  {
    OFFSET 0 10 0
    CHANNELS 6 Xrotation Yrotation Zrotation Xposition Yposition Zposition
    JOINT head
    {
      OFFSET 0 50 0
      CHANNELS 1 Xrotation
      End Site
      {
        OFFSET 0 10 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
1 91 2 10 20 30 5 6 7 0 0 0 0 12 0 15
1.5 91 2 -170 20 30 5 6 7 1 2 3 0.5 12 0.25 -15
";

    fn parse(text: &str) -> Result<Clip> {
        parse_bvh(text, Path::new("test.bvh"))
    }

    fn error_of(text: &str) -> String {
        match parse(text) {
            Ok(_) => panic!("expected an error for:\n{text}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn reads_channels_offsets_and_end_sites() {
        let clip = parse(SMALL).unwrap();
        assert_eq!(clip.name, "test");
        assert_eq!(clip.frames(), 2);
        assert_eq!(clip.frame_time, 0.0333333);
        let names: Vec<&str> = clip.skeleton.joint_names();
        assert_eq!(names, ["hips", "knee", "spine", "head"]);
        assert_eq!(
            clip.skeleton.joints()[1].rotation_order(),
            [Axis::Y, Axis::X, Axis::Z]
        );
        assert_eq!(
            clip.skeleton.joints()[1].end_site,
            Some(DVec3::new(0.0, -45.0, 0.0))
        );
        assert_eq!(clip.poses[0].root_position, DVec3::new(1.0, 91.0, 2.0));
        // Non-root position channels replace the offset.
        assert_eq!(clip.poses[1].translations[2], DVec3::new(0.5, 12.0, 0.25));
        let expected = quat::quat_from_euler(
            &quat::ZXY,
            &[10f64.to_radians(), 20f64.to_radians(), 30f64.to_radians()],
        );
        assert!(quat::angle_between(clip.poses[0].rotations[0], expected) < 1e-12);
        let head = quat::axis_rotation(Axis::X, (-15f64).to_radians());
        assert!(quat::angle_between(clip.poses[1].rotations[3], head) < 1e-12);
    }

    #[test]
    fn joint_names_may_hold_spaces_and_braces_may_end_the_line() {
        let text = SMALL.replace("JOINT head\n    {", "JOINT left head {");
        let clip = parse(&text).unwrap();
        assert_eq!(clip.skeleton.joints()[3].name, "left head");
        let back = parse(&write_bvh(&clip)).unwrap();
        assert_eq!(back.skeleton, clip.skeleton);
    }

    #[test]
    fn a_named_end_site_reads_as_an_unnamed_one() {
        let named = SMALL.replacen("End Site", "End Site Tip", 1);
        assert_eq!(parse(&named).unwrap(), parse(SMALL).unwrap());
        let named_with_brace = SMALL.replacen("End Site\n    {", "End Site left toe {", 1);
        assert_eq!(parse(&named_with_brace).unwrap(), parse(SMALL).unwrap());
        let site_line = SMALL.lines().position(|l| l.contains("End Site")).unwrap() + 1;
        assert_eq!(
            error_of(&SMALL.replacen("End Site\n    {", "End Site Tip", 1)),
            format!("test.bvh:{}: '{{', found 'OFFSET'", site_line + 1)
        );
    }

    #[test]
    fn crlf_and_tabs_read_the_same() {
        let crlf = SMALL.replace('\n', "\r\n").replace("  ", "\t");
        assert_eq!(parse(&crlf).unwrap(), parse(SMALL).unwrap());
    }

    #[test]
    fn a_leading_byte_order_mark_is_skipped() {
        let with_mark = format!("\u{feff}{SMALL}");
        assert_eq!(parse(&with_mark).unwrap(), parse(SMALL).unwrap());
        // Only at the start: elsewhere it is a character like any other.
        let inside = SMALL.replace("ROOT hips", "ROOT \u{feff}hips");
        assert_eq!(
            parse(&inside).unwrap().skeleton.joints()[0].name,
            "\u{feff}hips"
        );
        assert_eq!(
            error_of("\u{feff}"),
            "test.bvh:1: a BVH file starting with HIERARCHY (the file is empty)"
        );
    }

    #[test]
    fn complete_frames_beyond_the_declared_count_are_read() {
        let clip = parse(&SMALL.replace("Frames: 2", "Frames: 1")).unwrap();
        assert_eq!(clip, parse(SMALL).unwrap());
        let last_frame = SMALL.lines().last().unwrap();
        let clip = parse(&format!("{SMALL}\n{last_frame}\n\n")).unwrap();
        assert_eq!(clip.frames(), 3);
        assert_eq!(clip.poses[2], clip.poses[1]);
    }

    #[test]
    fn root_without_position_channels_sits_at_its_offset() {
        let text = "HIERARCHY\nROOT a\n{\nOFFSET 1 2 3\nCHANNELS 3 Zrotation Yrotation Xrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 90\n";
        let clip = parse(text).unwrap();
        assert_eq!(clip.poses[0].root_position, DVec3::new(1.0, 2.0, 3.0));
        let partial = text
            .replace("CHANNELS 3 Zrotation", "CHANNELS 3 Yposition")
            .replace("0 0 90", "7 0 90");
        let clip = parse(&partial).unwrap();
        assert_eq!(clip.poses[0].root_position, DVec3::new(1.0, 7.0, 3.0));
    }

    #[test]
    fn write_read_keeps_channels_frame_time_and_positions() {
        let clip = parse(SMALL).unwrap();
        let text = write_bvh(&clip);
        assert!(text.contains("Frame Time: 0.0333333\n"), "{text}");
        assert!(text.contains("CHANNELS 3 Yrotation Xrotation Zrotation"));
        assert!(text.contains("CHANNELS 1 Xrotation"));
        assert!(text.contains("End Site"));
        let back = parse(&text).unwrap();
        assert_eq!(back.skeleton, clip.skeleton);
        assert_eq!(back.frame_time, clip.frame_time);
        for (a, b) in clip.poses.iter().zip(&back.poses) {
            let (pa, pb) = (
                global_positions(&clip.skeleton, a),
                global_positions(&back.skeleton, b),
            );
            for (x, y) in pa.iter().zip(&pb) {
                assert!((*x - *y).length() < 1e-4, "{x} vs {y}");
            }
        }
        // The single-axis joint is written exactly.
        assert!(text.lines().last().unwrap().ends_with(" -15"), "{text}");
    }

    #[test]
    fn written_angles_stay_continuous_past_180_degrees() {
        let mut clip = parse(SMALL).unwrap();
        let pose = clip.poses[0].clone();
        clip.poses = (0..80)
            .map(|step| {
                let mut p = pose.clone();
                p.rotations[0] = DQuat::from_rotation_y(step as f64 * 0.1);
                p
            })
            .collect();
        let text = write_bvh(&clip);
        let frames: Vec<Vec<f64>> = text
            .lines()
            .skip_while(|l| !l.starts_with("Frame Time"))
            .skip(1)
            .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
            .collect();
        for pair in frames.windows(2) {
            for (a, b) in pair[0].iter().zip(&pair[1]) {
                assert!((a - b).abs() < 10.0, "jump {a} -> {b}");
            }
        }
        // Root Yrotation (channel 6) kept growing to 7.9 rad.
        assert!(
            (frames[79][5] - 7.9f64.to_degrees()).abs() < 1e-3,
            "{:?}",
            frames[79]
        );
    }

    #[test]
    fn malformed_files_give_line_numbered_errors() {
        let frames_at = SMALL.lines().position(|l| l.starts_with("1 91")).unwrap() + 1;
        let cases: Vec<(String, String)> = vec![
            (
                String::new(),
                "test.bvh:1: a BVH file starting with HIERARCHY (the file is empty)".into(),
            ),
            ("  \n\n".into(), "test.bvh:1:".into()),
            (
                SMALL[..SMALL.find("JOINT spine").unwrap()].to_string(),
                "the file ends early".into(),
            ),
            (
                SMALL.replace("  }\n}\nMOTION", "MOTION"),
                "truncated".into(),
            ),
            (
                SMALL[..SMALL.find("1.5 91").unwrap()].to_string(),
                "2 frames as 'Frames:' declares, found 1".into(),
            ),
            (
                SMALL[..SMALL.find("MOTION").unwrap() + 7].to_string(),
                "'Frames:' (the file ends early)".into(),
            ),
            (
                SMALL.replace("Frames: 2", "Frames: 5"),
                "5 frames as 'Frames:' declares, found 2".into(),
            ),
            (
                format!("{SMALL}1 91 2 10 20\n"),
                format!(
                    "test.bvh:{}: 16 values in frame 3 (one per channel; a frame past the 2 \
                     that 'Frames:' declares), found 5",
                    SMALL.lines().count() + 1
                ),
            ),
            (
                SMALL.replace("Frames: 2", "Frames: 0"),
                "at least one frame".into(),
            ),
            (
                SMALL.replace("Frames: 2", "Frames: two"),
                "a whole number of frames".into(),
            ),
            (
                SMALL.replace("1 91 2 10", "1 91 2"),
                format!("test.bvh:{frames_at}: 16 values in frame 1 (one per channel), found 15"),
            ),
            (
                SMALL.replace("1 91 2 10", "1 91 2 10 11"),
                format!("test.bvh:{frames_at}: 16 values in frame 1 (one per channel), found 17"),
            ),
            (
                SMALL.replace("1 91 2 10", "1 91 two 10"),
                format!("test.bvh:{frames_at}: a number in frame 1, found 'two'"),
            ),
            (
                SMALL.replace("1 91 2 10", "1 NaN 2 10"),
                "not a finite number".into(),
            ),
            (
                SMALL.replace("1 91 2 10", "1 inf 2 10"),
                "not a finite number".into(),
            ),
            (
                SMALL.replace("1 91 2 10", "1 1e308 2 10"),
                "beyond the plausible magnitude".into(),
            ),
            (
                SMALL.replace("OFFSET 0 -40 0", "OFFSET 0 x 0"),
                "test.bvh:8: an OFFSET coordinate, found 'x'".into(),
            ),
            (
                SMALL.replace("0.0333333", "0"),
                "a positive frame time, found 0".into(),
            ),
            (
                SMALL.replace("0.0333333", "-0.01"),
                "a positive frame time".into(),
            ),
            (
                SMALL.replace("0.0333333", "1e308"),
                "beyond the plausible magnitude".into(),
            ),
            (
                SMALL.replace("CHANNELS 1 Xrotation", "CHANNELS 1 Wrotation"),
                "a channel name".into(),
            ),
            (
                SMALL.replace("CHANNELS 1 Xrotation", "CHANNELS 2 Xrotation Xrotation"),
                "each channel once".into(),
            ),
            (
                SMALL.replace("CHANNELS 1 Xrotation", "CHANNELS 9 Xrotation"),
                "a channel count from 0 to 6".into(),
            ),
            (
                SMALL.replace("JOINT head", "JOINT knee"),
                "a unique joint name".into(),
            ),
            (
                SMALL.replace("HIERARCHY", "HIERARCHIE"),
                "test.bvh:1: 'HIERARCHY', found 'HIERARCHIE'".into(),
            ),
        ];
        for (text, expected) in cases {
            let message = error_of(&text);
            assert!(
                message.contains(expected.as_str()),
                "expected '{expected}' in '{message}'"
            );
            assert!(message.starts_with("test.bvh:"), "{message}");
            assert!(!message.contains('\n'), "{message}");
        }
    }

    #[test]
    fn non_utf8_is_an_error_naming_the_file() {
        let dir = std::env::temp_dir().join(format!("choreo-bvh-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.bvh");
        std::fs::write(&path, [b'H', 0xff, 0xfe, b'\n']).unwrap();
        let message = read_bvh(&path).unwrap_err().to_string();
        assert!(
            message.contains("bad.bvh") && message.contains("UTF-8"),
            "{message}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn deep_nesting_does_not_overflow() {
        let depth = 100_000;
        let mut text = String::from("HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n");
        for i in 1..depth {
            text.push_str(&format!("JOINT j{i}\n{{\nOFFSET 0 1 0\n"));
        }
        text.push_str("MOTION\n");
        assert!(error_of(&text).contains("truncated"));
    }

    proptest::proptest! {
        #[test]
        fn arbitrary_text_never_panics(text in "(HIERARCHY|ROOT|JOINT|End|Site|OFFSET|CHANNELS|MOTION|Frames:|Frame|Time:|[{}]|[0-9.e-]{1,6}|Xrotation|Yposition| |\n){0,80}") {
            let _ = parse(&text);
        }

        #[test]
        fn garbled_tokens_never_panic(index in 0usize..200, junk in "[A-Za-z0-9{}.:+-]{0,8}") {
            let mut tokens: Vec<&str> = SMALL.split_whitespace().collect();
            let at = index % tokens.len();
            tokens[at] = &junk;
            let _ = parse(&tokens.join(" "));
            let _ = parse(&tokens.join("\n"));
        }

        #[test]
        fn truncations_never_panic(cut in 0usize..SMALL.len()) {
            let _ = parse(&SMALL[..cut]);
        }
    }
}
