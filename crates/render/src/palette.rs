//! The figures' colours: Okabe-Ito (colour-blind safe) for sides and series, viridis
//! for orders.

use plotters::style::RGBColor;

pub const LEFT_COLOUR: RGBColor = RGBColor(0, 114, 178);
pub const RIGHT_COLOUR: RGBColor = RGBColor(213, 94, 0);
pub const CENTRE_COLOUR: RGBColor = RGBColor(64, 64, 64);
pub const FLOOR_COLOUR: RGBColor = RGBColor(200, 200, 200);
pub const REFERENCE_COLOUR: RGBColor = RGBColor(120, 120, 120);
pub const VARIATION_COLOUR: RGBColor = RGBColor(230, 159, 0);
pub const BOUNDARY_COLOUR: RGBColor = RGBColor(204, 0, 51);
pub const TEXT_COLOUR: RGBColor = RGBColor(30, 30, 30);
/// Colours for up to eight series (Okabe-Ito order).
pub const SERIES_COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// The viridis colour map at `t` in [0, 1] (dark blue-violet to yellow).
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let scaled = t * (STOPS.len() - 1) as f64;
    let i = (scaled.floor() as usize).min(STOPS.len() - 2);
    let f = scaled - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
