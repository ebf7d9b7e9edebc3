//! choreo-chaos: chaotic variations of a sequence of movement units.
//!
//! The source's N units (frames, moves or chunks) are laid along a reference
//! trajectory of a chaotic system (unit `i` labels the state at step `i * stride`); a
//! second trajectory from a nearby initial condition, sampled at the same stride, picks
//! a source unit for each of its samples through a [`Mapping`]. The result, a
//! [`Variation`], opens like the source and then departs from it, reordering runs of
//! the source with repeats and omissions. See `docs/variation.md` for the method and
//! every default.
//!
//! ```
//! use choreo_chaos::{default_variation_ic, Mapping, System, Varier, Wrapping};
//!
//! let units = 400;
//! let wrapping = Wrapping::new(System::default(), units); // Lorenz 10, 28, 8/3; RK4, h = 0.01
//! let varier = Varier::new(wrapping, units, Mapping::Nearest)?;
//!
//! // The reference's own initial condition replays the source exactly...
//! let same = varier.vary(wrapping.reference_ic, units)?;
//! assert_eq!(same.chosen, (0..units).collect::<Vec<_>>());
//! assert!(same.boundaries.is_empty());
//!
//! // ...and an x offset of -0.001 opens like it, then departs.
//! let varied = varier.vary(default_variation_ic(wrapping.reference_ic), units)?;
//! let analysis = varied.analyse(units);
//! assert!(analysis.opening > 0 && analysis.opening < units);
//! assert!(analysis.boundaries > 0);
//! # Ok::<(), choreo_chaos::ChaosError>(())
//! ```

mod error;
mod integrate;
pub mod map;
mod mapping;
pub mod splice;
mod system;
mod units;
mod variation;

pub use error::{ChaosError, Result};
pub use integrate::{
    sample_trajectory, Integrator, Sampling, DEFAULT_ESCAPE_RADIUS, DEFAULT_STEP,
    DOPRI5_MAX_STEP_IN_H, DOPRI5_WINDOW_SAMPLES, DOPRI5_WINDOW_TIME,
};
pub use mapping::{nearest_brute_force, Mapping, Picker};
pub use system::{
    DynamicalSystem, Lorenz, Rossler, StateAxis, System, SystemKind, LORENZ_DEFAULT_DURATION,
    ROSSLER_DEFAULT_DURATION,
};
pub use units::{
    angular_speed, assemble, assemble_with_root, segment_moves, units_of, Assembled,
    MoveSegmentation, UnitKind,
};
pub use variation::{
    default_stride, default_variation_ic, offset_ic, spread_offsets, Analysis, SweepRow, Variation,
    Varier, Wrapping, DEFAULT_X_OFFSET, MAX_VARIATION_FRAMES, MAX_VARIATION_UNITS, SPREAD_OFFSETS,
};
