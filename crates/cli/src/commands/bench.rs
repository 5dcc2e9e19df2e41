//! `hexadob bench (--preset NAME | SCENARIO.toml) [--json] [--repeat N]`:
//! times the scenario's closed loop (nothing recorded, nothing written).

use crate::scenario_source::{self, ScenarioArgs};
use crate::stdout::print;
use clap::Args;
use hexadob_report::terminal::sig4;
use hexadob_sim::NoRecording;
use serde::Serialize;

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

/// What `bench --json` prints.
#[derive(Debug, Serialize)]
struct BenchReport {
    scenario: String,
    steps: u64,
    simulated_s: f64,
    wall_time_s: f64,
    steps_per_s: f64,
    realtime_factor: f64,
    repeats: u32,
    build: &'static str,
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
    // A clock tick is the shortest time a run can be said to take.
    let wall = wall_time_s.max(1e-9);
    let simulated_s = steps as f64 / loaded.scenario.controller.rate_hz;
    let report = BenchReport {
        scenario: loaded.display_name.clone(),
        steps,
        simulated_s,
        wall_time_s,
        steps_per_s: steps as f64 / wall,
        realtime_factor: simulated_s / wall,
        repeats: args.repeat,
        build: if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
    };
    if args.json {
        let mut text = serde_json::to_string_pretty(&report)?;
        text.push('\n');
        print(&text)
    } else {
        print(&format!(
            "{} ({}): {} steps, {} s simulated, best of {} ({} build)\n\
             steps/s          {}\n\
             realtime factor  {}\n\
             wall time        {} s\n",
            report.scenario,
            loaded.origin,
            report.steps,
            sig4(report.simulated_s),
            report.repeats,
            report.build,
            sig4(report.steps_per_s),
            sig4(report.realtime_factor),
            sig4(report.wall_time_s),
        ))
    }
}
