//! choreo-render (under construction).
