//! Bad input of every kind the commands can be given. Each case asserts what a user
//! relies on: exit code 2, one line on stderr starting `choreo: error: ` that names
//! the file (and the line, where there is one), no panic, and no output written.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

/// A valid two-joint BVH: 9 channels, 2 frames; frame lines are 15 and 16.
const BVH: &str = "HIERARCHY
ROOT hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT knee
  {
    OFFSET 0 -40 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
0 90 0 0 0 0 10 0 0
1 90 0 5 0 0 20 0 0
";
/// The 1-based line of the first BVH frame.
const BVH_FIRST_FRAME_LINE: usize = 19;

/// A valid ASF: a root and two bones.
const ASF: &str = ":units
  length 1
  angle deg
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    name thigh
    direction 0 -1 0
    length 5
    axis 0 0 0 XYZ
    dof rx ry rz
  end
  begin
    name shin
    direction 0 -1 0
    length 5
    axis 0 0 0 XYZ
    dof rx
  end
:hierarchy
  begin
    root thigh
    thigh shin
  end
";

/// A valid AMC for [`ASF`]: 2 frames, lines 1 to 9.
const AMC: &str = ":FULLY-SPECIFIED
:DEGREES
1
root 0 5 0 0 0 0
thigh 10 0 0
shin 5
2
root 0 5 0 0 0 0
thigh 20 0 0
shin 6
";

fn choreo<S: AsRef<OsStr>>(args: &[S]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the choreo binary runs")
}

/// Asserts the command refused its input the way every command must.
#[track_caller]
fn assert_refused(output: &Output, names: &str, line: Option<usize>) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(
        output.status.code(),
        Some(2),
        "exit code; stderr: {stderr}; stdout: {}",
        String::from_utf8_lossy(&output.stdout)
    );
    assert!(!stderr.contains("panicked"), "a panic: {stderr}");
    assert!(
        stderr.ends_with('\n') && stderr.trim_end().lines().count() == 1,
        "one line on stderr, found: {stderr:?}"
    );
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    match line {
        Some(line) => assert!(
            stderr.contains(&format!("{names}:{line}:")),
            "names {names}:{line}: {stderr}"
        ),
        None => assert!(stderr.contains(names), "names {names}: {stderr}"),
    }
    stderr
}

/// A scratch folder with the given files.
fn folder_with(files: &[(&str, &[u8])]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (name, bytes) in files {
        std::fs::write(dir.path().join(name), bytes).expect("writing a test file");
    }
    dir
}

/// Every command that reads a clip, run on `input`, each with its outputs in `out`.
fn reader_commands(input: &Path, out: &Path) -> Vec<Vec<std::ffi::OsString>> {
    let file = input.as_os_str().to_owned();
    let at = |frame: usize| {
        let mut text = input.as_os_str().to_owned();
        text.push(format!("@{frame}"));
        text
    };
    let output = |name: &str| out.join(name).into_os_string();
    let args = |list: &[&OsStr]| list.iter().map(|a| a.to_os_string()).collect::<Vec<_>>();
    vec![
        args(&[OsStr::new("info"), &file]),
        args(&[
            OsStr::new("convert"),
            &file,
            OsStr::new("-o"),
            &output("out.bvh"),
        ]),
        args(&[
            OsStr::new("vary"),
            &file,
            OsStr::new("-o"),
            &output("vary.bvh"),
        ]),
        args(&[
            OsStr::new("corpus"),
            OsStr::new("learn"),
            &file,
            OsStr::new("-o"),
            &output("model.json"),
        ]),
        args(&[OsStr::new("corpus"), OsStr::new("stats"), &file]),
        args(&[
            OsStr::new("tween"),
            OsStr::new("--corpus"),
            &file,
            OsStr::new("--from"),
            &at(0),
            OsStr::new("--to"),
            &at(1),
            OsStr::new("-o"),
            &output("tween.bvh"),
        ]),
        args(&[
            OsStr::new("smooth"),
            &file,
            OsStr::new("--corpus"),
            &file,
            OsStr::new("-o"),
            &output("smooth.bvh"),
        ]),
        args(&[
            OsStr::new("eval"),
            OsStr::new("inbetween"),
            OsStr::new("--corpus"),
            &file,
            OsStr::new("--test"),
            &file,
            OsStr::new("--json"),
            &output("eval.json"),
        ]),
        args(&[
            OsStr::new("plot"),
            OsStr::new("pose"),
            &at(0),
            OsStr::new("-o"),
            &output("pose.png"),
        ]),
        args(&[
            OsStr::new("plot"),
            OsStr::new("angles"),
            &file,
            OsStr::new("--joints"),
            OsStr::new("knee"),
            OsStr::new("-o"),
            &output("angles.png"),
        ]),
        args(&[
            OsStr::new("plot"),
            OsStr::new("filmstrip"),
            &file,
            OsStr::new("--boundary"),
            OsStr::new("1"),
            OsStr::new("-o"),
            &output("strip.png"),
        ]),
        args(&[
            OsStr::new("plot"),
            OsStr::new("anim"),
            &file,
            OsStr::new("-o"),
            &output("anim.gif"),
        ]),
    ]
}

/// Runs every command that reads a clip on `clip` (in `dir`), asserting each refuses
/// it naming `names` (and `line`) and writes nothing.
#[track_caller]
fn assert_every_reader_refuses(dir: &Path, clip: &str, names: &str, line: Option<usize>) {
    let out = tempfile::tempdir().expect("a temporary folder");
    for args in reader_commands(&dir.join(clip), out.path()) {
        let output = choreo(&args);
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        let command = format!("{:?} {:?}", args[0], args.get(1));
        assert_eq!(output.status.code(), Some(2), "{command}: {stderr}");
        assert_refused(&output, names, line);
    }
    let written: Vec<_> = std::fs::read_dir(out.path()).unwrap().collect();
    assert!(written.is_empty(), "a refused input wrote {written:?}");
}

