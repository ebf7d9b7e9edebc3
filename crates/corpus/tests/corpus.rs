//! Checks of the default corpus, `corpus/ballet`: every frame of every piece within
//! the documented joint ranges, planted feet that stay put, determinism, variability,
//! and the totals the issue asks for.

use choreo_corpus::anatomy::{range_margin, RANGES};
use choreo_corpus::skeleton::{BALL_HEIGHT, LEGS};
use choreo_corpus::vocabulary::load_corpus;
use choreo_corpus::{expand_corpus, posture_count, ExpandedPiece, DEFAULT_SEED};
use choreo_motion::forward_kinematics;
use std::path::PathBuf;
use std::sync::OnceLock;

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet")
}

fn pieces() -> &'static [ExpandedPiece] {
    static PIECES: OnceLock<Vec<ExpandedPiece>> = OnceLock::new();
    PIECES.get_or_init(|| {
        let corpus = load_corpus(&folder()).expect("the default corpus loads");
        expand_corpus(&corpus, DEFAULT_SEED).expect("the default corpus expands")
    })
}

#[test]
fn every_frame_keeps_every_joint_in_range() {
    let mut worst = (f64::INFINITY, String::new());
    for piece in pieces() {
        for (frame, pose) in piece.clip.poses.iter().enumerate() {
            let (margin, joint, axis) = range_margin(&pose.rotations);
            if margin < worst.0 {
                worst = (
                    margin,
                    format!(
                        "{} frame {frame}: {} {}",
                        piece.clip.name, RANGES[joint].name, RANGES[joint].angles[axis]
                    ),
                );
            }
        }
    }
    println!(
        "smallest joint-range margin: {:.2} degrees at {}",
        worst.0, worst.1
    );
    assert!(
        worst.0 >= 0.0,
        "a joint leaves its range by {:.2} degrees at {}",
        -worst.0,
        worst.1
    );
}

#[test]
fn planted_feet_neither_slide_nor_leave_the_floor() {
    let mut worst_slide = (0.0f64, String::new());
    let mut worst_height = (0.0f64, String::new());
    let mut planted_frames = 0usize;
    for piece in pieces() {
        let clip = &piece.clip;
        let world: Vec<_> = clip
            .poses
            .iter()
            .map(|p| forward_kinematics(&clip.skeleton, p))
            .collect();
        for frame in 0..clip.frames() {
            for (leg, joints) in LEGS.iter().enumerate() {
                if !piece.planted[frame][leg] {
                    continue;
                }
                planted_frames += 1;
                let ball = world[frame][joints.toe].position;
                let height = (ball.y - BALL_HEIGHT).abs();
                if height > worst_height.0 {
                    worst_height = (height, format!("{} frame {frame} leg {leg}", clip.name));
                }
                if frame > 0 && piece.planted[frame - 1][leg] {
                    let slide = (ball - world[frame - 1][joints.toe].position).length();
                    if slide > worst_slide.0 {
                        worst_slide = (slide, format!("{} frame {frame} leg {leg}", clip.name));
                    }
                }
            }
        }
    }
    println!("planted foot-frames: {planted_frames}; largest slide {:.2e} cm/frame at {}; largest height off the floor {:.2e} cm at {}",
        worst_slide.0, worst_slide.1, worst_height.0, worst_height.1);
    assert!(planted_frames > 0);
    assert!(
        worst_slide.0 < 1.0,
        "a planted foot slides {:.3} cm in a frame at {}",
        worst_slide.0,
        worst_slide.1
    );
    assert!(
        worst_height.0 < 0.5,
        "a planted foot is {:.3} cm off the floor at {}",
        worst_height.0,
        worst_height.1
    );
}

#[test]
fn no_joint_goes_through_the_floor() {
    let mut lowest = (f64::INFINITY, String::new());
    for piece in pieces() {
        let clip = &piece.clip;
        for (frame, pose) in clip.poses.iter().enumerate() {
            for (index, transform) in forward_kinematics(&clip.skeleton, pose).iter().enumerate() {
                let mut points = vec![transform.position];
                if let Some(end) = clip.skeleton.joints()[index].end_site {
                    points.push(transform.position + transform.rotation * end);
                }
                for p in points {
                    if p.y < lowest.0 {
                        lowest = (
                            p.y,
                            format!(
                                "{} frame {frame} {}",
                                clip.name,
                                clip.skeleton.joints()[index].name
                            ),
                        );
                    }
                }
            }
        }
    }
    println!("lowest point: {:.3} cm at {}", lowest.0, lowest.1);
    assert!(
        lowest.0 > -1.0,
        "{:.2} cm below the floor at {}",
        lowest.0,
        lowest.1
    );
}

#[test]
fn the_corpus_is_large_enough() {
    let clips = pieces().len();
    let postures: usize = pieces().iter().map(|p| posture_count(&p.clip)).sum();
    let seconds: f64 = pieces().iter().map(|p| p.clip.duration_s()).sum();
    println!("{clips} clips, {postures} postures, {seconds:.1} s");
    assert!(clips >= 38, "{clips} clips");
    assert!(postures >= 1720, "{postures} postures");
    assert!(seconds >= 180.0, "{seconds} s");
    for piece in pieces() {
        assert!(
            (8.0..=32.0).contains(&piece.counts),
            "{}: {} counts",
            piece.clip.name,
            piece.counts
        );
        assert!((piece.clip.fps() - 30.0).abs() < 1e-9);
    }
}

