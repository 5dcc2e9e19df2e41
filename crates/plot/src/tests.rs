//! Rendering tests over the whole pipeline: SVG structure, PNG pixels,
//! dashes, dots, awkward data and invalid descriptions.

use crate::dashes::{dash_pattern, hex, svg_dash_marker};
use crate::*;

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
    let svg = render_svg(&figure).unwrap();
    assert!(svg.len() < 1_000_000, "SVG is {} bytes", svg.len());
}

#[test]
fn legend_goes_outside_a_noise_band_and_stays_inside_a_clean_line() {
    use crate::render::{layout_panel, Metrics};
    let t: Vec<f64> = (0..3000).map(|i| f64::from(i) * 0.01).collect();
    // A band that fills the plot from top to bottom at every x.
    let noise: Vec<f64> = (0..3000)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let noisy = Panel::new("noisy", "time [s]", "u [1]").with_series(Series::new(
        "raw",
        t.clone(),
        noise,
        LineStyle::solid(Color::Blue),
    ));
    let clean: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
    let decaying = Panel::new("clean", "time [s]", "e [1]").with_series(Series::new(
        "error",
        t.clone(),
        clean,
        LineStyle::solid(Color::Blue),
    ));
    crate::font::ensure_font().unwrap();
    let m = Metrics::for_cell(800, 420);
    assert!(layout_panel(&noisy, (800, 420), &m).unwrap().legend_outside);
    assert!(
        !layout_panel(&decaying, (800, 420), &m)
            .unwrap()
            .legend_outside
    );
    // Outside, the legend text sits right of every data point's pixel.
    let mut figure = Figure::new("", 1, vec![noisy]);
    (figure.width_px, figure.height_px) = (800, 420);
    let svg = render_svg(&figure).unwrap();
    let at = svg.find(">\nraw\n<").expect("legend text drawn");
    let tag_start = svg[..at].rfind("<text").unwrap();
    let tag = &svg[tag_start..at];
    let x: f64 = tag
        .split("x=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no x in {tag}"));
    let rightmost_line_x = svg
        .match_indices("<polyline")
        .filter_map(|(i, _)| {
            let rest = &svg[i..];
            let pts = rest.split("points=\"").nth(1)?.split('"').next()?;
            pts.split_whitespace()
                .filter_map(|p| p.split(',').next()?.parse::<f64>().ok())
                .reduce(f64::max)
        })
        .fold(0.0, f64::max);
    assert!(rightmost_line_x > 0.0);
    assert!(
        x > rightmost_line_x,
        "legend text at x = {x}, data up to {rightmost_line_x}"
    );
}

#[test]
fn shaded_interval_is_drawn_behind_the_data_only_where_asked() {
    let t: Vec<f64> = (0..=100).map(f64::from).collect();
    let y: Vec<f64> = t.iter().map(|t| t * 0.5).collect();
    let panel = Panel::new("", "time [s]", "e [deg]").with_series(Series::new(
        "",
        t.clone(),
        y,
        LineStyle::solid(Color::Blue),
    ));
    let mut plain = Figure::new("", 1, vec![panel.clone()]);
    (plain.width_px, plain.height_px) = (400, 300);
    let mut shaded = plain.clone();
    shaded.panels[0] = panel.shaded_x(50.0, 1e9);
    let svg = render_svg(&shaded).unwrap();
    assert!(
        svg.contains("fill-opacity=\"0.07\"") || svg.contains("opacity=\"0.07\""),
        "{svg:.2000}"
    );
    // The shading is light grey where no line is: count such pixels.
    let (_, _, rgb_plain) = decode_png(&render_png(&plain).unwrap());
    let (_, _, rgb_shaded) = decode_png(&render_png(&shaded).unwrap());
    let grey = |rgb: &[u8]| {
        rgb.chunks(3)
            .filter(|p| p[0] == p[1] && p[1] == p[2] && (225..=245).contains(&p[0]))
            .count()
    };
    // About half the plot (x ≥ 50 of 0..100) turns grey.
    assert!(
        grey(&rgb_shaded) > grey(&rgb_plain) + 10_000,
        "{} vs {}",
        grey(&rgb_shaded),
        grey(&rgb_plain)
    );
    // An interval outside the x axis draws nothing.
    shaded.panels[0].shade_x = Some((200.0, 300.0));
    assert_eq!(render_png(&shaded).unwrap(), render_png(&plain).unwrap());
}

