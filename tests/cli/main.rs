//! Integration tests of the `choreo` command, one module per area.

mod convert;
mod corpus;
mod demo;
mod eval;
mod info;
mod plot;
mod vary;
