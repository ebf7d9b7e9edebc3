//! A piece's keyframes: each beat's postures (mirrored for the left side), its time
//! in seconds from the tempo, the facing after its turn, each foot's contact and the
//! weight, perturbed a little by a seeded generator (angles by about a degree, arms by
//! two, beat times by a few per cent) so that no two repetitions are the same.

use crate::anatomy::{clamp_to_range, Angles};
use crate::error::CorpusError;
use crate::vocabulary::{Contact, Corpus, Part, PartPosture, Piece, Side, Weight};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Debug, Clone)]
pub(crate) struct Keyframe {
    pub(crate) time: f64,
    pub(crate) angles: [Angles; 22],
    pub(crate) facing: f64,
    pub(crate) contact: [Contact; 2],
    pub(crate) weight_right: f64,
    pub(crate) travel: DVec2,
    pub(crate) label: String,
}

fn mirror_joint(index: usize) -> usize {
    match index {
        6..=9 => index + 4,
        10..=13 => index - 4,
        14..=17 => index + 4,
        18..=21 => index - 4,
        other => other,
    }
}

fn apply_posture(angles: &mut [Angles; 22], part: Part, posture: &PartPosture, side: Side) {
    for joint in part.joints() {
        angles[joint] = [0.0; 3];
    }
    for &(joint, value) in &posture.joints {
        match side {
            Side::Right => angles[joint] = value,
            Side::Left => {
                let target = mirror_joint(joint);
                angles[target] = if target == joint {
                    [value[0], -value[1], -value[2]]
                } else {
                    value
                };
            }
        }
    }
}

fn legs_contact(posture: &PartPosture, side: Side) -> ([Contact; 2], f64) {
    let weight_right = match posture.weight {
        Weight::Left => 0.0,
        Weight::Right => 1.0,
        Weight::Both => 0.5,
    };
    match side {
        Side::Right => (posture.contact, weight_right),
        Side::Left => ([posture.contact[1], posture.contact[0]], 1.0 - weight_right),
    }
}

fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ byte as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A symmetric triangular variate in `[-amplitude, amplitude]`.
fn jitter(rng: &mut ChaCha8Rng, amplitude: f64) -> f64 {
    amplitude * (rng.gen::<f64>() - rng.gen::<f64>())
}

