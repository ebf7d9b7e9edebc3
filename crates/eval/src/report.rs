//! The evaluation's report: its JSON form, its markdown tables, and the published
//! LAFAN1 numbers to read ours against (as ratios to interpolation on the same windows).

use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// How the windows were taken, and from which clips.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProtocolSummary {
    pub fps: f64,
    pub context: usize,
    pub offset: usize,
    pub window_frames: usize,
    /// Test windows (the same for every length).
    pub windows: usize,
    /// Training windows the normalisation statistics came from.
    pub training_windows: usize,
    pub corpus: Vec<String>,
    pub test: Vec<String>,
    /// The skeleton's joints, in the order of [`MethodResult::npss_by_joint`].
    #[serde(default)]
    pub joints: Vec<String>,
}

/// One method at one transition length. A metric is None (null in JSON) when the
/// method succeeded on no window, or the skeleton has nothing to judge it by (no feet).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodResult {
    pub method: String,
    pub length: usize,
    pub l2q: Option<f64>,
    pub l2p: Option<f64>,
    pub npss: Option<f64>,
    /// NPSS of each joint's global quaternion alone, in [`ProtocolSummary::joints`]
    /// order (empty when the method succeeded on no window). Every joint weighs the
    /// same in `npss` (a unit quaternion's power over n frames is n squared), so `npss`
    /// is these values' mean.
    #[serde(default)]
    pub npss_by_joint: Vec<f64>,
    /// Fraction of transition frames in which a foot skates.
    pub foot_skate: Option<f64>,
    /// Mean horizontal slide of skating feet per transition frame, in percent of height.
    pub foot_slide: Option<f64>,
    /// Fraction of (frame, non-root joint) pairs outside the corpus's rotation range.
    pub range_violations: Option<f64>,
    /// Mean over windows of the larger end jump over the corpus's 99th percentile.
    pub end_jump_ratio: Option<f64>,
    /// Fraction of windows for which the method returned a transition.
    pub success: f64,
    /// Mean wall time of one `inbetween` call, in milliseconds.
    pub ms_per_transition: f64,
    /// Median wall time of one call: robust to the odd call preempted by other work.
    pub ms_median: f64,
    /// Each window the method succeeded on, in the order measured: where its NPSS and
    /// L2P come from. Every window weighs the same in `npss` (as every joint does), so
    /// `npss` is these windows' mean.
    #[serde(default)]
    pub windows: Vec<WindowScore>,
}

/// Each of `windows` beside the window of `reference` taken at the same place (clip and
/// start), in `windows`' order; windows `reference` lacks are left out: the windows two
/// methods (or a method and the truth) both succeeded on.
pub fn paired_windows<'a>(
    windows: &'a [WindowScore],
    reference: &'a [WindowScore],
) -> Vec<(&'a WindowScore, &'a WindowScore)> {
    let by_place = windows_by_place(reference);
    windows
        .iter()
        .filter_map(|w| by_place.get(&(w.clip.as_str(), w.start)).map(|b| (w, *b)))
        .collect()
}

/// `windows` by where each was taken (clip and start).
fn windows_by_place(
    windows: &[WindowScore],
) -> std::collections::HashMap<(&str, usize), &WindowScore> {
    windows
        .iter()
        .map(|w| ((w.clip.as_str(), w.start), w))
        .collect()
}

/// What windows are ranked by in [`Report::worst_windows_markdown`].
type WindowKey<'a> = dyn Fn(&WindowScore) -> f64 + 'a;

/// One test window's scores for one method at one length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindowScore {
    /// The test clip's name.
    pub clip: String,
    /// The window's first frame in the clip, at the protocol's rate (the in-between
    /// starts `context` frames later).
    pub start: usize,
    pub npss: f64,
    pub l2p: f64,
    /// 0 in reports written before it was recorded.
    #[serde(default)]
    pub l2q: f64,
    /// The fraction of the window's transition frames in which a foot skates (None
    /// where the skeleton has no feet to judge, and in older reports). Every window has
    /// as many frames, so a method's `foot_skate` is these values' mean.
    #[serde(default)]
    pub foot_skate: Option<f64>,
}

