//! Paper-style line figures, written as SVG and PNG.
//!
//! A small, data-driven API: a [`Figure`] is a title and a grid of [`Panel`]s,
//! each panel a set of labelled [`Series`] (x/y vectors with a
//! [`LineStyle`]). Nothing here knows about simulations. [`write_figure`]
//! writes `<stem>.svg` and `<stem>.png` atomically; [`render_svg`] and
//! [`render_png`] render in memory.
//!
//! What the drawing does for the caller:
//! - x runs from the smallest to the largest x of the panel's data; y spans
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
//! - The legend goes to the corner of the panel that the data crosses least.
//! - Text in PNGs is rendered with the embedded DejaVu Sans, so PNGs look the
//!   same on every machine; SVGs ask for `DejaVu Sans, sans-serif` (the
//!   layout is measured with DejaVu Sans; a viewer without it substitutes
//!   its own sans-serif, usually a little narrower).
//! - Dashed lines are `stroke-dasharray` polylines in SVG and drawn dash by
//!   dash in PNG.

// A general-purpose module inside the binary crate: not every command uses
// every item (say, `render_png` or `LineStyle::with_width`), which would be
// "never used" warnings in the binary build. The unit tests use all of it, so
// the test build (clippy --all-targets) still reports code that is truly dead.
#![cfg_attr(not(test), allow(dead_code))]

use crate::atomic::write_atomic;
use ab_glyph::{Font as _, FontRef, PxScale, ScaleFont as _};
use plotters::backend::{BitMapBackend, DrawingBackend, SVGBackend};
use plotters::chart::{ChartBuilder, SeriesAnno, SeriesLabelPosition};
use plotters::coord::combinators::{IntoLogRange, LogCoord};
use plotters::coord::ranged1d::{BoldPoints, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::element::{Circle, DashedPathElement, IntoDynElement, MultiLineText, PathElement};
use plotters::series::{DashedLineSeries, LineSeries};
use plotters::style::{
    register_font, Color as _, FontDesc, FontFamily, FontStyle, RGBColor, ShapeStyle, TextStyle,
    BLACK, TRANSPARENT, WHITE,
};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use std::collections::HashSet;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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
        }
    }

    /// The panel with one more series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The panel with a logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.y_log = true;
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

/// Why a figure could not be rendered or written. Every message names the
/// output (a file path, or "SVG"/"PNG" for in-memory rendering) and, where it
/// applies, the figure, panel and series.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The figure description cannot be drawn: no panels, a panel without
    /// series, x and y of different lengths, a bad size or grid.
    #[error("{output}: figure {figure:?}: {reason}")]
    Invalid {
        /// The file (or in-memory format) that was to be produced.
        output: String,
        /// The figure's title.
        figure: String,
        /// What is wrong, naming the panel and series.
        reason: String,
    },
    /// Drawing or encoding failed (font, backend or PNG encoder).
    #[error("{output}: figure {figure:?}: drawing failed: {reason}")]
    Draw {
        /// The file (or in-memory format) that was to be produced.
        output: String,
        /// The figure's title.
        figure: String,
        /// The underlying error message.
        reason: String,
    },
    /// Writing a file failed.
    #[error("{}: cannot write: {error}", path.display())]
    Io {
        /// The file that could not be written.
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
}

/// Renders `figure` as an SVG document.
pub fn render_svg(figure: &Figure) -> Result<String, FigureError> {
    validate(figure, "SVG")?;
    svg_of(figure, "SVG")
}

/// Renders `figure` as an encoded PNG image of `width_px` × `height_px`.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, FigureError> {
    validate(figure, "PNG")?;
    png_of(figure, "PNG")
}

/// Writes `figure` to `<stem>.svg` and `<stem>.png` (the suffixes are
/// appended to `stem`, e.g. `out/fig3` → `out/fig3.svg`, `out/fig3.png`) and
/// returns the two paths, SVG first.
///
/// Both images are rendered in memory before anything is written, and each
/// file is written atomically (temporary file in the same directory, then
/// rename), so no file is ever left half-written; if writing the PNG fails,
/// the SVG written just before stays (write into a directory made with
/// `out_dir::OutputDir` for all-or-nothing output). The directory must
/// exist.
pub fn write_figure(figure: &Figure, stem: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let svg_path = with_suffix(stem, "svg");
    let png_path = with_suffix(stem, "png");
    let both = format!("{}.{{svg,png}}", stem.display());
    if stem.file_name().is_none() {
        return Err(FigureError::Invalid {
            output: both,
            figure: figure.title.clone(),
            reason: "the output path has no file name".into(),
        });
    }
    validate(figure, &both)?;
    let svg = svg_of(figure, &svg_path.display().to_string())?;
    let png = png_of(figure, &png_path.display().to_string())?;
    for (path, bytes) in [(&svg_path, svg.as_bytes()), (&png_path, png.as_slice())] {
        write_atomic(path, bytes).map_err(|error| FigureError::Io {
            path: path.clone(),
            error,
        })?;
    }
    Ok(vec![svg_path, png_path])
}

/// `stem` with `.ext` appended to its file name.
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut name = stem.file_name().unwrap_or_default().to_os_string();
    name.push(".");
    name.push(ext);
    stem.with_file_name(name)
}

// ---------------------------------------------------------------------------
// Validation

/// Smallest and largest accepted image side, in pixels.
const SIZE_LIMITS: (u32, u32) = (200, 6000);

/// Checks everything that would otherwise make drawing fail or panic.
fn validate(figure: &Figure, output: &str) -> Result<(), FigureError> {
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
fn grid(figure: &Figure) -> (usize, usize) {
    let n = figure.panels.len().max(1);
    let cols = figure.columns.clamp(1, n);
    (cols, n.div_ceil(cols))
}

// ---------------------------------------------------------------------------
// Rendering

/// The embedded font (see `assets/DejaVuSans-LICENSE.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The embedded font, parsed once, for [`PngCanvas`]'s text.
fn embedded_font() -> Result<&'static FontRef<'static>, String> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
        .ok_or_else(|| "the embedded DejaVu Sans font could not be parsed".to_string())
}

/// The font family of all text. plotters uses the name both to look up the
/// registered font and as the SVG `font-family` (a CSS fallback list).
const FAMILY: &str = "DejaVu Sans, sans-serif";

/// Registers the embedded font with plotters as [`FAMILY`] (and as plotters'
/// default `sans-serif`), once.
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        [FAMILY, "sans-serif"]
            .iter()
            .all(|name| register_font(name, FontStyle::Normal, FONT_BYTES).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err("the embedded DejaVu Sans font could not be loaded".into())
    }
}

/// Which backend a drawing goes to: they differ in how dashes are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Target {
    /// Dashed series are drawn solid in a marker colour that
    /// [`finish_svg`] turns into `stroke-dasharray`, so a dashed line is one
    /// small `<polyline>` rather than hundreds of dash elements.
    Svg,
    /// Dashed series are drawn dash by dash.
    Png,
}

