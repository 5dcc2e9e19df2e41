//! Drawing a [`Figure`]: the panel grid, each panel's axes, mesh, series and
//! legend, on the SVG or the PNG backend.

use crate::axes::{drawable, linear_axis_range, log_axis_range, panel_extent, x_axis_range};
use crate::dashes::{dash_pattern, finish_svg, svg_dash_marker};
use crate::decimate::{decimate, PixelGrid, Point};
use crate::error::FigureError;
use crate::figure::{grid, validate, Figure, Panel};
use crate::font::{ensure_font, fitted_size, font, text_size};
use crate::legend::{pick_legend_corner, place_legend, LegendSpot};
use crate::png_canvas::{encode_png, PngCanvas};
use crate::ticks::TickFormat;
use plotters::backend::{DrawingBackend, SVGBackend};
use plotters::chart::{ChartBuilder, SeriesAnno};
use plotters::coord::combinators::{IntoLogRange, LogCoord};
use plotters::coord::ranged1d::{BoldPoints, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::element::{
    Circle, DashedPathElement, IntoDynElement, MultiLineText, PathElement, Rectangle, Text,
};
use plotters::series::{DashedLineSeries, LineSeries};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color as _, RGBColor, ShapeStyle, TextStyle, BLACK, TRANSPARENT, WHITE};
use std::collections::HashSet;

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

/// A figure rendered in both formats.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendered {
    /// The SVG document.
    pub svg: String,
    /// The encoded PNG image.
    pub png: Vec<u8>,
}

/// Renders `figure` as SVG and PNG for the files `<stem>.svg` and
/// `<stem>.png` that the caller will write: errors name `<stem>.{svg,png}`
/// (an invalid figure) or the one file whose drawing failed. Both images
/// are rendered before either is returned, so a caller that writes only on
/// success never leaves one of the pair behind.
pub fn render_for_files(figure: &Figure, stem: &str) -> Result<Rendered, FigureError> {
    validate(figure, &format!("{stem}.{{svg,png}}"))?;
    let svg = svg_of(figure, &format!("{stem}.svg"))?;
    let png = png_of(figure, &format!("{stem}.png"))?;
    Ok(Rendered { svg, png })
}

/// Which backend a drawing goes to: they differ in how dashes are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    /// Dashed series are drawn solid in a marker colour that
    /// [`finish_svg`] turns into `stroke-dasharray`, so a dashed line is one
    /// small `<polyline>` rather than hundreds of dash elements.
    Svg,
    /// Dashed series are drawn dash by dash.
    Png,
}

