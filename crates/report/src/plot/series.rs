//! The data of a panel: series of points and shaded bands.

use plotters::style::RGBColor;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid polyline, 2 px.
    Line,
    /// A dashed polyline, 1 px.
    Dashed,
    /// A 1 px polyline with a disc at every point.
    LineDots,
    /// A large cross at every point (targets).
    Cross,
    /// A 1 px disc at every point, no line (scatter plots of many points); of several points
    /// falling into one 2 × 2 px cell only the first is drawn, which leaves the picture as it is
    /// and the file a fraction of the size.
    Dots,
}

/// One data series of a [`Panel`](super::Panel).
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (also the SVG text a reader can search for); empty: no legend entry.
    pub label: String,
    /// Points `(x, y)` in drawing order; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub mark: Mark,
}

impl Series {
    /// A series from its parts.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        mark: Mark,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            mark,
        }
    }
}

/// A shaded area between two curves (e.g. mean ± standard deviation, or the minimum and maximum
/// over seeds), drawn under the panel's series.
///
/// The area is the polygon through `upper` in order and `lower` in reverse order, so both should
/// run in the same x direction; they need not share x values. Non-finite points are skipped; a
/// band with fewer than three finite points in all draws nothing.
#[derive(Clone, Debug)]
pub struct Band {
    /// Legend text; empty: no legend entry.
    pub label: String,
    /// Lower boundary `(x, y)`.
    pub lower: Vec<(f64, f64)>,
    /// Upper boundary `(x, y)`.
    pub upper: Vec<(f64, f64)>,
    /// Colour, filled at [`Band::OPACITY`].
    pub color: RGBColor,
}

impl Band {
    /// Opacity of a band's fill.
    pub const OPACITY: f64 = 0.2;

    /// A band from its parts.
    pub fn new(
        label: impl Into<String>,
        lower: Vec<(f64, f64)>,
        upper: Vec<(f64, f64)>,
        color: RGBColor,
    ) -> Self {
        Self {
            label: label.into(),
            lower,
            upper,
            color,
        }
    }

    /// The band's outline: `upper` forwards, then `lower` backwards, finite points only.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        self.upper
            .iter()
            .chain(self.lower.iter().rev())
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    }
}
