//! How sure a ratio between two methods is: a paired bootstrap over the test windows.
//!
//! Each of L2Q, L2P and NPSS is a mean over the test windows (every window weighs the
//! same), so a method's ratio to another's is the ratio of two sums over the windows
//! both succeeded on. Resampling those windows with replacement, the same draw for
//! both methods and all three metrics, gives the ratio's spread: its 2.5th and 97.5th
//! percentiles are the 95% interval (Efron and Tibshirani 1993, the percentile
//! interval). Foot skating is read against the ground truth's on the same windows
//! ([`skating_intervals`]). Neighbouring windows of one take are not independent, so
//! the interval is if anything too narrow; it says which differences a test split
//! cannot tell apart, not which it proves.

use crate::report::{paired_windows, Report, WindowScore};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write;

/// A ratio and its 95% percentile interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// The ratio on the matched windows.
    pub ratio: f64,
    pub low: f64,
    pub high: f64,
}

/// One method against a reference method at one length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatioIntervals {
    pub method: String,
    pub reference: String,
    pub length: usize,
    /// Windows both methods succeeded on (the ones resampled).
    pub windows: usize,
    pub l2q: Interval,
    pub l2p: Interval,
    pub npss: Interval,
}

/// Every method's L2Q, L2P and NPSS ratios to `reference`'s at each length, with their
/// 95% intervals from `resamples` paired bootstrap draws of the windows (seeded, so a
/// report gives the same intervals every time). Lengths at which `reference` was not
/// measured, or no window is matched, are left out; so is `reference` itself.
pub fn ratio_intervals(
    report: &Report,
    reference: &str,
    resamples: usize,
    seed: u64,
) -> Vec<RatioIntervals> {
    let mut out = Vec::new();
    for n in report.lengths() {
        let Some(base) = report.result(reference, n) else {
            continue;
        };
        for result in report
            .results
            .iter()
            .filter(|r| r.length == n && r.method != reference)
        {
            let pairs = paired_windows(&result.windows, &base.windows);
            if pairs.is_empty() {
                continue;
            }
            let interval = |metric: fn(&WindowScore) -> f64| {
                let values: Vec<(f64, f64)> =
                    pairs.iter().map(|(w, b)| (metric(w), metric(b))).collect();
                bootstrap_ratio(&values, resamples, seed, n)
            };
            out.push(RatioIntervals {
                method: result.method.clone(),
                reference: reference.to_string(),
                length: n,
                windows: pairs.len(),
                l2q: interval(|w| w.l2q),
                l2p: interval(|w| w.l2p),
                npss: interval(|w| w.npss),
            });
        }
    }
    out
}

/// One method's foot skating over the ground truth's on the same windows, at one length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SkatingInterval {
    pub method: String,
    pub length: usize,
    /// Windows the method succeeded on with feet to judge (the ones resampled).
    pub windows: usize,
    pub ratio: Interval,
}

/// Every method's fraction of skating frames over the ground truth's on the same
/// windows, at each length, with its 95% interval from `resamples` paired bootstrap
/// draws (seeded as [`ratio_intervals`]). Lengths or methods without judged feet are
/// left out.
pub fn skating_intervals(report: &Report, resamples: usize, seed: u64) -> Vec<SkatingInterval> {
    let mut out = Vec::new();
    for truth in &report.reference {
        let n = truth.length;
        for result in report.results.iter().filter(|r| r.length == n) {
            let pairs: Vec<(f64, f64)> = paired_windows(&result.windows, &truth.windows)
                .into_iter()
                .filter_map(|(w, t)| Some((w.foot_skate?, t.foot_skate?)))
                .collect();
            if pairs.is_empty() {
                continue;
            }
            out.push(SkatingInterval {
                method: result.method.clone(),
                length: n,
                windows: pairs.len(),
                ratio: bootstrap_ratio(&pairs, resamples, seed, n),
            });
        }
    }
    out
}

