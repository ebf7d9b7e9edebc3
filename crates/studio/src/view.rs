//! A clip as the page draws it: joint positions per frame, parents and sides.

use choreo_motion::{Clip, Side};
use choreo_render::stick::FigureJoints;
use serde::Serialize;

/// The stick figure of every frame, with the render crate's side convention
/// (`L` drawn blue, `R` vermillion, `C` dark grey).
#[derive(Debug, Clone, Serialize)]
pub struct ClipView {
    pub name: String,
    pub fps: f64,
    pub frames: usize,
    /// The joints drawn ([`FigureJoints`]: a rig's node above the body is not), each
    /// with its parent among them and its side.
    pub joint_names: Vec<String>,
    pub parents: Vec<Option<usize>>,
    pub sides: Vec<&'static str>,
    /// `frames * joints * 3` world coordinates (Y up), frame after frame.
    pub positions: Vec<f32>,
    /// The body's size in the skeleton's units (the page frames the figure by it).
    pub body_size: f64,
    /// Frames where a new run or card starts.
    pub boundaries: Vec<usize>,
}

pub fn clip_view(clip: &Clip, boundaries: &[usize]) -> ClipView {
    // The joints a figure draws: a rig's node above the body (Bandai Namco's
    // `joint_Root` on the floor) is left out, as in the rendered figures.
    let figure = FigureJoints::of(&clip.skeleton);
    let mut positions = Vec::with_capacity(clip.frames() * figure.joints.len() * 3);
    for pose in &clip.poses {
        let all = choreo_motion::global_positions(&clip.skeleton, pose);
        for &j in &figure.joints {
            positions.extend([all[j].x as f32, all[j].y as f32, all[j].z as f32]);
        }
    }
    ClipView {
        name: clip.name.clone(),
        fps: clip.fps(),
        frames: clip.frames(),
        joint_names: figure
            .joints
            .iter()
            .map(|&j| clip.skeleton.joints()[j].name.clone())
            .collect(),
        sides: figure
            .sides
            .iter()
            .map(|side| match side {
                Side::Left => "L",
                Side::Right => "R",
                Side::Centre => "C",
            })
            .collect(),
        parents: figure.parents,
        positions,
        body_size: clip.body_size(),
        boundaries: boundaries.to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::{Channel::*, Joint, Pose, Skeleton};
    use glam::DVec3;

    #[test]
    fn a_root_on_the_floor_under_which_the_hips_travel_is_not_drawn() {
        let joint = |name: &str, parent: Option<usize>, offset: DVec3| Joint {
            name: name.into(),
            parent,
            offset,
            channels: vec![
                Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation,
            ],
            end_site: None,
        };
        let skeleton = Skeleton::new(vec![
            joint("joint_Root", None, DVec3::ZERO),
            joint("Hips", Some(0), DVec3::new(0.0, 90.0, 0.0)),
            joint("UpperLeg_L", Some(1), DVec3::new(10.0, 0.0, 0.0)),
            joint("UpperLeg_R", Some(1), DVec3::new(-10.0, 0.0, 0.0)),
        ])
        .unwrap();
        let poses: Vec<Pose> = (0..3)
            .map(|f| {
                let mut pose = Pose::rest(&skeleton);
                pose.translations[1] = DVec3::new(100.0 * f as f64, 90.0, 0.0);
                pose
            })
            .collect();
        let clip = Clip {
            name: "walk".into(),
            skeleton,
            frame_time: 1.0 / 30.0,
            poses,
        };
        let view = clip_view(&clip, &[]);
        assert_eq!(view.joint_names, ["Hips", "UpperLeg_L", "UpperLeg_R"]);
        assert_eq!(view.parents, [None, Some(0), Some(0)]);
        assert_eq!(view.sides, ["C", "L", "R"]);
        assert_eq!(view.positions.len(), 3 * 3 * 3);
        // The last frame's hips, 200 units on.
        assert_eq!(view.positions[18..21], [200.0, 90.0, 0.0]);
    }
}