/// A BVH with line `line` (1-based) replaced.
fn bvh_with_line(line: usize, replacement: &str) -> String {
    BVH.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { replacement } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Deterministic pseudo-random bytes (xorshift64*), so a failure can be reproduced.
fn random_bytes(seed: u64, len: usize) -> Vec<u8> {
    let mut state = seed.max(1);
    (0..len)
        .map(|_| {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8
        })
        .collect()
}

#[test]
fn the_valid_files_of_these_tests_are_accepted() {
    let dir = folder_with(&[
        ("a.bvh", BVH.as_bytes()),
        ("07.asf", ASF.as_bytes()),
        ("07_01.amc", AMC.as_bytes()),
    ]);
    for clip in ["a.bvh", "07_01.amc"] {
        let output = choreo(&[OsStr::new("info"), dir.path().join(clip).as_os_str()]);
        assert!(
            output.status.success(),
            "{clip}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
}

#[test]
fn empty_files() {
    let dir = folder_with(&[
        ("empty.bvh", b""),
        ("blank.bvh", b"  \n\n\t\n"),
        ("07.asf", ASF.as_bytes()),
        ("07_01.amc", b""),
    ]);
    assert_every_reader_refuses(dir.path(), "empty.bvh", "empty.bvh", Some(1));
    assert_every_reader_refuses(dir.path(), "blank.bvh", "blank.bvh", Some(1));
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(1));
    let dir = folder_with(&[("07.asf", b""), ("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07.asf", Some(1));
}

#[test]
fn truncated_bvh_files() {
    // Cut inside the hierarchy, inside the header, and inside the last frame.
    let in_hierarchy = &BVH[..BVH.find("JOINT knee").unwrap() + 6];
    let in_header = &BVH[..BVH.find("Frame Time").unwrap()];
    let in_frame = &BVH[..BVH.len() - 8];
    let dir = folder_with(&[
        ("hierarchy.bvh", in_hierarchy.as_bytes()),
        ("header.bvh", in_header.as_bytes()),
        ("frame.bvh", in_frame.as_bytes()),
    ]);
    assert_every_reader_refuses(dir.path(), "hierarchy.bvh", "hierarchy.bvh", Some(6));
    // The file ends after line 17's line break: the reader is on line 18.
    assert_every_reader_refuses(dir.path(), "header.bvh", "header.bvh", Some(18));
    let last_frame = BVH_FIRST_FRAME_LINE + 1;
    assert_every_reader_refuses(dir.path(), "frame.bvh", "frame.bvh", Some(last_frame));
    // A whole frame missing: 'Frames: 2' with one frame line.
    let one_frame = bvh_with_line(last_frame, "");
    let dir = folder_with(&[("missing.bvh", one_frame.as_bytes())]);
    let stderr = assert_refused(
        &choreo(&[
            OsStr::new("info"),
            dir.path().join("missing.bvh").as_os_str(),
        ]),
        "missing.bvh",
        None,
    );
    assert!(stderr.contains("truncated"), "{stderr}");
}

#[test]
fn truncated_amc_files() {
    // Cut inside a bone line: too few values on the last line.
    let cut = &AMC[..AMC.len() - 3];
    let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", cut.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(10));
    // Cut after a frame number: the last frame lacks its bones.
    let cut = &AMC[..AMC.find("root 0 5 0 0 0 0\nthigh 20").unwrap()];
    let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", cut.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(7));
    // A truncated skeleton.
    let cut = &ASF[..ASF.find(":hierarchy").unwrap()];
    let dir = folder_with(&[("07.asf", cut.as_bytes()), ("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07.asf", None);
}

#[test]
fn a_header_promising_more_channels_than_a_frame_gives() {
    let text = bvh_with_line(BVH_FIRST_FRAME_LINE, "0 90 0 0 0 0 10 0");
    let dir = folder_with(&[("short.bvh", text.as_bytes())]);
    assert_every_reader_refuses(
        dir.path(),
        "short.bvh",
        "short.bvh",
        Some(BVH_FIRST_FRAME_LINE),
    );
    // And more values than channels.
    let text = bvh_with_line(BVH_FIRST_FRAME_LINE, "0 90 0 0 0 0 10 0 0 7");
    let dir = folder_with(&[("long.bvh", text.as_bytes())]);
    assert_every_reader_refuses(
        dir.path(),
        "long.bvh",
        "long.bvh",
        Some(BVH_FIRST_FRAME_LINE),
    );
    // An AMC bone line with fewer values than the ASF's dofs.
    let text = AMC.replace("thigh 10 0 0", "thigh 10 0");
    let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", text.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(5));
}

#[test]
fn text_in_a_number_field() {
    let cases = [
        (BVH_FIRST_FRAME_LINE, "0 90 zero 0 0 0 10 0 0"),
        (4, "  OFFSET 0 x 0"),
        (17, "Frames: two"),
        (18, "Frame Time: fast"),
    ];
    for (line, replacement) in cases {
        let text = bvh_with_line(line, replacement);
        let dir = folder_with(&[("text.bvh", text.as_bytes())]);
        assert_every_reader_refuses(dir.path(), "text.bvh", "text.bvh", Some(line));
    }
    let text = AMC.replace("shin 5", "shin five");
    let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", text.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(6));
    let text = ASF.replace(
        "length 5\n    axis 0 0 0 XYZ\n    dof rx\n",
        "length five\n    axis 0 0 0 XYZ\n    dof rx\n",
    );
    let dir = folder_with(&[("07.asf", text.as_bytes()), ("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07.asf", Some(20));
}

#[test]
fn non_finite_and_huge_numbers_in_a_channel() {
    for value in [
        "NaN", "nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e400",
    ] {
        let text = bvh_with_line(BVH_FIRST_FRAME_LINE, &format!("0 90 0 {value} 0 0 10 0 0"));
        let dir = folder_with(&[("bad.bvh", text.as_bytes())]);
        let stderr = assert_every_reader_refuses_once(dir.path(), "bad.bvh", BVH_FIRST_FRAME_LINE);
        assert!(stderr.contains(value), "names the value {value}: {stderr}");
        let text = AMC.replace("thigh 20 0 0", &format!("thigh 20 {value} 0"));
        let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", text.as_bytes())]);
        assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(9));
    }
}

/// Like [`assert_every_reader_refuses`] for `clip` at `line`; returns `info`'s stderr.
#[track_caller]
fn assert_every_reader_refuses_once(dir: &Path, clip: &str, line: usize) -> String {
    assert_every_reader_refuses(dir, clip, clip, Some(line));
    assert_refused(
        &choreo(&[OsStr::new("info"), dir.join(clip).as_os_str()]),
        clip,
        Some(line),
    )
}

#[test]
fn bytes_that_are_not_utf8() {
    let mut bvh = BVH.as_bytes().to_vec();
    bvh.splice(40..40, [0xff, 0xfe, 0x80]);
    let mut amc = AMC.as_bytes().to_vec();
    amc.splice(30..30, [0xc3, 0x28]);
    let dir = folder_with(&[
        ("latin.bvh", &bvh),
        ("07.asf", ASF.as_bytes()),
        ("07_01.amc", &amc),
    ]);
    assert_every_reader_refuses(dir.path(), "latin.bvh", "latin.bvh", None);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", None);
    let mut asf = ASF.as_bytes().to_vec();
    asf.push(0xff);
    let dir = folder_with(&[("07.asf", &asf), ("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07.asf", None);
}

#[test]
fn a_large_file_of_random_bytes() {
    // 16 MiB of seeded random bytes, and the same bytes folded into printable text
    // with line breaks (which passes the UTF-8 check and reaches the parsers).
    let bytes = random_bytes(20_261_213, 16 << 20);
    let text: Vec<u8> = bytes
        .iter()
        .map(|b| match b % 64 {
            0..=5 => b'\n',
            6..=15 => b' ',
            n => b'!' + (n - 16) * 2,
        })
        .collect();
    let dir = folder_with(&[
        ("random.bvh", &bytes),
        ("text.bvh", &text),
        ("07.asf", ASF.as_bytes()),
        ("07_01.amc", &text),
    ]);
    assert_every_reader_refuses(dir.path(), "random.bvh", "random.bvh", None);
    assert_every_reader_refuses(dir.path(), "text.bvh", "text.bvh", None);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", None);
    let dir = folder_with(&[("07.asf", &text), ("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07.asf", None);
    // One 16 MiB word: the message quotes it, shortened, not the whole file.
    let word = vec![b'A'; 16 << 20];
    let dir = folder_with(&[("word.bvh", &word)]);
    let input = dir.path().join("word.bvh");
    let stderr = assert_refused(
        &choreo(&[OsStr::new("info"), input.as_os_str()]),
        "word.bvh",
        Some(1),
    );
    assert!(stderr.len() < 1000, "a message of {} bytes", stderr.len());
}

#[test]
fn an_amc_naming_a_bone_its_asf_lacks() {
    let text = AMC.replace("shin 6", "tail 6");
    let dir = folder_with(&[("07.asf", ASF.as_bytes()), ("07_01.amc", text.as_bytes())]);
    let input = dir.path().join("07_01.amc");
    let stderr = assert_refused(
        &choreo(&[OsStr::new("info"), input.as_os_str()]),
        "07_01.amc",
        Some(10),
    );
    assert!(
        stderr.contains("tail") && stderr.contains("07.asf"),
        "{stderr}"
    );
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", Some(10));
}

#[test]
fn an_amc_without_its_asf() {
    let dir = folder_with(&[("07_01.amc", AMC.as_bytes())]);
    assert_every_reader_refuses(dir.path(), "07_01.amc", "07_01.amc", None);
}

#[test]
fn a_folder_with_no_clips() {
    let dir = folder_with(&[("notes.txt", b"no motion here"), ("07.asf", ASF.as_bytes())]);
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    for folder in [dir.path().to_path_buf(), dir.path().join("empty")] {
        let output = choreo(&[OsStr::new("info"), folder.as_os_str()]);
        let name = folder.display().to_string();
        let stderr = assert_refused(&output, &name, None);
        assert!(stderr.contains("no clips"), "{stderr}");
    }
    let missing: PathBuf = dir.path().join("nowhere");
    assert_refused(
        &choreo(&[OsStr::new("info"), missing.as_os_str()]),
        "nowhere",
        None,
    );
}

#[test]
fn a_file_that_is_not_a_clip() {
    let dir = folder_with(&[("notes.txt", b"no motion here")]);
    assert_every_reader_refuses(dir.path(), "notes.txt", "notes.txt", None);
}

#[test]
fn nonsense_parameters() {
    let dir = folder_with(&[
        ("a.bvh", BVH.as_bytes()),
        ("07.asf", ASF.as_bytes()),
        ("07_01.amc", AMC.as_bytes()),
    ]);
    let amc = dir.path().join("07_01.amc");
    let amc = amc.to_str().expect("a UTF-8 temporary path");
    let bvh = dir.path().join("a.bvh");
    let bvh = bvh.to_str().expect("a UTF-8 temporary path");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["info", "--amc-fps=-5", amc], "--amc-fps"),
        (vec!["info", "--amc-fps", "0", amc], "--amc-fps"),
        (vec!["info", "--amc-fps", "nan", amc], "--amc-fps"),
        (vec!["info", "--amc-fps", "inf", amc], "--amc-fps"),
        (vec!["info", "--amc-fps", "1e308", amc], "--amc-fps"),
        (vec!["info", "--amc-fps", "fast", amc], "--amc-fps"),
        (vec!["info", "--bogus", bvh], "--bogus"),
        (vec!["convert", bvh], "--output"),
        (vec!["frobnicate", bvh], "frobnicate"),
        (vec!["info"], "<FILE|DIR>"),
        (vec![], "subcommand"),
        (vec!["corpus"], "subcommand"),
    ];
    for (args, names) in cases {
        let stderr = assert_refused(&choreo(&args), names, None);
        assert!(!stderr.contains("Usage"), "{args:?}: {stderr}");
    }
    // A missing subcommand lists the choices, on its one line.
    let stderr = assert_refused(&choreo::<&str>(&[]), "subcommand", None);
    assert!(
        stderr.contains("tween, smooth, splice, demo or studio; start with 'choreo demo'"),
        "{stderr}"
    );
    let stderr = assert_refused(&choreo(&["corpus"]), "subcommand", None);
    assert!(
        stderr.contains("of 'choreo corpus': build, learn or stats (see 'choreo corpus --help')"),
        "{stderr}"
    );
    // Help and version still print in full, on stdout, with success.
    let help = choreo(&["--help"]);
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).contains("Usage"));
}

#[test]
fn a_mistyped_subcommand_flag_or_value_gets_a_did_you_mean() {
    let piece = ballet_piece();
    let piece = piece.to_str().expect("a UTF-8 path");
    // Each names the help of the command it was given to.
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (
            vec!["twen"],
            "unrecognized subcommand 'twen'; did you mean 'tween'?",
            "choreo --help",
        ),
        (
            vec!["corpus", "stat", piece],
            "unrecognized subcommand 'stat'; did you mean 'stats'?",
            "choreo corpus --help",
        ),
        (
            vec!["info", "--jsn", piece],
            "unexpected argument '--jsn' found; did you mean '--json'?",
            "choreo info --help",
        ),
        (
            vec!["tween", "--frame", "3"],
            "unexpected argument '--frame' found; did you mean '--frames'?",
            "choreo tween --help",
        ),
        (
            vec![
                "corpus", "learn", piece, "-o", "m.json", "--method", "hermit",
            ],
            "did you mean 'hermite'?",
            "choreo corpus learn --help",
        ),
        (
            vec!["studio", "--port", "8000", "--addr", "127.0.0.1:8001"],
            "'--port <PORT>' cannot be used with '--addr <IP:PORT>'",
            "choreo studio --help",
        ),
    ];
    for (args, says, help) in cases {
        let stderr = assert_refused(&choreo(&args), says, None);
        assert!(stderr.ends_with(&format!("(see '{help}')\n")), "{stderr}");
    }
    // Nothing like it: no guess.
    let stderr = assert_refused(&choreo(&["frobnicate"]), "frobnicate", None);
    assert!(!stderr.contains("did you mean"), "{stderr}");
}

#[test]
fn a_negative_number_after_a_space_reaches_the_flags_own_check() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let piece = ballet_piece();
    let piece = piece.to_str().expect("a UTF-8 path");
    let at = format!("{piece}@10");
    let to = format!("{piece}@20");
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (out, png, gif, json, model) = (
        path("out.bvh"),
        path("out.png"),
        path("out.gif"),
        path("out.json"),
        path("model.json"),
    );
    let learned = choreo(&[
        "corpus", "learn", piece, "-o", &model, "--method", "hermite",
    ]);
    assert!(learned.status.success());
    let tween = |flag: &'static str, value: &'static str| {
        vec![
            "tween", "--corpus", &model, "--from", &at, "--to", &to, flag, value, "-o", &out,
        ]
    };
    let corpus = dir.path().join("corpus");
    let corpus = corpus.to_str().unwrap();
    // Each case: the arguments, and what the one-line message must say.
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["corpus", "learn", piece, "-o", &json, "--fps", "-30"],
            "invalid value '-30' for '--fps <FPS>': expected a frame rate above 0",
        ),
        (
            vec!["info", piece, "--amc-fps", "-30"],
            "invalid value '-30' for '--amc-fps <N>': expected a frame rate above 0",
        ),
        (
            vec!["plot", "anim", piece, "-o", &gif, "--fps", "-30"],
            "--fps -30: expected at least 1 frame per second",
        ),
        (
            vec![
                "corpus", "learn", piece, "-o", &json, "--method", "hermite", "--rate", "-5",
            ],
            "posture rate -5 Hz must be positive",
        ),
        (
            vec![
                "corpus", "learn", piece, "-o", &json, "--method", "hermite", "--cell", "-5",
            ],
            "cell size -5 degrees",
        ),
        (
            vec![
                "corpus",
                "build",
                "corpus/ballet",
                "-o",
                corpus,
                "--seed",
                "-1",
            ],
            "'-1' for '--seed <SEED>': expected a whole number",
        ),
        (
            tween("--frames", "-3"),
            "'-3' for '--frames <N>': expected 1 to 1000",
        ),
        (
            tween("--path-weight", "-0.5"),
            "'-0.5' for '--path-weight <W>': expected a weight from 0 to 1",
        ),
        (
            vec![
                "smooth", piece, "--corpus", &model, "--window", "-2", "-o", &out,
            ],
            "'-2' for '--window <K>': expected 1 to 500",
        ),
        (
            vec!["vary", piece, "-o", &out, "--length", "-3"],
            "'-3' for '--length <M>': expected 1 to 200000",
        ),
        (
            vec!["vary", piece, "-o", &out, "--step", "-0.01"],
            "the step h: expected a positive number, got -0.01",
        ),
        (
            vec!["vary", piece, "-o", &out, "--stride", "-3"],
            "'-3' for '--stride <STEPS>': expected a whole number",
        ),
        (
            vec!["vary", piece, "-o", &out, "--count", "-3"],
            "'-3' for '--count <N>': -3 is not in 1..=1000",
        ),
        (
            vec!["plot", "pose", &at, "-o", &png, "--dpi", "-5"],
            "'-5' for '--dpi <DPI>': expected a whole number of dots per inch, 1 to 10000",
        ),
        (
            vec![
                "plot",
                "filmstrip",
                piece,
                "--from",
                "-1",
                "--to",
                "10",
                "-o",
                &png,
            ],
            "'-1' for '--from <F>': \"-1\": expected a frame number from 0",
        ),
        (
            vec![
                "plot",
                "filmstrip",
                piece,
                "--boundary",
                "10",
                "--around",
                "-5",
                "-o",
                &png,
            ],
            "'-5' for '--around <AROUND>': expected 1 to 40 frames on each side of the boundary",
        ),
        (
            vec![
                "plot",
                "graph",
                &model,
                "--joint",
                "lknee",
                "--min-probability",
                "-0.5",
                "-o",
                &png,
            ],
            "--min-probability -0.5: expected a probability",
        ),
        (
            vec![
                "eval",
                "variation",
                piece,
                "--corpus",
                piece,
                "--segment",
                "-1",
            ],
            "invalid value '-1' for '--segment <S>': expected a number of seconds above 0",
        ),
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                piece,
                "--test",
                piece,
                "--lengths",
                "-5",
            ],
            "'-5' for '--lengths <N,N,...>': expected a whole number",
        ),
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                piece,
                "--test",
                piece,
                "--lengths",
                "-5,15",
            ],
            "'-5' for '--lengths <N,N,...>': expected a whole number",
        ),
        // The value forgotten: the flag after it is named, not the file after that.
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                piece,
                "--lengths",
                "--test",
                piece,
            ],
            "--lengths takes a value (N,N,...) but the flag --test followed it",
        ),
    ];
    for (args, says) in cases {
        let stderr = assert_refused(&choreo(&args), says, None);
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
    }
    let written: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|name| name != "model.json")
        .collect();
    assert!(written.is_empty(), "a refused command wrote {written:?}");
}

