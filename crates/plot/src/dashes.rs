//! Dashed lines: the dash pattern of a stroke width, and the SVG
//! post-processing that turns the marker colours of dashed series into
//! `stroke-dasharray` polylines.

use crate::figure::{Color, Figure};

/// Dash and gap length in pixels for a stroke width.
pub(crate) fn dash_pattern(width: u32) -> (u32, u32) {
    (4 * width + 2, 2 * width + 3)
}

/// The stand-in colour for a dashed series in SVG: the real colour with the
/// green and blue channels nudged by an amount that encodes the width, so it
/// is unique per (colour, width), never equals a palette or chrome colour
/// (checked by a test), and still looks right if it were ever left in place.
pub(crate) fn svg_dash_marker(color: Color, width: u32) -> (u8, u8, u8) {
    let (r, g, b) = color.rgb();
    let w = (width.clamp(1, 12)) as u8;
    (r, g ^ w, b ^ 1)
}

/// Turns the marker colours of dashed series into real colours with a
/// `stroke-dasharray`, and rounds line joins of all polylines (decimated
/// data zig-zags; miter joins would spike).
pub(crate) fn finish_svg(svg: String, figure: &Figure) -> String {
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
pub(crate) fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_dash_markers_are_unique_and_distinct_from_real_colours() {
        let mut seen = Vec::new();
        let every: Vec<Color> = Color::ALL.iter().chain(&Color::LIGHT).copied().collect();
        for &c in &every {
            for w in 1..=12 {
                let m = svg_dash_marker(c, w);
                assert!(!every.iter().any(|c| c.rgb() == m), "{m:?}");
                assert!(m != (255, 255, 255) && m != (0, 0, 0));
                assert!(!seen.contains(&m), "{m:?} repeats");
                seen.push(m);
            }
        }
        assert_eq!(Color::cycle(8), Color::Red);
        assert_eq!(Color::Blue.to_string(), "#1F77B4");
    }
}
