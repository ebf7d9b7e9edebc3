//! Integration tests of the `choreo` command, one module per area.

mod convert;
mod eval;
mod info;
