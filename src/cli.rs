//! The command line, as clap definitions only: no logic here.

use choreo_chaos::{Integrator, Mapping, SystemKind, UnitKind};
use choreo_motion::reduce::JointSelection;
use choreo_motion::root::RootPath;
use choreo_motion::FrameRef;
use choreo_render::stick::{LengthUnit, View};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// choreo: chaotic variations of dance, and corpus-based in-betweening.
#[derive(Debug, Parser)]
#[command(name = "choreo", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print each clip's joints, frames, frame rate and duration (then name each file
    /// that cannot be read, and exit 2).
    Info(InfoArgs),
    /// Convert a BVH or AMC clip to BVH.
    Convert(ConvertArgs),
    /// Build, learn and study corpora.
    Corpus(CorpusArgs),
    /// Draw a figure: PNG or SVG by the output's extension (GIF for `anim`).
    Plot(PlotArgs),
    /// Make a chaotic variation of a clip: its units replayed in the order a chaotic
    /// trajectory picks them (see docs/variation.md).
    Vary(Box<VaryArgs>),
    /// Measure in-betweening methods (the LAFAN1 protocol) and whole variations (FID,
    /// diversity, foot contact, boundary jumps).
    Eval(EvalArgs),
    /// Corpus-based in-betweening from one posture to another (MotionMind).
    Tween(TweenArgs),
    /// Replace the jarring boundaries of a clip by corpus-based tweens.
    Smooth(SmoothArgs),
    /// A hand-shuffled sequence: segments of one or several clips in the order given,
    /// each continuing on the floor from where the previous one ended.
    Splice(SpliceArgs),
    /// The main job on the authored corpus: vary a piece, smooth it with the default
    /// tween method learned from the other pieces, and write the BVH files, the map, the
    /// model and a figure of each kind.
    Demo(DemoArgs),
    /// The workstation: a local web page to make, audition, hand-shuffle, smooth and
    /// export variations (see docs/studio.md).
    Studio(StudioArgs),
}

/// The studio's corpus when none is given, relative to the current folder (the
/// repository's authored corpus; elsewhere the built-in copy of it).
pub const DEFAULT_STUDIO_CORPUS: &str = "corpus/ballet/bvh";

#[derive(Debug, Args)]
pub struct StudioArgs {
    /// The corpus: a model file (.json) and/or motion files and folders. Its folders
    /// and files are the only ones the page can open; the model smooths and tweens.
    /// Without it, where the current folder has no corpus/ballet/bvh, the built-in
    /// ballet corpus (written to $XDG_CACHE_HOME, else ~/.cache, under
    /// choreo/VERSION/ballet/bvh).
    #[arg(long, num_args = 1.., value_name = "MODEL|FILES|DIRS", default_value = DEFAULT_STUDIO_CORPUS)]
    pub corpus: Vec<PathBuf>,
    /// The address to listen on (loopback unless given; port 0 picks a free one).
    #[arg(
        long,
        value_name = "IP:PORT",
        default_value = "127.0.0.1:8421",
        conflicts_with = "port"
    )]
    pub addr: std::net::SocketAddr,
    /// The port to listen on at the loopback address (`--addr 127.0.0.1:PORT`).
    #[arg(long, value_name = "PORT")]
    pub port: Option<u16>,
    /// Open the page in the desktop's browser.
    #[arg(long)]
    pub open: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// The folder to write into (created if missing).
    #[arg(long, value_name = "DIR", default_value = "choreo-demo")]
    pub out: PathBuf,
    /// A corpus folder: one motion file (.bvh, or .amc with its ASF) per piece
    /// (default: the authored ballet corpus, built into choreo, the same as
    /// corpus/ballet/bvh).
    #[arg(long, value_name = "DIR")]
    pub corpus: Option<PathBuf>,
    /// The piece to vary: a file name in the corpus folder, with or without its `.bvh`
    /// or `.amc`.
    #[arg(long, value_name = "NAME", default_value = "41_enchainement_croise")]
    pub piece: String,
    /// Print how long each step took (on standard error).
    #[arg(long)]
    pub timings: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct CorpusArgs {
    #[command(subcommand)]
    pub command: CorpusCommand,
}

#[derive(Debug, Subcommand)]
pub enum CorpusCommand {
    /// Expand an authored corpus (vocabulary.toml and pieces.toml) into one BVH per piece.
    Build(CorpusBuildArgs),
    /// Learn a tween model from motion files: a whole-pose motion graph (the default),
    /// or MotionMind's per-joint graphs, network and priors (--method hermite or
    /// motionmind-literal).
    Learn(CorpusLearnArgs),
    /// Print a model's statistics: a motion graph's size, planted feet and edges by
    /// kind with their costs; a per-joint model's states, edges, strongly connected
    /// components, mean out-degree and conditional table size for each joint.
    Stats(CorpusStatsArgs),
}

#[derive(Debug, Args)]
pub struct CorpusBuildArgs {
    /// The corpus folder, e.g. corpus/ballet.
    #[arg(value_name = "DIR")]
    pub folder: PathBuf,
    /// The folder to write the BVH files to (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// The seed of the human variability (the committed corpus uses the default).
    #[arg(long, default_value_t = choreo_corpus::DEFAULT_SEED, allow_negative_numbers = true, value_parser = whole_number::<u64>)]
    pub seed: u64,
}

