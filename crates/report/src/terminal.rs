//! Plain-text summaries for a terminal (the caller prints them): a run's
//! metrics table, a campaign's counts, the line of a failure-boundary search.

use hexadob_sim::Metrics;
use hexadob_study::limit::{LimitOutcome, LimitPoint, LimitSearch};
use hexadob_study::montecarlo::CampaignSummary;
use hexadob_study::montecarlo_json::range_end;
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

/// A campaign's counts for a terminal: runs, failures with the failure
/// probability and its 95 % Wilson interval, divergences, wall time and
/// vehicle steps per second.
pub fn campaign_line(summary: &CampaignSummary) -> String {
    let p = summary.failure_probability.map_or("-".to_owned(), sig4);
    let wilson = summary.failure_wilson_95.map_or(String::new(), |w| {
        format!(" [{}, {}]", sig4(w.low), sig4(w.high))
    });
    format!(
        "{} runs, {} failed (p = {p}{wilson}, 95 % Wilson), {} diverged; {} s, {} vehicle steps/s",
        summary.runs,
        summary.failures,
        summary.diverged,
        sig4(summary.wall_time_s),
        sig4(summary.vehicle_steps_per_s),
    )
}

/// `x (p = p̂ [low, high])` of a point.
fn rate(p: &LimitPoint) -> String {
    format!(
        "{} (p = {} [{}, {}])",
        sig4(p.x),
        sig4(p.failure_probability),
        sig4(p.wilson_95.low),
        sig4(p.wilson_95.high)
    )
}

/// The terminal line of a failure-boundary search: the crossing found (or
/// why there is none), each end as `x (p = p̂ [low, high])`, and its cost.
pub fn limit_line(search: &LimitSearch) -> String {
    let s = &search.settings;
    let kind = search.kind.name();
    let found = match &search.outcome {
        LimitOutcome::Bracketed {
            safe,
            failing,
            converged,
        } => format!(
            "the failure rate crosses {} between {kind} {} (safe) and {} (failing), 95 % Wilson{}",
            s.target_failure,
            rate(safe),
            rate(failing),
            if *converged {
                ""
            } else {
                "; not converged: the evaluations were spent"
            }
        ),
        LimitOutcome::NeverFails { last, end } => format!(
            "no crossing of {}: below it up to {kind} {} ({})",
            s.target_failure,
            rate(last),
            range_end(end)
        ),
        LimitOutcome::AlwaysFails { last, end } => format!(
            "no crossing of {}: above it down to {kind} {} ({})",
            s.target_failure,
            rate(last),
            range_end(end)
        ),
    };
    format!(
        "{}: {found}; {} evaluations of {} runs in {} s",
        s.field,
        search.evaluations.len(),
        s.runs,
        sig4(search.wall_time_s)
    )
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

    #[test]
    fn a_campaign_line_gives_the_counts_and_the_wilson_interval() {
        use hexadob_sim::stats::Interval;
        use hexadob_study::montecarlo::{CampaignSettings, Shard};
        let summary = CampaignSummary {
            settings: CampaignSettings {
                runs: 40,
                seed: 1,
                shard: Shard::WHOLE,
            },
            runs: 40,
            failures: 2,
            diverged: 1,
            failure_probability: Some(0.05),
            failure_wilson_95: Some(Interval {
                low: 0.01384,
                high: 0.1650,
            }),
            metrics: Vec::new(),
            vehicle_steps: 8000,
            wall_time_s: 0.5,
            vehicle_steps_per_s: 16000.0,
            scenario_sha256: String::new(),
            version: "0",
        };
        assert_eq!(
            campaign_line(&summary),
            "40 runs, 2 failed (p = 0.05000 [0.01384, 0.1650], 95 % Wilson), 1 diverged; \
             0.5000 s, 16000 vehicle steps/s"
        );
        let none = CampaignSummary {
            failure_probability: None,
            failure_wilson_95: None,
            ..summary
        };
        assert!(campaign_line(&none).contains("(p = -, 95 % Wilson)"));
    }
}