/// The ratio of the sums of `pairs` (the method's value, the reference's) and its 95%
/// percentile interval over `resamples` draws of the pairs with replacement. Seeded by
/// `seed` and the length `n` alone, so every metric and every method measured on the
/// same windows at one length is resampled with the same draws, and adding a method
/// moves no other's interval.
fn bootstrap_ratio(pairs: &[(f64, f64)], resamples: usize, seed: u64, n: usize) -> Interval {
    let ratio_of = |picked: &mut dyn Iterator<Item = (f64, f64)>| {
        let (method, reference) = picked.fold((0.0, 0.0), |(m, r), (a, b)| (m + a, r + b));
        if reference > 0.0 {
            method / reference
        } else {
            f64::NAN
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (n as u64).rotate_left(32));
    let draws: Vec<f64> = (0..resamples)
        .map(|_| ratio_of(&mut (0..pairs.len()).map(|_| pairs[rng.gen_range(0..pairs.len())])))
        .collect();
    Interval {
        ratio: ratio_of(&mut pairs.iter().copied()),
        low: choreo_motion::stats::quantile(draws.clone(), 0.025).unwrap_or(f64::NAN),
        high: choreo_motion::stats::quantile(draws, 0.975).unwrap_or(f64::NAN),
    }
}

/// Every interval of a report: [`skating_intervals`] and [`ratio_intervals`] against
/// each reference, from one seeded bootstrap (what `eval inbetween --bootstrap` prints
/// and writes into its `--json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bootstrap {
    pub resamples: usize,
    pub seed: u64,
    /// The methods the ratios are to.
    pub references: Vec<String>,
    /// Each method's foot skating over the ground truth's.
    pub skating: Vec<SkatingInterval>,
    /// Each method's ratios to each reference, reference by reference.
    pub ratios: Vec<RatioIntervals>,
}

impl Bootstrap {
    /// The intervals of `report` against each of `references`, from `resamples` draws.
    pub fn of(report: &Report, references: &[String], resamples: usize, seed: u64) -> Self {
        Bootstrap {
            resamples,
            seed,
            references: references.to_vec(),
            skating: skating_intervals(report, resamples, seed),
            ratios: references
                .iter()
                .flat_map(|reference| ratio_intervals(report, reference, resamples, seed))
                .collect(),
        }
    }