pub(crate) fn svg_of(figure: &Figure, output: &str) -> Result<String, FigureError> {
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

pub(crate) fn png_of(figure: &Figure, output: &str) -> Result<Vec<u8>, FigureError> {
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

/// Sizes derived from the panel cell, so small and large figures both read well.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metrics {
    title: f64,
    caption: f64,
    label: f64,
    tick: f64,
    legend: f64,
    margin: i32,
    tick_len: i32,
}

impl Metrics {
    pub(crate) fn for_cell(cell_w: u32, cell_h: u32) -> Self {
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

pub(crate) fn draw_figure<DB: DrawingBackend>(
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
        let room = i32::try_from(figure.width_px).unwrap_or(i32::MAX) - 2 * m.margin;
        let size = fitted_size(m.title, &figure.title, room)?;
        let titled = root
            .margin(m.margin, 0, 0, 0)
            .titled(&figure.title, font(size))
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

/// An x range that ends just short of a tick (a run of 30 s sampled up to
/// 29.99 s) widened to that tick, at either end, so the axis shows its last
/// (first) tick; "just short" is within 2 % of the span.
pub(crate) fn round_out_to_ticks((lo, hi): (f64, f64), n: usize) -> (f64, f64) {
    let ticks = RangedCoordf64::from(lo..hi).key_points(BoldPoints(n));
    let (Some(&first), Some(&last)) = (ticks.first(), ticks.last()) else {
        return (lo, hi);
    };
    if ticks.len() < 2 {
        return (lo, hi);
    }
    let step = (last - first) / (ticks.len() - 1) as f64;
    let near = 0.02 * (hi - lo);
    let new_hi = if last + step > hi && last + step - hi <= near {
        last + step
    } else {
        hi
    };
    let new_lo = if first - step < lo && lo - (first - step) <= near {
        first - step
    } else {
        lo
    };
    (new_lo, new_hi)
}

/// Axis ranges, tick labels and label-area sizes of one panel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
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
    /// Room right of the plot for the last x tick label, and for the
    /// legend when it goes outside.
    right_margin: i32,
    /// The legend goes right of the plotting area: every corner of it has
    /// data in it.
    pub(crate) legend_outside: bool,
    /// Font size of the panel's caption: the metrics' size, smaller where
    /// that would be wider than the cell.
    caption_size: f64,
}

/// Sizes of a panel's legend box.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegendBox {
    /// Width and height of the box, px.
    size: (i32, i32),
    /// Length of the line sample, px.
    sample_len: i32,
    /// Padding inside the box and between sample and text, px.
    margin: i32,
    /// Height of one entry, px.
    line_h: i32,
}

/// The legend box for the labelled series of `panel`, if any has a label.
pub(crate) fn legend_box(panel: &Panel, m: &Metrics) -> Result<Option<LegendBox>, String> {
    let labels: Vec<&str> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| s.label.as_str())
        .collect();
    if labels.is_empty() {
        return Ok(None);
    }
    let legend_font: TextStyle = font(m.legend).into();
    let margin = (m.legend * 0.6).round() as i32;
    let sample_len = (m.legend * 1.8).round() as i32;
    let mut text = MultiLineText::<_, &str>::new((0, 0), &legend_font);
    for label in &labels {
        text.push_line(*label);
    }
    let (tw, th) = text.estimate_dimension().map_err(|e| e.to_string())?;
    let n = i32::try_from(labels.len()).unwrap_or(i32::MAX).max(1);
    Ok(Some(LegendBox {
        size: (tw + sample_len + 3 * margin, th + 2 * margin),
        sample_len,
        margin,
        line_h: th / n,
    }))
}

/// Whether the legend of a panel drawn in the plotting area `area` (top-left
/// pixel, size) over the axis ranges `x`, `y` must go outside: its data
/// crosses every corner a legend box of `size` could take.
pub(crate) fn legend_needs_outside(
    panel: &Panel,
    area: ((i32, i32), (i32, i32)),
    size: (i32, i32),
    x: (f64, f64),
    y: (f64, f64),
) -> bool {
    let ((ax, ay), (aw, ah)) = area;
    if aw <= 0 || ah <= 0 {
        return false;
    }
    let (x_log, y_log) = (panel.x_log, panel.y_log);
    let scale_y = |v: f64| if y_log { v.log10() } else { v };
    let scale_x = |v: f64| if x_log { v.log10() } else { v };
    let (y0, y1) = (scale_y(y.0), scale_y(y.1));
    let (x0, x1) = (scale_x(x.0), scale_x(x.1));
    let to_px = |xv: f64, yv: f64| {
        let fx = (scale_x(xv) - x0) / (x1 - x0);
        let fy = (y1 - scale_y(yv)) / (y1 - y0);
        (
            ax + (fx * f64::from(aw)).round() as i32,
            ay + (fy * f64::from(ah)).round() as i32,
        )
    };
    let grid = PixelGrid {
        drawable: |xv: f64, yv: f64| drawable(xv, yv, x_log, y_log),
        column: |xv: f64| i64::from(to_px(xv, y.1).0),
        to_px,
    };
    let drawn: Vec<Vec<Vec<Point>>> = panel
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, &grid))
        .collect();
    matches!(place_legend(area, size, &drawn), LegendSpot::Outside)
}

