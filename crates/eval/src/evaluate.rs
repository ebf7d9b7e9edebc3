//! Running methods under the protocol: learning the corpus statistics, then measuring
//! every method at every length on the same test windows.

use crate::error::{EvalError, Result};
use crate::metrics::{self, NpssAccumulator, PositionStatistics};
use crate::plausibility::{self, FootContact, JointRanges, Skating, SkatingThresholds};
use crate::protocol::{extract_windows, Protocol};
use crate::report::{MethodResult, ProtocolSummary, Report, TruthReference, WindowScore};
use choreo_motion::inbetween::{Inbetween, Window};
use choreo_motion::{forward_kinematics, Clip, Pose, Skeleton};
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What the harness learns from the training corpus.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorpusStatistics {
    /// Global position statistics over every frame of the training windows, each
    /// window normalised as the test windows are (for L2P).
    pub positions: PositionStatistics,
    /// Each joint's rotation range (for range violations).
    pub ranges: JointRanges,
    /// The 99th percentile of per-frame angular change of a local joint rotation,
    /// pooled over all joints and frames of the corpus, in radians (for end jumps).
    pub change_p99: f64,
    /// Training windows the position statistics came from.
    pub windows: usize,
}

impl CorpusStatistics {
    /// Learns the statistics from prepared clips (see [`crate::prepare_clip`]).
    pub fn learn(corpus: &[Clip], protocol: &Protocol) -> Result<CorpusStatistics> {
        let first = corpus
            .first()
            .ok_or_else(|| EvalError::Invalid("expected at least one corpus clip".into()))?;
        let windows = extract_windows(corpus, protocol);
        if windows.is_empty() {
            return Err(EvalError::Invalid(format!(
                "no corpus clip is long enough for one window of {} frames at {} fps",
                protocol.window_frames, protocol.fps
            )));
        }
        let positions: Vec<Vec<DVec3>> = windows
            .iter()
            .flat_map(|w| {
                w.frames
                    .iter()
                    .map(|p| choreo_motion::global_positions(&first.skeleton, p))
            })
            .collect();
        // A coordinate that never moves (none should) gets a millionth of the body's
        // height as its deviation, so that z-scores stay finite.
        let floor = 1e-6 * first.body_size().max(f64::MIN_POSITIVE);
        let positions = PositionStatistics::from_frames(&positions, floor)
            .ok_or_else(|| EvalError::Invalid("the corpus windows have no frames".into()))?;
        let ranges = JointRanges::from_clips(corpus)
            .ok_or_else(|| EvalError::Invalid("expected at least one corpus clip".into()))?;
        let changes: Vec<f64> = corpus
            .iter()
            .flat_map(plausibility::per_frame_changes)
            .collect();
        let change_p99 = plausibility::quantile(changes, 0.99);
        if !(change_p99.is_finite() && change_p99 > 0.0) {
            return Err(EvalError::Invalid(
                "the corpus never moves: no per-frame change to compare jumps with".into(),
            ));
        }
        Ok(CorpusStatistics {
            positions,
            ranges,
            change_p99,
            windows: windows.len(),
        })
    }
}

/// Global rotations and positions of a run of poses.
struct Globals {
    rotations: Vec<Vec<DQuat>>,
    positions: Vec<Vec<DVec3>>,
}

fn globals(skeleton: &Skeleton, poses: &[Pose]) -> Globals {
    let (rotations, positions) = poses
        .iter()
        .map(|p| {
            let world = forward_kinematics(skeleton, p);
            (
                world.iter().map(|t| t.rotation).collect(),
                world.iter().map(|t| t.position).collect(),
            )
        })
        .unzip();
    Globals {
        rotations,
        positions,
    }
}

/// Running sums for one method at one length.
#[derive(Default)]
struct Tally {
    attempted: usize,
    succeeded: usize,
    seconds: f64,
    call_seconds: Vec<f64>,
    l2q: f64,
    l2p: f64,
    npss: NpssAccumulator,
    /// The same NPSS per joint (its quaternion's four dimensions), in skeleton order.
    npss_by_joint: Vec<NpssAccumulator>,
    skating: Skating,
    feet_judged: bool,
    outside: usize,
    judged: usize,
    jump_ratio: f64,
    windows: Vec<WindowScore>,
}

