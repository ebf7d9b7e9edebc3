use super::feet::{contact_blend, foot_points, step_limited, HoldStrength};
use super::free_length::least_scored;
use super::turns::agreement;
use super::*;
use crate::graph::GraphOptions;
use choreo_motion::synthetic::{skeleton, walking_clip};
use rand::Rng;
use std::f64::consts::PI;

#[test]
fn the_bounded_free_length_chooses_as_scoring_every_length_does_with_fewer_scores() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut scored, mut candidates_seen) = (0usize, 0usize);
    for _ in 0..500 {
        let count = rng.gen_range(1..40);
        // Quarter units, so that equal scores and equal bounds happen.
        let quarter = |rng: &mut ChaCha8Rng, most: u32| rng.gen_range(0..=most) as f64 / 4.0;
        let candidates: Vec<(f64, usize)> =
            (0..count).map(|k| (quarter(&mut rng, 20), 5 + k)).collect();
        let extra: Vec<f64> = (0..count).map(|_| quarter(&mut rng, 8)).collect();
        let total = |bound: f64, steps: usize| bound + extra[steps - 5];
        let every = candidates
            .iter()
            .map(|&(bound, steps)| (total(bound, steps), steps))
            .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))
            .unwrap()
            .1;
        let chosen = least_scored(candidates, |bound, steps| {
            scored += 1;
            total(bound, steps)
        });
        assert_eq!(chosen, every);
        candidates_seen += count;
    }
    assert!(
        scored * 2 < candidates_seen,
        "{scored} of {candidates_seen} scored"
    );
    assert_eq!(least_scored(Vec::new(), |_, _| 0.0), 0);
}

/// A leg raised onto its toe (the root 10 cm up, the ankle above its floor) that
/// slides 1 cm a frame and turns the foot 0.05 rad a frame about the vertical, held
/// by a contact over frames 5..=15 of 21: the held joint's positions and the foot's
/// global rotations over the contact's full-weight frames.
fn held_on_toe(toe_pivot: bool) -> (Vec<DVec3>, Vec<DVec3>, Vec<DQuat>) {
    let (tweener, _) = synthetic_tweener();
    let skeleton = skeleton();
    let joint = |name: &str| skeleton.index_of(name).unwrap();
    let (hip, knee, ankle, toe) = (
        joint("l_hip"),
        joint("l_knee"),
        joint("l_ankle"),
        joint("l_toe"),
    );
    let mut motion: Vec<Pose> = (0..21)
        .map(|f| {
            let mut pose = Pose::rest(&skeleton);
            pose.root_position += DVec3::new(f as f64, 10.0, 0.0);
            // The knee bent, so that the leg can reach the held toe.
            pose.rotations[hip] = DQuat::from_rotation_x(-0.3);
            pose.rotations[knee] = DQuat::from_rotation_x(0.6);
            pose.rotations[ankle] = DQuat::from_rotation_y(0.05 * f as f64);
            pose
        })
        .collect();
    let floor = tweener.floors[0].0;
    let contact_height = tweener.graph.options.contact_height * tweener.graph.body_height;
    for pose in &motion {
        let ankle_height = forward_kinematics(&skeleton, pose)[ankle].position.y;
        assert!(
            ankle_height - floor > contact_height,
            "the ankle is off the floor"
        );
    }
    let contacts: Vec<Vec<bool>> = (0..21)
        .map(|f| vec![(5..=15).contains(&f), false])
        .collect();
    let options = GraphTweenOptions {
        toe_pivot,
        hold_reach: f64::INFINITY,
        ..tweener.options.clone()
    };
    let world: Vec<_> = motion
        .iter()
        .map(|p| forward_kinematics(&skeleton, p))
        .collect();
    tweener.hold_feet(
        &mut motion,
        &world,
        &contacts,
        HoldStrength::FULL,
        &Vec::new(),
        &options,
    );
    let world: Vec<_> = motion[8..=12]
        .iter()
        .map(|p| forward_kinematics(&skeleton, p))
        .collect();
    (
        world.iter().map(|w| w[toe].position).collect(),
        world.iter().map(|w| w[ankle].position).collect(),
        world.iter().map(|w| w[ankle].rotation).collect(),
    )
}

#[test]
fn a_contact_on_the_toe_holds_the_toe_and_lets_the_foot_turn() {
    let (toes, _, feet) = held_on_toe(true);
    for t in &toes[1..] {
        assert!(
            t.distance(toes[0]) < 1e-6,
            "the toe stays put: {t} vs {}",
            toes[0]
        );
    }
    // The foot turns about the planted toe as the motion turns it: 0.05 rad a frame.
    for pair in feet.windows(2) {
        assert!((angle_between(pair[0], pair[1]) - 0.05).abs() < 1e-6);
    }
    // Without the pivot the ankle and the foot's orientation are held instead, so
    // the foot does not turn with the motion.
    let (toes, ankles, feet) = held_on_toe(false);
    for (a, f) in ankles.iter().zip(&feet).skip(1) {
        assert!(a.distance(ankles[0]) < 1e-6);
        assert!(angle_between(*f, feet[0]) < 1e-6);
    }
    assert!(
        toes[4].distance(toes[0]) < 1e-6,
        "frozen foot: the toe does not move either"
    );
}

