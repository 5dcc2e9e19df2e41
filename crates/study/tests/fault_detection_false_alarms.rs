//! The flight code's rotor-loss detector (`controller.fault_handling =
//! "observer"`) raises no false alarm over the whole run of the paper's
//! nominal and gusty scenarios: the paper presets (ideal actuation: no mixer,
//! so nothing the detector could isolate) and the tuned presets, which fly the
//! same missions on rotors with limits and lag, torque gusts and sensor noise
//! (where the detector does run, every step).

use hexadob_sim::faults::FaultHandling;
use hexadob_sim::{Scenario, Simulation};
use hexadob_study::presets::find;

fn detections(name: &str) -> Option<hexadob_sim::metrics::FaultMetrics> {
    let mut s: Scenario = find(name).unwrap().scenario().unwrap();
    assert!(s.fault.is_empty(), "{name} has faults");
    s.controller.fault_handling = FaultHandling::Observer;
    let out = Simulation::new(&s, &[])
        .unwrap()
        .run(false, |_| {})
        .unwrap();
    assert_eq!(
        out.metrics.steps,
        (s.simulation.duration_s * s.controller.rate_hz).round() as u64,
        "{name}: the whole run"
    );
    out.metrics.fault
}

#[test]
fn no_false_alarm_on_the_tuned_rotor_scenarios() {
    for name in [
        "tuned-case2-hover",
        "tuned-case2-aggressive",
        "tuned-case3-hover",
        "tuned-case3-aggressive",
        "hexa-x-550",
    ] {
        assert_eq!(detections(name), None, "{name}");
    }
}

#[test]
fn no_false_alarm_on_the_paper_scenarios() {
    for name in [
        "paper-case1-hover",
        "paper-case1-aggressive",
        "paper-case2-hover",
        "paper-case2-aggressive",
        "paper-case3-hover",
        "paper-case3-aggressive",
    ] {
        assert_eq!(detections(name), None, "{name}");
    }
}
