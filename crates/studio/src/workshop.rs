//! The studio's work, without HTTP: pieces, variations, hand-shuffles, smoothing,
//! tweens and exports, each over the same crate functions the `choreo` commands use.
//! The HTTP layer ([`crate::http`]) only decodes requests and encodes these answers.

use crate::error::{echoed, Result, StudioError};
use crate::roots::{ListedPiece, Roots};
use crate::store::Store;
use crate::view::{clip_view, ClipView};
use choreo_chaos::map::VariationMap;
use choreo_chaos::splice::{on_one_skeleton, splice, Segment, SegmentFrames, SegmentSpec};
use choreo_chaos::{
    assemble_with_root, default_variation_ic, units_of, Analysis, DynamicalSystem, Mapping, System,
    UnitKind, Varier, Wrapping,
};
use choreo_motion::asf::{parse_amc, parse_asf};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use choreo_motion::load::{clip_format, find_asf, load_amc, load_clip, ClipFormat, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::restore::on_original_skeleton;
use choreo_motion::root::RootPath;
use choreo_motion::Clip;
use choreo_render::attractor::{joined_as_a_line, AttractorFigure};
use choreo_render::map::VariationMapFigure;
use choreo_render::{render, Format};
use choreo_tween::corpus::{learns_at_rate, tweening_for, tweening_from, Tweening};
use choreo_tween::method::{DEFAULT_METHOD, USER_METHODS};
use choreo_tween::smooth::{
    replaced_frames, skeleton_note, smooth_with, smoothing_summary, BoundaryReport,
};
use choreo_tween::GraphTweenOptions;
use choreo_tween::{TweenRequest, MAX_FRAMES_BETWEEN};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// The largest upload accepted, in bytes (BVH text, or AMC and ASF together).
pub const MAX_UPLOAD_BYTES: usize = 48 * 1024 * 1024;
/// The most frames an uploaded clip may hold (about 14 minutes at 120 fps).
pub const MAX_UPLOAD_FRAMES: usize = 100_000;
/// The most output units a variation may ask for (as `choreo vary --length`).
pub use choreo_chaos::MAX_VARIATION_UNITS;
/// The most cards a hand-shuffled sequence may hold.
pub const MAX_CARDS: usize = 500;
/// The most frames a variation or a hand-shuffled sequence may hold, as many as an
/// upload: the studio keeps its results in memory and sends every frame to the page
/// (200 000 move units of a piece would be millions of frames).
pub const MAX_RESULT_FRAMES: usize = MAX_UPLOAD_FRAMES;
/// Pieces and results kept in memory (the oldest go first).
pub const KEPT_PIECES: usize = 48;
pub const KEPT_RESULTS: usize = 64;
/// The most points of a trajectory sent to the page for drawing.
const MAX_DRAWN_POINTS: usize = 6000;

/// How the studio is set up.
#[derive(Debug, Clone)]
pub struct StudioConfig {
    /// `--corpus`: a model file (.json) and/or motion files and folders. Folders and
    /// files are the roots pieces may be read from; a model without clips serves none.
    pub corpus: Vec<PathBuf>,
    /// How AMC files are read.
    pub load: LoadOptions,
}

/// A loaded piece: a corpus file or an upload, with its moves.
#[derive(Debug)]
pub struct Piece {
    pub id: String,
    pub name: String,
    /// How a command line names it (the path as given under its root, or the upload's name).
    pub command_path: String,
    pub clip: Clip,
    pub moves: Vec<Range<usize>>,
}

/// A made result: a variation, a hand-shuffled sequence or a tween.
struct Outcome {
    name: String,
    raw: Clip,
    boundaries: Vec<usize>,
    /// The root across `boundaries` the raw clip was made with (`--root`), which the
    /// echoed `choreo smooth --map` applies again.
    root: RootPath,
    map: Option<VariationMap>,
    attractor: Option<AttractorFigure>,
    smoothed: Option<Clip>,
    /// The command that makes `raw`.
    command: String,
    /// The `choreo smooth` command that makes `smoothed` from the raw file.
    smooth_command: Option<String>,
    raw_file: String,
}

/// A learned method's name, for a motion graph its rate (the bits of its fps), and
/// the roles it was learned on where they are a clip's fewer than the corpus's.
type MethodKey = (String, Option<u64>, Option<String>);

/// The studio: its corpus roots, its tweening methods and what the page has made.
pub struct Studio {
    roots: Roots,
    /// What the methods learn from (and the commands it echoes pass as `--corpus`):
    /// the model where one was given, else the clips.
    corpus_args: Vec<PathBuf>,
    load: LoadOptions,
    /// The default method ([`DEFAULT_METHOD`]), learned when the studio opens.
    default_tweening: Arc<Tweening>,
    /// Methods learned since, by name and (for a motion graph) the rate it works at.
    tweenings: Mutex<HashMap<MethodKey, Arc<Tweening>>>,
    pieces: Mutex<Store<Arc<Piece>>>,
    results: Mutex<Store<Arc<Mutex<Outcome>>>>,
    next_id: AtomicU64,
}

// ---- requests and answers (JSON) ----

#[derive(Debug, Serialize)]
pub struct Overview {
    pub roots: Vec<String>,
    pub pieces: Vec<ListedPiece>,
    pub model: ModelSummary,
    pub systems: Vec<SystemInfo>,
    pub mappings: Vec<&'static str>,
    /// The tween methods, the default first.
    pub tween_methods: Vec<&'static str>,
    /// The motion-graph path weight a request without one gets.
    pub path_weight_default: f64,
    /// The root across boundaries: `continue` (the default) or `recorded`.
    pub root_paths: Vec<&'static str>,
    pub limits: Limits,
}

#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// The default method's name.
    pub method: &'static str,
    pub clips: usize,
    /// Postures (per-joint model) or frames (motion graph) learned.
    pub postures: usize,
    pub posture_rate: f64,
    /// The corpus's 99th percentile of the largest joint change, degrees per second.
    pub frame_change_p99_deg_per_s: f64,
}