/// A tweener on the synthetic walk, its IK free of the joint ranges, and the walk's
/// first pose.
fn synthetic_tweener() -> (GraphTweener, Pose) {
    let clip = walking_clip(120, 0.0);
    let graph = MotionGraph::learn(
        &[clip.clone(), walking_clip(120, 1.5)],
        &GraphOptions::default(),
    )
    .unwrap();
    let tweener = GraphTweener::new(
        graph,
        GraphTweenOptions {
            ik_within_range: false,
            ..GraphTweenOptions::default()
        },
    );
    (tweener, clip.poses[0].clone())
}

/// The pose with its root moved so that leg `l`'s foot rests on the corpus floor.
fn foot_on_the_floor(tweener: &GraphTweener, pose: &Pose, l: usize) -> Pose {
    let world = forward_kinematics(&tweener.graph.skeleton, pose);
    let points = foot_points(&tweener.legs[l], &world);
    let clearance = SwingClearance::height(&points, &tweener.floors[l]);
    let mut pose = pose.clone();
    pose.root_position.y -= clearance;
    pose
}

#[test]
fn a_foot_sliding_fast_along_the_floor_is_lifted_to_the_corpus_clearance() {
    let (tweener, pose) = synthetic_tweener();
    let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
    let pose = foot_on_the_floor(&tweener, &pose, 0);
    // The whole body slides at `speed` body heights a second over `frames` frames.
    let slide_over = |speed: f64, frames: usize| -> Vec<Pose> {
        let step = speed * bh * tweener.graph.frame_time;
        (0..frames)
            .map(|f| {
                let mut p = pose.clone();
                p.root_position.x += step * f as f64;
                p
            })
            .collect()
    };
    let slide = |speed: f64| slide_over(speed, 21);
    let clearance = |p: &Pose| {
        let world = forward_kinematics(skeleton, p);
        let points = foot_points(&tweener.legs[0], &world);
        SwingClearance::height(&points, &tweener.floors[0])
    };
    let fast = 2.0;
    let wanted = tweener.clearance.median_at(fast) * bh;
    assert!(wanted > 0.02 * bh, "the corpus lifts a fast foot: {wanted}");
    let mut motion = slide(fast);
    tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
    for (f, p) in motion.iter().enumerate().take(15).skip(6) {
        let c = clearance(p);
        assert!((c - wanted).abs() < 0.01 * bh, "frame {f}: {c} vs {wanted}");
    }
    for f in [0, 20] {
        assert_eq!(motion[f], slide(fast)[f], "A and B are kept");
    }
    // A foot slower than the contact speed is planted, not swinging: left alone.
    let slow = 0.5 * tweener.graph.options.contact_speed;
    let mut motion = slide(slow);
    tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
    assert_eq!(motion, slide(slow));
    // A 5-frame transition (7 frames with A and B) lifts its middle frame 0.29 of
    // the way (the 0.15 s ease in and out leaves half of it at the middle, the
    // smoothing takes in the lower frames beside it); no ramp scales it (0.4 of
    // that at 5 frames when the ramp did).
    let mut motion = slide_over(fast, 7);
    tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
    let middle = clearance(&motion[3]) - clearance(&slide_over(fast, 7)[3]);
    assert!(
        (middle / wanted - 0.293).abs() < 0.02,
        "{middle} of {wanted}"
    );
    assert_eq!(motion[0], slide_over(fast, 7)[0], "A is kept");
    assert_eq!(motion[6], slide_over(fast, 7)[6], "B is kept");
}

/// 21 frames of `pose` with the root carried `x(frame)` along x.
fn carried(pose: &Pose, x: impl Fn(usize) -> f64) -> Vec<Pose> {
    (0..21)
        .map(|f| {
            let mut p = pose.clone();
            p.root_position.x += x(f);
            p
        })
        .collect()
}

/// `motion` with the feet held over `contacts` (the ramp's weight 1, no ranges).
fn held_feet(
    tweener: &GraphTweener,
    motion: &[Pose],
    contacts: &[Vec<bool>],
    options: &GraphTweenOptions,
) -> Vec<Pose> {
    let skeleton = &tweener.graph.skeleton;
    let mut held = motion.to_vec();
    let world: Vec<_> = held
        .iter()
        .map(|p| forward_kinematics(skeleton, p))
        .collect();
    tweener.hold_feet(
        &mut held,
        &world,
        contacts,
        HoldStrength::FULL,
        &Vec::new(),
        options,
    );
    held
}

