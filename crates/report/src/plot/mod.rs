//! SVG charts: panels of line, dot and cross series with optional shaded bands, laid out in a
//! grid under a title.
//!
//! | file | what |
//! |---|---|
//! | `series.rs` | [`Series`], [`Mark`], [`Band`]: the data of a panel and how it is drawn |
//! | `panel.rs` | [`Panel`], [`View`], [`Ticks`], [`LegendPosition`]: one chart |
//! | `render.rs` | [`render`], [`render_layout`], [`Layout`]: panels to SVG text |
//! | `ticks.rs` | tick label formats |
//! | `colors.rs` | [`BLUE`], [`ORANGE`], [`GREEN`], [`RED`], [`GREY`]: matplotlib's tab10 |
//!
//! Axes are linear. A panel's ranges follow its [`View`]: fitted to the data (with 5 % padding),
//! fitted at one scale for both axes (geometry), or given by the caller (several panels at one
//! common scale, as the workspace projections).

mod colors;
mod panel;
mod render;
mod series;
mod ticks;

pub use colors::{BLUE, GREEN, GREY, ORANGE, PALETTE, RED};
pub use panel::{LegendPosition, Panel, Ticks, View};
pub use render::{render, render_layout, Layout};
pub use series::{Band, Mark, Series};

/// Colour type of series and bands (plotters' 8-bit RGB).
pub use plotters::style::RGBColor as Color;