#[derive(Debug, Args)]
pub struct CorpusLearnArgs {
    /// Motion files (.bvh, .amc) or folders of them.
    #[arg(required = true, value_name = "FILES|DIRS")]
    pub paths: Vec<PathBuf>,
    /// The model file to write (JSON).
    #[arg(short, long, value_name = "MODEL.json")]
    pub output: PathBuf,
    /// Postures per second sampled from the clips (per-joint graphs; default 10).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// Grid cell size on each joint's log map, in degrees (per-joint graphs; default 10).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub cell: Option<f64>,
    /// The model to learn: the whole-pose motion graph, or the per-joint graphs that
    /// `hermite` and `motionmind-literal` search.
    #[arg(long, value_enum, default_value_t = TweenMethodName::default())]
    pub method: TweenMethodName,
    /// The motion graph's working rate, frames per second the corpus is resampled to
    /// (motion graph only; default 30).
    #[arg(long, value_name = "FPS", value_parser = positive_rate, allow_negative_numbers = true)]
    pub fps: Option<f64>,
    #[command(flatten)]
    pub amc: AmcArgs,
}

/// The corpus-based tweening methods.
/// Their names are choreo_tween::method::USER_METHODS; the default is its DEFAULT_METHOD.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TweenMethodName {
    /// Exact-length A* on the whole-pose motion graph, warped onto A and B, feet held
    /// (the default).
    MotionGraph,
    /// The velocity-aware Hermite curve with the per-joint MotionMind search.
    Hermite,
    /// The seed's per-joint MotionMind graphs read literally (the paths' offsets
    /// weighted 1, no context velocity), for papers that reproduce the seed.
    MotionmindLiteral,
}

impl TweenMethodName {
    /// The method's name, as choreo_tween::method names it.
    pub fn name(self) -> &'static str {
        match self {
            TweenMethodName::MotionGraph => "motion-graph",
            TweenMethodName::Hermite => "hermite",
            TweenMethodName::MotionmindLiteral => "motionmind-literal",
        }
    }
}

impl Default for TweenMethodName {
    /// choreo_tween::method::DEFAULT_METHOD, which the studio offers first too.
    fn default() -> Self {
        [
            TweenMethodName::MotionGraph,
            TweenMethodName::Hermite,
            TweenMethodName::MotionmindLiteral,
        ]
        .into_iter()
        .find(|m| m.name() == choreo_tween::method::DEFAULT_METHOD)
        .unwrap_or(TweenMethodName::MotionGraph)
    }
}

