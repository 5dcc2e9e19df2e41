//! The JSON documents of a Monte Carlo campaign (issue 13): `summary.json`
//! (the counts, the failure probability with its Wilson 95 % interval, each
//! metric's quantiles with their intervals, the settings and the scenario's
//! hash) and `limit.json` of a failure-boundary search (every evaluation, the
//! bracket found or why there is none). Null stands for a value that does
//! not exist (no completed run, an interval the runs are too few for).

use crate::limit::{LimitOutcome, LimitPoint, LimitSearch, RangeEnd};
use crate::montecarlo::CampaignSummary;
use hexadob_sim::stats::{Interval, QuantileEstimate};
use serde_json::{json, Value};

fn interval(i: Option<Interval>) -> Value {
    i.map_or(Value::Null, |i| json!({ "low": i.low, "high": i.high }))
}

fn quantile(q: &QuantileEstimate) -> Value {
    json!({ "value": q.value, "interval_95": interval(q.interval_95) })
}

/// `summary.json` of a campaign (or of its shard) of the scenario called
/// `scenario_name` with the dispersed `columns`.
pub fn summary_json(
    summary: &CampaignSummary,
    scenario_name: &str,
    columns: &[String],
) -> Result<String, serde_json::Error> {
    let metrics: serde_json::Map<String, Value> = summary
        .metrics
        .iter()
        .map(|m| {
            let value = m.summary.as_ref().map_or(Value::Null, |s| {
                json!({
                    "count": s.count,
                    "p50": s.p50,
                    "p95": quantile(&s.p95),
                    "p99": quantile(&s.p99),
                    "max": s.max,
                })
            });
            (m.name.to_owned(), value)
        })
        .collect();
    let s = &summary.settings;
    let value = json!({
        "scenario": scenario_name,
        "scenario_sha256": summary.scenario_sha256,
        "hexadob_version": summary.version,
        "seed": s.seed,
        "campaign_runs": s.runs,
        "shard": { "index": s.shard.index, "count": s.shard.count },
        "dispersed": columns,
        "runs": summary.runs,
        "failures": summary.failures,
        "diverged": summary.diverged,
        "failure_probability": summary.failure_probability,
        "failure_probability_wilson_95": interval(summary.failure_wilson_95),
        "metrics": metrics,
        "vehicle_steps": summary.vehicle_steps,
        "wall_time_s": summary.wall_time_s,
        "vehicle_steps_per_s": summary.vehicle_steps_per_s,
    });
    let mut text = serde_json::to_string_pretty(&value)?;
    text.push('\n');
    Ok(text)
}

fn wilson(i: Interval) -> Value {
    json!({ "low": i.low, "high": i.high })
}

fn point(p: &LimitPoint) -> Value {
    json!({
        "x": p.x,
        "failures": p.failures,
        "runs": p.runs,
        "failure_probability": p.failure_probability,
        "failure_probability_wilson_95": wilson(p.wilson_95),
    })
}

/// Why a search stopped without a crossing, in words.
pub fn range_end(end: &RangeEnd) -> String {
    match end {
        RangeEnd::StepsSpent => "the search range or the evaluations were spent".into(),
        RangeEnd::Zero => "the value reached 0".into(),
        RangeEnd::Refused(why) => format!("the next value is refused: {why}"),
    }
}

/// `limit.json` of a failure-boundary search of the scenario called
/// `scenario_name`.
pub fn limit_json(search: &LimitSearch, scenario_name: &str) -> Result<String, serde_json::Error> {
    let s = &search.settings;
    let outcome = match &search.outcome {
        LimitOutcome::Bracketed {
            safe,
            failing,
            converged,
        } => json!({
            "found": "bracketed",
            "converged": converged,
            "safe": point(safe),
            "failing": point(failing),
        }),
        LimitOutcome::NeverFails { last, end } => json!({
            "found": "never_fails",
            "last": point(last),
            "stopped_because": range_end(end),
        }),
        LimitOutcome::AlwaysFails { last, end } => json!({
            "found": "always_fails",
            "last": point(last),
            "stopped_because": range_end(end),
        }),
    };
    let value = json!({
        "scenario": scenario_name,
        "scenario_sha256": search.scenario_sha256,
        "hexadob_version": search.version,
        "field": s.field,
        "x": search.kind.name(),
        "nominal": search.nominal,
        "nominal_x": search.nominal_x,
        "target_failure": s.target_failure,
        "runs_per_evaluation": s.runs,
        "seed": s.seed,
        "range": s.bracket.map(|(a, b)| json!([a, b])),
        "relative_tolerance": s.relative_tolerance,
        "max_evaluations": s.max_evaluations,
        "outcome": outcome,
        "evaluations": search.evaluations.iter().map(point).collect::<Vec<_>>(),
        "total_runs": search.total_runs,
        "wall_time_s": search.wall_time_s,
    });
    let mut text = serde_json::to_string_pretty(&value)?;
    text.push('\n');
    Ok(text)
}
