//! choreo-tween's methods under the in-betweening interface
//! ([`choreo_motion::inbetween::Inbetween`]), learned by name.
//!
//! The harness (choreo-eval) knows none of them; the binary registers each name in
//! [`METHOD_NAMES`] with [`learn_method`].

use crate::error::{Result, TweenError};
use crate::graph::{GraphOptions, MotionGraph};
use crate::graph_tween::{GraphTweenOptions, GraphTweener, PathSource};
use crate::learn::{learn, LearnOptions};
use crate::tween::{TweenOptions, TweenRequest, Tweener};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::{Clip, Pose};

/// The names of the methods this crate makes, in the order reports list them: the
/// motion-graph tween (the default) and its ablations (`-cubic-root`: the root on the
/// `hermite` cubic's fixed time profile instead of the one learned from the corpus;
/// `-cubic-joints`: the joints above the legs on that fixed profile instead of their
/// own learned ones; `-wide-range`: the clamp into the corpus's joint ranges widened to
/// A's and B's values on every frame instead of receding from them; `-ankle-hold`: every
/// contact holds the ankle and the foot's orientation, a contact on the toe too, instead
/// of holding the toe and letting the foot turn about it; `-hold-anywhere`: a contact
/// held on every frame, however far the motion has carried the foot from where it is
/// held; `-no-swing`: a travelling foot not lifted to the corpus's clearance;
/// `-shortest-turn`: the root turning from A to B by the shortest rotation, not the way
/// the path turns it; `-no-travel`: the path at its weight however fast the dancer
/// travels, not played in full at a walk's pace; `-no-ik`: the path
/// without foot
/// IK; `-ik-only`: foot IK on the velocity-aware cubic, without the path;
/// `-mean`: the mean of the K = 8 best distinct paths instead of the best (K = 1), at
/// the weights cross-validation chose for it; `-sampled`:
/// one of the K = 8 best distinct paths drawn with a fixed seed instead of the best),
/// the velocity-aware Hermite curve with the per-joint search (`hermite`, formerly
/// `motionmind`), and the seed's per-joint graphs read literally (`motionmind-literal`:
/// the searched paths' offsets weighted 1, no context velocity).
pub const METHOD_NAMES: [&str; 15] = [
    "motion-graph",
    "motion-graph-cubic-root",
    "motion-graph-cubic-joints",
    "motion-graph-wide-range",
    "motion-graph-ankle-hold",
    "motion-graph-hold-anywhere",
    "motion-graph-no-swing",
    "motion-graph-shortest-turn",
    "motion-graph-no-travel",
    "motion-graph-no-ik",
    "motion-graph-ik-only",
    "motion-graph-mean",
    "motion-graph-sampled",
    "hermite",
    "motionmind-literal",
];

/// The methods a person picks by name to tween or smooth (`choreo tween|smooth|vary|splice
/// --method`, the studio's menu), made by [`crate::corpus::tweening_from`]; the other
/// names of [`METHOD_NAMES`] are ablations for the harness.
pub const USER_METHODS: [&str; 3] = ["motion-graph", "hermite", "motionmind-literal"];

/// The method used when none is named, on the command line and in the studio: the
/// motion-graph tween, which smooths through [`crate::GraphTweener::tween_gentle`].
pub const DEFAULT_METHOD: &str = "motion-graph";

/// The options of `motionmind-literal`.
pub fn literal_options() -> TweenOptions {
    TweenOptions {
        residual_weight: 1.0,
        velocity_gain: 0.0,
        ..TweenOptions::default()
    }
}

/// A method under another name, or drawing its path with a seed; in-betweening as a
/// tween does, or as smoothing does ([`learn_smoothing_method`]).
struct Named {
    name: &'static str,
    tweener: Box<dyn Tween>,
    sample_seed: Option<u64>,
    smoothing: bool,
}

/// What [`Named`] needs of a tweener: the poses A..=B of a request, and the frames
/// between of a window as smoothing makes them.
trait Tween: Send + Sync {
    fn poses(&self, request: &TweenRequest) -> Result<Vec<Pose>>;

    fn smoothing_between(
        &self,
        window: &Window,
        sample_seed: Option<u64>,
    ) -> std::result::Result<Vec<Pose>, InbetweenError>;
}

impl Tween for Tweener {
    fn poses(&self, request: &TweenRequest) -> Result<Vec<Pose>> {
        Tweener::poses(self, request)
    }

    /// A per-joint model smooths with its tween.
    fn smoothing_between(
        &self,
        window: &Window,
        sample_seed: Option<u64>,
    ) -> std::result::Result<Vec<Pose>, InbetweenError> {
        between(self, window, sample_seed)
    }
}

impl Tween for GraphTweener {
    fn poses(&self, request: &TweenRequest) -> Result<Vec<Pose>> {
        Ok(self.tween(request)?.poses)
    }

    /// A motion graph smooths as `choreo smooth` does: [`crate::smooth::smoothing_tween`].
    fn smoothing_between(
        &self,
        window: &Window,
        sample_seed: Option<u64>,
    ) -> std::result::Result<Vec<Pose>, InbetweenError> {
        crate::smooth::smoothing_tween(self, window, sample_seed, None)
    }
}

fn between(
    tweener: &dyn Tween,
    window: &Window,
    sample_seed: Option<u64>,
) -> std::result::Result<Vec<Pose>, InbetweenError> {
    let n = window.transition_frames;
    let poses = tweener
        .poses(&TweenRequest::for_window(window, sample_seed))
        .map_err(|error| InbetweenError::Method(Box::new(error)))?;
    Ok(poses[1..=n].to_vec())
}

