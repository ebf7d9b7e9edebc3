//! Learn a MotionMind model from the authored ballet corpus and tween between two
//! postures of different pieces, printing each frame's largest joint change and each
//! joint's path of states and cost.
//!
//! `cargo run --release --example learn_and_tween`

use choreo_motion::load::{find_clip_files, load_clips, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::{TweenOptions, TweenRequest, Tweener};
use std::path::Path;

fn main() -> anyhow::Result<()> {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let files = find_clip_files(&[corpus])?;
    let clips = load_clips(&files, &LoadOptions::default())?
        .iter()
        .map(reduce_to_main_joints)
        .collect::<Result<Vec<_>, _>>()?;
    let model = learn(&clips, &LearnOptions::default())?;
    println!(
        "model: {} clips, {} postures at {} Hz, {} joints",
        model.clips,
        model.postures,
        model.posture_rate,
        model.joints.len()
    );
    let tweener = Tweener::new(model, TweenOptions::default());

    // A: frame 60 of the first piece (its 10 frames up to A are the context);
    // B: frame 90 of the fifteenth (a développé).
    let piece = |name: &str| {
        clips
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| anyhow::anyhow!("the corpus has no piece {name}"))
    };
    let (from, to) = (piece("01_plies_first")?, piece("15_developpes_devant")?);
    let tween = tweener.tween(&TweenRequest {
        skeleton: &from.skeleton,
        frame_time: from.frame_time,
        context: &from.poses[51..=60],
        target: &to.poses[90],
        frames: None,
        sample_seed: None,
    })?;
    println!(
        "tween {}@60 -> {}@90: {} frames between, {} posture steps, cost {:.2}",
        from.name,
        to.name,
        tween.poses.len() - 2,
        tween.steps,
        tween.cost
    );
    for (i, pair) in tween.poses.windows(2).enumerate() {
        let root = pair[1].root_position;
        println!(
            "frame {:>3}: largest joint change {:>6.2} degrees, root ({:.1}, {:.1}, {:.1})",
            i + 1,
            pair[0].largest_joint_change(&pair[1]).to_degrees(),
            root.x,
            root.y,
            root.z
        );
    }
    for path in &tween.paths {
        println!(
            "{:<12} transition {:>6.2}  network {:>6.2}  states {:?}",
            path.name, path.transition_cost, path.network_cost, path.states
        );
    }
    Ok(())
}
