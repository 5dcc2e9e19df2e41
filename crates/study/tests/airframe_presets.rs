//! The airframe presets: `hexa-x-550` is `tuned-case3-hover` with PX4's
//! hexa-X motor order, so its run is that preset's with the rotors renumbered.

use hexadob_sim::{Scenario, Simulation};
use hexadob_study::presets::find;

fn shortened(name: &str) -> Scenario {
    let mut s = find(name).unwrap().scenario().unwrap();
    s.simulation.duration_s = 3.0;
    s.simulation.settle_time_s = Some(1.5);
    s
}

#[test]
fn hexa_x_550_flies_tuned_case3_hover_with_px4s_rotor_order() {
    let hexa = shortened("hexa-x-550");
    assert!(hexa.airframe.is_some());
    let paper = shortened("tuned-case3-hover");
    let a = Simulation::new(&hexa, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    let b = Simulation::new(&paper, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    // Hexa-x rotor i is eq. 9's rotor map[i] (0-based).
    let map = [1, 4, 5, 2, 0, 3];
    let mut worst_eta: f64 = 0.0;
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for j in 0..3 {
            worst_eta = worst_eta.max((x.eta_deg[j] - y.eta_deg[j]).abs());
        }
        for (i, &p) in map.iter().enumerate() {
            assert!(
                (x.rotor_speed_rad_s[i] - y.rotor_speed_rad_s[p]).abs() < 1e-6,
                "t = {}: rotor {}",
                x.t_s,
                i + 1
            );
        }
    }
    // The same flight to rounding (the matrix and eq. 9 round differently).
    assert!(worst_eta < 1e-9, "{worst_eta}");
    // And it is a flight: the gusts move the attitude.
    let moved = a
        .samples
        .iter()
        .map(|s| s.eta_deg[0].abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-3, "{moved}");
}