#[derive(Debug, Args)]
pub struct CorpusStatsArgs {
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(required = true, value_name = "MODEL|FILES|DIRS")]
    pub paths: Vec<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The model to learn from motion files (a model file says what it is).
    #[arg(long, value_enum, default_value_t = TweenMethodName::default())]
    pub method: TweenMethodName,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct TweenArgs {
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(long, required = true, num_args = 1.., value_name = "MODEL|FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    /// Posture A: FILE@FRAME (frames from 0, or a time such as FILE@1.5s; the frames
    /// before it are the context, whose velocity the tween carries on: from frame 0 it
    /// starts from rest).
    #[arg(long, value_name = "FILE@FRAME")]
    pub from: String,
    /// Posture B: FILE@FRAME (or FILE@1.5s).
    #[arg(long, value_name = "FILE@FRAME")]
    pub to: String,
    /// Frames strictly between A and B, 1 to 1000 (default: chosen from the corpus).
    #[arg(long, value_name = "N", value_parser = frames_between, allow_negative_numbers = true)]
    pub frames: Option<usize>,
    /// Draw the path at a temperature instead of taking the most probable one (needs
    /// --seed).
    #[arg(long, requires = "seed")]
    pub sample: bool,
    /// The seed of --sample; only with --sample (without it the most probable path
    /// takes no seed).
    #[arg(long, value_name = "S", requires = "sample", allow_negative_numbers = true, value_parser = whole_number::<u64>)]
    pub seed: Option<u64>,
    /// Print which corpus clips and frame ranges the tween borrowed (motion-graph), or
    /// T and each joint's path of states and its cost (hermite, motionmind-literal).
    #[arg(long)]
    pub explain: bool,
    #[command(flatten)]
    pub tweening: TweenMethodArgs,
    /// The BVH file to write (A, the tween, B).
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct SmoothArgs {
    /// The clip to smooth (.bvh or .amc).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// A model file (.json), or motion files or folders to learn one from.
    #[arg(long, required = true, num_args = 1.., value_name = "MODEL|FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    /// The BVH file to write: on the input's skeleton where the main joints then stay
    /// within 1 % of the body's size of where the smoothing put them, else on the main
    /// joints, with the input on the same joints beside it as OUT.raw.bvh.
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// The map `choreo vary` or `choreo splice` wrote; its `boundaries` (output frame
    /// indices) are smoothed. Without one, only seams are: frames that put 6 or more
    /// joints beyond the clip's own range of change at once, with a jump above the
    /// corpus p99; the clip's own quick moves are left as they are.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// Frames replaced on each side of a boundary (default: grown, up to 1.5 s, until the
    /// jump is within the corpus's 99th percentile, re-tweening the previous window
    /// with it where that one leaves too little room). A run at the clip's start or end shorter
    /// than that is absorbed: the tween starts on the clip's first frame or ends on its
    /// last, replacing the rest of the run. K is 1 to 500.
    #[arg(long, value_name = "K", value_parser = half_window, allow_negative_numbers = true)]
    pub window: Option<usize>,
    #[command(flatten)]
    pub tweening: TweenMethodArgs,
    #[command(flatten)]
    pub root: RootArgs,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct SpliceArgs {
    /// Segments in the order played: FILE@START..END (frames from 0, END excluded;
    /// times as 1.5s..3s; START.. runs to the end), FILE@move:K (the K-th move from
    /// 0, as `--unit move` cuts the clip) or FILE (all of it). Clips on different
    /// skeletons are reduced to the main joints, which must then be the same joints
    /// with rest poses alike (no retargeting); other frame rates are resampled to the
    /// first segment's.
    #[arg(required = true, value_name = "SEG")]
    pub segments: Vec<String>,
    /// The BVH file to write.
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// Also write the map of the sequence (as `choreo vary --map` does), for
    /// `choreo smooth --map` and `choreo plot map`.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    #[command(flatten)]
    pub smoothing: SmoothingArgs,
    #[command(flatten)]
    pub root: RootArgs,
    #[command(flatten)]
    pub amc: AmcArgs,
}

/// The root across each boundary (shared by vary, smooth and splice).
#[derive(Debug, Args)]
pub struct RootArgs {
    /// The root across each boundary: `continue` moves each run (segment) on the floor,
    /// turned about the vertical, to carry on from where the previous one ended;
    /// `recorded` keeps the source's stage positions, jumps included.
    #[arg(id = "root", long = "root", value_name = "continue|recorded", default_value_t = RootPath::Continue)]
    pub path: RootPath,
}

/// `--smooth` with its corpus and method (shared by vary and splice).
#[derive(Debug, Args)]
pub struct SmoothingArgs {
    /// Smooth every boundary by corpus-based tweens, as `choreo smooth --map` does (on
    /// the source's skeleton where that is faithful, else on the main joints; a run at
    /// either end too short to tween into is absorbed by the tween, which starts on the
    /// first frame or ends on the last).
    #[arg(long, requires = "corpus")]
    pub smooth: bool,
    /// The corpus for --smooth: a model file (.json), or motion files or folders.
    #[arg(long, num_args = 1.., value_name = "MODEL|FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    #[command(flatten)]
    pub tweening: TweenMethodArgs,
}

/// The tweening method (shared by tween, smooth, and vary and splice with --smooth).
#[derive(Debug, Clone, Copy, Args)]
pub struct TweenMethodArgs {
    /// The tweening method.
    #[arg(long, value_enum, default_value_t = TweenMethodName::default())]
    pub method: TweenMethodName,
    /// How much of the corpus's path a motion-graph tween plays against the
    /// velocity-aware curve from A to B: 0 the curve alone, 1 the path alone (default
    /// 0.25, the most accurate on held-out takes; docs/algorithms.md). Where the dancer
    /// travels the weight rises towards 1 (all of it from 0.9 body heights a second: a
    /// walk's or a run's strides), except at 0. More plays more of the corpus's own
    /// movement, such as a run's strides and arm swings, further from the average.
    #[arg(long, value_name = "W", value_parser = unit_weight, allow_negative_numbers = true)]
    pub path_weight: Option<f64>,
}

/// How to read AMC files (shared by every command that loads clips).
#[derive(Debug, Args)]
pub struct AmcArgs {
    /// The ASF skeleton for AMC files that have none beside them.
    #[arg(long, value_name = "FILE")]
    pub asf: Option<PathBuf>,
    /// The frame rate AMC files are read at (they do not say; CMU recorded at 120).
    #[arg(long, value_name = "N", default_value_t = 120.0, value_parser = positive_rate, allow_negative_numbers = true)]
    pub amc_fps: f64,
    /// Which way is up in the files: y, z (turned onto Y up as read), or auto (Y, unless
    /// the figure stands along +Z in most of its frames, as in some Blender and Max
    /// exports).
    #[arg(long, value_name = "auto|y|z", default_value = "auto")]
    pub up: choreo_motion::up::UpAxis,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Motion files (.bvh, .amc) or folders to search for them.
    #[arg(required = true, value_name = "FILE|DIR")]
    pub paths: Vec<PathBuf>,
    /// Print a JSON array of {path, name, joints, frames, fps, duration_s, up}.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The clip to convert (.bvh or .amc).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// The BVH file to write.
    #[arg(short, long, value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// Joints to keep: `main` (the main-joint roles, named by role), `all`, or the
    /// file's joint names separated by commas (the root is always kept). Dropped
    /// joints fold into the kept ones; kept joints keep their global positions.
    #[arg(long, value_name = "main|all|NAME,...", default_value = "all")]
    pub joints: JointSelection,
    /// Resample to N frames per second (slerp; the duration is kept).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub fps: Option<f64>,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    #[command(subcommand)]
    pub figure: PlotFigure,
}

/// The figures `choreo plot` draws. Frame numbers count from 0, as in `choreo tween`.
#[derive(Debug, Subcommand)]
pub enum PlotFigure {
    /// A stick figure of one posture: bones, joints, left and right sides, the floor.
    Pose(PlotPoseArgs),
    /// A filmstrip: a tween (--from F --to G) or the frames around a boundary
    /// (--boundary K, optionally against --smoothed FILE2).
    Filmstrip(PlotFilmstripArgs),
    /// Joint-angle traces over time: knees' and elbows' flexion, other joints' Euler
    /// angles in their channel order (--angles euler for Euler angles everywhere).
    Angles(PlotAnglesArgs),
    /// A GIF of a clip, or of two side by side (e.g. raw and smoothed).
    Anim(PlotAnimArgs),
    /// The variation map (from `choreo vary --map`): output position against the chosen
    /// source unit, runs and boundaries.
    Map(PlotMapArgs),
    /// The attractor of a variation map: the reference and variation trajectories,
    /// recomputed from the map's system, parameters and initial conditions, in 3-D and
    /// on the three planes, with the labelled unit states.
    Attractor(PlotAttractorArgs),
    /// A joint transition graph of a per-joint model (`choreo corpus learn --method
    /// hermite`): states as
    /// numbered nodes, transitions shaded and widened by probability.
    Graph(PlotGraphArgs),
}

#[derive(Debug, Args)]
pub struct PlotMapArgs {
    /// The variation map (JSON).
    #[arg(value_name = "MAP.json")]
    pub map: PathBuf,
    #[command(flatten)]
    pub output: FigureOutput,
}

#[derive(Debug, Args)]
pub struct PlotAttractorArgs {
    /// The variation map (JSON).
    #[arg(value_name = "MAP.json")]
    pub map: PathBuf,
    #[command(flatten)]
    pub output: FigureOutput,
}

#[derive(Debug, Args)]
pub struct FigureOutput {
    /// The output file: .png or .svg.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// The figure's title (default: made from the input).
    #[arg(long)]
    pub title: Option<String>,
    /// Record this resolution in a PNG (dots per inch), so that a document places the
    /// figure at its width in pixels / DPI inches.
    #[arg(long, value_name = "DPI", value_parser = figure_dpi, allow_negative_numbers = true)]
    pub dpi: Option<u32>,
    /// The PNG's width in pixels: the figure is drawn at its own size and resampled to
    /// it, the height in proportion (text scales with it, as in a document).
    #[arg(long, value_name = "PIXELS", value_parser = figure_width, allow_negative_numbers = true)]
    pub width: Option<u32>,
}

/// `plot anim`'s output: a GIF, drawn at its own size (no --dpi or --width).
#[derive(Debug, Args)]
pub struct AnimOutput {
    /// The output file: .gif.
    #[arg(short, long, value_name = "OUT.gif")]
    pub output: PathBuf,
    /// The animation's title (default: made from the inputs).
    #[arg(long)]
    pub title: Option<String>,
}

#[derive(Debug, Args)]
pub struct PlotPoseArgs {
    /// The clip and frame, as FILE@FRAME (e.g. dance.bvh@120, or a time: dance.bvh@1.5s).
    #[arg(value_name = "FILE@FRAME")]
    pub input: String,
    /// A view: front, side, top, oblique, or AZIMUTH:ELEVATION in degrees; repeat for
    /// several panels side by side (default: front and side).
    #[arg(long = "view", value_name = "VIEW")]
    pub views: Vec<View>,
    /// The skeleton's length unit for the scale bar: mm, cm, m, in, ft, or a name
    /// (default: an ASF's own unit; for a BVH, cm or m from the figure's height).
    #[arg(long, value_name = "UNIT")]
    pub units: Option<LengthUnit>,
    #[command(flatten)]
    pub output: FigureOutput,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct PlotFilmstripArgs {
    /// The clip (.bvh or .amc).
    pub input: PathBuf,
    /// The start posture's frame (a tween filmstrip; a frame from 0 or a time such as 1.5s).
    #[arg(
        long,
        value_name = "F",
        requires = "to",
        conflicts_with = "boundary",
        allow_negative_numbers = true
    )]
    pub from: Option<FrameRef>,
    /// The end posture's frame (or time).
    #[arg(
        long,
        value_name = "G",
        requires = "from",
        allow_negative_numbers = true
    )]
    pub to: Option<FrameRef>,
    /// At most this many frames between start and end (sampled evenly; 1 to 64).
    #[arg(long, default_value_t = 16, allow_negative_numbers = true, value_parser = film_frames)]
    pub frames: usize,
    /// The first frame after a variation boundary (or its time, e.g. 1.5s): draws the
    /// frames around it. A filmstrip takes this or --from with --to.
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub boundary: Option<FrameRef>,
    /// The smoothed clip, drawn below the raw one around the boundary.
    #[arg(long, value_name = "FILE2", requires = "boundary")]
    pub smoothed: Option<PathBuf>,
    /// Frames drawn on each side of the boundary (1 to 40).
    #[arg(long, default_value_t = 5, allow_negative_numbers = true, value_parser = film_around)]
    pub around: usize,
    /// front, side, top, oblique, or AZIMUTH:ELEVATION in degrees (top: one floor frame
    /// for every panel, so that travel shows).
    #[arg(long, default_value = "oblique")]
    pub view: View,
    /// The skeleton's length unit for the scale bar, as for `plot pose`.
    #[arg(long, value_name = "UNIT")]
    pub units: Option<LengthUnit>,
    #[command(flatten)]
    pub output: FigureOutput,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct PlotAnglesArgs {
    /// The clip (.bvh or .amc).
    pub input: PathBuf,
    /// The joints to trace, comma-separated: the file's own names (rtibia) or main-joint
    /// roles (r_knee), a file's own name first.
    #[arg(long, value_delimiter = ',', required = true)]
    pub joints: Vec<String>,
    /// The same clip after smoothing (same frame rate and frame count), traced solid
    /// over the raw one (dashed); its Euler angles are shifted by whole turns to within
    /// 180 degrees of the raw ones at each frame, so that the two differ only by what
    /// smoothing changed.
    #[arg(long, value_name = "FILE2")]
    pub smoothed: Option<PathBuf>,
    /// A boundary's first frame (or time, e.g. 1.5s), marked on the traces; repeat or
    /// comma-separate.
    #[arg(
        long = "boundary",
        value_name = "K",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub boundaries: Vec<FrameRef>,
    /// A variation map whose boundaries are marked on the traces.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// How boundaries are marked: none, lines across the panels, or ticks at their top
    /// (default: lines for up to 40 boundaries, else ticks).
    #[arg(long = "boundaries", value_enum, value_name = "none|lines|ticks")]
    pub boundaries_as: Option<BoundaryMarksArg>,
    /// Which angles: flexion draws a hinge joint (knee, elbow) as the angle between its
    /// two bones (0 = straight, one trace) and the other joints as Euler angles; euler
    /// draws every joint's Euler angles in its channel order. Euler traces are unwrapped
    /// over time (no jump of a whole turn), each starting in (-180, 180] degrees.
    #[arg(long, value_enum, default_value_t = AngleKindArg::Flexion)]
    pub angles: AngleKindArg,
    #[command(flatten)]
    pub output: FigureOutput,
    #[command(flatten)]
    pub amc: AmcArgs,
}

/// `plot angles --angles`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AngleKindArg {
    Euler,
    Flexion,
}

