//! The corpus's source files: the vocabulary of postures and movements
//! (`vocabulary.toml`) and the pieces (`pieces.toml`), read and checked.

use crate::anatomy::{Angles, RANGES};
use crate::error::CorpusError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a foot meets the floor in a posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Contact {
    /// Standing on the whole foot.
    Flat,
    /// Heel a little off the floor (a grand plie's heels, a landing's first instant).
    Half,
    /// On demi-pointe: the ball of the foot on the floor, the heel high.
    Releve,
    /// Pointed, the tips of the toes touching the floor (tendu); bears no weight.
    Point,
    /// Off the floor.
    Air,
}

impl Contact {
    /// Whether the foot stands on the floor (its ball stays where it was put down).
    pub fn is_planted(self) -> bool {
        matches!(self, Contact::Flat | Contact::Half | Contact::Releve)
    }

    /// How far the heel is lifted, as the foot's rotation about the ball (degrees).
    pub fn heel_lift(self) -> f64 {
        match self {
            Contact::Flat | Contact::Point | Contact::Air => 0.0,
            Contact::Half => 25.0,
            Contact::Releve => 55.0,
        }
    }
}

/// Which foot bears the weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Weight {
    Left,
    Right,
    Both,
}

/// The working side of a step: movements are written for the right leg working;
/// `left` mirrors them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    #[default]
    Right,
    Left,
}

#[derive(Debug, Deserialize)]
struct RawPosture {
    #[serde(default)]
    description: String,
    left: Option<Contact>,
    right: Option<Contact>,
    weight: Option<Weight>,
    #[serde(flatten)]
    joints: BTreeMap<String, [f64; 3]>,
}

/// Angles for a set of joints (role indices); joints of the part not listed are at 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PartPosture {
    pub description: String,
    pub joints: Vec<(usize, Angles)>,
    /// Legs only: each foot's contact (left, right) and the weight.
    pub contact: [Contact; 2],
    pub weight: Weight,
}

/// Which joints a kind of posture sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Torso,
    Arms,
    Legs,
}

impl Part {
    pub fn joints(self) -> std::ops::Range<usize> {
        match self {
            Part::Torso => 0..6,
            Part::Arms => 6..14,
            Part::Legs => 14..22,
        }
    }

    fn table(self) -> &'static str {
        match self {
            Part::Torso => "torso",
            Part::Arms => "arms",
            Part::Legs => "legs",
        }
    }
}

/// One beat of a movement: the postures reached at its end, after `counts` counts.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beat {
    pub counts: f64,
    pub legs: Option<String>,
    pub arms: Option<String>,
    pub torso: Option<String>,
    /// Degrees turned during the beat (positive to the dancer's left, for the right side).
    #[serde(default)]
    pub turn: f64,
    /// Whether a step's `turn` is spent in this beat.
    #[serde(default)]
    pub turning: bool,
    /// For a landing: how far the feet travel from the take-off (the centre of the feet
    /// that push off to the centre of the feet that land), cm in the dancer's frame
    /// (`[to the left, forward]`, for the right side).
    #[serde(default)]
    pub travel: [f64; 2],
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Movement {
    #[serde(default)]
    pub description: String,
    pub beats: Vec<Beat>,
}

impl Movement {
    pub fn counts(&self) -> f64 {
        self.beats.iter().map(|b| b.counts).sum()
    }
}

#[derive(Debug, Deserialize)]
struct RawVocabulary {
    #[serde(default)]
    legs: BTreeMap<String, RawPosture>,
    #[serde(default)]
    arms: BTreeMap<String, RawPosture>,
    #[serde(default)]
    torso: BTreeMap<String, RawPosture>,
    #[serde(default)]
    movement: BTreeMap<String, Movement>,
}

/// The named postures and movements.
#[derive(Debug, Clone)]
pub struct Vocabulary {
    pub legs: BTreeMap<String, PartPosture>,
    pub arms: BTreeMap<String, PartPosture>,
    pub torso: BTreeMap<String, PartPosture>,
    pub movements: BTreeMap<String, Movement>,
}

impl Vocabulary {
    pub fn posture(&self, part: Part, name: &str) -> Option<&PartPosture> {
        match part {
            Part::Torso => self.torso.get(name),
            Part::Arms => self.arms.get(name),
            Part::Legs => self.legs.get(name),
        }
    }
}

/// One step of a piece: a movement, or postures held for some counts.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    #[serde(rename = "do")]
    pub movement: Option<String>,
    pub legs: Option<String>,
    pub arms: Option<String>,
    pub torso: Option<String>,
    /// Counts the step takes (the movement's beats are scaled to fit); default: the
    /// movement's own counts, or 1 for held postures.
    pub counts: Option<f64>,
    #[serde(default)]
    pub side: Side,
    /// How many times the step is done in a row.
    #[serde(default = "one")]
    pub repeat: u32,
    /// Degrees turned in the movement's turning beats (positive to the left for the
    /// right side), replacing the movement's own.
    pub turn: Option<f64>,
}

