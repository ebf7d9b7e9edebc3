//! choreo-corpus (under construction).