pub(crate) fn layout_panel(
    panel: &Panel,
    (cell_w, cell_h): (u32, u32),
    m: &Metrics,
) -> Result<Layout, String> {
    let (xe, ye) = panel_extent(panel);
    let n_x = (cell_w / 120).clamp(3, 10) as usize;
    let n_y = (cell_h / 60).clamp(3, 8) as usize;
    let (x, x_ticks, x_format) = if panel.x_log {
        let x = log_axis_range(xe);
        let coord: LogCoord<f64> = (x.0..x.1).log_scale().into();
        (x, coord.key_points(BoldPoints(n_x)), TickFormat::Log)
    } else {
        let x = round_out_to_ticks(x_axis_range(xe), n_x);
        let ticks = RangedCoordf64::from(x.0..x.1).key_points(BoldPoints(n_x));
        let format = TickFormat::linear(&ticks);
        (x, ticks, format)
    };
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
    let y_area = y_tick_w + m.tick_len + label_h + 3 * gap;
    let x_area = tick_h + m.tick_len + label_h + 3 * gap;
    let mut right_margin = m.margin.max(x_tick_w / 2 + 4);
    let mut legend_outside = false;
    let cell_w_px = i32::try_from(cell_w).unwrap_or(i32::MAX);
    let caption_size = fitted_size(m.caption, &panel.title, cell_w_px - 2 * m.margin)?;
    if let Some(legend) = legend_box(panel, m)? {
        // The plotting area as the chart builder will lay it out.
        let caption_h = if panel.title.is_empty() {
            0
        } else {
            let h = text_size(&font(caption_size), &panel.title)?.1;
            h + 2 * (h / 2).min(5)
        };
        let (w, h) = (
            i32::try_from(cell_w).unwrap_or(i32::MAX),
            i32::try_from(cell_h).unwrap_or(i32::MAX),
        );
        let area = (
            (m.margin + y_area, m.margin + caption_h),
            (
                w - m.margin - y_area - right_margin,
                h - 2 * m.margin - caption_h - x_area,
            ),
        );
        if legend_needs_outside(panel, area, legend.size, x, y) {
            legend_outside = true;
            right_margin = right_margin.max(legend.size.0 + 2 * m.margin);
        }
    }
    Ok(Layout {
        x,
        y,
        n_x,
        n_y,
        x_format,
        y_format,
        y_area,
        x_area,
        right_margin,
        legend_outside,
        caption_size,
    })
}

pub(crate) fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    layout: &Layout,
    target: Target,
    m: &Metrics,
) -> Result<(), String> {
    let ((x0, x1), (y0, y1)) = (layout.x, layout.y);
    let log = |a: f64, b: f64| -> LogCoord<f64> { (a..b).log_scale().into() };
    let lin = |a: f64, b: f64| RangedCoordf64::from(a..b);
    match (panel.x_log, panel.y_log) {
        (false, false) => draw_panel_on(cell, panel, layout, target, m, lin(x0, x1), lin(y0, y1)),
        (false, true) => draw_panel_on(cell, panel, layout, target, m, lin(x0, x1), log(y0, y1)),
        (true, false) => draw_panel_on(cell, panel, layout, target, m, log(x0, x1), lin(y0, y1)),
        (true, true) => draw_panel_on(cell, panel, layout, target, m, log(x0, x1), log(y0, y1)),
    }
}

