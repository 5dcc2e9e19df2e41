//! The scenario format: presets parse, round-trip, and bad input is rejected
//! with an error that names the field.

use hexadob_sim::{Scenario, SimError, Simulation};

const PRESETS: [(&str, &str); 6] = [
    (
        "paper-case1-hover",
        include_str!("../../study/presets/paper-case1-hover.toml"),
    ),
    (
        "paper-case1-aggressive",
        include_str!("../../study/presets/paper-case1-aggressive.toml"),
    ),
    (
        "paper-case2-hover",
        include_str!("../../study/presets/paper-case2-hover.toml"),
    ),
    (
        "paper-case2-aggressive",
        include_str!("../../study/presets/paper-case2-aggressive.toml"),
    ),
    (
        "paper-case3-hover",
        include_str!("../../study/presets/paper-case3-hover.toml"),
    ),
    (
        "paper-case3-aggressive",
        include_str!("../../study/presets/paper-case3-aggressive.toml"),
    ),
];

#[test]
fn paper_presets_parse_and_round_trip() {
    for (name, text) in PRESETS {
        let s = Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        let again = Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
        assert_eq!(again, s, "{name} does not round-trip");
    }
}

#[test]
fn paper_presets_follow_the_paper_and_paper_notes() {
    let c1 = Scenario::from_toml_str(PRESETS[0].1).unwrap();
    assert_eq!(c1.simulation.initial_attitude_deg, [-1.0, 1.0, 0.0]);
    assert_eq!(c1.uncertainty.input_gain_scale, [1.0; 3]);
    assert!(c1.disturbance.sine.is_empty());
    let c3 = Scenario::from_toml_str(PRESETS[5].1).unwrap();
    assert_eq!(c3.uncertainty.input_gain_scale, [1.9; 3]);
    assert_eq!(c3.disturbance.sine[0].amplitude, [70.0, 60.0, 5000.0]);
    assert_eq!(c3.disturbance.sine[0].frequency_rad_s, [1.2, 1.2, 0.5]);
    assert_eq!(c3.controller.observer_bandwidth_rad_s, [1.0, 2.0, 5.0]);
    assert_eq!(
        c3.controller.q_diag,
        [700.0, 700.0, 700.0, 1.0, 1.0, 1.0, 0.002, 0.002, 15.0]
    );
    assert_eq!(c3.reference.amplitude_deg, [20.0, 20.0, 30.0]);
    assert_eq!(c3.reference.period_s, [8.0, 8.0, 16.0]);
    assert_eq!(c3.simulation.duration_s, 30.0);
    // Square waves start at +amplitude and switch at half the period.
    let p0 = c3.reference.setpoint_rad(0.0);
    let p5 = c3.reference.setpoint_rad(5.0);
    assert!((p0[0] - 20f64.to_radians()).abs() < 1e-15);
    assert!((p5[0] + 20f64.to_radians()).abs() < 1e-15);
    assert!((p5[2] - 30f64.to_radians()).abs() < 1e-15);
}