/// The ground truth's own plausibility on the same windows: what real motion scores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthReference {
    pub length: usize,
    pub foot_skate: Option<f64>,
    pub foot_slide: Option<f64>,
    pub range_violations: Option<f64>,
    pub end_jump_ratio: Option<f64>,
    /// Every window, the truth scored as a method (its L2Q, L2P and NPSS are 0), for
    /// its skating window by window; empty in older reports.
    #[serde(default)]
    pub windows: Vec<WindowScore>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub protocol: ProtocolSummary,
    pub results: Vec<MethodResult>,
    pub reference: Vec<TruthReference>,
}

/// A published LAFAN1 result: (length, L2Q, L2P, NPSS).
pub struct Published {
    pub method: &'static str,
    pub results: &'static [(usize, f64, f64, f64)],
}

/// Harvey et al. 2020 and later work, on LAFAN1 (background.md, section 3).
pub const LAFAN1_PUBLISHED: [Published; 5] = [
    Published {
        method: "zero-velocity",
        results: &[
            (5, 0.56, 1.52, 0.0053),
            (15, 1.10, 3.69, 0.0522),
            (30, 1.51, 6.60, 0.2318),
        ],
    },
    Published {
        method: "interpolation",
        results: &[
            (5, 0.22, 0.37, 0.0023),
            (15, 0.62, 1.25, 0.0391),
            (30, 0.98, 2.32, 0.2013),
        ],
    },
    Published {
        method: "ERD-QV (2020)",
        results: &[(30, 0.69, 1.28, 0.1328)],
    },
    Published {
        method: "two-stage transformer (2022)",
        results: &[
            (5, 0.10, 0.10, 0.0011),
            (15, 0.28, 0.39, 0.0188),
            (30, 0.54, 0.89, 0.1124),
        ],
    },
    Published {
        method: "delta-interpolator (2022)",
        results: &[
            (5, 0.11, 0.13, 0.0014),
            (15, 0.32, 0.47, 0.0217),
            (30, 0.57, 1.00, 0.1217),
        ],
    },
];

/// Which published row a method of ours corresponds to.
fn published_name(method: &str) -> Option<&'static str> {
    match method {
        "zero" => Some("zero-velocity"),
        "interp" => Some("interpolation"),
        _ => None,
    }
}

fn published(method: &str, length: usize) -> Option<(f64, f64, f64)> {
    LAFAN1_PUBLISHED
        .iter()
        .find(|p| p.method == method)?
        .results
        .iter()
        .find(|r| r.0 == length)
        .map(|r| (r.1, r.2, r.3))
}

/// A table's header: the `leading` columns, then one column per method, and the
/// separator line.
fn method_columns(out: &mut String, leading: &[&str], methods: &[&MethodResult]) {
    out.push('|');
    for column in leading
        .iter()
        .copied()
        .chain(methods.iter().map(|r| r.method.as_str()))
    {
        let _ = write!(out, " {column} |");
    }
    out.push_str("\n|");
    out.push_str(&"---|".repeat(leading.len() + methods.len()));
    out.push('\n');
}

fn cell(value: Option<f64>, digits: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => Some(a / b),
        _ => None,
    }
}

