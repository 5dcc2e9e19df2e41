//! A Monte Carlo campaign (issue 13): runs 0..N of a dispersed scenario, or
//! the shard I/N of them, in parallel, with each run's row handed to a sink in
//! run-index order and a summary with its confidence at the end.
//!
//! ## Determinism
//!
//! Run k depends on the campaign seed S and k alone
//! ([`hexadob_sim::monte_carlo`]): the runs of a chunk go to rayon's current
//! pool, and their rows are handed over in run-index order, so the rows are the
//! same bits whatever the thread count, and the rows of shards 1/N … N/N are,
//! interleaved by run index, the rows of the unsharded campaign.
//!
//! ## Memory
//!
//! Runs go in chunks of [`CHUNK_RUNS`]; a chunk's rows are handed to the sink
//! and dropped before the next chunk starts, so rows never pile up. The
//! quantiles keep no per-run value: [`CampaignRun::summarize`] selects the
//! ranks they need exactly ([`hexadob_sim::rank_select`]) in eight reads of the
//! stored rows, which the caller hands in (the CLI re-reads `runs.parquet`),
//! with at most a dozen 1 KiB histograms per metric ([`METRICS`]) whatever N.
//! The campaign's report draws its CDFs the same way
//! (`hexadob_report::campaign`), so no step of a campaign keeps a value per run.
//!
//! ## Summary
//!
//! Failure probability f/n with Wilson's 95 % interval, and per metric (over
//! the completed runs) p50, p95, p99 and max, p95 and p99 with their
//! distribution-free order-statistic 95 % intervals ([`hexadob_sim::stats`]).
//! Vehicle steps are controller steps simulated: duration × rate for a
//! completed run, the divergence time × rate for one that stopped.

use hexadob_sim::monte_carlo::{MonteCarlo, RowMetrics, RunRow};
use hexadob_sim::rank_select::summarize_streams;
use hexadob_sim::stats::{FailureCount, Interval, MetricSummary};
use hexadob_sim::{Scenario, SimError, TimeSeries};
use rayon::prelude::*;
use sha2::{Digest, Sha256};
use std::time::Instant;

/// The most runs a campaign may have.
pub const MAX_RUNS: u64 = 1_000_000;

/// Runs simulated together before their rows go to the sink.
pub const CHUNK_RUNS: usize = 256;

/// Reads one metric from a completed run's figures.
pub type MetricOf = fn(&RowMetrics) -> f64;

/// The summarised metrics, as (name, its value in a completed run's figures).
pub const METRICS: [(&str, MetricOf); 10] = [
    ("ultimate_bound_phi_deg", |m| m.ultimate_bound_deg[0]),
    ("ultimate_bound_theta_deg", |m| m.ultimate_bound_deg[1]),
    ("ultimate_bound_psi_deg", |m| m.ultimate_bound_deg[2]),
    ("rms_err_phi_deg", |m| m.rms_err_deg[0]),
    ("rms_err_theta_deg", |m| m.rms_err_deg[1]),
    ("rms_err_psi_deg", |m| m.rms_err_deg[2]),
    ("max_abs_err_phi_deg", |m| m.max_abs_err_deg[0]),
    ("max_abs_err_theta_deg", |m| m.max_abs_err_deg[1]),
    ("max_abs_err_psi_deg", |m| m.max_abs_err_deg[2]),
    ("saturation_fraction", |m| m.saturation_fraction),
];

/// Which runs of a campaign: those with `k mod count == index - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// I, 1-based.
    pub index: u64,
    /// N, the number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign, 1/1.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Checks 1 ≤ I ≤ N ≤ [`MAX_RUNS`].
    pub fn validate(&self) -> Result<(), CampaignError> {
        if self.count == 0 || self.count > MAX_RUNS {
            return Err(CampaignError::BadShard(format!(
                "the shard count must be 1 to {MAX_RUNS}, not {}",
                self.count
            )));
        }
        if self.index == 0 || self.index > self.count {
            return Err(CampaignError::BadShard(format!(
                "the shard index must be 1 to {}, not {}",
                self.count, self.index
            )));
        }
        Ok(())
    }

    /// The run indices of this shard among runs 0..runs, ascending.
    pub fn run_indices(&self, runs: u64) -> impl Iterator<Item = u64> {
        (self.index - 1..runs).step_by(self.count as usize)
    }
}

