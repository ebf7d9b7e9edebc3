//! choreo-eval (under construction).