#[derive(Debug, Serialize)]
pub struct SystemInfo {
    pub name: &'static str,
    pub params: [f64; 3],
    pub ref_ic: [f64; 3],
}

#[derive(Debug, Serialize)]
pub struct Limits {
    pub upload_bytes: usize,
    pub upload_frames: usize,
    pub result_frames: usize,
    /// The most cards a hand-shuffled sequence holds.
    pub cards: usize,
    /// The longest variation, in units (as `choreo vary --length`).
    pub variation_units: usize,
    /// The most frames a tween has between A and B (as `choreo tween --frames`).
    pub frames_between: usize,
}

#[derive(Debug, Deserialize)]
pub struct PieceRequest {
    pub root: usize,
    pub path: String,
}

#[derive(Debug, Deserialize)]
pub struct UploadRequest {
    /// The uploaded file's name (its extension says BVH or AMC).
    pub name: String,
    /// The BVH or AMC text.
    pub text: String,
    /// The ASF text, for an AMC.
    #[serde(default)]
    pub asf: Option<String>,
    /// The AMC's frame rate (default 120).
    #[serde(default)]
    pub amc_fps: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct PieceAnswer {
    pub id: String,
    pub name: String,
    pub command_path: String,
    pub clip: ClipView,
    /// Each move as `[start, end)` frames (`--unit move`).
    pub moves: Vec<[usize; 2]>,
}

#[derive(Debug, Deserialize)]
pub struct VaryRequest {
    pub piece: String,
    #[serde(default = "default_system")]
    pub system: String,
    pub params: Option<[f64; 3]>,
    pub ref_ic: Option<[f64; 3]>,
    pub ic: Option<[f64; 3]>,
    #[serde(default = "default_mapping")]
    pub mapping: String,
    #[serde(default = "default_unit")]
    pub unit: String,
    pub length: Option<usize>,
    /// The root across boundaries (`vary --root`): continue (default) or recorded.
    #[serde(default)]
    pub root: Option<String>,
}

fn default_system() -> String {
    "lorenz".into()
}
fn default_mapping() -> String {
    "nearest".into()
}
fn default_unit() -> String {
    "frame".into()
}

#[derive(Debug, Serialize)]
pub struct VaryAnswer {
    pub result: String,
    pub clip: ClipView,
    pub map: VariationMap,
    /// The output frame where each output position's unit starts.
    pub unit_start_frames: Vec<usize>,
    pub attractor: AttractorView,
    pub analysis: Analysis,
    pub measures: Measures,
    pub command: String,
}

/// Trajectories for drawing (thinned evenly to at most a few thousand points).
#[derive(Debug, Serialize)]
pub struct AttractorView {
    pub reference: Vec<[f32; 3]>,
    pub variation: Vec<[f32; 3]>,
    /// Whether each of `reference` and `variation` is drawn as a line: false where it
    /// was thinned to states too far apart to join (drawn as dots, as `choreo plot
    /// attractor` does: [`choreo_render::attractor::joined_as_a_line`]).
    pub joined: [bool; 2],
    /// The variation's sample at each output position (the state that chose its unit).
    pub samples: Vec<[f32; 3]>,
    /// The reference state labelling each source unit.
    pub labels: Vec<[f32; 3]>,
}

#[derive(Debug, Serialize, Default)]
pub struct Measures {
    pub boundaries: usize,
    /// The largest joint change at a boundary, before smoothing (degrees per frame).
    pub largest_jump_before_deg: f64,
    /// The same after smoothing, over the replaced windows.
    pub largest_jump_after_deg: Option<f64>,
    /// The corpus's p99 of the largest joint change at the clip's frame time (degrees).
    pub corpus_p99_deg: f64,
    pub frames: usize,
    pub duration_s: f64,
}

#[derive(Debug, Deserialize)]
pub struct Card {
    pub piece: String,
    /// The move's index in the piece (`FILE@move:K`).
    #[serde(rename = "move")]
    pub move_index: usize,
}

#[derive(Debug, Deserialize)]
pub struct ShuffleRequest {
    pub cards: Vec<Card>,
    /// The root across boundaries (`splice --root`): continue (default) or recorded.
    #[serde(default)]
    pub root: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct ShuffleAnswer {
    pub result: String,
    pub clip: ClipView,
    /// Output frames where a card does not continue the previous one.
    pub boundaries: Vec<usize>,
    /// The output frame where each card starts.
    pub card_start_frames: Vec<usize>,
    /// The map `choreo splice --map` writes.
    pub map: VariationMap,
    pub measures: Measures,
    pub command: String,
}

#[derive(Debug, Deserialize)]
pub struct SmoothRequest {
    pub result: String,
    /// The tween method (one of `choreo_tween::method::USER_METHODS`; default
    /// `DEFAULT_METHOD`).
    #[serde(default)]
    pub method: Option<String>,
    /// Frames replaced on each side of a boundary (default: grown until within p99).
    pub window: Option<usize>,
    /// How much of the corpus's path a motion-graph tween plays, 0 to 1 (default the
    /// method's, 0.25; `--path-weight`).
    #[serde(default)]
    pub path_weight: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct SmoothAnswer {
    pub result: String,
    pub clip: ClipView,
    pub reports: Vec<BoundaryReport>,
    /// What `choreo smooth --map` prints of them: what became of every boundary (smoothed,
    /// merged into an earlier one's tween, left as it is) and one line per window.
    pub summary: String,
    pub measures: Measures,
    /// Which skeleton the smoothed clip is on, where it is not the main joints alone
    /// (as `choreo smooth` prints it).
    pub skeleton_note: Option<String>,
    pub command: String,
}

#[derive(Debug, Deserialize)]
pub struct Posture {
    pub piece: String,
    pub frame: usize,
}

#[derive(Debug, Deserialize)]
pub struct TweenRequestBody {
    pub from: Posture,
    pub to: Posture,
    /// Frames strictly between A and B (default: chosen from the corpus).
    pub frames: Option<usize>,
    /// The tween method (default `DEFAULT_METHOD`).
    #[serde(default)]
    pub method: Option<String>,
    /// How much of the corpus's path a motion-graph tween plays, 0 to 1 (default the
    /// method's; `--path-weight`).
    #[serde(default)]
    pub path_weight: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct TweenAnswer {
    pub result: String,
    pub clip: ClipView,
    /// What `choreo tween --explain` prints about it.
    pub explain: String,
    pub command: String,
}

/// An export: bytes, their media type and a file name.
pub struct Export {
    pub bytes: Vec<u8>,
    pub content_type: &'static str,
    pub file_name: String,
}

impl Studio {
    /// Opens the corpus: learns the tween model from its clips (or loads a `.json` model).
    pub fn open(config: StudioConfig) -> Result<Studio> {
        let (models, clips): (Vec<&PathBuf>, Vec<&PathBuf>) = config.corpus.iter().partition(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        });
        if models.len() > 1 {
            return Err(StudioError::Invalid(
                "--corpus: expected at most one model file (.json)".into(),
            ));
        }
        let clip_paths: Vec<PathBuf> = clips.into_iter().cloned().collect();
        let roots = Roots::new(&clip_paths)?;
        // A model tweens; the clips beside it are only the roots pieces come from.
        let config = StudioConfig {
            corpus: match models.first() {
                Some(model) => vec![(*model).clone()],
                None => clip_paths,
            },
            load: config.load,
        };
        let default_tweening = Arc::new(open_method(&config, DEFAULT_METHOD, DEFAULT_RATE)?);
        Ok(Studio {
            roots,
            corpus_args: config.corpus,
            load: config.load,
            default_tweening,
            tweenings: Mutex::new(HashMap::new()),
            pieces: Mutex::new(Store::new(KEPT_PIECES)),
            results: Mutex::new(Store::new(KEPT_RESULTS)),
            next_id: AtomicU64::new(1),
        })
    }