#[test]
fn a_contact_is_held_only_where_the_motion_keeps_the_foot_within_reach() {
    let (tweener, pose) = synthetic_tweener();
    let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
    let ankle = tweener.legs[0].ankle;
    // The body travels 0.03 body heights a frame until frame 10, then stands: a
    // contact over frames 3..=20 (to B) is anchored at B's ankle, 0.21 body heights
    // ahead of frame 3's.
    let travel = 0.03 * bh;
    let motion = carried(&pose, |f| travel * f.min(10) as f64);
    let contacts: Vec<Vec<bool>> = (0..21).map(|f| vec![f >= 3, false]).collect();
    let ankle_x =
        |motion: &[Pose], f: usize| forward_kinematics(skeleton, &motion[f])[ankle].position.x;
    let held = |reach: f64| {
        // (Without the fade from A, which would slow the hurry this measures.)
        let options = GraphTweenOptions {
            hold_reach: reach,
            hold_fade_at_ends: false,
            ..tweener.options.clone()
        };
        held_feet(&tweener, &motion, &contacts, &options)
    };
    let fastest = |motion: &[Pose]| {
        (1..=20)
            .map(|f| ankle_x(motion, f) - ankle_x(motion, f - 1))
            .fold(0.0, f64::max)
    };
    // Held on every frame, the foot hurries to B's place before the contact starts.
    let anywhere = held(f64::INFINITY);
    assert!(
        fastest(&anywhere) > 4.0 * travel,
        "{}",
        fastest(&anywhere) / travel
    );
    // Within reach 0.1, the hold starts where the motion comes within 0.1 body
    // heights of B's place (frame 7), blended in over the frames before it: frame 1
    // keeps the motion's foot, and the foot catches up at about twice the motion's
    // speed at most.
    let within = held(0.1);
    assert!((ankle_x(&within, 1) - ankle_x(&motion, 1)).abs() < 1e-9);
    assert!(
        fastest(&within) < 2.5 * travel,
        "{}",
        fastest(&within) / travel
    );
}

#[test]
fn a_hold_beyond_the_legs_reach_lets_the_knee_bend_back_over_the_blend() {
    let (tweener, pose) = synthetic_tweener();
    let bh = tweener.graph.body_height;
    let knee = tweener.legs[0].knee;
    // The knee bent, the body carried 0.05 body heights a frame, the foot held at
    // A's placement to frame 8 (held anywhere): the leg is straightened towards an
    // anchor it cannot reach, then blended back to the motion's bent knee.
    let mut bent = pose.clone();
    bent.rotations[knee] = DQuat::from_rotation_x(0.8) * bent.rotations[knee];
    let motion = carried(&bent, |f| 0.05 * bh * f as f64);
    let contacts: Vec<Vec<bool>> = (0..21).map(|f| vec![f <= 8, false]).collect();
    let knee_steps = |in_joints: bool| -> (f64, f64) {
        // The blends compared alone: the knee's step limit would spread either.
        let options = GraphTweenOptions {
            hold_reach: f64::INFINITY,
            blend_hold_in_joints: in_joints,
            held_knee_step_limit: false,
            ..tweener.options.clone()
        };
        let held = held_feet(&tweener, &motion, &contacts, &options);
        let angle = |f: usize| angle_between(held[f].rotations[knee], motion[f].rotations[knee]);
        let largest = (9..=16)
            .map(|f| angle_between(held[f].rotations[knee], held[f - 1].rotations[knee]))
            .fold(0.0, f64::max);
        (angle(8), largest)
    };
    // Moving the IK's target keeps the knee straight through most of the blend and
    // bends it back in one step; the blend in the joints spreads the bend.
    let (straightened, in_one_step) = knee_steps(false);
    assert!(
        straightened > 0.5,
        "the hold straightens the knee: {straightened}"
    );
    assert!(
        in_one_step > 0.45 * straightened,
        "{in_one_step} of {straightened}"
    );
    let (straightened, largest) = knee_steps(true);
    assert!(
        straightened > 0.5,
        "the hold straightens the knee: {straightened}"
    );
    assert!(largest < 0.3 * straightened, "{largest} of {straightened}");
}

