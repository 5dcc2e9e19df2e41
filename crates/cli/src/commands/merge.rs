//! `hexadob merge DIR... --out DIR [--force]`: the shard folders of one
//! Monte Carlo campaign (`hexadob montecarlo --shard I/N`, I = 1 … N) merged
//! into the folder the unsharded campaign writes (issue 13).
//!
//! The shards must be of one campaign: the same scenario (its SHA-256), seed,
//! run count, shard count, dispersed columns and hexadob version (this
//! one's); each of 1/N … N/N exactly once. Anything else is refused (exit 2)
//! naming the folder and the field, before anything is written.
//!
//! Rows are read from the shards' `runs.parquet` and written in run-index
//! order: run k is the next row of shard k mod N + 1, whose run index and seed
//! (s_k of [`hexadob_sim::monte_carlo::run_seed`]) are checked, so a missing,
//! duplicated or foreign row is refused naming the folder and the row. The
//! summary is computed from the merged rows by the same accumulators
//! ([`CampaignTally`]) in the same order as in the unsharded run, so
//! `runs.parquet`, `runs.csv`, `summary.json`, `report.html` (with `replay/`)
//! and `scenario.toml` are the
//! unsharded run's, bit for bit, except for the wall time (here the sum of the
//! shards', the campaign's compute time) and the steps per second from it.
//!
//! **Memory.** One row group ([`runs_table::ROW_GROUP_RUNS`] rows, about
//! 200 kB) per shard: [`MAX_SHARDS`] shards at most, 200 MB at that cap.

use super::campaign_report;
use super::montecarlo::summary_json;
use super::runs_table::{self, ParquetRunsReader};
use crate::exit::bad_input;
use crate::input_file::{read_capped, read_text_capped, SCENARIO_TOML_MAX_BYTES};
use crate::out_dir::{print_summary, OutputDir};
use anyhow::Context as _;
use clap::Args;
use hexadob_sim::monte_carlo::run_seed;
use hexadob_sim::Scenario;
use hexadob_study::montecarlo::{CampaignSettings, CampaignTally, Shard};
use serde_json::Value;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

/// The most shard folders one merge reads.
pub const MAX_SHARDS: usize = 1000;

/// Largest `summary.json` read: 1 MiB.
const SUMMARY_MAX_BYTES: u64 = 1 << 20;

/// Largest series file copied from a shard's `series/`.
const SERIES_MAX_BYTES: u64 = crate::input_file::SERIES_CSV_MAX_BYTES;

/// Arguments of `hexadob merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard folders (`hexadob montecarlo --shard I/N --out DIR`), all N
    /// of them, in any order.
    #[arg(value_name = "DIR", required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder: the files of the unsharded campaign (see `hexadob
    /// simulate --help` for how it is written).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into DIR even though it holds files hexadob did not write.
    #[arg(long)]
    pub force: bool,
}

/// What a shard folder's `summary.json` says of its campaign.
#[derive(Debug, Clone, PartialEq)]
struct ShardInfo {
    dir: PathBuf,
    scenario: String,
    scenario_sha256: String,
    version: String,
    seed: u64,
    campaign_runs: u64,
    shard: Shard,
    dispersed: Vec<String>,
    runs: u64,
    wall_time_s: f64,
}

