//! `hexadob montecarlo (--preset NAME | SCENARIO.toml) --runs N [--seed S]
//! [--shard I/N] --out DIR [--force]`: a Monte Carlo campaign of a scenario's
//! `[[dispersion]]`s (issue 13), run on all cores by
//! [`hexadob_study::montecarlo`], written as `runs.parquet` and `runs.csv`
//! (one row per run, streamed in run-index order), `summary.json`,
//! `report.html` with `replay/`
//! ([`hexadob_report::folder::campaign_files`])
//! and `scenario.toml`. With `--find-limit FIELD --target-failure P` it
//! searches the failure boundary instead ([`limit`]) and writes `limit.json`
//! and `scenario.toml`.

mod limit;

use crate::exit::{bad_input, bad_input_error};
use crate::out_dir::{print_summary, OutputDir};
use crate::progress;
use crate::scenario_source::{sim_error, ScenarioArgs};
use anyhow::Context as _;
use clap::Args;
use hexadob_report::folder::campaign_documents::{scenario_toml, summary_documents};
use hexadob_report::folder::campaign_files::write_report;
use hexadob_report::folder::montecarlo_run::{run_montecarlo_into, MonteCarloRunError};
use hexadob_report::terminal::campaign_line;
use hexadob_sim::monte_carlo::MonteCarlo;
use hexadob_study::limit::parse_bracket;
use hexadob_study::montecarlo::{CampaignError, CampaignSettings, Shard};
use hexadob_study::shard_env;
use std::path::PathBuf;

/// Arguments of `hexadob montecarlo`.
#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    /// The scenario, with its [[dispersion]] entries and [failure] criteria.
    #[command(flatten)]
    pub source: ScenarioArgs,
    /// N, the campaign's runs (all shards together; with --find-limit, the
    /// runs of each evaluation), 1 to 1000000.
    #[arg(long, value_name = "N")]
    pub runs: u64,
    /// S, the campaign seed: run k draws from a seed derived from (S, k) alone.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Run only the runs k with k mod N = I - 1 (1-based I of N shards).
    /// Without it, a Slurm array task runs shard SLURM_ARRAY_TASK_ID -
    /// SLURM_ARRAY_TASK_MIN + 1 of SLURM_ARRAY_TASK_COUNT, and a Kubernetes
    /// Indexed Job's pod shard JOB_COMPLETION_INDEX + 1 of --shards N.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse)]
    pub shard: Option<Shard>,
    /// N, the shard count with JOB_COMPLETION_INDEX (a Kubernetes Indexed
    /// Job of N completions).
    #[arg(long, value_name = "N")]
    pub shards: Option<u64>,
    /// Instead of one campaign, search where the failure rate crosses
    /// --target-failure as FIELD (a scenario path, e.g.
    /// disturbance.sine[0].amplitude, sensors.delay_samples) grows: a
    /// multiplier of a float field, the whole value of an integer one, the
    /// same N runs and seeds at every value. Writes limit.json.
    #[arg(
        long,
        value_name = "FIELD",
        requires = "target_failure",
        conflicts_with_all = ["shard", "shards"]
    )]
    pub find_limit: Option<String>,
    /// P, the failure probability whose crossing --find-limit searches, in (0, 1).
    #[arg(long, value_name = "P", requires = "find_limit")]
    pub target_failure: Option<f64>,
    /// LOW:HIGH, the range of the multiplier (or value) to bisect, its ends on
    /// opposite sides of P; without it the search steps from the nominal
    /// (doubling while safe, halving while failing).
    #[arg(long, value_name = "LOW:HIGH", requires = "find_limit", value_parser = parse_bracket)]
    pub limit_range: Option<(f64, f64)>,
    /// The bisection stops when the bracket is no wider than this share of
    /// its larger end.
    #[arg(
        long,
        value_name = "R",
        requires = "find_limit",
        default_value_t = 1e-3
    )]
    pub limit_tolerance: f64,
    /// Most evaluations (of N runs each) of the search, 2 to 200.
    #[arg(long, value_name = "E", requires = "find_limit", default_value_t = 60)]
    pub limit_evaluations: u32,
    /// Output folder (see `hexadob simulate --help`: a new one appears
    /// complete or not at all; only hexadob's own files are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into DIR even though it holds files hexadob did not write (they
    /// are kept untouched; a file of the same name as one written is refused).
    #[arg(long)]
    pub force: bool,
}

/// A campaign error as a CLI error: bad settings name their flag, a scenario
/// the simulator refuses is bad input, a row that cannot be written is a
/// failed run.
fn campaign_error(e: CampaignError, origin: &str) -> anyhow::Error {
    match e {
        CampaignError::BadRuns { .. } | CampaignError::BadShard(_) => bad_input(format!("--{e}")),
        CampaignError::Sim(e) => sim_error(e, origin),
        CampaignError::Encode(_) => bad_input_error(e),
        CampaignError::Sink { .. } => anyhow::Error::new(e).context("cannot write the runs' table"),
    }
}

/// Runs `hexadob montecarlo`.
pub fn run(args: &MonteCarloArgs) -> anyhow::Result<()> {
    if let Some(field) = &args.find_limit {
        return limit::run(args, field);
    }
    let loaded = args.source.load()?;
    let (shard, shard_source) =
        shard_env::resolve(args.shard, args.shards, &|name| std::env::var(name).ok())
            .map_err(bad_input_error)?;
    let settings = CampaignSettings {
        runs: args.runs,
        seed: args.seed,
        shard,
    };
    // Bad settings or dispersions fail before the output folder is touched.
    settings
        .validate()
        .map_err(|e| campaign_error(e, &loaded.origin))?;
    let columns = MonteCarlo::new(&loaded.scenario, args.seed)
        .map_err(|e| sim_error(e, &loaded.origin))?
        .columns();
    let out = OutputDir::prepare(&args.out, "montecarlo", args.force)?;
    let dir = out.staging();
    let cannot_write = || format!("cannot write the results to {}", args.out.display());

    let total = settings.shard.run_indices(settings.runs).count();
    let bar = progress::fraction_bar(format!("{} runs of {}", total, loaded.display_name));
    let result = run_montecarlo_into(dir, &loaded, &settings, &columns, &|f| {
        progress::set_fraction(&bar, f)
    });
    bar.finish_and_clear();
    let summary = result.map_err(|e| match e {
        MonteCarloRunError::Campaign(e) => campaign_error(e, &loaded.origin),
        e @ MonteCarloRunError::Table(_) => anyhow::Error::new(e).context(cannot_write()),
        e @ MonteCarloRunError::Read { .. } => anyhow::Error::new(e),
    })?;

    let (scenario, copies) = loaded.for_run_folder();
    let documents = scenario_toml(&scenario)
        .and_then(|toml| summary_documents(&summary, &loaded.display_name, &columns, toml))
        .with_context(cannot_write)?;
    out.write_and_commit(
        &documents.files(),
        |dir| {
            Ok(write_report(
                dir,
                &summary,
                &scenario,
                &loaded.display_name,
                &columns,
            )?)
        },
        &copies,
        &cannot_write,
    )?;

    print_summary(
        &args.out,
        &format!(
            "{} ({}){}: {}; wrote {}: runs.parquet, runs.csv, summary.json, report.html, cdf.svg, cdf.png, scenario.toml\n",
            loaded.display_name,
            loaded.origin,
            shard_source.note(&shard),
            campaign_line(&summary),
            args.out.display(),
        ),
    )
}