#[test]
fn a_foot_planted_from_a_to_b_moves_to_bs_placement_over_the_tween() {
    let (tweener, pose) = synthetic_tweener();
    let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
    let ankle = tweener.legs[0].ankle;
    // The dancer stands through the tween, the foot planted at A and at B, and
    // settles by 0.01 body heights (inside the 0.02 at which A's and B's placements
    // count as one).
    let settle = 0.01 * bh;
    let motion = carried(&pose, |f| settle * f as f64 / 20.0);
    let contacts: Vec<Vec<bool>> = (0..21).map(|_| vec![true, false]).collect();
    let held = |moves_to_b: bool| -> Vec<f64> {
        let options = GraphTweenOptions {
            hold_moves_to_b: moves_to_b,
            ..tweener.options.clone()
        };
        held_feet(&tweener, &motion, &contacts, &options)
            .iter()
            .map(|p| forward_kinematics(skeleton, p)[ankle].position.x)
            .collect()
    };
    // Held at A's placement until B, the foot steps the whole settling into B.
    let at_a = held(false);
    assert!(
        (at_a[20] - at_a[19] - settle).abs() < 0.05 * settle,
        "{at_a:?}"
    );
    // Moved to B's: from A's to B's, eased, no step above a tenth of the settling.
    let to_b = held(true);
    let steps: Vec<f64> = to_b.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(
        steps.iter().all(|&d| d > -1e-9 && d < 0.1 * settle),
        "{steps:?}"
    );
    assert!((to_b[20] - to_b[0] - settle).abs() < 1e-6);
}

#[test]
fn a_path_holds_a_joint_through_a_capture_glitch_of_the_corpus() {
    // A walk whose left hip turns half a turn in one frame over frames 40..60 (a
    // capture flip), then back.
    let mut clip = walking_clip(120, 0.0);
    let hip = clip.skeleton.index_of("l_hip").unwrap();
    let flip = DQuat::from_rotation_y(std::f64::consts::PI);
    for pose in &mut clip.poses[40..60] {
        pose.rotations[hip] *= flip;
    }
    let clean = walking_clip(120, 0.0);
    let graph = MotionGraph::learn(&[clip], &GraphOptions::default()).unwrap();
    let tweener = GraphTweener::new(graph, GraphTweenOptions::default());
    let nodes: Vec<usize> = (30..70).collect();
    let played = tweener.play(&nodes, &clean.poses[30], &tweener.options);
    for k in 1..played.len() {
        let step = angle_between(played[k].rotations[hip], played[k - 1].rotations[hip]);
        let real = angle_between(
            clean.poses[30 + k].rotations[hip],
            clean.poses[29 + k].rotations[hip],
        );
        assert!(
            step < real + 1e-9,
            "frame {k}: {step} rad against the walk's {real}"
        );
    }
    // Every other joint plays the corpus as it is.
    let knee = tweener.graph.skeleton.index_of("l_knee").unwrap();
    for (k, pose) in played.iter().enumerate() {
        let corpus = &tweener.graph.poses[nodes[k]];
        assert!(angle_between(pose.rotations[knee], corpus.rotations[knee]) < 1e-9);
    }
}

#[test]
fn a_capture_glitch_just_before_a_is_not_carried_on_as_speed() {
    let (tweener, pose) = synthetic_tweener();
    let knee = tweener.graph.skeleton.index_of("l_knee").unwrap();
    let about_x = |degrees: f64| DQuat::from_rotation_x(degrees.to_radians());
    // The frame before A has the knee half a turn round (a capture flip); B is 20
    // degrees on from A.
    let (mut previous, a, mut b) = (pose.clone(), pose.clone(), pose.clone());
    previous.rotations[knee] = a.rotations[knee] * about_x(170.0);
    b.rotations[knee] = a.rotations[knee] * about_x(20.0);
    let profile = CubicProfile::hermite(30);
    let cubic = velocity_cubic(&previous, &a, &b, 30, 1.0, &profile, 0.0);
    for (k, p) in cubic.iter().enumerate() {
        let from_a = angle_between(p.rotations[knee], a.rotations[knee]).to_degrees();
        assert!(
            from_a < 20.5,
            "frame {k}: {from_a:.1} degrees from A's knee"
        );
    }
    // A real step of 30 degrees is carried on: the knee overshoots B's 20.
    previous.rotations[knee] = a.rotations[knee] * about_x(-30.0);
    let cubic = velocity_cubic(&previous, &a, &b, 30, 1.0, &profile, 0.0);
    let furthest = cubic
        .iter()
        .map(|p| angle_between(p.rotations[knee], a.rotations[knee]).to_degrees())
        .fold(0.0, f64::max);
    assert!(furthest > 25.0, "{furthest}");
}

#[test]
fn a_path_turned_half_a_turn_from_a_and_b_keeps_its_offset_through_the_warp() {
    let (tweener, pose) = synthetic_tweener();
    let skeleton = skeleton();
    let knee = skeleton.index_of("l_knee").unwrap();
    let about_x = |degrees: f64| DQuat::from_rotation_x(degrees.to_radians());
    // A's knee at 0 degrees and B's at -20; every path frame's at 170: 170 degrees
    // from A one way, and from B 190 one way or 170 the other.
    let (mut a, mut b) = (pose.clone(), pose.clone());
    a.rotations[knee] = about_x(0.0);
    b.rotations[knee] = about_x(-20.0);
    let mut frame = pose.clone();
    frame.rotations[knee] = about_x(170.0);
    let path = vec![frame; 7];
    let warped = tweener.warp(path, &a, &a, &b, 1.0, 0.0);
    for (k, p) in warped.iter().enumerate() {
        let from_a = angle_between(p.rotations[knee], a.rotations[knee]).to_degrees();
        assert!(
            from_a < 21.0,
            "frame {k}: {from_a:.1} degrees from A's knee"
        );
    }
    assert!(angle_between(warped[6].rotations[knee], b.rotations[knee]) < 1e-9);
}

