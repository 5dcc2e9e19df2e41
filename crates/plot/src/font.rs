//! The embedded DejaVu Sans font: registered with plotters for layout and
//! SVG text, and parsed with `ab_glyph` for PNG text.

use ab_glyph::FontRef;
use plotters::style::{register_font, FontDesc, FontFamily, FontStyle};
use std::sync::OnceLock;

/// The embedded font (see `assets/DejaVuSans-LICENSE.txt`).
pub(crate) static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The embedded font, parsed once, for [`PngCanvas`]'s text.
pub(crate) fn embedded_font() -> Result<&'static FontRef<'static>, String> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
        .ok_or_else(|| "the embedded DejaVu Sans font could not be parsed".to_string())
}

/// The font family of all text. plotters uses the name both to look up the
/// registered font and as the SVG `font-family` (a CSS fallback list).
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

/// Registers the embedded font with plotters as [`FAMILY`] (and as plotters'
/// default `sans-serif`), once.
pub(crate) fn ensure_font() -> Result<(), String> {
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

pub(crate) fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), size, FontStyle::Normal)
}

/// `size`, or the smaller size at which `text` is at most `width_px` wide
/// (titles and captions shrink to fit rather than be clipped).
pub(crate) fn fitted_size(size: f64, text: &str, width_px: i32) -> Result<f64, String> {
    let (w, _) = text_size(&font(size), text)?;
    if w <= width_px || w <= 0 || width_px <= 0 {
        return Ok(size);
    }
    Ok((size * f64::from(width_px) / f64::from(w)).floor().max(1.0))
}

/// Width and height of `text` in `font`, in pixels.
pub(crate) fn text_size(font: &FontDesc<'_>, text: &str) -> Result<(i32, i32), String> {
    let (w, h) = font.box_size(text).map_err(|e| e.to_string())?;
    Ok((
        i32::try_from(w).unwrap_or(i32::MAX),
        i32::try_from(h).unwrap_or(i32::MAX),
    ))
}
