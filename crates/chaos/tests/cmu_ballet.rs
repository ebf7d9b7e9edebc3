//! Variations of a real CMU ballet take (05_02, expressive arms and pirouette).

use choreo_chaos::{
    assemble, assemble_with_root, units_of, Mapping, System, UnitKind, Varier, Wrapping,
};
use choreo_motion::root::{BodyCentre, RootPath};
use choreo_motion::Clip;

fn ballet_take(dir: &std::path::Path) -> Clip {
    let take = dir.join("cmu-ballet/05_02.amc");
    choreo_motion::load::load_clip(&take, &Default::default()).expect("the CMU take loads")
}

#[test]
fn the_reference_initial_condition_reproduces_the_take_for_every_mapping_and_unit() {
    let dir = choreo_motion::require_mocap!();
    let clip = ballet_take(&dir);
    for kind in [
        UnitKind::Frame,
        UnitKind::parse("move").unwrap(),
        UnitKind::Chunk(12),
    ] {
        let units = units_of(&clip, &kind).unwrap();
        for mapping in Mapping::ALL {
            let wrapping = Wrapping::new(System::default(), units.len());
            let varier = Varier::new(wrapping, units.len(), mapping).unwrap();
            let variation = varier.vary(wrapping.reference_ic, units.len()).unwrap();
            assert_eq!(variation.chosen, (0..units.len()).collect::<Vec<_>>());
            assert!(variation.boundaries.is_empty());
            let assembled = assemble(&clip, &units, &variation).unwrap();
            assert_eq!(
                assembled.clip.poses,
                clip.poses,
                "{} {}",
                kind.name(),
                mapping.name()
            );
            assert!(assembled.boundary_frames.is_empty());
        }
    }
}

#[test]
fn a_small_offset_opens_like_the_take_then_departs_and_larger_offsets_keep_less() {
    let dir = choreo_motion::require_mocap!();
    let clip = ballet_take(&dir);
    let units = units_of(&clip, &UnitKind::Frame).unwrap();
    let n = units.len();
    let varier = Varier::new(Wrapping::new(System::default(), n), n, Mapping::Nearest).unwrap();
    let rows = varier.sweep(&[1e-4, 1e-3, 1e-2, 1.0], n).unwrap();
    let [tiny, small, medium, large] = [0, 1, 2, 3].map(|i| rows[i].analysis);
    // 1e-3: an opening of at least a second (120 frames) equal to the source, then away.
    assert!(small.opening >= 120, "{small:?}");
    assert!(
        small.opening < n && small.fraction_kept < 1.0 && small.boundaries > 0,
        "{small:?}"
    );
    let [x, y, z] = varier.wrapping().reference_ic;
    let variation = varier.vary([x + 1e-3, y, z], n).unwrap();
    assert_ne!(variation.chosen[small.opening], small.opening);
    // Less of the source is kept as the offset grows.
    assert!(
        tiny.fraction_kept >= medium.fraction_kept,
        "{tiny:?} {medium:?}"
    );
    assert!(
        medium.fraction_kept > large.fraction_kept + 0.1,
        "{medium:?} {large:?}"
    );
    assert!(tiny.opening >= medium.opening && medium.opening > large.opening);
}

/// The body centre's travel on the floor from each frame to the next.
fn floor_steps(clip: &Clip) -> Vec<f64> {
    let body = BodyCentre::of(&clip.skeleton);
    clip.poses
        .windows(2)
        .map(|pair| {
            (body.placement(&pair[1]).position - body.placement(&pair[0]).position).length()
        })
        .collect()
}

fn percentile_99(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * 0.99).round() as usize]
}

#[test]
fn each_run_continues_on_the_floor_without_a_teleport_unless_recorded_is_asked() {
    let dir = choreo_motion::require_mocap!();
    let takes = [
        ballet_take(&dir),
        choreo_motion::load::load_clip(
            &dir.join("bandai-namco-1/data/dataset-1_walk_active_001.bvh"),
            &Default::default(),
        )
        .expect("the Bandai Namco walk loads"),
    ];
    for clip in &takes {
        let p99 = percentile_99(floor_steps(clip));
        let mut jumps = 0;
        for kind in [UnitKind::Frame, UnitKind::parse("move").unwrap()] {
            let units = units_of(clip, &kind).unwrap();
            let n = units.len();
            let wrapping = Wrapping::new(System::default(), n);
            let varier = Varier::new(wrapping, n, Mapping::Nearest).unwrap();
            let [x, y, z] = wrapping.reference_ic;
            let variation = varier.vary([x + 0.1, y, z], n).unwrap();
            let continued = assemble(clip, &units, &variation).unwrap();
            let recorded =
                assemble_with_root(clip, &units, &variation, RootPath::Recorded).unwrap();
            assert!(continued.boundary_frames.len() >= 3, "{}", kind.name());
            let label = format!("{} {}", clip.name, kind.name());
            let continued_steps = floor_steps(&continued.clip);
            let recorded_steps = floor_steps(&recorded.clip);
            for &b in &continued.boundary_frames {
                assert!(
                    continued_steps[b - 1] <= p99,
                    "{label}: the root travels {:.2} across the boundary at {b}, above the take's p99 {p99:.2}",
                    continued_steps[b - 1]
                );
            }
            // Recorded positions jump: the rule is what keeps the continued ones in.
            jumps += recorded
                .boundary_frames
                .iter()
                .filter(|&&b| recorded_steps[b - 1] > p99)
                .count();
            // Only the root's floor placement differs.
            for (a, b) in continued.clip.poses.iter().zip(&recorded.clip.poses) {
                assert_eq!(a.rotations[1..], b.rotations[1..]);
                assert_eq!(a.translations, b.translations);
                assert_eq!(a.root_position.y, b.root_position.y);
            }
        }
        assert!(jumps > 0, "{}: no recorded boundary jumps", clip.name);
    }
}