#[test]
fn time_axes_end_on_their_last_tick() {
    use crate::render::round_out_to_ticks;
    // 30 s at 1 kHz, last sample at 29.999 s: the axis runs to 30.
    assert_eq!(round_out_to_ticks((0.0, 29.999), 6), (0.0, 30.0));
    // Far from a tick, the range stays the data's.
    assert_eq!(round_out_to_ticks((0.0, 27.0), 6), (0.0, 27.0));
    // Exactly on a tick: unchanged.
    assert_eq!(round_out_to_ticks((0.0, 30.0), 6), (0.0, 30.0));
    assert_eq!(round_out_to_ticks((0.001, 10.0), 6), (0.0, 10.0));
}

#[test]
fn log_x_axis_has_decade_ticks_and_skips_non_positive_x() {
    // |G(jω)| of eq. 29 with g = 1 from 10⁻² to 10² rad/s, in dB, plus points
    // at ω = 0 and ω < 0 that a log axis cannot place.
    let mut omega: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-2.0 + 0.05 * f64::from(i)))
        .collect();
    omega.extend([0.0, -1.0]);
    let db: Vec<f64> = omega
        .iter()
        .map(|w| -10.0 * (1.0 + w * w).log10() * 2.0)
        .collect();
    let panel = Panel::new("|G|", "ω [rad/s]", "|G| [dB]")
        .log_x()
        .with_series(Series::new(
            "G",
            omega.clone(),
            db.clone(),
            LineStyle::solid(Color::Blue),
        ));
    let figure = Figure::new("Bode", 1, vec![panel.clone()]);
    let svg = render_svg(&figure).unwrap();
    assert_well_formed(&svg);
    for tick in ["0.01", "0.1", "1", "10", "100"] {
        assert!(
            svg.contains(&format!("{tick}\n</text>")),
            "tick {tick} missing"
        );
    }
    // The same panel on a linear x axis has no decade ticks below 1 but 0.
    let linear = Figure::new(
        "Bode",
        1,
        vec![Panel {
            x_log: false,
            ..panel
        }],
    );
    let lin_svg = render_svg(&linear).unwrap();
    assert!(!lin_svg.contains("0.01\n</text>"));
    // The PNG renders too, and the log axis spans whole decades of the positive x.
    assert!(!render_png(&figure).unwrap().is_empty());
    let (xe, _) = crate::axes::panel_extent(&figure.panels[0]);
    assert_eq!(xe.map(|(lo, _)| lo), Some(0.01));
}

#[test]
fn long_titles_and_captions_shrink_to_fit_instead_of_being_clipped() {
    use crate::font::{fitted_size, font, text_size};
    let long = "Tuned design, as Fig. 18: Case 3, aggressive mission: disturbance estimate Δ̂ against the true Δ and the external w, per axis, with the 0.2 s moving averages";
    let size = fitted_size(26.0, long, 780).unwrap();
    assert!(size < 26.0);
    assert!(text_size(&font(size), long).unwrap().0 <= 780);
    // A short one keeps its size.
    assert_eq!(fitted_size(26.0, "Fig. 5", 780).unwrap(), 26.0);
    // Drawn: the long caption of a narrow two-column figure fits its cell in
    // the PNG (no text pixel in the last column of the left cell's margin).
    let panel = |title: &str| {
        Panel::new(title, "t [s]", "x").with_series(Series::new(
            "",
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            LineStyle::solid(Color::Blue),
        ))
    };
    let fig = Figure::new(long, 2, vec![panel(long), panel("short")]);
    let svg = render_svg(&fig).unwrap();
    assert_well_formed(&svg);
    let png = render_png(&fig).unwrap();
    let (w, _, rgb) = decode_png(&png);
    assert_eq!(w, 1600);
    // The title row: nothing dark in the first and last 2 px columns.
    let dark_at_edge = (0..60).any(|y| {
        [0usize, 1, 1598, 1599].iter().any(|&x| {
            let i = 3 * (y * 1600 + x);
            rgb[i] < 128 && rgb[i + 1] < 128 && rgb[i + 2] < 128
        })
    });
    assert!(!dark_at_edge, "title reaches the image edge");
}
