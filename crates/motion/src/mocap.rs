//! Where the shared real motion capture lives, for tests, benchmarks and the
//! evaluation: `$CHOREO_MOCAP`, else `../shared/mocap` beside the workspace.

use std::path::PathBuf;

/// The real-motion folder, if it exists.
pub fn mocap_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("CHOREO_MOCAP") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mocap"),
    };
    dir.is_dir().then_some(dir)
}

/// In a test: the real-motion folder, or an early return that says plainly that the
/// test was skipped because the data is absent (CI always has it; `.ci/run` fails
/// without it).
#[macro_export]
macro_rules! require_mocap {
    () => {
        match $crate::mocap::mocap_dir() {
            Some(dir) => dir,
            None => {
                eprintln!(
                    "SKIPPED {}: real motion capture not found (set CHOREO_MOCAP or put it at ../shared/mocap)",
                    module_path!()
                );
                return;
            }
        }
    };
}
