//! The figure description: a [`Figure`] is a title and a grid of [`Panel`]s,
//! each panel a set of labelled [`Series`] (x/y vectors drawn with a
//! [`LineStyle`] in a palette [`Color`]); and the checks that make a
//! description drawable.

use crate::dashes::hex;
use crate::error::FigureError;
use std::fmt;

/// A colour of the figure palette (the matplotlib "tab10" hues, distinct on
/// screen and in print; red and green alone are hard to tell apart for
/// red-green colour blind readers, so pair them with dashing where it
/// matters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Color {
    /// `#1F77B4`.
    Blue,
    /// `#D62728`.
    Red,
    /// `#2CA02C`.
    Green,
    /// `#000000`.
    Black,
    /// `#FF7F0E`.
    Orange,
    /// `#9467BD`.
    Purple,
    /// `#7F7F7F`.
    Gray,
    /// `#AEC7E8`, a light blue for a faint raw trace under its smoothed one.
    LightBlue,
    /// `#FF9896`, a light red.
    LightRed,
    /// `#C7C7C7`, a light grey.
    LightGray,
}

impl Color {
    /// Every palette colour, in the order [`Color::cycle`] hands them out.
    pub const ALL: [Color; 7] = [
        Color::Blue,
        Color::Red,
        Color::Green,
        Color::Orange,
        Color::Purple,
        Color::Gray,
        Color::Black,
    ];

    /// The light colours, for faint traces behind the ones that matter (not
    /// handed out by [`Color::cycle`]).
    pub const LIGHT: [Color; 3] = [Color::LightBlue, Color::LightRed, Color::LightGray];

    /// The `index`-th colour of [`Color::ALL`], wrapping around: for series
    /// whose colour carries no meaning of its own.
    pub fn cycle(index: usize) -> Color {
        Color::ALL[index % Color::ALL.len()]
    }

    /// The colour as 8-bit sRGB components.
    pub const fn rgb(self) -> (u8, u8, u8) {
        match self {
            Color::Blue => (0x1F, 0x77, 0xB4),
            Color::Red => (0xD6, 0x27, 0x28),
            Color::Green => (0x2C, 0xA0, 0x2C),
            Color::Black => (0x00, 0x00, 0x00),
            Color::Orange => (0xFF, 0x7F, 0x0E),
            Color::Purple => (0x94, 0x67, 0xBD),
            Color::Gray => (0x7F, 0x7F, 0x7F),
            Color::LightBlue => (0xAE, 0xC7, 0xE8),
            Color::LightRed => (0xFF, 0x98, 0x96),
            Color::LightGray => (0xC7, 0xC7, 0xC7),
        }
    }
}

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LineStyle {
    /// Line colour.
    pub color: Color,
    /// Dashed instead of solid (dashes scale with the width).
    pub dashed: bool,
    /// Stroke width in pixels; 0 is drawn as 1 and anything above 12 as 12.
    pub width: u32,
}

impl LineStyle {
    /// A solid line, 2 px wide.
    pub const fn solid(color: Color) -> Self {
        LineStyle {
            color,
            dashed: false,
            width: 2,
        }
    }

    /// A dashed line, 2 px wide (references, set points, bounds).
    pub const fn dashed(color: Color) -> Self {
        LineStyle {
            color,
            dashed: true,
            width: 2,
        }
    }

    /// The same style with another stroke width in pixels.
    pub const fn with_width(self, width: u32) -> Self {
        LineStyle { width, ..self }
    }
}

impl Default for LineStyle {
    /// A solid blue line, 2 px wide.
    fn default() -> Self {
        LineStyle::solid(Color::Blue)
    }
}

/// One line of a panel: points `(x[i], y[i])` joined in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; a series with an empty label gets no legend entry.
    pub label: String,
    /// Abscissae, e.g. time in seconds. Need not be sorted.
    pub x: Vec<f64>,
    /// Ordinates; must be as many as `x`. Non-finite values break the line.
    pub y: Vec<f64>,
    /// Colour, dashing and width.
    pub style: LineStyle,
}

impl Series {
    /// A series from its parts.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: LineStyle) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style,
        }
    }
}

