//! What the real-data tests of several methods share.

use choreo_motion::{Clip, Pose};
use choreo_tween::TweenRequest;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Tween duration over real duration, sorted, for 100 free-length tweens (no frame count
/// asked) between pairs 3-15 frames apart in one of `takes`, the context the 9 frames
/// before A; `tween` returns a tween's poses, A and B included.
pub fn detour_ratios(takes: &[Clip], tween: impl Fn(&TweenRequest) -> Vec<Pose>) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut ratios: Vec<f64> = (0..100)
        .map(|_| {
            let take = &takes[rng.gen_range(0..takes.len())];
            let gap = rng.gen_range(3..=15);
            let a = rng.gen_range(10..take.frames() - gap);
            let poses = tween(&TweenRequest::from_frame(
                take,
                a,
                &take.poses[a + gap],
                None,
            ));
            (poses.len() - 1) as f64 / gap as f64
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    ratios
}