/// Reads and checks `dir/summary.json`.
fn read_info(dir: &Path) -> anyhow::Result<ShardInfo> {
    let path = dir.join("summary.json");
    let name = dir.display();
    let text = read_text_capped(&path, SUMMARY_MAX_BYTES).map_err(|e| {
        bad_input(format!(
            "{name}: not a Monte Carlo folder: cannot read summary.json: {e}"
        ))
    })?;
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| bad_input(format!("{name}: summary.json is not JSON: {e}")))?;
    let field = |key: &str| bad_input(format!("{name}: summary.json: {key} is missing or wrong"));
    let text_of = |key: &str| v[key].as_str().map(str::to_owned).ok_or_else(|| field(key));
    let u64_of = |value: &Value, key: &str| value.as_u64().ok_or_else(|| field(key));
    let dispersed = v["dispersed"]
        .as_array()
        .ok_or_else(|| field("dispersed"))?
        .iter()
        .map(|c| {
            c.as_str()
                .map(str::to_owned)
                .ok_or_else(|| field("dispersed"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let shard = Shard {
        index: u64_of(&v["shard"]["index"], "shard.index")?,
        count: u64_of(&v["shard"]["count"], "shard.count")?,
    };
    shard
        .validate()
        .map_err(|e| bad_input(format!("{name}: summary.json: {e}")))?;
    Ok(ShardInfo {
        dir: dir.to_owned(),
        scenario: text_of("scenario")?,
        scenario_sha256: text_of("scenario_sha256")?,
        version: text_of("hexadob_version")?,
        seed: u64_of(&v["seed"], "seed")?,
        campaign_runs: u64_of(&v["campaign_runs"], "campaign_runs")?,
        shard,
        dispersed,
        runs: u64_of(&v["runs"], "runs")?,
        wall_time_s: v["wall_time_s"]
            .as_f64()
            .ok_or_else(|| field("wall_time_s"))?,
    })
}

/// Checks that the shards are one campaign's, each of 1/N … N/N once, and
/// returns them in shard order.
fn check_shards(mut infos: Vec<ShardInfo>) -> anyhow::Result<Vec<ShardInfo>> {
    let first = infos[0].clone();
    let version = env!("CARGO_PKG_VERSION");
    if first.version != version {
        return Err(bad_input(format!(
            "{}: written by hexadob {}, not this hexadob {version}: rerun it with this version",
            first.dir.display(),
            first.version
        )));
    }
    for s in &infos[1..] {
        let differs = |what: &str, a: &dyn std::fmt::Display, b: &dyn std::fmt::Display| {
            bad_input(format!(
                "{}: {what} {b} differs from {a} in {}: the shards are not of one campaign",
                s.dir.display(),
                first.dir.display()
            ))
        };
        if s.scenario_sha256 != first.scenario_sha256 {
            return Err(differs(
                "scenario_sha256",
                &first.scenario_sha256,
                &s.scenario_sha256,
            ));
        }
        if s.version != first.version {
            return Err(differs("hexadob_version", &first.version, &s.version));
        }
        if s.seed != first.seed {
            return Err(differs("seed", &first.seed, &s.seed));
        }
        if s.campaign_runs != first.campaign_runs {
            return Err(differs(
                "campaign_runs",
                &first.campaign_runs,
                &s.campaign_runs,
            ));
        }
        if s.shard.count != first.shard.count {
            return Err(differs("shard count", &first.shard.count, &s.shard.count));
        }
        if s.dispersed != first.dispersed {
            return Err(differs(
                "dispersed columns",
                &format!("{:?}", first.dispersed),
                &format!("{:?}", s.dispersed),
            ));
        }
    }
    let count = first.shard.count;
    infos.sort_by_key(|s| s.shard.index);
    for pair in infos.windows(2) {
        if pair[0].shard.index == pair[1].shard.index {
            return Err(bad_input(format!(
                "{} and {} are both shard {}/{count}",
                pair[0].dir.display(),
                pair[1].dir.display(),
                pair[0].shard.index
            )));
        }
    }
    if let Some(missing) = (1..=count).find(|&i| infos.iter().all(|s| s.shard.index != i)) {
        return Err(bad_input(format!(
            "shard {missing}/{count} is missing: give all {count} shard folders ({} given)",
            infos.len()
        )));
    }
    for s in &infos {
        let expected = s.shard.run_indices(s.campaign_runs).count() as u64;
        if s.runs != expected {
            return Err(bad_input(format!(
                "{}: summary.json says {} runs, shard {}/{count} of {} runs has {expected}",
                s.dir.display(),
                s.runs,
                s.shard.index,
                s.campaign_runs
            )));
        }
    }
    Ok(infos)
}

/// The first shard's scenario (its `scenario.toml`) and the series files it
/// names, relative to the folder, with their bytes.
type ScenarioFiles = (Scenario, String, Vec<(String, Vec<u8>)>);

fn read_scenario(dir: &Path) -> anyhow::Result<ScenarioFiles> {
    let path = dir.join("scenario.toml");
    let text = read_text_capped(&path, SCENARIO_TOML_MAX_BYTES)
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    let scenario = Scenario::from_toml_str(&text)
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    let mut copies: Vec<(String, Vec<u8>)> = Vec::new();
    for spec in &scenario.disturbance.series {
        let rel = spec.file.clone();
        if copies.iter().any(|(r, _)| *r == rel) {
            continue;
        }
        let plain = Path::new(&rel)
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)));
        if !plain {
            return Err(bad_input(format!(
                "{}: series file {rel:?} is not inside the folder",
                path.display()
            )));
        }
        let bytes = read_capped(&dir.join(&rel), SERIES_MAX_BYTES)
            .map_err(|e| bad_input(format!("{}: {e}", dir.join(&rel).display())))?;
        copies.push((rel, bytes));
    }
    Ok((scenario, text, copies))
}