#[test]
fn a_path_moving_a_joint_the_other_way_is_warped_the_short_way_round() {
    let (tweener, pose) = synthetic_tweener();
    let elbow = skeleton().index_of("l_elbow").unwrap();
    let about_y = |radians: f64| DQuat::from_rotation_y(radians);
    // A bends the elbow by 0.4 rad and B by 2.2; the path unbends it from 1.9 to
    // 0.2. Its end offset (-2 rad) is nearer its start offset (+1.5) the long way
    // round, which swung the warped elbow the other way through a full turn.
    let (mut a, mut b) = (pose.clone(), pose.clone());
    a.rotations[elbow] = about_y(-0.4);
    b.rotations[elbow] = about_y(-2.2);
    let path: Vec<Pose> = (0..=16)
        .map(|k| {
            let mut frame = pose.clone();
            frame.rotations[elbow] = about_y(-1.9 + 1.7 * k as f64 / 16.0);
            frame
        })
        .collect();
    let warped = tweener.warp(path, &a, &a, &b, 1.0, 0.0);
    for (k, p) in warped.iter().enumerate() {
        let bend = log_map(p.rotations[elbow]).y;
        assert!(
            (-2.6..=0.0).contains(&bend),
            "frame {k}: the elbow at {bend:.2} rad"
        );
    }
}

#[test]
fn a_path_half_a_turn_from_the_cubic_fades_out_of_the_blend() {
    assert_eq!(agreement(DQuat::IDENTITY, DQuat::from_rotation_x(1.5)), 1.0);
    assert_eq!(agreement(DQuat::IDENTITY, DQuat::from_rotation_x(PI)), 0.0);
    // A path joint sweeping through half a turn from the cubic's: blended at a
    // quarter, it never steps by more than the sweep does (the slerp alone snapped
    // 0.8 rad from one side to the other at half a turn).
    let cubic = DQuat::IDENTITY;
    let blended: Vec<DQuat> = (0..=40)
        .map(|k| {
            let path = DQuat::from_rotation_x(2.6 + 1.0 * k as f64 / 40.0);
            blend_toward(cubic, path, 0.25)
        })
        .collect();
    for pair in blended.windows(2) {
        assert!(angle_between(pair[0], pair[1]) < 0.03);
    }
}

#[test]
fn the_root_turns_the_long_way_only_where_the_path_and_the_context_turn_that_way() {
    let degrees = |d: f64| d.to_radians();
    let (chord, spin) = (degrees(100.0), degrees(-250.0));
    assert_eq!(whole_turns(chord, spin, spin), -1.0);
    // The path or the context alone does not make it spin.
    assert_eq!(whole_turns(chord, spin, 0.5), 0.0);
    assert_eq!(whole_turns(chord, 0.5, spin), 0.0);
    assert_eq!(whole_turns(chord, 0.0, 0.0), 0.0);
    // A and B facing the same way, both spinning most of a turn: a full turn.
    assert_eq!(whole_turns(0.0, spin, spin), -1.0);
    // Two spins by the path, one by the context: one.
    assert_eq!(whole_turns(chord, degrees(-620.0), spin), -1.0);
    assert_eq!(whole_turns(chord, degrees(-620.0), degrees(-600.0)), -2.0);
    // The cubic from A to B, 200 degrees of a spin apart (the shortest rotation is
    // 160 degrees back): a turn more, it spins on through the half turn.
    let skeleton = skeleton();
    let mut previous = Pose::rest(&skeleton);
    previous.rotations[0] = DQuat::from_rotation_y((-10f64).to_radians());
    let a = Pose::rest(&skeleton);
    let mut b = Pose::rest(&skeleton);
    b.rotations[0] = DQuat::from_rotation_y(200f64.to_radians());
    let profile = CubicProfile::hermite(20);
    let heading = |poses: &[Pose], k: usize| {
        let q = poses[k].rotations[0];
        q.to_axis_angle().1 * q.to_axis_angle().0.y.signum()
    };
    let turning = velocity_cubic(&previous, &a, &b, 20, 1.0, &profile, TAU);
    let shortest = velocity_cubic(&previous, &a, &b, 20, 1.0, &profile, 0.0);
    assert!(
        heading(&turning, 10) > 60f64.to_radians(),
        "{}",
        heading(&turning, 10)
    );
    assert!(heading(&shortest, 10) < 0.0, "{}", heading(&shortest, 10));
    assert!(angle_between(turning[20].rotations[0], b.rotations[0]) < 1e-9);
    assert!((accumulated_turn(&turning) - 200f64.to_radians()).abs() < 1e-6);
}

