//! `hexadob airframe --px4-params FILE [--json] [--thrust-coeff-n-s2 X]`:
//! PX4 geometry (an airframe script or a QGroundControl `.params` export) →
//! its effectiveness matrix in PX4's units and the `[airframe]` section to
//! paste into a scenario (SI with `--thrust-coeff-n-s2`), as
//! [`hexadob_report::airframe_summary`] writes them.
//!
//! `hexadob airframe --survivability [--preset NAME] [--json]`: the
//! single-failure survivability of every named layout with the vehicle and
//! rotor range of a preset (default hexa-x-550).

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use hexadob_report::airframe_summary;
use hexadob_sim::px4_params::{read_px4_params, MAX_PX4_PARAMS_BYTES};
use hexadob_sim::survivability::layout_table;

use crate::exit::{bad_input, bad_input_error};
use crate::stdout::print;
use hexadob_report::folder::input::read_text_capped;

/// Arguments of `hexadob airframe`.
#[derive(Debug, Args)]
pub struct AirframeArgs {
    /// A PX4 airframe script (`param set[-default] CA_ROTOR...`) or a QGroundControl `.params` export.
    #[arg(long, value_name = "FILE", required_unless_present = "survivability")]
    pub px4_params: Option<PathBuf>,
    /// Print, for every named layout, which single rotor failures leave hover with full
    /// attitude control (the available control authority index, with and without yaw).
    #[arg(long, conflicts_with = "px4_params")]
    pub survivability: bool,
    /// With --survivability: the preset whose vehicle and rotor range are used (default hexa-x-550).
    #[arg(long, value_name = "NAME", requires = "survivability")]
    pub preset: Option<String>,
    /// Print JSON (`effectiveness`: 6 rows x N columns) instead of text.
    #[arg(long)]
    pub json: bool,
    /// SI thrust coefficient of rotor 0, N per (rad/s)^2: writes the `[airframe]` section in SI
    /// (each rotor's coefficient scaled by its CT over rotor 0's).
    #[arg(long, value_name = "X", requires = "px4_params")]
    pub thrust_coeff_n_s2: Option<f64>,
}

/// Runs `hexadob airframe`.
pub fn run(args: &AirframeArgs) -> anyhow::Result<()> {
    let Some(path) = &args.px4_params else {
        return survivability(args);
    };
    if let Some(x) = args.thrust_coeff_n_s2 {
        if !(x.is_finite() && x > 0.0) {
            return Err(bad_input(format!(
                "--thrust-coeff-n-s2 must be positive and finite, got {x}"
            )));
        }
    }
    let text = read_text_capped(path, MAX_PX4_PARAMS_BYTES as u64)
        .map_err(bad_input_error)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let geometry = read_px4_params(&text)
        .map_err(bad_input_error)
        .with_context(|| format!("{}", path.display()))?;
    let out = if args.json {
        airframe_summary::json(&geometry, args.thrust_coeff_n_s2)?
    } else {
        airframe_summary::text(&geometry, args.thrust_coeff_n_s2)?
    };
    print(&out)
}

/// `hexadob airframe --survivability`.
fn survivability(args: &AirframeArgs) -> anyhow::Result<()> {
    let name = args.preset.as_deref().unwrap_or("hexa-x-550");
    let scenario = crate::presets::scenario(name)?;
    let (lo, hi) = (
        scenario.actuators.speed_min_rad_s,
        scenario.actuators.speed_max_rad_s,
    );
    let table = layout_table(&scenario.vehicle, lo, hi).map_err(bad_input_error)?;
    let origin = format!("preset {name}");
    let src = airframe_summary::SurvivabilitySource {
        origin: &origin,
        weight_n: scenario.vehicle.mass_kg * scenario.vehicle.gravity_m_s2,
        speed_range_rad_s: (lo, hi),
    };
    let out = if args.json {
        airframe_summary::survivability_json(&src, &table)?
    } else {
        airframe_summary::survivability_text(&src, &table)
    };
    print(&out)
}