    /// The tweening method `method` for clips at `fps` on `skeleton` (their main
    /// joints): the default, or one learned from the corpus on first use and kept; on
    /// the roles of a skeleton that has fewer than the corpus, as the commands learn it
    /// ([`choreo_tween::corpus::tweening_for`]).
    fn tweening(
        &self,
        method: Option<&str>,
        fps: f64,
        skeleton: &choreo_motion::Skeleton,
    ) -> Result<Arc<Tweening>> {
        let method = method.unwrap_or(DEFAULT_METHOD);
        let Some(&method) = USER_METHODS.iter().find(|&&m| m == method) else {
            return Err(StudioError::Invalid(format!(
                "tween method {}: expected one of {}",
                echoed(method),
                USER_METHODS.join(", ")
            )));
        };
        let rate = learns_at_rate(method).then_some(fps.to_bits());
        let fits = self.default_tweening.check_skeleton(skeleton).is_ok();
        if method == DEFAULT_METHOD && fits && (rate.is_none() || fps == DEFAULT_RATE) {
            return Ok(self.default_tweening.clone());
        }
        // The corpus's own roles, or the clip's where they do not fit.
        let roles = (!fits).then(|| {
            skeleton
                .joints()
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(",")
        });
        let key = (method.to_string(), rate, roles);
        if let Some(found) = self.tweenings.lock().expect("methods").get(&key) {
            return Ok(found.clone());
        }
        let learned = Arc::new(tweening_for(
            &self.corpus_args,
            &self.load,
            method,
            fps,
            skeleton,
            &mut |_| {},
        )?);
        self.tweenings
            .lock()
            .expect("methods")
            .insert(key, learned.clone());
        Ok(learned)
    }

    fn fresh_id(&self, prefix: &str) -> String {
        format!("{prefix}{}", self.next_id.fetch_add(1, Ordering::Relaxed))
    }

