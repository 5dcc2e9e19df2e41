//! Fuzz target `scenario`: the scenario TOML parser and its validation, the written-out
//! scenario read back, and a short simulation of every scenario that validates.
//!
//! Input: UTF-8 text, a scenario file; after a line `#--- series` the rest is the CSV
//! that every `[[disturbance.series]]` entry reads (a two-sample series without it).
//! The run is cut to at most 100 controller steps of at most 4 plant steps each, so that
//! one input takes milliseconds.
//!
//! Asserted: no panic and no hang anywhere; a scenario that validates is written out
//! (`to_toml_string`) as a file that reads back to the same scenario; a run either fails
//! with an error or succeeds with finite metrics and finite samples.

#![no_main]

use hexadob_sim::{Scenario, Simulation, TimeSeries};
use libfuzzer_sys::fuzz_target;

/// Most controller steps simulated per input.
const MAX_STEPS: f64 = 100.0;
/// Most plant RK4 steps per controller step.
const MAX_PLANT_STEPS: u32 = 4;
/// The series every entry reads when the input has none.
const DEFAULT_SERIES: &str = "t_s,w_phi,w_theta,w_psi\n0,0,0,0\n0.05,10,-20,300\n";

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (toml_text, csv) = match text.split_once("\n#--- series\n") {
        Some((t, c)) => (t, c),
        None => (text, DEFAULT_SERIES),
    };
    let mut scenario = match Scenario::from_toml_str(toml_text) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    // What a run folder holds must read back as the same scenario.
    let written = scenario
        .to_toml_string()
        .expect("a valid scenario serialises");
    let reread = Scenario::from_toml_str(&written)
        .unwrap_or_else(|e| panic!("the written scenario does not read back: {e}\n{written}"));
    assert_eq!(
        reread, scenario,
        "the written scenario reads back differently\n{written}"
    );

    let Ok(series) = TimeSeries::from_csv_str(csv) else {
        return;
    };
    let series = vec![series; scenario.disturbance.series.len()];
    // A short run: few steps (the horizon, gust tables and metric window shrink with it).
    let sim = &mut scenario.simulation;
    let rate_hz = scenario.controller.rate_hz;
    if sim.duration_s * rate_hz > MAX_STEPS {
        sim.duration_s = MAX_STEPS / rate_hz;
        sim.settle_time_s = None;
    }
    sim.plant_steps_per_control = sim.plant_steps_per_control.min(MAX_PLANT_STEPS);
    let mut simulation = match Simulation::new(&scenario, &series) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    match simulation.run(true, |_| {}) {
        Ok(out) => {
            let m = &out.metrics;
            for axis in m.axes.as_array() {
                for x in [
                    axis.max_abs_err_deg,
                    axis.rms_err_deg,
                    axis.ultimate_bound_deg,
                    axis.dob_estimate_rms,
                    axis.delta_rms,
                    axis.max_abs_u,
                ] {
                    assert!(x.is_finite(), "metrics not finite: {m:?}");
                }
            }
            assert!(m.saturation_fraction.is_finite() && m.rotor_limit_fraction.is_finite());
            for s in &out.samples {
                assert!(
                    s.leading_values().iter().all(|x| x.is_finite()),
                    "sample not finite: {s:?}"
                );
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
