//! Integration tests of the `choreo` command, one module per area.

mod bad_input;
mod convert;
mod corpus;
mod demo;
mod eval;
mod eval_variation;
mod faults;
mod info;
mod plot;
mod tween;
mod vary;