    /// The roots, the pieces under them, the model and the choices the page offers.
    pub fn overview(&self) -> Overview {
        let systems = ["lorenz", "rossler"]
            .iter()
            .filter_map(|name| System::from_name(name, None).ok())
            .map(|system| SystemInfo {
                name: system.name(),
                params: system.params(),
                ref_ic: system.default_initial_condition(),
            })
            .collect();
        Overview {
            roots: self
                .roots
                .roots()
                .iter()
                .map(|r| r.given.display().to_string())
                .collect(),
            pieces: self.roots.list(),
            model: summary_of(&self.default_tweening),
            systems,
            mappings: vec!["nearest", "dabby", "nearest-x"],
            tween_methods: std::iter::once(DEFAULT_METHOD)
                .chain(USER_METHODS.into_iter().filter(|&m| m != DEFAULT_METHOD))
                .collect(),
            path_weight_default: GraphTweenOptions::default().path_weight,
            root_paths: RootPath::ALL.iter().map(|r| r.name()).collect(),
            limits: Limits {
                upload_bytes: MAX_UPLOAD_BYTES,
                upload_frames: MAX_UPLOAD_FRAMES,
                result_frames: MAX_RESULT_FRAMES,
                cards: MAX_CARDS,
                variation_units: MAX_VARIATION_UNITS,
                frames_between: MAX_FRAMES_BETWEEN,
            },
        }
    }

    /// Loads a clip file under a corpus root.
    pub fn load_piece(&self, request: &PieceRequest) -> Result<PieceAnswer> {
        let path = self.roots.resolve(request.root, &request.path)?;
        let id = format!("corpus:{}:{}", request.root, request.path);
        if let Some(piece) = self.pieces.lock().expect("piece store").get(&id) {
            return Ok(piece_answer(&piece));
        }
        let clip = if clip_format(&path) == Some(ClipFormat::Amc) {
            // The skeleton found once, checked, and read from the path checked.
            let asf = find_asf(&path, &self.load)?;
            let checked =
                self.roots
                    .check_skeleton(request.root, &asf, self.load.asf.as_deref())?;
            load_amc(&path, &checked, &self.load)?
        } else {
            load_clip(&path, &self.load)?
        };
        let piece = self.keep_piece(id, path.display().to_string(), clip)?;
        Ok(piece_answer(&piece))
    }

    /// Reads an uploaded BVH, or an AMC with its ASF.
    pub fn upload(&self, request: &UploadRequest) -> Result<PieceAnswer> {
        let size = request.text.len() + request.asf.as_ref().map_or(0, String::len);
        if size > MAX_UPLOAD_BYTES {
            return Err(StudioError::TooLarge(format!(
                "{}: {size} bytes, expected at most {MAX_UPLOAD_BYTES}",
                request.name
            )));
        }
        let name = Path::new(&request.name)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let path = Path::new(&name);
        let mut clip = match clip_format(path) {
            Some(ClipFormat::Bvh) => parse_bvh(&request.text, path)?,
            Some(ClipFormat::Amc) => {
                let Some(asf_text) = &request.asf else {
                    return Err(StudioError::Invalid(format!(
                        "{name}: an AMC needs its ASF skeleton; upload both files"
                    )));
                };
                let asf = parse_asf(asf_text, Path::new("uploaded.asf"))?;
                let amc = parse_amc(&request.text, path, &asf)?;
                asf.clip(&amc, request.amc_fps.unwrap_or(self.load.amc_fps), "")?
            }
            None => {
                return Err(StudioError::Invalid(format!(
                    "{name:?}: expected a motion file ending in .bvh or .amc"
                )))
            }
        };
        choreo_motion::up::settle_up(&mut clip, self.load.up);
        if clip.frames() > MAX_UPLOAD_FRAMES {
            return Err(StudioError::TooLarge(format!(
                "{name}: {} frames, expected at most {MAX_UPLOAD_FRAMES}",
                clip.frames()
            )));
        }
        clip.name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let id = self.fresh_id("upload:");
        let piece = self.keep_piece(id, name, clip)?;
        Ok(piece_answer(&piece))
    }

    fn keep_piece(&self, id: String, command_path: String, clip: Clip) -> Result<Arc<Piece>> {
        if clip.poses.is_empty() {
            return Err(StudioError::Invalid(format!(
                "{command_path}: expected at least one frame"
            )));
        }
        let moves = units_of(&clip, &UnitKind::parse("move")?)?;
        let piece = Arc::new(Piece {
            name: clip.name.clone(),
            id: id.clone(),
            command_path,
            clip,
            moves,
        });
        self.pieces
            .lock()
            .expect("piece store")
            .insert(id, piece.clone());
        Ok(piece)
    }

    fn piece(&self, id: &str) -> Result<Arc<Piece>> {
        self.pieces
            .lock()
            .expect("piece store")
            .get(id)
            .ok_or_else(|| {
                StudioError::NotFound(format!("piece {}: not loaded (load it first)", echoed(id)))
            })
    }

    fn outcome(&self, id: &str) -> Result<Arc<Mutex<Outcome>>> {
        self.results
            .lock()
            .expect("result store")
            .get(id)
            .ok_or_else(|| {
                StudioError::NotFound(format!("result {}: not found (make it again)", echoed(id)))
            })
    }

