//! Wrapping a source's units on a reference trajectory, varying them with a second
//! trajectory, and the analysis of the result.

use crate::error::{require_finite, ChaosError, Result};
use crate::integrate::{sample_trajectory, Sampling, DEFAULT_STEP};
use crate::mapping::{Mapping, Picker};
use crate::system::{DynamicalSystem, StateAxis, System};
use serde::{Deserialize, Serialize};

/// The default variation starts here relative to the reference: an x offset of
/// -0.001, as Dabby's (0.999, 1, 1) against (1, 1, 1).
pub const DEFAULT_X_OFFSET: f64 = -1e-3;

/// The most units a variation is asked for (`choreo vary --length`, the studio's
/// length): 200 000 frames are 28 minutes at 120 fps, so that a longer variation can
/// only be a mistyped length, whose output would fill the disk.
pub const MAX_VARIATION_UNITS: usize = 200_000;

/// The most frames a variation is assembled into (`choreo vary`): as many as
/// [`MAX_VARIATION_UNITS`], so that a variation of moves or chunks is bounded as one of
/// frames is (200 000 moves of a piece are millions of frames, gigabytes of BVH).
pub const MAX_VARIATION_FRAMES: usize = MAX_VARIATION_UNITS;

/// The reference trajectory the source's units are laid along: the system, its
/// initial condition, and the sampling (unit `i` labels the state at step `i * stride`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wrapping {
    pub system: System,
    pub reference_ic: [f64; 3],
    pub sampling: Sampling,
}

impl Wrapping {
    /// The defaults for a source of `units` units: the system's default initial
    /// condition, RK4 with h = 0.01, and the stride that spreads the units over the
    /// system's default duration (at least one step per unit).
    pub fn new(system: System, units: usize) -> Wrapping {
        Wrapping {
            system,
            reference_ic: system.default_initial_condition(),
            sampling: Sampling {
                stride: default_stride(&system, DEFAULT_STEP, units),
                ..Sampling::default()
            },
        }
    }
}

/// `round(duration / (h * units))`, at least 1: the stride that lays `units` units
/// evenly over the system's default duration (the 1998 paper's `n / F`).
pub fn default_stride(system: &dyn DynamicalSystem, step: f64, units: usize) -> usize {
    let steps = system.default_duration() / step;
    let stride = (steps / units.max(1) as f64).round();
    if stride.is_finite() && stride >= 1.0 {
        stride as usize
    } else {
        1
    }
}

/// The default variation initial condition for a reference one: x moved by
/// [`DEFAULT_X_OFFSET`].
pub fn default_variation_ic(reference_ic: [f64; 3]) -> [f64; 3] {
    offset_ic(reference_ic, DEFAULT_X_OFFSET)
}

/// A reference initial condition with x moved by `x_offset` (the variations' offsets).
pub fn offset_ic(reference_ic: [f64; 3], x_offset: f64) -> [f64; 3] {
    let mut ic = reference_ic;
    ic[StateAxis::X.index()] += x_offset;
    ic
}

/// The smallest and largest x offsets of [`spread_offsets`].
pub const SPREAD_OFFSETS: [f64; 2] = [1e-4, 1e-1];

/// `count` x offsets for as many variations, spread evenly on a log scale from
/// `SPREAD_OFFSETS[0]` (close to the source) to `SPREAD_OFFSETS[1]` (far from it),
/// with the sign of [`DEFAULT_X_OFFSET`]; one variation gets the default offset.
pub fn spread_offsets(count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![DEFAULT_X_OFFSET];
    }
    let [low, high] = SPREAD_OFFSETS.map(f64::log10);
    (0..count)
        .map(|k| {
            let exponent = low + (high - low) * k as f64 / (count - 1) as f64;
            DEFAULT_X_OFFSET.signum() * 10f64.powf(exponent)
        })
        .collect()
}

/// A chaotic variation: the source unit at each output position, and the positions
/// where a new run starts (`chosen[j] != chosen[j - 1] + 1`, for `j >= 1`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Variation {
    pub chosen: Vec<usize>,
    pub boundaries: Vec<usize>,
}

