//! Panels to SVG text.

use super::panel::{Panel, Ticks, View};
use super::series::{Band, Mark};
use super::ticks;
use crate::ReportError;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::collections::HashSet;

/// Margin around a chart and the height of the label area below its plotting area [px].
const MARGIN: u32 = 12;
const X_LABELS: u32 = 40;
/// Nominal height of a panel's title band for a 16 px font [px] (see `draw_panel`).
const TITLE_BAND: u32 = 24;
/// Cell size of [`Mark::Dots`]'s thinning [px].
const DEDUP_PX: i32 = 2;

/// How panels are laid out in a figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Panels per row (clamped to `1..=panels`).
    pub columns: usize,
    /// Size of one panel, its title included [px].
    pub panel_size: (u32, u32),
    /// Font size of the figure's title [px].
    pub title_size: u32,
    /// Height added to the grid of panels for the figure's title [px].
    pub title_height: u32,
}

impl Layout {
    /// `columns` columns of `panel_size` panels under a 20 px title with a 40 px band of its own.
    pub fn grid(columns: usize, panel_size: (u32, u32)) -> Self {
        Self {
            columns,
            panel_size,
            title_size: 20,
            title_height: 40,
        }
    }
}

/// Renders `panels` in a grid of `columns` columns, each `panel_size` pixels, under `title`,
/// and returns the SVG document ([`Layout::grid`]).
///
/// # Errors
/// [`ReportError::Draw`] when plotters cannot draw (layout problems such as an area too small).
pub fn render(
    title: &str,
    panels: &[Panel],
    columns: usize,
    panel_size: (u32, u32),
) -> Result<String, ReportError> {
    render_layout(title, panels, &Layout::grid(columns, panel_size))
}