    /// The intervals as markdown tables (skating first, then one per reference).
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let resamples = self.resamples;
        let cell = |i: &Interval| format!("{:.3} [{:.3}, {:.3}]", i.ratio, i.low, i.high);
        if !self.skating.is_empty() {
            let _ = writeln!(
                out,
                "\nFoot skating over the ground truth's on the same windows, with 95% intervals \
                 (paired bootstrap over the windows, {resamples} resamples):\n"
            );
            out.push_str("| method | n | windows | foot skate / truth |\n|---|---|---|---|\n");
            for row in &self.skating {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} |",
                    row.method,
                    row.length,
                    row.windows,
                    cell(&row.ratio)
                );
            }
        }
        for reference in &self.references {
            let _ = writeln!(
                out,
                "\nRatios to {reference} on the same windows, with 95% intervals (paired \
                 bootstrap over the windows, {resamples} resamples):\n"
            );
            out.push_str(
                "| method | n | windows | L2Q | L2P | NPSS |\n|---|---|---|---|---|---|\n",
            );
            for row in self.ratios.iter().filter(|r| &r.reference == reference) {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} |",
                    row.method,
                    row.length,
                    row.windows,
                    cell(&row.l2q),
                    cell(&row.l2p),
                    cell(&row.npss)
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{MethodResult, ProtocolSummary, TruthReference};

    fn result(method: &str, scores: &[(f64, f64, f64)]) -> MethodResult {
        MethodResult {
            method: method.into(),
            length: 15,
            l2q: None,
            l2p: None,
            npss: None,
            npss_by_joint: vec![],
            foot_skate: None,
            foot_slide: None,
            range_violations: None,
            end_jump_ratio: None,
            success: 1.0,
            ms_per_transition: 0.0,
            ms_median: 0.0,
            windows: scores
                .iter()
                .enumerate()
                .map(|(i, &(l2q, l2p, npss))| WindowScore {
                    clip: "take".into(),
                    start: 40 * i,
                    l2q,
                    l2p,
                    npss,
                    foot_skate: Some(l2q / 10.0),
                })
                .collect(),
        }
    }

    fn report(results: Vec<MethodResult>) -> Report {
        Report {
            protocol: ProtocolSummary {
                fps: 30.0,
                context: 10,
                offset: 40,
                window_frames: 65,
                windows: 4,
                training_windows: 4,
                corpus: vec![],
                test: vec![],
                joints: vec![],
            },
            results,
            reference: vec![],
        }
    }

    #[test]
    fn a_method_half_as_far_off_on_every_window_has_an_interval_of_exactly_a_half() {
        let interp = [
            (1.0, 2.0, 0.4),
            (3.0, 1.0, 0.2),
            (2.0, 5.0, 0.6),
            (0.5, 1.0, 0.1),
        ];
        let half: Vec<_> = interp
            .iter()
            .map(|&(q, p, s)| (q / 2.0, p / 2.0, s / 2.0))
            .collect();
        let r = report(vec![result("interp", &interp), result("half", &half)]);
        let rows = ratio_intervals(&r, "interp", 500, 7);
        assert_eq!(rows.len(), 1);
        for i in [rows[0].l2q, rows[0].l2p, rows[0].npss] {
            assert!((i.ratio - 0.5).abs() < 1e-12 && (i.low - 0.5).abs() < 1e-12);
            assert!((i.high - 0.5).abs() < 1e-12, "{i:?}");
        }
        assert_eq!(rows[0].windows, 4);
    }

    #[test]
    fn the_interval_spans_the_ratio_widens_with_disagreement_and_repeats_with_the_seed() {
        let interp = [(1.0, 1.0, 1.0); 8];
        // Better on some windows, worse on others: the pooled ratio is 0.9.
        let mixed: Vec<_> = [0.2, 1.6, 0.5, 1.3, 0.8, 1.0, 0.6, 1.2]
            .iter()
            .map(|&v| (v, v, v))
            .collect();
        let steady: Vec<_> = [0.9; 8].iter().map(|&v| (v, v, v)).collect();
        let r = report(vec![
            result("interp", &interp),
            result("mixed", &mixed),
            result("steady", &steady),
        ]);
        let rows = ratio_intervals(&r, "interp", 2000, 1998);
        let (mixed, steady) = (rows[0].npss, rows[1].npss);
        assert!((mixed.ratio - 0.9).abs() < 1e-12);
        assert!(mixed.low < 0.8 && mixed.high > 1.0, "{mixed:?}");
        assert!(steady.high - steady.low < 1e-12);
        assert_eq!(rows, ratio_intervals(&r, "interp", 2000, 1998));
        assert_ne!(rows, ratio_intervals(&r, "interp", 2000, 1999));
    }

    #[test]
    fn skating_is_read_against_the_truths_on_the_same_windows() {
        // foot_skate is l2q / 10 in these rows: the truth's 0.1, 0.3, 0.2, the method's
        // half of each, and a window the truth has no feet on.
        let truth = result(
            "truth",
            &[(1.0, 0.0, 0.0), (3.0, 0.0, 0.0), (2.0, 0.0, 0.0)],
        );
        let mut r = report(vec![result(
            "half",
            &[(0.5, 1.0, 1.0), (1.5, 1.0, 1.0), (1.0, 1.0, 1.0)],
        )]);
        let mut windows = truth.windows;
        windows[2].foot_skate = None;
        r.reference.push(TruthReference {
            length: 15,
            foot_skate: Some(0.2),
            foot_slide: None,
            range_violations: None,
            end_jump_ratio: None,
            windows,
        });
        let rows = skating_intervals(&r, 300, 3);
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].windows, 2);
        let i = rows[0].ratio;
        assert!(
            (i.ratio - 0.5).abs() < 1e-12
                && (i.low - 0.5).abs() < 1e-12
                && (i.high - 0.5).abs() < 1e-12,
            "{i:?}"
        );
        let table = Bootstrap::of(&r, &[], 300, 3).markdown();
        assert!(
            table.contains("| half | 15 | 2 | 0.500 [0.500, 0.500] |"),
            "{table}"
        );
    }

    #[test]
    fn only_windows_both_methods_succeeded_on_are_paired() {
        let interp = result(
            "interp",
            &[(1.0, 1.0, 1.0), (2.0, 2.0, 2.0), (4.0, 4.0, 4.0)],
        );
        let mut partial = result(
            "partial",
            &[(1.0, 1.0, 1.0), (9.0, 9.0, 9.0), (2.0, 2.0, 2.0)],
        );
        partial.windows.remove(1);
        let r = report(vec![interp, partial]);
        let rows = ratio_intervals(&r, "interp", 100, 1);
        assert_eq!(rows[0].windows, 2);
        assert!((rows[0].l2p.ratio - 3.0 / 5.0).abs() < 1e-12);
        assert!(ratio_intervals(&r, "hermite", 100, 1).is_empty());
        let table = Bootstrap::of(&r, &["interp".into()], 100, 1).markdown();
        assert!(table.contains("| partial | 15 | 2 | 0.600 ["), "{table}");
    }
}