impl Tally {
    /// Adds the plausibility of one transition (shared by methods and the truth).
    /// Returns the fraction of its frames that skate (None without feet to judge).
    fn add_plausibility(
        &mut self,
        window: &Window,
        start_globals: &[DVec3],
        transition: &[Pose],
        transition_positions: &[Vec<DVec3>],
        feet: Option<&FootContact>,
        statistics: &CorpusStatistics,
    ) -> Option<f64> {
        let skating = feet.map(|feet| {
            let mut run = Vec::with_capacity(transition_positions.len() + 1);
            run.push(start_globals.to_vec());
            run.extend_from_slice(transition_positions);
            plausibility::foot_skating(&run, feet)
        });
        if let Some(skating) = skating {
            self.skating.add(skating);
            self.feet_judged = true;
        }
        for pose in transition {
            let (outside, judged) = statistics.ranges.violations(pose);
            self.outside += outside;
            self.judged += judged;
        }
        if let Some(start) = window.start() {
            self.jump_ratio +=
                plausibility::end_jump(start, transition, window.target) / statistics.change_p99;
        }
        skating.map(|s| s.fraction())
    }

    /// Adds one window to the NPSS and to each joint's (its quaternion's four
    /// dimensions, as [`metrics::quaternion_dimensions`] lays them out).
    /// Returns the window's own NPSS.
    fn add_npss(&mut self, truth: &[Vec<f64>], predicted: &[Vec<f64>]) -> f64 {
        let joints = truth.first().map_or(0, Vec::len) / 4;
        if self.npss_by_joint.len() < joints {
            self.npss_by_joint
                .resize(joints, NpssAccumulator::default());
        }
        let mut window = NpssAccumulator::default();
        window.add_grouped(truth, predicted, 4, &mut self.npss_by_joint);
        self.npss.merge(&window);
        window.value()
    }

    fn mean(&self, sum: f64) -> Option<f64> {
        (self.succeeded > 0).then(|| sum / self.succeeded as f64)
    }
}

/// Evaluates `methods` on the windows of `test`, with the statistics learned from
/// `corpus`. Both sets must be prepared ([`crate::prepare_clip`]): on one skeleton
/// topology and at the protocol's rate.
pub fn evaluate(
    methods: &[&dyn Inbetween],
    corpus: &[Clip],
    test: &[Clip],
    protocol: &Protocol,
) -> Result<Report> {
    protocol.validate()?;
    let statistics = CorpusStatistics::learn(corpus, protocol)?;
    evaluate_with(methods, corpus, test, protocol, &statistics)
}

