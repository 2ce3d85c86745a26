//! One chart: title, axis labels, series, bands and how its ranges are chosen.

use super::series::{Band, Series};

/// Where a panel's legend goes.
pub use plotters::prelude::SeriesLabelPosition as LegendPosition;

/// How a panel's axis ranges are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// Each axis fitted to the data (series and bands) with 5 % padding on each side, the
    /// vertical one widened to [`Panel::y_at_least`]. A constant axis gets a small span around
    /// its value (1e-3 of its magnitude, at least 1e-9 horizontally and 1e-6 vertically); an
    /// empty panel shows `0..1` on both.
    Fit,
    /// Both axes at one scale (units per pixel), the larger need of the two winning, plus 10 %
    /// (geometry: a circle stays round).
    EqualAspect,
    /// Both axes at one scale such that `span` fills the shorter side of the plotting area,
    /// centred at `centre`: several panels given the same `span` share one scale (projections
    /// of one 3-D point set). `span` must be positive and finite.
    Centered {
        /// Data coordinates of the centre of the plotting area.
        centre: (f64, f64),
        /// Data extent across the shorter side of the plotting area.
        span: f64,
    },
}

/// How tick labels are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ticks {
    /// About three significant digits for the tick spacing.
    Auto,
    /// A fixed number of decimals.
    Decimals(u8),
}

/// One chart.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// Label of the horizontal axis (with its unit).
    pub x_label: String,
    /// Label of the vertical axis (with its unit).
    pub y_label: String,
    /// The data, drawn in order (later on top), over the bands.
    pub series: Vec<Series>,
    /// Shaded bands, drawn in order under the series.
    pub bands: Vec<Band>,
    /// How the axis ranges are chosen.
    pub view: View,
    /// Vertical range to show at least (e.g. `0..1` for rates) with [`View::Fit`] and
    /// [`View::EqualAspect`]; the data widen it.
    pub y_at_least: Option<(f64, f64)>,
    /// Legend corner (a legend is drawn when a series or band has a label).
    pub legend: LegendPosition,
    /// Grid lines at the ticks.
    pub grid: bool,
    /// Tick label format.
    pub ticks: Ticks,
    /// Width of the area left of the plotting area for the vertical axis's tick labels and
    /// label [px].
    pub y_label_area: u32,
}

impl Panel {
    /// An empty panel: fitted view, grid, automatic ticks, legend at the lower right.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            bands: Vec::new(),
            view: View::Fit,
            y_at_least: None,
            legend: LegendPosition::LowerRight,
            grid: true,
            ticks: Ticks::Auto,
            y_label_area: 64,
        }
    }

    /// Smallest and largest finite coordinate `k` (0: x, 1: y) over the series and bands.
    pub fn bounds(&self, k: usize) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let series = self.series.iter().flat_map(|s| s.points.iter());
        let bands = self
            .bands
            .iter()
            .flat_map(|b| b.lower.iter().chain(b.upper.iter()));
        for p in series.chain(bands) {
            let v = if k == 0 { p.0 } else { p.1 };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// The panel's `(x, y)` ranges for a plotting area of `pw` × `ph` pixels.
    pub fn ranges(&self, pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
        let (x0, x1) = self.bounds(0).unwrap_or((0.0, 1.0));
        let (mut y0, mut y1) = self.bounds(1).unwrap_or((0.0, 1.0));
        if let Some((a, b)) = self.y_at_least {
            y0 = y0.min(a);
            y1 = y1.max(b);
        }
        match self.view {
            View::Fit => {
                let min_x = (x1.abs().max(x0.abs()) * 1e-3).max(1e-9);
                let min_y = (y1.abs().max(y0.abs()) * 1e-3).max(1e-6);
                (padded(x0, x1, min_x), padded(y0, y1, min_y))
            }
            View::EqualAspect => {
                // One scale (units per pixel) for both axes: the larger need wins.
                let span = ((x1 - x0) / pw).max((y1 - y0) / ph).max(1e-6) * 1.1;
                let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
                (
                    (xm - 0.5 * span * pw, xm + 0.5 * span * pw),
                    (ym - 0.5 * span * ph, ym + 0.5 * span * ph),
                )
            }
            View::Centered { centre, span } => {
                let per_px = span / pw.min(ph);
                (
                    (centre.0 - per_px * pw / 2.0, centre.0 + per_px * pw / 2.0),
                    (centre.1 - per_px * ph / 2.0, centre.1 + per_px * ph / 2.0),
                )
            }
        }
    }
}

