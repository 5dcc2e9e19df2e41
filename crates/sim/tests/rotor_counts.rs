//! Airframes of four and eight rotors fly in the closed loop: the flight
//! code's mixer is built from their effectiveness matrix (4×N), the plant's
//! torques come from the same airframe, and the LQR + observer designed on
//! the nominal V of eq. 11 holds a hover and settles a step.

use hexadob_sim::run::Sample;
use hexadob_sim::{Scenario, Simulation};

fn run(s: &Scenario) -> Vec<Sample> {
    Simulation::new(s, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap()
        .samples
}

/// The largest |η − r| over samples from `from_s` on, deg.
fn worst_error_after(samples: &[Sample], from_s: f64) -> f64 {
    samples
        .iter()
        .filter(|x| x.t_s >= from_s)
        .flat_map(|x| x.err_deg)
        .fold(0.0, |a: f64, e| a.max(e.abs()))
}

const QUAD: &str = include_str!("../../study/presets/quad-x-250.toml");

/// The paper's vehicle (Table 1) as an octorotor X of the same arm, flown
/// by the tuned LQR + observer of the `hexa-x-550` preset (the weights of
/// `tuned-case3-hover`).
fn octa(extra: &str) -> Scenario {
    Scenario::from_toml_str(&format!(
        "[actuators]\nmodel = \"rotors\"\nspeed_min_rad_s = 800.0\nspeed_max_rad_s = 4000.0\n\
         motor_time_constant_s = 0.03\n[airframe]\nlayout = \"octa-x\"\narm_m = 0.275\n{extra}\n\
         [controller]\nkind = \"lqr+dob\"\n\
         q_diag = [51.29384922, 51.29384922, 32.82806350, 0.25, 0.25, 4.0, 400.0, 400.0, 100.0]\n\
         r_diag = [1.882858886e-13, 1.412144165e-13, 4.707147216e-14]\n\
         observer_bandwidth_rad_s = [64.0, 45.254834, 8.0]\n\
         [simulation]\nduration_s = 10.0\ninitial_attitude_deg = [-1.0, 1.0, 0.0]\n"
    ))
    .unwrap()
}

#[test]
fn the_quad_x_250_holds_its_hover() {
    let s = Scenario::from_toml_str(QUAD).unwrap();
    let samples = run(&s);
    // From a 3° / −2° tilt to level within the settling time, and held there.
    assert!(samples[0].err_deg[0] > 2.9);
    let worst = worst_error_after(&samples, 5.0);
    assert!(worst < 0.05, "{worst} deg after 5 s");
    // Four rotors, each carrying a quarter of m·g: ω² = m·g/(4·b).
    let v = &s.vehicle;
    let hover = (v.mass_kg * v.gravity_m_s2 / (4.0 * v.thrust_coeff_n_s2)).sqrt();
    let last = samples.last().unwrap();
    for (i, w) in last.rotor_speed_rad_s[..4].iter().enumerate() {
        assert!(
            (w - hover).abs() < 0.01 * hover,
            "rotor {}: {w} vs {hover}",
            i + 1
        );
    }
    // Exactly four speeds recorded.
    assert_eq!(last.rotor_speed_rad_s.len(), 4);
}

#[test]
fn the_quad_x_250_settles_a_step() {
    let text = QUAD.replace(
        "attitude_deg = [0.0, 0.0, 0.0]",
        "attitude_deg = [10.0, -5.0, 20.0]",
    );
    let s = Scenario::from_toml_str(&text).unwrap();
    let samples = run(&s);
    // The prefilter (τ = 1 s, eq. 47) shapes the step; the error to the
    // shaped reference stays small, and η reaches the setpoint.
    let worst = worst_error_after(&samples, 0.5);
    assert!(worst < 1.0, "{worst} deg");
    let last = samples.last().unwrap();
    for (j, p) in [10.0, -5.0, 20.0].iter().enumerate() {
        assert!((last.eta_deg[j] - p).abs() < 0.05, "axis {j}: {last:?}");
    }
}

#[test]
fn an_octa_x_holds_its_hover_and_settles_a_step() {
    let samples = run(&octa(""));
    assert!(samples[0].err_deg[1] > 0.99);
    let worst = worst_error_after(&samples, 5.0);
    assert!(worst < 0.05, "{worst} deg after 5 s");
    // All eight speeds recorded, each near the hover share m·g/(8·b).
    let s = octa("");
    let v = &s.vehicle;
    let hover = (v.mass_kg * v.gravity_m_s2 / (8.0 * v.thrust_coeff_n_s2)).sqrt();
    let last = samples.last().unwrap();
    assert_eq!(last.rotor_speed_rad_s.len(), 8);
    for (i, w) in last.rotor_speed_rad_s.iter().enumerate() {
        assert!(
            (w - hover).abs() < 0.02 * hover,
            "rotor {}: {w} vs {hover}",
            i + 1
        );
    }
    let step = run(&octa(
        "[reference]\nkind = \"hover\"\nattitude_deg = [10.0, -5.0, 20.0]\n",
    ));
    let last = step.last().unwrap();
    for (j, p) in [10.0, -5.0, 20.0].iter().enumerate() {
        assert!((last.eta_deg[j] - p).abs() < 0.05, "axis {j}: {last:?}");
    }
}