fn svg_of(figure: &Figure, output: &str) -> Result<String, FigureError> {
    let draw_error = |reason: String| FigureError::Draw {
        output: output.to_string(),
        figure: figure.title.clone(),
        reason,
    };
    ensure_font().map_err(draw_error)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (figure.width_px, figure.height_px))
            .into_drawing_area();
        draw_figure(&root, figure, Target::Svg).map_err(draw_error)?;
        root.present().map_err(|e| draw_error(e.to_string()))?;
    }
    Ok(finish_svg(svg, figure))
}

fn png_of(figure: &Figure, output: &str) -> Result<Vec<u8>, FigureError> {
    let draw_error = |reason: String| FigureError::Draw {
        output: output.to_string(),
        figure: figure.title.clone(),
        reason,
    };
    ensure_font().map_err(draw_error)?;
    let (w, h) = (figure.width_px, figure.height_px);
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = PngCanvas::new(&mut rgb, (w, h))
            .map_err(draw_error)?
            .into_drawing_area();
        draw_figure(&root, figure, Target::Png).map_err(draw_error)?;
        root.present().map_err(|e| draw_error(e.to_string()))?;
    }
    encode_png(&rgb, w, h).map_err(|e| draw_error(format!("PNG encoding: {e}")))
}

/// plotters' bitmap backend with its own text rendering.
///
/// plotters 0.3.7 draws `ab_glyph` text with every glyph's bounding box put
/// at the pen position, ignoring the glyph's side bearing and rounding the
/// pen to whole pixels, which spaces letters unevenly ("awk ward", a decimal
/// point that touches the digit before it). This backend forwards all drawing
/// to [`BitMapBackend`] except text, which it lays out with the font's
/// advances, kerning and side bearings at sub-pixel positions. Text sizes
/// and anchors keep plotters' meaning (the same box that plotters reserves
/// for the text, with the baseline where the SVG backend puts it), so layout
/// is identical in SVG and PNG.
struct PngCanvas<'a> {
    inner: BitMapBackend<'a>,
    font: &'static FontRef<'static>,
}

impl<'a> PngCanvas<'a> {
    fn new(rgb: &'a mut [u8], size: (u32, u32)) -> Result<Self, String> {
        Ok(PngCanvas {
            inner: BitMapBackend::with_buffer(rgb, size),
            font: embedded_font()?,
        })
    }
}

impl<'a> DrawingBackend for PngCanvas<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let points: Vec<BackendCoord> = path.into_iter().collect();
        let width = style.stroke_width();
        if let ([a, b], 2..=3) = (points.as_slice(), width) {
            // A thin segment (the common case: series are drawn segment by
            // segment) as parallel one-pixel lines, offset across its major
            // axis: far cheaper than plotters' polygon fill.
            let (a, b) = (*a, *b);
            let steep = (b.1 - a.1).abs() > (b.0 - a.0).abs();
            let one = Thin(style.color());
            for k in 0..width as i32 {
                let d = k - (width as i32 - 1) / 2;
                let (ox, oy) = if steep { (d, 0) } else { (0, d) };
                self.inner
                    .draw_line((a.0 + ox, a.1 + oy), (b.0 + ox, b.1 + oy), &one)?;
            }
            return Ok(());
        }
        self.inner.draw_path(points, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        self.inner.estimate_text_size(text, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        // The box plotters reserves for the text (its layout uses the same).
        let ((x0, y0), (x1, y1)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (f64::from(x1 - x0), f64::from(y1 - y0));
        let left = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let top = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        // As in the SVG backend: the baseline 0.76 em below the top, with
        // an em of size / 1.24.
        let baseline = top + 0.76 * height;
        let scale = PxScale::from(style.size() as f32);
        let font = self.font.as_scaled(scale);
        let transform = style.transform();
        let (w, h) = self.get_size();
        let mut pen = left as f32;
        let mut previous = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = previous {
                pen += font.kern(p, id);
            }
            previous = Some(id);
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(pen, baseline as f32));
            pen += font.h_advance(id);
            let Some(outline) = self.font.outline_glyph(glyph) else {
                continue; // blank glyph, e.g. a space
            };
            let bounds = outline.px_bounds();
            let mut result = Ok(());
            outline.draw(|gx, gy, coverage| {
                if coverage < 1.0 / 255.0 || result.is_err() {
                    return;
                }
                // Offsets within the unrotated text, then rotated into place.
                let ox = bounds.min.x as i32 + gx as i32;
                let oy = bounds.min.y as i32 + gy as i32;
                let (dx, dy) = transform.transform(ox, oy);
                let (x, y) = (pos.0 + dx, pos.1 + dy);
                if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                    let c = BackendColor {
                        alpha: color.alpha * f64::from(coverage.min(1.0)),
                        rgb: color.rgb,
                    };
                    result = self.inner.draw_pixel((x, y), c);
                }
            });
            result?;
        }
        Ok(())
    }
}

/// A one-pixel stroke of a colour.
struct Thin(BackendColor);

impl BackendStyle for Thin {
    fn color(&self) -> BackendColor {
        self.0
    }

    fn stroke_width(&self) -> u32 {
        1
    }
}

/// Encodes 8-bit RGB pixels as PNG.
fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::with_capacity(rgb.len() / 16);
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        // One filter for every row rather than the adaptive choice among five:
        // on plots (flat colour, lines) Paeth costs about 6 % in file size and
        // saves most of the encoding time.
        encoder.set_filter(png::Filter::Paeth);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Sizes derived from the panel cell, so small and large figures both read well.
#[derive(Debug, Clone, Copy)]
struct Metrics {
    title: f64,
    caption: f64,
    label: f64,
    tick: f64,
    legend: f64,
    margin: i32,
    tick_len: i32,
}

impl Metrics {
    fn for_cell(cell_w: u32, cell_h: u32) -> Self {
        let s = (f64::from(cell_w) / 760.0)
            .min(f64::from(cell_h) / 460.0)
            .clamp(0.55, 2.5);
        let px = |size: f64| (size * s).round();
        Metrics {
            title: px(26.0),
            caption: px(21.0),
            label: px(19.0),
            tick: px(17.0),
            legend: px(17.0),
            margin: (10.0 * s).round() as i32,
            tick_len: (6.0 * s).round().max(3.0) as i32,
        }
    }
}

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), size, FontStyle::Normal)
}

/// Width and height of `text` in `font`, in pixels.
fn text_size(font: &FontDesc<'_>, text: &str) -> Result<(i32, i32), String> {
    let (w, h) = font.box_size(text).map_err(|e| e.to_string())?;
    Ok((
        i32::try_from(w).unwrap_or(i32::MAX),
        i32::try_from(h).unwrap_or(i32::MAX),
    ))
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    target: Target,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (cols, rows) = grid(figure);
    let m = Metrics::for_cell(
        figure.width_px / cols as u32,
        figure.height_px / rows as u32,
    );
    let body = if figure.title.is_empty() {
        root.clone()
    } else {
        let titled = root
            .margin(m.margin, 0, 0, 0)
            .titled(&figure.title, font(m.title))
            .map_err(|e| e.to_string())?;
        titled.margin(m.margin / 2, 0, 0, 0)
    };
    let cells = body.split_evenly((rows, cols));
    let context =
        |i: usize, e: String| format!("panel {} ({:?}): {e}", i + 1, figure.panels[i].title);
    let mut layouts = Vec::with_capacity(figure.panels.len());
    for (i, (panel, cell)) in figure.panels.iter().zip(&cells).enumerate() {
        layouts.push(layout_panel(panel, cell.dim_in_pixel(), &m).map_err(|e| context(i, e))?);
    }
    // Panels of one column share their left and right margins, so their
    // plotting areas line up.
    for c in 0..cols {
        let column = || layouts.iter().skip(c).step_by(cols);
        let y_area = column().map(|l| l.y_area).max().unwrap_or(0);
        let right = column().map(|l| l.right_margin).max().unwrap_or(0);
        for l in layouts.iter_mut().skip(c).step_by(cols) {
            l.y_area = y_area;
            l.right_margin = right;
        }
    }
    for (i, ((panel, cell), layout)) in figure.panels.iter().zip(&cells).zip(&layouts).enumerate() {
        draw_panel(cell, panel, layout, target, &m).map_err(|e| context(i, e))?;
    }
    Ok(())
}