/// `lo..hi` widened by 5 % on each side, and to at least `min_span`.
fn padded(lo: f64, hi: f64, min_span: f64) -> (f64, f64) {
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    (mid - 0.55 * span, mid + 0.55 * span)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Mark, BLUE};

    fn panel(points: Vec<(f64, f64)>) -> Panel {
        let mut p = Panel::new("t", "x", "y");
        p.series.push(Series::new("s", points, BLUE, Mark::Line));
        p
    }

    #[test]
    fn fit_pads_five_percent_and_skips_non_finite_points() {
        let p = panel(vec![(0.0, -1.0), (10.0, 1.0), (f64::NAN, f64::INFINITY)]);
        let ((x0, x1), (y0, y1)) = p.ranges(400.0, 300.0);
        assert!((x0 + 0.5).abs() < 1e-12 && (x1 - 10.5).abs() < 1e-12);
        assert!((y0 + 1.1).abs() < 1e-12 && (y1 - 1.1).abs() < 1e-12);
    }

    #[test]
    fn bands_widen_the_ranges_and_y_at_least_holds() {
        let mut p = panel(vec![(0.0, 0.4), (1.0, 0.6)]);
        p.bands.push(Band::new(
            "",
            vec![(0.0, 0.2), (2.0, 0.3)],
            vec![(0.0, 0.5), (2.0, 0.7)],
            BLUE,
        ));
        assert_eq!(p.bounds(0), Some((0.0, 2.0)));
        assert_eq!(p.bounds(1), Some((0.2, 0.7)));
        p.y_at_least = Some((0.0, 1.0));
        let (_, (y0, y1)) = p.ranges(100.0, 100.0);
        assert!((y0 + 0.05).abs() < 1e-12 && (y1 - 1.05).abs() < 1e-12);
    }

    #[test]
    fn equal_aspect_and_centered_keep_one_scale() {
        let mut p = panel(vec![(0.0, 0.0), (2.0, 1.0)]);
        p.view = View::EqualAspect;
        let ((x0, x1), (y0, y1)) = p.ranges(400.0, 100.0);
        assert!(((x1 - x0) / 400.0 - (y1 - y0) / 100.0).abs() < 1e-12);
        assert!(x1 - x0 >= 2.0 && y1 - y0 >= 1.0);
        p.view = View::Centered {
            centre: (1.0, -1.0),
            span: 0.5,
        };
        let ((x0, x1), (y0, y1)) = p.ranges(400.0, 100.0);
        assert!((y1 - y0 - 0.5).abs() < 1e-12 && (x1 - x0 - 2.0).abs() < 1e-12);
        assert!((x0 + x1 - 2.0).abs() < 1e-12 && (y0 + y1 + 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_constant_or_empty_panel_still_has_a_span() {
        let p = panel(vec![(5.0, 2.0)]);
        let ((x0, x1), (y0, y1)) = p.ranges(100.0, 100.0);
        assert!(x1 > x0 && x0 < 5.0 && x1 > 5.0);
        assert!(y1 > y0 && y0 < 2.0 && y1 > 2.0);
        let e = Panel::new("e", "x", "y");
        let ((x0, x1), (y0, y1)) = e.ranges(100.0, 100.0);
        for v in [x0, y0] {
            assert!((v + 0.05).abs() < 1e-12);
        }
        for v in [x1, y1] {
            assert!((v - 1.05).abs() < 1e-12);
        }
    }
}
