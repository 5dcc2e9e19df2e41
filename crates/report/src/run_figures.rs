//! Paper-style figures of one recorded run: its [`TraceBuffer`] in (every
//! recorded sample, or min/max-preserving buckets of a long run), [`Figure`]s
//! out (writing them is the caller's business, with `figure_files::write_figure`).
//!
//! | function | shows | paper |
//! |---|---|---|
//! | [`attitude_figure`] | φ, θ, ψ (solid blue) against the reference (red dashed), deg | Figs. 5, 7, 9, ... |
//! | [`errors_figure`] | tracking errors η − r, deg | |
//! | [`inputs_figure`] | u_φ, u_θ, u_ψ (eq. 18), rad²/s² | Figs. 6, 8, ... |
//! | [`disturbance_figure`] | Δ̂ (solid blue) against w (red dashed) and the true Δ of eq. 26 | Figs. 15, 18 |
//! | [`rotors_figure`] | the six rotor speeds, rad/s | |
//!
//! [`run_figures`] gives the whole set with the file stems `simulate` uses.

use crate::trace_buffer::{Channel, TraceBuffer};
use hexadob_plot::{Color, Figure, LineStyle, Panel, Series};
use hexadob_sim::Entry;

/// Symbol and name of each axis, in the order φ, θ, ψ.
const AXES: [(&str, &str); 3] = [("φ", "roll"), ("θ", "pitch"), ("ψ", "yaw")];

/// The x axis label of every panel.
const TIME_LABEL: &str = "time [s]";

/// A series of one trace of `samples`.
fn series(
    samples: &TraceBuffer,
    name: impl Into<String>,
    channel: Channel,
    style: LineStyle,
) -> Series {
    let (t, y) = samples.trace(channel);
    Series::new(name, t, y, style)
}

/// One panel per axis, built by `panel(axis index, symbol, name)`.
fn three_axes(title: String, mut panel: impl FnMut(usize, &str, &str) -> Panel) -> Figure {
    let panels = AXES
        .iter()
        .enumerate()
        .map(|(i, (symbol, name))| panel(i, symbol, name))
        .collect();
    Figure::new(title, 1, panels)
}

/// Attitude φ, θ, ψ (solid blue) and reference (red dashed), in degrees.
pub fn attitude_figure(samples: &TraceBuffer, title: &str) -> Figure {
    three_axes(format!("{title}: attitude"), |i, sym, name| {
        Panel::new(format!("{name} {sym}"), TIME_LABEL, format!("{sym} [deg]"))
            .with_series(series(
                samples,
                "attitude",
                Channel::Eta(i),
                LineStyle::solid(Color::Blue),
            ))
            .with_series(series(
                samples,
                "reference",
                Channel::Ref(i),
                LineStyle::dashed(Color::Red),
            ))
    })
}

/// Tracking errors η − r per axis, in degrees.
pub fn errors_figure(samples: &TraceBuffer, title: &str) -> Figure {
    three_axes(format!("{title}: tracking errors"), |i, sym, name| {
        Panel::new(
            format!("{name} error"),
            TIME_LABEL,
            format!("{sym} − {sym}_ref [deg]"),
        )
        .with_series(series(
            samples,
            "tracking error",
            Channel::Err(i),
            LineStyle::solid(Color::Blue),
        ))
    })
}

/// Control inputs u = u_LQR + u_dist (eq. 18) per axis, in rad²/s².
pub fn inputs_figure(samples: &TraceBuffer, title: &str) -> Figure {
    three_axes(format!("{title}: control inputs"), |i, sym, name| {
        Panel::new(
            format!("{name} input u_{sym}"),
            TIME_LABEL,
            format!("u_{sym} [rad²/s²]"),
        )
        .with_series(series(
            samples,
            format!("u_{sym}"),
            Channel::U(i),
            LineStyle::solid(Color::Blue),
        ))
    })
}