impl Inbetween for Named {
    fn name(&self) -> &str {
        self.name
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        if self.smoothing {
            self.tweener.smoothing_between(window, self.sample_seed)
        } else {
            between(self.tweener.as_ref(), window, self.sample_seed)
        }
    }
}

/// Learns the method called `name` from the prepared training clips (reduced to the
/// main joints, one topology, one frame rate) with its default options.
pub fn learn_method(name: &str, corpus: &[Clip]) -> Result<Box<dyn Inbetween>> {
    learn_named(name, corpus, false)
}

/// As [`learn_method`], the method in-betweening as smoothing does (`choreo smooth`,
/// `vary --smooth`, `choreo eval variation`): a motion graph's tween kept within the
/// corpus's 99th percentile of per-frame change where a fallback allows
/// ([`crate::smooth::smoothing_tween`]); a per-joint model as it tweens.
pub fn learn_smoothing_method(name: &str, corpus: &[Clip]) -> Result<Box<dyn Inbetween>> {
    learn_named(name, corpus, true)
}

fn learn_named(name: &str, corpus: &[Clip], smoothing: bool) -> Result<Box<dyn Inbetween>> {
    let Some(&name) = METHOD_NAMES.iter().find(|&&known| known == name) else {
        return Err(TweenError::InvalidParameter(format!(
            "no tween method is called '{name}' (known: {})",
            METHOD_NAMES.join(", ")
        )));
    };
    let graph = |options: GraphTweenOptions| -> Result<Box<dyn Tween>> {
        let graph = MotionGraph::learn(corpus, &GraphOptions::default())?;
        Ok(Box::new(GraphTweener::new(graph, options)))
    };
    let defaults = GraphTweenOptions::default;
    let (tweener, sample_seed): (Box<dyn Tween>, Option<u64>) = match name {
        "motion-graph" => (graph(defaults())?, None),
        "motion-graph-no-ik" => (
            graph(GraphTweenOptions {
                foot_ik: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-ik-only" => (
            graph(GraphTweenOptions {
                source: PathSource::HeldStart,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-mean" => (graph(GraphTweenOptions::mean_of_paths())?, None),
        "motion-graph-cubic-root" => (
            graph(GraphTweenOptions {
                learned_root_profile: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-cubic-joints" => (
            graph(GraphTweenOptions {
                learned_upper_body_profile: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-wide-range" => (
            graph(GraphTweenOptions {
                receding_range: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-ankle-hold" => (
            graph(GraphTweenOptions {
                toe_pivot: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-hold-anywhere" => (
            graph(GraphTweenOptions {
                hold_reach: f64::INFINITY,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-no-swing" => (
            graph(GraphTweenOptions {
                swing_clearance: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-shortest-turn" => (
            graph(GraphTweenOptions {
                turn_as_path: false,
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-no-travel" => (
            graph(GraphTweenOptions {
                travel_speed: (0.0, 0.0),
                ..defaults()
            })?,
            None,
        ),
        "motion-graph-sampled" => (graph(defaults())?, Some(1998)),
        "hermite" => (
            Box::new(Tweener::new(
                learn(corpus, &LearnOptions::default())?,
                TweenOptions::default(),
            )),
            None,
        ),
        _ => (
            Box::new(Tweener::new(
                learn(corpus, &LearnOptions::default())?,
                literal_options(),
            )),
            None,
        ),
    };
    Ok(Box::new(Named {
        name,
        tweener,
        sample_seed,
        smoothing,
    }))
}

/// The MotionMind search as an in-betweening method: the `n` frames strictly between A
/// and B of a tween of that length.
impl Inbetween for Tweener {
    fn name(&self) -> &str {
        "hermite"
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        between(self, window, None)
    }
}

/// The motion-graph tween as an in-betweening method.
impl Inbetween for GraphTweener {
    fn name(&self) -> &str {
        "motion-graph"
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        between(self, window, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::synthetic::dance_clip;

    #[test]
    fn makes_the_asked_number_of_frames_between_a_and_b() {
        let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
        for name in METHOD_NAMES {
            let method = learn_method(name, &corpus).unwrap();
            assert_eq!(method.name(), name);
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

    #[test]
    fn the_smoothing_method_in_betweens_as_choreo_smooth_does() {
        let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
        let smoothing = learn_smoothing_method("motion-graph", &corpus).unwrap();
        let plain = learn_method("motion-graph", &corpus).unwrap();
        let tweening = crate::corpus::Tweening::Graph(Box::new(GraphTweener::new(
            MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap(),
            GraphTweenOptions::default(),
        )));
        let commands = tweening.smoothing_method();
        assert_eq!(smoothing.name(), "motion-graph");
        // Jarring windows: A and B from different takes, a few frames apart.
        let (take, other) = (dance_clip(8, 200, 30.0), dance_clip(9, 200, 30.0));
        let mut fell_back = 0;
        for (start, n) in [(10, 2), (40, 3), (70, 4), (100, 6), (110, 3), (160, 3)] {
            let window = Window {
                skeleton: &take.skeleton,
                frame_time: take.frame_time,
                context: &take.poses[start - 10..start],
                target: &other.poses[start + 20],
                transition_frames: n,
            };
            let frames = smoothing.inbetween(&window).unwrap();
            assert_eq!(frames, commands.inbetween(&window).unwrap());
            fell_back += usize::from(frames != plain.inbetween(&window).unwrap());
        }
        assert!(fell_back > 0, "no window used tween_gentle's fallback");
    }

    #[test]
    fn learning_from_nothing_says_so() {
        let error = learn_method("motion-graph", &[]).err().unwrap();
        assert!(matches!(error, TweenError::EmptyCorpus(_)), "{error}");
        assert!(learn_method("magic", &[]).is_err());
    }
}
