//! Monte Carlo campaigns: the rows are the same bits whatever the thread count
//! or the shard layout, and the summary counts what the rows say.

use hexadob_sim::monte_carlo::RunRow;
use hexadob_sim::Scenario;
use hexadob_study::montecarlo::{run_campaign, CampaignSettings, Shard, CHUNK_RUNS, METRICS};

/// The dispersed case-3 preset, shortened to 0.2 s so a campaign is quick.
fn scenario() -> Scenario {
    let mut s = hexadob_study::presets::find("paper-case3-hover-dispersed")
        .unwrap()
        .scenario()
        .unwrap();
    s.simulation.duration_s = 0.2;
    s.simulation.settle_time_s = Some(0.1);
    s
}

fn rows(
    scenario: &Scenario,
    runs: u64,
    shard: Shard,
    threads: usize,
) -> (Vec<RunRow>, hexadob_study::montecarlo::CampaignSummary) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let settings = CampaignSettings {
        runs,
        seed: 42,
        shard,
    };
    let mut rows: Vec<RunRow> = Vec::new();
    let run = pool
        .install(|| {
            run_campaign(scenario, &[], &settings, |row| {
                rows.push(row.clone());
                Ok(())
            })
        })
        .unwrap();
    // The quantiles from reads of the stored rows, as the CLI re-reads runs.parquet.
    let summary = run
        .summarize(|visit| {
            rows.iter().filter_map(RunRow::metrics).for_each(visit);
            Ok::<(), ()>(())
        })
        .unwrap();
    (rows, summary)
}

/// Bit-for-bit equality of rows (NaN-safe: compares the f64 bits).
fn bits(rows: &[RunRow]) -> Vec<String> {
    rows.iter().map(|r| format!("{r:?}")).collect()
}

#[test]
fn rows_do_not_depend_on_threads_or_shards() {
    let s = scenario();
    // More runs than a chunk, so chunk boundaries are crossed.
    let runs = CHUNK_RUNS as u64 + 9;
    let (one, summary) = rows(&s, runs, Shard::WHOLE, 1);
    assert_eq!(one.len() as u64, runs);
    assert!(one.iter().enumerate().all(|(k, r)| r.run_index == k as u64));
    let (two, _) = rows(&s, runs, Shard::WHOLE, 2);
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(one, two);

    let (a, sa) = rows(&s, runs, Shard { index: 1, count: 2 }, 2);
    let (b, sb) = rows(&s, runs, Shard { index: 2, count: 2 }, 1);
    assert!(a.iter().all(|r| r.run_index % 2 == 0));
    assert!(b.iter().all(|r| r.run_index % 2 == 1));
    let mut merged: Vec<RunRow> = a.into_iter().chain(b).collect();
    merged.sort_by_key(|r| r.run_index);
    assert_eq!(bits(&merged), bits(&one));
    assert_eq!(sa.runs + sb.runs, runs);
    assert_eq!(sa.failures + sb.failures, summary.failures);
    // Distinct runs draw distinct values.
    assert_ne!(one[0].dispersed, one[1].dispersed);
}

#[test]
fn the_summary_counts_what_the_rows_say() {
    let mut s = scenario();
    // A bound that some runs exceed and some do not: failures are neither 0 nor all.
    let (probe, _) = rows(&s, 40, Shard::WHOLE, 2);
    let mut ub: Vec<f64> = probe
        .iter()
        .map(|r| r.metrics().unwrap().ultimate_bound_deg[0])
        .collect();
    ub.sort_by(f64::total_cmp);
    s.failure.max_ultimate_bound_deg = ub[20];
    let (rows, summary) = rows(&s, 40, Shard::WHOLE, 2);
    let failed = rows.iter().filter(|r| r.verdict.failed()).count() as u64;
    assert!(failed > 0 && failed < 40, "{failed}");
    assert_eq!(summary.runs, 40);
    assert_eq!(summary.failures, failed);
    assert_eq!(summary.diverged, 0);
    assert_eq!(summary.failure_probability, Some(failed as f64 / 40.0));
    let w = summary.failure_wilson_95.unwrap();
    assert!(w.low < failed as f64 / 40.0 && failed as f64 / 40.0 < w.high);
    // 40 runs of 0.2 s at 1 kHz.
    assert_eq!(summary.vehicle_steps, 40 * 200);
    assert!(summary.vehicle_steps_per_s > 0.0);
    assert_eq!(summary.metrics.len(), METRICS.len());
    let phi = summary.metrics[0].summary.unwrap();
    assert_eq!(summary.metrics[0].name, "ultimate_bound_phi_deg");
    assert_eq!(phi.count, 40);
    assert_eq!(phi.max, *ub.last().unwrap());
    // 40 runs are too few for a p95 interval: absent, not invented.
    assert_eq!(phi.p95.interval_95, None);
    assert_eq!(summary.version, env!("CARGO_PKG_VERSION"));
}

#[test]
fn a_sink_error_stops_the_campaign_naming_the_run() {
    let s = scenario();
    let settings = CampaignSettings {
        runs: 5,
        seed: 1,
        shard: Shard::WHOLE,
    };
    let mut seen = 0;
    let e = run_campaign(&s, &[], &settings, |row| {
        seen += 1;
        if row.run_index == 2 {
            Err("disk full".into())
        } else {
            Ok(())
        }
    })
    .unwrap_err();
    assert_eq!(seen, 3);
    assert!(e.to_string().contains("run 2"), "{e}");
    assert_eq!(
        std::error::Error::source(&e).unwrap().to_string(),
        "disk full"
    );
}

#[test]
fn each_metric_summary_is_the_statistics_of_its_column() {
    let s = scenario();
    // 100 completed runs: enough for a p95 interval (n ≥ 72), too few for p99's (n < 368).
    let (rows, summary) = rows(&s, 100, Shard::WHOLE, 2);
    for (m, (name, get)) in summary.metrics.iter().zip(METRICS) {
        assert_eq!(m.name, name);
        let column: Vec<f64> = rows.iter().map(|r| get(r.metrics().unwrap())).collect();
        let expected = hexadob_sim::stats::summarize(&column).unwrap();
        assert_eq!(m.summary.unwrap(), expected, "{name}");
    }
    let ub = summary.metrics[0].summary.unwrap();
    let i = ub.p95.interval_95.unwrap();
    assert!(i.low <= ub.p95.value && ub.p95.value <= i.high);
    assert_eq!(ub.p99.interval_95, None);
    assert!(ub.p50 < ub.p95.value && ub.p95.value <= ub.max);
}
