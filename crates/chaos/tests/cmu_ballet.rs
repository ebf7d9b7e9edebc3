//! Variations of a real CMU ballet take (05_02, expressive arms and pirouette).

use choreo_chaos::{assemble, units_of, Mapping, System, UnitKind, Varier, Wrapping};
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
