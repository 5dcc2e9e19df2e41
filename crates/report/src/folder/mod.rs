//! The file layer of hexadob's reports: the output folders a command writes
//! (`--out DIR`), which never lose a user's file and never show a
//! half-written one, and the capped reading of input files.
//!
//! | module | owns |
//! |---|---|
//! | [`OutputDir`] (`out_dir`) | preparing DIR before a run, staging its output, committing it (atomic rename or file-by-file update under an incomplete manifest) |
//! | [`manifest`] | `DIR/.hexadob-manifest.json`: which files hexadob wrote, with their stamps |
//! | [`staging`] | the staging folders' names and the removal of those interrupted runs left |
//! | [`signals`] | what a signal removes of the unfinished output (the command installs the handling) |
//! | [`reproduce_files`] | the files of `reproduce`: the paper's figures, the report, `claims.json`, a diverged run's folder |
//! | [`reproduce_runs`] | the runs of `reproduce`, each written to its folder as it goes, and the report assembled from them |
//! | [`simulate_run`] | one scenario run into a folder: what `simulate` writes |
//! | [`atomic`] | one file written atomically (temporary sibling, then rename) |
//! | [`figure_files`] | a figure written as `<stem>.svg` and `<stem>.png`, each atomically |
//! | [`run_files`] | the files of a run: `timeseries.csv` streamed as it runs, `metrics.json`, `scenario.toml`, its figures |
//! | [`campaign_files`] | a Monte Carlo campaign's `runs.csv` and `runs.parquet` written together and read back, and its report's files |
//! | [`campaign_documents`] | a Monte Carlo folder's `summary.json` or `limit.json` and its `scenario.toml`, encoded |
//! | [`montecarlo_run`] | a Monte Carlo campaign run into a folder: its table streamed, then summarized from it |
//! | [`merge_run`] | the merged rows of a sharded campaign written into a folder and summarized |
//! | [`write_error`] | why a file of a run or campaign folder cannot be written (one error for both) |
//! | [`input`] | input files read with a size cap |
//! | [`scenario_files`] | a command's scenario with its series files read, and the copies a run folder keeps |
//!
//! Nothing here prints; errors carry their sources.

pub mod atomic;
pub mod campaign_documents;
pub mod campaign_files;
pub mod figure_files;
pub mod input;
pub mod manifest;
pub mod merge_run;
pub mod montecarlo_run;
mod out_dir;
pub mod reproduce_files;
pub mod reproduce_runs;
pub mod run_files;
pub mod scenario_files;
pub mod signals;
pub mod simulate_run;
pub mod staging;
pub mod write_error;

pub use out_dir::{FolderError, OutputDir, NAME_MAX_BYTES};

/// Names in `dir`, sorted (for the tests).
#[cfg(test)]
fn test_names(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
