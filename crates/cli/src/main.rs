//! The `hexadob` command. A thin binary: arguments, the scenario source,
//! dispatch, opening files, signal handling, exit codes and progress live
//! here; control and simulation logic lives in the libraries, studies and
//! campaigns in `hexadob-study`, what the reports and figures say in
//! `hexadob-report`, whose `folder` layer writes the output folders
//! atomically, and figures are drawn by `hexadob-plot`.
//!
//! Exit codes: 0 success, 1 a run that failed (diverged, could not write its
//! output; or wrote its output but could not print its summary, which the
//! message says), 2 bad input or usage (including an `--out` folder that
//! holds files hexadob did not write), 128 + the signal's number when
//! SIGINT, SIGTERM or SIGHUP interrupted it (130, 143, 129; the unfinished
//! output is removed). Errors are printed on stderr as one chain of
//! messages, never as a backtrace.
#![forbid(unsafe_code)]

mod commands;
mod exit;
mod out_dir;
mod presets;
mod progress;
mod scenario_source;
mod signals;
mod stdout;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Robust optimal attitude control for hexarotor MAVs (LQR + disturbance observer).
#[derive(Debug, Parser)]
#[command(name = "hexadob", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve the continuous algebraic Riccati equation for any linear model (JSON file).
    Lqr(commands::lqr::LqrArgs),
    /// Design a scenario's LQR gain (eqs. 20-24) and report delta_G of Theorem 9.
    Design(commands::design::DesignArgs),
    /// Run one scenario; write its time series, metrics and figures to a directory.
    Simulate(commands::simulate::SimulateArgs),
    /// Run a Monte Carlo campaign of a dispersed scenario: runs.csv, summary.json.
    Montecarlo(commands::montecarlo::MonteCarloArgs),
    /// Merge the shard folders of a Monte Carlo campaign into the unsharded campaign's files.
    Merge(commands::merge::MergeArgs),
    /// List the built-in scenarios, or print one as an editable file.
    Presets(commands::presets::PresetsArgs),
    /// Time a scenario's closed loop: controller steps per second, realtime factor.
    Bench(commands::bench::BenchArgs),
    /// Read PX4 rotor geometry: print its effectiveness matrix and the [airframe] section.
    Airframe(commands::airframe::AirframeArgs),
    /// Reproduce the paper's section 5: all runs, figures, and a report with a verdict on each claim.
    Reproduce(commands::reproduce::ReproduceArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(exit::EXIT_BAD_INPUT)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match cli.command {
        Command::Lqr(args) => commands::lqr::run(&args),
        Command::Design(args) => commands::design::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Montecarlo(args) => commands::montecarlo::run(&args),
        Command::Merge(args) => commands::merge::run(&args),
        Command::Presets(args) => commands::presets::run(&args),
        Command::Bench(args) => commands::bench::run(&args),
        Command::Reproduce(args) => commands::reproduce::run(&args),
        Command::Airframe(args) => commands::airframe::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit::code_for(&e))
        }
    }
}
