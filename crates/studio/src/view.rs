//! A clip as the page draws it: joint positions per frame, parents and sides.

use choreo_motion::{side_of, Clip, Side};
use serde::Serialize;

/// The stick figure of every frame, with the render crate's side convention
/// (`L` drawn blue, `R` vermillion, `C` dark grey).
#[derive(Debug, Clone, Serialize)]
pub struct ClipView {
    pub name: String,
    pub fps: f64,
    pub frames: usize,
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
    let joints = clip.skeleton.len();
    let mut positions = Vec::with_capacity(clip.frames() * joints * 3);
    for pose in &clip.poses {
        for p in choreo_motion::global_positions(&clip.skeleton, pose) {
            positions.extend([p.x as f32, p.y as f32, p.z as f32]);
        }
    }
    ClipView {
        name: clip.name.clone(),
        fps: clip.fps(),
        frames: clip.frames(),
        joint_names: clip
            .skeleton
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect(),
        parents: clip.skeleton.joints().iter().map(|j| j.parent).collect(),
        sides: clip
            .skeleton
            .joints()
            .iter()
            .map(|j| match side_of(&j.name) {
                Side::Left => "L",
                Side::Right => "R",
                Side::Centre => "C",
            })
            .collect(),
        positions,
        body_size: clip.body_size(),
        boundaries: boundaries.to_vec(),
    }
}
