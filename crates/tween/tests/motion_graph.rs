//! The motion-graph tween on real motion: never behind interpolation on L2Q, L2P and
//! NPSS on the public CMU split of `docs/evaluation.md` at n = 5, 15 and 30, skating at
//! most 1.2 times the real motion's, joint-range violations and end jumps no higher than
//! the real motion's; A and B kept exactly, reversed movement and a 5 Hz
//! corpus always tween, and the output depends on the corpus.

mod common;

use choreo_eval::{evaluate, prepare_clip, Interpolation, Protocol};
use choreo_motion::inbetween::Inbetween;
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::quat::log_map;
use choreo_motion::synthetic::dance_clip;
use choreo_motion::{largest_step, require_mocap, Clip};
use choreo_tween::corpus::Tweening;
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::{mean_around, GraphTweenOptions, GraphTweener, TweenRequest};
use glam::DVec3;

fn takes(dir: &std::path::Path, numbers: std::ops::RangeInclusive<u32>, fps: f64) -> Vec<Clip> {
    let options = LoadOptions {
        asf: None,
        amc_fps: fps,
        up: Default::default(),
    };
    let protocol = Protocol::default();
    numbers
        .map(|n| {
            let path = dir.join(format!("cmu-ballet/05_{n:02}.amc"));
            prepare_clip(&load_clip(&path, &options).unwrap(), &protocol).unwrap()
        })
        .collect()
}

/// The default method's tweener on the motion graph of `corpus`.
fn default_tweener(corpus: &[Clip]) -> GraphTweener {
    GraphTweener::new(
        MotionGraph::learn(corpus, &GraphOptions::default()).unwrap(),
        GraphTweenOptions::default(),
    )
}

#[test]
fn beats_interpolation_on_the_cmu_split_and_is_as_plausible_as_real_motion() {
    let dir = require_mocap!();
    let corpus = takes(&dir, 2..=10, 120.0);
    let test = takes(&dir, 11..=14, 120.0);
    let method = default_tweener(&corpus);
    let protocol = Protocol::default();
    let methods: [&dyn Inbetween; 2] = [&Interpolation, &method];
    let report = evaluate(&methods, &corpus, &test, &protocol).unwrap();
    for n in [5, 15, 30] {
        let interp = report.result("interp", n).unwrap();
        let ours = report.result("motion-graph", n).unwrap();
        let truth = report.reference.iter().find(|t| t.length == n).unwrap();
        assert_eq!(ours.success, 1.0);
        let at_most = |what: &str, ours: Option<f64>, limit: Option<f64>| {
            assert!(
                ours.unwrap() <= limit.unwrap(),
                "n = {n}: {what} {ours:?} above {limit:?}"
            );
        };
        at_most("L2Q", ours.l2q, interp.l2q);
        at_most("L2P", ours.l2p, interp.l2p);
        at_most("NPSS", ours.npss, interp.npss);
        at_most(
            "foot skate (1.2 x the truth's)",
            ours.foot_skate,
            truth.foot_skate.map(|t| 1.2 * t),
        );
        at_most(
            "range violations (the truth's)",
            ours.range_violations,
            truth.range_violations,
        );
        at_most(
            "end jump (the truth's)",
            ours.end_jump_ratio,
            truth.end_jump_ratio,
        );
    }
}

fn check_pairs(tweener: &GraphTweener, takes: &[Clip], frames: Option<usize>) {
    for (x, from) in takes.iter().enumerate() {
        for (y, to) in takes.iter().enumerate() {
            if x == y {
                continue;
            }
            for (a, b) in [(from.frames() / 3, to.frames() / 2), (from.frames() - 1, 0)] {
                let context = choreo_tween::context_before(&from.poses, a);
                let tween = tweener
                    .tween(&TweenRequest {
                        skeleton: &from.skeleton,
                        frame_time: from.frame_time,
                        context,
                        target: &to.poses[b],
                        frames,
                        sample_seed: None,
                    })
                    .unwrap_or_else(|e| panic!("{} -> {}: {e}", from.name, to.name));
                assert_eq!(tween.poses[0], from.poses[a]);
                assert_eq!(*tween.poses.last().unwrap(), to.poses[b]);
                assert!(tween.poses.iter().all(|p| p.is_finite()));
                if let Some(n) = frames {
                    assert_eq!(tween.poses.len(), n + 2);
                }
            }
        }
    }
}

