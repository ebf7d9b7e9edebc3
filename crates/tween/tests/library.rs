//! Behaviour of learning, search and tweening on synthetic clips.

use choreo_motion::synthetic::dance_clip;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::model::Model;
use choreo_tween::TweenError;
use choreo_tween::{TweenOptions, TweenRequest, Tweener};
use std::path::Path;

fn corpus() -> Vec<choreo_motion::Clip> {
    (0..4).map(|v| dance_clip(v, 600, 60.0)).collect()
}

fn model() -> Model {
    learn(&corpus(), &LearnOptions::default()).unwrap()
}

#[test]
fn learned_graphs_have_states_self_loops_and_tables() {
    let model = model();
    assert_eq!(model.joints.len(), 22);
    for joint in &model.joints {
        assert!(joint.states.len() > 1, "{}", joint.name);
        for (from, edges) in joint.edges.iter().enumerate() {
            assert!(edges.iter().any(|e| e.to as usize == from), "self-loop");
            assert!(edges.iter().all(|e| e.cost > 0.0 && e.cost.is_finite()));
        }
        // A representative is the mean of its cell's rotations, so it lies in its cell.
        let cell = model.cell_degrees.to_radians();
        for state in &joint.states {
            let c = state.coordinates / cell;
            let inside = (0..3).all(|i| (c[i].floor() as i32 - state.cell[i]).abs() <= 1);
            assert!(inside, "{:?} vs {:?}", c, state.cell);
        }
    }
    for (child, table) in model.network.iter().enumerate() {
        assert_eq!(table.is_some(), child != 0);
    }
    let prior = model.duration;
    assert!(prior.slope > 0.0, "farther postures take longer: {prior:?}");
}

#[test]
fn model_round_trips_and_refuses_other_versions_and_truncation() {
    let model = model();
    let json = model.to_json().unwrap();
    let back = Model::from_json(&json, Path::new("m.json")).unwrap();
    assert_eq!(back.joints[3].states.len(), model.joints[3].states.len());
    let other = json.replacen("\"format_version\":1", "\"format_version\":7", 1);
    assert!(matches!(
        Model::from_json(&other, Path::new("m.json")),
        Err(TweenError::Version {
            found: 7,
            expected: 1,
            ..
        })
    ));
    let truncated = &json[..json.len() / 2];
    assert!(matches!(
        Model::from_json(truncated, Path::new("m.json")),
        Err(TweenError::Truncated { .. })
    ));
    let error =
        Model::from_json("{\"format_version\":1,\"skeleton\":3}", Path::new("m.json")).unwrap_err();
    assert!(error.to_string().starts_with("m.json:1:"), "{error}");
}

#[test]
fn a_motion_graph_file_is_refused_as_a_per_joint_model_by_name() {
    let takes: Vec<_> = (0..2).map(|v| dance_clip(v, 120, 30.0)).collect();
    let graph = MotionGraph::learn(&takes, &GraphOptions::default()).unwrap();
    let error = Model::from_json(&graph.to_json().unwrap(), Path::new("g.json")).unwrap_err();
    assert!(matches!(error, TweenError::ModelKind { .. }), "{error}");
    assert!(
        error.to_string().starts_with("g.json: a motion graph")
            && error.to_string().contains("--method hermite"),
        "{error}"
    );
}