/// `plot angles --boundaries-as`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BoundaryMarksArg {
    None,
    Lines,
    Ticks,
}

#[derive(Debug, Args)]
pub struct PlotAnimArgs {
    /// The clip (.bvh or .amc).
    pub input: PathBuf,
    /// A second clip shown beside the first (e.g. the smoothed variation).
    pub second: Option<PathBuf>,
    /// front, side, top, oblique, or AZIMUTH:ELEVATION in degrees.
    #[arg(long, default_value = "oblique")]
    pub view: View,
    /// At most this many GIF frames per second (frames are skipped evenly above it).
    #[arg(long, default_value_t = 25.0, allow_negative_numbers = true)]
    pub fps: f64,
    /// The first frame shown (or its time, e.g. 1.5s).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub from: Option<FrameRef>,
    /// The last frame shown, included (or its time).
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    pub to: Option<FrameRef>,
    #[command(flatten)]
    pub output: AnimOutput,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct VaryArgs {
    /// The clip to vary (.bvh or .amc).
    #[arg(value_name = "SOURCE")]
    pub source: PathBuf,
    /// The BVH file to write (not needed with --sweep).
    #[arg(short, long, value_name = "OUT.bvh", required_unless_present = "sweep")]
    pub output: Option<PathBuf>,
    /// The dynamical system.
    #[arg(long, value_name = "lorenz|rossler", default_value = "lorenz")]
    pub system: SystemKind,
    /// The system's parameters (Lorenz sigma,r,b default 10,28,8/3; Rossler a,b,c default 0.2,0.2,5.7).
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub params: Option<String>,
    /// The reference trajectory's initial condition (default 10,10,10 for Lorenz, 1,1,1 for Rossler).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub ref_ic: Option<String>,
    /// The variation's initial condition (default: the reference's with x - 0.001).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub ic: Option<String>,
    /// Make N variations, written as OUT_1.bvh ... OUT_N.bvh (and MAP_1.json ...),
    /// from N x offsets of the reference initial condition: --offsets, or spread on
    /// a log scale from -1e-4 to -1e-1.
    #[arg(long, value_name = "N", conflicts_with_all = ["ic", "sweep"], value_parser = clap::builder::RangedI64ValueParser::<u64>::new().range(1..=1000), allow_negative_numbers = true)]
    pub count: Option<u64>,
    /// The x offsets of --count's variations, comma-separated (e.g. 1e-3,-1e-3,0.05).
    #[arg(
        long,
        value_name = "OFFSETS",
        requires = "count",
        allow_hyphen_values = true
    )]
    pub offsets: Option<String>,
    /// How a variation state picks a source unit.
    #[arg(
        long,
        value_name = "nearest|dabby|nearest-x",
        default_value = "nearest"
    )]
    pub mapping: Mapping,
    /// What a unit is: one frame, one move (cut at the body's stillest moments; move:S
    /// sets the shortest move in seconds, default 0.5), or chunks of K frames.
    #[arg(long, value_name = "frame|move|chunk:K", default_value = "frame")]
    pub unit: UnitKind,
    /// The variation's length in units, 1 to 200000 (default: the source's number of
    /// units); the variation may hold at most 200000 frames, however long its units.
    #[arg(long, value_name = "M", value_parser = variation_length, allow_negative_numbers = true)]
    pub length: Option<usize>,
    /// Also write the map of the variation as JSON.
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// Print the analysis: fraction kept, opening, boundaries, distinct units, longest run.
    #[arg(long)]
    pub report: bool,
    /// Print the analysis for each of these offsets of the reference's x initial
    /// condition (comma-separated, e.g. 1e-4,1e-3,1e-2,0.1,1) instead of writing a
    /// variation: it takes no -o, --map, --report, --smooth, --ic or --count.
    #[arg(
        long,
        value_name = "OFFSETS",
        allow_hyphen_values = true,
        conflicts_with_all = ["output", "map", "report", "smooth", "ic"]
    )]
    pub sweep: Option<String>,
    /// The integrator: fixed-step RK4, or adaptive Dopri5 sampled at the same times.
    #[arg(long, value_name = "rk4|dopri5", default_value = "rk4")]
    pub integrator: Integrator,
    /// The step h (default 0.01).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Steps between two units' states (default: the units spread over 40 time units
    /// of Lorenz, 600 of Rossler).
    #[arg(long, value_name = "STEPS", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    pub stride: Option<usize>,
    #[command(flatten)]
    pub smoothing: SmoothingArgs,
    #[command(flatten)]
    pub root: RootArgs,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct EvalArgs {
    #[command(subcommand)]
    pub command: EvalCommand,
}

