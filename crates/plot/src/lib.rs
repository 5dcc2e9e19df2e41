//! Paper-style line figures, rendered as SVG and PNG in memory.
//!
//! A small, data-driven API: a [`Figure`] is a title and a grid of [`Panel`]s,
//! each panel a set of labelled [`Series`] (x/y vectors with a
//! [`LineStyle`]). Nothing here knows about simulations, and nothing here
//! touches files: [`render_svg`] and [`render_png`] return the images, and the
//! caller writes them.
//!
//! What the drawing does for the caller:
//! - x runs from the smallest to the largest x of the panel's data (widened
//!   to a tick within 2 % of the span, so 0–29.999 s shows 30); y spans
//!   the data with a 5 % margin (a constant series gets a ±5 % band, or ±1
//!   around zero); on a log-y panel, y spans whole decades (plus a 3 %
//!   margin), so there are always decade ticks.
//! - NaN and infinite points (and non-positive y on a log panel, and values
//!   beyond ±1e100) are not drawn: the line is broken there.
//! - Tick labels switch to scientific notation (`2e-4`, `1.5e7`) outside
//!   1e-3 ≤ |v| < 1e5 and otherwise use just enough decimals.
//! - Long series are decimated to at most four points per pixel column
//!   (first, min, max, last), so peaks survive and a 30 000-point series
//!   costs about as much as the plot is wide. A point with no drawable
//!   neighbour is drawn as a dot.
//! - Panels in one column share their y label width, so their plots line up.
//! - The legend goes to a corner of the panel that no line crosses, or, when
//!   every corner has data in it, outside the plot to its right.
//! - Text in PNGs is rendered with the embedded DejaVu Sans, so PNGs look the
//!   same on every machine; SVGs ask for `DejaVu Sans, sans-serif` (the
//!   layout is measured with DejaVu Sans; a viewer without it substitutes
//!   its own sans-serif, usually a little narrower).
//! - A panel may shade an x interval light grey behind its data ([`Panel::shade_x`]).
//! - Dashed lines are `stroke-dasharray` polylines in SVG and drawn dash by
//!   dash in PNG.

#![forbid(unsafe_code)]

mod axes;
mod dashes;
mod decimate;
mod error;
mod figure;
mod font;
mod legend;
mod png_canvas;
mod render;
mod ticks;

#[cfg(test)]
mod tests;

pub use error::FigureError;
pub use figure::{Color, Figure, LineStyle, Panel, Series};
pub use render::{render_for_files, render_png, render_svg, Rendered};
