//! The files of `hexadob reproduce` besides what each completed run writes
//! ([`super::run_files`]): the paper's figures `figures/figNN.{svg,png}`,
//! `report.md`, `report.html` and `claims.json`, and the folder of a run
//! that diverged (`scenario.toml`, `outcome.json`). What they say is
//! [`crate::reproduce`].

use super::atomic::write_atomic;
use crate::reproduce::{self as content, PaperFigure, RenderedFigure, ReportInput, RunRecord};
use crate::{html, markdown, TraceBuffer};
use hexadob_plot::{render_png, render_svg, FigureError};
use hexadob_sim::{Scenario, SimError};
use hexadob_study::campaign::{self, Half};
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why a file of `reproduce` could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceFilesError {
    /// `figures/` cannot be created.
    #[error("cannot create figures/")]
    FiguresDir(#[source] std::io::Error),
    /// A figure cannot be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A file cannot be written.
    #[error("cannot write {what}")]
    Write {
        /// The file.
        what: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// `claims.json` cannot be encoded.
    #[error("cannot encode claims.json")]
    Claims(#[source] serde_json::Error),
    /// `outcome.json` cannot be encoded.
    #[error(transparent)]
    Outcome(#[from] serde_json::Error),
    /// The scenario cannot be encoded.
    #[error("cannot encode the scenario")]
    Scenario(#[source] SimError),
}

/// `std::fs::write`, its error naming the file as `what`.
fn write(
    path: &Path,
    bytes: &[u8],
    what: impl FnOnce() -> String,
) -> Result<(), ReproduceFilesError> {
    std::fs::write(path, bytes).map_err(|source| ReproduceFilesError::Write {
        what: what(),
        source,
    })
}

/// A finished run: what the report needs, and its samples for the figures
/// (`None` for a run that diverged).
pub struct FinishedRun {
    /// The report's record of it.
    pub record: RunRecord,
    /// Its samples as the figures need them.
    pub figures: Option<TraceBuffer>,
}

/// Draws and writes `dir/figures/*.{svg,png}` for every paper figure of
/// `halves` whose run completed (in parallel; `on_figure(fraction)` after
/// each, the fraction of the figures done); returns them in the paper's
/// order.
pub fn write_paper_figures(
    halves: &[Half],
    runs: &[FinishedRun],
    dir: &Path,
    on_figure: &(dyn Fn(f64) + Sync),
) -> Result<Vec<RenderedFigure>, ReproduceFilesError> {
    let fig_dir = dir.join("figures");
    std::fs::create_dir(&fig_dir).map_err(ReproduceFilesError::FiguresDir)?;
    let wanted: Vec<(Half, PaperFigure)> = halves
        .iter()
        .flat_map(|&h| PaperFigure::of(h).into_iter().map(move |f| (h, f)))
        .collect();
    let count = AtomicUsize::new(0);
    let total = wanted.len().max(1) as f64;
    let rendered: Vec<Option<RenderedFigure>> = wanted
        .par_iter()
        .map(|(half, figure)| {
            let name = figure.run(*half);
            let Some(run) = runs.iter().find(|d| d.record.facts.name == name) else {
                return Ok(None);
            };
            let Some(samples) = run.figures.as_ref().filter(|f| !f.is_empty()) else {
                return Ok(None);
            };
            let drawn = figure.build(*half, samples, &run.record.facts.scenario);
            let svg = render_svg(&drawn)?;
            let png = render_png(&drawn)?;
            let stem = figure.stem(*half);
            for (ext, bytes) in [("svg", svg.as_bytes()), ("png", png.as_slice())] {
                let path = fig_dir.join(format!("{stem}.{ext}"));
                write_atomic(&path, bytes).map_err(|source| ReproduceFilesError::Write {
                    what: path.display().to_string(),
                    source,
                })?;
            }
            let n = count.fetch_add(1, Ordering::Relaxed) + 1;
            on_figure(n as f64 / total);
            Ok(Some(RenderedFigure {
                half: *half,
                figure: figure.clone(),
                svg,
            }))
        })
        .collect::<Result<_, ReproduceFilesError>>()?;
    Ok(rendered.into_iter().flatten().collect())
}

/// Writes `dir/report.md`, `dir/report.html` and `dir/claims.json` of `input`.
pub fn write_report(dir: &Path, input: &ReportInput<'_>) -> Result<(), ReproduceFilesError> {
    let doc = content::build(input);
    let file = |name: &str, bytes: &[u8]| write(&dir.join(name), bytes, || name.to_owned());
    file("report.md", markdown::render(&doc).as_bytes())?;
    file(
        "report.html",
        html::render(&doc, "hexadob reproduce: section 5").as_bytes(),
    )?;
    let mut json = serde_json::to_string_pretty(&content::claims_json(input.claims))
        .map_err(ReproduceFilesError::Claims)?;
    json.push('\n');
    file("claims.json", json.as_bytes())
}

/// Writes the folder `run_dir` of the run `name` that diverged at `t_s` for
/// `reason`: its `scenario.toml` and `outcome.json` (whether the divergence
/// was expected, and why: [`campaign::expected_divergence`]).
pub fn write_diverged_run(
    run_dir: &Path,
    name: &str,
    scenario: &Scenario,
    t_s: f64,
    reason: &str,
) -> Result<(), ReproduceFilesError> {
    let toml = scenario
        .to_toml_string()
        .map_err(ReproduceFilesError::Scenario)?;
    write(&run_dir.join("scenario.toml"), toml.as_bytes(), || {
        format!("{name}/scenario.toml")
    })?;
    let expected = campaign::expected_divergence(name);
    let mut text = serde_json::to_string_pretty(&serde_json::json!({
        "run": name,
        "diverged": true,
        "t_s": t_s,
        "reason": reason,
        "expected": expected.is_some(),
        "expected_because": expected,
    }))?;
    text.push('\n');
    write(&run_dir.join("outcome.json"), text.as_bytes(), || {
        format!("{name}/outcome.json")
    })
}