/// What each number of a report's JSON measures, and in which unit, by key (written
/// into the file beside the numbers: [`ReportFile`]).
pub const REPORT_UNITS: [(&str, &str); 13] = [
    ("start", "a window's first frame in its test clip, counted at the protocol's fps; the in-between's first frame is start + context"),
    ("l2q", "LAFAN1 L2Q: per in-between frame, the L2 norm over every joint's global quaternion components (each put in the truth's hemisphere), mean over frames and windows; unitless"),
    ("l2p", "LAFAN1 L2P: the same over global joint positions, each coordinate z-scored with the training windows' mean and deviation; unitless"),
    ("npss", "normalised power spectrum similarity of the global quaternions over the in-between frames, weighted by the truth's power; unitless, 0 for the truth's own spectrum"),
    ("npss_by_joint", "npss of each joint's quaternion alone, in protocol.joints order"),
    ("foot_skate", "fraction (0 to 1) of in-between frames in which a foot joint (l_ankle, l_toe, r_ankle, r_toe) skates: within 0.02 body heights of its floor in both frames of a step and moving faster than 0.1 body heights per second horizontally"),
    ("foot_slide", "horizontal distance slid by skating foot joints per in-between frame, in percent of the body's height"),
    ("range_violations", "fraction (0 to 1) of (in-between frame, non-root joint) pairs whose local rotation is outside the training corpus's range"),
    ("end_jump_ratio", "the larger end jump (the largest local rotation change from A to the first frame, or from the last to B) over the training corpus's 99th percentile of per-frame change at the protocol's fps, mean over windows; 1 is the p99"),
    ("success", "fraction (0 to 1) of windows for which the method returned n finite frames"),
    ("ms_per_transition", "mean wall time of one inbetween call, milliseconds, single-threaded"),
    ("ms_median", "median wall time of one inbetween call, milliseconds"),
    ("reference", "the ground truth scored on the same windows: its plausibility measures (its l2q, l2p and npss are 0, the truth against itself)"),
];

/// A report whose JSON says what each of its numbers measures: [`Report`] by
/// [`REPORT_UNITS`], [`crate::variation::VariationReport`] by
/// [`crate::variation::VARIATION_UNITS`].
pub trait DescribedReport: Serialize {
    /// (key, what it measures and in which unit), for every key the report writes.
    const UNITS: &'static [(&'static str, &'static str)];
}

impl DescribedReport for Report {
    const UNITS: &'static [(&'static str, &'static str)] = &REPORT_UNITS;
}

/// A report as `choreo eval inbetween --json` and `choreo eval variation --json` write
/// it: the report's fields, what each measures (`units`), and the bootstrap's
/// intervals when they were asked for.
#[derive(Debug, Serialize)]
pub struct ReportFile<'a, R: DescribedReport> {
    #[serde(flatten)]
    pub report: &'a R,
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap: Option<&'a crate::intervals::Bootstrap>,
}

impl<'a, R: DescribedReport> ReportFile<'a, R> {
    pub fn new(report: &'a R, bootstrap: Option<&'a crate::intervals::Bootstrap>) -> Self {
        ReportFile {
            report,
            units: R::UNITS.iter().copied().collect(),
            bootstrap,
        }
    }
}

impl Report {
    /// The row of one method at one length.
    pub fn result(&self, method: &str, length: usize) -> Option<&MethodResult> {
        self.results
            .iter()
            .find(|r| r.method == method && r.length == length)
    }

    /// Lengths in the order measured.
    pub fn lengths(&self) -> Vec<usize> {
        let mut lengths: Vec<usize> = Vec::new();
        for r in &self.results {
            if !lengths.contains(&r.length) {
                lengths.push(r.length);
            }
        }
        lengths
    }