pub(crate) fn keyframes(
    corpus: &Corpus,
    piece: &Piece,
    seed: u64,
) -> Result<(Vec<Keyframe>, f64), CorpusError> {
    let vocabulary = &corpus.vocabulary;
    let invalid = |message: String| CorpusError::Invalid {
        path: corpus.folder.join(crate::vocabulary::PIECES_FILE),
        context: format!("piece '{}'", piece.name),
        message,
    };
    let posture = |part: Part, name: &str| {
        vocabulary
            .posture(part, name)
            .ok_or_else(|| invalid(format!("no posture named '{name}'")))
    };
    let seconds_per_count = 60.0 / piece.tempo;
    let mut angles = [[0.0; 3]; 22];
    apply_posture(
        &mut angles,
        Part::Legs,
        posture(Part::Legs, &piece.legs)?,
        Side::Right,
    );
    apply_posture(
        &mut angles,
        Part::Arms,
        posture(Part::Arms, &piece.arms)?,
        Side::Right,
    );
    apply_posture(
        &mut angles,
        Part::Torso,
        posture(Part::Torso, &piece.torso)?,
        Side::Right,
    );
    let (contact, weight_right) = legs_contact(posture(Part::Legs, &piece.legs)?, Side::Right);
    let mut frames = vec![Keyframe {
        time: 0.0,
        angles,
        facing: piece.facing,
        contact,
        weight_right,
        travel: DVec2::ZERO,
        label: "the start".into(),
    }];
    let mut time = 0.0;
    let mut counts = 0.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ fnv1a(&piece.name));
    for (index, step) in piece.steps.iter().enumerate() {
        let held;
        let beats = match &step.movement {
            Some(name) => {
                &vocabulary
                    .movements
                    .get(name)
                    .ok_or_else(|| invalid(format!("no movement named '{name}'")))?
                    .beats
            }
            None => {
                held = vec![crate::vocabulary::Beat {
                    counts: 1.0,
                    legs: None,
                    arms: None,
                    torso: None,
                    turn: 0.0,
                    turning: false,
                    travel: [0.0; 2],
                }];
                &held
            }
        };
        let own_counts: f64 = beats.iter().map(|b| b.counts).sum();
        let scale = step.counts.map_or(1.0, |c| c / own_counts);
        let turning_beats = beats.iter().filter(|b| b.turning).count().max(1) as f64;
        let mirror = if step.side == Side::Left { -1.0 } else { 1.0 };
        for _ in 0..step.repeat {
            for beat in beats {
                let previous = frames.last().expect("the start keyframe");
                let mut keyframe = Keyframe {
                    label: format!(
                        "step {} ({})",
                        index + 1,
                        step.movement.as_deref().unwrap_or("held postures")
                    ),
                    travel: DVec2::new(mirror * beat.travel[0], beat.travel[1]),
                    ..previous.clone()
                };
                let legs = beat.legs.as_deref().or(if step.movement.is_none() {
                    step.legs.as_deref()
                } else {
                    None
                });
                if let Some(name) = legs {
                    let p = posture(Part::Legs, name)?;
                    apply_posture(&mut keyframe.angles, Part::Legs, p, step.side);
                    (keyframe.contact, keyframe.weight_right) = legs_contact(p, step.side);
                }
                if let Some(name) = beat.arms.as_deref().or(step.arms.as_deref()) {
                    apply_posture(
                        &mut keyframe.angles,
                        Part::Arms,
                        posture(Part::Arms, name)?,
                        step.side,
                    );
                }
                if let Some(name) = beat.torso.as_deref().or(step.torso.as_deref()) {
                    apply_posture(
                        &mut keyframe.angles,
                        Part::Torso,
                        posture(Part::Torso, name)?,
                        step.side,
                    );
                }
                let turn = match (beat.turning, step.turn) {
                    (true, Some(total)) => total / turning_beats,
                    _ => beat.turn,
                };
                if turn != 0.0 {
                    keyframe.facing += mirror * turn * (1.0 + jitter(&mut rng, 0.02));
                }
                counts += beat.counts * scale;
                time += beat.counts * scale * seconds_per_count;
                keyframe.time = time;
                // Human variability: no two repetitions alike.
                for (joint, value) in keyframe.angles.iter_mut().enumerate() {
                    let amplitude = match joint {
                        0 => 0.6,
                        1..=5 => 1.0,
                        6..=13 => 2.0,
                        _ => 1.0,
                    };
                    for angle in value.iter_mut().take(if joint == 0 { 2 } else { 3 }) {
                        *angle += jitter(&mut rng, amplitude);
                    }
                }
                // Hips are written relative to a level pelvis: their flexion is the
                // joint's own less the pelvis's forward tilt.
                let tilt = keyframe.angles[0][0];
                for (joint, value) in keyframe.angles.iter_mut().enumerate().skip(1) {
                    let is_hip = matches!(joint, 14 | 18);
                    if is_hip {
                        value[0] += tilt;
                    }
                    *value = clamp_to_range(joint, *value, 0.5);
                    if is_hip {
                        value[0] -= tilt;
                    }
                }
                frames.push(keyframe);
            }
        }
    }
    // Beat times vary by a few per cent of the shorter neighbouring interval.
    for k in 1..frames.len().saturating_sub(1) {
        let shorter =
            (frames[k].time - frames[k - 1].time).min(frames[k + 1].time - frames[k].time);
        frames[k].time += jitter(&mut rng, 0.04 * shorter);
    }
    Ok((frames, counts))
}
