//! `hexadob bench (--preset NAME | SCENARIO.toml) [--json] [--repeat N]`:
//! times the scenario's closed loop (nothing recorded, nothing written);
//! what it prints is [`hexadob_report::bench_summary`].

use crate::scenario_source::{self, ScenarioArgs};
use crate::stdout::print;
use clap::Args;
use hexadob_report::bench_summary::BenchSummary;
use hexadob_sim::NoRecording;

/// Arguments of `hexadob bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scenario.
    #[command(flatten)]
    pub source: ScenarioArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Runs to time; the fastest counts (on a shared machine the fastest of
    /// many runs is the stable figure).
    #[arg(long, value_name = "N", default_value_t = 10, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeat: u32,
}

/// Runs `hexadob bench`.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let loaded = args.source.load()?;
    let mut best: Option<(u64, f64)> = None;
    for _ in 0..args.repeat {
        // Building the simulation (controller design) is not timed.
        let mut sim = scenario_source::simulation(&loaded)?;
        let out = sim
            .run_with(&mut NoRecording, |_| {})
            .map_err(|e| scenario_source::run_error(&loaded, e))?;
        let m = out.metrics;
        if best.is_none_or(|(_, wall)| m.wall_time_s < wall) {
            best = Some((m.steps, m.wall_time_s));
        }
    }
    let (steps, wall_time_s) = best.unwrap_or((0, 0.0));
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    let report = BenchSummary::new(
        loaded.display_name.clone(),
        steps,
        wall_time_s,
        loaded.scenario.controller.rate_hz,
        args.repeat,
        build,
    );
    if args.json {
        print(&report.json()?)
    } else {
        print(&report.text(&loaded.origin))
    }
}
