//! The `motion-graph` method: choreo-tween's whole-pose motion graph under the harness,
//! and its ablations.

use crate::method::{InbetweenMethod, Window};
use choreo_motion::Clip;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::graph_tween::{GraphTweenOptions, GraphTweener};
use choreo_tween::{TweenError, TweenRequest};

/// The motion-graph tween learned from the training clips.
pub struct MotionGraphMethod {
    name: String,
    tweener: GraphTweener,
    sample_seed: Option<u64>,
}

impl MotionGraphMethod {
    /// Learns the graph from the prepared training clips with the default options.
    pub fn learn(corpus: &[Clip]) -> Result<MotionGraphMethod, TweenError> {
        Self::learn_with(
            "motion-graph",
            corpus,
            &GraphOptions::default(),
            GraphTweenOptions::default(),
        )
    }

    pub fn learn_with(
        name: &str,
        corpus: &[Clip],
        graph_options: &GraphOptions,
        options: GraphTweenOptions,
    ) -> Result<MotionGraphMethod, TweenError> {
        let graph = MotionGraph::learn(corpus, graph_options)?;
        Ok(MotionGraphMethod {
            name: name.to_string(),
            tweener: GraphTweener::new(graph, options),
            sample_seed: None,
        })
    }

    /// Draws one of the K best distinct paths with this seed instead of taking the best.
    pub fn with_sample_seed(mut self, seed: Option<u64>) -> MotionGraphMethod {
        self.sample_seed = seed;
        self
    }

    pub fn tweener(&self) -> &GraphTweener {
        &self.tweener
    }
}

impl InbetweenMethod for MotionGraphMethod {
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
                sample_seed: self.sample_seed,
            })
            .ok()?;
        Some(tween.poses[1..=n].to_vec())
    }
}