fn one() -> u32 {
    1
}

/// A short enchainement.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Piece {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Counts per minute.
    pub tempo: f64,
    /// The facing at the start, degrees (0 = facing the audience, +Z).
    #[serde(default)]
    pub facing: f64,
    pub legs: String,
    pub arms: String,
    #[serde(default = "lifted")]
    pub torso: String,
    pub steps: Vec<Step>,
}

fn lifted() -> String {
    "lifted".to_string()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPieces {
    piece: Vec<Piece>,
}

/// The vocabulary and pieces of one corpus folder.
#[derive(Debug, Clone)]
pub struct Corpus {
    pub folder: PathBuf,
    pub vocabulary: Vocabulary,
    pub pieces: Vec<Piece>,
}

/// The vocabulary file's name in a corpus folder.
pub const VOCABULARY_FILE: &str = "vocabulary.toml";
/// The pieces file's name in a corpus folder.
pub const PIECES_FILE: &str = "pieces.toml";

fn read_text(path: &Path) -> Result<String, CorpusError> {
    std::fs::read_to_string(path).map_err(|source| CorpusError::Io {
        path: path.to_path_buf(),
        source: choreo_motion::plain_io_error(source),
    })
}

/// Parses `text`, the contents of `path`, reporting the line of a syntax error.
fn parse_toml<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, CorpusError> {
    toml::from_str(text).map_err(|error| {
        let line = error
            .span()
            .map(|span| text[..span.start.min(text.len())].lines().count().max(1));
        CorpusError::Syntax {
            path: path.to_path_buf(),
            line,
            message: error.message().to_string(),
        }
    })
}

fn convert_posture(
    path: &Path,
    part: Part,
    name: &str,
    raw: RawPosture,
) -> Result<PartPosture, CorpusError> {
    let invalid = |message: String| CorpusError::Invalid {
        path: path.to_path_buf(),
        context: format!("[{}.{}]", part.table(), name),
        message,
    };
    let mut joints = Vec::new();
    for (joint_name, angles) in raw.joints {
        let Some(index) = RANGES.iter().position(|r| r.name == joint_name) else {
            return Err(invalid(format!(
                "expected a main-joint role name, found '{joint_name}'"
            )));
        };
        if !part.joints().contains(&index) {
            return Err(invalid(format!(
                "'{joint_name}' is not a joint of a {} posture",
                part.table()
            )));
        }
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(invalid(format!("'{joint_name}' has a non-finite angle")));
        }
        let limits = RANGES[index].limits;
        for (axis, (value, [lo, hi])) in angles.iter().zip(limits).enumerate() {
            // Hips are relative to a level pelvis, so their ranges are checked per frame.
            if !matches!(index, 0 | 14 | 18) && (*value < lo || *value > hi) {
                return Err(invalid(format!(
                    "{joint_name} {} {value} is outside its range [{lo}, {hi}]",
                    RANGES[index].angles[axis]
                )));
            }
        }
        joints.push((index, angles));
    }
    let contact = match part {
        Part::Legs => {
            let (Some(left), Some(right)) = (raw.left, raw.right) else {
                return Err(invalid(
                    "a legs posture needs 'left' and 'right' contacts".into(),
                ));
            };
            [left, right]
        }
        _ => [Contact::Air; 2],
    };
    let weight = match (part, raw.weight) {
        (Part::Legs, Some(w)) => w,
        (Part::Legs, None) => match (contact[0].is_planted(), contact[1].is_planted()) {
            (true, false) => Weight::Left,
            (false, true) => Weight::Right,
            _ => Weight::Both,
        },
        _ => Weight::Both,
    };
    Ok(PartPosture {
        description: raw.description,
        joints,
        contact,
        weight,
    })
}

/// Reads `vocabulary.toml` and `pieces.toml` from a corpus folder and checks that every
/// name they use exists and every angle lies in its range.
pub fn load_corpus(folder: &Path) -> Result<Corpus, CorpusError> {
    let missing = if !folder.is_dir() {
        Some(if folder.exists() {
            "it is a file".to_string()
        } else {
            "no such folder".to_string()
        })
    } else {
        [VOCABULARY_FILE, PIECES_FILE]
            .into_iter()
            .find(|name| !folder.join(name).is_file())
            .map(|name| format!("it has no {name}"))
    };
    if let Some(why) = missing {
        return Err(CorpusError::Invalid {
            path: folder.to_path_buf(),
            context: format!(
                "expected an authored corpus: a folder holding {VOCABULARY_FILE} and {PIECES_FILE} (such as corpus/ballet)"
            ),
            message: why,
        });
    }
    let vocabulary = read_text(&folder.join(VOCABULARY_FILE))?;
    let pieces = read_text(&folder.join(PIECES_FILE))?;
    corpus_from_sources(folder, &vocabulary, &pieces)
}

