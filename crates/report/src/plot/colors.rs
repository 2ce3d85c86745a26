//! Colours: matplotlib's tab10, as the thesis's figures use.

use plotters::style::RGBColor;

/// First colour (tab:blue).
pub const BLUE: RGBColor = RGBColor(31, 119, 180);
/// Second colour (tab:orange).
pub const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// Third colour (tab:green).
pub const GREEN: RGBColor = RGBColor(44, 160, 44);
/// Fourth colour (tab:red).
pub const RED: RGBColor = RGBColor(214, 39, 40);
/// Neutral colour (reference lines, control polygons).
pub const GREY: RGBColor = RGBColor(110, 110, 110);

/// The first ten colours of tab10, for one colour per series of many (index modulo 10).
pub const PALETTE: [RGBColor; 10] = [
    BLUE,
    ORANGE,
    GREEN,
    RED,
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