#[test]
fn reversed_movement_and_a_5_hz_corpus_always_tween() {
    let dir = require_mocap!();
    let corpus = takes(&dir, 2..=6, 120.0);
    let tweener = default_tweener(&corpus);
    // Each take played backwards: motion the directed graph never saw.
    let reversed: Vec<Clip> = corpus
        .iter()
        .map(|c| Clip {
            poses: c.poses.iter().rev().cloned().collect(),
            ..c.clone()
        })
        .collect();
    check_pairs(&tweener, &reversed, Some(20));
    // A 5 Hz corpus (AMC read at 5 fps, resampled to 30): pairs across takes.
    let slow = takes(&dir, 2..=5, 5.0);
    let slow_tweener = default_tweener(&slow);
    check_pairs(&slow_tweener, &slow, Some(12));
    check_pairs(&slow_tweener, &slow, None);
}

/// The default method's free length (no frame count asked) on held-out takes: 100 pairs
/// 3-15 frames apart (30 fps) in the CMU test takes, the graph learned from the
/// training takes. The rule before (the least-cost path among 0.3-2 s, so never under
/// 0.3 s) gave a median tween duration over the real one of 2.25 and a 90th percentile
/// of 7.5 here; the duration prior read with the context's speed, and the spin carried
/// on, 1.00 and 1.86.
#[test]
fn free_length_tweens_take_about_as_long_as_the_real_motion() {
    let dir = require_mocap!();
    let tweener = default_tweener(&takes(&dir, 2..=10, 120.0));
    let test = takes(&dir, 11..=14, 120.0);
    let ratios = common::detour_ratios(&test, |request| tweener.tween(request).unwrap().poses);
    let (median, p90) = (ratios[50], ratios[90]);
    println!("free length / real duration: median {median:.2}, 90th percentile {p90:.2}");
    assert!((0.85..=1.1).contains(&median), "median ratio {median}");
    assert!(p90 < 2.5, "no long detours: {ratios:?}");
}

/// How far the root turns about the vertical over `poses`, frame by frame (radians).
fn heading_turn(poses: &[choreo_motion::Pose]) -> f64 {
    let heading = |p: &choreo_motion::Pose| {
        let forward = p.rotations[0] * DVec3::Z;
        forward.x.atan2(forward.z)
    };
    poses
        .windows(2)
        .map(|w| {
            let d = heading(&w[1]) - heading(&w[0]);
            (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        })
        .sum()
}

/// A free-length tween from inside a pirouette to a later frame of it keeps spinning
/// with the dancer (05_11 from 1.63 s to 2.17 s turns 312 degrees on), where the
/// shortest way to B's heading is 48 degrees back: without the free length's turn term
/// the tween took 0.3 s and turned back; with the speed read over one frame at 120 fps
/// (capture noise), 15 frames and back.
#[test]
fn a_free_length_tween_into_a_spin_keeps_spinning() {
    let dir = require_mocap!();
    let tweener = default_tweener(&takes(&dir, 2..=10, 120.0));
    // At the harness's 30 fps and at the take's own 120 fps (the graph's 30 fps).
    let at_120 = choreo_motion::reduce::reduce_to_main_joints(
        &load_clip(
            &dir.join("cmu-ballet/05_11.amc"),
            &LoadOptions {
                asf: None,
                amc_fps: 120.0,
                up: Default::default(),
            },
        )
        .unwrap(),
    )
    .unwrap();
    for take in [&takes(&dir, 11..=11, 120.0)[0], &at_120] {
        let (a, b) = (
            (1.63 / take.frame_time).round() as usize,
            (2.17 / take.frame_time).round() as usize,
        );
        let truth = heading_turn(&take.poses[a..=b]);
        let tween = tweener
            .tween(&TweenRequest::from_frame(take, a, &take.poses[b], None))
            .unwrap();
        let turned = heading_turn(&tween.poses);
        println!(
            "{} frames at {:.0} fps (truth {}), turned {:.0} degrees (truth {:.0})",
            tween.poses.len() - 2,
            take.fps(),
            b - a - 1,
            turned.to_degrees(),
            truth.to_degrees()
        );
        assert!(truth.to_degrees() < -270.0, "the take spins: {truth}");
        assert!(
            (turned - truth).abs() < 45f64.to_radians(),
            "turned {turned} rad where the dancer turns {truth}"
        );
    }
}

/// A 30-frame tween from the take's frame 9 (after 9 frames of context) to its frame 60.
fn thirty_frames_into(take: &Clip) -> TweenRequest<'_> {
    TweenRequest::from_frame(take, 9, &take.poses[60], Some(30))
}

