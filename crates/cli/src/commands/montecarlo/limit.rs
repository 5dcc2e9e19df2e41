//! `hexadob montecarlo ... --find-limit FIELD --target-failure P`: the
//! failure boundary of a campaign on one field, searched by
//! [`hexadob_study::limit::find_limit`] (the same N runs and seeds at every
//! value), written as `limit.json` and `scenario.toml`, with one line on the
//! terminal.

use super::MonteCarloArgs;
use crate::exit::bad_input;
use crate::out_dir::{print_summary, OutputDir};
use crate::progress;
use crate::scenario_source::sim_error;
use anyhow::Context as _;
use hexadob_report::folder::campaign_documents::limit_documents;
use hexadob_report::terminal::limit_line;
use hexadob_study::limit::{find_limit, LimitError, LimitSettings};

fn limit_error(e: LimitError, origin: &str) -> anyhow::Error {
    match e {
        LimitError::BadSetting { .. } => bad_input(format!("--{e}")),
        LimitError::Sim(e) => sim_error(e, origin).context("--find-limit"),
        LimitError::BracketEndRefused { .. } => {
            crate::exit::bad_input_error(e).context("--limit-range")
        }
        LimitError::RunRefused { .. } | LimitError::Campaign(_) => {
            crate::exit::bad_input_error(e).context(origin.to_owned())
        }
    }
}

/// Runs the search.
pub fn run(args: &MonteCarloArgs, field: &str) -> anyhow::Result<()> {
    let loaded = args.source.load()?;
    let settings = LimitSettings {
        bracket: args.limit_range,
        relative_tolerance: args.limit_tolerance,
        max_evaluations: args.limit_evaluations,
        ..LimitSettings::new(
            field,
            args.target_failure.unwrap_or(f64::NAN),
            args.runs,
            args.seed,
        )
    };
    // The settings, the field and the dispersions are checked before the folder is touched.
    settings
        .check_on(&loaded.scenario)
        .map_err(|e| limit_error(e, &loaded.origin))?;
    let out = OutputDir::prepare(&args.out, "montecarlo", args.force)?;
    let cannot_write = || format!("cannot write the results to {}", args.out.display());
    let bar = progress::fraction_bar(format!(
        "failure limit on {field} ({} runs per value)",
        args.runs
    ));
    let budget = f64::from(settings.max_evaluations);
    let mut done = 0.0;
    let result = find_limit(&loaded.scenario, &loaded.series(), &settings, |_| {
        done += 1.0;
        progress::set_fraction(&bar, done / budget);
    });
    bar.finish_and_clear();
    let search = result.map_err(|e| limit_error(e, &loaded.origin))?;

    let (scenario, copies) = loaded.for_run_folder();
    let documents =
        limit_documents(&search, &loaded.display_name, &scenario).with_context(cannot_write)?;
    out.write_and_commit(&documents.files(), |_| Ok(()), &copies, &cannot_write)?;
    print_summary(
        &args.out,
        &format!(
            "{} ({}): {}; wrote {}: limit.json, scenario.toml\n",
            loaded.display_name,
            loaded.origin,
            limit_line(&search),
            args.out.display()
        ),
    )
}
