//! On the shared CMU ballet takes: every pair tweens, ends exactly, stays in range;
//! free-length tweens take about as long as the real motion; smoothing a reordered take
//! brings every boundary within the corpus's 99th percentile.

mod common;

use choreo_motion::inbetween::Inbetween;
use choreo_motion::load::{load_clips, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::resample::resample;
use choreo_motion::Clip;
use choreo_tween::corpus::{tweening_from, Tweening};
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::method::DEFAULT_METHOD;
use choreo_tween::smooth::{fastest_root_speed, root_speed_quantile, smooth_with};
use choreo_tween::{TweenOptions, TweenRequest, Tweener};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cmu_takes(dir: &std::path::Path) -> Vec<Clip> {
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    load_clips(&[dir.join("cmu-ballet")], &options)
        .unwrap()
        .iter()
        .map(|c| resample(&reduce_to_main_joints(c).unwrap(), 30.0).unwrap())
        .collect()
}

/// 200 random pairs from different takes and the same pairs reversed: every one tweens,
/// ends exactly at A and B and stays in the corpus's range.
fn check_pairs(takes: &[Clip], seed: u64) {
    let tweener = Tweener::new(
        learn(takes, &LearnOptions::default()).unwrap(),
        TweenOptions::default(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for pair in 0..200 {
        let x = rng.gen_range(0..takes.len());
        let mut y = rng.gen_range(0..takes.len() - 1);
        if y >= x {
            y += 1;
        }
        let a = rng.gen_range(0..takes[x].frames());
        let b = rng.gen_range(0..takes[y].frames());
        let frames = if pair % 2 == 0 {
            Some(rng.gen_range(1..=30))
        } else {
            None
        };
        for (from, fa, to, fb) in [(x, a, y, b), (y, b, x, a)] {
            let context = choreo_tween::context_before(&takes[from].poses, fa);
            let target = &takes[to].poses[fb];
            let tween = tweener
                .tween(&TweenRequest {
                    skeleton: &takes[from].skeleton,
                    frame_time: takes[from].frame_time,
                    context,
                    target,
                    frames,
                    sample_seed: None,
                })
                .unwrap_or_else(|e| panic!("pair {pair}: {e}"));
            assert_eq!(&tween.poses[0], context.last().unwrap(), "pair {pair}");
            assert_eq!(tween.poses.last().unwrap(), target, "pair {pair}");
            if let Some(n) = frames {
                assert_eq!(tween.poses.len(), n + 2);
            }
            for pose in &tween.poses {
                assert!(pose.is_finite());
                assert!(
                    tweener.within_range(pose, context.last().unwrap(), target, 1e-9),
                    "pair {pair} leaves the corpus's range"
                );
            }
        }
    }
}

#[test]
fn two_hundred_pairs_from_different_takes_and_reversed_all_tween_exactly_in_range() {
    let dir = choreo_motion::require_mocap!();
    let takes = cmu_takes(&dir);
    assert_eq!(takes.len(), 14);
    check_pairs(&takes, 2024);
}

#[test]
fn two_hundred_bandai_namco_pairs_and_reversed_all_tween_exactly_in_range() {
    let dir = choreo_motion::require_mocap!();
    // A Bandai Namco split: the first 30 takes of styles other than "normal" (sorted
    // names; every content), to keep the test's time down.
    let data = dir.join("bandai-namco-1/data");
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .filter(|p| !p.to_string_lossy().contains("_normal_"))
        .collect();
    files.sort();
    let step = (files.len() / 30).max(1);
    let chosen: Vec<std::path::PathBuf> = files.into_iter().step_by(step).take(30).collect();
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    let takes: Vec<Clip> = load_clips(&chosen, &options)
        .unwrap()
        .iter()
        .map(|c| resample(&reduce_to_main_joints(c).unwrap(), 30.0).unwrap())
        .collect();
    assert_eq!(takes.len(), 30);
    check_pairs(&takes, 77);
}

/// Tween duration over real duration for 100 pairs 3-15 frames apart in one take,
/// free length, sorted; `options` are the tweener's.
fn detour_ratios(takes: &[Clip], options: TweenOptions) -> Vec<f64> {
    let tweener = Tweener::new(learn(takes, &LearnOptions::default()).unwrap(), options);
    common::detour_ratios(takes, |request| tweener.tween(request).unwrap().poses)
}

/// The tolerance is tight enough that the duration weights `docs/algorithms.md`
/// rejects fail it: 1 and 0.2 gave medians of 0.70 and 0.71, 0 gave 1.15 (each checked
/// by running this test with that weight), the default 0.05 gives 1.00.
#[test]
fn free_length_tweens_take_about_as_long_as_the_real_motion() {
    let dir = choreo_motion::require_mocap!();
    let takes = cmu_takes(&dir);
    let ratios = detour_ratios(&takes, TweenOptions::default());
    let median = ratios[ratios.len() / 2];
    let geometric_mean = (ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp();
    println!(
        "detour ratio (tween duration / real duration) over {} pairs 3-15 frames apart: median {median:.2}, geometric mean {geometric_mean:.2}, 10th {:.2}, 90th {:.2}",
        ratios.len(),
        ratios[ratios.len() / 10],
        ratios[ratios.len() * 9 / 10]
    );
    assert!((0.85..=1.1).contains(&median), "median ratio {median}");
    assert!(
        ratios[ratios.len() * 9 / 10] < 2.5,
        "no long detours: {ratios:?}"
    );
}

/// The method called `method` as the commands open it from the CMU takes' files (all
/// but `except`), learned for clips at `fps`.
fn opened(dir: &std::path::Path, method: &str, except: Option<&str>, fps: f64) -> Tweening {
    let mut files = choreo_motion::load::find_clip_files(&[dir.join("cmu-ballet")]).unwrap();
    files.retain(|f| Some(f.file_name().unwrap().to_str().unwrap()) != except);
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    tweening_from(&files, &options, method, fps, &mut |_| {}).unwrap()
}

#[test]
fn smoothing_a_reordered_take_brings_every_boundary_within_the_corpus_p99() {
    let dir = choreo_motion::require_mocap!();
    let takes = cmu_takes(&dir);
    // A variation of take 05_06: its chunks of 40 frames in a shuffled order.
    let take = &takes[5];
    let chunks: Vec<&[choreo_motion::Pose]> =
        take.poses.chunks(40).filter(|c| c.len() == 40).collect();
    let order = [3, 0, 5, 1, 4, 2, 6];
    let order: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| i < chunks.len())
        .collect();
    assert!(order.len() >= 4);
    let mut variation = take.clone();
    variation.poses = order
        .iter()
        .flat_map(|&i| chunks[i].iter().cloned())
        .collect();
    let boundaries: Vec<usize> = (1..order.len()).map(|k| k * 40).collect();
    // The default method and hermite, as `choreo smooth --method` opens them.
    for method in [DEFAULT_METHOD, "hermite"] {
        let tweening = opened(&dir, method, None, 1.0 / take.frame_time);
        let threshold = tweening.change_p99() * variation.frame_time;
        let jumps: Vec<f64> = boundaries
            .iter()
            .map(|&b| variation.poses[b - 1].largest_joint_change(&variation.poses[b]))
            .collect();
        assert!(
            jumps.iter().any(|&j| j > threshold),
            "the variation has jarring boundaries"
        );
        let (smoothed, reports) = smooth_with(
            &tweening.smoothing_method(),
            tweening.change_p99(),
            &variation,
            &boundaries,
            None,
        )
        .unwrap();
        assert_eq!(smoothed.frames(), variation.frames());
        // Every boundary is smoothed by a tween, its own or an earlier one's.
        let covered = |b: usize| reports.iter().any(|r| r.first <= b && b <= r.last + 1);
        assert!(boundaries.iter().all(|&b| covered(b)), "{reports:?}");
        for report in &reports {
            let actual = (report.first..=report.last + 1)
                .map(|i| smoothed.poses[i - 1].largest_joint_change(&smoothed.poses[i]))
                .fold(0.0, f64::max);
            println!(
                "{method}, boundary {}: before {:.1} deg, after {:.1} deg, corpus p99 {:.1} deg",
                report.frame,
                report.before.to_degrees(),
                actual.to_degrees(),
                threshold.to_degrees()
            );
            assert!(
                actual <= threshold + 1e-9,
                "{method}: boundary {} still jumps {actual} > {threshold}",
                report.frame
            );
        }
    }
}

#[test]
fn seams_of_spliced_takes_are_found_and_the_takes_own_moves_are_not() {
    let dir = choreo_motion::require_mocap!();
    let takes = cmu_takes(&dir);
    let model = learn(&takes, &LearnOptions::default()).unwrap();
    let p99 = model.frame_change_p99;
    let (mut jarring, mut found_jarring, mut found, mut found_at_boundaries) = (0, 0, 0, 0);
    for pair in takes.windows(2) {
        // Chunks of 40 frames (1.3 s) of two takes, alternated: every chunk a new run.
        let chunks = |take: &Clip| -> Vec<Vec<choreo_motion::Pose>> {
            take.poses
                .chunks(40)
                .filter(|c| c.len() == 40)
                .map(<[_]>::to_vec)
                .collect()
        };
        let (a, b) = (chunks(&pair[0]), chunks(&pair[1]));
        let mut variation = pair[0].clone();
        variation.poses = a
            .iter()
            .zip(&b)
            .flat_map(|(x, y)| x.iter().chain(y).cloned())
            .collect();
        let boundaries: Vec<usize> = (1..variation.frames() / 40).map(|k| k * 40).collect();
        let seams = choreo_tween::smooth::detect_boundaries_at(p99, &variation);
        for &b in &boundaries {
            let jump = variation.poses[b - 1].largest_joint_change(&variation.poses[b]);
            if jump > 2.0 * p99 * variation.frame_time {
                jarring += 1;
                found_jarring += usize::from(seams.contains(&b));
            }
        }
        found += seams.len();
        found_at_boundaries += seams.iter().filter(|s| boundaries.contains(s)).count();
    }
    println!(
        "{found_jarring} of {jarring} jarring boundaries found; {found_at_boundaries} of {found} seams at boundaries"
    );
    assert!(jarring >= 40, "{jarring}");
    assert!(found_jarring as f64 >= 0.9 * jarring as f64);
    assert!(found_at_boundaries as f64 >= 0.9 * found as f64);
}

/// The longest run of frames in which no joint turns faster than 0.25 rad/s (seconds),
/// as `choreo eval variation` measures a held pose.
fn longest_hold_s(clip: &Clip) -> f64 {
    let limit = 0.25 * clip.frame_time;
    let (mut longest, mut current) = (0usize, 0usize);
    for pair in clip.poses.windows(2) {
        if pair[0].largest_joint_change(&pair[1]) <= limit {
            current += 1;
            longest = longest.max(current);
        } else {
            current = 0;
        }
    }
    longest as f64 * clip.frame_time
}

/// A variation of take 05_06 (the model learned from the other 13) smoothed by
/// `method`, whose corpus p99 of per-frame change is `change_p99` (radians a second):
/// every boundary, the clip's first and last frames' included, ends within the p99, the
/// root within its p99 speed, no new held pose.
fn check_variation_smoothing(
    takes: &[Clip],
    source: &Clip,
    method: &dyn Inbetween,
    change_p99: f64,
) {
    let threshold = change_p99 * source.frame_time;
    let speed_p99 = root_speed_quantile(takes, 0.99);

    // Runs: 3 frames first, chunks of 20 in a shuffled order, 2 frames last.
    let chunks = [3, 0, 5, 1, 4, 2].map(|k| 40 + k * 20..60 + k * 20);
    let runs: Vec<std::ops::Range<usize>> = std::iter::once(180..183)
        .chain(chunks)
        .chain(std::iter::once(10..12))
        .collect();
    let mut variation = source.clone();
    variation.poses = runs
        .iter()
        .flat_map(|r| source.poses[r.clone()].iter().cloned())
        .collect();
    let mut boundaries = Vec::new();
    let mut start = 0;
    for run in &runs[..runs.len() - 1] {
        start += run.len();
        boundaries.push(start);
    }
    choreo_motion::root::RootPath::Continue.apply(
        &variation.skeleton,
        &mut variation.poses,
        &boundaries,
    );
    let (smoothed, reports) =
        smooth_with(method, change_p99, &variation, &boundaries, None).unwrap();
    assert_eq!(smoothed.frames(), variation.frames());
    // Every boundary is smoothed by a tween, its own or an earlier one's.
    let covered = |b: usize| reports.iter().any(|r| r.first <= b && b <= r.last + 1);
    assert!(boundaries.iter().all(|&b| covered(b)), "{reports:?}");
    for r in &reports {
        for i in r.first.max(1)..=(r.last + 1).min(smoothed.frames() - 1) {
            let change = smoothed.poses[i - 1].largest_joint_change(&smoothed.poses[i]);
            assert!(
                change <= threshold + 1e-9,
                "{}, boundary {}: frame {i} changes {:.2} degrees > p99 {:.2}",
                method.name(),
                r.frame,
                change.to_degrees(),
                threshold.to_degrees()
            );
        }
        let speed = fastest_root_speed(&smoothed, r);
        assert!(
            speed <= speed_p99,
            "boundary {}: the root moves {speed:.3} a second, above the corpus p99 {speed_p99:.3}",
            r.frame
        );
    }
    // The first and last runs are absorbed: the clip still starts and ends on them.
    assert_eq!(smoothed.poses[0], variation.poses[0]);
    assert_eq!(smoothed.poses.last(), variation.poses.last());
    assert!(
        longest_hold_s(&smoothed) <= longest_hold_s(source) + 1e-9,
        "held {} s, the source at most {} s",
        longest_hold_s(&smoothed),
        longest_hold_s(source)
    );
}

#[test]
fn smoothing_a_variation_with_hermite_brings_every_boundary_within_the_corpus_p99_even_at_the_ends()
{
    let dir = choreo_motion::require_mocap!();
    let mut takes = cmu_takes(&dir);
    // Take 05_06 is varied; the model learns the other 13.
    let source = takes.remove(5);
    let tweener = Tweener::new(
        learn(&takes, &LearnOptions::default()).unwrap(),
        TweenOptions::default(),
    );
    check_variation_smoothing(&takes, &source, &tweener, tweener.model.frame_change_p99);
}

#[test]
fn smoothing_a_variation_with_the_default_method_brings_every_boundary_within_the_p99_even_at_the_ends(
) {
    let dir = choreo_motion::require_mocap!();
    let mut takes = cmu_takes(&dir);
    // Take 05_06 is varied; the default method, as the commands open it, learns the
    // other 13 at the source's rate.
    let source = takes.remove(5);
    let tweening = opened(
        &dir,
        DEFAULT_METHOD,
        Some("05_06.amc"),
        1.0 / source.frame_time,
    );
    check_variation_smoothing(
        &takes,
        &source,
        &tweening.smoothing_method(),
        tweening.change_p99(),
    );
}