    fn keep_outcome(&self, outcome: Outcome) -> String {
        let id = self.fresh_id("r");
        self.results
            .lock()
            .expect("result store")
            .insert(id.clone(), Arc::new(Mutex::new(outcome)));
        id
    }

    /// A chaotic variation of a piece with its map and attractor, as `choreo vary` makes it.
    pub fn vary(&self, request: &VaryRequest) -> Result<VaryAnswer> {
        let piece = self.piece(&request.piece)?;
        let system = System::from_name(&request.system, request.params)?;
        let mapping = Mapping::from_name(&request.mapping)?;
        let unit_kind = UnitKind::parse(&request.unit)?;
        let ref_ic = request
            .ref_ic
            .unwrap_or_else(|| system.default_initial_condition());
        let ic = request.ic.unwrap_or_else(|| default_variation_ic(ref_ic));
        let units = units_of(&piece.clip, &unit_kind)?;
        let source_units = units.len();
        let length = request.length.unwrap_or(source_units);
        if length == 0 || length > MAX_VARIATION_UNITS {
            return Err(StudioError::Invalid(format!(
                "length {length}: expected 1 to {MAX_VARIATION_UNITS} units"
            )));
        }
        let root = root_path(request.root.as_deref())?;
        let mut wrapping = Wrapping::new(system, source_units);
        wrapping.reference_ic = ref_ic;
        let varier = Varier::new(wrapping, source_units, mapping)?;
        let variation = varier.vary(ic, length)?;
        let frames = variation.frames(&units);
        check_result_frames(frames, &format!("length {length}: the variation"))?;
        let assembled = assemble_with_root(&piece.clip, &units, &variation, root)?;
        let mut attractor = AttractorFigure::of_variation(&varier, ic, length)?;
        attractor.title = format!("{}: {}", piece.name, attractor.title);
        let stem = file_stem_of(&piece.name);
        let raw_file = format!("{stem}_variation.bvh");
        let map = VariationMap::new(
            Path::new(&piece.command_path),
            varier.wrapping(),
            ic,
            mapping,
            &unit_kind,
            &units,
            &variation,
            &assembled.boundary_frames,
        )
        .describing(Path::new(&raw_file), assembled.clip.frames());
        let triple = |v: [f64; 3]| v.map(|x| x.to_string()).join(",");
        let command = format!(
            "choreo vary {} --system {} --params {} --ref-ic {} --ic {} --mapping {} --unit {}{} --root {root} -o {raw_file} --map {stem}_variation.json",
            quote(&piece.command_path),
            system.name(),
            triple(system.params()),
            triple(ref_ic),
            triple(ic),
            mapping.name(),
            unit_kind.name(),
            request.length.map_or(String::new(), |l| format!(" --length {l}")),
        );
        let measures = measures(
            &assembled.clip,
            &assembled.boundary_frames,
            None,
            self.default_tweening.change_p99(),
        );
        let clip = clip_view(&assembled.clip, &assembled.boundary_frames);
        let (reference, reference_joined) = thin(&attractor.reference);
        let (variation_states, variation_joined) = thin(&attractor.variation);
        let attractor_view = AttractorView {
            reference,
            variation: variation_states,
            joined: [reference_joined, variation_joined],
            samples: attractor
                .variation_samples
                .iter()
                .map(|s| to_f32(*s))
                .collect(),
            labels: attractor.units.iter().map(|u| to_f32(u.state)).collect(),
        };
        let analysis = variation.analyse(source_units);
        let result = self.keep_outcome(Outcome {
            name: format!("{stem}_variation"),
            raw: assembled.clip,
            boundaries: assembled.boundary_frames,
            root,
            map: Some(map.clone()),
            attractor: Some(attractor),
            smoothed: None,
            command: command.clone(),
            smooth_command: None,
            raw_file,
        });
        Ok(VaryAnswer {
            result,
            clip,
            map,
            unit_start_frames: assembled.unit_start_frames,
            attractor: attractor_view,
            analysis,
            measures,
            command,
        })
    }