#[test]
fn lengths_that_can_only_be_mistakes_name_the_flag_the_value_and_the_range() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let piece = ballet_piece();
    let piece = piece.to_str().expect("a UTF-8 path");
    let (from, to) = (format!("{piece}@100"), format!("{piece}@200"));
    let out = dir.path().join("out.bvh");
    let out = out.to_str().unwrap();
    let tween = |frames: &'static str| {
        vec![
            "tween", "--corpus", piece, "--from", &from, "--to", &to, "--frames", frames, "-o", out,
        ]
    };
    let smooth = |window: &'static str| {
        vec![
            "smooth", piece, "--corpus", piece, "--window", window, "-o", out,
        ]
    };
    let vary = |length: &'static str| vec!["vary", piece, "--length", length, "-o", out];
    let judge = |half: &'static str| {
        vec![
            "eval",
            "variation",
            piece,
            "--corpus",
            piece,
            "--half-window",
            half,
        ]
    };
    // Each case: the arguments, the flag and value named, and the range said.
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (tween("0"), "'0' for '--frames <N>'", "1 to 1000 frames"),
        (tween("100000"), "'100000' for '--frames <N>'", "1 to 1000"),
        (tween("1001"), "'1001' for '--frames <N>'", "1 to 1000"),
        (smooth("0"), "'0' for '--window <K>'", "1 to 500 frames"),
        (smooth("100000"), "'100000' for '--window <K>'", "1 to 500"),
        (judge("0"), "'0' for '--half-window <N>'", "1 to 500 frames"),
        (
            judge("100000"),
            "'100000' for '--half-window <N>'",
            "1 to 500",
        ),
        (vary("0"), "'0' for '--length <M>'", "1 to 200000 units"),
        (
            vary("1000000"),
            "'1000000' for '--length <M>'",
            "1 to 200000",
        ),
    ];
    for (args, names, range) in cases {
        let stderr = assert_refused(&choreo(&args), names, None);
        assert!(stderr.contains(range), "{args:?}: {stderr}");
    }
    // The reasons are said: a cut, and far longer than any transition.
    let stderr = String::from_utf8_lossy(&choreo(&tween("0")).stderr).into_owned();
    assert!(
        stderr.contains("0 would be a cut with no tween")
            && stderr.contains("far longer than any transition"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
    // The limits themselves are accepted, with the meaning they had.
    let ok = |args: &[&str]| {
        let output = choreo(args);
        assert!(
            output.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    ok(&tween("1"));
    assert_eq!(
        choreo_motion::bvh::read_bvh(Path::new(out))
            .unwrap()
            .frames(),
        3
    );
    ok(&vary("1"));
    assert_eq!(
        choreo_motion::bvh::read_bvh(Path::new(out))
            .unwrap()
            .frames(),
        1
    );
}

#[test]
fn a_variation_of_moves_too_long_to_write_is_refused_before_it_is_made() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let piece = ballet_piece();
    let piece = piece.to_str().expect("a UTF-8 path");
    let out = dir.path().join("out.bvh");
    let out = out.to_str().unwrap();
    // 200000 moves are allowed as a length, but are millions of frames (gigabytes).
    let args = [
        "vary", piece, "--unit", "move", "--length", "200000", "-o", out,
    ];
    let stderr = assert_refused(&choreo(&args), piece, None);
    assert!(
        stderr.contains("a variation of 200000 units would hold")
            && stderr.contains("expected at most 200000")
            && stderr.contains("--length"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
    // Of two variations of 5380 moves, the first (from 9.9999) holds 199837 frames and
    // the second (from 9.9) 200731: the second is refused before the first is written.
    let args = [
        "vary", piece, "--unit", "move", "--length", "5380", "--count", "2", "-o", out,
    ];
    let stderr = assert_refused(&choreo(&args), piece, None);
    assert!(
        stderr.contains("(variation 2 of 2, nothing written)"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no variation of the set written"
    );
    // A long variation of moves within the frames is written.
    let args = ["vary", piece, "--unit", "move", "--length", "40", "-o", out];
    let output = choreo(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let frames = choreo_motion::bvh::read_bvh(Path::new(out))
        .unwrap()
        .frames();
    assert!(frames > 40 && frames <= 200_000, "{frames} frames");
}

#[test]
fn outputs_that_cannot_be_written() {
    let dir = folder_with(&[("a.bvh", BVH.as_bytes())]);
    std::fs::create_dir(dir.path().join("folder")).unwrap();
    let input = dir.path().join("a.bvh");
    // Onto a folder, and inside a "folder" that is a file.
    for (output, names) in [
        (dir.path().join("folder"), "folder"),
        (dir.path().join("a.bvh").join("out.bvh"), "a.bvh"),
    ] {
        let result = choreo(&[
            OsStr::new("convert"),
            input.as_os_str(),
            OsStr::new("-o"),
            output.as_os_str(),
        ]);
        assert_refused(&result, names, None);
    }
    // A folder, existing or not, written with or without its final '/': said to be one.
    let mut slashed = dir.path().join("new").into_os_string();
    slashed.push("/");
    let mut existing_slashed = dir.path().join("folder").into_os_string();
    existing_slashed.push("/");
    for output in [
        dir.path().join("folder").into_os_string(),
        existing_slashed,
        slashed,
    ] {
        for command in ["convert", "vary"] {
            let result = choreo(&[
                OsStr::new(command),
                input.as_os_str(),
                OsStr::new("-o"),
                &output,
            ]);
            let stderr = assert_refused(&result, &output.to_string_lossy(), None);
            assert!(
                stderr.contains(": a folder; expected the path of a file to write"),
                "{command}: {stderr}"
            );
        }
    }
    assert!(!dir.path().join("new").exists());
    assert_eq!(std::fs::read_to_string(&input).unwrap(), BVH);
    assert!(dir.path().join("folder").is_dir());
    assert_eq!(
        std::fs::read_dir(dir.path().join("folder"))
            .unwrap()
            .count(),
        0
    );
}

/// A small real model: learned from one shared Bandai Namco clip, coarsely.
fn learn_small_model(mocap: &Path, dir: &Path) -> (PathBuf, PathBuf) {
    let clip = mocap.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let model = dir.join("model.json");
    let output = choreo(&[
        OsStr::new("corpus"),
        OsStr::new("learn"),
        clip.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("hermite"),
        OsStr::new("--rate"),
        OsStr::new("5"),
        OsStr::new("--cell"),
        OsStr::new("30"),
        OsStr::new("-o"),
        model.as_os_str(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    (model, clip)
}

/// The commands that read a model, given `model` as their corpus.
fn model_commands(model: &Path, clip: &Path, out: &Path) -> Vec<Vec<std::ffi::OsString>> {
    let at = |frame: usize| format!("{}@{frame}", clip.display());
    let strings = |list: &[&str]| list.iter().map(|a| (*a).into()).collect::<Vec<_>>();
    let model = model.to_str().expect("a UTF-8 path");
    let clip_text = clip.to_str().expect("a UTF-8 path");
    let output = out.join("out.bvh");
    let output = output.to_str().expect("a UTF-8 path");
    vec![
        strings(&["corpus", "stats", model]),
        strings(&[
            "tween",
            "--corpus",
            model,
            "--from",
            &at(20),
            "--to",
            &at(60),
            "--method",
            "hermite",
            "-o",
            output,
        ]),
        strings(&[
            "smooth", clip_text, "--corpus", model, "--method", "hermite", "-o", output,
        ]),
    ]
}

#[test]
fn model_files_of_another_version_truncated_or_malformed() {
    let mocap = choreo_motion::require_mocap!();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (model, clip) = learn_small_model(&mocap, dir.path());
    let text = std::fs::read_to_string(&model).expect("the learned model");
    assert!(text.contains("\"format_version\":1"), "{}", &text[..80]);
    // A parent past the joints, consistent across the skeleton, the joint and its table.
    let mut json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    json["skeleton"]["joints"][1]["parent"] = 99.into();
    json["joints"][1]["parent"] = 99.into();
    json["network"][1]["parent"] = 99.into();
    let cases = [
        ("parent.json", json.to_string(), "parents first"),
        (
            "version.json",
            text.replacen("\"format_version\":1", "\"format_version\":99", 1),
            "version 99",
        ),
        (
            "truncated.json",
            text[..text.len() / 2].to_string(),
            "truncated",
        ),
        ("empty.json", String::new(), "truncated"),
        (
            "garbage.json",
            format!("{{\"format_version\":1,\n{}", "x".repeat(10)),
            "model",
        ),
        ("array.json", "[1, 2, 3]\n".to_string(), "model"),
    ];
    for (name, content, says) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).expect("writing a bad model");
        let out = tempfile::tempdir().expect("a temporary folder");
        for args in model_commands(&path, &clip, out.path()) {
            let stderr = assert_refused(&choreo(&args), name, None);
            assert!(stderr.contains(says), "{args:?}: {stderr}");
        }
        assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
    }
}

#[test]
fn a_posture_beyond_the_clip() {
    let mocap = choreo_motion::require_mocap!();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (model, clip) = learn_small_model(&mocap, dir.path());
    let model = model.to_str().unwrap();
    let clip_text = clip.to_str().unwrap();
    let out = dir.path().join("out.bvh");
    let out = out.to_str().unwrap();
    let pose_png = dir.path().join("pose.png");
    let pose_png = pose_png.to_str().unwrap();
    let frames = {
        let info = choreo(&["info", "--json", clip_text]);
        let report: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
        report[0]["frames"].as_u64().unwrap() as usize
    };
    // tween and plot pose count frames from 0: one past the end.
    let beyond = format!("{clip_text}@{frames}");
    let far = format!("{clip_text}@18446744073709551615");
    let inside = format!("{clip_text}@10");
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "tween", "--corpus", model, "--method", "hermite", "--from", &beyond, "--to", &inside,
            "-o", out,
        ],
        vec![
            "tween", "--corpus", model, "--method", "hermite", "--from", &inside, "--to", &far,
            "-o", out,
        ],
        vec!["plot", "pose", &beyond, "-o", pose_png],
        vec!["plot", "pose", &far, "-o", pose_png],
    ];
    let name = clip.file_name().unwrap().to_str().unwrap();
    for args in cases {
        let stderr = assert_refused(&choreo(&args), name, None);
        assert!(stderr.contains("frame"), "{args:?}: {stderr}");
    }
    // Not a frame number at all.
    for posture in [
        format!("{clip_text}@ten"),
        clip_text.to_string(),
        format!("{clip_text}@-1"),
    ] {
        let args = [
            "tween", "--corpus", model, "--method", "hermite", "--from", &posture, "--to", &inside,
            "-o", out,
        ];
        assert_refused(&choreo(&args), name, None);
    }
    assert!(!Path::new(out).exists());
}

#[test]
fn a_corpus_whose_clips_have_different_skeletons() {
    let mocap = choreo_motion::require_mocap!();
    let bandai = mocap.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    // A two-joint figure has none of the main joints a corpus is learned on.
    let dir = folder_with(&[("two_joints.bvh", BVH.as_bytes())]);
    let other = dir.path().join("two_joints.bvh");
    let model = dir.path().join("model.json");
    // And two real families whose main joints differ: a CMU AMC take after a Bandai Namco clip.
    let amc = mocap.join("cmu-ballet/05_02.amc");
    let output = choreo(&[
        OsStr::new("corpus"),
        OsStr::new("learn"),
        bandai.as_os_str(),
        amc.as_os_str(),
        OsStr::new("-o"),
        model.as_os_str(),
    ]);
    let stderr = assert_refused(&output, "05_02.amc", None);
    assert!(stderr.contains("dataset-1_walk_normal_001.bvh"), "{stderr}");
    assert!(!model.exists());
    for paths in [[&bandai, &other], [&other, &bandai]] {
        let output = choreo(&[
            OsStr::new("corpus"),
            OsStr::new("learn"),
            paths[0].as_os_str(),
            paths[1].as_os_str(),
            OsStr::new("-o"),
            model.as_os_str(),
        ]);
        let stderr = assert_refused(&output, "two_joints.bvh", None);
        assert!(stderr.contains("joints"), "{stderr}");
        assert!(!model.exists());
    }
}

#[test]
fn a_tween_between_bodies_or_against_a_model_of_fewer_roles_names_the_clips() {
    let mocap = choreo_motion::require_mocap!();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("tween.bvh");
    let out = out.to_str().unwrap();
    let ballet = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let ballet = ballet.to_str().unwrap();
    let piece = format!("{ballet}/01_plies_first.bvh@10");
    // A CMU take's posture to an authored piece's: the same main joints, but rest poses
    // that point bones apart, so B's rotations would pose A's skeleton otherwise.
    let take = format!("{}@10", mocap.join("cmu-ballet/05_06.amc").display());
    let stderr = assert_refused(
        &choreo(&[
            "tween", "--corpus", ballet, "--from", &take, "--to", &piece, "-o", out,
        ]),
        "05_06.amc@10 and ",
        None,
    );
    assert!(
        stderr.contains("01_plies_first.bvh@10 are on different bodies: their rest poses differ"),
        "{stderr}"
    );
    // A Bandai Namco clip (21 main joints) against a model of the authored corpus (22):
    // the message names both postures and the model. (Against the corpus's clips it
    // tweens: they are learned on the clip's 21 roles.)
    let walk = mocap.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let (from, to) = (
        format!("{}@10", walk.display()),
        format!("{}@40", walk.display()),
    );
    let model = dir.path().join("ballet.json");
    let model = model.to_str().unwrap();
    let learned = choreo(&["corpus", "learn", ballet, "-o", model]);
    assert!(learned.status.success());
    let stderr = assert_refused(
        &choreo(&[
            "tween", "--corpus", model, "--from", &from, "--to", &to, "-o", out,
        ]),
        &format!("cannot tween from {from} to {to} with the corpus {model}"),
        None,
    );
    assert!(stderr.contains("not the model's 22"), "{stderr}");
    assert!(!Path::new(out).exists());
    let tweened = choreo(&[
        "tween", "--corpus", ballet, "--from", &from, "--to", &to, "-o", out,
    ]);
    assert!(
        tweened.status.success(),
        "{}",
        String::from_utf8_lossy(&tweened.stderr)
    );
    assert!(Path::new(out).exists());
}

#[test]
fn nonsense_parameters_of_the_working_commands() {
    let mocap = choreo_motion::require_mocap!();
    let clip = mocap.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let clip = clip.to_str().unwrap();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("out.bvh");
    let out = out.to_str().unwrap();
    let model = dir.path().join("model.json");
    let model = model.to_str().unwrap();
    let png = dir.path().join("out.png");
    let png = png.to_str().unwrap();
    let gif = dir.path().join("a.gif");
    let gif = gif.to_str().unwrap();
    let txt = dir.path().join("figure.txt");
    let txt = txt.to_str().unwrap();
    let first_frame = format!("{clip}@1");
    // Each case: the arguments, and a word the one-line message must contain.
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["vary", clip, "-o", out, "--system", "chua"], "chua"),
        (vec!["vary", clip, "-o", out, "--params", "10,28"], "10,28"),
        (vec!["vary", clip, "-o", out, "--params", "a,b,c"], "a,b,c"),
        (
            vec!["vary", clip, "-o", out, "--params", "nan,28,2"],
            "finite",
        ),
        (vec!["vary", clip, "-o", out, "--ic", "1,1"], "1,1"),
        (
            vec!["vary", clip, "-o", out, "--mapping", "random"],
            "random",
        ),
        (vec!["vary", clip, "-o", out, "--unit", "chunk:0"], "chunk"),
        (vec!["vary", clip, "-o", out, "--unit", "bar"], "bar"),
        (vec!["vary", clip, "-o", out, "--length", "0"], "length"),
        (vec!["vary", clip, "-o", out, "--step", "0"], "step"),
        (vec!["vary", clip, "-o", out, "--step=-0.01"], "step"),
        (vec!["vary", clip, "-o", out, "--stride", "0"], "stride"),
        (
            vec!["vary", clip, "-o", out, "--integrator", "euler"],
            "euler",
        ),
        (vec!["vary", clip, "--sweep", "a,b"], "a,b"),
        (
            vec![
                "corpus", "learn", clip, "-o", model, "--method", "hermite", "--rate", "0",
            ],
            "rate",
        ),
        (
            vec![
                "corpus", "learn", clip, "-o", model, "--method", "hermite", "--rate", "nan",
            ],
            "rate",
        ),
        (
            vec![
                "corpus", "learn", clip, "-o", model, "--method", "hermite", "--cell", "0",
            ],
            "cell",
        ),
        (
            vec![
                "corpus",
                "learn",
                clip,
                "-o",
                model,
                "--method",
                "hermite",
                "--cell=-5",
            ],
            "cell",
        ),
        (
            vec![
                "corpus",
                "learn",
                clip,
                "-o",
                model,
                "--method",
                "motion-graph",
                "--rate",
                "10",
            ],
            "per-joint graphs",
        ),
        (
            vec![
                "corpus", "learn", clip, "-o", model, "--method", "hermite", "--fps", "30",
            ],
            "--fps is the working rate",
        ),
        (
            vec![
                "corpus",
                "learn",
                clip,
                "-o",
                model,
                "--method",
                "motion-graph",
                "--fps",
                "0",
            ],
            "frame rate",
        ),
        (vec!["plot", "anim", clip, "-o", gif, "--fps", "0"], "fps"),
        (
            vec!["plot", "angles", clip, "--joints", "nose", "-o", png],
            "nose",
        ),
        (
            vec!["plot", "pose", &first_frame, "--view", "upside", "-o", png],
            "upside",
        ),
        (vec!["plot", "pose", &first_frame, "-o", txt], "figure.txt"),
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                clip,
                "--test",
                clip,
                "--methods",
                "magic",
            ],
            "magic",
        ),
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                clip,
                "--test",
                clip,
                "--lengths",
                "0",
            ],
            "0",
        ),
    ];
    for (args, says) in cases {
        let stderr = assert_refused(&choreo(&args), says, None);
        assert!(!stderr.contains("Usage"), "{args:?}: {stderr}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

/// A piece of the authored corpus: a clip on the main joints, in the repository.
fn ballet_piece() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh/01_plies_first.bvh")
}

#[test]
fn a_json_file_that_is_no_model_is_called_so_by_every_method() {
    let dir = folder_with(&[("empty.json", b"{}\n")]);
    let clip = ballet_piece();
    let clip = clip.to_str().expect("a UTF-8 path");
    // A variation map, as `choreo vary` writes it.
    let var = dir.path().join("var.bvh");
    let map = dir.path().join("var.json");
    let (var, map) = (var.to_str().unwrap(), map.to_str().unwrap());
    let made = choreo(&["vary", clip, "-o", var, "--map", map]);
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let empty = dir.path().join("empty.json");
    let out = dir.path().join("out.bvh");
    let out = out.to_str().unwrap();
    let (from, to) = (format!("{clip}@0"), format!("{clip}@10"));
    for (model, name) in [(map, "var.json"), (empty.to_str().unwrap(), "empty.json")] {
        let cases: Vec<Vec<&str>> = vec![
            vec!["smooth", var, "--corpus", model, "-o", out],
            vec![
                "smooth", var, "--corpus", model, "--method", "hermite", "-o", out,
            ],
            vec![
                "tween", "--corpus", model, "--from", &from, "--to", &to, "-o", out,
            ],
            vec!["corpus", "stats", model],
        ];
        for args in cases {
            let stderr = assert_refused(&choreo(&args), name, None);
            assert!(
                stderr.contains("not a choreo model")
                    && stderr.contains("choreo corpus learn")
                    && !stderr.contains("per-joint model, not"),
                "{args:?}: {stderr}"
            );
        }
    }
    // A motion graph cut short is truncated, not "a per-joint model".
    let cut = dir.path().join("cut.json");
    std::fs::write(
        &cut,
        "{\"format\":\"choreo-motion-graph\",\"format_version\":1,",
    )
    .unwrap();
    let args = ["smooth", var, "--corpus", cut.to_str().unwrap(), "-o", out];
    let stderr = assert_refused(&choreo(&args), "cut.json", None);
    assert!(stderr.contains("truncated"), "{stderr}");
    assert!(!Path::new(out).exists());
}

#[test]
fn a_missing_file_is_worded_the_same_by_every_command() {
    let dir = folder_with(&[("07_01.amc", AMC.as_bytes())]);
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let clip = ballet_piece().to_str().unwrap().to_string();
    let (amc, out) = (path("07_01.amc"), path("out.bvh"));
    let (missing_bvh, missing_asf) = (path("gone.bvh"), path("gone.asf"));
    let (missing_json, at_missing) = (path("gone.json"), format!("{}@0", path("gone.bvh")));
    let at_clip = format!("{clip}@1");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["info", &missing_bvh], "gone.bvh"),
        (vec!["convert", &missing_bvh, "-o", &out], "gone.bvh"),
        (vec!["vary", &missing_bvh, "-o", &out], "gone.bvh"),
        (vec!["splice", &missing_bvh, "-o", &out], "gone.bvh"),
        (
            vec![
                "tween",
                "--corpus",
                &clip,
                "--from",
                &at_missing,
                "--to",
                &at_clip,
                "-o",
                &out,
            ],
            "gone.bvh",
        ),
        (vec!["info", &amc, "--asf", &missing_asf], "gone.asf"),
        (
            vec!["smooth", &clip, "--corpus", &missing_json, "-o", &out],
            "gone.json",
        ),
        (
            vec![
                "smooth",
                &clip,
                "--corpus",
                &clip,
                "--map",
                &missing_json,
                "-o",
                &out,
            ],
            "gone.json",
        ),
        (vec!["corpus", "stats", &missing_json], "gone.json"),
    ];
    for (args, name) in cases {
        let stderr = assert_refused(&choreo(&args), name, None);
        assert!(
            stderr.contains("no such file or folder") && !stderr.contains("os error"),
            "{args:?}: {stderr}"
        );
    }
    assert!(!Path::new(&out).exists());
}

