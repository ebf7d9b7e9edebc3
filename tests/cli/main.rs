//! Integration tests of the `choreo` command, one module per area.

mod bad_input;
mod convert;
mod corpus;
mod demo;
mod docs;
mod eval;
mod eval_variation;
mod faults;
mod first_hour;
mod info;
mod plot;
mod splice;
mod tween;
mod vary;