#[test]
fn the_output_changes_when_the_corpus_does() {
    let take = dance_clip(9, 120, 30.0);
    let request = thirty_frames_into(&take);
    let tween_with = |variants: std::ops::Range<u64>| {
        let corpus: Vec<Clip> = variants.map(|v| dance_clip(v, 300, 30.0)).collect();
        GraphTweener::new(
            MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap(),
            GraphTweenOptions::default(),
        )
        .tween(&request)
        .unwrap()
    };
    let one = tween_with(0..3);
    let other = tween_with(3..6);
    assert_eq!(one.poses.len(), 32);
    let differs = one.poses[1..31]
        .iter()
        .zip(&other.poses[1..31])
        .any(|(p, q)| {
            p.rotations
                .iter()
                .zip(&q.rotations)
                .any(|(a, b)| a.angle_between(*b) > 1e-3)
        });
    assert!(differs, "two corpora gave the same tween");
    assert!(
        one.borrowed
            .iter()
            .all(|b| b.clip.starts_with("synthetic-")),
        "{:?}",
        one.borrowed
    );
}

/// Tweeners of one synthetic corpus with the upper body's profile learned (the default)
/// and fixed, and the corpus's p99 of per-frame change.
fn learned_and_fixed_upper_body() -> (GraphTweener, GraphTweener, f64) {
    let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
    let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
    let limit = graph.frame_change_p99;
    let fixed = GraphTweenOptions {
        learned_upper_body_profile: false,
        ..GraphTweenOptions::default()
    };
    (
        GraphTweener::new(graph.clone(), GraphTweenOptions::default()),
        GraphTweener::new(graph, fixed),
        limit,
    )
}

#[test]
fn the_upper_body_profile_shapes_short_tweens_and_fades_out_by_one_second() {
    let (with, without, _) = learned_and_fixed_upper_body();
    let take = dance_clip(9, 120, 30.0);
    let both = |frames: usize| {
        let request = TweenRequest {
            frames: Some(frames),
            target: &take.poses[10 + frames],
            ..thirty_frames_into(&take)
        };
        (
            with.tween(&request).unwrap().poses,
            without.tween(&request).unwrap().poses,
        )
    };
    let largest_difference = |frames: usize| {
        let (a, b) = both(frames);
        a.iter()
            .zip(&b)
            .flat_map(|(p, q)| p.rotations.iter().zip(&q.rotations))
            .map(|(x, y)| x.angle_between(*y))
            .fold(0.0, f64::max)
    };
    // 9 frames: 0.33 s, the learned profile in full; 30 frames: 1.03 s, faded out.
    assert!(largest_difference(9) > 1e-3, "the profile changed nothing");
    assert!(largest_difference(20) > 1e-3, "0.7 s: partly faded");
    let (a, b) = both(30);
    assert!(a == b, "past 1 s the fixed shape");
}

#[test]
fn smoothing_is_never_rougher_than_with_the_fixed_upper_body_profile() {
    let (learned, fixed, limit) = learned_and_fixed_upper_body();
    // Jarring windows: A and B from different takes.
    let (take, other) = (dance_clip(8, 200, 30.0), dance_clip(9, 200, 30.0));
    let mut fixed_chosen = 0;
    for (start, frames) in [
        (10, 2),
        (40, 3),
        (70, 4),
        (100, 6),
        (110, 3),
        (130, 8),
        (160, 3),
    ] {
        let request =
            TweenRequest::from_frame(&take, start - 1, &other.poses[start + 35], Some(frames));
        let gentle = learned.tween_gentle(&request, limit).unwrap().poses;
        let with_fixed = fixed.tween_gentle(&request, limit).unwrap().poses;
        let step = largest_step(&gentle);
        assert!(
            step <= largest_step(&with_fixed) + 1e-12,
            "window at {start}: {step} against {} with the fixed profile",
            largest_step(&with_fixed)
        );
        assert!(step <= largest_step(&learned.tween(&request).unwrap().poses) + 1e-12);
        fixed_chosen += usize::from(gentle == with_fixed);
    }
    assert!(fixed_chosen > 0, "no window needed the fixed profile");
}