fn error_of(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Ok(_) => panic!("accepted a bad scenario:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The TOML layer names the position, the key and the reason; validation
/// names the field path, the reason and the value. Each case lists the parts
/// its message must contain (the whole message where it is one line).
#[test]
fn bad_scenarios_name_the_field_and_the_reason() {
    let cases: [(&str, &[&str]); 15] = [
        (
            "[vehicle]\nmass_kg = 1.5\nwingspan_m = 2.0\n",
            &[
                "scenario: TOML parse error at line 3, column 1",
                "unknown field `wingspan_m`, expected one of `mass_kg`,",
            ],
        ),
        (
            "[controller]\nkind = \"lqr\"\nq = 3\n",
            &[
                "scenario: TOML parse error at line 3, column 1",
                "unknown field `q`, expected one of `kind`, `q_diag`,",
            ],
        ),
        (
            "[vehicle]\ninertia_kg_m2 = [0.03, -0.1, 0.07]\n",
            &["vehicle.inertia_kg_m2[1] must be positive and finite, got -0.1"],
        ),
        (
            "[vehicle]\nmass_kg = nan\n",
            &["vehicle.mass_kg must be positive and finite, got not a number"],
        ),
        (
            "[simulation]\nduration_s = 0.0\n",
            &["simulation.duration_s must be positive and finite, got 0"],
        ),
        (
            "[reference]\nkind = \"hover\"\nattitude_deg = [0.0, 90.0, 0.0]\n",
            &["reference.attitude_deg[1] asks for a pitch of 90 deg, at or beyond the 80 deg limit"],
        ),
        (
            "[reference]\nkind = \"square\"\namplitude_deg = [20.0, 85.0, 30.0]\n",
            &["reference.amplitude_deg[1] asks for a pitch of 85 deg, at or beyond the 80 deg limit"],
        ),
        (
            "[controller]\nr_diag = [1000.0, 0.0, 1000.0]\n",
            &["controller.r_diag[1] must be positive and finite (r is positive definite), got 0"],
        ),
        (
            "[controller]\nkind = \"mpc\"\n",
            &[
                "scenario: TOML parse error at line 2, column 8",
                "unknown variant `mpc`, expected one of `lqr`, `lqr+dob`, `pid`",
            ],
        ),
        (
            "[simulation]\nduration_s = 1.0\nplant_steps_per_control = 0\n",
            &["simulation.plant_steps_per_control must be between 1 and 1000, got 0"],
        ),
        (
            "[actuators]\nmodel = \"rotors\"\nspeed_max_rad_s = 2000.0\n",
            &["actuators.speed_max_rad_s the rotor range [0, 2000] rad/s must contain the hover speed 2946.51 rad/s"],
        ),
        (
            "[uncertainty]\ninput_gain_scale = [1.9, -1.0, 1.9]\n",
            &["uncertainty.input_gain_scale[1] must be positive and finite, got -1"],
        ),
        (
            "[sensors]\ngyro_noise_std_rad_s = [0.0, -0.1, 0.0]\n",
            &["sensors.gyro_noise_std_rad_s[1] must be non-negative and finite, got -0.1"],
        ),
        (
            "[[disturbance.sine]]\namplitude = [1.0, 1.0]\nfrequency_rad_s = [1.0, 1.0, 1.0]\n",
            &[
                "scenario: TOML parse error at line 2, column 13",
                "amplitude = [1.0, 1.0]",
                "disturbance.sine[].amplitude: expected exactly 3 entries, got 2",
            ],
        ),
        (
            "name = \"x\"\n[simulation\n",
            &[
                "scenario: TOML parse error at line 2, column 12",
                "unclosed table, expected `]`",
            ],
        ),
    ];
    for (text, parts) in cases {
        let e = error_of(text);
        for part in parts {
            assert!(
                e.contains(part),
                "error for\n{text}\ndoes not say `{part}`:\n{e}"
            );
        }
        // A one-line message is exactly what the case lists.
        if !e.contains('\n') {
            assert_eq!(parts.len(), 1, "{e}");
            assert!(e.starts_with(parts[0]), "{e}");
        }
    }
}

#[test]
fn a_run_that_leaves_the_valid_region_stops_with_when_and_why() {
    // A 2 N·m pitch torque against the literal paper design (poles near 1e-3
    // rad/s) tips the vehicle over within seconds.
    let s = Scenario::from_toml_str(
        r#"
        [disturbance]
        entry = "torque"
        [[disturbance.constant]]
        value = [0.0, 2.0, 0.0]
        [controller]
        kind = "lqr"
        [simulation]
        duration_s = 10.0
        "#,
    )
    .unwrap();
    let mut sim = Simulation::new(&s, &[]).unwrap();
    match sim.run(false, |_| {}) {
        Err(SimError::Diverged { t_s, reason }) => {
            assert!(t_s > 0.0 && t_s < 10.0);
            assert!(reason.contains("pitch"), "{reason}");
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn a_body_rate_beyond_the_flight_codes_envelope_is_a_divergence_at_the_step_it_happens() {
    // A 5 N·m roll torque against the literal paper design spins the vehicle
    // up about its roll axis alone (pitch and yaw stay exactly 0, so only
    // the roll rate can leave the envelope), past the 100 rad/s the flight
    // code accepts.
    let run = |duration_s: f64| {
        let text = format!(
            r#"
            [disturbance]
            entry = "torque"
            [[disturbance.constant]]
            value = [5.0, 0.0, 0.0]
            [controller]
            kind = "lqr"
            [simulation]
            duration_s = {duration_s}
            settle_time_s = 0.0
            "#
        );
        let s = Scenario::from_toml_str(&text).unwrap();
        Simulation::new(&s, &[]).unwrap().run(false, |_| {})
    };
    let t_s = match run(10.0) {
        Err(SimError::Diverged { t_s, reason }) => {
            assert!(reason.starts_with("body rate reached "), "{reason}");
            assert!(
                reason.contains("beyond the 100 rad/s of the flight code's input envelope"),
                "{reason}"
            );
            t_s
        }
        other => panic!("expected divergence, got {other:?}"),
    };
    // Reported at the end of the step whose state first left the envelope:
    // one step less ends normally, exactly that many diverges at that time.
    let h_s = 1e-3;
    assert!(t_s > 0.1 && t_s < 10.0, "{t_s}");
    let shorter = run(t_s - h_s);
    assert!(shorter.is_ok(), "{shorter:?}");
    match run(t_s) {
        Err(SimError::Diverged { t_s: again, .. }) => assert_eq!(again, t_s),
        other => panic!("expected divergence at {t_s} s, got {other:?}"),
    }
}
