//! The step scan of `docs/evaluation.md`: for every test window, the largest
//! single-frame change of any joint's global rotation across a method's transition
//! (from A through the generated frames into B) against the truth's largest over the
//! same frames. Pops, a joint snapping in one frame where the dancer moves smoothly,
//! show here where the pooled errors hide them.
//!
//! ```text
//! cargo run --release --example step_scan -- CORPUS,... TEST,... 5,15,30 [METHOD] [WORST]
//! ```
//!
//! Prints, per length, how many windows step above 1.5 times the truth's largest (and
//! of those, how many above 20 degrees), then the `WORST` (default 10) windows stepping
//! above 20 degrees by that ratio: clip, first frame, A's time, joint, the frame the
//! step ends on (1 is the first generated frame, n + 1 is B), the method's and the
//! truth's step, and the corpus's 99th percentile of that joint's step (a step above it
//! is one the corpus rarely makes; one below it may be the corpus's own quick move). With `DETAIL=CLIP@START` (a clip's name and a window's first frame)
//! the steps of that window's worst joint are printed frame by frame, the method's
//! beside the truth's.
mod common;

use choreo_eval::{extract_windows, Protocol};
use choreo_motion::quat::angle_between;
use choreo_motion::stats::nearest_rank;
use choreo_motion::{forward_kinematics, Clip, Pose, Skeleton};
use choreo_tween::method::learn_method;
use common::prepared;

/// Each joint's global rotation step in degrees between consecutive frames:
/// `steps[frame - 1][joint]` ends on `frame`.
fn global_steps(skeleton: &Skeleton, frames: &[&Pose]) -> Vec<Vec<f64>> {
    let globals: Vec<Vec<_>> = frames
        .iter()
        .map(|pose| forward_kinematics(skeleton, pose))
        .collect();
    globals
        .windows(2)
        .map(|pair| {
            pair[0]
                .iter()
                .zip(&pair[1])
                .map(|(before, after)| angle_between(before.rotation, after.rotation).to_degrees())
                .collect()
        })
        .collect()
}

/// The largest of `steps`: (degrees, joint, the frame the step ends on).
fn largest(steps: &[Vec<f64>]) -> (f64, usize, usize) {
    let mut largest = (0.0, 0, 0);
    for (frame, joints) in steps.iter().enumerate() {
        for (joint, &step) in joints.iter().enumerate() {
            if step > largest.0 {
                largest = (step, joint, frame + 1);
            }
        }
    }
    largest
}

struct Found {
    clip: String,
    start: usize,
    joint: String,
    frame: usize,
    step: f64,
    truth: f64,
    /// The corpus's 99th percentile of that joint's step.
    corpus_p99: f64,
}

/// Each joint's 99th percentile of its global rotation step over the corpus's frames.
fn corpus_step_p99(corpus: &[Clip]) -> Vec<f64> {
    let joints = corpus[0].skeleton.len();
    let mut per_joint: Vec<Vec<f64>> = vec![Vec::new(); joints];
    for clip in corpus {
        let frames: Vec<&Pose> = clip.poses.iter().collect();
        for steps in global_steps(&clip.skeleton, &frames) {
            for (joint, step) in steps.into_iter().enumerate() {
                per_joint[joint].push(step);
            }
        }
    }
    per_joint
        .into_iter()
        .map(|mut steps| nearest_rank(&mut steps, 0.99).unwrap_or(0.0))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        eprintln!("usage: step_scan CORPUS,... TEST,... 5,15,30 [METHOD] [WORST]");
        std::process::exit(2);
    }
    let protocol = Protocol {
        lengths: args[2]
            .split(',')
            .map(|n| n.parse().expect("a length"))
            .collect(),
        ..Protocol::default()
    };
    let method_name = args.get(3).map_or("motion-graph", String::as_str);
    let worst: usize = args.get(4).map_or(10, |w| w.parse().expect("a count"));
    let corpus = prepared(&args[0], &protocol);
    let test = prepared(&args[1], &protocol);
    let method = learn_method(method_name, &corpus).expect("the method learns");
    let windows = extract_windows(&test, &protocol);
    let context = protocol.context;
    let detail = std::env::var("DETAIL").ok();
    let corpus_p99 = corpus_step_p99(&corpus);
    for &n in &protocol.lengths {
        let mut found = Vec::new();
        for extracted in &windows {
            let clip = &test[extracted.clip];
            let window = extracted.in_between(clip, context, n);
            let Ok(generated) = method.inbetween(&window) else {
                continue;
            };
            fn span<'a>(a: &'a Pose, middle: &'a [Pose], b: &'a Pose) -> Vec<&'a Pose> {
                std::iter::once(a)
                    .chain(middle)
                    .chain(std::iter::once(b))
                    .collect()
            }
            let (a, b) = (
                &extracted.frames[context - 1],
                &extracted.frames[context + n],
            );
            let steps = global_steps(&clip.skeleton, &span(a, &generated, b));
            let truth = &extracted.frames[context..context + n];
            let truth_steps = global_steps(&clip.skeleton, &span(a, truth, b));
            let (step, joint, frame) = largest(&steps);
            let (truth_step, _, _) = largest(&truth_steps);
            if detail.as_deref() == Some(&format!("{}@{}", clip.name, extracted.start)) {
                let name = &clip.skeleton.joints()[joint].name;
                println!(
                    "{}@{} n = {n}, {name}: frame, step, truth's step",
                    clip.name, extracted.start
                );
                for (f, (ours, truths)) in steps.iter().zip(&truth_steps).enumerate() {
                    println!("  {:2} {:6.1} {:6.1}", f + 1, ours[joint], truths[joint]);
                }
            }
            found.push(Found {
                clip: clip.name.clone(),
                start: extracted.start,
                joint: clip.skeleton.joints()[joint].name.clone(),
                frame,
                step,
                truth: truth_step,
                corpus_p99: corpus_p99[joint],
            });
        }
        let ratio = |f: &Found| f.step / f.truth.max(1e-9);
        let above: Vec<&Found> = found.iter().filter(|f| ratio(f) > 1.5).collect();
        let above_20 = above.iter().filter(|f| f.step > 20.0).count();
        let beyond_corpus = above.iter().filter(|f| f.step > f.corpus_p99).count();
        println!(
            "n = {n}: {} of {} windows above 1.5 times the truth's largest step ({above_20} of them above 20 degrees, {beyond_corpus} above the corpus's 99th percentile of the joint's step)",
            above.len(),
            found.len()
        );
        found.retain(|f| f.step > 20.0);
        found.sort_by(|a, b| ratio(b).total_cmp(&ratio(a)));
        for f in found.iter().take(worst) {
            println!(
                "  {:.2}x  {}@{} (A at {:.2} s)  {} frame {}: {:.1} deg, truth {:.1}, corpus p99 {:.1}",
                ratio(f),
                f.clip,
                f.start,
                (f.start + context - 1) as f64 / protocol.fps,
                f.joint,
                f.frame,
                f.step,
                f.truth,
                f.corpus_p99
            );
        }
    }
}
