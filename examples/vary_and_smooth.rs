//! Vary a piece of the authored ballet corpus with the Lorenz attractor (nearest
//! mapping, move units) and smooth its boundaries with the model of the other pieces,
//! printing each boundary's largest joint jump before and after.
//!
//! `cargo run --release --example vary_and_smooth`

use choreo_chaos::{
    assemble, default_variation_ic, units_of, Mapping, System, UnitKind, Varier, Wrapping,
};
use choreo_motion::load::{find_clip_files, load_clips, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::smooth::smooth;
use choreo_tween::{TweenOptions, Tweener};
use std::path::Path;

fn main() -> anyhow::Result<()> {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let mut clips = load_clips(&find_clip_files(&[corpus])?, &LoadOptions::default())?
        .iter()
        .map(reduce_to_main_joints)
        .collect::<Result<Vec<_>, _>>()?;
    // The piece is left out of the model.
    let Some(index) = clips.iter().position(|c| c.name == "38_grand_adagio") else {
        anyhow::bail!("the corpus has no piece 38_grand_adagio");
    };
    let piece = clips.remove(index);
    let tweener = Tweener::new(
        learn(&clips, &LearnOptions::default())?,
        TweenOptions::default(),
    );

    let units = units_of(&piece, &UnitKind::parse("move")?)?;
    let wrapping = Wrapping::new(System::from_name("lorenz", None)?, units.len());
    let varier = Varier::new(wrapping, units.len(), Mapping::Nearest)?;
    let variation = varier.vary(default_variation_ic(wrapping.reference_ic), units.len())?;
    let assembled = assemble(&piece, &units, &variation)?;
    println!(
        "{}: {} move units; the variation plays units {:?}",
        piece.name,
        units.len(),
        variation.chosen
    );

    let (_smoothed, reports) = smooth(
        &tweener,
        &assembled.clip,
        Some(&assembled.boundary_frames),
        None,
    )?;
    let p99 = tweener.model.frame_change_p99 * piece.frame_time;
    println!(
        "{} boundaries; corpus p99 per-frame change {:.2} degrees",
        reports.len(),
        p99.to_degrees()
    );
    for r in &reports {
        println!(
            "frame {:>4}: jump {:>7.2} degrees before, {:>5.2} after ({:.2} x p99), frames {}..={} replaced",
            r.frame,
            r.before.to_degrees(),
            r.after.to_degrees(),
            r.after / p99,
            r.first,
            r.last
        );
    }
    Ok(())
}
