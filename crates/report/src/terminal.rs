//! Plain-text summaries of run metrics for a terminal (the caller prints them).

use hexadob_sim::Metrics;
use std::fmt::Write as _;

/// `x` with about four significant digits: fixed notation for
/// 1e-3 ≤ |x| < 1e5 (and 0), scientific otherwise.
pub fn sig4(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".to_owned()
    } else if !x.is_finite() || !(1e-3..1e5).contains(&a) {
        format!("{x:.3e}")
    } else {
        // Position of the leading digit: 0 for [1, 10), -2 for [0.01, 0.1).
        let lead = a.log10().floor() as i32;
        let decimals = (3 - lead).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

/// The per-axis summary of a run: max |e|, rms e, ultimate bound (deg),
/// rms(Δ̂ − Δ) and rms Δ (rad²/s²), then steps, wall time and saturation.
pub fn summary_table(metrics: &Metrics) -> String {
    let mut out = String::new();
    // The combining hat of Δ̂ takes no column on a terminal but counts as a
    // char for padding: its column is padded one wider.
    let _ = writeln!(
        out,
        "{:<6} {:>12} {:>12} {:>14} {:>17} {:>14}",
        "axis", "max|e| [deg]", "rms e [deg]", "bound [deg]", "rms(Δ̂−Δ) [u]", "rms Δ [u]"
    );
    let names = ["phi", "theta", "psi"];
    for (name, a) in names.iter().zip(metrics.axes.as_array()) {
        let _ = writeln!(
            out,
            "{:<6} {:>12} {:>12} {:>14} {:>16} {:>14}",
            name,
            sig4(a.max_abs_err_deg),
            sig4(a.rms_err_deg),
            sig4(a.ultimate_bound_deg),
            sig4(a.dob_estimate_rms),
            sig4(a.delta_rms),
        );
    }
    let _ = writeln!(
        out,
        "bound: max |e| for t >= {} s; [u] = rad²/s² (units of u)",
        sig4(metrics.settle_time_s)
    );
    let _ = writeln!(
        out,
        "steps {}, wall time {} s, saturation {:.2} %, rotor limits {:.2} %",
        metrics.steps,
        sig4(metrics.wall_time_s),
        100.0 * metrics.saturation_fraction,
        100.0 * metrics.rotor_limit_fraction,
    );
    if metrics.near_singularity_steps > 0 {
        let _ = writeln!(
            out,
            "warning: {} steps with |theta| beyond the controller's pitch guard",
            metrics.near_singularity_steps
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig4_formats() {
        assert_eq!(sig4(0.0), "0");
        assert_eq!(sig4(1.0), "1.000");
        assert_eq!(sig4(-12.3456), "-12.35");
        assert_eq!(sig4(0.012345), "0.01235");
        assert_eq!(sig4(12345.0), "12345");
        assert_eq!(sig4(2.5e-7), "2.500e-7");
        assert_eq!(sig4(3.0e6), "3.000e6");
    }

    #[test]
    fn table_lists_three_axes_and_totals() {
        let mut m = Metrics::default();
        m.axes.theta.ultimate_bound_deg = 0.25;
        m.steps = 500;
        let t = summary_table(&m);
        let theta = t.lines().find(|l| l.starts_with("theta")).unwrap();
        assert!(theta.contains("0.2500"), "{t}");
        assert!(t.contains("steps 500"), "{t}");
    }
}