#[test]
fn a_whole_turn_is_about_the_vertical_and_leaves_the_tilt_alone() {
    // A stands upright; B is turned 60 degrees and leans 10 to the side. Spun a turn
    // more the long way round, the body leans no further than B (about the chord's
    // own axis, 9 degrees off the vertical, it would cone to twice that).
    let skeleton = skeleton();
    let a = Pose::rest(&skeleton);
    let mut b = a.clone();
    b.rotations[0] =
        DQuat::from_rotation_y(60f64.to_radians()) * DQuat::from_rotation_z(10f64.to_radians());
    let profile = CubicProfile::hermite(30);
    let spun = velocity_cubic(&a, &a, &b, 30, 1.0, &profile, -TAU);
    let tilt = |q: DQuat| (q * DVec3::Y).angle_between(DVec3::Y).to_degrees();
    let largest = spun
        .iter()
        .map(|p| tilt(p.rotations[0]))
        .fold(0.0, f64::max);
    assert!(largest < 10.5, "the body leans {largest:.1} degrees");
    let turned = accumulated_turn(&spun).to_degrees();
    assert!((turned + 300.0).abs() < 3.0, "turned {turned:.1} degrees");
    assert!(angle_between(spun[30].rotations[0], b.rotations[0]) < 1e-9);
}

#[test]
fn a_path_spinning_a_turn_more_than_the_cubic_is_warped_to_the_cubics_turn() {
    let (tweener, pose) = synthetic_tweener();
    // The path spins a full turn on the spot; A and B face the same way.
    let path: Vec<Pose> = (0..=20)
        .map(|k| {
            let mut frame = pose.clone();
            frame.rotations[0] = DQuat::from_rotation_y(TAU * k as f64 / 20.0);
            frame
        })
        .collect();
    let warped = tweener.warp(path.clone(), &pose, &pose, &pose, 1.0, 0.0);
    assert!(accumulated_turn(&warped).abs() < 1e-6);
    // Every step of the blend with the cubic (here A held) is small: the path and
    // the cubic never come to differ by half a turn.
    for pair in warped.windows(2) {
        let step = angle_between(pair[0].rotations[0], pair[1].rotations[0]);
        assert!(step < 0.5, "a step of {:.1} degrees", step.to_degrees());
    }
    // Asked to turn as the path does, the warp keeps its spin.
    let kept = tweener.warp(path, &pose, &pose, &pose, 1.0, TAU);
    assert!((accumulated_turn(&kept) - TAU).abs() < 1e-6);
}

#[test]
fn a_contact_blends_in_and_out_by_a_raised_cosine() {
    let weights = contact_blend(8, 10, 20, 3, false);
    let frames: Vec<usize> = weights.iter().map(|&(f, _)| f).collect();
    assert_eq!(frames, (5..=13).collect::<Vec<_>>());
    for &(frame, w) in &weights {
        let mirrored = weights.iter().find(|&&(f, _)| f == 18 - frame).unwrap().1;
        assert!((w - mirrored).abs() < 1e-12, "symmetric about the contact");
        assert_eq!(w == 1.0, (8..=10).contains(&frame));
    }
    assert!(weights.windows(2).take(3).all(|p| p[0].1 < p[1].1));
}

#[test]
fn a_contact_that_b_does_not_share_fades_out_into_b_over_the_whole_ramp() {
    // Ends on the frame before B (20): without the fade it is held in full there.
    let unfaded = contact_blend(12, 19, 20, 4, false);
    assert_eq!(unfaded.last(), Some(&(19, 1.0)));
    let faded = contact_blend(12, 19, 20, 4, true);
    let at = |weights: &[(usize, f64)], frame: usize| {
        weights.iter().find(|&&(f, _)| f == frame).unwrap().1
    };
    // Full from 12 to 15, then down a raised cosine towards 0 at B.
    assert!((12..=15).all(|f| at(&faded, f) == 1.0), "{faded:?}");
    assert!(
        (15..19).all(|f| at(&faded, f + 1) < at(&faded, f)),
        "{faded:?}"
    );
    assert!(at(&faded, 19) < 0.1, "{faded:?}");
    // The same from A for a contact that starts a frame after it.
    let from_a = contact_blend(1, 10, 20, 4, true);
    assert_eq!(from_a.first().map(|&(f, _)| f), Some(1));
    assert!(at(&from_a, 1) < 0.1 && at(&from_a, 5) == 1.0, "{from_a:?}");
    // A contact that runs into A and B is held in full, as without the fade.
    assert!(contact_blend(0, 20, 20, 4, true)
        .iter()
        .all(|&(_, w)| w == 1.0));
    // Far from A and B the fade changes nothing.
    assert_eq!(
        contact_blend(8, 10, 20, 3, true),
        contact_blend(8, 10, 20, 3, false)
    );
}

