//! The `hermite` method (and `motionmind-literal`): choreo-tween's per-joint
//! MotionMind search under the harness.

use crate::method::{InbetweenMethod, Window};
use choreo_motion::Clip;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::{TweenError, TweenOptions, TweenRequest, Tweener};

/// MotionMind learned from the training clips (reduced to the main joints, one topology).
pub struct MotionMind {
    name: String,
    tweener: Tweener,
}

impl MotionMind {
    /// Learns the model from the prepared training clips with the default options.
    pub fn learn(corpus: &[Clip]) -> Result<MotionMind, TweenError> {
        Self::learn_with(corpus, &LearnOptions::default(), TweenOptions::default())
    }

    pub fn learn_with(
        corpus: &[Clip],
        learn_options: &LearnOptions,
        options: TweenOptions,
    ) -> Result<MotionMind, TweenError> {
        Self::learn_named("hermite", corpus, learn_options, options)
    }

    /// As [`MotionMind::learn_with`], reported under `name`.
    pub fn learn_named(
        name: &str,
        corpus: &[Clip],
        learn_options: &LearnOptions,
        options: TweenOptions,
    ) -> Result<MotionMind, TweenError> {
        let model = learn(corpus, learn_options)?;
        Ok(MotionMind {
            name: name.to_string(),
            tweener: Tweener::new(model, options),
        })
    }

    pub fn tweener(&self) -> &Tweener {
        &self.tweener
    }
}

impl InbetweenMethod for MotionMind {
    fn name(&self) -> &str {
        &self.name
    }

    fn inbetween(&self, window: &Window) -> Option<Vec<choreo_motion::Pose>> {
        let n = window.transition_frames;
        let tween = self
            .tweener
            .tween(&TweenRequest {
                skeleton: window.skeleton,
                frame_time: window.frame_time,
                context: window.context,
                target: window.target,
                frames: Some(n),
                sample_seed: None,
            })
            .ok()?;
        Some(tween.poses[1..=n].to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_tween::synthetic::dance_clip;

    #[test]
    fn makes_the_asked_number_of_frames_between_a_and_b() {
        let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
        let method = crate::method::method_by_name("hermite", &corpus).unwrap();
        assert_eq!(method.name(), "hermite");
        let take = dance_clip(8, 100, 30.0);
        let window = Window {
            skeleton: &take.skeleton,
            frame_time: take.frame_time,
            context: &take.poses[0..10],
            target: &take.poses[40],
            transition_frames: 30,
        };
        let frames = method.inbetween(&window).unwrap();
        assert_eq!(frames.len(), 30);
        assert_ne!(frames[0], take.poses[9]);
        assert!(frames.iter().all(|p| p.is_finite()));
    }
}
