//! Integration tests of the `choreo` command, one module per area.

mod convert;
mod corpus;
mod eval;
mod info;
mod plot;
mod tween;
mod vary;
