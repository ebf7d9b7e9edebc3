//! Prints where the hands and feet of each arms and legs posture are (cm, relative to
//! the pelvis; x = the dancer's left, z = forward), to check the vocabulary's numbers.

use choreo_corpus::anatomy::quat_from_angles;
use choreo_corpus::skeleton::ballet_skeleton;
use choreo_corpus::vocabulary::load_corpus;
use choreo_motion::{forward_kinematics, Pose};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let folder = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "corpus/ballet".into());
    let corpus = load_corpus(Path::new(&folder))?;
    let skeleton = ballet_skeleton();
    let show = |name: &str, joints: &[(usize, [f64; 3])], points: &[usize]| {
        let mut pose = Pose::rest(&skeleton);
        for &(j, a) in joints {
            pose.rotations[j] = quat_from_angles(j, a);
        }
        let world = forward_kinematics(&skeleton, &pose);
        let mut line = format!("{name:28}");
        for &p in points {
            let end = skeleton.joints()[p].end_site.unwrap_or_default();
            let tip = world[p].position + world[p].rotation * end;
            let e = world[p - 1].position;
            line += &format!(
                " {}: elbow/knee({:.0},{:.0},{:.0}) tip({:.0},{:.0},{:.0})",
                skeleton.joints()[p].name,
                e.x,
                e.y,
                e.z,
                tip.x,
                tip.y,
                tip.z
            );
        }
        println!("{line}");
    };
    for (name, posture) in &corpus.vocabulary.arms {
        show(name, &posture.joints, &[9, 13]);
    }
    for (name, posture) in &corpus.vocabulary.legs {
        show(name, &posture.joints, &[17, 21]);
    }
    Ok(())
}