/// The observer's estimate Δ̂ (solid blue) against the true total
/// disturbance Δ of eq. 26 (wide grey, underneath) and, when w enters at the
/// input (same units as u), the external disturbance w (red dashed). A
/// torque-entry w is in N·m and is left out.
pub fn disturbance_figure(samples: &TraceBuffer, title: &str, entry: Entry) -> Figure {
    three_axes(format!("{title}: disturbance estimate"), |i, sym, name| {
        let mut panel = Panel::new(
            format!("{name} disturbance"),
            TIME_LABEL,
            format!("Δ_{sym} [rad²/s²]"),
        )
        .with_series(series(
            samples,
            "true Δ (eq. 26)",
            Channel::Delta(i),
            LineStyle::solid(Color::Gray).with_width(4),
        ))
        .with_series(series(
            samples,
            "estimate Δ̂",
            Channel::DeltaHat(i),
            LineStyle::solid(Color::Blue),
        ));
        if entry == Entry::Input {
            panel = panel.with_series(series(
                samples,
                "external w",
                Channel::W(i),
                LineStyle::dashed(Color::Red),
            ));
        }
        panel
    })
}

/// The six rotor speeds in one panel, rad/s.
pub fn rotors_figure(samples: &TraceBuffer, title: &str) -> Figure {
    let panel = (0..6).fold(
        Panel::new("rotor speeds", TIME_LABEL, "ω [rad/s]"),
        |panel, r| {
            panel.with_series(series(
                samples,
                format!("ω{}", r + 1),
                Channel::Rotor(r),
                LineStyle::solid(Color::cycle(r)),
            ))
        },
    );
    Figure::new(format!("{title}: rotors"), 1, vec![panel])
}

/// Every figure of a run with its file stem: `attitude`, `errors`, `inputs`,
/// `disturbance`, and `rotors` when rotors are modelled.
pub fn run_figures(
    s: &TraceBuffer,
    rotors_modelled: bool,
    title: &str,
    entry: Entry,
) -> Vec<(&'static str, Figure)> {
    let mut figures = vec![
        ("attitude", attitude_figure(s, title)),
        ("errors", errors_figure(s, title)),
        ("inputs", inputs_figure(s, title)),
        ("disturbance", disturbance_figure(s, title, entry)),
    ];
    if rotors_modelled {
        figures.push(("rotors", rotors_figure(s, title)));
    }
    figures
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_sim::Sample;

    fn samples() -> TraceBuffer {
        TraceBuffer::of(&raw_samples())
    }

    fn raw_samples() -> Vec<Sample> {
        (0..50)
            .map(|k| {
                let t = f64::from(k) * 0.01;
                Sample {
                    t_s: t,
                    eta_deg: [t, -t, 0.5],
                    ref_deg: [0.0; 3],
                    err_deg: [t, -t, 0.5],
                    u: [1.0, 2.0, 3.0],
                    delta_hat: [t; 3],
                    delta: [2.0 * t; 3],
                    w: [5.0; 3],
                    rotor_speed_rad_s: [2900.0; 6],
                }
            })
            .collect()
    }

    #[test]
    fn figures_have_three_axis_panels_with_units_and_data() {
        let s = samples();
        for f in [
            attitude_figure(&s, "x"),
            errors_figure(&s, "x"),
            inputs_figure(&s, "x"),
        ] {
            assert_eq!(f.panels.len(), 3);
            assert!(f.title.starts_with("x: "));
            for p in &f.panels {
                assert_eq!(p.x_label, TIME_LABEL);
                assert!(p.y_label.contains('['), "{}", p.y_label);
                assert!(p
                    .series
                    .iter()
                    .all(|ser| ser.x.len() == 50 && ser.y.len() == 50));
            }
        }
        let att = attitude_figure(&s, "x");
        assert_eq!(att.panels[1].series[0].y[10], -0.1);
        assert!(att.panels[0].series[1].style.dashed);
    }

    #[test]
    fn torque_entry_w_is_left_out_of_the_disturbance_figure() {
        let s = samples();
        assert_eq!(
            disturbance_figure(&s, "x", Entry::Input).panels[0]
                .series
                .len(),
            3
        );
        assert_eq!(
            disturbance_figure(&s, "x", Entry::Torque).panels[0]
                .series
                .len(),
            2
        );
        let r = rotors_figure(&s, "x");
        assert_eq!(r.panels[0].series.len(), 6);
    }
}
