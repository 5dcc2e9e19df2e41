//! `[[fault]]`: rotor faults injected into the plant, refused with the field
//! named when they cannot apply, and what the rotors then do.

use hexadob_sim::{Scenario, Simulation};

/// The paper's hexarotor hovering with rotors, flown by the tuned LQR +
/// observer of `tuned-case3-hover`.
fn hover(faults: &str) -> Result<Scenario, String> {
    Scenario::from_toml_str(&format!(
        "[actuators]\nmodel = \"rotors\"\nspeed_min_rad_s = 1000.0\nspeed_max_rad_s = 4170.0\n\
         [controller]\nkind = \"lqr+dob\"\n\
         q_diag = [51.29384922, 51.29384922, 32.82806350, 0.25, 0.25, 4.0, 400.0, 400.0, 100.0]\n\
         r_diag = [1.882858886e-13, 1.412144165e-13, 4.707147216e-14]\n\
         observer_bandwidth_rad_s = [64.0, 45.254834, 8.0]\n\
         [simulation]\nduration_s = 2.0\n{faults}"
    ))
    .map_err(|e| e.to_string())
}

#[test]
fn faults_that_cannot_apply_are_refused_naming_the_field() {
    let cases = [
        (
            "rotor = 7\ntime_s = 1.0\nkind = \"off\"\n",
            "fault[0].rotor",
            "rotors 1 to 6",
        ),
        (
            "rotor = 0\ntime_s = 1.0\nkind = \"off\"\n",
            "fault[0].rotor",
            "rotors 1 to 6",
        ),
        (
            "rotor = 1\ntime_s = -1.0\nkind = \"off\"\n",
            "fault[0].time_s",
            "non-negative",
        ),
        (
            "rotor = 1\ntime_s = 1.0\nkind = \"efficiency\"\nefficiency = 1.5\n",
            "fault[0].efficiency",
            "[0, 1]",
        ),
        (
            "rotor = 1\ntime_s = 1.0\nkind = \"efficiency\"\n",
            "fault[0].efficiency",
            "is needed",
        ),
        (
            "rotor = 1\ntime_s = 1.0\nkind = \"stuck\"\n",
            "fault[0].stuck_speed_rad_s",
            "is needed",
        ),
        (
            "rotor = 1\ntime_s = 1.0\nkind = \"stuck\"\nstuck_speed_rad_s = 5000.0\n",
            "fault[0].stuck_speed_rad_s",
            "rotor limits",
        ),
        (
            "rotor = 1\ntime_s = 1.0\nkind = \"off\"\nefficiency = 0.5\n",
            "fault[0].efficiency",
            "kind = \"efficiency\" only",
        ),
    ];
    for (entry, field, reason) in cases {
        let e = hover(&format!("[[fault]]\n{entry}")).expect_err(entry);
        assert!(e.contains(field) && e.contains(reason), "{entry}: {e}");
    }
    // The second entry is named by its index.
    let e = hover("[[fault]]\nrotor = 1\ntime_s = 1.0\nkind = \"off\"\n[[fault]]\nrotor = 9\ntime_s = 1.0\nkind = \"off\"\n")
        .unwrap_err();
    assert!(e.contains("fault[1].rotor"), "{e}");
    // Unknown keys and kinds are errors.
    assert!(hover("[[fault]]\nrotor = 1\ntime_s = 1.0\nkind = \"off\"\nspeed = 1.0\n").is_err());
    assert!(hover("[[fault]]\nrotor = 1\ntime_s = 1.0\nkind = \"gone\"\n").is_err());
    // On a quad, rotor 5 does not exist.
    let e = hover("[airframe]\nlayout = \"quad-x\"\narm_m = 0.125\n[[fault]]\nrotor = 5\ntime_s = 1.0\nkind = \"off\"\n")
        .unwrap_err();
    assert!(
        e.contains("fault[0].rotor") && e.contains("rotors 1 to 4"),
        "{e}"
    );
    // Ideal actuation has no rotors to fail.
    let e = Scenario::from_toml_str("[[fault]]\nrotor = 1\ntime_s = 1.0\nkind = \"off\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("fault") && e.contains("actuators.model"), "{e}");
}

#[test]
fn a_rotor_stops_or_sticks_at_its_time_and_a_full_efficiency_changes_nothing() {
    let run = |s: &Scenario| Simulation::new(s, &[]).unwrap().run(true, |_| {}).unwrap();
    let clean = run(&hover("").unwrap());
    // Efficiency 1 multiplies every ω² by exactly 1: the same bits.
    let same = run(&hover(
        "[[fault]]\nrotor = 2\ntime_s = 0.5\nkind = \"efficiency\"\nefficiency = 1.0\n",
    )
    .unwrap());
    assert_eq!(clean.samples, same.samples);
    // Rotor 1 off at 1 s: spinning before, stopped from the first sample at
    // or after 1 s; the attitude, level before, is knocked off.
    let off = run(&hover("[[fault]]\nrotor = 1\ntime_s = 1.0\nkind = \"off\"\n").unwrap());
    for x in &off.samples {
        if x.t_s < 1.0 {
            assert!(x.rotor_speed_rad_s[0] > 1000.0, "{x:?}");
        } else {
            assert_eq!(x.rotor_speed_rad_s[0], 0.0, "{x:?}");
        }
    }
    let before = off
        .samples
        .iter()
        .filter(|x| x.t_s < 1.0)
        .flat_map(|x| x.err_deg)
        .fold(0.0_f64, |a, e| a.max(e.abs()));
    let after = off
        .samples
        .iter()
        .filter(|x| x.t_s >= 1.0)
        .flat_map(|x| x.err_deg)
        .fold(0.0_f64, |a, e| a.max(e.abs()));
    assert!(before < 1e-9 && after > 0.1, "{before} then {after}");
    // Stuck at 2500 rad/s from 1 s.
    let stuck = run(&hover(
        "[[fault]]\nrotor = 3\ntime_s = 1.0\nkind = \"stuck\"\nstuck_speed_rad_s = 2500.0\n",
    )
    .unwrap());
    for x in stuck.samples.iter().filter(|x| x.t_s >= 1.0) {
        assert_eq!(x.rotor_speed_rad_s[2], 2500.0, "{x:?}");
    }
}
