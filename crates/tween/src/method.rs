//! choreo-tween's methods under the in-betweening interface
//! ([`choreo_motion::inbetween::Inbetween`]), learned by name.
//!
//! The harness (choreo-eval) knows none of them; the binary registers each name in
//! [`METHOD_NAMES`] with [`learn_method`].

use crate::error::{Result, TweenError};
use crate::learn::{learn, LearnOptions};
use crate::tween::{TweenOptions, TweenRequest, Tweener};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::{Clip, Pose};

/// The names of the methods this crate makes, in the order reports list them.
pub const METHOD_NAMES: [&str; 1] = ["motionmind"];

/// Learns the method called `name` from the prepared training clips (reduced to the
/// main joints, one topology) with its default options.
pub fn learn_method(name: &str, corpus: &[Clip]) -> Result<Box<dyn Inbetween>> {
    match name {
        "motionmind" => Ok(Box::new(Tweener::new(
            learn(corpus, &LearnOptions::default())?,
            TweenOptions::default(),
        ))),
        _ => Err(TweenError::InvalidParameter(format!(
            "no tween method is called '{name}' (known: {})",
            METHOD_NAMES.join(", ")
        ))),
    }
}

/// The MotionMind search as an in-betweening method: the `n` frames strictly between A
/// and B of a tween of that length.
impl Inbetween for Tweener {
    fn name(&self) -> &str {
        "motionmind"
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        let n = window.transition_frames;
        let tween = self
            .tween(&TweenRequest {
                skeleton: window.skeleton,
                frame_time: window.frame_time,
                context: window.context,
                target: window.target,
                frames: Some(n),
                sample_seed: None,
            })
            .map_err(|error| InbetweenError::Method(Box::new(error)))?;
        Ok(tween.poses[1..=n].to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::dance_clip;

    #[test]
    fn makes_the_asked_number_of_frames_between_a_and_b() {
        let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
        let method = learn_method("motionmind", &corpus).unwrap();
        assert_eq!(method.name(), "motionmind");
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

    #[test]
    fn learning_from_nothing_says_so() {
        let error = learn_method("motionmind", &[]).err().unwrap();
        assert!(matches!(error, TweenError::EmptyCorpus(_)), "{error}");
        assert!(learn_method("magic", &[]).is_err());
    }
}
