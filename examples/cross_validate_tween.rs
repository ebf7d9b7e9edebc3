//! Cross-validates tween settings on a training corpus only (never the test split):
//! leave-one-take-out, with `BLOCKS=K` K folds of consecutive files, or with `FOLDS=K` K folds of the Bandai Namco styles (the third
//! `_` field of each file name, styles dealt round-robin; with `GROUP=content` the
//! second field, what is performed), each held-out fold measured
//! by the harness against the rest, ratios to interpolation pooled over the windows.
//! The numbers of `docs/algorithms.md` ("This session (tweenq)") come from it.
//!
//! ```text
//! cargo run --release --example cross_validate_tween -- loto FILE,FILE,... 5,15,30 SPEC...
//! cargo run --release --example cross_validate_tween -- CORPUS,... TEST,... 30 SPEC...
//! ```
//!
//! A SPEC is `mg` (motion-graph) or `hermite`, then `:key=value` settings (`w` path
//! weight, `ik` 0/1, `short`, `blend`, `cblend` contact blend, `outc` 0/1, `end`,
//! `start`, `gain` hermite's velocity gain, `ikr` 0/1 the foot IK within the joint
//! ranges, `k` paths averaged, `temp` their weights' temperature, `inf` for uniform,
//! `conf` the confident cost per step, `proot` / `ppelvis` / `pjoint` 0/1 the root's,
//! the pelvis's and the other joints' cubic profile learned from the corpus, `pupper`
//! 0/1 each upper-body joint's, used in full up to `pfull` seconds and faded out by
//! `pnone`; `recede` 0/1 the range clamp receding from an unusual A and B; `pivot` 0/1
//! a contact on the toe holding the toe and letting the foot turn; `reach` the hold's
//! reach in body heights, 0 for none; `swing` 0/1 a travelling foot lifted to the
//! corpus's clearance; `turn` 0/1 the root turning the way the path turns it; `bij`
//! 0/1 a hold blended in the leg's joints; `merge` 0/1 close holds of a foot as one;
//! `fturn` 0/1 a held foot turning with the path where the dancer travels; `hoff` 0/1
//! such a foot turning about its toe once the heel is off the floor; `src` 0/1
//! the path's motion or none, the cubic with its own feet held
//! (`motion-graph-ik-only`); `ext` 0/1 a held knee bending no faster than the
//! corpus's 99th percentile of a joint's per-frame change),
//! the graph's `gk` neighbours, `gpen` / `ghold` / `gskip` penalties, `gvel` velocity
//! seconds and `gex` excluded frames (one graph learned per distinct set),
//! `:rootlerp` (the root on the straight line from
//! A to B) or `:tau=S` (the root's context velocity decaying over S seconds).
mod common;

use choreo_eval::{evaluate, Interpolation, Protocol};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::{Clip, Pose};
use choreo_tween::graph::{GraphOptions, MotionGraph};
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::{GraphTweenOptions, GraphTweener, PathSource, TweenOptions, Tweener};
use common::prepared;

struct Variant {
    name: String,
    inner: Box<dyn Inbetween>,
    root_lerp: bool,
    tau: Option<f64>,
}

impl Inbetween for Variant {
    fn name(&self) -> &str {
        &self.name
    }
    fn inbetween(&self, window: &Window) -> Result<Vec<Pose>, InbetweenError> {
        let mut poses = self.inner.inbetween(window)?;
        if self.root_lerp {
            let a = window.context.last().unwrap().root_position;
            let b = window.target.root_position;
            let n = poses.len();
            for (k, p) in poses.iter_mut().enumerate() {
                p.root_position = a.lerp(b, (k + 1) as f64 / (n + 1) as f64);
            }
        }
        if let Some(tau) = self.tau {
            let c = window.context;
            let a = c[c.len() - 1].root_position;
            let prev = c[c.len() - 2].root_position;
            let b = window.target.root_position;
            let n = poses.len();
            let ft = window.frame_time;
            let total = (n + 1) as f64 * ft;
            let v = (a - prev) / ft;
            let chord = (b - a) / total;
            for (k, p) in poses.iter_mut().enumerate() {
                let t = (k + 1) as f64 * ft;
                let u = t / total;
                let h = tau * (1.0 - (-t / tau).exp()) * (1.0 - u);
                p.root_position = a.lerp(b, u) + (v - chord) * h;
            }
        }
        Ok(poses)
    }
}