/// As [`evaluate`], with statistics already learned (to tune a method without
/// relearning them each time).
pub fn evaluate_with(
    methods: &[&dyn Inbetween],
    corpus: &[Clip],
    test: &[Clip],
    protocol: &Protocol,
    statistics: &CorpusStatistics,
) -> Result<Report> {
    protocol.validate()?;
    check_clips(corpus, test, protocol)?;
    let windows = extract_windows(test, protocol);
    if windows.is_empty() {
        return Err(EvalError::Invalid(format!(
            "no test clip is long enough for one window of {} frames at {} fps",
            protocol.window_frames, protocol.fps
        )));
    }
    let thresholds = SkatingThresholds::default();
    let feet: Vec<Option<FootContact>> = test
        .iter()
        .map(|c| FootContact::of_clip(c, &thresholds))
        .collect();
    let context = protocol.context;

    let mut results = Vec::new();
    let mut reference = Vec::new();
    for &n in &protocol.lengths {
        let mut truth_tally = Tally::default();
        let mut tallies: Vec<Tally> = methods.iter().map(|_| Tally::default()).collect();
        for extracted in &windows {
            let clip = &test[extracted.clip];
            let skeleton = &clip.skeleton;
            let window = extracted.in_between(clip, context, n);
            let truth = &extracted.frames[context..context + n];
            let truth_globals = globals(skeleton, truth);
            let start_globals = forward_kinematics(skeleton, &extracted.frames[context - 1])
                .iter()
                .map(|t| t.position)
                .collect::<Vec<_>>();
            let feet = feet[extracted.clip].as_ref();
            truth_tally.succeeded += 1;
            let foot_skate = truth_tally.add_plausibility(
                &window,
                &start_globals,
                truth,
                &truth_globals.positions,
                feet,
                statistics,
            );
            // The truth scored as a method: exactly itself, and its own skating.
            truth_tally.windows.push(WindowScore {
                clip: clip.name.clone(),
                start: extracted.start,
                npss: 0.0,
                l2p: 0.0,
                l2q: 0.0,
                foot_skate,
            });

            for (method, tally) in methods.iter().zip(&mut tallies) {
                tally.attempted += 1;
                let began = Instant::now();
                let generated = method.inbetween(&window).ok();
                let elapsed = began.elapsed().as_secs_f64();
                tally.seconds += elapsed;
                tally.call_seconds.push(elapsed);
                let Some(generated) =
                    generated.filter(|f| plausibility::frames_fit(skeleton, f, n))
                else {
                    continue;
                };
                tally.succeeded += 1;
                let predicted = globals(skeleton, &generated);
                let l2q = metrics::l2q(&truth_globals.rotations, &predicted.rotations);
                tally.l2q += l2q;
                let l2p = metrics::l2p(
                    &truth_globals.positions,
                    &predicted.positions,
                    &statistics.positions,
                );
                tally.l2p += l2p;
                let (gt, pr) =
                    metrics::quaternion_dimensions(&truth_globals.rotations, &predicted.rotations);
                let npss = tally.add_npss(&gt, &pr);
                let foot_skate = tally.add_plausibility(
                    &window,
                    &start_globals,
                    &generated,
                    &predicted.positions,
                    feet,
                    statistics,
                );
                tally.windows.push(WindowScore {
                    clip: clip.name.clone(),
                    start: extracted.start,
                    npss,
                    l2p,
                    l2q,
                    foot_skate,
                });
            }
        }
        for (method, tally) in methods.iter().zip(tallies) {
            let any = tally.succeeded > 0;
            results.push(MethodResult {
                method: method.name().to_string(),
                length: n,
                l2q: tally.mean(tally.l2q),
                l2p: tally.mean(tally.l2p),
                npss: any.then(|| tally.npss.value()),
                npss_by_joint: if any {
                    tally.npss_by_joint.iter().map(|a| a.value()).collect()
                } else {
                    Vec::new()
                },
                foot_skate: (any && tally.feet_judged).then(|| tally.skating.fraction()),
                foot_slide: (any && tally.feet_judged)
                    .then(|| tally.skating.slide_percent_per_frame()),
                range_violations: (any && tally.judged > 0)
                    .then(|| tally.outside as f64 / tally.judged as f64),
                end_jump_ratio: tally.mean(tally.jump_ratio),
                success: tally.succeeded as f64 / tally.attempted.max(1) as f64,
                ms_per_transition: 1000.0 * tally.seconds / tally.attempted.max(1) as f64,
                ms_median: 1000.0 * plausibility::quantile(tally.call_seconds.clone(), 0.5),
                windows: tally.windows,
            });
        }
        let t = truth_tally;
        reference.push(TruthReference {
            length: n,
            foot_skate: t.feet_judged.then(|| t.skating.fraction()),
            foot_slide: t.feet_judged.then(|| t.skating.slide_percent_per_frame()),
            range_violations: (t.judged > 0).then(|| t.outside as f64 / t.judged as f64),
            end_jump_ratio: t.mean(t.jump_ratio),
            windows: t.windows,
        });
    }
    Ok(Report {
        protocol: ProtocolSummary {
            fps: protocol.fps,
            context: protocol.context,
            offset: protocol.offset,
            window_frames: protocol.window_frames,
            windows: windows.len(),
            training_windows: statistics.windows,
            corpus: corpus.iter().map(|c| c.name.clone()).collect(),
            test: test.iter().map(|c| c.name.clone()).collect(),
            joints: test
                .first()
                .map(|c| c.skeleton.joints().iter().map(|j| j.name.clone()).collect())
                .unwrap_or_default(),
        },
        results,
        reference,
    })
}