/// Axis ranges, tick labels and label-area sizes of one panel.
#[derive(Debug, Clone, Copy)]
struct Layout {
    x: (f64, f64),
    y: (f64, f64),
    n_x: usize,
    n_y: usize,
    x_format: TickFormat,
    y_format: TickFormat,
    /// Width of the y label area (tick labels and axis label).
    y_area: i32,
    /// Height of the x label area.
    x_area: i32,
    /// Room right of the plot for the last x tick label.
    right_margin: i32,
}

fn layout_panel(
    panel: &Panel,
    (cell_w, cell_h): (u32, u32),
    m: &Metrics,
) -> Result<Layout, String> {
    let (xe, ye) = panel_extent(panel);
    let x = x_axis_range(xe);
    let n_x = (cell_w / 120).clamp(3, 10) as usize;
    let n_y = (cell_h / 60).clamp(3, 8) as usize;
    let x_ticks = RangedCoordf64::from(x.0..x.1).key_points(BoldPoints(n_x));
    let (y, y_ticks, y_format) = if panel.y_log {
        let y = log_axis_range(ye);
        let coord: LogCoord<f64> = (y.0..y.1).log_scale().into();
        (y, coord.key_points(BoldPoints(n_y)), TickFormat::Log)
    } else {
        let y = linear_axis_range(ye, 0.05);
        let ticks = RangedCoordf64::from(y.0..y.1).key_points(BoldPoints(n_y));
        let format = TickFormat::linear(&ticks);
        (y, ticks, format)
    };
    let x_format = TickFormat::linear(&x_ticks);

    // Label areas sized to the actual tick labels.
    let tick_font = font(m.tick);
    let mut y_tick_w = 0;
    for v in &y_ticks {
        y_tick_w = y_tick_w.max(text_size(&tick_font, &y_format.format(*v))?.0);
    }
    let mut x_tick_w = 0;
    for v in &x_ticks {
        x_tick_w = x_tick_w.max(text_size(&tick_font, &x_format.format(*v))?.0);
    }
    let tick_h = text_size(&tick_font, "0.9")?.1;
    let label_h = text_size(&font(m.label), "Ag")?.1;
    let gap = m.margin / 2 + 2;
    Ok(Layout {
        x,
        y,
        n_x,
        n_y,
        x_format,
        y_format,
        y_area: y_tick_w + m.tick_len + label_h + 3 * gap,
        x_area: tick_h + m.tick_len + label_h + 3 * gap,
        right_margin: m.margin.max(x_tick_w / 2 + 4),
    })
}

/// Values at or beyond this magnitude are treated like infinities.
const HUGE: f64 = 1e100;

/// Whether a point can be drawn on a panel.
fn drawable(x: f64, y: f64, y_log: bool) -> bool {
    x.is_finite() && y.is_finite() && x.abs() < HUGE && y.abs() < HUGE && (!y_log || y > 0.0)
}

/// Running minimum and maximum.
#[derive(Debug, Clone, Copy)]
struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    const EMPTY: Extent = Extent {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    fn get(self) -> Span {
        (self.lo <= self.hi).then_some((self.lo, self.hi))
    }
}

/// The smallest and largest value of some data, if there is any.
type Span = Option<(f64, f64)>;

/// The x and y extent of a panel's data, over drawable points only.
fn panel_extent(panel: &Panel) -> (Span, Span) {
    let (mut xe, mut ye) = (Extent::EMPTY, Extent::EMPTY);
    for s in &panel.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if drawable(x, y, panel.y_log) {
                xe.add(x);
                ye.add(y);
            }
        }
    }
    (xe.get(), ye.get())
}

/// A band around a constant value `c`: ±5 %, or ±1 around zero.
fn constant_band(c: f64) -> (f64, f64) {
    let d = if c == 0.0 { 1.0 } else { c.abs() * 0.05 };
    (c - d, c + d)
}

/// The x axis: exactly the data range (a band if it is a single value).
fn x_axis_range(extent: Span) -> (f64, f64) {
    match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) if is_degenerate(lo, hi) => constant_band(0.5 * (lo + hi)),
        Some(range) => range,
    }
}

/// A linear y axis: the data range plus `pad` of it on both sides.
fn linear_axis_range(extent: Span, pad: f64) -> (f64, f64) {
    match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) if is_degenerate(lo, hi) => constant_band(0.5 * (lo + hi)),
        Some((lo, hi)) => {
            let p = (hi - lo) * pad;
            (lo - p, hi + p)
        }
    }
}

/// A range too narrow to draw ticks in (relative to its magnitude).
fn is_degenerate(lo: f64, hi: f64) -> bool {
    let span = hi - lo;
    span <= lo.abs().max(hi.abs()) * 1e-12
}

/// A log y axis: whole decades around the (positive) data range, so there
/// are always decade ticks, widened by 3 % of its span in log space so data
/// on a decade boundary does not sit on the frame.
fn log_axis_range(extent: Span) -> (f64, f64) {
    let (lo, hi) = match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) => {
            let lo = lo.max(1e-300).log10().floor();
            let hi = hi.log10().ceil();
            (lo, if hi > lo { hi } else { lo + 1.0 })
        }
    };
    let pad = 0.03 * (hi - lo);
    (10f64.powf(lo - pad), 10f64.powf(hi + pad))
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    layout: &Layout,
    target: Target,
    m: &Metrics,
) -> Result<(), String> {
    let x = RangedCoordf64::from(layout.x.0..layout.x.1);
    let (y0, y1) = layout.y;
    if panel.y_log {
        let y: LogCoord<f64> = (y0..y1).log_scale().into();
        draw_panel_on(cell, panel, layout, target, m, x, y)
    } else {
        draw_panel_on(
            cell,
            panel,
            layout,
            target,
            m,
            x,
            RangedCoordf64::from(y0..y1),
        )
    }
}

