//! choreo-chaos (under construction).
