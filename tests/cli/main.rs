//! Integration tests of the `choreo` command, one module per area.

mod convert;
mod info;
mod tween;