#[derive(Debug, Subcommand)]
pub enum EvalCommand {
    /// In-betweening methods on the windows of the test clips, against the baselines:
    /// L2Q, L2P, NPSS, foot skating, range violations, end jumps and time.
    Inbetween(InbetweenArgs),
    /// Whole variations of each source, raw and smoothed, beside the source and a random
    /// shuffle: FID_k, FID_g, Div_k, Div_g, PFC, foot skating, range violations, boundary
    /// jumps, units kept, opening and longest held pose (see docs/evaluation.md).
    Variation(VariationArgs),
}

#[derive(Debug, Args)]
pub struct VariationArgs {
    /// The source clips or folders to vary.
    #[arg(required = true, num_args = 1.., value_name = "SOURCE")]
    pub sources: Vec<PathBuf>,
    /// The corpus clips or folders: the real dance the measures compare with, and what
    /// the smoothing methods learn from.
    #[arg(long, required = true, num_args = 1.., value_name = "FILES|DIRS")]
    pub corpus: Vec<PathBuf>,
    /// Offsets of the variation's initial condition from the reference's, along each
    /// seed's direction (seed 0's is -x, so 1e-3 lowers x by 1e-3, as `vary --offsets
    /// -1e-3` does; a negative offset goes the other way).
    #[arg(
        long,
        default_value = "1e-4,1e-3,1e-2,1e-1,1",
        value_name = "X,X,...",
        allow_hyphen_values = true
    )]
    pub offsets: String,
    /// Chaotic systems (lorenz, rossler).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "lorenz",
        value_name = "NAME,..."
    )]
    pub systems: Vec<SystemKind>,
    /// Mappings (nearest, dabby, nearest-x).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "nearest",
        value_name = "NAME,..."
    )]
    pub mappings: Vec<Mapping>,
    /// Units (frame, move, move:SECONDS, chunk:K).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "frame",
        value_name = "UNIT,..."
    )]
    pub units: Vec<UnitKind>,
    /// In-betweening methods that smooth each boundary (choreo-tween's as `choreo smooth`
    /// tweens a window: a motion graph's kept within the corpus p99 where it can be).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "interp",
        value_name = "NAME,..."
    )]
    pub smooth_methods: Vec<String>,
    /// Variations per setting (seed 0 moves the initial condition along -x, the others
    /// along seeded random directions).
    #[arg(long, default_value_t = 1, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    pub seeds: usize,
    /// Seconds a feature segment lasts.
    #[arg(
        long,
        default_value_t = 5.0,
        value_name = "S",
        allow_negative_numbers = true,
        value_parser = positive_seconds
    )]
    pub segment: f64,
    /// Seconds between feature segments.
    #[arg(
        long,
        default_value_t = 0.5,
        value_name = "S",
        allow_negative_numbers = true,
        value_parser = positive_seconds
    )]
    pub hop: f64,
    /// Frames replaced on each side of a boundary when smoothing (1 to 500, as `smooth
    /// --window`).
    #[arg(long, default_value_t = 8, value_name = "N", allow_negative_numbers = true, value_parser = half_window)]
    pub half_window: usize,
    /// Write every number and the protocol as JSON here.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Draw the measures against the offset here (PNG or SVG).
    #[arg(long, value_name = "OUT.png|svg")]
    pub plot: Option<PathBuf>,
    /// The --plot PNG's resolution (dots per inch), as plot's --dpi.
    #[arg(long, value_name = "DPI", value_parser = clap::value_parser!(u32).range(1..=10000), allow_negative_numbers = true)]
    pub dpi: Option<u32>,
    /// The --plot PNG's width in pixels, as plot's --width.
    #[arg(long, value_name = "PIXELS", value_parser = clap::value_parser!(u32).range(16..=20000), allow_negative_numbers = true)]
    pub width: Option<u32>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct InbetweenArgs {
    /// Training clips or folders: what methods learn from, and the normalisation
    /// statistics, joint ranges and per-frame change percentiles.
    #[arg(long, required = true, num_args = 1.., value_name = "FILE|DIR")]
    pub corpus: Vec<PathBuf>,
    /// Test clips or folders: the windows to measure on.
    #[arg(long, required = true, num_args = 1.., value_name = "FILE|DIR")]
    pub test: Vec<PathBuf>,
    /// Transition lengths n, in frames at 30 fps.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "5,15,30",
        value_name = "N,N,...",
        // So that a list that starts with a negative number (`-5,15`) reaches the
        // number's own check instead of being read as a flag.
        allow_hyphen_values = true,
        value_parser = whole_number::<usize>
    )]
    pub lengths: Vec<usize>,
    /// Methods to measure.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "zero,interp",
        value_name = "NAME,..."
    )]
    pub methods: Vec<String>,
    /// Write the report as JSON here (it always holds each joint's NPSS).
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Also print each joint's NPSS per length and method, with its ratio to
    /// interpolation's: which joints a method gains or loses on.
    #[arg(long)]
    pub npss_by_joint: bool,
    /// Also print, per length and method, its K windows of highest NPSS, and the K on
    /// which its NPSS most exceeds interpolation's on the same window (clip, second,
    /// NPSS and L2P beside interp's): which moves a method loses on. The JSON report
    /// always holds every window's.
    #[arg(long, value_name = "K", allow_negative_numbers = true, value_parser = one_or_more_windows)]
    pub worst_windows: Option<usize>,
    /// Also print, per length, each test clip's windows, its share of interpolation's
    /// NPSS, and each method's NPSS ratio to interp's on that clip and on all the
    /// others: which takes a result rests on.
    #[arg(long)]
    pub by_clip: bool,
    /// Also print each method's L2Q, L2P and NPSS ratios to each `--relative-to`
    /// method with 95% intervals from a paired bootstrap over the test windows (this
    /// many resamples, a fixed seed), and foot skating over the ground truth's with its
    /// interval: which differences the test split can tell apart.
    #[arg(long, value_name = "RESAMPLES", value_parser = clap::value_parser!(u32).range(1..=1_000_000), allow_negative_numbers = true)]
    pub bootstrap: Option<u32>,
    /// The methods the `--bootstrap` ratios are to (each one of `--methods`).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "interp",
        value_name = "NAME,...",
        requires = "bootstrap"
    )]
    pub relative_to: Vec<String>,
    #[command(flatten)]
    pub amc: AmcArgs,
}

