//! Paper-style figures of one recorded run: its [`TraceBuffer`] in (every
//! recorded sample, or min/max-preserving buckets of a long run), [`Figure`]s
//! out (writing them is the caller's business, with `figure_files::write_figure`).
//! What the figures draw besides the samples (the ultimate-bound window, the
//! rotor limits, whether sensor noise calls for smoothing, the units of w)
//! is the run's [`RunContext`], read from its scenario.
//!
//! | function | shows | paper |
//! |---|---|---|
//! | [`attitude_figure`] | φ, θ, ψ (solid blue) against the reference (red dashed), deg | Figs. 5, 7, 9, ... |
//! | [`errors_figure`] | tracking errors η − r, deg; the window t ≥ `settle_time_s` shaded, bounds dashed | |
//! | [`inputs_figure`] | u_φ, u_θ, u_ψ (eq. 18), rad²/s² | Figs. 6, 8, ... |
//! | [`disturbance_figure`] | (a) Δ̂ (blue) and the true Δ of eq. 26 (grey); (b) w on its own axis | Figs. 15, 18 |
//! | [`rotors_figure`] | the six rotor speeds and ω_min, ω_max, rad/s | |
//!
//! With sensor noise, the inputs and Δ̂, Δ are drawn as a trailing moving
//! average over [`SMOOTHING_S`] (the window of the smoothed Δ̂-against-w
//! comparison) over a faint trace of the raw samples.
//!
//! [`run_figures`] gives the whole set with the file stems `simulate` uses.

use crate::trace_buffer::{Channel, TraceBuffer};
use hexadob_plot::{Color, Figure, LineStyle, Panel, Series};
use hexadob_sim::scenario::ActuatorModel;
use hexadob_sim::{Entry, Scenario};
pub use hexadob_study::claims::SMOOTHING_S;

/// Symbol and name of each axis, in the order φ, θ, ψ.
const AXES: [(&str, &str); 3] = [("φ", "roll"), ("θ", "pitch"), ("ψ", "yaw")];

/// The x axis label of every panel.
const TIME_LABEL: &str = "time [s]";

/// What a run's figures draw besides its samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunContext {
    /// Where w enters: at the input (units of u, rad²/s²) or as a torque (N·m).
    pub entry: Entry,
    /// The run has an external disturbance w (its own panels in the
    /// disturbance figure).
    pub has_w: bool,
    /// The sensors are noisy: inputs and disturbances are smoothed over
    /// [`SMOOTHING_S`], drawn over a faint raw trace.
    pub noisy: bool,
    /// Start of the ultimate-bound window, s (shaded on the error plots).
    pub settle_time_s: f64,
    /// ω_min and ω_max, rad/s, when the rotors are modelled.
    pub rotor_limits_rad_s: Option<(f64, f64)>,
    /// Bounds drawn as ±lines on the error plots (the paper's, Case 3), deg.
    pub error_bounds_deg: Option<[f64; 3]>,
}

impl RunContext {
    /// The context of a run of `scenario` (no error bounds).
    pub fn of(scenario: &Scenario) -> Self {
        let sensors = &scenario.sensors;
        let noisy = sensors
            .gyro_noise_std_rad_s
            .iter()
            .chain(&sensors.attitude_noise_std_rad)
            .any(|&v| v > 0.0);
        let a = &scenario.actuators;
        RunContext {
            entry: scenario.disturbance.entry,
            has_w: hexadob_study::vs_w::has_external_disturbance(scenario),
            noisy,
            settle_time_s: scenario.simulation.settle_time_s(),
            rotor_limits_rad_s: (a.model == ActuatorModel::Rotors)
                .then_some((a.speed_min_rad_s, a.speed_max_rad_s)),
            error_bounds_deg: None,
        }
    }

    /// The same context with `bounds` drawn on the error plots.
    pub fn with_error_bounds(self, bounds: [f64; 3]) -> Self {
        RunContext {
            error_bounds_deg: Some(bounds),
            ..self
        }
    }
}

