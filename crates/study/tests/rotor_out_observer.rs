//! `paper-hexa-rotor-out` and `octa-x-rotor-out`: rotor 1 off at 10 s in
//! hover, the flight code not told (`fault_handling = "observer"`). The bars
//! of the rotor-failure case that they meet, read from `metrics.json`'s
//! `fault`: detection within 100 ms, the right rotor isolated, roll and pitch
//! within 5° after the fault and within 1° from 2 s after it (up to 15 s: the
//! yaw of the hexa spins up without bound, see below), the collective thrust
//! within 5 % of m·g from 0.2 s after the fault; and the same runs with
//! `"none"` worse: short of thrust by the lost rotor's share, and on the hexa
//! several times worse in roll and pitch.
//!
//! Not met, and so not asserted: the thrust in the first 0.2 s (it dips to
//! 0.73 m·g while rotor 1 is lost and not yet isolated) and, on the hexa, a
//! bounded yaw rate: the five rotors left cannot hold yaw at hover, and the
//! plant has no yaw damping, so the yaw rate grows all run (70°/s at 30 s),
//! which also disturbs roll and pitch once ψ wraps (1.07° at 27 s).

use hexadob_sim::faults::FaultHandling;
use hexadob_sim::metrics::FaultMetrics;
use hexadob_sim::{Sample, Scenario, Simulation};
use hexadob_study::presets::find;

fn run(name: &str, handling: FaultHandling, duration_s: f64) -> (FaultMetrics, Vec<Sample>) {
    let mut s: Scenario = find(name).unwrap().scenario().unwrap();
    assert_eq!(s.controller.fault_handling, FaultHandling::Observer);
    assert_eq!(
        (s.fault.len(), s.fault[0].rotor, s.fault[0].time_s),
        (1, 1, 10.0)
    );
    s.controller.fault_handling = handling;
    s.simulation.duration_s = duration_s;
    s.simulation.settle_time_s = Some(12.0);
    let out = Simulation::new(&s, &[]).unwrap().run(true, |_| {}).unwrap();
    (out.metrics.fault.unwrap(), out.samples)
}

/// The least and greatest b·Σω² / (m·g) over samples with t in [from, to).
fn thrust_range_mg(s: &Scenario, samples: &[Sample], from_s: f64, to_s: f64) -> (f64, f64) {
    let v = &s.vehicle;
    let mg = v.mass_kg * v.gravity_m_s2;
    samples
        .iter()
        .filter(|x| x.t_s >= from_s && x.t_s < to_s)
        .map(|x| v.thrust_coeff_n_s2 * x.rotor_speed_rad_s.iter().map(|w| w * w).sum::<f64>() / mg)
        .fold((f64::INFINITY, 0.0), |(lo, hi), t| (lo.min(t), hi.max(t)))
}

/// The bars; returns the roll/pitch bound from 2 s after the fault with
/// `"observer"` and with `"none"`, deg.
fn check(name: &str) -> (f64, f64) {
    let (f, samples) = run(name, FaultHandling::Observer, 15.0);
    let detected = f.detected_at_s.unwrap();
    assert!(
        (10.0..=10.1).contains(&detected),
        "{name}: detected at {detected} s"
    );
    assert_eq!(f.isolated_rotor, Some(1), "{name}");
    let peak = f.attitude_peak_after_deg.unwrap();
    let bound = f.attitude_bound_after_deg.unwrap();
    assert!(peak <= 5.0, "{name}: peak {peak} deg");
    assert!(bound <= 1.0, "{name}: after 2 s {bound} deg");
    let s = find(name).unwrap().scenario().unwrap();
    let (lo, hi) = thrust_range_mg(&s, &samples, 10.2, 15.0);
    assert!(lo >= 0.95 && hi <= 1.05, "{name}: thrust {lo}..{hi} m g");
    // The plant's own figure agrees that thrust was lost at the fault.
    let [lo_all, _] = f.thrust_range_after_mg.unwrap();
    assert!(lo_all < lo, "{name}");

    // Not told and not detecting, the collective stays spread over the lost
    // rotor too: thrust stays short by its share.
    let (none, none_samples) = run(name, FaultHandling::None, 15.0);
    assert_eq!(none.detected_at_s, None, "{name}");
    let (_, none_hi) = thrust_range_mg(&s, &none_samples, 10.2, 15.0);
    assert!(none_hi < 0.95, "{name}: none, thrust up to {none_hi} m g");
    (bound, none.attitude_bound_after_deg.unwrap())
}

#[test]
fn the_paper_hexa_isolates_rotor_1_and_keeps_roll_and_pitch_within_the_bars() {
    let (observer, none) = check("paper-hexa-rotor-out");
    // Five rotors allocated as six: roll and pitch several times worse.
    assert!(none > 2.0 * observer, "none {none}, observer {observer}");
}

#[test]
fn the_octa_x_isolates_rotor_1_and_keeps_roll_and_pitch_within_the_bars() {
    // With "none" the octa's observer alone holds roll and pitch nearly as
    // well (0.23° against 0.14°): seven rotors have the authority, and Δ̂
    // cancels the lost torque; what it cannot give back is the thrust.
    let (observer, none) = check("octa-x-rotor-out");
    assert!(none > observer, "none {none}, observer {observer}");
}