pub(crate) fn draw_panel_on<DB, X, Y>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    layout: &Layout,
    target: Target,
    m: &Metrics,
    x: X,
    y: Y,
) -> Result<(), String>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(cell);
    builder
        .margin(m.margin)
        .margin_right(layout.right_margin)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(layout.y_area);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, font(layout.caption_size));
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

    if let Some((from, to)) = panel.shade_x {
        let (lo, hi) = (from.max(layout.x.0), to.min(layout.x.1));
        if lo < hi {
            let (y_lo, y_hi) = layout.y;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(lo, y_lo), (hi, y_hi)],
                    BLACK.mix(0.07).filled(),
                )))
                .map_err(|e| e.to_string())?;
        }
    }

    // Decimate in pixel space before drawing.
    // Columns must be exactly the ones plotters draws in: buckets that
    // straddle two drawn columns turn clean vertical strokes into slanted
    // ones, which doubles the pixels (and time) for noisy data.
    let (x_log, y_log) = (panel.x_log, panel.y_log);
    let y_any = layout.y.1;
    let grid = PixelGrid {
        drawable: |x: f64, y: f64| drawable(x, y, x_log, y_log),
        column: |x: f64| i64::from(chart.backend_coord(&(x, y_any)).0),
        to_px: |x: f64, y: f64| chart.backend_coord(&(x, y)),
    };
    let decimated: Vec<Vec<Vec<Point>>> = panel
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, &grid))
        .collect();

    let legend_len = (m.legend * 1.8).round() as i32;
    // Legend entries, drawn by hand when the legend goes outside.
    let mut entries: Vec<(&str, ShapeStyle, bool)> = Vec::new();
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
        if let Some(label) = legend {
            entries.push((label, style, dashed_here));
        }
        if layout.legend_outside {
            legend = None;
        }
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

    let Some(legend) = legend_box(panel, m)? else {
        return Ok(());
    };
    let area = chart.plotting_area();
    let base = area.get_base_pixel();
    let (aw, ah) = area.dim_in_pixel();
    let legend_font: TextStyle = font(m.legend).into();
    // Decided again on the final plotting area: panels of a column share
    // the widest right margin, so a legend the layout kept inside may now
    // meet data, and there is room for it outside.
    let room_outside = layout.right_margin >= legend.size.0 + 2 * m.margin;
    let crossed = matches!(
        place_legend((base, (aw as i32, ah as i32)), legend.size, &decimated),
        LegendSpot::Outside
    );
    if layout.legend_outside || (crossed && room_outside) {
        let cell_base = cell.get_base_pixel();
        let x0 = base.0 - cell_base.0 + aw as i32 + m.margin;
        let y0 = base.1 - cell_base.1;
        return draw_outside_legend(cell, (x0, y0), &legend, &entries, &legend_font);
    }
    let (_, corner) = pick_legend_corner((base, (aw as i32, ah as i32)), legend.size, &decimated);
    chart
        .configure_series_labels()
        .position(corner)
        .margin(legend.margin)
        .legend_area_size(legend.sample_len + legend.margin)
        .label_font(legend_font)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Draws a legend box with its top-left corner at `(x0, y0)` of `cell`
/// (right of the plotting area): one line sample and label per entry.
pub(crate) fn draw_outside_legend<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    (x0, y0): (i32, i32),
    legend: &LegendBox,
    entries: &[(&str, ShapeStyle, bool)],
    legend_font: &TextStyle<'_>,
) -> Result<(), String> {
    let (w, h) = legend.size;
    let err = |e: plotters::drawing::DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    cell.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(err)?;
    cell.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        BLACK.mix(0.3),
    ))
    .map_err(err)?;
    let text_style = legend_font.pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (label, style, dashed)) in entries.iter().enumerate() {
        let row = i32::try_from(i).unwrap_or(i32::MAX);
        let y = y0 + legend.margin + legend.line_h * row + legend.line_h / 2;
        let xs = x0 + legend.margin;
        let xe = xs + legend.sample_len;
        if *dashed {
            let (dash, gap) = dash_pattern(style.stroke_width);
            cell.draw(&DashedPathElement::new(
                vec![(xs, y), (xe, y)],
                dash,
                gap,
                *style,
            ))
            .map_err(err)?;
        } else {
            cell.draw(&PathElement::new(vec![(xs, y), (xe, y)], *style))
                .map_err(err)?;
        }
        cell.draw(&Text::new(
            *label,
            (xe + legend.margin, y),
            text_style.clone(),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Sets a series' legend text and its line sample.
pub(crate) fn add_legend<DB: DrawingBackend>(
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