/// Runs `hexadob merge`.
pub fn run(args: &MergeArgs) -> anyhow::Result<()> {
    if args.shards.len() > MAX_SHARDS {
        return Err(bad_input(format!(
            "{} shard folders given, more than the {MAX_SHARDS} a merge reads",
            args.shards.len()
        )));
    }
    let out_key = std::fs::canonicalize(&args.out).ok();
    for dir in &args.shards {
        if out_key.is_some() && std::fs::canonicalize(dir).ok() == out_key {
            return Err(bad_input(format!(
                "--out {} is one of the shard folders: merge into a new folder",
                args.out.display()
            )));
        }
    }
    let infos = args
        .shards
        .iter()
        .map(|d| read_info(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let infos = check_shards(infos)?;
    let first = &infos[0];
    let (scenario, scenario_text, copies) = read_scenario(&first.dir)?;
    let columns = first.dispersed.clone();
    let mut readers = infos
        .iter()
        .map(|s| {
            let path = s.dir.join("runs.parquet");
            let reader = ParquetRunsReader::open(&path, &columns)
                .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
            if reader.num_rows() != s.runs {
                return Err(bad_input(format!(
                    "{}: {} rows, summary.json says {} runs",
                    path.display(),
                    reader.num_rows(),
                    s.runs
                )));
            }
            Ok(reader)
        })
        .collect::<anyhow::Result<Vec<_>>>()?;

    let out = OutputDir::prepare(&args.out, "merge", args.force)?;
    let dir = out.staging();
    let cannot_write = || format!("cannot write the merged results to {}", args.out.display());
    let file = File::create_new(dir.join("runs.csv")).with_context(cannot_write)?;
    let mut csv = csv::Writer::from_writer(BufWriter::new(file));
    csv.write_record(runs_table::header(&columns))
        .with_context(cannot_write)?;
    let mut parquet = runs_table::create_parquet(&dir.join("runs.parquet"), &columns)
        .with_context(cannot_write)?;
    let mut tally = CampaignTally::new(&scenario);
    let count = first.shard.count;
    for k in 0..first.campaign_runs {
        let s = (k % count) as usize;
        let path = || infos[s].dir.join("runs.parquet");
        let row = readers[s]
            .next_row()
            .map_err(|e| bad_input(format!("{}: {e}", path().display())))?
            .ok_or_else(|| bad_input(format!("{}: run {k} is missing", path().display())))?;
        let seed = run_seed(first.seed, k);
        if row.run_index != k || row.seed != seed {
            return Err(bad_input(format!(
                "{}: found run {} (seed {}) where run {k} (seed {seed}) of seed {} belongs: \
                 a run is missing, duplicated or from another campaign",
                path().display(),
                row.run_index,
                row.seed,
                first.seed
            )));
        }
        tally.add(row.failed, row.diverged_at_s, row.metrics.as_ref());
        csv.write_record(runs_table::csv_record(&row))
            .with_context(cannot_write)?;
        parquet.push(row).with_context(cannot_write)?;
    }
    csv.flush().with_context(cannot_write)?;
    drop(csv);
    parquet
        .finish()
        .with_context(cannot_write)?
        .flush()
        .with_context(cannot_write)?;

    let settings = CampaignSettings {
        runs: first.campaign_runs,
        seed: first.seed,
        shard: Shard::WHOLE,
    };
    let wall_time_s: f64 = infos.iter().map(|s| s.wall_time_s).sum();
    let summary = tally.finish(&settings, first.scenario_sha256.clone(), wall_time_s);
    (|| {
        let text = summary_json(&summary, &first.scenario, &columns)?;
        std::fs::write(dir.join("summary.json"), text).context("cannot write summary.json")?;
        std::fs::write(dir.join("scenario.toml"), &scenario_text)
            .context("cannot write scenario.toml")?;
        campaign_report::write(dir, &summary, &scenario, &first.scenario, &columns)?;
        for (rel, bytes) in &copies {
            let path = dir.join(rel);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)
                    .with_context(|| format!("cannot create {}", parent.display()))?;
            }
            std::fs::write(&path, bytes)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        anyhow::Ok(())
    })()
    .with_context(cannot_write)?;
    out.commit().with_context(cannot_write)?;
    print_summary(
        &args.out,
        &format!(
            "{}: merged {count} shards, {} runs, {} failed, {} diverged; wrote {}: runs.parquet, runs.csv, summary.json, report.html, scenario.toml\n",
            first.scenario,
            summary.runs,
            summary.failures,
            summary.diverged,
            args.out.display(),
        ),
    )
}