/// Why `I/N` is not a shard ([`Shard::parse`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardTextError {
    /// Not of the form `I/N`.
    #[error("expected I/N (e.g. 2/4), not {0:?}")]
    Form(String),
    /// I or N is not a whole number.
    #[error("the shard {part} {text:?} is not a whole number")]
    NotANumber {
        /// `index` or `count`.
        part: &'static str,
        /// What was given.
        text: String,
    },
    /// I or N is out of range ([`Shard::validate`]).
    #[error("{0}")]
    OutOfRange(String),
}

impl Shard {
    /// Parses and checks `I/N` (as `--shard` takes it; spaces around the numbers allowed).
    pub fn parse(text: &str) -> Result<Shard, ShardTextError> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| ShardTextError::Form(text.to_owned()))?;
        let number = |s: &str, part: &'static str| {
            s.trim()
                .parse::<u64>()
                .map_err(|_| ShardTextError::NotANumber {
                    part,
                    text: s.to_owned(),
                })
        };
        let shard = Shard {
            index: number(i, "index")?,
            count: number(n, "count")?,
        };
        shard.validate().map_err(|e| match e {
            CampaignError::BadShard(why) => ShardTextError::OutOfRange(why),
            other => ShardTextError::OutOfRange(other.to_string()),
        })?;
        Ok(shard)
    }
}

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CampaignSettings {
    /// N, the campaign's runs (all shards together), 1 to [`MAX_RUNS`].
    pub runs: u64,
    /// S.
    pub seed: u64,
    /// The shard to run.
    pub shard: Shard,
}

impl CampaignSettings {
    /// Checks the run count and the shard.
    pub fn validate(&self) -> Result<(), CampaignError> {
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(CampaignError::BadRuns {
                runs: self.runs,
                max: MAX_RUNS,
            });
        }
        self.shard.validate()
    }
}

/// Why a campaign could not run.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The run count is out of range.
    #[error("runs: {runs} is outside 1 to {max} (the limit of a campaign)")]
    BadRuns {
        /// Asked.
        runs: u64,
        /// The limit.
        max: u64,
    },
    /// The shard is out of range.
    #[error("shard: {0}")]
    BadShard(String),
    /// The scenario, its dispersions or a drawn run are invalid.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The scenario cannot be written as TOML for its hash.
    #[error("cannot encode the scenario for its hash")]
    Encode(#[source] SimError),
    /// The sink refused a row.
    #[error("run {run_index}: the row could not be stored")]
    Sink {
        /// The row's run.
        run_index: u64,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// One metric over the completed runs.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricRow {
    /// Its name (a column of the runs' table).
    pub name: &'static str,
    /// p50, p95, p99, max; `None` when no run completed.
    pub summary: Option<MetricSummary>,
}

/// What a campaign (or shard) found.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSummary {
    /// What was run.
    pub settings: CampaignSettings,
    /// Runs in this shard.
    pub runs: u64,
    /// Of them, failed by `[failure]`.
    pub failures: u64,
    /// Of them, diverged (or rejected too many samples).
    pub diverged: u64,
    /// failures / runs (`None` for an empty shard).
    pub failure_probability: Option<f64>,
    /// Wilson's 95 % interval of it.
    pub failure_wilson_95: Option<Interval>,
    /// Per metric, over the completed runs, in the order of [`METRICS`].
    pub metrics: Vec<MetricRow>,
    /// Controller steps simulated in all runs.
    pub vehicle_steps: u64,
    /// Elapsed time, s.
    pub wall_time_s: f64,
    /// vehicle_steps / wall_time_s.
    pub vehicle_steps_per_s: f64,
    /// SHA-256 (hex) of the scenario's canonical TOML.
    pub scenario_sha256: String,
    /// hexadob's version.
    pub version: &'static str,
}