impl Variation {
    /// How many frames the variation plays, each unit being its frames in `units`
    /// (a unit index past `units` counts none).
    pub fn frames(&self, units: &[std::ops::Range<usize>]) -> usize {
        self.chosen
            .iter()
            .map(|&u| units.get(u).map_or(0, |unit| unit.len()))
            .sum()
    }

    /// The variation that plays `chosen`, with its boundaries found.
    pub fn from_chosen(chosen: Vec<usize>) -> Variation {
        let boundaries = (1..chosen.len())
            .filter(|&j| chosen[j] != chosen[j - 1] + 1)
            .collect();
        Variation { chosen, boundaries }
    }

    /// Output positions.
    pub fn len(&self) -> usize {
        self.chosen.len()
    }

    pub fn is_empty(&self) -> bool {
        self.chosen.is_empty()
    }

    /// The runs as `[start, end)` output positions (split at the boundaries).
    pub fn runs(&self) -> Vec<(usize, usize)> {
        let mut starts = vec![0];
        starts.extend(&self.boundaries);
        let mut ends: Vec<usize> = self.boundaries.clone();
        ends.push(self.chosen.len());
        if self.chosen.is_empty() {
            return Vec::new();
        }
        starts.into_iter().zip(ends).collect()
    }

    /// What a choreographer asks of a variation of a source of `source_units` units.
    pub fn analyse(&self, source_units: usize) -> Analysis {
        let units = self.chosen.len();
        let kept = self
            .chosen
            .iter()
            .enumerate()
            .filter(|(j, &unit)| *j == unit)
            .count();
        let opening = self
            .chosen
            .iter()
            .enumerate()
            .take_while(|(j, &unit)| *j == unit)
            .count();
        let mut used = vec![false; source_units.max(self.chosen.iter().max().map_or(0, |m| m + 1))];
        for &unit in &self.chosen {
            used[unit] = true;
        }
        Analysis {
            units,
            source_units,
            fraction_kept: if units == 0 {
                0.0
            } else {
                kept as f64 / units as f64
            },
            opening,
            boundaries: self.boundaries.len(),
            distinct_units: used.iter().filter(|u| **u).count(),
            longest_run: self.runs().iter().map(|(s, e)| e - s).max().unwrap_or(0),
        }
    }
}

/// The analysis of a variation (all counts in units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Analysis {
    /// Output units, M.
    pub units: usize,
    /// Source units, N.
    pub source_units: usize,
    /// The fraction of output positions that play the source's unit at that position.
    pub fraction_kept: f64,
    /// The length of the opening that matches the source (`chosen[j] == j` for `j < opening`).
    pub opening: usize,
    /// The number of boundaries (jumps between runs).
    pub boundaries: usize,
    /// How many distinct source units are played.
    pub distinct_units: usize,
    /// The longest run of consecutive source units.
    pub longest_run: usize,
}

/// One row of a sweep: the x offset of the variation's initial condition, and the analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    pub x_offset: f64,
    pub analysis: Analysis,
}

/// A source of N units wrapped on a reference trajectory, ready to vary.
pub struct Varier {
    wrapping: Wrapping,
    labels: Vec<[f64; 3]>,
    picker: Picker,
}

impl Varier {
    /// Lays `units` units along the reference trajectory and prepares `mapping`.
    pub fn new(wrapping: Wrapping, units: usize, mapping: Mapping) -> Result<Varier> {
        if units == 0 {
            return Err(ChaosError::EmptySource("it has no units".into()));
        }
        let labels = sample_trajectory(
            &wrapping.system,
            wrapping.reference_ic,
            &wrapping.sampling,
            units,
        )?;
        let picker = Picker::new(mapping, &labels)?;
        Ok(Varier {
            wrapping,
            labels,
            picker,
        })
    }

    pub fn wrapping(&self) -> &Wrapping {
        &self.wrapping
    }

    /// The labelled reference states, one per source unit.
    pub fn labels(&self) -> &[[f64; 3]] {
        &self.labels
    }

    pub fn source_units(&self) -> usize {
        self.labels.len()
    }

