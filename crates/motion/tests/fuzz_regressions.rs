//! Every input that made a fuzz target (`fuzz/`) fail, replayed with the target's own
//! checks: the reader returns a value or an error, never panics, and what it accepts
//! writes as BVH that reads back. The inputs live in `tests/regressions/<target>/`.

use choreo_motion::asf::{max_conversion_error, parse_amc, parse_asf, Asf};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use choreo_motion::Skeleton;
use std::path::{Path, PathBuf};

/// The fixed skeleton the AMC target reads its inputs against.
const AMC_TARGET_SKELETON: &str = include_str!("../../../fuzz/seeds/asf/small.asf");

fn inputs(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/regressions")
        .join(target);
    let entries =
        std::fs::read_dir(&folder).unwrap_or_else(|error| panic!("{}: {error}", folder.display()));
    let mut paths: Vec<PathBuf> = entries
        .map(|entry| entry.expect("a folder entry").path())
        .filter(|path| path.is_file())
        .collect();
    paths.sort();
    assert!(
        !paths.is_empty(),
        "{}: no regression inputs",
        folder.display()
    );
    paths
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).expect("a regression input");
            (p, bytes)
        })
        .collect()
}

/// A refused input gets the one-line message every reader promises, of bounded length
/// (messages quote what they found, shortened in the middle).
#[track_caller]
fn assert_one_short_line(error: &impl std::fmt::Display, input: &Path) {
    let message = error.to_string();
    assert!(
        !message.contains('\n') && message.len() < 1000,
        "{}: {} bytes: {message:.300}",
        input.display(),
        message.len()
    );
}

#[track_caller]
fn assert_reads_back(written: &str, what: &Path) {
    if let Err(error) = parse_bvh(written, Path::new("written.bvh")) {
        panic!(
            "{}: the written BVH does not read back: {error}",
            what.display()
        );
    }
}

fn check_bvh(text: &str, input: &Path) {
    let clip = match parse_bvh(text, input) {
        Ok(clip) => clip,
        Err(error) => return assert_one_short_line(&error, input),
    };
    assert!(clip.poses.iter().all(|pose| pose.is_finite()));
    assert_reads_back(&write_bvh(&clip), input);
}

fn check_asf(text: &str, input: &Path) {
    let asf = match parse_asf(text, input) {
        Ok(asf) => asf,
        Err(error) => return assert_one_short_line(&error, input),
    };
    let (skeleton, _) = asf.skeleton();
    assert!(
        Skeleton::new(skeleton.into_joints()).is_ok(),
        "{}",
        input.display()
    );
    let amc = parse_amc("1\n", Path::new("rest.amc"), &asf).expect("a one-frame AMC");
    let clip = asf.clip(&amc, 120.0, "rest").expect("a clip");
    assert_reads_back(&write_bvh(&clip), input);
}

fn check_amc(text: &str, input: &Path, asf: &Asf) {
    let amc = match parse_amc(text, input, asf) {
        Ok(amc) => amc,
        Err(error) => return assert_one_short_line(&error, input),
    };
    let clip = asf.clip(&amc, 120.0, "fuzz").expect("a clip");
    assert!(clip.poses.iter().all(|pose| pose.is_finite()));
    assert!(max_conversion_error(asf, &amc, &clip).is_finite());
    assert_reads_back(&write_bvh(&clip), input);
}

#[test]
fn bvh_inputs_that_found_bugs() {
    for (path, bytes) in inputs("bvh") {
        if let Ok(text) = std::str::from_utf8(&bytes) {
            check_bvh(text, &path);
        }
    }
}

#[test]
fn asf_inputs_that_found_bugs() {
    for (path, bytes) in inputs("asf") {
        if let Ok(text) = std::str::from_utf8(&bytes) {
            check_asf(text, &path);
        }
    }
}

#[test]
fn amc_inputs_that_found_bugs() {
    let asf = parse_asf(AMC_TARGET_SKELETON, Path::new("small.asf")).expect("the target ASF");
    for (path, bytes) in inputs("amc") {
        if let Ok(text) = std::str::from_utf8(&bytes) {
            check_amc(text, &path, &asf);
        }
    }
}

#[test]
fn a_frame_number_at_usize_max_is_refused_without_overflow() {
    let asf = parse_asf(AMC_TARGET_SKELETON, Path::new("small.asf")).expect("the target ASF");
    let text = include_str!("regressions/amc/frame_number_at_usize_max.amc");
    let error = parse_amc(text, Path::new("max.amc"), &asf)
        .unwrap_err()
        .to_string();
    let max = usize::MAX;
    assert_eq!(
        error,
        format!("max.amc:12: a frame number after {max}, found {max}")
    );
}

#[test]
fn a_bone_vector_beyond_the_bvh_bound_is_refused_naming_its_bone() {
    let text = include_str!("regressions/asf/huge_bone_vector.asf");
    let error = parse_asf(text, Path::new("huge.asf"))
        .unwrap_err()
        .to_string();
    assert!(
        error.starts_with("huge.asf:12: a bone vector (direction * length) within 1e7"),
        "{error}"
    );
    // Just inside the bound, the skeleton is read and its BVH reads back.
    let text = text.replace("length 7000", "length 5000");
    check_asf(&text, Path::new("inside.asf"));
    assert!(parse_asf(&text, Path::new("inside.asf")).is_ok());
}

#[test]
fn a_bone_defined_after_the_hierarchy_is_reported_missing_from_it() {
    let text = include_str!("regressions/asf/bonedata_after_hierarchy.asf");
    let error = parse_asf(text, Path::new("late.asf"))
        .unwrap_err()
        .to_string();
    assert_eq!(error, "late.asf: bone 'thigh' in :hierarchy");
}

#[test]
fn a_huge_token_is_shortened_in_the_message() {
    // A file of one 4 MB word: the message quotes it, shortened in the middle.
    let text = format!("{}x", "A".repeat(4_000_000));
    let error = parse_bvh(&text, Path::new("word.bvh"))
        .unwrap_err()
        .to_string();
    assert!(error.len() < 400, "{} bytes", error.len());
    assert!(
        error.starts_with("word.bvh:1: 'HIERARCHY', found 'AAAA"),
        "{error}"
    );
    assert!(error.ends_with("AAAx'"), "{error}");
    assert!(error.contains("[... 3999742 characters ...]"), "{error}");
    // Short messages are untouched.
    let error = parse_bvh("HIERARCHY\nROOT", Path::new("s.bvh"))
        .unwrap_err()
        .to_string();
    assert_eq!(error, "s.bvh:2: a joint name (the file ends early)");
}