    /// A hand-shuffled sequence of moves (from one piece or several on one skeleton).
    pub fn shuffle(&self, request: &ShuffleRequest) -> Result<ShuffleAnswer> {
        if request.cards.is_empty() || request.cards.len() > MAX_CARDS {
            return Err(StudioError::Invalid(format!(
                "{} cards: expected 1 to {MAX_CARDS}",
                request.cards.len()
            )));
        }
        // The distinct pieces, in order of first use.
        let mut pieces: Vec<Arc<Piece>> = Vec::new();
        let mut chosen_piece = Vec::with_capacity(request.cards.len());
        for card in &request.cards {
            let index = match pieces.iter().position(|p| p.id == card.piece) {
                Some(index) => index,
                None => {
                    pieces.push(self.piece(&card.piece)?);
                    pieces.len() - 1
                }
            };
            let piece = &pieces[index];
            if card.move_index >= piece.moves.len() {
                return Err(StudioError::Invalid(format!(
                    "{}@move:{}: the piece has {} moves (0 to {})",
                    piece.command_path,
                    card.move_index,
                    piece.moves.len(),
                    piece.moves.len().saturating_sub(1)
                )));
            }
            chosen_piece.push(index);
        }
        let root = root_path(request.root.as_deref())?;
        // The pieces on one skeleton and frame rate (reduced and resampled as `choreo
        // splice` does), each card the move `FILE@move:K` cuts from its clip there.
        let clips = on_one_skeleton(pieces.iter().map(|p| p.clip.clone()).collect())?;
        let segments = request
            .cards
            .iter()
            .zip(&chosen_piece)
            .map(|(card, &p)| {
                let spec = SegmentSpec {
                    file: PathBuf::from(&pieces[p].command_path),
                    frames: SegmentFrames::Move(card.move_index),
                };
                Ok(Segment {
                    clip: p,
                    frames: spec.frames_in(&clips[p])?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let frames: usize = segments.iter().map(|s| s.frames.len()).sum();
        check_result_frames(frames, &format!("{} cards: the sequence", segments.len()))?;
        let spliced = splice(&clips, &segments, root)?;
        let names: Vec<String> = pieces.iter().map(|p| p.command_path.clone()).collect();
        let map = VariationMap::of_segments(&names, &segments, &spliced.boundary_frames)
            .describing(Path::new("shuffle.bvh"), spliced.clip.frames());
        let words: Vec<String> = request
            .cards
            .iter()
            .zip(&chosen_piece)
            .map(|(card, &p)| {
                format!(
                    "{}@move:{}",
                    quote(&pieces[p].command_path),
                    card.move_index
                )
            })
            .collect();
        let command = format!(
            "choreo splice {} --root {root} -o shuffle.bvh --map shuffle.json",
            words.join(" ")
        );
        let assembled = spliced;
        let measures = measures(
            &assembled.clip,
            &assembled.boundary_frames,
            None,
            self.default_tweening.change_p99(),
        );
        let clip = clip_view(&assembled.clip, &assembled.boundary_frames);
        let result = self.keep_outcome(Outcome {
            name: "shuffle".into(),
            raw: assembled.clip,
            boundaries: assembled.boundary_frames.clone(),
            root,
            map: Some(map.clone()),
            attractor: None,
            smoothed: None,
            command: command.clone(),
            smooth_command: None,
            raw_file: "shuffle.bvh".into(),
        });
        Ok(ShuffleAnswer {
            result,
            clip,
            boundaries: assembled.boundary_frames,
            card_start_frames: assembled.segment_start_frames,
            map,
            measures,
            command,
        })
    }

    /// Smooths a result's boundaries by corpus-based tweens, as `choreo smooth --map` does.
    pub fn smooth(&self, request: &SmoothRequest) -> Result<SmoothAnswer> {
        let outcome = self.outcome(&request.result)?;
        let (raw, boundaries, root, from_map, raw_file) = {
            let outcome = outcome.lock().expect("result");
            (
                outcome.raw.clone(),
                outcome.boundaries.clone(),
                outcome.root,
                outcome.map.is_some(),
                outcome.raw_file.clone(),
            )
        };
        // Smoothed as the echoed `choreo smooth` smooths it, so that the smoothed export
        // is the file that command writes: the raw BVH read back (its numbers as
        // written), and with a map the root rule applied again at its boundaries (which
        // leaves a continued clip as it is, to the last digits).
        let mut raw = parse_bvh(&write_bvh(&raw), Path::new(&raw_file))?;
        if from_map {
            root.apply(&raw.skeleton, &mut raw.poses, &boundaries);
        }
        let reduced = reduce_to_main_joints(&raw)?;
        let tweening =
            self.tweening(request.method.as_deref(), reduced.fps(), &reduced.skeleton)?;
        let method = request.method.as_deref().unwrap_or(DEFAULT_METHOD);
        // smooth_with sorts and merges the boundaries itself.
        let (smoothed, reports) = smooth_with(
            &tweening.smoothing_method_weighted(request.path_weight)?,
            tweening.change_p99(),
            &reduced,
            &boundaries,
            request.window,
        )?;
        let summary = smoothing_summary(
            &boundaries,
            &reports,
            tweening.change_p99() * reduced.frame_time,
            from_map,
        );
        // On the result's own skeleton where that is faithful, as `choreo smooth` writes it.
        let smoothed = on_original_skeleton(&raw, smoothed, &replaced_frames(&reports))?;
        let skeleton_note = skeleton_note(&raw, &smoothed);
        let smoothed = smoothed.into_clip();
        let measures = measures(&raw, &boundaries, Some(&reports), tweening.change_p99());
        let clip = clip_view(&smoothed, &boundaries);
        let corpus: Vec<String> = self
            .corpus_args
            .iter()
            .map(|p| quote(&p.display().to_string()))
            .collect();
        let stem = raw_file.trim_end_matches(".bvh").to_string();
        let map_flag = if from_map {
            format!(" --map {stem}.json --root {root}")
        } else {
            String::new()
        };
        let mut outcome = outcome.lock().expect("result");
        let smooth_command = format!(
            "choreo smooth {raw_file} --corpus {}{map_flag} --method {method}{}{} -o {stem}_smoothed.bvh",
            corpus.join(" "),
            path_weight_flag(request.path_weight),
            request
                .window
                .map_or(String::new(), |k| format!(" --window {k}")),
        );
        let command = format!("{}\n{smooth_command}", outcome.command);
        outcome.smoothed = Some(smoothed);
        outcome.smooth_command = Some(smooth_command);
        Ok(SmoothAnswer {
            result: request.result.clone(),
            clip,
            reports,
            summary,
            measures,
            skeleton_note,
            command,
        })
    }

    /// A tween from one posture to another, as `choreo tween --explain` makes it.
    pub fn tween(&self, request: &TweenRequestBody) -> Result<TweenAnswer> {
        let from_piece = self.piece(&request.from.piece)?;
        let to_piece = self.piece(&request.to.piece)?;
        let from = reduce_to_main_joints(&from_piece.clip)?;
        let to = reduce_to_main_joints(&to_piece.clip)?;
        for (clip, piece, frame) in [
            (&from, &from_piece, request.from.frame),
            (&to, &to_piece, request.to.frame),
        ] {
            if frame >= clip.frames() {
                return Err(StudioError::Invalid(format!(
                    "{}: frame {frame} is past the clip's last frame {}",
                    piece.command_path,
                    clip.frames().saturating_sub(1)
                )));
            }
        }
        TweenRequest::check_target_body(
            (&from_piece.command_path, &from),
            (&to_piece.command_path, &to),
        )?;
        if request
            .frames
            .is_some_and(|n| !(1..=MAX_FRAMES_BETWEEN).contains(&n))
        {
            // As `choreo tween --frames`, which the command shown must stay.
            return Err(StudioError::Invalid(format!(
                "frames: expected 1 to {MAX_FRAMES_BETWEEN} between A and B"
            )));
        }
        let a = request.from.frame;
        let tweening = self.tweening(request.method.as_deref(), from.fps(), &from.skeleton)?;
        let method = request.method.as_deref().unwrap_or(DEFAULT_METHOD);
        let tween_request =
            TweenRequest::from_frame(&from, a, &to.poses[request.to.frame], request.frames);
        let (poses, mut explain) =
            tweening.tween_explained_weighted(&tween_request, request.path_weight)?;
        if let Some(note) = tween_request.from_rest_note() {
            // As `choreo tween --from FILE@0` notes.
            explain.push_str(&format!("\nA is the clip's first frame, {note}."));
        }
        let corpus: Vec<String> = self
            .corpus_args
            .iter()
            .map(|p| quote(&p.display().to_string()))
            .collect();
        let command = format!(
            "choreo tween --corpus {} --from {}@{} --to {}@{}{} --method {method}{} --explain -o tween.bvh",
            corpus.join(" "),
            quote(&from_piece.command_path),
            request.from.frame,
            quote(&to_piece.command_path),
            request.to.frame,
            request
                .frames
                .map_or(String::new(), |n| format!(" --frames {n}")),
            path_weight_flag(request.path_weight),
        );
        let clip = Clip {
            name: "tween".into(),
            skeleton: from.skeleton.clone(),
            frame_time: from.frame_time,
            poses,
        };
        let view = clip_view(&clip, &[]);
        let result = self.keep_outcome(Outcome {
            name: "tween".into(),
            raw: clip,
            boundaries: Vec::new(),
            root: RootPath::Recorded,
            map: None,
            attractor: None,
            smoothed: None,
            command: command.clone(),
            smooth_command: None,
            raw_file: "tween.bvh".into(),
        });
        Ok(TweenAnswer {
            result,
            clip: view,
            explain,
            command,
        })
    }

    /// A result as a file: `raw.bvh`, `smoothed.bvh`, `map.json`, `map.png|svg`,
    /// `attractor.png|svg`, or `command.txt`.
    pub fn export(&self, result: &str, kind: &str) -> Result<Export> {
        let outcome = self.outcome(result)?;
        let outcome = outcome.lock().expect("result");
        let missing = |what: &str| StudioError::NotFound(format!("result {result:?}: {what}"));
        let figure_format = |ext: &str| match ext {
            "png" => Ok((Format::Png, "image/png")),
            "svg" => Ok((Format::Svg, "image/svg+xml")),
            _ => Err(StudioError::Invalid(format!(
                "{}: expected .png or .svg",
                echoed(kind)
            ))),
        };
        let name = &outcome.name;
        match kind {
            "raw.bvh" => Ok(Export {
                bytes: write_bvh(&outcome.raw).into_bytes(),
                content_type: "text/plain; charset=utf-8",
                file_name: outcome.raw_file.clone(),
            }),
            "smoothed.bvh" => {
                let smoothed = outcome
                    .smoothed
                    .as_ref()
                    .ok_or_else(|| missing("not smoothed yet"))?;
                Ok(Export {
                    bytes: write_bvh(smoothed).into_bytes(),
                    content_type: "text/plain; charset=utf-8",
                    file_name: format!("{name}_smoothed.bvh"),
                })
            }
            "map.json" => {
                let map = outcome
                    .map
                    .as_ref()
                    .ok_or_else(|| missing("has no variation map"))?;
                Ok(Export {
                    bytes: map.to_json().into_bytes(),
                    content_type: "application/json",
                    file_name: format!("{name}.json"),
                })
            }
            "command.txt" => Ok(Export {
                bytes: std::iter::once(&outcome.command)
                    .chain(&outcome.smooth_command)
                    .map(|line| format!("{line}\n"))
                    .collect::<String>()
                    .into_bytes(),
                content_type: "text/plain; charset=utf-8",
                file_name: format!("{name}.sh"),
            }),
            _ => {
                let unknown = || {
                    StudioError::NotFound(format!(
                        "export {}: unknown (expected raw.bvh, smoothed.bvh, map.json, command.txt, or map or attractor as .png or .svg)",
                        echoed(kind)
                    ))
                };
                let (figure, ext) = kind.split_once('.').ok_or_else(unknown)?;
                if !["map", "attractor"].contains(&figure) {
                    return Err(unknown());
                }
                let (format, content_type) = figure_format(ext)?;
                let bytes = match figure {
                    "map" => {
                        let map = outcome
                            .map
                            .as_ref()
                            .ok_or_else(|| missing("has no variation map"))?;
                        let mut figure = VariationMapFigure::new(
                            format!(
                                "{} ({}, {} units): variation map",
                                outcome.name, map.mapping, map.unit
                            ),
                            map.chosen.clone(),
                            map.units.len(),
                        );
                        figure.unit_name = map.unit.clone();
                        render(&figure, format)?
                    }
                    "attractor" => {
                        let figure = outcome
                            .attractor
                            .as_ref()
                            .ok_or_else(|| missing("has no attractor"))?;
                        render(figure, format)?
                    }
                    _ => return Err(unknown()),
                };
                Ok(Export {
                    bytes,
                    content_type,
                    file_name: format!("{name}_{figure}.{ext}"),
                })
            }
        }
    }
}

/// The starting rate of the default method when it is a motion graph (a per-joint model
/// has its own posture rate); a clip at another rate learns one at its own.
const DEFAULT_RATE: f64 = 30.0;

/// Learns (or loads) `method` from the studio's `--corpus` as the commands do.
fn open_method(config: &StudioConfig, method: &str, fps: f64) -> Result<Tweening> {
    Ok(tweening_from(
        &config.corpus,
        &config.load,
        method,
        fps,
        &mut |_| {},
    )?)
}

/// ` --path-weight W` where a request sets it, for the command it echoes.
fn path_weight_flag(path_weight: Option<f64>) -> String {
    path_weight.map_or(String::new(), |w| format!(" --path-weight {w}"))
}

/// What the page says of the default method's corpus.
fn summary_of(tweening: &Tweening) -> ModelSummary {
    let size = tweening.corpus_size();
    ModelSummary {
        method: DEFAULT_METHOD,
        clips: size.clips,
        postures: size.postures,
        posture_rate: size.rate,
        frame_change_p99_deg_per_s: tweening.change_p99().to_degrees(),
    }
}

/// Refuses a result beyond [`MAX_RESULT_FRAMES`], before its frames are made.
fn check_result_frames(frames: usize, what: &str) -> Result<()> {
    if frames > MAX_RESULT_FRAMES {
        return Err(StudioError::Invalid(format!(
            "{what} would hold {frames} frames, expected at most {MAX_RESULT_FRAMES} (ask for fewer)"
        )));
    }
    Ok(())
}

/// `--root` as the commands parse it (continue when not given).
fn root_path(text: Option<&str>) -> Result<RootPath> {
    text.map_or(Ok(RootPath::default()), |t| {
        t.parse()
            .map_err(|e: String| StudioError::Invalid(format!("root {e}")))
    })
}

/// Boundaries, the largest jump at them before (and after) smoothing, and the p99.
fn measures(
    raw: &Clip,
    boundaries: &[usize],
    reports: Option<&[BoundaryReport]>,
    change_p99: f64,
) -> Measures {
    let before = boundaries
        .iter()
        .filter(|&&b| b > 0 && b < raw.frames())
        .map(|&b| raw.poses[b - 1].largest_joint_change(&raw.poses[b]))
        .fold(0.0, f64::max);
    Measures {
        boundaries: boundaries.len(),
        largest_jump_before_deg: before.to_degrees(),
        largest_jump_after_deg: reports
            .map(|r| r.iter().map(|r| r.after).fold(0.0, f64::max).to_degrees()),
        corpus_p99_deg: (change_p99 * raw.frame_time).to_degrees(),
        frames: raw.frames(),
        duration_s: raw.duration_s(),
    }
}

fn piece_answer(piece: &Piece) -> PieceAnswer {
    PieceAnswer {
        id: piece.id.clone(),
        name: piece.name.clone(),
        command_path: piece.command_path.clone(),
        clip: clip_view(&piece.clip, &[]),
        moves: piece.moves.iter().map(|m| [m.start, m.end]).collect(),
    }
}

fn to_f32(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// At most [`MAX_DRAWN_POINTS`] evenly spaced points of a trajectory, and whether they
/// are close enough to join with a line.
fn thin(points: &[[f64; 3]]) -> (Vec<[f32; 3]>, bool) {
    let step = points.len().div_ceil(MAX_DRAWN_POINTS).max(1);
    let kept: Vec<[f64; 3]> = points.iter().step_by(step).copied().collect();
    let joined = joined_as_a_line(&kept);
    (kept.into_iter().map(to_f32).collect(), joined)
}

fn file_stem_of(name: &str) -> String {
    let cleaned: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if cleaned.is_empty() {
        "piece".into()
    } else {
        cleaned
    }
}

/// A path echoed for a POSIX shell when it needs it.
fn quote(text: &str) -> String {
    if !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+:@,".contains(c))
    {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}