    /// The results table, and, when interpolation was measured, every method's ratio to
    /// it beside the published LAFAN1 ratios.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let p = &self.protocol;
        let _ = writeln!(
            out,
            "{} test windows ({} frames every {} at {} fps, {} context frames); statistics from {} training windows.\n",
            p.windows, p.window_frames, p.offset, p.fps, p.context, p.training_windows
        );
        out.push_str("| method | n | L2Q | L2P | NPSS | foot skate | foot slide (% height/frame) | range violations | end jump / p99 | success | ms/transition |\n");
        out.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
        for n in self.lengths() {
            for r in self.results.iter().filter(|r| r.length == n) {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.3} |",
                    r.method,
                    n,
                    cell(r.l2q, 3),
                    cell(r.l2p, 3),
                    cell(r.npss, 4),
                    cell(r.foot_skate, 3),
                    cell(r.foot_slide, 3),
                    cell(r.range_violations, 4),
                    cell(r.end_jump_ratio, 2),
                    r.success,
                    r.ms_per_transition
                );
            }
            if let Some(t) = self.reference.iter().find(|t| t.length == n) {
                let _ = writeln!(
                    out,
                    "| (ground truth) | {} | - | - | - | {} | {} | {} | {} | - | - |",
                    n,
                    cell(t.foot_skate, 3),
                    cell(t.foot_slide, 3),
                    cell(t.range_violations, 4),
                    cell(t.end_jump_ratio, 2)
                );
            }
        }
        if self.results.iter().any(|r| r.method == "interp") {
            out.push_str("\nRatios to interpolation on the same windows (ours), beside the published LAFAN1 ratios:\n\n");
            out.push_str("| method | n | L2Q ours | L2Q LAFAN1 | L2P ours | L2P LAFAN1 | NPSS ours | NPSS LAFAN1 |\n");
            out.push_str("|---|---|---|---|---|---|---|---|\n");
            for n in self.lengths() {
                let Some(base) = self.result("interp", n) else {
                    continue;
                };
                let lafan_base = published("interpolation", n);
                for r in self.results.iter().filter(|r| r.length == n) {
                    let lafan = published_name(&r.method).and_then(|name| published(name, n));
                    let lafan_ratio = |pick: fn((f64, f64, f64)) -> f64| match (lafan, lafan_base) {
                        (Some(a), Some(b)) => Some(pick(a) / pick(b)),
                        _ => None,
                    };
                    let _ = writeln!(
                        out,
                        "| {} | {} | {} | {} | {} | {} | {} | {} |",
                        r.method,
                        n,
                        cell(ratio(r.l2q, base.l2q), 2),
                        cell(lafan_ratio(|v| v.0), 2),
                        cell(ratio(r.l2p, base.l2p), 2),
                        cell(lafan_ratio(|v| v.1), 2),
                        cell(ratio(r.npss, base.npss), 2),
                        cell(lafan_ratio(|v| v.2), 2),
                    );
                }
                for entry in LAFAN1_PUBLISHED.iter().skip(2) {
                    if let (Some(v), Some(b)) = (published(entry.method, n), lafan_base) {
                        let _ = writeln!(
                            out,
                            "| {} (published) | {} | - | {:.2} | - | {:.2} | - | {:.2} |",
                            entry.method,
                            n,
                            v.0 / b.0,
                            v.1 / b.1,
                            v.2 / b.2
                        );
                    }
                }
            }
        }
        out
    }

    /// Per length and method, two tables of `count` windows each: those of highest
    /// NPSS (where the method's NPSS comes from) and, beside interpolation, those on
    /// which its NPSS most exceeds interpolation's on the same window (where it loses
    /// to it). Each row: the clip, the second at which the in-between starts, the NPSS
    /// and L2P beside interpolation's, and the window's share of the method's NPSS
    /// (each window weighs `1 / windows`): its NPSS, or its excess over interp's.
    pub fn worst_windows_markdown(&self, count: usize) -> String {
        let mut out = String::new();
        let p = &self.protocol;
        for n in self.lengths() {
            let base = self.result("interp", n);
            let base_windows = base
                .map(|b| windows_by_place(&b.windows))
                .unwrap_or_default();
            let of_base = |w: &WindowScore| base_windows.get(&(w.clip.as_str(), w.start)).copied();
            for r in self.results.iter().filter(|r| r.length == n) {
                if r.windows.is_empty() {
                    continue;
                }
                let total = r.npss.unwrap_or(0.0) * r.windows.len() as f64;
                let excess = |w: &WindowScore| w.npss - of_base(w).map_or(0.0, |b| b.npss);
                let own = |w: &WindowScore| w.npss;
                let mut orders: Vec<(&str, &WindowKey)> = vec![("of highest NPSS", &own)];
                if base.is_some() && r.method != "interp" {
                    orders.push(("on which its NPSS most exceeds interp's", &excess));
                }
                for (title, key) in orders {
                    let mut ranked: Vec<&WindowScore> = r.windows.iter().collect();
                    ranked.sort_by(|x, y| key(y).total_cmp(&key(x)));
                    let _ = writeln!(
                        out,
                        "\n{} at n = {n}: the {} windows of {} {title}:\n",
                        r.method,
                        count.min(ranked.len()),
                        r.windows.len(),
                    );
                    out.push_str("| clip | in-between from (s) | NPSS | interp NPSS | % of its NPSS | L2P | interp L2P |\n");
                    out.push_str("|---|---|---|---|---|---|---|\n");
                    for w in ranked.into_iter().take(count) {
                        let b = of_base(w);
                        let share = (total > 0.0).then(|| key(w) / total);
                        let _ = writeln!(
                            out,
                            "| {} | {:.2} | {} | {} | {} | {} | {} |",
                            w.clip,
                            (w.start + p.context) as f64 / p.fps,
                            cell(Some(w.npss), 4),
                            cell(b.map(|b| b.npss), 4),
                            share.map_or("-".into(), |s| format!("{:+.1}%", 100.0 * s)),
                            cell(Some(w.l2p), 3),
                            cell(b.map(|b| b.l2p), 3),
                        );
                    }
                }
            }
        }
        out
    }

    /// Per length, each test clip's windows beside interpolation: how many, the clip's
    /// share of interp's NPSS, and each other method's NPSS ratio to interp's on the
    /// clip's windows and, in brackets, on every other clip's (how much of a ratio one
    /// take decides). Empty without interp.
    pub fn by_clip_markdown(&self) -> String {
        let mut out = String::new();
        for n in self.lengths() {
            let Some(base) = self.result("interp", n) else {
                continue;
            };
            let others: Vec<&MethodResult> = self
                .results
                .iter()
                .filter(|r| r.length == n && r.method != "interp" && !r.windows.is_empty())
                .collect();
            let mut clips: Vec<&str> = base.windows.iter().map(|w| w.clip.as_str()).collect();
            clips.sort_unstable();
            clips.dedup();
            let base_total: f64 = base.windows.iter().map(|w| w.npss).sum();
            let _ = writeln!(
                out,
                "\nNPSS by test clip at n = {n}: each method's ratio to interp's on the clip's \
                 windows (in brackets: on every other clip's):\n"
            );
            method_columns(
                &mut out,
                &["clip", "windows", "share of interp's NPSS"],
                &others,
            );
            // Each method's windows beside interp's, paired once for every clip.
            let pairs: Vec<Vec<(&WindowScore, &WindowScore)>> = others
                .iter()
                .map(|r| paired_windows(&r.windows, &base.windows))
                .collect();
            for clip in clips {
                let on_clip = |w: &&WindowScore| w.clip == clip;
                let windows = base.windows.iter().filter(on_clip).count();
                let base_clip: f64 = base.windows.iter().filter(on_clip).map(|w| w.npss).sum();
                let share = ratio(Some(100.0 * base_clip), Some(base_total));
                let _ = write!(out, "| {clip} | {windows} | {}% |", cell(share, 1));
                for paired in &pairs {
                    // Sums over the windows both measured, on the clip and off it.
                    let (mut inside, mut outside) = ([0.0; 2], [0.0; 2]);
                    for &(w, b) in paired {
                        let sums = if w.clip == clip {
                            &mut inside
                        } else {
                            &mut outside
                        };
                        sums[0] += w.npss;
                        sums[1] += b.npss;
                    }
                    let _ = write!(
                        out,
                        " {} ({}) |",
                        cell(ratio(Some(inside[0]), Some(inside[1])), 3),
                        cell(ratio(Some(outside[0]), Some(outside[1])), 3)
                    );
                }
                out.push('\n');
            }
        }
        out
    }

    /// Per length, each joint's NPSS for every method (rows: joints, then their mean,
    /// which is the method's NPSS), and, when interpolation was measured, its ratio to
    /// interpolation's for the same joint: where a method gains or loses.
    pub fn npss_by_joint_markdown(&self) -> String {
        let mut out = String::new();
        let joints = &self.protocol.joints;
        for n in self.lengths() {
            let rows: Vec<&MethodResult> = self
                .results
                .iter()
                .filter(|r| r.length == n && r.npss_by_joint.len() == joints.len())
                .collect();
            if rows.is_empty() || joints.is_empty() {
                continue;
            }
            let base = self
                .result("interp", n)
                .filter(|b| b.npss_by_joint.len() == joints.len());
            let _ = writeln!(
                out,
                "\nNPSS by joint at n = {n}{}:\n",
                if base.is_some() {
                    " (in brackets: the ratio to interp's for the same joint)"
                } else {
                    ""
                }
            );
            method_columns(&mut out, &["joint"], &rows);
            let line = |out: &mut String, label: &str, value: &dyn Fn(&MethodResult) -> f64| {
                let _ = write!(out, "| {label} |");
                for r in &rows {
                    let v = value(r);
                    match base {
                        Some(b) if r.method != "interp" => {
                            let _ = write!(
                                out,
                                " {} ({}) |",
                                cell(Some(v), 4),
                                cell(ratio(Some(v), Some(value(b))), 2)
                            );
                        }
                        _ => {
                            let _ = write!(out, " {} |", cell(Some(v), 4));
                        }
                    }
                }
                out.push('\n');
            };
            for (j, name) in joints.iter().enumerate() {
                line(&mut out, name, &|r: &MethodResult| r.npss_by_joint[j]);
            }
            line(&mut out, "(mean: the NPSS)", &|r: &MethodResult| {
                r.npss_by_joint.iter().sum::<f64>() / r.npss_by_joint.len() as f64
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(method: &str, length: usize, l2p: f64) -> MethodResult {
        MethodResult {
            method: method.into(),
            length,
            l2q: Some(1.0),
            l2p: Some(l2p),
            npss: Some(0.1),
            npss_by_joint: vec![0.05, 0.15],
            foot_skate: None,
            foot_slide: None,
            range_violations: Some(0.0),
            end_jump_ratio: Some(1.0),
            success: 1.0,
            ms_per_transition: 0.01,
            ms_median: 0.01,
            windows: vec![],
        }
    }

    fn windows(npss: [f64; 3]) -> Vec<WindowScore> {
        npss.iter()
            .enumerate()
            .map(|(i, &npss)| WindowScore {
                clip: "take".into(),
                start: 40 * i,
                npss,
                l2p: 1.0 + i as f64,
                l2q: 1.0,
                foot_skate: None,
            })
            .collect()
    }

    #[test]
    fn by_clip_gives_each_takes_share_and_the_ratio_on_it_and_off_it() {
        let mut interp = row("interp", 30, 1.0);
        interp.windows = windows([0.2, 0.2, 0.6]);
        interp.windows[2].clip = "dance".into();
        let mut mg = row("motion-graph", 30, 1.0);
        mg.windows = windows([0.1, 0.3, 0.3]);
        mg.windows[2].clip = "dance".into();
        let report = Report {
            protocol: protocol(),
            results: vec![interp, mg],
            reference: vec![],
        };
        let table = report.by_clip_markdown();
        // dance: 0.6 of interp's 1.0; the method's 0.3 there, 0.4 on take's 0.4.
        assert!(
            table.contains("| dance | 1 | 60.0% | 0.500 (1.000) |"),
            "{table}"
        );
        assert!(
            table.contains("| take | 2 | 40.0% | 1.000 (0.500) |"),
            "{table}"
        );
        assert!(Report {
            results: vec![],
            ..report
        }
        .by_clip_markdown()
        .is_empty());
    }

    #[test]
    fn worst_windows_rank_by_the_excess_over_interp_on_the_same_window() {
        let mut zero = row("zero", 30, 6.0);
        zero.npss = Some(0.15);
        zero.windows = windows([0.3, 0.05, 0.1]);
        let mut interp = row("interp", 30, 2.0);
        interp.windows = windows([0.1, 0.1, 0.1]);
        let report = Report {
            protocol: protocol(),
            results: vec![zero, interp],
            reference: vec![],
        };
        let table = report.worst_windows_markdown(2);
        // The part of the table from `title` to `until`.
        let section = |title: &str, until: &str| -> &str {
            let rest = table
                .split(title)
                .nth(1)
                .unwrap_or_else(|| panic!("{table}"));
            &rest[..rest.find(until).unwrap()]
        };
        let in_order = |text: &str, first: &str, second: &str| {
            let (a, b) = (text.find(first), text.find(second));
            assert!(a.is_some() && b.is_some() && a < b, "{table}");
        };
        // Window 0 (in-between from frame 10, 0.33 s) exceeds by 0.2: 0.2 / (0.15 * 3)
        // of zero's NPSS; window 2 by nothing; window 1 (below interp's) is left out.
        let losses = section("3 on which its NPSS most exceeds interp's:", "interp at n");
        in_order(
            losses,
            "| take | 0.33 | 0.3000 | 0.1000 | +44.4% | 1.000 | 1.000 |",
            "| take | 3.00 | 0.1000 | 0.1000 | +0.0% | 3.000 | 3.000 |",
        );
        assert!(!losses.contains("| take | 1.67 |"), "{table}");
        // Where zero's NPSS comes from: window 0 holds 0.3 / 0.45 of it, then window 2.
        let highest = section(
            "zero at n = 30: the 2 windows of 3 of highest NPSS:",
            "on which",
        );
        in_order(
            highest,
            "| take | 0.33 | 0.3000 | 0.1000 | +66.7% |",
            "| take | 3.00 | 0.1000 | 0.1000 | +22.2% |",
        );
        // Interpolation has its highest, and no comparison with itself.
        assert!(table.contains("interp at n = 30: the 2 windows of 3 of highest NPSS"));
        assert!(!table.contains("interp at n = 30: the 2 windows of 3 on which"));
    }

    /// Three windows on a two-joint skeleton.
    fn protocol() -> ProtocolSummary {
        ProtocolSummary {
            fps: 30.0,
            context: 10,
            offset: 40,
            window_frames: 65,
            windows: 3,
            training_windows: 9,
            corpus: vec![],
            test: vec![],
            joints: vec!["root".into(), "head".into()],
        }
    }

    #[test]
    fn ratios_beside_lafan1() {
        let report = Report {
            protocol: protocol(),
            results: vec![row("zero", 30, 6.0), row("interp", 30, 2.0)],
            reference: vec![],
        };
        let text = report.markdown();
        // Ours: 6 / 2 = 3.00; LAFAN1: 6.60 / 2.32 = 2.84.
        assert!(
            text.contains("| zero | 30 | 1.00 | 1.54 | 3.00 | 2.84 |"),
            "{text}"
        );
        assert!(text.contains("| two-stage transformer (2022) (published) | 30 | - | 0.55 | - | 0.38 | - | 0.56 |"), "{text}");
        let json = serde_json::to_value(&report).unwrap();
        assert!(json["results"][0]["foot_skate"].is_null());
    }

    #[test]
    fn npss_by_joint_table_gives_each_joint_its_ratio_to_interp() {
        let mut zero = row("zero", 30, 6.0);
        zero.npss_by_joint = vec![0.3, 0.1];
        let report = Report {
            protocol: protocol(),
            results: vec![zero, row("interp", 30, 2.0)],
            reference: vec![],
        };
        let table = report.npss_by_joint_markdown();
        assert!(table.contains("| joint | zero | interp |"), "{table}");
        // zero: 0.3 against interp's 0.05 (6 times); 0.1 against 0.15; mean 0.2 vs 0.1.
        assert!(
            table.contains("| root | 0.3000 (6.00) | 0.0500 |"),
            "{table}"
        );
        assert!(
            table.contains("| head | 0.1000 (0.67) | 0.1500 |"),
            "{table}"
        );
        assert!(
            table.contains("| (mean: the NPSS) | 0.2000 (2.00) | 0.1000 |"),
            "{table}"
        );
        // A report written before the breakdown existed still reads.
        let mut json = serde_json::to_value(&report).unwrap();
        json["protocol"].as_object_mut().unwrap().remove("joints");
        for r in json["results"].as_array_mut().unwrap() {
            r.as_object_mut().unwrap().remove("npss_by_joint");
        }
        let old: Report = serde_json::from_value(json).unwrap();
        assert!(old.npss_by_joint_markdown().is_empty());
    }
}
