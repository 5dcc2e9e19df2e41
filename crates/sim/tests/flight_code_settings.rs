//! The scenario's settings reach the flight code and are refused, naming the
//! scenario's field, where the flight code would overflow in use: a mass
//! whose hover collective u_T = m·g/b is not a finite number in the
//! controller's precision (before, the controller rejected every sample of
//! the run as non-finite and the run "succeeded" with u = 0).

use hexadob_sim::{Scenario, SimError, Simulation};

fn case3(mass_kg: f64, precision: &str) -> Scenario {
    let text = include_str!("../../study/presets/paper-case3-hover.toml")
        .replace("mass_kg = 1.52", &format!("mass_kg = {mass_kg:e}"))
        .replace(
            "precision = \"f64\"",
            &format!("precision = \"{precision}\""),
        );
    Scenario::from_toml_str(&text).unwrap()
}

#[test]
fn a_mass_whose_hover_collective_overflows_is_refused() {
    for (mass_kg, precision) in [(1e308, "f64"), (1e33, "f32")] {
        let s = case3(mass_kg, precision);
        assert_eq!(s.vehicle.mass_kg, mass_kg);
        match Simulation::new(&s, &[]) {
            Err(SimError::InvalidParameter { field, reason }) => {
                assert_eq!(field, "vehicle.mass_kg");
                assert!(reason.contains(precision), "{reason}");
            }
            Err(e) => panic!("{precision}: wrong error {e}"),
            Ok(_) => panic!("{precision}: mass {mass_kg:e} kg accepted"),
        }
    }
    // In f64 the f32 case is representable, and runs.
    let mut short = case3(1e33, "f64");
    short.simulation.duration_s = 0.01;
    let mut sim = Simulation::new(&short, &[]).unwrap();
    assert!(sim.run(false, |_| {}).is_ok());
}

#[test]
fn the_scenario_rate_is_the_flight_code_design_rate() {
    // A scenario at 100 Hz steps the flight code with h = 10 ms, far beyond
    // the longest step (4 ms) of a controller designed for the 1 kHz
    // default: the design rate must come from the scenario.
    use hexadob_control::{Attitude, Measurement, Reference};
    use hexadob_sim::controllers::FlightController;
    use nalgebra::Vector3;
    let text = include_str!("../../study/presets/paper-case3-hover.toml")
        .replace("rate_hz = 1000.0", "rate_hz = 100.0");
    let scenario = Scenario::from_toml_str(&text).unwrap();
    let design = hexadob_sim::ControllerDesign::for_scenario(&scenario).unwrap();
    let FlightController::F64(mut c) = FlightController::new(&scenario, &design).unwrap() else {
        panic!("an f64 scenario");
    };
    assert_eq!(c.envelope().rate_hz, 100.0);
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.01, 0.0, 0.0),
        },
        omega_b_rad_s: Vector3::zeros(),
    };
    let cmd = c.step(&m, &Reference::hold(Vector3::zeros(), 5.2e7), 0.01);
    assert!(cmd.flags.is_nominal(), "{:?}", cmd.flags);
}

#[test]
fn setpoints_and_rates_outside_the_flight_code_envelope_are_refused() {
    // Yaw 400 deg would be rejected by the controller on every sample
    // (|angle| <= 2 pi), and so would an initial rate beyond 100 rad/s: the
    // run would fly the safe idle.
    let hover = include_str!("../../study/presets/paper-case3-hover.toml");
    let aggressive = include_str!("../../study/presets/paper-case3-aggressive.toml");
    for (text, field) in [
        (
            hover.replacen(
                "attitude_deg = [0.0, 0.0, 0.0]",
                "attitude_deg = [0.0, 0.0, 400.0]",
                1,
            ),
            "reference.attitude_deg[2]",
        ),
        (
            aggressive.replace(
                "amplitude_deg = [20.0, 20.0, 30.0]",
                "amplitude_deg = [20.0, 20.0, 361.0]",
            ),
            "reference.amplitude_deg[2]",
        ),
        (
            hover.replace(
                "initial_attitude_deg = [0.0, 0.0, 0.0]",
                "initial_attitude_deg = [0.0, 0.0, 0.0]\ninitial_rate_deg_s = [6000.0, 0.0, 0.0]",
            ),
            "simulation.initial_rate_deg_s[0]",
        ),
    ] {
        let s = Scenario::from_toml_str(&text).unwrap();
        match Simulation::new(&s, &[]) {
            Err(SimError::InvalidParameter { field: f, reason }) => {
                assert_eq!(f, field, "{reason}");
                assert!(reason.contains("envelope"), "{reason}");
            }
            Err(e) => panic!("{field}: wrong error {e}"),
            Ok(_) => panic!("{field}: accepted"),
        }
    }
    // 359 deg of yaw is inside.
    let text = hover.replacen(
        "attitude_deg = [0.0, 0.0, 0.0]",
        "attitude_deg = [0.0, 0.0, 359.0]",
        1,
    );
    assert!(Simulation::new(&Scenario::from_toml_str(&text).unwrap(), &[]).is_ok());
}
