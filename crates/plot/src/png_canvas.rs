//! The PNG drawing surface: plotters' bitmap backend with text laid out by
//! `ab_glyph`, and the PNG encoder.

use crate::font::embedded_font;
use ab_glyph::{Font as _, FontRef, PxScale, ScaleFont as _};
use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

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
pub(crate) struct PngCanvas<'a> {
    inner: BitMapBackend<'a>,
    font: &'static FontRef<'static>,
}

impl<'a> PngCanvas<'a> {
    pub(crate) fn new(rgb: &'a mut [u8], size: (u32, u32)) -> Result<Self, String> {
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
pub(crate) struct Thin(BackendColor);

impl BackendStyle for Thin {
    fn color(&self) -> BackendColor {
        self.0
    }

    fn stroke_width(&self) -> u32 {
        1
    }
}

/// Encodes 8-bit RGB pixels as PNG.
pub(crate) fn encode_png(
    rgb: &[u8],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, png::EncodingError> {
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