/// `x` as short as it reads exactly: `0.2`, `5e-5`.
pub fn short(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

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

/// The trailing moving average of `y(t)` over `window_s`: each value the
/// mean of the samples in (t − window_s, t] (fewer at the start).
pub fn moving_average(t: &[f64], y: &[f64], window_s: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(y.len());
    let (mut start, mut sum) = (0usize, 0.0);
    for (i, (&ti, &yi)) in t.iter().zip(y).enumerate() {
        sum += yi;
        while start < i && t[start] <= ti - window_s {
            sum -= y[start];
            start += 1;
        }
        out.push(sum / (i + 1 - start) as f64);
    }
    out
}

/// A trace as one series, or, when `smooth`, as its moving average over
/// [`SMOOTHING_S`] in `style` drawn over the raw samples in the faint `raw`
/// colour, 1 px (raw first, so it lies underneath).
fn traces(
    samples: &TraceBuffer,
    name: &str,
    channel: Channel,
    style: LineStyle,
    raw: Color,
    smooth: bool,
) -> Vec<Series> {
    let (t, y) = samples.trace(channel);
    if !smooth {
        return vec![Series::new(name, t, y, style)];
    }
    let avg = moving_average(&t, &y, SMOOTHING_S);
    vec![
        Series::new(
            format!("{name} raw"),
            t.clone(),
            y,
            LineStyle::solid(raw).with_width(1),
        ),
        Series::new(
            format!("{name} {} s avg", short(SMOOTHING_S)),
            t,
            avg,
            style,
        ),
    ]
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

/// Tracking errors η − r per axis, in degrees, with the ultimate-bound
/// window t ≥ `settle_time_s` shaded and, if the context has them, the
/// bounds ±b drawn dashed black.
pub fn errors_figure(samples: &TraceBuffer, title: &str, ctx: &RunContext) -> Figure {
    three_axes(format!("{title}: tracking errors"), |i, sym, name| {
        let error = series(
            samples,
            "tracking error",
            Channel::Err(i),
            LineStyle::solid(Color::Blue),
        );
        let end = error.x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let start = error.x.iter().copied().fold(f64::INFINITY, f64::min);
        let mut panel = Panel::new(
            format!("{name} error"),
            TIME_LABEL,
            format!("{sym} − {sym}_ref [deg]"),
        )
        .with_series(error)
        .shaded_x(ctx.settle_time_s, f64::INFINITY);
        if let (Some(b), true) = (ctx.error_bounds_deg, start <= end) {
            let style = LineStyle::dashed(Color::Black).with_width(1);
            panel = panel
                .with_series(Series::new(
                    format!("paper's bound ±{}", short(b[i])),
                    vec![start, end],
                    vec![b[i]; 2],
                    style,
                ))
                .with_series(Series::new("", vec![start, end], vec![-b[i]; 2], style));
        }
        panel
    })
}

/// Control inputs u = u_LQR + u_dist (eq. 18) per axis, in rad²/s²
/// (smoothed over a faint raw trace when the sensors are noisy).
pub fn inputs_figure(samples: &TraceBuffer, title: &str, ctx: &RunContext) -> Figure {
    three_axes(format!("{title}: control inputs"), |i, sym, name| {
        let mut panel = Panel::new(
            format!("{name} input u_{sym}"),
            TIME_LABEL,
            format!("u_{sym} [rad²/s²]"),
        );
        panel.series = traces(
            samples,
            &format!("u_{sym}"),
            Channel::U(i),
            LineStyle::solid(Color::Blue),
            Color::LightBlue,
            ctx.noisy,
        );
        panel
    })
}

/// `y` with every point outside `lo..=hi` replaced by NaN (not drawn).
fn within(y: &[f64], (lo, hi): (f64, f64)) -> Vec<f64> {
    y.iter()
        .map(|&v| if (lo..=hi).contains(&v) { v } else { f64::NAN })
        .collect()
}

/// Share of the samples that must lie inside w's scale for Δ̂ to be drawn
/// on w's own panel (otherwise it is far off that scale, and only panel
/// (a) shows it).
pub const ON_W_SCALE_SHARE: f64 = 0.9;

/// Whether at least [`ON_W_SCALE_SHARE`] of the finite `y` lie in `lo..=hi`.
fn mostly_within(y: &[f64], (lo, hi): (f64, f64)) -> bool {
    let finite = y.iter().filter(|v| v.is_finite()).count();
    let inside = y.iter().filter(|v| (lo..=hi).contains(*v)).count();
    finite > 0 && inside as f64 >= ON_W_SCALE_SHARE * finite as f64
}

/// The scale of w's own panel: w's range widened by half its span on each
/// side (±1 around a w that is zero throughout, ±50 % around a constant).
fn w_scale_range(w: &[f64]) -> (f64, f64) {
    let lo = w
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::INFINITY, f64::min);
    let hi = w
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if lo > hi {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.5 * span
    } else if hi != 0.0 {
        0.5 * hi.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// The observer's estimate Δ̂ and the disturbances, per axis (rows).
///
/// (a) Δ̂ (blue) against the true total disturbance Δ of eq. 26 (wide
/// grey, underneath). (b), when the run has an external disturbance, w on
/// its own axis (red dashed), so it is not flattened by the spikes of Δ:
/// in the units of u when it enters at the input, with Δ̂ on the same axis
/// when at least [`ON_W_SCALE_SHARE`] of it lies inside w's scale (the
/// paper's comparison, Δ̂ ≈ w); in N·m when it enters as a torque, alone
/// (Δ̂ is in other units). With noisy sensors Δ̂
/// and Δ are smoothed over a faint raw Δ̂.
pub fn disturbance_figure(samples: &TraceBuffer, title: &str, ctx: &RunContext) -> Figure {
    let mut panels = Vec::new();
    for (i, (sym, name)) in AXES.iter().enumerate() {
        let mut a = Panel::new(
            if ctx.has_w {
                format!("(a) {name}: estimate and true Δ")
            } else {
                format!("{name} disturbance")
            },
            TIME_LABEL,
            format!("Δ_{sym} [rad²/s²]"),
        );
        let (t, delta) = samples.trace(Channel::Delta(i));
        let delta = if ctx.noisy {
            moving_average(&t, &delta, SMOOTHING_S)
        } else {
            delta
        };
        let true_delta = Series::new(
            if ctx.noisy {
                format!("true Δ {} s avg", short(SMOOTHING_S))
            } else {
                "true Δ (eq. 26)".into()
            },
            t,
            delta,
            LineStyle::solid(Color::Gray).with_width(4),
        );
        // "estimate" rather than Δ̂: figure text has no combining accents.
        let dhat = traces(
            samples,
            "estimate",
            Channel::DeltaHat(i),
            LineStyle::solid(Color::Blue),
            Color::LightBlue,
            ctx.noisy,
        );
        // The faint raw estimate lies under the smoothed Δ and estimate.
        let (raw, smoothed) = dhat.split_at(dhat.len() - 1);
        a.series.extend(raw.iter().cloned());
        a.series.push(true_delta);
        a.series.extend(smoothed.iter().cloned());
        panels.push(a);
        if !ctx.has_w {
            continue;
        }
        let w = series(
            samples,
            "external w",
            Channel::W(i),
            LineStyle::dashed(Color::Red),
        );
        let mut b = match ctx.entry {
            Entry::Input => {
                let scale = w_scale_range(&w.y);
                let mut b = Panel::new(
                    format!("(b) {name}: w on its own scale"),
                    TIME_LABEL,
                    format!("w_{sym} [rad²/s²]"),
                );
                let estimate = smoothed.last().cloned().unwrap_or_default();
                if mostly_within(&estimate.y, scale) {
                    b.series.push(Series {
                        y: within(&estimate.y, scale),
                        ..estimate
                    });
                }
                b
            }
            Entry::Torque => Panel::new(
                format!("(b) {name}: w, a torque"),
                TIME_LABEL,
                format!("w_{sym} [N·m]"),
            ),
        };
        b.series.push(w);
        panels.push(b);
    }
    let columns = if ctx.has_w { 2 } else { 1 };
    Figure::new(format!("{title}: disturbance estimate"), columns, panels)
}

/// The six rotor speeds in one panel, rad/s, with ω_min and ω_max dashed.
pub fn rotors_figure(samples: &TraceBuffer, title: &str, ctx: &RunContext) -> Figure {
    let mut panel = (0..6).fold(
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
    if let Some((lo, hi)) = ctx.rotor_limits_rad_s {
        let t = &panel.series[0].x;
        let (start, end) = (
            t.iter().copied().fold(f64::INFINITY, f64::min),
            t.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        if start <= end {
            let style = LineStyle::dashed(Color::Black).with_width(1);
            panel = panel
                .with_series(Series::new(
                    "ω_min, ω_max",
                    vec![start, end],
                    vec![lo; 2],
                    style,
                ))
                .with_series(Series::new("", vec![start, end], vec![hi; 2], style));
        }
    }
    Figure::new(format!("{title}: rotors"), 1, vec![panel])
}

/// Marks, in every panel of `figure`, the time of the run's first fault
/// (red, dashed) and of its detection (purple: when the flight code
/// learned of a failed rotor, told or by its detector), as vertical lines
/// across the panel's range of values.
pub fn mark_fault(figure: &mut Figure, fault: &hexadob_sim::metrics::FaultMetrics) {
    let marks = [
        (fault.time_s, "fault", LineStyle::dashed(Color::Red)),
        (
            fault.detected_at_s,
            "detected",
            LineStyle::solid(Color::Purple),
        ),
    ];
    for panel in &mut figure.panels {
        let (lo, hi) = panel
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .filter(|y| y.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        if lo > hi {
            continue;
        }
        for (t, label, style) in marks {
            if let Some(t) = t {
                panel.series.push(Series::new(
                    label,
                    vec![t, t],
                    vec![lo, hi],
                    style.with_width(1),
                ));
            }
        }
    }
}

/// Every figure of a run of `scenario` with its file stem: `attitude`,
/// `errors`, `inputs`, `disturbance`, and `rotors` when rotors are modelled.
pub fn run_figures(
    s: &TraceBuffer,
    rotors_modelled: bool,
    title: &str,
    scenario: &Scenario,
) -> Vec<(&'static str, Figure)> {
    let ctx = RunContext::of(scenario);
    let mut figures = vec![
        ("attitude", attitude_figure(s, title)),
        ("errors", errors_figure(s, title, &ctx)),
        ("inputs", inputs_figure(s, title, &ctx)),
        ("disturbance", disturbance_figure(s, title, &ctx)),
    ];
    if rotors_modelled {
        figures.push(("rotors", rotors_figure(s, title, &ctx)));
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
                    rotor_speed_rad_s: [2900.0; 6].into(),
                }
            })
            .collect()
    }

    fn ctx(entry: Entry) -> RunContext {
        RunContext {
            entry,
            has_w: true,
            noisy: false,
            settle_time_s: 0.25,
            rotor_limits_rad_s: Some((1000.0, 4170.0)),
            error_bounds_deg: None,
        }
    }

    #[test]
    fn figures_have_three_axis_panels_with_units_and_data() {
        let s = samples();
        let c = ctx(Entry::Input);
        for f in [
            attitude_figure(&s, "x"),
            errors_figure(&s, "x", &c),
            inputs_figure(&s, "x", &c),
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
    fn w_gets_its_own_panel_in_its_own_units() {
        let s = samples();
        let input = disturbance_figure(&s, "x", &ctx(Entry::Input));
        assert_eq!((input.columns, input.panels.len()), (2, 6));
        let a = &input.panels[0];
        assert_eq!(a.series.len(), 2, "Δ and Δ̂, no w on the Δ axis");
        assert!(a.series.iter().all(|s| !s.label.contains('w')));
        let b = &input.panels[1];
        assert_eq!(b.y_label, "w_φ [rad²/s²]");
        assert_eq!(b.series.last().unwrap().label, "external w");
        // w = 5 throughout: the scale is 5 ± 2.5, and Δ̂ = t (0..0.49) is
        // outside it everywhere: w alone.
        assert_eq!(b.series.len(), 1);
        let mostly: Vec<f64> = [5.0; 9].into_iter().chain([100.0]).collect();
        assert!(mostly_within(&mostly, (2.5, 7.5)));
        assert!(!mostly_within(&[5.0, 5.0, 100.0, 100.0], (2.5, 7.5)));
        let torque = disturbance_figure(&s, "x", &ctx(Entry::Torque));
        assert_eq!(torque.panels[1].y_label, "w_φ [N·m]");
        assert_eq!(torque.panels[1].series.len(), 1, "w alone");
        let none = disturbance_figure(
            &s,
            "x",
            &RunContext {
                has_w: false,
                ..ctx(Entry::Input)
            },
        );
        assert_eq!((none.columns, none.panels.len()), (1, 3));
    }

    #[test]
    fn noisy_runs_are_smoothed_over_a_faint_raw_trace() {
        let t = [0.0, 0.1, 0.2, 0.3, 0.4];
        let y = [1.0, 3.0, 5.0, 7.0, 9.0];
        // Window 0.2 s: (t − 0.2, t] holds two samples.
        let avg = moving_average(&t, &y, 0.2);
        assert_eq!(avg[0], 1.0);
        assert_eq!(avg[1], 2.0);
        assert!((avg[4] - 8.0).abs() < 1e-12, "{avg:?}");
        let s = samples();
        let noisy = RunContext {
            noisy: true,
            ..ctx(Entry::Input)
        };
        let f = inputs_figure(&s, "x", &noisy);
        let p = &f.panels[0];
        assert_eq!(p.series.len(), 2);
        assert_eq!(p.series[0].label, "u_φ raw");
        assert_eq!(p.series[0].style.color, Color::LightBlue);
        assert_eq!(p.series[1].label, "u_φ 0.2 s avg");
        assert_eq!(p.series[1].style.color, Color::Blue);
    }

    #[test]
    fn error_plots_shade_the_bound_window_and_draw_the_bounds() {
        let s = samples();
        let f = errors_figure(
            &s,
            "x",
            &ctx(Entry::Input).with_error_bounds([2e-4, 5e-5, 2e-6]),
        );
        let p = &f.panels[1];
        assert_eq!(p.shade_x, Some((0.25, f64::INFINITY)));
        assert_eq!(p.series.len(), 3);
        assert_eq!(p.series[1].label, "paper's bound ±5e-5");
        assert_eq!(p.series[1].y, vec![5e-5; 2]);
        assert_eq!(p.series[2].y, vec![-5e-5; 2]);
        assert_eq!(p.series[1].x, vec![0.0, 0.49]);
        assert_eq!(
            errors_figure(&s, "x", &ctx(Entry::Input)).panels[0]
                .series
                .len(),
            1
        );
    }

    #[test]
    fn rotor_plot_has_the_six_rotors_and_their_limits() {
        let s = samples();
        let r = rotors_figure(&s, "x", &ctx(Entry::Input));
        assert_eq!(r.panels[0].series.len(), 8);
        assert_eq!(r.panels[0].series[6].label, "ω_min, ω_max");
        assert_eq!(r.panels[0].series[6].y, vec![1000.0; 2]);
        assert_eq!(r.panels[0].series[7].y, vec![4170.0; 2]);
        let ideal = RunContext {
            rotor_limits_rad_s: None,
            ..ctx(Entry::Input)
        };
        assert_eq!(rotors_figure(&s, "x", &ideal).panels[0].series.len(), 6);
    }

    #[test]
    fn mark_fault_draws_the_fault_and_detection_times_across_each_panel() {
        let panel = Panel::new("p", "t", "y").with_series(Series::new(
            "y",
            vec![0.0, 1.0, 2.0],
            vec![-3.0, 5.0, 1.0],
            LineStyle::solid(Color::Blue),
        ));
        let mut figure = Figure::new("f", 1, vec![panel.clone(), panel]);
        let fault = hexadob_sim::metrics::FaultMetrics {
            time_s: Some(1.0),
            detected_at_s: Some(1.06),
            ..Default::default()
        };
        mark_fault(&mut figure, &fault);
        for p in &figure.panels {
            assert_eq!(p.series.len(), 3);
            assert_eq!(
                (p.series[1].label.as_str(), &p.series[1].x[..]),
                ("fault", &[1.0, 1.0][..])
            );
            assert_eq!(p.series[1].y, [-3.0, 5.0]);
            assert_eq!(
                (p.series[2].label.as_str(), &p.series[2].x[..]),
                ("detected", &[1.06, 1.06][..])
            );
        }
        // Never detected ("none"): only the fault is marked.
        let mut figure = Figure::new("f", 1, vec![figure.panels[0].clone()]);
        mark_fault(
            &mut figure,
            &hexadob_sim::metrics::FaultMetrics {
                time_s: Some(2.0),
                ..Default::default()
            },
        );
        assert_eq!(figure.panels[0].series.len(), 4);
    }
}