fn draw_panel_on<DB, Y>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    layout: &Layout,
    target: Target,
    m: &Metrics,
    x: RangedCoordf64,
    y: Y,
) -> Result<(), String>
where
    DB: DrawingBackend,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(cell);
    builder
        .margin(m.margin)
        .margin_right(layout.right_margin)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(layout.y_area);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, font(m.caption));
    }
    let mut chart = builder
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())?;

    let x_fmt = |v: &f64| layout.x_format.format(*v);
    let y_fmt = |v: &f64| layout.y_format.format(*v);
    chart
        .configure_mesh()
        .x_labels(layout.n_x)
        .y_labels(layout.n_y)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(font(m.tick))
        .axis_desc_style(font(m.label))
        .set_all_tick_mark_size(m.tick_len)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.mix(0.75))
        .draw()
        .map_err(|e| e.to_string())?;

    // Decimate in pixel space before drawing.
    // Columns must be exactly the ones plotters draws in: buckets that
    // straddle two drawn columns turn clean vertical strokes into slanted
    // ones, which doubles the pixels (and time) for noisy data.
    let y_log = panel.y_log;
    let y_any = layout.y.1;
    let grid = PixelGrid {
        drawable: |x: f64, y: f64| drawable(x, y, y_log),
        column: |x: f64| i64::from(chart.backend_coord(&(x, y_any)).0),
        to_px: |x: f64, y: f64| chart.backend_coord(&(x, y)),
    };
    let decimated: Vec<Vec<Vec<Point>>> = panel
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, &grid))
        .collect();

    let legend_len = (m.legend * 1.8).round() as i32;
    for (series, segments) in panel.series.iter().zip(&decimated) {
        let width = series.style.width.clamp(1, 12);
        let (dash, gap) = dash_pattern(width);
        let dashed_here = series.style.dashed && target == Target::Png;
        let rgb = if series.style.dashed && target == Target::Svg {
            svg_dash_marker(series.style.color, width)
        } else {
            series.style.color.rgb()
        };
        let style = ShapeStyle {
            color: RGBColor(rgb.0, rgb.1, rgb.2).to_rgba(),
            filled: false,
            stroke_width: width,
        };
        let mut legend = (!series.label.is_empty()).then_some(series.label.as_str());
        let (lines, singles): (Vec<&Vec<Point>>, Vec<&Vec<Point>>) =
            segments.iter().partition(|segment| segment.len() > 1);
        for segment in lines {
            let points: Vec<(f64, f64)> = segment.iter().map(|p| (p.x, p.y)).collect();
            let anno = if dashed_here {
                chart.draw_series(DashedLineSeries::new(points, dash, gap, style))
            } else if target == Target::Png && width > 1 {
                // plotters rasterizes a wide polyline as one polygon, filled
                // even-odd: where decimated data zig-zags over itself the
                // line gets holes (and it is slow). Segment by segment, each
                // piece is a simple quadrilateral; round joints for wide lines.
                let joint = (width / 2).max(1);
                let pieces = points
                    .windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], style).into_dyn());
                let joints = points[1..points.len() - 1]
                    .iter()
                    .filter(|_| width >= 3)
                    .map(|p| Circle::new(*p, joint, style.filled()).into_dyn());
                chart.draw_series(pieces.chain(joints))
            } else {
                chart.draw_series(LineSeries::new(points, style))
            }
            .map_err(|e| e.to_string())?;
            if let Some(label) = legend.take() {
                add_legend(anno, label, style, dashed_here, (dash, gap), legend_len);
            }
        }
        // Points with no drawable neighbour would be invisible as lines:
        // draw them as dots (one per pixel), in the real colour.
        let mut seen = HashSet::new();
        let dot_style = ShapeStyle {
            color: {
                let (r, g, b) = series.style.color.rgb();
                RGBColor(r, g, b).to_rgba()
            },
            filled: true,
            stroke_width: 1,
        };
        let dots: Vec<Circle<(f64, f64), u32>> = singles
            .iter()
            .flat_map(|segment| segment.iter())
            .filter(|p| seen.insert(p.px))
            .map(|p| Circle::new((p.x, p.y), width.max(2), dot_style))
            .collect();
        if !dots.is_empty() || legend.is_some() {
            // Even with nothing drawable, the legend entry is kept.
            let anno = chart.draw_series(dots).map_err(|e| e.to_string())?;
            if let Some(label) = legend.take() {
                add_legend(anno, label, style, dashed_here, (dash, gap), legend_len);
            }
        }
    }

    let labels: Vec<&str> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| s.label.as_str())
        .collect();
    if labels.is_empty() {
        return Ok(());
    }
    let legend_font: TextStyle = font(m.legend).into();
    let legend_margin = (m.legend * 0.6).round() as i32;
    let legend_area = legend_len + legend_margin;
    let mut text = MultiLineText::<_, &str>::new((0, 0), &legend_font);
    for label in &labels {
        text.push_line(*label);
    }
    let (tw, th) = text.estimate_dimension().map_err(|e| e.to_string())?;
    let area = chart.plotting_area();
    let base = area.get_base_pixel();
    let (aw, ah) = area.dim_in_pixel();
    let corner = pick_legend_corner(
        (base, (aw as i32, ah as i32)),
        (tw + legend_area + 2 * legend_margin, th + 2 * legend_margin),
        &decimated,
    );
    chart
        .configure_series_labels()
        .position(corner)
        .margin(legend_margin)
        .legend_area_size(legend_area)
        .label_font(legend_font)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Sets a series' legend text and its line sample.
fn add_legend<DB: DrawingBackend>(
    anno: &mut SeriesAnno<'_, DB>,
    label: &str,
    style: ShapeStyle,
    dashed: bool,
    (dash, gap): (u32, u32),
    len: i32,
) {
    anno.label(label);
    if dashed {
        anno.legend(move |(x, y)| {
            DashedPathElement::new(vec![(x, y), (x + len, y)], dash, gap, style)
        });
    } else {
        anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style));
    }
}

/// Dash and gap length in pixels for a stroke width.
fn dash_pattern(width: u32) -> (u32, u32) {
    (4 * width + 2, 2 * width + 3)
}

/// The stand-in colour for a dashed series in SVG: the real colour with the
/// green and blue channels nudged by an amount that encodes the width, so it
/// is unique per (colour, width), never equals a palette or chrome colour
/// (checked by a test), and still looks right if it were ever left in place.
fn svg_dash_marker(color: Color, width: u32) -> (u8, u8, u8) {
    let (r, g, b) = color.rgb();
    let w = (width.clamp(1, 12)) as u8;
    (r, g ^ w, b ^ 1)
}

/// Turns the marker colours of dashed series into real colours with a
/// `stroke-dasharray`, and rounds line joins of all polylines (decimated
/// data zig-zags; miter joins would spike).
fn finish_svg(svg: String, figure: &Figure) -> String {
    let mut svg = svg.replace("<polyline ", "<polyline stroke-linejoin=\"round\" ");
    let mut done: Vec<(Color, u32)> = Vec::new();
    for series in figure.panels.iter().flat_map(|p| &p.series) {
        if !series.style.dashed {
            continue;
        }
        let width = series.style.width.clamp(1, 12);
        if done.contains(&(series.style.color, width)) {
            continue;
        }
        done.push((series.style.color, width));
        let marker = svg_dash_marker(series.style.color, width);
        let (dash, gap) = dash_pattern(width);
        svg = svg.replace(
            &format!("stroke=\"{}\"", hex(marker)),
            &format!(
                "stroke=\"{}\" stroke-dasharray=\"{dash} {gap}\"",
                hex(series.style.color.rgb())
            ),
        );
    }
    svg
}

/// `#RRGGBB` as plotters writes it.
fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