/// Every clip on the corpus's topology and at the protocol's rate.
fn check_clips(corpus: &[Clip], test: &[Clip], protocol: &Protocol) -> Result<()> {
    let first = corpus
        .first()
        .ok_or_else(|| EvalError::Invalid("expected at least one corpus clip".into()))?;
    if test.is_empty() {
        return Err(EvalError::Invalid("expected at least one test clip".into()));
    }
    for clip in corpus.iter().chain(test) {
        if !clip.skeleton.same_topology(&first.skeleton) {
            return Err(EvalError::Invalid(format!(
                "{}: its joints differ from those of {} (expected every clip on one skeleton after reduction)",
                clip.name, first.name
            )));
        }
        if !protocol.same_rate(clip.fps()) {
            return Err(EvalError::Invalid(format!(
                "{}: {} fps, expected {} fps (prepare clips with prepare_clip first)",
                clip.name,
                clip.fps(),
                protocol.fps
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::method::{Interpolation, ZeroVelocity};
    use choreo_motion::inbetween::InbetweenError;
    use choreo_motion::synthetic::walking_clip;

    /// The truth itself as a method: every accuracy metric must be zero.
    struct Oracle(Vec<Clip>);

    impl Inbetween for Oracle {
        fn name(&self) -> &str {
            "oracle"
        }
        fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
            // Find the window by its A frame among the normalised test windows.
            let protocol = Protocol::default();
            let windows = extract_windows(&self.0, &protocol);
            let start = window.start().ok_or(InbetweenError::NoStart)?;
            let found = windows
                .iter()
                .find(|w| w.frames[protocol.context - 1] == *start)
                .ok_or_else(|| InbetweenError::Method("not a test window".into()))?;
            let n = window.transition_frames;
            Ok(found.frames[protocol.context..protocol.context + n].to_vec())
        }
    }

    /// A method that always fails.
    struct Refuses;

    impl Inbetween for Refuses {
        fn name(&self) -> &str {
            "refuses"
        }
        fn inbetween(&self, _: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
            Err(InbetweenError::Method("refused".into()))
        }
    }

    #[test]
    fn truth_scores_zero_and_baselines_rank_as_on_lafan1() {
        let corpus = vec![walking_clip(200, 0.0), walking_clip(200, 2.0)];
        let test = vec![walking_clip(190, -1.0)];
        let protocol = Protocol::default();
        let oracle = Oracle(test.clone());
        let methods: [&dyn Inbetween; 4] = [&ZeroVelocity, &Interpolation, &oracle, &Refuses];
        let report = evaluate(&methods, &corpus, &test, &protocol).unwrap();
        assert_eq!(report.protocol.windows, 4); // starts 0, 40, 80, 120
        assert_eq!(report.results.len(), 12);
        for n in [5, 15, 30] {
            let row = |name: &str| {
                report
                    .results
                    .iter()
                    .find(|r| r.method == name && r.length == n)
                    .unwrap()
            };
            let (zero, interp, oracle, refuses) =
                (row("zero"), row("interp"), row("oracle"), row("refuses"));
            assert_eq!(oracle.success, 1.0);
            assert!(
                oracle.l2q.unwrap() < 1e-9
                    && oracle.l2p.unwrap() < 1e-9
                    && oracle.npss.unwrap() < 1e-9
            );
            // The figure walks on: holding A falls behind, the linear root keeps up
            // (at 15 frames, half the stride's period, the limbs' error dominates).
            if n != 15 {
                assert!(zero.l2p.unwrap() > interp.l2p.unwrap(), "n = {n}");
            }
            // Holding A jumps to B at the end; the truth moves as the corpus does.
            assert!(zero.end_jump_ratio.unwrap() > interp.end_jump_ratio.unwrap());
            assert_eq!(refuses.success, 0.0);
            assert!(refuses.l2p.is_none());
            assert!(zero.ms_per_transition >= 0.0);
        }
        // The truth's own plausibility is reported beside the methods.
        let truth = &report.reference[0];
        assert_eq!(truth.range_violations, Some(0.0));
    }

    #[test]
    fn npss_by_joint_names_every_joint_and_averages_to_the_npss() {
        let corpus = vec![walking_clip(200, 0.0), walking_clip(200, 2.0)];
        let test = vec![walking_clip(190, -1.0)];
        let methods: [&dyn Inbetween; 3] = [&ZeroVelocity, &Interpolation, &Refuses];
        let report = evaluate(&methods, &corpus, &test, &Protocol::default()).unwrap();
        let joints = test[0].skeleton.len();
        assert_eq!(report.protocol.joints.len(), joints);
        assert_eq!(report.protocol.joints[0], test[0].skeleton.joints()[0].name);
        for r in report.results.iter().filter(|r| r.method != "refuses") {
            assert_eq!(
                r.npss_by_joint.len(),
                joints,
                "{} n = {}",
                r.method,
                r.length
            );
            let mean = r.npss_by_joint.iter().sum::<f64>() / joints as f64;
            let npss = r.npss.unwrap();
            // Every window weighs the same too: the NPSS is the windows' mean.
            assert_eq!(r.windows.len(), report.protocol.windows);
            let by_window = r.windows.iter().map(|w| w.npss).sum::<f64>() / r.windows.len() as f64;
            assert!(
                (by_window - npss).abs() < 1e-9 * npss.max(1e-12),
                "{by_window} vs {npss}"
            );
            let l2p = r.windows.iter().map(|w| w.l2p).sum::<f64>() / r.windows.len() as f64;
            assert!((l2p - r.l2p.unwrap()).abs() < 1e-9, "{l2p}");
            let l2q = r.windows.iter().map(|w| w.l2q).sum::<f64>() / r.windows.len() as f64;
            assert!((l2q - r.l2q.unwrap()).abs() < 1e-9, "{l2q}");
            let skate = r.windows.iter().map(|w| w.foot_skate.unwrap()).sum::<f64>()
                / r.windows.len() as f64;
            assert!((skate - r.foot_skate.unwrap()).abs() < 1e-9, "{skate}");
            assert!(r.windows.iter().all(|w| w.clip == test[0].name));
            assert!(npss > 0.0);
            assert!(
                (mean - npss).abs() < 1e-9 * npss.max(1e-12),
                "{mean} vs {npss}"
            );
            // Not one joint's value repeated: the limbs move, the breakdown tells them apart.
            let (low, high) = r
                .npss_by_joint
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
            assert!(high > low, "{} n = {}", r.method, r.length);
        }
        // A method that never succeeded has no breakdown, and the table leaves it out.
        assert!(report
            .results
            .iter()
            .filter(|r| r.method == "refuses")
            .all(|r| r.npss_by_joint.is_empty()));
        let table = report.npss_by_joint_markdown();
        assert!(!table.contains("refuses"), "{table}");
        assert!(table.contains("| (mean: the NPSS) |"), "{table}");
    }

    #[test]
    fn mismatched_clips_are_refused() {
        let corpus = vec![walking_clip(200, 0.0)];
        let mut slow = walking_clip(200, 0.0);
        slow.frame_time = 1.0 / 120.0;
        slow.name = "slow".into();
        let methods: [&dyn Inbetween; 1] = [&ZeroVelocity];
        let error = evaluate(&methods, &corpus, &[slow], &Protocol::default())
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("slow: 120 fps, expected 30 fps"),
            "{error}"
        );
        let short = vec![walking_clip(50, 0.0)];
        let error = evaluate(&methods, &corpus, &short, &Protocol::default())
            .unwrap_err()
            .to_string();
        assert!(error.contains("no test clip is long enough"), "{error}");
    }
}
