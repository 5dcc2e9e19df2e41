//! `hexadob merge DIR... --out DIR [--force]`: the shard folders of one
//! Monte Carlo campaign (`hexadob montecarlo --shard I/N`, I = 1 … N) merged
//! into the folder the unsharded campaign writes (issue 13).
//!
//! The shards must be of one campaign, each of 1/N … N/N exactly once
//! ([`hexadob_study::shard_merge`] checks them). Anything else is refused
//! (exit 2) naming the folder and the field, before anything is written.
//!
//! Rows are read from the shards' `runs.parquet` and written in run-index
//! order ([`MergedRows`]), so a missing, duplicated or foreign row is
//! refused naming the folder and the row. The summary is computed from the
//! merged rows by the same accumulators
//! ([`hexadob_report::folder::merge_run`], its quantiles from
//! reads of the merged `runs.parquet`) as in the unsharded run, so
//! `runs.parquet`, `runs.csv`, `summary.json`, `report.html` (with `replay/`)
//! and `scenario.toml` are the
//! unsharded run's, bit for bit, except for the wall time (here the sum of the
//! shards', the campaign's compute time) and the steps per second from it.
//!
//! **Memory.** One row group ([`hexadob_study::campaign_table::ROW_GROUP_RUNS`] rows, about
//! 200 kB) per shard: [`MAX_SHARDS`] shards at most, 200 MB at that cap.

use crate::exit::{bad_input, bad_input_error};
use crate::out_dir::{print_summary, OutputDir};
use anyhow::Context as _;
use clap::Args;
use hexadob_report::folder::campaign_documents::summary_documents;
use hexadob_report::folder::campaign_files::{
    open_parquet, read_shard_scenario, read_shard_summary, write_report,
};
use hexadob_report::folder::merge_run::{write_merged_runs, MergeRunError};
use hexadob_study::shard_merge::{
    check_shards, MergeError, MergedRows, ShardInfo, ShardTable, MAX_SHARDS,
};
use std::path::{Path, PathBuf};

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

/// Reads and checks `dir/summary.json`.
fn read_info(dir: &Path) -> anyhow::Result<ShardInfo> {
    let text = read_shard_summary(dir).map_err(bad_input)?;
    ShardInfo::from_summary(dir, &text).map_err(bad_input_error)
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
    let infos = check_shards(infos).map_err(bad_input_error)?;
    let first = &infos[0];
    let (scenario, scenario_text, copies) = read_shard_scenario(&first.dir).map_err(bad_input)?;
    let columns = first.dispersed.clone();
    let tables = infos
        .iter()
        .map(|s| {
            let path = s.dir.join("runs.parquet");
            match open_parquet(&path, &columns) {
                Ok(reader) => Ok(ShardTable { path, reader }),
                Err(source) => Err(bad_input_error(MergeError::Table { path, source })),
            }
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let rows = MergedRows::new(&infos, tables).map_err(bad_input_error)?;

    let out = OutputDir::prepare(&args.out, "merge", args.force)?;
    let dir = out.staging();
    let cannot_write = || format!("cannot write the merged results to {}", args.out.display());
    let count = first.shard.count;
    let summary =
        write_merged_runs(dir, rows, &infos, &scenario, &columns).map_err(|e| match e {
            e @ MergeRunError::Row(_) => bad_input_error(e),
            e @ MergeRunError::Table(_) => anyhow::Error::new(e).context(cannot_write()),
            e @ MergeRunError::Read { .. } => anyhow::Error::new(e),
        })?;
    let documents = summary_documents(&summary, &first.scenario, &columns, scenario_text)
        .with_context(cannot_write)?;
    out.write_and_commit(
        &documents.files(),
        |dir| {
            Ok(write_report(
                dir,
                &summary,
                &scenario,
                &first.scenario,
                &columns,
            )?)
        },
        &copies,
        &cannot_write,
    )?;
    print_summary(
        &args.out,
        &format!(
            "{}: merged {count} shards, {} runs, {} failed, {} diverged; wrote {}: runs.parquet, runs.csv, summary.json, report.html, cdf.svg, cdf.png, scenario.toml\n",
            first.scenario,
            summary.runs,
            summary.failures,
            summary.diverged,
            args.out.display(),
        ),
    )
}