#[test]
fn every_joint_stays_in_the_corpus_range_widened_to_a_and_b_after_the_foot_ik() {
    let dir = require_mocap!();
    let corpus = takes(&dir, 2..=10, 120.0);
    let test = takes(&dir, 11..=14, 120.0);
    let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
    let (lower, upper) = (graph.range_min.clone(), graph.range_max.clone());
    let tweener = GraphTweener::new(graph, GraphTweenOptions::default());
    let mut planted = 0;
    for take in &test {
        // 30 frames at the graph's own 30 fps: the output is the solved frames.
        for a in (20..take.frames() - 40).step_by(40) {
            let (pa, pb) = (&take.poses[a], &take.poses[a + 31]);
            let tween = tweener
                .tween(&TweenRequest::from_frame(take, a, pb, Some(30)))
                .unwrap();
            planted += tween.poses.len();
            for pose in &tween.poses {
                for j in 1..pose.rotations.len() {
                    let (va, vb) = (log_map(pa.rotations[j]), log_map(pb.rotations[j]));
                    let lo = lower[j].min(va).min(vb) - DVec3::splat(1e-6);
                    let hi = upper[j].max(va).max(vb) + DVec3::splat(1e-6);
                    let v = log_map(pose.rotations[j]);
                    assert!(
                        v.cmpge(lo).all() && v.cmple(hi).all(),
                        "{} frame {a}, joint {j}: {v} outside {lo}..{hi}",
                        take.name
                    );
                }
            }
        }
    }
    assert!(planted > 300, "{planted} frames judged");
}

#[test]
fn the_mean_of_identical_motions_is_that_motion() {
    let take = dance_clip(4, 40, 30.0);
    let base: Vec<_> = take.poses[..20].to_vec();
    let motion: Vec<_> = take.poses[10..30].to_vec();
    let mean = mean_around(
        &base,
        &[motion.clone(), motion.clone(), motion.clone()],
        &[0.2, 0.3, 0.5],
    );
    for (m, p) in mean.iter().zip(&motion) {
        assert!((m.root_position - p.root_position).length() < 1e-9);
        for (a, b) in m.rotations.iter().zip(&p.rotations) {
            assert!(a.angle_between(*b) < 1e-6, "{a} vs {b}");
        }
    }
}

/// The paths a mean averages, its weights, and the single path it reduces to.
#[test]
fn a_mean_of_the_best_paths_lists_each_and_reduces_to_the_best_when_it_weighs_all() {
    let corpus: Vec<Clip> = (0..3).map(|v| dance_clip(v, 300, 30.0)).collect();
    let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
    let take = dance_clip(9, 120, 30.0);
    let request = thirty_frames_into(&take);
    let tween = |mean_paths: usize, mean_temperature: f64| {
        GraphTweener::new(
            graph.clone(),
            GraphTweenOptions {
                mean_paths,
                mean_temperature,
                ..GraphTweenOptions::default()
            },
        )
        .tween(&request)
        .unwrap()
    };
    let single = tween(1, 1.0);
    assert!(single.averaged.is_empty());
    // Every weight on the best path: the single-path tween.
    let sharp = tween(8, 1e-9);
    assert!(sharp.averaged.len() > 1);
    assert!((sharp.averaged[0].weight - 1.0).abs() < 1e-12);
    assert_eq!(sharp.path, single.path);
    let largest_difference = sharp
        .poses
        .iter()
        .zip(&single.poses)
        .flat_map(|(p, q)| p.rotations.iter().zip(&q.rotations))
        .map(|(a, b)| a.angle_between(*b))
        .fold(0.0, f64::max);
    assert!(largest_difference < 1e-6, "{largest_difference}");
    // Weighted alike: a different tween, A and B kept, every path's runs listed.
    let flat = tween(8, f64::INFINITY);
    assert_eq!(flat.averaged.len(), sharp.averaged.len());
    let total: f64 = flat.averaged.iter().map(|p| p.weight).sum();
    assert!((total - 1.0).abs() < 1e-12);
    assert!(flat
        .averaged
        .iter()
        .all(|p| (p.weight - flat.averaged[0].weight).abs() < 1e-12 && !p.borrowed.is_empty()));
    assert_eq!(flat.averaged[0].borrowed, flat.borrowed);
    assert_eq!(flat.poses[0], request.context[9]);
    assert_eq!(flat.poses[31], *request.target);
    let moved = flat
        .poses
        .iter()
        .zip(&single.poses)
        .flat_map(|(p, q)| p.rotations.iter().zip(&q.rotations))
        .any(|(a, b)| a.angle_between(*b) > 1e-3);
    assert!(moved, "the mean of 8 paths is the best path");
    // `--explain` lists every averaged path's borrowed runs.
    let tweening = Tweening::Graph(Box::new(GraphTweener::new(
        graph.clone(),
        GraphTweenOptions::mean_of_paths(),
    )));
    let (_, explained) = tweening.tween_explained(&request).unwrap();
    assert!(explained.contains("the mean of the "), "{explained}");
    for path in 1..=flat.averaged.len() {
        let header = format!("path {path} (weight ");
        let runs = explained.split(&header).nth(1).unwrap_or_default();
        assert!(
            runs.lines()
                .nth(1)
                .is_some_and(|l| l.contains("borrow synthetic-")),
            "{explained}"
        );
    }
    // Sampling still draws one path.
    let sampled = GraphTweener::new(
        graph.clone(),
        GraphTweenOptions {
            mean_paths: 8,
            ..GraphTweenOptions::default()
        },
    )
    .tween(&TweenRequest {
        sample_seed: Some(7),
        ..request
    })
    .unwrap();
    assert!(sampled.averaged.is_empty());
}