#[test]
fn a_blend_cut_short_by_b_reaches_zero_at_b() {
    // The contact ends two frames before B (frame 20): one frame left to blend out.
    let weights = contact_blend(12, 18, 20, 4, false);
    assert_eq!(weights.last(), Some(&(19, 0.5)));
    // And one a frame after A: its blend in starts at frame 1 and is fitted too.
    let weights = contact_blend(2, 5, 20, 4, false);
    assert_eq!(weights.first(), Some(&(1, 0.5)));
    // A contact that runs into A or B is held up to it, never on A or B themselves.
    let weights = contact_blend(0, 20, 20, 4, false);
    assert_eq!(weights.len(), 19);
    assert!(weights
        .iter()
        .all(|&(f, w)| (1..20).contains(&f) && w == 1.0));
}

#[test]
fn the_step_limited_sequence_is_the_nearest_within_the_step() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for _ in 0..200 {
        let values: Vec<f64> = (0..rng.gen_range(1..30))
            .map(|_| rng.gen_range(-2.0..2.0))
            .collect();
        let step = rng.gen_range(0.05..1.0);
        let limited = step_limited(&values, step);
        for pair in limited.windows(2) {
            assert!((pair[1] - pair[0]).abs() <= step + 1e-12);
        }
        let deviation = |s: &[f64]| {
            s.iter()
                .zip(&values)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        // No sequence within the step is nearer: not the one that follows the values
        // as closely as the step lets it, forwards from the first.
        let mut followed = values.clone();
        for f in 1..followed.len() {
            let previous = followed[f - 1];
            followed[f] = followed[f].clamp(previous - step, previous + step);
        }
        assert!(deviation(&limited) <= deviation(&followed) + 1e-12);
    }
    // A sequence within the step is its own nearest.
    let smooth: Vec<f64> = (0..10).map(|f| 0.1 * f as f64).collect();
    assert_eq!(step_limited(&smooth, 0.1 + 1e-12), smooth);
}

#[test]
fn a_held_knee_bends_no_faster_than_the_corpus_moves_a_joint() {
    let (tweener, pose) = synthetic_tweener();
    let bh = tweener.graph.body_height;
    let knee = tweener.legs[0].knee;
    let limit = tweener.graph.frame_change_p99;
    // A bent knee, the body carried 0.06 body heights a frame away from the foot
    // held at A's placement through frame 12 (held anywhere): the held knee
    // straightens as the hip runs away from the foot, fastest near full reach.
    let mut bent = pose.clone();
    bent.rotations[knee] = DQuat::from_rotation_x(0.9) * bent.rotations[knee];
    let motion = carried(&bent, |f| 0.06 * bh * f as f64);
    let contacts: Vec<Vec<bool>> = (0..21).map(|f| vec![f <= 12, false]).collect();
    let largest_knee_step = |limited: bool| {
        let options = GraphTweenOptions {
            hold_reach: f64::INFINITY,
            held_knee_step_limit: limited,
            ..tweener.options.clone()
        };
        let held = held_feet(&tweener, &motion, &contacts, &options);
        (1..21)
            .map(|f| angle_between(held[f].rotations[knee], held[f - 1].rotations[knee]))
            .fold(0.0, f64::max)
    };
    let unlimited = largest_knee_step(false);
    assert!(unlimited > 2.0 * limit, "{unlimited} against {limit}");
    let limited = largest_knee_step(true);
    assert!(limited <= limit * 1.05, "{limited} against {limit}");
}

/// A walk that travels forward at `speed` body heights per second of the graph
/// learned from walks in place (`body_height`).
fn travelling_walk(
    frames: usize,
    heading: f64,
    speed: f64,
    body_height: f64,
) -> choreo_motion::Clip {
    let mut clip = walking_clip(frames, heading);
    let step = speed * body_height * clip.frame_time;
    for (t, pose) in clip.poses.iter_mut().enumerate() {
        pose.root_position.x += step * t as f64;
    }
    clip
}