    /// The variation of `length` units from the initial condition `ic`.
    pub fn vary(&self, ic: [f64; 3], length: usize) -> Result<Variation> {
        if length == 0 {
            return Err(ChaosError::ZeroLength);
        }
        let samples =
            sample_trajectory(&self.wrapping.system, ic, &self.wrapping.sampling, length)?;
        Ok(Variation::from_chosen(self.picker.pick(&samples)))
    }

    /// The analysis of the variation from the reference initial condition moved by
    /// each x offset in turn.
    pub fn sweep(&self, x_offsets: &[f64], length: usize) -> Result<Vec<SweepRow>> {
        x_offsets
            .iter()
            .map(|&x_offset| {
                require_finite("a sweep offset", x_offset)?;
                let [x, y, z] = self.wrapping.reference_ic;
                let variation = self.vary([x + x_offset, y, z], length)?;
                Ok(SweepRow {
                    x_offset,
                    analysis: variation.analyse(self.source_units()),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Integrator;

    #[test]
    fn a_variation_plays_the_frames_of_its_units() {
        let units = [0..3, 3..5, 5..10];
        assert_eq!(Variation::from_chosen(vec![0, 2, 2]).frames(&units), 13);
        assert_eq!(Variation::from_chosen(vec![1, 7]).frames(&units), 2);
    }

    #[test]
    fn boundaries_runs_and_analysis() {
        let variation = Variation::from_chosen(vec![0, 1, 2, 7, 8, 3, 3, 4, 5, 6]);
        assert_eq!(variation.boundaries, vec![3, 5, 6]);
        assert_eq!(variation.runs(), vec![(0, 3), (3, 5), (5, 6), (6, 10)]);
        let analysis = variation.analyse(10);
        assert_eq!(analysis.opening, 3);
        assert_eq!(analysis.boundaries, 3);
        assert_eq!(analysis.distinct_units, 9);
        assert_eq!(analysis.longest_run, 4);
        assert!((analysis.fraction_kept - 0.3).abs() < 1e-12);
    }

    #[test]
    fn the_reference_initial_condition_replays_the_source() {
        for integrator in [Integrator::Rk4, Integrator::default_dopri5()] {
            for mapping in Mapping::ALL {
                let mut wrapping = Wrapping::new(System::default(), 500);
                wrapping.sampling.integrator = integrator;
                let varier = Varier::new(wrapping, 500, mapping).unwrap();
                let variation = varier.vary(wrapping.reference_ic, 500).unwrap();
                assert_eq!(variation.chosen, (0..500).collect::<Vec<_>>());
                assert!(variation.boundaries.is_empty());
            }
        }
    }

    #[test]
    fn a_small_offset_opens_like_the_source_then_departs() {
        let wrapping = Wrapping::new(System::default(), 1000);
        let varier = Varier::new(wrapping, 1000, Mapping::Nearest).unwrap();
        let variation = varier
            .vary(default_variation_ic(wrapping.reference_ic), 1000)
            .unwrap();
        let analysis = variation.analyse(1000);
        assert!(
            analysis.opening > 20 && analysis.opening < 1000,
            "{analysis:?}"
        );
        assert!(analysis.boundaries > 0);
    }

    #[test]
    fn spread_offsets_run_from_near_to_far_on_a_log_scale() {
        assert_eq!(spread_offsets(1), vec![DEFAULT_X_OFFSET]);
        assert!(spread_offsets(0).is_empty());
        let four = spread_offsets(4);
        let expected = [-1e-4, -1e-3, -1e-2, -1e-1];
        for (got, want) in four.iter().zip(expected) {
            assert!((got / want - 1.0).abs() < 1e-12, "{four:?}");
        }
    }

    #[test]
    fn zero_length_and_empty_sources_are_errors() {
        let wrapping = Wrapping::new(System::default(), 10);
        assert!(matches!(
            Varier::new(wrapping, 0, Mapping::Nearest),
            Err(ChaosError::EmptySource(_))
        ));
        let varier = Varier::new(wrapping, 10, Mapping::Nearest).unwrap();
        assert!(matches!(
            varier.vary([1.0, 1.0, 1.0], 0),
            Err(ChaosError::ZeroLength)
        ));
    }
}