/// The corpus whose `vocabulary.toml` and `pieces.toml` hold `vocabulary` and
/// `pieces` (e.g. sources built into a program), checked as [`load_corpus`] checks
/// them; errors name the files in `folder`.
pub fn corpus_from_sources(
    folder: &Path,
    vocabulary: &str,
    pieces: &str,
) -> Result<Corpus, CorpusError> {
    let vocabulary_path = folder.join(VOCABULARY_FILE);
    let raw: RawVocabulary = parse_toml(&vocabulary_path, vocabulary)?;
    let mut vocabulary = Vocabulary {
        legs: BTreeMap::new(),
        arms: BTreeMap::new(),
        torso: BTreeMap::new(),
        movements: raw.movement,
    };
    for (part, table) in [
        (Part::Legs, raw.legs),
        (Part::Arms, raw.arms),
        (Part::Torso, raw.torso),
    ] {
        for (name, posture) in table {
            let posture = convert_posture(&vocabulary_path, part, &name, posture)?;
            match part {
                Part::Legs => vocabulary.legs.insert(name, posture),
                Part::Arms => vocabulary.arms.insert(name, posture),
                Part::Torso => vocabulary.torso.insert(name, posture),
            };
        }
    }
    for (name, movement) in &vocabulary.movements {
        let invalid = |message: String| CorpusError::Invalid {
            path: vocabulary_path.clone(),
            context: format!("[movement.{name}]"),
            message,
        };
        if movement.beats.is_empty() {
            return Err(invalid("expected at least one beat".into()));
        }
        for beat in &movement.beats {
            if !(beat.counts > 0.0 && beat.counts.is_finite()) {
                return Err(invalid(format!(
                    "a beat's counts must be positive, found {}",
                    beat.counts
                )));
            }
            check_names(
                &vocabulary,
                beat.legs.as_deref(),
                beat.arms.as_deref(),
                beat.torso.as_deref(),
            )
            .map_err(invalid)?;
        }
    }
    let pieces_path = folder.join(PIECES_FILE);
    let raw: RawPieces = parse_toml(&pieces_path, pieces)?;
    let mut seen = std::collections::BTreeSet::new();
    for piece in &raw.piece {
        let invalid = |message: String| CorpusError::Invalid {
            path: pieces_path.clone(),
            context: format!("piece '{}'", piece.name),
            message,
        };
        if piece.name.is_empty()
            || !piece
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(invalid(
                "a piece's name must be letters, digits, '_' or '-'".into(),
            ));
        }
        if !seen.insert(piece.name.clone()) {
            return Err(invalid("two pieces have this name".into()));
        }
        if !(piece.tempo >= 20.0 && piece.tempo <= 300.0) {
            return Err(invalid(format!(
                "tempo must be 20 to 300 counts a minute, found {}",
                piece.tempo
            )));
        }
        check_names(
            &vocabulary,
            Some(&piece.legs),
            Some(&piece.arms),
            Some(&piece.torso),
        )
        .map_err(invalid)?;
        let mut counts = 0.0;
        for (index, step) in piece.steps.iter().enumerate() {
            let at = |message: String| invalid(format!("step {}: {message}", index + 1));
            check_names(
                &vocabulary,
                step.legs.as_deref(),
                step.arms.as_deref(),
                step.torso.as_deref(),
            )
            .map_err(at)?;
            let own = match &step.movement {
                Some(name) => match vocabulary.movements.get(name) {
                    Some(movement) => movement.counts(),
                    None => {
                        return Err(at(format!("no movement named '{name}' in the vocabulary")))
                    }
                },
                None => 1.0,
            };
            if let Some(c) = step.counts {
                if !(c > 0.0 && c.is_finite()) {
                    return Err(at(format!("counts must be positive, found {c}")));
                }
            }
            if step.repeat == 0 {
                return Err(at("repeat must be at least 1".into()));
            }
            counts += step.counts.unwrap_or(own) * step.repeat as f64;
        }
        if !(8.0 - 1e-9..=32.0 + 1e-9).contains(&counts) {
            return Err(invalid(format!(
                "a piece takes 8 to 32 counts, this one {counts}"
            )));
        }
    }
    Ok(Corpus {
        folder: folder.to_path_buf(),
        vocabulary,
        pieces: raw.piece,
    })
}

fn check_names(
    vocabulary: &Vocabulary,
    legs: Option<&str>,
    arms: Option<&str>,
    torso: Option<&str>,
) -> Result<(), String> {
    for (part, name) in [(Part::Legs, legs), (Part::Arms, arms), (Part::Torso, torso)] {
        if let Some(name) = name {
            if vocabulary.posture(part, name).is_none() {
                return Err(format!("no {} posture named '{name}'", part.table()));
            }
        }
    }
    Ok(())
}