#[derive(Debug, Args)]
pub struct PlotGraphArgs {
    /// The per-joint model (JSON, from `choreo corpus learn --method hermite`; a
    /// motion graph has no per-joint graphs).
    #[arg(value_name = "MODEL.json")]
    pub model: PathBuf,
    /// The joint whose transition graph is drawn: a main-joint role (r_knee) or the
    /// corpus's own name for it (rtibia).
    #[arg(long)]
    pub joint: String,
    /// Draw at most this many states, the most visited ones (edges among them).
    #[arg(long, default_value_t = 40, allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    pub max_states: usize,
    /// Also draw each state's self-loop (every state has one).
    #[arg(long)]
    pub self_loops: bool,
    /// Leave out transitions less probable than this.
    #[arg(
        long,
        value_name = "P",
        default_value_t = 0.05,
        allow_negative_numbers = true
    )]
    pub min_probability: f64,
    /// Also draw states left with no edge to another drawn state.
    #[arg(long)]
    pub isolated: bool,
    /// Node placement: force (a force layout started from the log-map projection) or
    /// projection (the principal axes of the states' log maps).
    #[arg(long, value_enum, default_value_t = LayoutArg::Force)]
    pub layout: LayoutArg,
    /// The force layout's seed.
    #[arg(long, default_value_t = 7, allow_negative_numbers = true, value_parser = whole_number::<u64>)]
    pub seed: u64,
    #[command(flatten)]
    pub output: FigureOutput,
}

