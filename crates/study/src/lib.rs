//! Studies: sets of scenarios, their runs, and what the runs say.
//!
//! | module | owns |
//! |---|---|
//! | [`presets`] | the built-in scenario files |
//! | [`scenario_text`] | a scenario as a complete, commented TOML file (`presets show`) |
//! | [`scenario_diff`] | two scenarios compared field by field (what the tuned runs change besides the gains) |
//! | [`campaign`](mod@campaign) | the paper/tuned campaign of section 5 as data: run ids and their scenarios |
//! | [`tuning`] | the tuned design's rules: LQR weights by Bryson's rule, observer bandwidths by the Remark 10 sweep |
//! | [`tuned_presets`] | the tuned presets' LQR weights generated from Bryson's rule and checked against the files |
//! | [`claims`] | the claims of section 5, their criteria (thresholds) and verdicts |
//! | [`campaign_table`] | a Monte Carlo campaign's table, one row per run: `runs.csv` records and `runs.parquet` written to and read from what the caller opens |
//! | [`montecarlo`] | a Monte Carlo campaign: runs (or a shard of them) in parallel, rows in run order to a sink, the summary with its confidence |
//! | [`montecarlo_json`] | a campaign's `summary.json` and a failure-boundary search's `limit.json` |
//! | [`shard_env`] | which shard a campaign runs: `--shard`, a Slurm array task or a Kubernetes completion index, from the environment the caller hands in |
//! | [`shard_merge`] | the shards of one campaign put back together: their summaries checked, their rows in run-index order |
//! | [`limit`] | the failure boundary of a campaign: the multiplier (or value) of one field where the failure rate crosses a target, bisected with common random numbers |
//! | [`vs_w`] | Δ̂ against the external disturbance w, accumulated as the samples stream past |
//!
//! Nothing here prints or touches files: the command opens, reads and writes
//! them (handing this crate readers and writers), this crate says what to run
//! and what the results mean.
#![forbid(unsafe_code)]

pub mod campaign;
pub mod campaign_table;
pub mod claims;
pub mod limit;
pub mod montecarlo;
pub mod montecarlo_json;
pub mod presets;
pub mod scenario_diff;
pub mod scenario_text;
pub mod shard_env;
pub mod shard_merge;
pub mod tuned_presets;
pub mod tuning;
pub mod vs_w;

pub use campaign::{campaign, CampaignRun, Half, Mission, RunId, TORQUE_RUN};
pub use presets::{Preset, PresetError, PRESETS};
