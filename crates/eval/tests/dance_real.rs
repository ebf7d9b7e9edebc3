//! The dance measures on a real ballet take.

use choreo_eval::dance::{foot_contact_score, BodyMotion, Segmentation};
use choreo_eval::{prepare_clip, Protocol};
use choreo_motion::load::{load_clip, LoadOptions};

#[test]
fn feet_sliding_under_an_accelerating_root_score_worse_than_the_real_take() {
    let dir = choreo_motion::require_mocap!();
    let take = load_clip(&dir.join("cmu-ballet/05_02.amc"), &LoadOptions::default()).unwrap();
    let real = prepare_clip(&take, &Protocol::default()).unwrap();
    let size = real.body_size();
    let mean_pfc = |clip: &choreo_motion::Clip| {
        let motion = BodyMotion::new(clip, size);
        let segments = Segmentation::default().segments(clip.frames(), clip.frame_time);
        segments
            .iter()
            .map(|s| foot_contact_score(&motion, s.clone()))
            .sum::<f64>()
            / segments.len() as f64
    };
    // The dancer's first pose held, its root bobbing up and down (accelerating) while
    // the whole figure glides at a constant 0.3 body heights a second: both feet slide.
    let mut sliding = real.clone();
    let first = real.poses[0].clone();
    let glide = 0.3 * size * real.frame_time;
    for (t, pose) in sliding.poses.iter_mut().enumerate() {
        *pose = first.clone();
        pose.root_position.x += glide * t as f64;
        pose.root_position.y += 0.03 * size * (t as f64 / 6.0).sin();
    }
    let (real_pfc, sliding_pfc) = (mean_pfc(&real), mean_pfc(&sliding));
    assert!(
        sliding_pfc > 3.0 * real_pfc,
        "sliding {sliding_pfc} against the real take's {real_pfc}"
    );
}
