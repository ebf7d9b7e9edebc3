//! choreo-tween (under construction).