/// Renders `panels` under `title` as `layout` says and returns the SVG document. No panels
/// give a figure with the title only.
///
/// # Errors
/// [`ReportError::Draw`] when plotters cannot draw (layout problems such as an area too small).
pub fn render_layout(
    title: &str,
    panels: &[Panel],
    layout: &Layout,
) -> Result<String, ReportError> {
    let err = |e: &dyn std::fmt::Display| ReportError::Draw(e.to_string());
    let columns = layout.columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let cols_u32 = u32::try_from(columns).unwrap_or(1);
    let rows_u32 = u32::try_from(rows).unwrap_or(1);
    let size = (
        cols_u32 * layout.panel_size.0,
        rows_u32 * layout.panel_size.1 + layout.title_height,
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root
            .titled(title, ("sans-serif", layout.title_size))
            .map_err(|e| err(&e))?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            draw_panel(panel, area).map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn draw_panel(panel: &Panel, area: &Area<'_>) -> DrawResult {
    let (w, untitled_h) = area.dim_in_pixel();
    let area = area.titled(&panel.title, ("sans-serif", 16))?;
    let h = match panel.view {
        // The equal-aspect scale has always been sized for a nominal title band (predict.svg's
        // geometry depends on it, a few pixels off the measured one); the caller-given view
        // uses the measured area.
        View::EqualAspect | View::Fit => untitled_h.saturating_sub(TITLE_BAND),
        View::Centered { .. } => area.dim_in_pixel().1,
    };
    let pw = f64::from(w.saturating_sub(2 * MARGIN + panel.y_label_area).max(1));
    let ph = f64::from(h.saturating_sub(2 * MARGIN + X_LABELS).max(1));
    let (x_range, y_range) = panel.ranges(pw, ph);
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(panel.y_label_area)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let x_step = (x_range.1 - x_range.0) / 6.0;
    let y_step = (y_range.1 - y_range.0) / 6.0;
    let style = panel.ticks;
    let label = move |v: f64, step: f64| match style {
        Ticks::Auto => ticks::auto(v, step),
        Ticks::Decimals(d) => ticks::fixed(v, d),
    };
    let fx = move |v: &f64| label(*v, x_step);
    let fy = move |v: &f64| label(*v, y_step);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy);
    if panel.grid {
        mesh.light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215));
    } else {
        mesh.disable_mesh();
    }
    mesh.draw()?;
    let mut labelled = false;
    for b in &panel.bands {
        labelled |= draw_band(&mut chart, b)?;
    }
    for s in &panel.series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if pts.is_empty() {
            continue;
        }
        let c = s.color;
        let line = c.stroke_width(2);
        let anno = match s.mark {
            Mark::Line => chart.draw_series(std::iter::once(PathElement::new(pts, line)))?,
            Mark::Dashed => chart.draw_series(std::iter::once(DashedPathElement::new(
                pts,
                6,
                4,
                c.stroke_width(1),
            )))?,
            Mark::LineDots => {
                chart.draw_series(std::iter::once(PathElement::new(
                    pts.clone(),
                    c.stroke_width(1),
                )))?;
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?
            }
            Mark::Cross => {
                chart.draw_series(pts.iter().map(|&p| Cross::new(p, 6, c.stroke_width(2))))?
            }
            Mark::Dots => {
                let mut seen = HashSet::new();
                let dots: Vec<_> = pts
                    .into_iter()
                    .filter(|p| {
                        let (px, py) = chart.backend_coord(p);
                        seen.insert((px / DEDUP_PX, py / DEDUP_PX))
                    })
                    .map(|p| Circle::new(p, 1, c.filled()))
                    .collect();
                chart.draw_series(dots)?
            }
        };
        if !s.label.is_empty() {
            labelled = true;
            let anno = anno.label(s.label.as_str());
            match s.mark {
                Mark::Line => anno.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                }),
                Mark::Dashed => anno.legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, c.stroke_width(1))
                }),
                Mark::LineDots => anno.legend(move |(x, y)| Circle::new((x + 9, y), 3, c.filled())),
                Mark::Cross => {
                    anno.legend(move |(x, y)| Cross::new((x + 9, y), 5, c.stroke_width(2)))
                }
                Mark::Dots => anno.legend(move |(x, y)| Circle::new((x + 9, y), 2, c.filled())),
            };
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(panel.legend.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    Ok(())
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws a band's polygon; `Ok(true)` when it added a legend entry.
fn draw_band(
    chart: &mut Chart<'_, '_>,
    band: &Band,
) -> Result<bool, DrawingAreaErrorKind<std::io::Error>> {
    let outline = band.outline();
    if outline.len() < 3 {
        return Ok(false);
    }
    let fill = band.color.mix(Band::OPACITY).filled();
    let anno = chart.draw_series(std::iter::once(Polygon::new(outline, fill)))?;
    if band.label.is_empty() {
        return Ok(false);
    }
    anno.label(band.label.as_str())
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], fill));
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Series, BLUE, ORANGE};

    fn two_series_panel() -> Panel {
        let mut p = Panel::new("curves", "time step", "reward");
        p.series.push(Series::new(
            "mean",
            vec![(0.0, -50.0), (500.0, -20.0), (1000.0, -5.0)],
            BLUE,
            Mark::Line,
        ));
        p.series.push(Series::new(
            "eval",
            vec![(0.0, -40.0), (1000.0, -4.0)],
            ORANGE,
            Mark::LineDots,
        ));
        p
    }

    #[test]
    fn labels_and_titles_are_svg_text() {
        let svg = render("figure title", &[two_series_panel()], 1, (520, 420)).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        for text in [
            "figure title",
            "curves",
            "time step",
            "reward",
            "\nmean\n",
            "\neval\n",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert_eq!(
            svg.matches("<circle").count(),
            2 + 1,
            "a disc per eval point and one in the legend"
        );
    }

    #[test]
    fn a_band_is_one_translucent_polygon_under_the_lines() {
        let mut p = two_series_panel();
        p.bands.push(Band::new(
            "min–max",
            vec![(0.0, -60.0), (1000.0, -10.0)],
            vec![(0.0, -45.0), (1000.0, -1.0)],
            BLUE,
        ));
        let svg = render("band", &[p], 1, (520, 420)).unwrap();
        assert!(svg.contains("min–max"));
        let polygon = svg.find("<polygon").expect("a polygon");
        let first_line = svg
            .find(r##"stroke="#1F77B4" stroke-width="2""##)
            .expect("the mean's polyline");
        assert!(polygon < first_line, "band drawn under the series");
        assert!(svg.contains(r#"opacity="0.2""#), "{svg}");
    }

    #[test]
    fn grid_layout_sizes_the_figure() {
        let panels = vec![two_series_panel(); 4];
        let svg = render("grid", &panels, 3, (300, 200)).unwrap();
        assert!(svg.contains(r#"width="900""#) && svg.contains(r#"height="440""#));
        let empty = render("nothing", &[], 3, (300, 200)).unwrap();
        assert!(empty.contains(r#"width="300""#) && empty.contains("nothing"));
    }

    #[test]
    fn dots_thin_points_in_one_pixel_cell() {
        let mut p = Panel::new("scatter", "x", "y");
        p.view = View::Centered {
            centre: (0.0, 0.0),
            span: 1.0,
        };
        p.grid = false;
        // 1000 points within a 1e-6 square all fall into one 2 px cell; two far apart do not.
        let mut pts: Vec<(f64, f64)> = (0..1000).map(|i| (1e-9 * f64::from(i), 0.0)).collect();
        pts.push((0.4, 0.4));
        p.series.push(Series::new("", pts, BLUE, Mark::Dots));
        let layout = Layout {
            columns: 1,
            panel_size: (400, 400),
            title_size: 22,
            title_height: 0,
        };
        let svg = render_layout("dots", &[p], &layout).unwrap();
        assert_eq!(svg.matches("<circle").count(), 2);
    }
}