/// `plot graph --layout`: how the states are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LayoutArg {
    // The flag's help says what each placement is.
    Force,
    Projection,
}

/// `plot --dpi`: a whole number of dots per inch, 1 to 10000.
fn figure_dpi(text: &str) -> Result<u32, String> {
    whole_number_within(
        text,
        1..=10_000,
        "expected a whole number of dots per inch, 1 to 10000",
    )
    .map(|dpi| dpi as u32)
}

/// `plot --width`: a whole number of pixels, 16 to 20000.
fn figure_width(text: &str) -> Result<u32, String> {
    whole_number_within(
        text,
        16..=20_000,
        "expected a whole number of pixels, 16 to 20000",
    )
    .map(|width| width as u32)
}

/// `plot filmstrip --frames`: 1 to 64 frames between start and end (8 lines of 8).
fn film_frames(text: &str) -> Result<usize, String> {
    whole_number_within(
        text,
        1..=64,
        "expected 1 to 64 frames between start and end (0 would show none; 64 are 8 lines of panels)",
    )
}

/// `plot filmstrip --around`: 1 to 40 frames on each side of the boundary.
fn film_around(text: &str) -> Result<usize, String> {
    whole_number_within(
        text,
        1..=40,
        "expected 1 to 40 frames on each side of the boundary (0 would show none; 40 a side are 8 lines of 10 panels a row)",
    )
}