/// The largest single-frame turn (radians) of an ankle or a toe's global rotation over
/// `poses`.
fn largest_foot_step(clip: &Clip, poses: &[choreo_motion::Pose]) -> f64 {
    let feet: Vec<usize> = ["l_ankle", "r_ankle", "l_toe", "r_toe"]
        .iter()
        .filter_map(|name| clip.skeleton.index_of(name))
        .collect();
    let world: Vec<_> = poses
        .iter()
        .map(|pose| choreo_motion::forward_kinematics(&clip.skeleton, pose))
        .collect();
    world
        .windows(2)
        .flat_map(|pair| {
            feet.iter().map(move |&j| {
                choreo_motion::quat::angle_between(pair[0][j].rotation, pair[1][j].rotation)
            })
        })
        .fold(0.0, f64::max)
}

/// Bandai Namco's walks of every style but `normal` as the corpus and its `normal`
/// walks as the test, 30 frames from every 20th: where the dancer walks, a held foot
/// turns with the path's foot instead of being held flat until it lets go into the
/// path's toe-off (the outside check's toes turned up to 58 degrees in a frame).
#[test]
fn a_walking_tweens_held_feet_roll_with_the_path_instead_of_snapping_at_toe_off() {
    let dir = require_mocap!();
    let data = dir.join("bandai-namco-1/data");
    let protocol = Protocol::default();
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    let mut walks: Vec<std::path::PathBuf> = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            name.starts_with("dataset-1_walk") && name.ends_with(".bvh")
        })
        .collect();
    walks.sort();
    let (test, corpus): (Vec<_>, Vec<_>) = walks
        .iter()
        .partition(|p| p.to_string_lossy().contains("_normal_"));
    let load = |paths: Vec<&std::path::PathBuf>| -> Vec<Clip> {
        paths
            .into_iter()
            .map(|p| prepare_clip(&load_clip(p, &options).unwrap(), &protocol).unwrap())
            .collect()
    };
    let (test, corpus) = (load(test), load(corpus));
    assert!(
        test.len() >= 3 && corpus.len() >= 50,
        "{} {}",
        test.len(),
        corpus.len()
    );
    let turning = default_tweener(&corpus);
    let flat = GraphTweenOptions {
        foot_turns_where_travelling: false,
        ..GraphTweenOptions::default()
    };
    let (mut turning_steps, mut flat_steps) = (Vec::new(), Vec::new());
    for take in &test {
        for start in (10..take.frames().saturating_sub(32)).step_by(20) {
            let request = TweenRequest {
                skeleton: &take.skeleton,
                frame_time: take.frame_time,
                context: &take.poses[start - 10..start],
                target: &take.poses[start + 30],
                frames: Some(30),
                sample_seed: None,
            };
            turning_steps.push(largest_foot_step(
                take,
                &turning.tween(&request).unwrap().poses,
            ));
            flat_steps.push(largest_foot_step(
                take,
                &turning.tween_with(&request, &flat).unwrap().poses,
            ));
        }
    }
    let degrees = |steps: &[f64]| {
        let mut sorted = steps.to_vec();
        sorted.sort_by(f64::total_cmp);
        (
            sorted[sorted.len() / 2].to_degrees(),
            sorted[sorted.len() - 1].to_degrees(),
        )
    };
    let (turning, flat) = (degrees(&turning_steps), degrees(&flat_steps));
    eprintln!(
        "{} windows: median and largest foot step, turning {turning:?}, flat {flat:?}",
        turning_steps.len()
    );
    assert!(
        turning.1 < flat.1 && turning.0 <= flat.0,
        "turning {turning:?}, flat {flat:?}"
    );
}