// ---------------------------------------------------------------------------
// Decimation and legend placement

/// A point kept for drawing: data coordinates and its pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    x: f64,
    y: f64,
    px: (i32, i32),
}

/// A raw data point and its index in the series.
#[derive(Debug, Clone, Copy)]
struct Sample {
    index: usize,
    x: f64,
    y: f64,
}

/// The samples of one pixel column: first, lowest, highest and last.
struct Column {
    column: i64,
    first: Sample,
    min: Sample,
    max: Sample,
    last: Sample,
}

impl Column {
    fn new(column: i64, s: Sample) -> Self {
        Column {
            column,
            first: s,
            min: s,
            max: s,
            last: s,
        }
    }

    fn add(&mut self, s: Sample) {
        if s.y < self.min.y {
            self.min = s;
        }
        if s.y > self.max.y {
            self.max = s;
        }
        self.last = s;
    }

    /// Appends the column's samples in series order, skipping repeats and
    /// samples on the same pixel as the point before.
    fn flush_into(self, out: &mut Vec<Point>, to_px: &impl Fn(f64, f64) -> (i32, i32)) {
        let mut picks = [self.first, self.min, self.max, self.last];
        picks.sort_by_key(|s| s.index);
        let mut previous = None;
        for s in picks {
            if previous == Some(s.index) {
                continue;
            }
            previous = Some(s.index);
            let px = to_px(s.x, s.y);
            if out.last().is_some_and(|q| q.px == px) {
                continue;
            }
            out.push(Point { x: s.x, y: s.y, px });
        }
    }
}

/// How [`decimate`] sees the plot.
struct PixelGrid<D, C, P> {
    /// Whether a point can be drawn at all (finite, on the axis).
    drawable: D,
    /// The pixel column of an x value (only equality matters).
    column: C,
    /// The pixel of a drawable point.
    to_px: P,
}

/// Reduces a series to what can be seen: consecutive points in the same
/// pixel column collapse to the first, lowest, highest and last of them (so
/// every peak stays), repeated pixels are dropped, and the series is split
/// into separate lines wherever a point is not drawable (NaN, infinite, off
/// a log axis). Only the kept points are mapped to pixels.
fn decimate<D, C, P>(xs: &[f64], ys: &[f64], grid: &PixelGrid<D, C, P>) -> Vec<Vec<Point>>
where
    D: Fn(f64, f64) -> bool,
    C: Fn(f64) -> i64,
    P: Fn(f64, f64) -> (i32, i32),
{
    let mut segments = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    let mut open: Option<Column> = None;
    for (index, (&x, &y)) in xs.iter().zip(ys).enumerate() {
        if !(grid.drawable)(x, y) {
            if let Some(c) = open.take() {
                c.flush_into(&mut current, &grid.to_px);
            }
            if !current.is_empty() {
                segments.push(std::mem::take(&mut current));
            }
            continue;
        }
        let sample = Sample { index, x, y };
        let column = (grid.column)(x);
        match open.as_mut() {
            Some(c) if c.column == column => c.add(sample),
            _ => {
                if let Some(c) = open.take() {
                    c.flush_into(&mut current, &grid.to_px);
                }
                open = Some(Column::new(column, sample));
            }
        }
    }
    if let Some(c) = open.take() {
        c.flush_into(&mut current, &grid.to_px);
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments
}

/// The corner for a legend box of `size` inside the plotting area `area`
/// (top-left pixel, width and height) that the fewest drawn line pieces
/// cross; ties go to upper right, upper left, lower right, lower left.
fn pick_legend_corner(
    area: ((i32, i32), (i32, i32)),
    size: (i32, i32),
    series: &[Vec<Vec<Point>>],
) -> SeriesLabelPosition {
    // plotters keeps the legend 5 px from the plotting area's edges.
    let ((ax, ay), (aw, ah)) = area;
    let (w, h) = size;
    let left = ax + 5;
    let right = ax + aw - w - 5;
    let top = ay + 5;
    let bottom = ay + ah - h - 5;
    let candidates = [
        (SeriesLabelPosition::UpperRight, right, top),
        (SeriesLabelPosition::UpperLeft, left, top),
        (SeriesLabelPosition::LowerRight, right, bottom),
        (SeriesLabelPosition::LowerLeft, left, bottom),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, x, y) in candidates {
        let rect = (x, y, x + w, y + h);
        let hits = series
            .iter()
            .flatten()
            .map(|segment| crossings(segment, rect))
            .sum::<usize>();
        if hits < best.0 {
            best = (hits, pos);
        }
    }
    best.1
}

/// How many pieces of a polyline (its segments, or its only point) touch
/// the rectangle `(x0, y0, x1, y1)`.
fn crossings(segment: &[Point], rect: (i32, i32, i32, i32)) -> usize {
    match segment {
        [] => 0,
        [p] => usize::from(segment_hits_rect(p.px, p.px, rect)),
        _ => segment
            .windows(2)
            .filter(|w| segment_hits_rect(w[0].px, w[1].px, rect))
            .count(),
    }
}

/// Whether the line from `a` to `b` touches the rectangle (Liang–Barsky).
fn segment_hits_rect(a: (i32, i32), b: (i32, i32), (x0, y0, x1, y1): (i32, i32, i32, i32)) -> bool {
    let (ax, ay) = (f64::from(a.0), f64::from(a.1));
    let (dx, dy) = (f64::from(b.0) - ax, f64::from(b.1) - ay);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, ax - f64::from(x0)),
        (dx, f64::from(x1) - ax),
        (-dy, ay - f64::from(y0)),
        (dy, f64::from(y1) - ay),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

// ---------------------------------------------------------------------------
// Tick labels

/// How the tick labels of one axis are written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// Scientific, significant down to the decimal exponent given.
    Scientific(i32),
    /// Each label on its own (log axes: 1e-4, 0.01, 100).
    Log,
}

impl TickFormat {
    /// The format for evenly spaced ticks: fixed point with as many decimals
    /// as the tick step needs, or scientific when the values are large
    /// (≥ 1e5) or small (< 1e-3).
    fn linear(ticks: &[f64]) -> Self {
        let magnitude = ticks.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() {
            step
        } else if magnitude > 0.0 {
            magnitude
        } else {
            1.0
        };
        let exp = last_digit_exponent(step);
        if magnitude >= 1e5 || (magnitude > 0.0 && magnitude < 1e-3) {
            TickFormat::Scientific(exp)
        } else {
            TickFormat::Fixed(usize::try_from(-exp).unwrap_or(0).min(12))
        }
    }

    fn format(self, v: f64) -> String {
        match self {
            TickFormat::Fixed(decimals) => clean_zero(format!("{v:.decimals$}")),
            TickFormat::Scientific(exp) => {
                if v.abs() < 10f64.powi(exp) * 1e-3 {
                    return "0".into();
                }
                let own = v.abs().log10().floor() as i32;
                let digits = usize::try_from(own - exp).unwrap_or(0).min(10);
                scientific(v, digits)
            }
            TickFormat::Log => {
                let a = v.abs();
                if (1e-3..1e5).contains(&a) {
                    let decimals = usize::try_from(-(a.log10().floor() as i32)).unwrap_or(0);
                    trim_decimals(format!("{v:.decimals$}"))
                } else {
                    scientific(v, 1)
                }
            }
        }
    }
}