#[test]
fn an_output_named_for_another_format_is_refused_before_any_work() {
    let piece = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/corpus/ballet/bvh/01_plies_first.bvh"
    );
    let other = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/corpus/ballet/bvh/02_plies_second.bvh"
    );
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = |name: &str| dir.path().join(name).display().to_string();
    let (png, txt, csv, bvh, bare) = (
        path("out.png"),
        path("model.txt"),
        path("report.csv"),
        path("out.bvh"),
        path("out"),
    );
    let (from, to) = (format!("{piece}@10"), format!("{piece}@60"));
    // Each case: the arguments, the path named and the extension expected.
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (vec!["convert", piece, "-o", &png], &png, ".bvh"),
        (vec!["convert", piece, "-o", &bare], &bare, ".bvh"),
        (vec!["corpus", "learn", piece, "-o", &txt], &txt, ".json"),
        (vec!["vary", piece, "-o", &png], &png, ".bvh"),
        (
            vec!["vary", piece, "-o", &bvh, "--map", &txt],
            &txt,
            ".json",
        ),
        (
            vec![
                "tween", "--corpus", piece, "--from", &from, "--to", &to, "-o", &png,
            ],
            &png,
            ".bvh",
        ),
        (
            vec!["smooth", piece, "--corpus", other, "-o", &png],
            &png,
            ".bvh",
        ),
        (vec!["splice", piece, other, "-o", &png], &png, ".bvh"),
        (
            vec!["splice", piece, other, "-o", &bvh, "--map", &txt],
            &txt,
            ".json",
        ),
        (
            vec![
                "eval",
                "inbetween",
                "--corpus",
                other,
                "--test",
                piece,
                "--json",
                &csv,
            ],
            &csv,
            ".json",
        ),
        (
            vec![
                "eval",
                "variation",
                piece,
                "--corpus",
                other,
                "--json",
                &csv,
            ],
            &csv,
            ".json",
        ),
    ];
    for (args, named, extension) in cases {
        let stderr = assert_refused(&choreo(&args), named, None);
        assert!(
            stderr.contains(&format!("expected a path ending in {extension}")),
            "{args:?}: {stderr}"
        );
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing is written"
    );
}