/// One plot of a figure: axes, grid, series and a legend.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Caption above the plot (may be empty).
    pub title: String,
    /// x-axis label including its unit, e.g. `"time [s]"`.
    pub x_label: String,
    /// y-axis label including its unit, e.g. `"roll [deg]"`.
    pub y_label: String,
    /// The lines; at least one.
    pub series: Vec<Series>,
    /// Logarithmic y axis (for |error| plots); points with y ≤ 0 are skipped.
    pub y_log: bool,
    /// Logarithmic x axis (frequency responses); points with x ≤ 0 are
    /// skipped, and the axis spans whole decades like a log y axis.
    pub x_log: bool,
    /// An x interval `(from, to)` shaded light grey behind the data (a
    /// window the caption explains, e.g. where an ultimate bound is taken);
    /// clipped to the x axis, and not drawn if empty there.
    pub shade_x: Option<(f64, f64)>,
}

impl Panel {
    /// An empty linear panel with a title and axis labels (add series next).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_log: false,
            x_log: false,
            shade_x: None,
        }
    }

    /// The panel with one more series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The panel with the x interval `from..to` shaded.
    pub fn shaded_x(mut self, from: f64, to: f64) -> Self {
        self.shade_x = Some((from, to));
        self
    }

    /// The panel with a logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.y_log = true;
        self
    }

    /// The panel with a logarithmic x axis (`(a..b).log_scale()` in
    /// plotters' terms), e.g. frequency in a Bode plot.
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }
}

/// A titled grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title above all panels (may be empty).
    pub title: String,
    /// The panels, row by row; at least one.
    pub panels: Vec<Panel>,
    /// Panels per row (1 or 2 for paper figures; at least 1; more than there
    /// are panels is the same as one row).
    pub columns: usize,
    /// Image width in pixels (SVG user units), 200..=6000.
    pub width_px: u32,
    /// Image height in pixels (SVG user units), 200..=6000.
    pub height_px: u32,
}

impl Figure {
    /// A figure sized for its grid: 800 px per column, 420 px per row plus
    /// room for the title.
    pub fn new(title: impl Into<String>, columns: usize, panels: Vec<Panel>) -> Self {
        let cols = columns.clamp(1, panels.len().max(1));
        let rows = panels.len().div_ceil(cols).max(1);
        Figure {
            title: title.into(),
            panels,
            columns,
            width_px: u32::try_from(cols.saturating_mul(800)).unwrap_or(u32::MAX),
            height_px: u32::try_from(rows.saturating_mul(420).saturating_add(60))
                .unwrap_or(u32::MAX),
        }
    }
}

// ---------------------------------------------------------------------------
// Validation

/// Smallest and largest accepted image side, in pixels.
pub(crate) const SIZE_LIMITS: (u32, u32) = (200, 6000);

/// Checks everything that would otherwise make drawing fail or panic.
pub(crate) fn validate(figure: &Figure, output: &str) -> Result<(), FigureError> {
    let invalid = |reason: String| FigureError::Invalid {
        output: output.to_string(),
        figure: figure.title.clone(),
        reason,
    };
    if figure.panels.is_empty() {
        return Err(invalid("has no panels".into()));
    }
    if figure.columns == 0 {
        return Err(invalid("columns must be at least 1".into()));
    }
    let (lo, hi) = SIZE_LIMITS;
    for (what, v) in [("width", figure.width_px), ("height", figure.height_px)] {
        if !(lo..=hi).contains(&v) {
            return Err(invalid(format!("{what} {v} px is outside {lo}..={hi} px")));
        }
    }
    let (cols, rows) = grid(figure);
    let cell_w = figure.width_px as usize / cols;
    let cell_h = figure.height_px as usize / rows;
    if cell_w < 150 || cell_h < 120 {
        return Err(invalid(format!(
            "{} x {} px is too small for {rows} x {cols} panels (each needs at least 150 x 120 px)",
            figure.width_px, figure.height_px
        )));
    }
    for (i, panel) in figure.panels.iter().enumerate() {
        let name = format!("panel {} ({:?})", i + 1, panel.title);
        if panel.series.is_empty() {
            return Err(invalid(format!("{name} has no series")));
        }
        for series in &panel.series {
            if series.x.len() != series.y.len() {
                return Err(invalid(format!(
                    "{name}, series {:?}: {} x values but {} y values",
                    series.label,
                    series.x.len(),
                    series.y.len()
                )));
            }
        }
    }
    Ok(())
}

/// Columns and rows of the panel grid.
pub(crate) fn grid(figure: &Figure) -> (usize, usize) {
    let n = figure.panels.len().max(1);
    let cols = figure.columns.clamp(1, n);
    (cols, n.div_ceil(cols))
}

impl fmt::Display for Color {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&hex(self.rgb()))
    }
}