/// A weight from 0 to 1 (NaN and the infinities refused).
fn unit_weight(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(weight) if (0.0..=1.0).contains(&weight) => Ok(weight),
        _ => Err("expected a weight from 0 to 1".into()),
    }
}

/// `tween --frames`: 1 to [`choreo_tween::MAX_FRAMES_BETWEEN`] frames between A and B.
fn frames_between(text: &str) -> Result<usize, String> {
    let max = choreo_tween::MAX_FRAMES_BETWEEN;
    whole_number_within(
        text,
        1..=max,
        &format!(
            "expected 1 to {max} frames between A and B (0 would be a cut with no tween; \
             {max} is {:.0} s at 30 fps, far longer than any transition)",
            max as f64 / 30.0
        ),
    )
}

/// `smooth --window` and `eval variation --half-window`: 1 to half of [`choreo_tween::MAX_FRAMES_BETWEEN`] frames on each
/// side of a boundary, so that a window's tween is no longer than `tween --frames` takes.
fn half_window(text: &str) -> Result<usize, String> {
    let max = choreo_tween::smooth::MAX_FIXED_HALF_WINDOW;
    whole_number_within(
        text,
        1..=max,
        &format!(
            "expected 1 to {max} frames on each side of a boundary (0 would replace none; \
             {max} a side make a {}-frame tween, the most tween --frames takes)",
            2 * max
        ),
    )
}

/// `vary --length`: 1 to [`choreo_chaos::MAX_VARIATION_UNITS`] units.
fn variation_length(text: &str) -> Result<usize, String> {
    let max = choreo_chaos::MAX_VARIATION_UNITS;
    whole_number_within(
        text,
        1..=max,
        &format!(
            "expected 1 to {max} units ({max} frames are {:.0} minutes at 120 fps; the \
             studio's limit on units too)",
            max as f64 / 120.0 / 60.0
        ),
    )
}

/// A whole number (0, 1, 2, ...) that fits `T`: a negative one, a fraction or a word
/// is refused saying so (clap lets a negative number reach it, rather than reading
/// `-5` as flags).
fn whole_number<T: std::str::FromStr>(text: &str) -> Result<T, String> {
    text.parse::<T>().map_err(|_| {
        if text.parse::<i128>().is_ok_and(|n| n >= 0) {
            "too large a whole number".to_string()
        } else {
            "expected a whole number (0, 1, 2, ...)".to_string()
        }
    })
}

/// A whole number in `range`, else `expected` (which says the range and why).
fn whole_number_within(
    text: &str,
    range: std::ops::RangeInclusive<usize>,
    expected: &str,
) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if range.contains(&n) => Ok(n),
        _ => Err(expected.to_string()),
    }
}

/// A duration: a finite number of seconds above 0 (at most a day).
fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(seconds) if seconds.is_finite() && seconds > 0.0 && seconds <= 86_400.0 => Ok(seconds),
        _ => Err("expected a number of seconds above 0 (at most 86400)".into()),
    }
}

/// `--worst-windows`: 1 or more (0 would print empty tables).
fn one_or_more_windows(text: &str) -> Result<usize, String> {
    whole_number_within(text, 1..=usize::MAX, "expected 1 or more windows")
}

/// A frame rate: a finite number above 0 and at most 10^6 frames per second.
fn positive_rate(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(rate) if rate.is_finite() && rate > 0.0 && rate <= 1e6 => Ok(rate),
        Ok(_) => Err("expected a frame rate above 0 and at most 1e6".into()),
        Err(_) => Err("expected a number of frames per second".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::TweenMethodName;
    use clap::ValueEnum;

    #[test]
    fn the_method_names_and_default_are_the_tween_crates() {
        let names: Vec<&str> = TweenMethodName::value_variants()
            .iter()
            .map(|m| m.name())
            .collect();
        assert_eq!(names, choreo_tween::method::USER_METHODS);
        for method in TweenMethodName::value_variants() {
            let possible = method.to_possible_value().unwrap();
            assert_eq!(possible.get_name(), method.name());
        }
        assert_eq!(
            TweenMethodName::default().name(),
            choreo_tween::method::DEFAULT_METHOD
        );
    }
}
