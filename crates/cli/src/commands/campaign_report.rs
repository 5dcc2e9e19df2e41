//! The files of a Monte Carlo campaign's report, written by `montecarlo` and,
//! identically, by `merge`: `report.html`, its figure (`cdf.svg`, `cdf.png`)
//! and `replay/run-K.toml` of the worst runs. What they say is [`hexadob_report::campaign`]; this module
//! reads the rows back from `runs.parquet` (once for the worst runs, up to
//! eight times more for the CDFs, which keep no per-run value) and writes the files.

use super::runs_table;
use anyhow::Context as _;
use hexadob_report::campaign::{CampaignCdfs, CampaignRows};
use hexadob_report::folder::figure_files::write_figure;
use hexadob_sim::Scenario;
use hexadob_study::montecarlo::CampaignSummary;
use std::path::Path;

/// Writes `report.html`, `cdf.svg`, `cdf.png` and `replay/run-K.toml` of the worst runs into `dir`,
/// which holds the campaign's `runs.parquet`. `scenario` is the folder's
/// `scenario.toml` (series files under `series/`), `name` its display name.
pub fn write(
    dir: &Path,
    summary: &CampaignSummary,
    scenario: &Scenario,
    name: &str,
    columns: &[String],
) -> anyhow::Result<()> {
    let path = dir.join("runs.parquet");
    let cannot_read = || format!("cannot read {}", path.display());
    let mut reader = runs_table::open_parquet(&path, columns).with_context(cannot_read)?;
    let mut rows = CampaignRows::new();
    while let Some(row) = reader.next_row().with_context(cannot_read)? {
        rows.add(row);
    }
    let cdfs = CampaignCdfs::select(|visit| runs_table::read_metrics(&path, columns, visit))
        .with_context(cannot_read)?;
    let report = rows.report(summary, cdfs, scenario, name)?;
    if !report.replays.is_empty() {
        std::fs::create_dir_all(dir.join("replay")).context("cannot create replay/")?;
    }
    for (rel, text) in &report.replays {
        std::fs::write(dir.join(rel), text).with_context(|| format!("cannot write {rel}"))?;
    }
    if let Some(figure) = &report.figure {
        write_figure(figure, &dir.join("cdf")).context("cannot draw the campaign's CDFs")?;
    }
    std::fs::write(dir.join("report.html"), report.html).context("cannot write report.html")
}
