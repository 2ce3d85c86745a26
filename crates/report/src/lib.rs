//! Reports of armgym runs: small SVG charts and the tables they are drawn from.
//!
//! | module (folder/file) | what |
//! |---|---|
//! | `plot/` | [`plot::Panel`], [`plot::Series`], [`plot::Band`], [`plot::render`]: line charts, shaded bands and scatter projections as SVG text |
//! | `table` | [`Table`]: a run's CSV log (`progress.csv`, `eval.csv`) as numbers by column name |
//! | `curves` | [`curve_panels`], [`curves_svg`]: the learning curves of a run directory |
//! | `error` | [`ReportError`] |
//!
//! Charts are drawn with plotters' SVG backend: text stays SVG `<text>`, so no font files are
//! read and the output is the same on every machine. Axes are linear. The crate knows nothing
//! of robots, environments or agents: callers hand it numbers.
//!
//! ```
//! use armgym_report::plot::{self, Mark, Panel, Series};
//! let mut panel = Panel::new("success rate", "time step", "success rate");
//! panel.series.push(Series::new("run", vec![(0.0, 0.1), (1000.0, 0.9)], plot::BLUE, Mark::Line));
//! let svg = plot::render("one run", &[panel], 1, (520, 420)).unwrap();
//! assert!(svg.starts_with("<svg") && svg.contains("success rate"));
//! ```

#![warn(missing_docs)]

pub mod curves;
pub mod error;
pub mod plot;
pub mod table;

pub use curves::{curve_panels, curves_svg};
pub use error::ReportError;
pub use table::Table;