/// SHA-256, in lower-case hex, of `scenario`'s canonical TOML
/// ([`Scenario::to_toml_string`]).
pub fn scenario_sha256(scenario: &Scenario) -> Result<String, CampaignError> {
    let text = scenario.to_toml_string().map_err(CampaignError::Encode)?;
    Ok(Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The summary's accumulators, fed one run at a time in run-index order: the
/// failure count, the divergences and the vehicle steps; the metrics'
/// quantiles come at [`CampaignTally::finish`] from reads of the stored rows.
/// [`run_campaign`] feeds it from the runs, a merge of shards from their
/// tables; the same rows in the same order give the same summary, bit for
/// bit.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignTally {
    duration_s: f64,
    rate_hz: f64,
    count: FailureCount,
    diverged: u64,
    steps: u64,
}

impl CampaignTally {
    /// An empty tally of a campaign of `scenario` (its duration and
    /// controller rate give a completed run's vehicle steps).
    pub fn new(scenario: &Scenario) -> Self {
        Self {
            duration_s: scenario.simulation.duration_s,
            rate_hz: scenario.controller.rate_hz,
            count: FailureCount::default(),
            diverged: 0,
            steps: 0,
        }
    }

    /// Counts one run: whether `[failure]` failed it, when it diverged (if it
    /// did).
    pub fn add(&mut self, failed: bool, diverged_at_s: Option<f64>) {
        self.count.add(failed);
        self.diverged += u64::from(diverged_at_s.is_some());
        // Controller steps simulated: to the divergence, or to the end.
        let t_s = diverged_at_s.unwrap_or(self.duration_s);
        self.steps += (t_s * self.rate_hz).round() as u64;
    }

    /// Counts one run's row.
    pub fn add_row(&mut self, row: &RunRow) {
        self.add(row.verdict.failed(), row.diverged_at_s());
    }

    /// The summary of the counted runs of `settings`, which took
    /// `wall_time_s`. `metrics` reads the counted runs again (any order),
    /// handing each completed run's figures to its visitor; it is called
    /// [`hexadob_sim::rank_select::PASSES`] times at most, and its error is
    /// the result's.
    pub fn finish<E, S>(
        self,
        settings: &CampaignSettings,
        scenario_sha256: String,
        wall_time_s: f64,
        mut metrics: S,
    ) -> Result<CampaignSummary, E>
    where
        S: FnMut(&mut dyn FnMut(&RowMetrics)) -> Result<(), E>,
    {
        let summaries = summarize_streams(METRICS.len(), |visit| {
            metrics(&mut |m| {
                for (i, (_, get)) in METRICS.iter().enumerate() {
                    visit(i, get(m));
                }
            })
        })?;
        Ok(CampaignSummary {
            settings: *settings,
            runs: self.count.runs,
            failures: self.count.failures,
            diverged: self.diverged,
            failure_probability: self.count.probability(),
            failure_wilson_95: self.count.wilson_95(),
            metrics: METRICS
                .iter()
                .zip(summaries)
                .map(|((name, _), summary)| MetricRow { name, summary })
                .collect(),
            vehicle_steps: self.steps,
            wall_time_s,
            vehicle_steps_per_s: if wall_time_s > 0.0 {
                self.steps as f64 / wall_time_s
            } else {
                0.0
            },
            scenario_sha256,
            version: env!("CARGO_PKG_VERSION"),
        })
    }
}

/// A campaign whose rows went to the sink, before its quantiles.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRun {
    tally: CampaignTally,
    settings: CampaignSettings,
    scenario_sha256: String,
    wall_time_s: f64,
}

impl CampaignRun {
    /// Its failures out of its runs.
    pub fn count(&self) -> FailureCount {
        self.tally.count
    }

    /// The summary, `metrics` reading the rows the sink stored (see
    /// [`CampaignTally::finish`]).
    pub fn summarize<E, S>(self, metrics: S) -> Result<CampaignSummary, E>
    where
        S: FnMut(&mut dyn FnMut(&RowMetrics)) -> Result<(), E>,
    {
        self.tally.finish(
            &self.settings,
            self.scenario_sha256,
            self.wall_time_s,
            metrics,
        )
    }
}

