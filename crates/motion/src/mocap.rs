//! Where the shared real motion capture lives, for tests, benchmarks and the
//! evaluation: `$CHOREO_MOCAP`, else `../shared/mocap` beside the workspace.
//!
//! A real-data test starts with [`require_mocap!`](crate::require_mocap). Without the
//! data it skips loudly: it writes `SKIPPED <binary>::<test>: <reason>` straight to
//! standard error (libtest captures the `eprintln!` macro of a passing test, not a
//! direct write to the handle), appends its name to a log of the `cargo test` run
//! under `target/mocap-skips/`, and when its test binary ends, one line counts the
//! binary's skips and the run's so far; the last such line of a run is its total.
//! With `CHOREO_REQUIRE_MOCAP=1` (set by `.ci/run`) a missing data set fails the test
//! instead.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{ChildStdin, Command, Stdio};
use std::sync::{Mutex, OnceLock};

/// The data sets of the shared folder that the tests read.
pub const DATA_SETS: [&str; 3] = ["bandai-namco-1", "cmu-ballet", "cmu-ballet-bvh"];

/// The real-motion folder, if it exists and holds every one of [`DATA_SETS`].
pub fn mocap_dir() -> Option<PathBuf> {
    locate_mocap().ok()
}

/// The real-motion folder, or why it is not usable (the folder tried and what it lacks).
pub fn locate_mocap() -> Result<PathBuf, String> {
    let (dir, from_env) = match std::env::var_os("CHOREO_MOCAP") {
        Some(dir) => (PathBuf::from(dir), true),
        None => (
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mocap"),
            false,
        ),
    };
    let named = if from_env {
        format!("CHOREO_MOCAP={}", dir.display())
    } else {
        format!("{} (CHOREO_MOCAP unset)", dir.display())
    };
    if !dir.is_dir() {
        return Err(format!("{named} is not a folder"));
    }
    let missing: Vec<&str> = DATA_SETS
        .into_iter()
        .filter(|set| !dir.join(set).is_dir())
        .collect();
    if missing.is_empty() {
        Ok(dir)
    } else {
        Err(format!("{named} has no {}/", missing.join("/, ")))
    }
}

/// In a test: the real-motion folder, or an early return after [`report_skip`] has
/// said loudly that this test skipped and why (or a failure under
/// `CHOREO_REQUIRE_MOCAP=1`).
#[macro_export]
macro_rules! require_mocap {
    () => {
        match $crate::mocap::locate_mocap() {
            Ok(dir) => dir,
            Err(reason) => {
                $crate::mocap::report_skip(module_path!(), &reason);
                return;
            }
        }
    };
}

/// Reports that the running test skips for want of the data: its name (libtest names
/// each test's thread after the test; `module` is the fallback) and `reason` on
/// standard error, uncaptured, with the run's count. Panics instead when
/// `CHOREO_REQUIRE_MOCAP` is set to anything but `0` or nothing.
pub fn report_skip(module: &str, reason: &str) {
    let thread = std::thread::current();
    let test = match thread.name() {
        Some(name) if name != "main" => name.to_string(),
        _ => module.to_string(),
    };
    let binary = test_binary_name();
    let name = format!("{binary}::{test}");
    let hint = "set CHOREO_MOCAP or put it at ../shared/mocap";
    if std::env::var("CHOREO_REQUIRE_MOCAP").is_ok_and(|v| !v.is_empty() && v != "0") {
        panic!(
            "{name} needs the real motion capture (CHOREO_REQUIRE_MOCAP is set): {reason}; {hint}"
        );
    }
    let log = run_log();
    // One skip at a time in this process, so the count read back is this skip's.
    static ORDER: Mutex<()> = Mutex::new(());
    let _turn = ORDER
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let run_count = log.as_deref().and_then(|log| append_line(log, &name).ok());
    let counted = match run_count {
        Some(n) => format!(" [skip {n} of this run]"),
        None => String::new(),
    };
    // One write, so that libtest's own lines do not land inside this one.
    let line =
        format!("SKIPPED {name}{counted}: real motion capture not found: {reason} ({hint})\n");
    let _ = std::io::stderr().write_all(line.as_bytes());
    count_at_exit(&name, &binary, run_count);
}

/// The test binary's name without cargo's hash (`real_bvh`, `cli`, `choreo_motion`).
fn test_binary_name() -> String {
    let exe = std::env::current_exe().unwrap_or_default();
    let stem = exe
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("test")
        .to_string();
    match stem.rsplit_once('-') {
        Some((name, hash)) if hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()) => {
            name.to_string()
        }
        _ => stem,
    }
}

/// The log of skips of this `cargo test` run, `target/mocap-skips/run-<cargo's pid>-<its
/// start time>.log`, when cargo started this binary.
fn run_log() -> Option<PathBuf> {
    let run = cargo_run_id()?;
    let exe = std::env::current_exe().ok()?;
    // target/<profile>/deps/<binary>: the target folder is three levels up.
    let target = exe
        .ancestors()
        .find(|dir| dir.file_name().is_some_and(|n| n == "deps"))
        .and_then(|deps| deps.parent()?.parent())
        .map(Path::to_path_buf)
        .unwrap_or_else(std::env::temp_dir);
    let folder = target.join("mocap-skips");
    std::fs::create_dir_all(&folder).ok()?;
    Some(folder.join(format!("run-{run}.log")))
}

/// `<pid>-<start time>` of the parent process when it is cargo (Linux `/proc`).
fn cargo_run_id() -> Option<String> {
    let parent = std::os::unix::process::parent_id();
    let comm = std::fs::read_to_string(format!("/proc/{parent}/comm")).ok()?;
    if comm.trim() != "cargo" {
        return None;
    }
    let stat = std::fs::read_to_string(format!("/proc/{parent}/stat")).ok()?;
    // Field 22 is the start time; fields from the third follow the last ')'.
    let after_name = stat.rsplit_once(')')?.1;
    let start = after_name.split_whitespace().nth(19)?;
    Some(format!("{parent}-{start}"))
}

/// Appends `line` to `log` and returns how many lines the log then holds.
fn append_line(log: &Path, line: &str) -> std::io::Result<usize> {
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(log)?;
    file.write_all(format!("{line}\n").as_bytes())?;
    drop(file);
    Ok(std::fs::read_to_string(log)?.lines().count())
}

/// Has a small watcher print, once this test binary has ended, how many of its tests
/// skipped and how many the run had skipped by then. The watcher (`sh`) reads a line
/// per skip (`<run count> <name>`) until its input closes, which it does when this
/// process ends, however it ends. Without `sh` the per-skip lines remain.
fn count_at_exit(name: &str, binary: &str, run_count: Option<usize>) {
    static WATCHER: OnceLock<Option<Mutex<ChildStdin>>> = OnceLock::new();
    let watcher = WATCHER.get_or_init(|| {
        let script = r#"n=0 total=
while IFS=' ' read -r count _; do n=$((n + 1)) total=$count; done
if [ "$total" != "-" ]; then
  printf 'SKIPPED %s real-data tests in %s; %s in this cargo test run so far\n' "$n" "$1" "$total" >&2
else
  printf 'SKIPPED %s real-data tests in %s\n' "$n" "$1" >&2
fi"#;
        Command::new("sh")
            .args(["-c", script, "sh", binary])
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::inherit())
            .spawn()
            .ok()
            .and_then(|mut child| child.stdin.take())
            .map(Mutex::new)
    });
    if let Some(input) = watcher {
        let mut input = input
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let count = run_count.map_or("-".to_string(), |n| n.to_string());
        let _ = writeln!(input, "{count} {name}");
    }
}
