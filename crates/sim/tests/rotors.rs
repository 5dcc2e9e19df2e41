//! Rotor limits and the exact first-order motor lag.

use approx::assert_relative_eq;
use hexadob_sim::rotors::{RotorBank, RotorSettings};

fn settings(tau_s: f64) -> RotorSettings {
    RotorSettings {
        speed_min_rad_s: 100.0,
        speed_max_rad_s: 4000.0,
        motor_time_constant_s: tau_s,
    }
}

#[test]
fn lag_follows_the_closed_form_solution() {
    let tau = 0.05;
    let w0 = [1000.0, 1500.0, 2000.0, 2500.0, 3000.0, 3500.0];
    let mut bank = RotorBank::new(settings(tau), w0).unwrap();
    let cmd_speed = [3000.0, 1000.0, 2000.0, 4000.0, 200.0, 3500.0];
    bank.command(&cmd_speed.map(|w| w * w));
    assert_eq!(bank.clamped(), [false; 6]);
    // Within the interval: ω(s) = ω_c + (ω0 − ω_c) e^{−s/τ}, queried analytically.
    for s in [0.0, 0.001, 0.01, 0.05, 0.2] {
        let got = bank.omega_sq_at(s);
        for i in 0..6 {
            let w = cmd_speed[i] + (w0[i] - cmd_speed[i]) * (-s / tau).exp();
            assert_relative_eq!(got[i], w * w, max_relative = 1e-14);
        }
    }
    // Advancing in 100 steps of 1 ms lands on the same closed form at 0.1 s.
    for _ in 0..100 {
        bank.advance(0.001);
    }
    let at = bank.speed_rad_s();
    for i in 0..6 {
        let w = cmd_speed[i] + (w0[i] - cmd_speed[i]) * (-0.1 / tau).exp();
        assert_relative_eq!(at[i], w, max_relative = 1e-12);
    }
    // A new command starts a new exponential from where the speed is.
    bank.command(&[1000.0_f64.powi(2); 6]);
    let w = bank.speed_at(0.02);
    assert_relative_eq!(
        w[0],
        1000.0 + (at[0] - 1000.0) * (-0.4_f64).exp(),
        max_relative = 1e-14
    );
}

#[test]
fn no_lag_means_the_speed_is_the_command_at_once() {
    let mut bank = RotorBank::uniform(settings(0.0), 2000.0_f64.powi(2)).unwrap();
    assert_eq!(bank.speed_rad_s(), [2000.0; 6]);
    bank.command(&[9.0e6; 6]);
    // Already at the first RK4 stage (elapsed 0) and throughout the interval.
    assert_eq!(bank.omega_sq_at(0.0), [9.0e6; 6]);
    assert_eq!(bank.omega_sq_at(5e-4), [9.0e6; 6]);
    bank.advance(0.001);
    assert_eq!(bank.omega_sq_rad2_s2(), [9.0e6; 6]);
}

#[test]
fn commands_are_clamped_to_the_limits_and_recorded() {
    let mut bank = RotorBank::uniform(settings(0.0), 1.0e6).unwrap();
    bank.command(&[
        -5.0,
        50.0_f64.powi(2),
        2.0e6,
        5000.0_f64.powi(2),
        f64::NAN,
        f64::INFINITY,
    ]);
    assert_eq!(bank.clamped(), [true, true, false, true, true, true]);
    assert!(bank.any_clamped());
    let c = bank.commanded_omega_sq_rad2_s2();
    assert_eq!(c, [1.0e4, 1.0e4, 2.0e6, 1.6e7, 1.0e4, 1.6e7]);
    bank.advance(0.01);
    assert_eq!(bank.omega_sq_rad2_s2(), c);
    // Inside the limits again: nothing recorded.
    bank.command(&[1.0e6; 6]);
    assert!(!bank.any_clamped());
    // Initial speeds are limited too.
    let b = RotorBank::new(settings(0.0), [0.0, 10.0, 5000.0, 200.0, 300.0, 400.0]).unwrap();
    assert_eq!(b.speed_rad_s(), [100.0, 100.0, 4000.0, 200.0, 300.0, 400.0]);
}

#[test]
fn settings_validation_names_the_field() {
    assert_eq!(RotorSettings::default().validate(), Ok(()));
    let msg = |s: RotorSettings| s.validate().map_err(|e| e.to_string()).err();
    assert_eq!(
        msg(RotorSettings {
            speed_min_rad_s: -1.0,
            ..RotorSettings::default()
        })
        .as_deref(),
        Some("rotors.speed_min_rad_s must be non-negative and finite, got -1")
    );
    assert_eq!(
        msg(RotorSettings {
            speed_min_rad_s: 500.0,
            speed_max_rad_s: 500.0,
            motor_time_constant_s: 0.0
        })
        .as_deref(),
        Some("rotors.speed_max_rad_s must be greater than speed_min_rad_s = 500, got 500")
    );
    assert!(msg(RotorSettings {
        speed_max_rad_s: f64::INFINITY,
        ..RotorSettings::default()
    })
    .is_some_and(|m| m.starts_with("rotors.speed_max_rad_s ")));
    assert!(msg(RotorSettings {
        motor_time_constant_s: -0.01,
        ..RotorSettings::default()
    })
    .is_some_and(|m| m.starts_with("rotors.motor_time_constant_s ")));
    assert!(RotorBank::new(settings(-1.0), [0.0; 6]).is_err());
}

#[test]
fn settings_deserialize_with_defaults_and_reject_unknown_keys() {
    use serde::de::value::{Error, MapDeserializer};
    use serde::Deserialize;
    let parse = |pairs: Vec<(&'static str, f64)>| {
        RotorSettings::deserialize(MapDeserializer::<_, Error>::new(pairs.into_iter()))
    };
    let s = parse(vec![("speed_max_rad_s", 5000.0)]).unwrap();
    assert_eq!(
        s,
        RotorSettings {
            speed_max_rad_s: 5000.0,
            ..RotorSettings::default()
        }
    );
    let e = parse(vec![("speed_max", 5000.0)]).unwrap_err().to_string();
    assert!(e.contains("unknown field `speed_max`"), "{e}");
}
