//! How often a corpus turns the long way round: for every frame A of every clip (at the
//! harness's 30 fps) and B `n + 1` frames later, whether the root's heading turns from A
//! to B by more than half a turn (the summed per-frame turns nearer the chord taken the
//! long way than the shortest one), and how far the context's spin (A's turn from the
//! frame before, times the transition's frames) carries: the least-squares factor of
//! the whole turn on it, and what a rule "the long way where the carried spin is nearer
//! it" gains and costs at several carries, and how often a gated rule would be right:
//! the long way where the spin over the last 0.1 s (three frames), carried on and
//! slowing with time constant tau, lands within a tolerance of B's heading the long way
//! round. `docs/algorithms.md` (sessions 10 and 13) reads it.
//!
//! ```text
//! cargo run --release --example long_turns -- FILE,FILE,... 15,30
//! ```
mod common;

use choreo_eval::Protocol;
use common::prepared;
use glam::{DQuat, DVec3};
use std::f64::consts::{PI, TAU};

/// The heading about the vertical of the root's forward (z) axis.
fn heading(q: DQuat) -> f64 {
    let forward = q * DVec3::Z;
    forward.x.atan2(forward.z)
}

/// An angle wrapped into [-pi, pi).
fn wrap(angle: f64) -> f64 {
    (angle + PI).rem_euclid(TAU) - PI
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let protocol = Protocol::default();
    let clips = prepared(&args[0], &protocol);
    let carries = [0.25, 0.5, 0.75, 1.0];
    for n in args[1].split(',').map(|s| s.parse::<usize>().unwrap()) {
        let (mut windows, mut long_ways) = (0usize, 0usize);
        let (mut turn_by_spin, mut spin_squared) = (0.0, 0.0);
        // Per carry: windows the rule turns the long way that do, that do not, and the
        // radians of whole-turn error it saves (negative: adds).
        let mut rule = [(0usize, 0usize, 0.0f64); 4];
        // Per (tolerance, tau): windows the gated rule turns the long way that do, that
        // do not.
        let tolerances = [45.0f64, 60.0, 90.0];
        let taus = [f64::INFINITY, 2.0, 1.0, 0.5];
        let mut gated = [[(0usize, 0usize); 4]; 3];
        for clip in &clips {
            let headings: Vec<f64> = clip.poses.iter().map(|p| heading(p.rotations[0])).collect();
            for a in 1..clip.poses.len().saturating_sub(n + 1) {
                let b = a + n + 1;
                let turn: f64 = (a..b).map(|k| wrap(headings[k + 1] - headings[k])).sum();
                let chord = wrap(headings[b] - headings[a]);
                let long = chord - TAU * chord.signum();
                let spin = wrap(headings[a] - headings[a - 1]) * (n + 1) as f64;
                let is_long = (turn - long).abs() < (turn - chord).abs();
                windows += 1;
                long_ways += is_long as usize;
                turn_by_spin += turn * spin;
                spin_squared += spin * spin;
                if a >= 3 {
                    let rate = (a - 2..=a)
                        .map(|k| wrap(headings[k] - headings[k - 1]))
                        .sum::<f64>()
                        / (3.0 / protocol.fps);
                    let duration = (n + 1) as f64 / protocol.fps;
                    for (i, tolerance) in tolerances.iter().enumerate() {
                        for (j, &tau) in taus.iter().enumerate() {
                            let carried = if tau.is_finite() {
                                rate * tau * (1.0 - (-duration / tau).exp())
                            } else {
                                rate * duration
                            };
                            if (carried - long).abs() < tolerance.to_radians() {
                                if is_long {
                                    gated[i][j].0 += 1;
                                } else {
                                    gated[i][j].1 += 1;
                                }
                            }
                        }
                    }
                }
                for (c, &carry) in carries.iter().enumerate() {
                    let carried = carry * spin;
                    if (carried - long).abs() < (carried - chord).abs() {
                        if is_long {
                            rule[c].0 += 1;
                        } else {
                            rule[c].1 += 1;
                        }
                        rule[c].2 += (turn - chord).abs() - (turn - long).abs();
                    }
                }
            }
        }
        println!(
            "n = {n}: {windows} windows, {long_ways} turn the long way; the whole turn is {:.3} times the context's spin (least squares)",
            turn_by_spin / spin_squared.max(f64::MIN_POSITIVE)
        );
        for (c, carry) in carries.iter().enumerate() {
            let (right, wrong, saved) = rule[c];
            println!(
                "  the long way where the spin carried at {carry} is nearer it: {right} right, {wrong} wrong, {saved:.1} rad saved"
            );
        }
        for (i, tolerance) in tolerances.iter().enumerate() {
            for (j, tau) in taus.iter().enumerate() {
                let (right, wrong) = gated[i][j];
                println!(
                    "  the long way where the 0.1 s spin, slowing over {tau} s, lands within {tolerance} degrees of it: {right} right, {wrong} wrong"
                );
            }
        }
    }
}