fn methods(corpus: &[Clip], specs: &[String]) -> Vec<Box<dyn Inbetween>> {
    // One graph per distinct set of graph options among the specs.
    let mut graphs: Vec<(String, MotionGraph)> = Vec::new();
    let mut methods: Vec<Box<dyn Inbetween>> = vec![Box::new(Interpolation)];
    for spec in specs {
        let mut parts = spec.split(':');
        let base = parts.next().unwrap();
        let mut root_lerp = false;
        let mut tau = None;
        let mut g = GraphTweenOptions::default();
        let mut t = TweenOptions::default();
        let mut graph_options = GraphOptions::default();
        for setting in parts {
            if setting == "rootlerp" {
                root_lerp = true;
                continue;
            }
            let (k, v) = setting.split_once('=').unwrap();
            let v: f64 = v.parse().unwrap();
            match k {
                "w" => g.path_weight = v,
                "ik" => g.foot_ik = v != 0.0,
                "short" => g.short_transition_s = v,
                "blend" => g.transition_blend_s = v,
                "cblend" => g.contact_blend_s = v,
                "fade" => g.hold_fade_at_ends = v != 0.0,
                "tob" => g.hold_moves_to_b = v != 0.0,
                "merge" => g.merge_close_holds = v != 0.0,
                "fturn" => g.foot_turns_where_travelling = v != 0.0,
                "hoff" => g.heel_off_pivots_on_toe = v != 0.0,
                "outc" => g.output_contacts = v != 0.0,
                "ikr" => g.ik_within_range = v != 0.0,
                "end" => g.end_weight = v,
                "start" => g.start_weight = v,
                "k" => g.mean_paths = v as usize,
                "temp" => g.mean_temperature = v,
                "conf" => g.confident_step_cost = v,
                "tlo" => g.travel_speed.0 = v,
                "thi" => g.travel_speed.1 = v,
                "proot" => g.learned_root_profile = v != 0.0,
                "pjoint" => g.learned_joint_profile = v != 0.0,
                "ppelvis" => g.learned_pelvis_profile = v != 0.0,
                "pheading" => g.learned_heading_profile = v != 0.0,
                "pupper" => g.learned_upper_body_profile = v != 0.0,
                "pfull" => g.upper_body_profile_fade_s.0 = v,
                "pnone" => g.upper_body_profile_fade_s.1 = v,
                "recede" => g.receding_range = v != 0.0,
                "pivot" => g.toe_pivot = v != 0.0,
                "swing" => g.swing_clearance = v != 0.0,
                "bij" => g.blend_hold_in_joints = v != 0.0,
                "ext" => g.held_knee_step_limit = v != 0.0,
                "turn" => g.turn_as_path = v != 0.0,
                "src" => {
                    g.source = if v != 0.0 {
                        PathSource::HeldStart
                    } else {
                        PathSource::Graph
                    }
                }
                "reach" => g.hold_reach = if v > 0.0 { v } else { f64::INFINITY },
                "gain" => t.velocity_gain = v,
                "tau" => tau = Some(v),
                "gk" => graph_options.neighbours = v as usize,
                "gpen" => graph_options.transition_penalty = v,
                "ghold" => graph_options.hold_penalty = v,
                "gskip" => graph_options.skip_penalty = v,
                "gvel" => graph_options.velocity_seconds = v,
                "gex" => graph_options.exclusion_frames = v as usize,
                _ => panic!("unknown setting {k}"),
            }
        }
        let inner: Box<dyn Inbetween> = match base {
            "mg" => {
                let key = format!("{graph_options:?}");
                let graph = match graphs.iter().find(|(k, _)| *k == key) {
                    Some((_, graph)) => graph.clone(),
                    None => {
                        let graph = MotionGraph::learn(corpus, &graph_options).unwrap();
                        graphs.push((key, graph.clone()));
                        graph
                    }
                };
                Box::new(GraphTweener::new(graph, g))
            }
            _ => Box::new(Tweener::new(
                learn(corpus, &LearnOptions::default()).unwrap(),
                t,
            )),
        };
        methods.push(Box::new(Variant {
            name: spec.clone(),
            inner,
            root_lerp,
            tau,
        }));
    }
    methods
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args[0] == "loto" {
        let protocol = Protocol {
            lengths: args[2].split(',').map(|s| s.parse().unwrap()).collect(),
            ..Protocol::default()
        };
        let files: Vec<&str> = args[1].split(',').collect();
        let all = prepared(&args[1], &protocol);
        // Fold of each clip: FOLDS=K groups by the style (3rd '_' field of the name), round-robin.
        let folds: usize = std::env::var("FOLDS")
            .ok()
            .map(|v| v.parse().unwrap())
            .unwrap_or(0);
        // BLOCKS=K: K folds of consecutive files (takes recorded one after another, as
        // the held-out test takes follow the training takes).
        let blocks: usize = std::env::var("BLOCKS")
            .ok()
            .map(|v| v.parse().unwrap())
            .unwrap_or(0);
        let fold_of: Vec<usize> = if blocks > 0 {
            (0..all.len()).map(|i| i * blocks / all.len()).collect()
        } else if folds == 0 {
            (0..all.len()).collect()
        } else {
            // GROUP=content folds by what is performed (the 2nd field: walk, bow, ...)
            // instead of the style.
            let field = if std::env::var("GROUP").is_ok_and(|g| g == "content") {
                1
            } else {
                2
            };
            let styles: Vec<String> = files
                .iter()
                .map(|f| {
                    f.rsplit('/')
                        .next()
                        .unwrap()
                        .split('_')
                        .nth(field)
                        .unwrap()
                        .to_string()
                })
                .collect();
            let mut distinct = styles.clone();
            distinct.sort();
            distinct.dedup();
            styles
                .iter()
                .map(|s| distinct.iter().position(|d| d == s).unwrap() % folds)
                .collect()
        };
        let fold_count = fold_of.iter().max().unwrap() + 1;
        let specs = &args[3..];
        // (method, n) -> sums [w, l2q, l2p, npss, skate, range, jump]; truth per n.
        let mut sums: std::collections::BTreeMap<(usize, usize), [f64; 7]> = Default::default();
        let mut truth: std::collections::BTreeMap<usize, [f64; 4]> = Default::default();
        let mut names = vec!["interp".to_string()];
        names.extend(specs.iter().cloned());
        for held in 0..fold_count {
            let corpus: Vec<Clip> = all
                .iter()
                .enumerate()
                .filter(|(i, _)| fold_of[*i] != held)
                .map(|(_, c)| c.clone())
                .collect();
            let test: Vec<Clip> = all
                .iter()
                .enumerate()
                .filter(|(i, _)| fold_of[*i] == held)
                .map(|(_, c)| c.clone())
                .collect();
            let ms = methods(&corpus, specs);
            let refs: Vec<&dyn Inbetween> = ms.iter().map(|m| m.as_ref()).collect();
            let Ok(report) = evaluate(&refs, &corpus, &test, &protocol) else {
                continue;
            };
            let w = report.protocol.windows as f64;
            for r in &report.results {
                let m = names.iter().position(|n| *n == r.method).unwrap();
                let e = sums.entry((r.length, m)).or_default();
                e[0] += w;
                e[1] += w * r.l2q.unwrap_or(0.0);
                e[2] += w * r.l2p.unwrap_or(0.0);
                e[3] += w * r.npss.unwrap_or(0.0);
                e[4] += w * r.foot_skate.unwrap_or(0.0);
                e[5] += w * r.range_violations.unwrap_or(0.0);
                e[6] += w * r.end_jump_ratio.unwrap_or(0.0);
            }
            for t in &report.reference {
                let e = truth.entry(t.length).or_default();
                e[0] += w;
                e[1] += w * t.foot_skate.unwrap_or(0.0);
                e[2] += w * t.range_violations.unwrap_or(0.0);
                e[3] += w * t.end_jump_ratio.unwrap_or(0.0);
            }
        }
        println!(
            "| method | n | L2Q/i | L2P/i | NPSS/i | skate/truth | range (truth) | jump (truth) |"
        );
        for (&(n, m), e) in &sums {
            let i = sums[&(n, 0)];
            let t = truth[&n];
            println!(
                "| {} | {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} ({:.4}) | {:.2} ({:.2}) |",
                names[m],
                n,
                e[1] / i[1],
                e[2] / i[2],
                e[3] / i[3],
                (e[4] / e[0]) / (t[1] / t[0]),
                e[5] / e[0],
                t[2] / t[0],
                e[6] / e[0],
                t[3] / t[0]
            );
        }
        return;
    }
    let protocol = Protocol {
        lengths: args[2].split(',').map(|s| s.parse().unwrap()).collect(),
        ..Protocol::default()
    };
    let corpus = prepared(&args[0], &protocol);
    let test = prepared(&args[1], &protocol);
    let methods = methods(&corpus, &args[3..]);
    let refs: Vec<&dyn Inbetween> = methods.iter().map(|m| m.as_ref()).collect();
    let report = evaluate(&refs, &corpus, &test, &protocol).unwrap();
    println!("{}", report.markdown());
    if let Ok(path) = std::env::var("WINDOWS_JSON") {
        std::fs::write(path, serde_json::to_string(&report).unwrap()).unwrap();
    }
    // The ratios to interp's again, to four places, and skating to the truth's.
    println!("| method | n | L2Q/i | L2P/i | NPSS/i | skate/truth |");
    for r in &report.results {
        let interp = report
            .results
            .iter()
            .find(|i| i.method == "interp" && i.length == r.length)
            .unwrap();
        let truth = report
            .reference
            .iter()
            .find(|t| t.length == r.length)
            .unwrap();
        let ratio = |a: Option<f64>, b: Option<f64>| a.unwrap_or(f64::NAN) / b.unwrap_or(f64::NAN);
        println!(
            "| {} | {} | {:.4} | {:.4} | {:.4} | {:.4} |",
            r.method,
            r.length,
            ratio(r.l2q, interp.l2q),
            ratio(r.l2p, interp.l2p),
            ratio(r.npss, interp.npss),
            ratio(r.foot_skate, truth.foot_skate)
        );
    }
}