/// The decimal exponent of the last significant digit of `step`
/// (0.25 → -2, 5 → 0, 2000 → 3).
fn last_digit_exponent(step: f64) -> i32 {
    let top = step.log10().floor() as i32;
    for k in 0..4 {
        let e = top - k;
        let q = step / 10f64.powi(e);
        let mut digits = q.round();
        if (q - digits).abs() <= 1e-6 * q.abs().max(1.0) {
            // 9.99999e-6 rounds to 10e-6: the digit is one place higher.
            let mut e = e;
            while digits >= 10.0 && digits % 10.0 == 0.0 {
                digits /= 10.0;
                e += 1;
            }
            return e;
        }
    }
    top - 3
}

/// `v` in scientific notation with up to `digits` mantissa decimals, trailing
/// zeros dropped: `2e-4`, `1.5e7`, `-3.25e-6`.
fn scientific(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim_decimals(mantissa.to_string())),
        None => s,
    }
}

/// Drops trailing zeros (and a trailing point) after a decimal point.
fn trim_decimals(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `-0.00` → `0.00`.
fn clean_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

impl fmt::Display for Color {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&hex(self.rgb()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    /// A figure with a solid and a dashed series and a log panel.
    fn sample_figure() -> Figure {
        let t: Vec<f64> = (0..2000).map(|i| f64::from(i) * 0.005).collect();
        let roll: Vec<f64> = t.iter().map(|t| 10.0 * (1.0 - (-t).exp())).collect();
        let reference = vec![10.0; t.len()];
        let err: Vec<f64> = t.iter().map(|t| 1e-1 * (-2.0 * t).exp() + 1e-7).collect();
        let mut figure = Figure::new(
            "Attitude <tracking> & errors",
            2,
            vec![
                Panel::new("Roll", "time [s]", "roll [deg]")
                    .with_series(Series::new(
                        "LQR+DOB",
                        t.clone(),
                        roll,
                        LineStyle::solid(Color::Red),
                    ))
                    .with_series(Series::new(
                        "reference",
                        t.clone(),
                        reference,
                        LineStyle::dashed(Color::Black),
                    )),
                Panel::new("Error", "time [s]", "|e| [rad]")
                    .log_y()
                    .with_series(Series::new("|e|", t, err, LineStyle::solid(Color::Blue))),
            ],
        );
        // Small, so the debug-build tests stay quick.
        (figure.width_px, figure.height_px) = (900, 360);
        figure
    }

    /// Checks that every tag is closed in order (a minimal XML well-formedness check).
    fn assert_well_formed(svg: &str) {
        let mut stack: Vec<String> = Vec::new();
        let mut rest = svg;
        let mut saw_root = false;
        while let Some(start) = rest.find('<') {
            let text = &rest[..start];
            assert!(!text.contains('>'), "stray '>' in text {text:?}");
            let end = rest[start..].find('>').expect("unterminated tag") + start;
            let tag = &rest[start + 1..end];
            assert_eq!(
                tag.matches('"').count() % 2,
                0,
                "unbalanced quotes in <{tag}>"
            );
            if tag.starts_with('?') || tag.starts_with('!') {
            } else if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(
                    stack.pop().as_deref(),
                    Some(name.trim()),
                    "mismatched </{name}>"
                );
            } else if !tag.ends_with('/') {
                let name = tag.split_whitespace().next().unwrap_or("").to_string();
                if stack.is_empty() {
                    assert!(!saw_root, "second root element <{name}>");
                    assert_eq!(name, "svg");
                    saw_root = true;
                }
                stack.push(name);
            }
            rest = &rest[end + 1..];
        }
        assert!(saw_root, "no <svg> root");
        assert!(stack.is_empty(), "unclosed tags {stack:?}");
        assert!(rest.trim().is_empty());
    }

    fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    fn count_pixels(rgb: &[u8], color: (u8, u8, u8)) -> usize {
        rgb.chunks_exact(3)
            .filter(|p| (p[0], p[1], p[2]) == color)
            .count()
    }

    #[test]
    fn svg_is_well_formed_with_title_legend_and_dashes() {
        let svg = render_svg(&sample_figure()).unwrap();
        assert!(svg.starts_with("<svg"));
        assert_well_formed(&svg);
        // The title is escaped, not broken.
        assert!(
            svg.contains("Attitude &lt;tracking&gt; &amp; errors"),
            "title missing"
        );
        for text in [
            "LQR+DOB",
            "reference",
            "|e|",
            "Roll",
            "time [s]",
            "roll [deg]",
        ] {
            assert!(svg.contains(&format!("{text}\n</text>")), "{text} missing");
        }
        // The dashed black series (and its legend sample) carry a dash array
        // in the real colour; no marker colour is left.
        let (dash, gap) = dash_pattern(2);
        let dashed = format!("stroke=\"#000000\" stroke-dasharray=\"{dash} {gap}\"");
        assert!(svg.matches(&dashed).count() >= 2, "dashed series missing");
        assert!(!svg.contains(&hex(svg_dash_marker(Color::Black, 2))));
        // The solid red series is not dashed.
        assert!(svg.contains("stroke=\"#D62728\""));
        assert!(!svg.contains("stroke=\"#D62728\" stroke-dasharray"));
        // Legend background: translucent white.
        assert!(svg.contains("opacity=\"0.85\" fill=\"#FFFFFF\""));
        // Log-axis labels in scientific notation.
        assert!(svg.contains("1e-7\n</text>"), "log tick labels missing");
    }

    #[test]
    fn png_has_the_size_the_series_colours_and_text() {
        let figure = sample_figure();
        let bytes = render_png(&figure).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let (w, h, rgb) = decode_png(&bytes);
        assert_eq!((w, h), (figure.width_px, figure.height_px));
        assert!(
            count_pixels(&rgb, Color::Red.rgb()) > 500,
            "red series missing"
        );
        assert!(
            count_pixels(&rgb, Color::Blue.rgb()) > 500,
            "blue series missing"
        );
        // Text: the title band (above any panel) has dark anti-aliased pixels.
        let band: usize = (0..40)
            .flat_map(|row| {
                let start = (row * w as usize) * 3;
                rgb[start..start + w as usize * 3].chunks_exact(3)
            })
            .filter(|p| p[0] < 128 && p[1] < 128 && p[2] < 128)
            .count();
        assert!(band > 200, "title text not rendered ({band} dark pixels)");
    }

    #[test]
    fn png_dashed_line_has_gaps() {
        // One horizontal dashed line: along its row, coloured and background
        // pixels alternate many times.
        let x = vec![0.0, 1.0];
        let figure = Figure {
            title: String::new(),
            panels: vec![Panel::new("", "x", "y")
                .with_series(Series::new(
                    "",
                    x.clone(),
                    vec![0.0, 0.0],
                    LineStyle::dashed(Color::Green),
                ))
                .with_series(Series::new(
                    "",
                    x,
                    vec![-1.0, 1.0],
                    LineStyle::solid(Color::Gray),
                ))],
            columns: 1,
            width_px: 600,
            height_px: 400,
        };
        let (w, _, rgb) = decode_png(&render_png(&figure).unwrap());
        let green = Color::Green.rgb();
        let best_row = rgb
            .chunks_exact(w as usize * 3)
            .max_by_key(|row| count_pixels(row, green))
            .unwrap();
        let runs = best_row
            .chunks_exact(3)
            .map(|p| (p[0], p[1], p[2]) == green)
            .collect::<Vec<_>>()
            .windows(2)
            .filter(|w| w[0] && !w[1])
            .count();
        assert!(runs >= 20, "only {runs} dashes");
    }

    #[test]
    fn isolated_points_are_drawn_as_dots() {
        let figure = Figure {
            title: String::new(),
            panels: vec![Panel::new("", "x", "y").with_series(Series::new(
                "sparse",
                vec![0.0, 1.0, 2.0, 3.0, 4.0],
                vec![1.0, f64::NAN, 2.0, f64::NAN, 1.5],
                LineStyle::solid(Color::Orange),
            ))],
            columns: 1,
            width_px: 400,
            height_px: 300,
        };
        let svg = render_svg(&figure).unwrap();
        assert_eq!(svg.matches("<circle").count(), 3);
        let (_, _, rgb) = decode_png(&render_png(&figure).unwrap());
        // Three dots plus the legend sample.
        assert!(count_pixels(&rgb, Color::Orange.rgb()) > 3 * 9);
    }

    #[test]
    fn decimation_keeps_extrema_and_shrinks_long_series() {
        let n = 30_000;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let mut ys: Vec<f64> = xs.iter().map(|x| (x * 200.0).sin()).collect();
        ys[12_345] = 7.5;
        ys[23_456] = -3.25;
        // 800 columns, 400 rows.
        let grid = PixelGrid {
            drawable: |_: f64, _: f64| true,
            column: |x: f64| (x * 800.0).floor() as i64,
            to_px: |x: f64, y: f64| ((x * 800.0) as i32, (200.0 - y * 20.0) as i32),
        };
        let segments = decimate(&xs, &ys, &grid);
        assert_eq!(segments.len(), 1);
        let kept = &segments[0];
        assert!(kept.len() <= 4 * 801, "{} points kept", kept.len());
        assert!(kept.len() >= 800);
        assert!(kept.iter().any(|p| p.y == 7.5), "max lost");
        assert!(kept.iter().any(|p| p.y == -3.25), "min lost");
        assert_eq!(kept.first().map(|p| p.x), Some(0.0));
        assert_eq!(kept.last().map(|p| p.x), xs.last().copied());
        // Order is preserved.
        assert!(kept.windows(2).all(|w| w[0].x <= w[1].x));
    }

    #[test]
    fn decimation_breaks_lines_at_undrawable_points() {
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let ys = [1.0, f64::NAN, 2.0, 3.0, f64::INFINITY, 4.0];
        let grid = PixelGrid {
            drawable: |x: f64, y: f64| drawable(x, y, false),
            column: |x: f64| (x * 100.0).floor() as i64,
            to_px: |x: f64, y: f64| ((x * 100.0) as i32, (y * 100.0) as i32),
        };
        let segments = decimate(&xs, &ys, &grid);
        let ys_kept: Vec<Vec<f64>> = segments
            .iter()
            .map(|s| s.iter().map(|p| p.y).collect())
            .collect();
        assert_eq!(ys_kept, vec![vec![1.0], vec![2.0, 3.0], vec![4.0]]);
        assert!(decimate(&[], &[], &grid).is_empty());
    }

    #[test]
    fn awkward_data_renders_without_panicking() {
        let x: Vec<f64> = (0..500).map(f64::from).collect();
        let mut with_nan: Vec<f64> = x.iter().map(|v| v.sin() * 1e-7).collect();
        with_nan[10] = f64::NAN;
        with_nan[20] = f64::INFINITY;
        with_nan[30] = f64::NEG_INFINITY;
        let panels = vec![
            Panel::new("constant", "t [s]", "c [-]").with_series(Series::new(
                "c",
                x.clone(),
                vec![3.0; 500],
                LineStyle::solid(Color::Blue),
            )),
            Panel::new("zero", "t [s]", "z [-]").with_series(Series::new(
                "z",
                x.clone(),
                vec![0.0; 500],
                LineStyle::dashed(Color::Orange),
            )),
            Panel::new("tiny with gaps", "t [s]", "v [m]").with_series(Series::new(
                "v",
                x.clone(),
                with_nan,
                LineStyle::solid(Color::Purple),
            )),
            Panel::new("all gaps, empty, single", "t [s]", "w [-]")
                .with_series(Series::new(
                    "nan",
                    x.clone(),
                    vec![f64::NAN; 500],
                    LineStyle::default(),
                ))
                .with_series(Series::new("empty", vec![], vec![], LineStyle::default()))
                .with_series(Series::new(
                    "one",
                    vec![2.0],
                    vec![1e4],
                    LineStyle::default(),
                )),
            Panel::new("log with zeros", "t [s]", "|e| [-]")
                .log_y()
                .with_series(Series::new(
                    "e",
                    x.clone(),
                    x.iter()
                        .map(|v| if *v < 100.0 { 0.0 } else { -v })
                        .collect(),
                    LineStyle::default(),
                )),
            Panel::new("huge", "t [s]", "h [-]").with_series(Series::new(
                "h",
                x.clone(),
                x.iter()
                    .map(|v| v * 1e4 + 1e200 * f64::from(u8::from(*v == 7.0)))
                    .collect(),
                LineStyle::solid(Color::Gray).with_width(0),
            )),
        ];
        let mut figure = Figure::new("awkward", 2, panels);
        (figure.width_px, figure.height_px) = (700, 900);
        let svg = render_svg(&figure).unwrap();
        assert_well_formed(&svg);
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "non-finite value leaked"
        );
        let (w, h, _) = decode_png(&render_png(&figure).unwrap());
        assert_eq!((w, h), (figure.width_px, figure.height_px));
    }

    #[test]
    fn invalid_figures_are_errors() {
        let good = sample_figure();
        let mut mismatched = good.clone();
        mismatched.panels[1].series[0].y.pop();
        let err = render_svg(&mismatched).unwrap_err();
        assert!(matches!(err, FigureError::Invalid { .. }));
        let msg = err.to_string();
        assert!(msg.contains("panel 2 (\"Error\")"), "{msg}");
        assert!(
            msg.contains("series \"|e|\": 2000 x values but 1999 y values"),
            "{msg}"
        );
        assert!(render_png(&mismatched).is_err());

        let mut no_series = good.clone();
        no_series.panels[0].series.clear();
        assert!(render_svg(&no_series)
            .unwrap_err()
            .to_string()
            .contains("panel 1 (\"Roll\") has no series"));

        let mut no_panels = good.clone();
        no_panels.panels.clear();
        assert!(render_png(&no_panels)
            .unwrap_err()
            .to_string()
            .contains("no panels"));

        let mut zero_columns = good.clone();
        zero_columns.columns = 0;
        assert!(render_svg(&zero_columns).is_err());

        let mut tiny = good.clone();
        tiny.width_px = 10;
        assert!(render_svg(&tiny)
            .unwrap_err()
            .to_string()
            .contains("width 10 px"));
        let mut cramped = good;
        cramped.width_px = 250;
        assert!(render_png(&cramped)
            .unwrap_err()
            .to_string()
            .contains("too small"));
    }

    #[test]
    fn write_figure_writes_both_files_atomically() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("fig.v2");
        let paths = write_figure(&sample_figure(), &stem).unwrap();
        assert_eq!(
            paths,
            vec![dir.path().join("fig.v2.svg"), dir.path().join("fig.v2.png")]
        );
        let svg = std::fs::read_to_string(&paths[0]).unwrap();
        assert!(svg.starts_with("<svg"));
        let png = std::fs::read(&paths[1]).unwrap();
        assert_eq!(&png[..4], b"\x89PNG");
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, vec!["fig.v2.png", "fig.v2.svg"]);

        // Invalid data: nothing is written and the message names the files.
        let mut bad = sample_figure();
        bad.panels[0].series[0].x.push(1.0);
        let err = write_figure(&bad, &dir.path().join("bad")).unwrap_err();
        assert!(err.to_string().contains("bad.{svg,png}"), "{err}");
        assert!(!dir.path().join("bad.svg").exists());

        // Missing directory: an I/O error naming the file.
        let missing = dir.path().join("missing").join("fig");
        let err = write_figure(&sample_figure(), &missing).unwrap_err();
        assert!(matches!(err, FigureError::Io { .. }));
        assert!(err.to_string().contains("missing"), "{err}");
    }

    #[test]
    fn tick_labels_are_readable() {
        let f = TickFormat::linear(&[0.0, 1e-4, 2e-4, 3e-4]);
        assert_eq!(f.format(2e-4), "2e-4");
        assert_eq!(f.format(0.0), "0");
        assert_eq!(f.format(-1e-4), "-1e-4");
        let f = TickFormat::linear(&[1.5e-7, 2e-7, 2.5e-7]);
        assert_eq!(f.format(1.5e-7), "1.5e-7");
        assert_eq!(f.format(2e-7), "2e-7");
        let f = TickFormat::linear(&[0.0, 0.5, 1.0, 1.5]);
        assert_eq!(f.format(0.5), "0.5");
        assert_eq!(f.format(1.0), "1.0");
        assert_eq!(f.format(-0.0), "0.0");
        let f = TickFormat::linear(&[0.0, 0.25, 0.5]);
        assert_eq!(f.format(0.25), "0.25");
        let f = TickFormat::linear(&[0.0, 2000.0, 4000.0, 10000.0]);
        assert_eq!(f.format(10000.0), "10000");
        let f = TickFormat::linear(&[0.0, 2e5, 4e5]);
        assert_eq!(f.format(4e5), "4e5");
        assert_eq!(f.format(0.0), "0");
        let f = TickFormat::linear(&[1.5e5, 1.75e5, 2e5]);
        assert_eq!(f.format(1.75e5), "1.75e5");
        let f = TickFormat::linear(&[0.30000000000000004, 0.4]);
        assert_eq!(f.format(0.30000000000000004), "0.3");
        let f = TickFormat::linear(&[1.00001, 1.00002]);
        assert_eq!(f.format(1.00002), "1.00002");
        assert_eq!(TickFormat::Log.format(1e-7), "1e-7");
        assert_eq!(TickFormat::Log.format(0.01), "0.01");
        assert_eq!(TickFormat::Log.format(100.0), "100");
        assert_eq!(TickFormat::Log.format(2e5), "2e5");
        assert_eq!(TickFormat::linear(&[]).format(3.0), "3");
    }

    #[test]
    fn axis_ranges() {
        assert_eq!(x_axis_range(Some((0.5, 30.0))), (0.5, 30.0));
        assert_eq!(x_axis_range(None), (0.0, 1.0));
        assert_eq!(x_axis_range(Some((2.0, 2.0))), (1.9, 2.1));
        assert_eq!(linear_axis_range(Some((0.0, 10.0)), 0.05), (-0.5, 10.5));
        assert_eq!(linear_axis_range(Some((0.0, 0.0)), 0.05), (-1.0, 1.0));
        let (lo, hi) = linear_axis_range(Some((1e-7, 1e-7)), 0.05);
        assert!(lo < 1e-7 && hi > 1e-7 && hi - lo > 9e-9);
        let (lo, hi) = log_axis_range(Some((2e-7, 3e4)));
        assert!(lo < 1e-7 && lo > 1e-8, "{lo}");
        assert!(hi > 1e5 && hi < 1e6, "{hi}");
        let (lo, hi) = log_axis_range(Some((1e-3, 1e-3)));
        assert!(lo < 1e-3 && hi > 1e-2, "{lo} {hi}");
        let (lo, hi) = log_axis_range(None);
        assert!(lo < 1.0 && hi > 10.0);
    }

    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        let p = |x: i32, y: i32| Point {
            x: 0.0,
            y: 0.0,
            px: (x, y),
        };
        let area = ((0, 0), (400, 300));
        // A line through the upper right corner only.
        let series = vec![vec![vec![p(200, 0), p(400, 100)]]];
        assert_eq!(
            pick_legend_corner(area, (100, 50), &series),
            SeriesLabelPosition::UpperLeft
        );
        // A line across the whole top.
        let series = vec![vec![vec![p(0, 20), p(400, 20)]]];
        assert_eq!(
            pick_legend_corner(area, (100, 50), &series),
            SeriesLabelPosition::LowerRight
        );
        assert_eq!(
            pick_legend_corner(area, (100, 50), &[]),
            SeriesLabelPosition::UpperRight
        );
    }

    #[test]
    fn svg_dash_markers_are_unique_and_distinct_from_real_colours() {
        let mut seen = Vec::new();
        for c in Color::ALL {
            for w in 1..=12 {
                let m = svg_dash_marker(c, w);
                assert!(!Color::ALL.iter().any(|c| c.rgb() == m), "{m:?}");
                assert!(m != (255, 255, 255) && m != (0, 0, 0));
                assert!(!seen.contains(&m), "{m:?} repeats");
                seen.push(m);
            }
        }
        assert_eq!(Color::cycle(8), Color::Red);
        assert_eq!(Color::Blue.to_string(), "#1F77B4");
    }

    #[test]
    fn large_figure_svg_stays_small() {
        let n = 30_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let panels = (0..4)
            .map(|p| {
                let mut panel = Panel::new(format!("panel {p}"), "time [s]", "angle [rad]");
                for s in 0..6 {
                    let y = t
                        .iter()
                        .enumerate()
                        .map(|(i, t)| {
                            (t * (1.0 + s as f64)).sin() + 0.05 * ((i * 7919 % 101) as f64 / 101.0)
                        })
                        .collect();
                    let style = LineStyle {
                        color: Color::cycle(s),
                        dashed: s % 3 == 2,
                        width: 2,
                    };
                    panel = panel.with_series(Series::new(format!("s{s}"), t.clone(), y, style));
                }
                panel
            })
            .collect();
        let figure = Figure::new("large", 2, panels);
        let start = Instant::now();
        let svg = render_svg(&figure).unwrap();
        let svg_time = start.elapsed();
        assert!(svg.len() < 1_000_000, "SVG is {} bytes", svg.len());
        eprintln!("large SVG: {} bytes in {svg_time:?}", svg.len());
    }
}
