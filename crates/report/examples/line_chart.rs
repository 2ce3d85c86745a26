//! A line chart with two series and a shaded band, written as SVG to stdout:
//! `cargo run --release -p armgym-report --example line_chart > chart.svg`.

use armgym_report::plot::{self, Band, Mark, Panel, Series};

fn main() -> Result<(), armgym_report::ReportError> {
    let xs: Vec<f64> = (0..=20).map(|i| f64::from(i) * 500.0).collect();
    let mean: Vec<(f64, f64)> = xs.iter().map(|&x| (x, 1.0 - (-x / 3000.0).exp())).collect();
    let lower: Vec<(f64, f64)> = mean.iter().map(|&(x, y)| (x, y - 0.1)).collect();
    let upper: Vec<(f64, f64)> = mean.iter().map(|&(x, y)| (x, (y + 0.1).min(1.0))).collect();
    let mut panel = Panel::new("success rate over seeds", "time step", "success rate");
    panel.y_at_least = Some((0.0, 1.0));
    panel
        .bands
        .push(Band::new("mean ± 0.1", lower, upper, plot::BLUE));
    panel
        .series
        .push(Series::new("mean", mean, plot::BLUE, Mark::Line));
    panel.series.push(Series::new(
        "criterion 0.98",
        vec![(0.0, 0.98), (10_000.0, 0.98)],
        plot::GREY,
        Mark::Dashed,
    ));
    let svg = plot::render("example", &[panel], 1, (640, 420))?;
    println!("{svg}");
    Ok(())
}
