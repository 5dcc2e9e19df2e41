//! `hexa-x-rotor-out-known`: hexa-X hovering, rotor 1 off at 10 s, the
//! controller told of it. The bars of the rotor-failure case that it meets:
//! roll and pitch within 5° after the fault and within 1° from 2 s after it;
//! and the same run with the controller not told is worse in roll.

use hexadob_sim::faults::FaultHandling;
use hexadob_sim::{Sample, Scenario, Simulation};
use hexadob_study::presets::find;

fn run(handling: FaultHandling) -> Vec<Sample> {
    let mut s: Scenario = find("hexa-x-rotor-out-known").unwrap().scenario().unwrap();
    assert_eq!(s.controller.fault_handling, FaultHandling::Known);
    assert_eq!(
        (s.fault.len(), s.fault[0].rotor, s.fault[0].time_s),
        (1, 1, 10.0)
    );
    s.controller.fault_handling = handling;
    s.simulation.duration_s = 14.0;
    s.simulation.settle_time_s = Some(12.0);
    Simulation::new(&s, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap()
        .samples
}

/// The largest |roll| and |pitch| error, deg, over samples with t ≥ `from_s`.
fn worst_roll_pitch_deg(samples: &[Sample], from_s: f64) -> f64 {
    samples
        .iter()
        .filter(|s| s.t_s >= from_s)
        .map(|s| s.err_deg[0].abs().max(s.err_deg[1].abs()))
        .fold(0.0, f64::max)
}

#[test]
fn told_of_rotor_1_the_hexa_keeps_roll_and_pitch_within_the_bars() {
    let known = run(FaultHandling::Known);
    // Rotor 1 stopped from 10 s on, in the plant.
    let last = known.last().unwrap();
    assert_eq!(last.rotor_speed_rad_s[0], 0.0);
    let peak = worst_roll_pitch_deg(&known, 10.0);
    let after_2_s = worst_roll_pitch_deg(&known, 12.0);
    assert!(peak <= 5.0, "peak {peak} deg");
    assert!(after_2_s <= 1.0, "after 2 s {after_2_s} deg");
    let none = run(FaultHandling::None);
    let peak_none = worst_roll_pitch_deg(&none, 10.0);
    assert!(
        peak_none > 2.0 * peak,
        "none {peak_none} deg, known {peak} deg"
    );
}