#[test]
fn joint_search_sma_matches_the_optimum_and_respects_a_tight_limit() {
    let tweener = Tweener::new(model(), TweenOptions::default());
    let joints = tweener.model.joints.len();
    let clip = dance_clip(9, 200, 60.0);
    for (joint, frames) in [(8, (10, 150)), (15, (40, 60)), (0, (150, 10))] {
        let start = tweener.state_of(joint, clip.poses[frames.0].rotations[joint]);
        let goal = tweener.state_of(joint, clip.poses[frames.1].rotations[joint]);
        let problem = tweener.joint_problem(joint, start, goal, 12, &vec![None; joints]);
        let optimum = problem.optimum();
        let generous =
            choreo_tween::search::sma_star(&problem, (start as u32, 0), 1_000_000).unwrap();
        let plain = choreo_tween::search::astar(&problem, (start as u32, 0)).unwrap();
        assert!(
            (generous.cost - optimum).abs() < 1e-6,
            "{} vs {optimum}",
            generous.cost
        );
        assert!((plain.cost - optimum).abs() < 1e-6);
        let limit = 40;
        let tight = choreo_tween::search::sma_star(&problem, (start as u32, 0), limit).unwrap();
        assert!(tight.peak_nodes <= limit);
        assert_eq!(tight.path.len(), 13);
        assert_eq!(tight.path[0].0 as usize, start);
        assert_eq!(tight.path[12].0 as usize, goal);
        assert!(tight.cost >= optimum - 1e-9);
    }
}

fn request<'a>(
    tweener: &'a Tweener,
    clip_a: &'a choreo_motion::Clip,
    a: usize,
    b: &'a choreo_motion::Pose,
    frames: Option<usize>,
) -> TweenRequest<'a> {
    TweenRequest {
        skeleton: &tweener.model.skeleton,
        frame_time: clip_a.frame_time,
        context: choreo_tween::context_before(&clip_a.poses, a),
        target: b,
        frames,
        sample_seed: None,
    }
}

#[test]
fn tweens_end_exactly_at_a_and_b_and_stay_in_range_both_ways() {
    let tweener = Tweener::new(model(), TweenOptions::default());
    let one = dance_clip(11, 300, 60.0);
    let two = dance_clip(12, 300, 60.0);
    for (x, y, a, b) in [(&one, &two, 50, 200), (&two, &one, 200, 50)] {
        for frames in [Some(5), Some(30), None] {
            let tween = tweener
                .tween(&request(&tweener, x, a, &y.poses[b], frames))
                .unwrap();
            if let Some(n) = frames {
                assert_eq!(tween.poses.len(), n + 2);
            }
            assert_eq!(tween.poses[0], x.poses[a]);
            assert_eq!(tween.poses.last().unwrap(), &y.poses[b]);
            for pose in &tween.poses {
                assert!(pose.is_finite());
                assert!(tweener.within_range(pose, &x.poses[a], &y.poses[b], 1e-9));
            }
            for path in &tween.paths {
                assert_eq!(path.states.len(), tween.steps + 1);
            }
        }
    }
}

#[test]
fn sampling_is_seeded_and_varies() {
    let tweener = Tweener::new(model(), TweenOptions::default());
    let clip = dance_clip(13, 300, 60.0);
    let mut req = request(&tweener, &clip, 30, &clip.poses[120], Some(40));
    req.sample_seed = Some(5);
    let first = tweener.tween(&req).unwrap();
    let again = tweener.tween(&req).unwrap();
    assert_eq!(first.poses, again.poses);
    req.sample_seed = Some(6);
    let other = tweener.tween(&req).unwrap();
    let differs = first
        .paths
        .iter()
        .zip(&other.paths)
        .any(|(a, b)| a.states != b.states);
    assert!(differs);
    assert_ne!(
        first.poses, other.poses,
        "a different draw moves differently"
    );
}

#[test]
fn the_poses_alone_are_the_tweens_frames_with_or_without_the_search() {
    let tweener = Tweener::new(model(), TweenOptions::default());
    let take = dance_clip(9, 300, 60.0);
    for (a, b, frames) in [(40, 100, Some(30)), (120, 140, Some(5)), (10, 250, None)] {
        for sample_seed in [None, Some(3)] {
            let request = TweenRequest {
                sample_seed,
                ..TweenRequest::from_frame(&take, a, &take.poses[b], frames)
            };
            assert_eq!(
                tweener.poses(&request).unwrap(),
                tweener.tween(&request).unwrap().poses
            );
        }
    }
}