/// Runs the campaign of `scenario` (its `[[dispersion]]` and `[failure]`, with
/// `series` for its `[[disturbance.series]]`, in order) on rayon's current
/// pool, handing each row to `sink` in run-index order; the summary comes
/// from [`CampaignRun::summarize`] over the stored rows.
///
/// Errors: bad settings or dispersions before any run; a run that cannot be
/// built (the lowest such run index of its chunk); a row the sink refuses.
pub fn run_campaign<F>(
    scenario: &Scenario,
    series: &[TimeSeries],
    settings: &CampaignSettings,
    mut sink: F,
) -> Result<CampaignRun, CampaignError>
where
    F: FnMut(&RunRow) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
{
    settings.validate()?;
    let mc = MonteCarlo::new(scenario, settings.seed)?;
    let scenario_sha256 = scenario_sha256(scenario)?;
    let start = Instant::now();
    let mut tally = CampaignTally::new(mc.base());
    let mut indices = settings.shard.run_indices(settings.runs);
    let mut chunk = Vec::with_capacity(CHUNK_RUNS);
    loop {
        chunk.clear();
        chunk.extend(indices.by_ref().take(CHUNK_RUNS));
        if chunk.is_empty() {
            break;
        }
        let rows: Vec<Result<RunRow, SimError>> =
            chunk.par_iter().map(|&k| mc.simulate(k, series)).collect();
        for row in rows {
            let row = row?;
            tally.add_row(&row);
            sink(&row).map_err(|source| CampaignError::Sink {
                run_index: row.run_index,
                source,
            })?;
        }
    }
    let wall_time_s = start.elapsed().as_secs_f64();
    Ok(CampaignRun {
        tally,
        settings: *settings,
        scenario_sha256,
        wall_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_bad_ones_say_why() {
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        assert_eq!(Shard::parse(" 1 / 1 "), Ok(Shard::WHOLE));
        for (text, needle) in [
            ("2", "expected I/N (e.g. 2/4), not \"2\""),
            ("a/2", "the shard index \"a\" is not a whole number"),
            ("1/b", "the shard count \"b\" is not a whole number"),
            ("0/2", "the shard index must be 1 to 2, not 0"),
            ("3/2", "the shard index must be 1 to 2, not 3"),
            ("1/0", "the shard count must be 1 to"),
        ] {
            let e = Shard::parse(text).unwrap_err().to_string();
            assert!(e.starts_with(needle), "{text}: {e}");
        }
    }

    #[test]
    fn each_metric_reads_the_field_its_name_says() {
        let m = RowMetrics {
            ultimate_bound_deg: [1.0, 2.0, 3.0],
            rms_err_deg: [4.0, 5.0, 6.0],
            max_abs_err_deg: [7.0, 8.0, 9.0],
            saturation_fraction: 10.0,
        };
        let names: Vec<&str> = METRICS.iter().map(|(n, _)| *n).collect();
        let mut expected = Vec::new();
        for quantity in ["ultimate_bound", "rms_err", "max_abs_err"] {
            for axis in ["phi", "theta", "psi"] {
                expected.push(format!("{quantity}_{axis}_deg"));
            }
        }
        expected.push("saturation_fraction".to_owned());
        assert_eq!(names, expected);
        let values: Vec<f64> = METRICS.iter().map(|(_, get)| get(&m)).collect();
        assert_eq!(values, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]);
    }

    #[test]
    fn shards_partition_the_runs_by_index_mod_count() {
        let s = Shard { index: 2, count: 3 };
        assert_eq!(s.run_indices(8).collect::<Vec<_>>(), [1, 4, 7]);
        assert_eq!(Shard::WHOLE.run_indices(3).collect::<Vec<_>>(), [0, 1, 2]);
        assert_eq!(Shard { index: 3, count: 3 }.run_indices(2).count(), 0);
    }

    #[test]
    fn bad_shards_and_run_counts_are_refused_with_the_limit() {
        for (index, count) in [(0, 2), (3, 2), (1, 0), (1, MAX_RUNS + 1)] {
            let e = Shard { index, count }.validate().unwrap_err();
            assert!(matches!(e, CampaignError::BadShard(_)), "{index}/{count}");
        }
        assert!(Shard { index: 2, count: 2 }.validate().is_ok());
        assert!(Shard {
            index: MAX_RUNS,
            count: MAX_RUNS
        }
        .validate()
        .is_ok());
        let settings = |runs| CampaignSettings {
            runs,
            seed: 0,
            shard: Shard::WHOLE,
        };
        for runs in [0, MAX_RUNS + 1] {
            let e = settings(runs).validate().unwrap_err().to_string();
            assert!(e.contains("1000000") && e.contains("runs"), "{e}");
        }
        assert!(settings(MAX_RUNS).validate().is_ok());
        assert!(settings(1).validate().is_ok());
    }

    #[test]
    fn the_scenario_hash_is_the_sha256_of_the_canonical_toml() {
        let a = Scenario::default();
        let h = scenario_sha256(&a).unwrap();
        assert_eq!(h.len(), 64);
        let expected: String = Sha256::digest(a.to_toml_string().unwrap().as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(h, expected);
        let mut b = a.clone();
        b.simulation.duration_s = 1.0;
        assert_ne!(scenario_sha256(&b).unwrap(), h);
    }
}