#[test]
fn a_tween_that_travels_at_a_walks_pace_plays_the_path_in_full_and_one_that_stands_does_not() {
    let in_place = MotionGraph::learn(&[walking_clip(60, 0.0)], &GraphOptions::default()).unwrap();
    let body_height = in_place.body_height;
    // Well above the upper speed (the synthetic walk sways, so its root's speed over a
    // few frames is not the travel's alone).
    let speed = 1.5 * GraphTweenOptions::default().travel_speed.1;
    let corpus = [
        travelling_walk(150, 0.0, speed, body_height),
        travelling_walk(150, 0.8, speed, body_height),
    ];
    let tweener = GraphTweener::new(
        MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap(),
        GraphTweenOptions::default(),
    );
    // The largest angle (radians) between two tweens' joint rotations.
    let largest_difference = |x: &[Pose], y: &[Pose]| -> f64 {
        x.iter()
            .zip(y)
            .flat_map(|(p, q)| p.rotations.iter().zip(&q.rotations))
            .map(|(a, b)| angle_between(*a, *b))
            .fold(0.0, f64::max)
    };
    // The tween at a fixed path weight, however fast the dancer travels.
    let fixed = |request: &TweenRequest, path_weight: f64| {
        let options = GraphTweenOptions {
            path_weight,
            travel_speed: (0.0, 0.0),
            ..tweener.options.clone()
        };
        tweener.tween_with(request, &options).unwrap().poses
    };
    let default_weight = GraphTweenOptions::default().path_weight;
    let take = travelling_walk(80, 0.3, speed, body_height);
    let request = TweenRequest {
        skeleton: &take.skeleton,
        frame_time: take.frame_time,
        context: &take.poses[20..30],
        target: &take.poses[51],
        frames: Some(20),
        sample_seed: None,
    };
    let travelling = tweener.tween(&request).unwrap().poses;
    assert!(largest_difference(&travelling, &fixed(&request, 1.0)) < 1e-6);
    assert!(
        largest_difference(&travelling, &fixed(&request, default_weight)) > 2e-3,
        "the travelling tween is the fixed weight's"
    );
    // A dancer standing at A (the context does not travel) keeps the path's weight.
    let standing = vec![take.poses[29].clone(); 10];
    let request = TweenRequest {
        context: &standing,
        ..request
    };
    let still = tweener.tween(&request).unwrap().poses;
    assert!(largest_difference(&still, &fixed(&request, default_weight)) < 1e-9);
}

#[test]
fn a_held_foot_turning_with_the_path_pivots_on_its_toe_once_the_heel_is_off_the_floor() {
    let (tweener, pose) = synthetic_tweener();
    let skeleton = &tweener.graph.skeleton;
    let leg = &tweener.legs[0];
    let (ankle, toe) = (leg.ankle, leg.toe.expect("the synthetic leg has a toe"));
    let contact_height = tweener.graph.options.contact_height * tweener.graph.body_height;
    let standing = foot_on_the_floor(&tweener, &pose, 0);
    // A contact over frames 3..=17 in which the foot pitches on, 0.04 rad a frame, and
    // from frame 12 the body is raised 0.3 contact heights, which lifts the ankle past
    // the contact height above its floor level: the heel is off. Six frames of fifteen
    // raised, so that the contact holds the ankle, not the toe.
    let motion: Vec<Pose> = (0..21)
        .map(|f| {
            let mut p = standing.clone();
            p.root_position.y += 0.3 * contact_height * ((f as f64 - 11.0) / 2.0).clamp(0.0, 1.0);
            p.rotations[ankle] = DQuat::from_rotation_x(0.04 * f as f64) * p.rotations[ankle];
            p
        })
        .collect();
    let world: Vec<_> = motion
        .iter()
        .map(|p| forward_kinematics(skeleton, p))
        .collect();
    assert!(world[12][ankle].position.y - tweener.floors[0].0 > contact_height);
    assert!(world[11][ankle].position.y - tweener.floors[0].0 < contact_height);
    let contacts: Vec<Vec<bool>> = (0..21)
        .map(|f| vec![(3..=17).contains(&f), false])
        .collect();
    // The toe's largest move over frames 12..=14 (heel off, the leg within reach).
    let toe_spread = |pivot: bool| -> f64 {
        let options = GraphTweenOptions {
            heel_off_pivots_on_toe: pivot,
            hold_reach: f64::INFINITY,
            ..tweener.options.clone()
        };
        let mut held = motion.clone();
        // The foot turning with the path in full, as where the dancer runs.
        let turning = HoldStrength {
            reach: 1.0,
            turn: 0.0,
        };
        tweener.hold_feet(&mut held, &world, &contacts, turning, &Vec::new(), &options);
        let toes: Vec<DVec3> = held[12..=14]
            .iter()
            .map(|p| forward_kinematics(skeleton, p)[toe].position)
            .collect();
        toes.iter()
            .flat_map(|a| toes.iter().map(move |b| a.distance(*b)))
            .fold(0.0, f64::max)
    };
    // About the ankle the turning foot sweeps its toe along the floor; about the toe,
    // the toe stays.
    let (about_ankle, about_toe) = (toe_spread(false), toe_spread(true));
    let foot_length = world[0][ankle].position.distance(world[0][toe].position);
    assert!(
        about_ankle > 0.05 * foot_length,
        "{about_ankle} of {foot_length}"
    );
    assert!(
        about_toe < 0.01 * about_ankle,
        "{about_toe} against {about_ankle}"
    );
}