#[test]
fn same_seed_same_clips_other_seed_other_clips() {
    let corpus = load_corpus(&folder()).unwrap();
    let piece = &corpus.pieces[1];
    let a = choreo_corpus::expand_piece(&corpus, piece, DEFAULT_SEED).unwrap();
    let b = choreo_corpus::expand_piece(&corpus, piece, DEFAULT_SEED).unwrap();
    let c = choreo_corpus::expand_piece(&corpus, piece, DEFAULT_SEED + 1).unwrap();
    assert_eq!(a.clip, b.clip);
    assert_ne!(a.clip, c.clip);
}

#[test]
fn repetitions_of_a_step_differ() {
    // 01_plies_first repeats its demi-plie: the two repetitions' frames differ.
    let piece = pieces()
        .iter()
        .find(|p| p.clip.name == "01_plies_first")
        .unwrap();
    let times = &piece.keyframe_times;
    // Keyframes: start, arms (1), plie, up, plie, up: compare the two plies' bottoms.
    let frame_at = |t: f64| (t * 30.0).round() as usize;
    let first = &piece.clip.poses[frame_at(times[2])];
    let second = &piece.clip.poses[frame_at(times[4])];
    let largest = first
        .rotations
        .iter()
        .zip(&second.rotations)
        .map(|(a, b)| choreo_motion::quat::angle_between(*a, *b).to_degrees())
        .fold(0.0, f64::max);
    assert!(
        largest > 0.5,
        "the repetitions differ by at most {largest} degrees"
    );
    assert!(
        largest < 10.0,
        "the repetitions differ by {largest} degrees: more than a human variation"
    );
}

#[test]
fn the_committed_bvh_files_are_what_the_sources_generate() {
    let corpus = load_corpus(&folder()).unwrap();
    let files = choreo_corpus::bvh_files(&corpus, DEFAULT_SEED).unwrap();
    let committed = folder().join("bvh");
    let mut on_disk: Vec<String> = std::fs::read_dir(&committed)
        .expect("corpus/ballet/bvh exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".bvh"))
        .collect();
    on_disk.sort();
    let mut generated: Vec<String> = files.iter().map(|f| f.file_name.clone()).collect();
    generated.sort();
    assert_eq!(
        on_disk, generated,
        "regenerate with `choreo corpus build corpus/ballet -o corpus/ballet/bvh`"
    );
    for file in &files {
        let text = std::fs::read_to_string(committed.join(&file.file_name)).unwrap();
        assert!(
            text == file.text,
            "{} differs from what the sources generate; regenerate with `choreo corpus build corpus/ballet -o corpus/ballet/bvh`",
            file.file_name
        );
    }
}

#[test]
fn the_committed_bvh_files_read_back_as_the_clips() {
    // What other tools see: the files parse to the same skeleton, frame count and
    // poses (to the file's six decimals), and keep the planted feet planted.
    for piece in pieces().iter().take(6) {
        let path = folder()
            .join("bvh")
            .join(format!("{}.bvh", piece.clip.name));
        let read = choreo_motion::bvh::read_bvh(&path).unwrap();
        assert_eq!(read.frames(), piece.clip.frames());
        assert!(read.skeleton.same_topology(&piece.clip.skeleton));
        for (a, b) in read.poses.iter().zip(&piece.clip.poses) {
            assert!((a.root_position - b.root_position).length() < 1e-5);
            for (qa, qb) in a.rotations.iter().zip(&b.rotations) {
                assert!(choreo_motion::quat::angle_between(*qa, *qb) < 1e-5);
            }
        }
    }
}

#[test]
fn the_body_moves_continuously() {
    // The root never jumps: at most 10 cm a frame (3 m/s), even in jumps and turns;
    // and no joint more than 50 cm a frame (a double pirouette's knee peaks near 40).
    let mut worst_root = (0.0f64, String::new());
    let mut worst_joint = (0.0f64, String::new());
    for piece in pieces() {
        let positions = piece.clip.global_positions();
        for frame in 1..positions.len() {
            let root = (positions[frame][0] - positions[frame - 1][0]).length();
            if root > worst_root.0 {
                worst_root = (root, format!("{} frame {frame}", piece.clip.name));
            }
            for (joint, (now, before)) in positions[frame]
                .iter()
                .zip(&positions[frame - 1])
                .enumerate()
            {
                let step = (*now - *before).length();
                if step > worst_joint.0 {
                    worst_joint = (
                        step,
                        format!("{} frame {frame} joint {joint}", piece.clip.name),
                    );
                }
            }
        }
    }
    println!(
        "fastest root {:.2} cm/frame at {}; fastest joint {:.2} cm/frame at {}",
        worst_root.0, worst_root.1, worst_joint.0, worst_joint.1
    );
    assert!(
        worst_root.0 < 10.0,
        "the root moves {:.1} cm in a frame at {}",
        worst_root.0,
        worst_root.1
    );
    assert!(
        worst_joint.0 < 50.0,
        "a joint moves {:.1} cm in a frame at {}",
        worst_joint.0,
        worst_joint.1
    );
}

#[test]
fn the_readme_documents_the_ranges_the_frames_are_checked_against() {
    let readme = std::fs::read_to_string(folder().join("README.md")).unwrap();
    for range in &RANGES {
        let prefix = format!("| {} |", range.name);
        let row = readme
            .lines()
            .find(|l| l.starts_with(&prefix) && l.contains(" to "))
            .unwrap_or_else(|| panic!("README.md has no range row for {}", range.name));
        let cells: Vec<&str> = row
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .skip(1)
            .collect();
        for (axis, cell) in cells.iter().enumerate() {
            if range.name == "pelvis" && axis == 2 {
                continue;
            }
            let [lo, hi] = range.limits[axis];
            let expected = format!("{} {} to {}", range.angles[axis], lo, hi);
            assert_eq!(*cell, expected, "README.md row {}", range.name);
        }
    }
}
