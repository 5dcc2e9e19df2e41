//! Linear ADRC against its equations, step by step by hand: the first
//! sample's bumpless start, the current discrete ESO (ZOH prediction,
//! correction with L_c) and the Euler ESO, the PD on the estimates, angle
//! wrapping, bounds, the step-size limits and settings errors.

use hexadob_control::rivals::{AdrcController, AdrcSettings, EsoDiscretization};
use hexadob_control::{
    Attitude, Delivered, FlightController, MixerLimits, Reference, RotorGeometry, SensorData,
    SensorEnvelope,
};
use nalgebra::Vector3;

const T: f64 = 0.0025;
const B0: [f64; 3] = [2.0e-6, 2.0e-6, 6.0e-9];

fn settings(discretization: EsoDiscretization) -> AdrcSettings<f64> {
    AdrcSettings {
        observer_bandwidth_rad_s: Vector3::repeat(100.0),
        controller_bandwidth_rad_s: Vector3::repeat(20.0),
        b0: Vector3::from(B0),
        discretization,
        sample_period_s: T,
        disturbance_limit_rad_s2: Vector3::repeat(1.0e4),
        u_max: Vector3::repeat(1.0e9),
        pitch_guard_rad: 80f64.to_radians(),
        envelope: SensorEnvelope::default(),
    }
}

fn at(eta: Vector3<f64>, omega: Vector3<f64>) -> SensorData<f64> {
    SensorData {
        attitude: Attitude::Euler { eta_rad: eta },
        omega_b_rad_s: omega,
        rotor_speed_rad_s: None,
    }
}

fn zero_setpoint() -> Reference<f64> {
    Reference::hold(Vector3::zeros(), 0.0)
}

#[test]
fn current_eso_two_steps_by_hand() {
    let mut c = AdrcController::new(settings(EsoDiscretization::ZohCurrent)).unwrap();
    let y1 = 10f64.to_radians();
    // Step 1: z = (y, W(eta) Omega, 0) = (y1, 0, 0); u = (kp (0 - y1) + kd (0 - 0) - 0)/b0.
    let kp = 400.0; // wc^2
    let kd = 40.0; // 2 wc
    let out1 = c.step(
        &at(Vector3::new(y1, 0.0, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let u0 = -kp * y1; // -69.81 rad/s^2
    assert!((out1.u[0] - u0 / B0[0]).abs() < 1e-6);
    assert!(out1.flags.is_nominal(), "{:?}", out1.flags);

    // Step 2: the vehicle reads y2. Predict with the ZOH model and the input
    // delivered over the step (b0 u = u0), then correct with
    // L_c = (1 - b^3, 1.5/T (1 - b)^2 (1 + b), (1 - b)^3 / T^2), b = exp(-wo T).
    let y2 = y1 - 0.0002;
    let p1 = y1 + T * T / 2.0 * u0;
    let p2 = T * u0;
    let p3 = 0.0;
    let b = (-100.0 * T).exp(); // 0.7788
    let l = [
        1.0 - b * b * b,
        1.5 / T * (1.0 - b).powi(2) * (1.0 + b),
        (1.0 - b).powi(3) / (T * T),
    ];
    let innovation = y2 - p1;
    let z = [
        p1 + l[0] * innovation,
        p2 + l[1] * innovation,
        p3 + l[2] * innovation,
    ];
    let out2 = c.step(
        &at(Vector3::new(y2, 0.0, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let d = c.diagnostics();
    assert!((d.z1_rad[0] - z[0]).abs() < 1e-15);
    assert!((d.z2_rad_s[0] - z[1]).abs() < 1e-12);
    assert!((d.z3_rad_s2[0] - z[2]).abs() < 1e-9);
    let u = (kp * (0.0 - z[0]) + kd * (0.0 - z[1]) - z[2]) / B0[0];
    assert!(
        (out2.u[0] - u).abs() < 1e-6 * u.abs(),
        "{} vs {u}",
        out2.u[0]
    );
}

#[test]
fn euler_eso_step_by_hand() {
    let mut c = AdrcController::new(settings(EsoDiscretization::Euler)).unwrap();
    let y1 = 0.05;
    let out1 = c.step(
        &at(Vector3::new(0.0, y1, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let u0 = -400.0 * y1;
    assert!((out1.u[1] - u0 / B0[1]).abs() < 1e-6);
    // Step 2: z+ = z + T (A z + B u + L (y1 - z1)), L = (3 wo, 3 wo^2, wo^3);
    // y1 - z1 = 0 and z2 = z3 = 0 at step 1: z = (y1, T u0, 0).
    c.step(
        &at(Vector3::new(0.0, 0.049, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let d = c.diagnostics();
    assert!((d.z1_rad[1] - y1).abs() < 1e-15);
    assert!((d.z2_rad_s[1] - T * u0).abs() < 1e-15);
    assert_eq!(d.z3_rad_s2[1], 0.0);
    // Step 3 uses y2 = 0.049: innovation y2 - z1 = -0.001.
    c.step(
        &at(Vector3::new(0.0, 0.048, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let u2 = -400.0 * y1 - 40.0 * (T * u0);
    let e = 0.049 - y1;
    let d = c.diagnostics();
    assert!((d.z1_rad[1] - (y1 + T * (T * u0) + T * 300.0 * e)).abs() < 1e-15);
    assert!((d.z2_rad_s[1] - (T * u0 + T * u2 + T * 3.0e4 * e)).abs() < 1e-12);
    assert!((d.z3_rad_s2[1] - T * 1.0e6 * e).abs() < 1e-12);
}

#[test]
fn first_sample_starts_the_eso_at_the_measured_rate() {
    let mut c = AdrcController::new(settings(EsoDiscretization::ZohCurrent)).unwrap();
    // Level: W(0) = I, so z2 = Omega.
    let omega = Vector3::new(0.3, -0.2, 0.1);
    let out = c.step(&at(Vector3::zeros(), omega), &zero_setpoint(), T);
    assert_eq!(c.diagnostics().z2_rad_s, omega);
    for i in 0..3 {
        assert!((out.u[i] - (-40.0 * omega[i]) / B0[i]).abs() < 1e-6 * out.u[i].abs());
    }
}

#[test]
fn yaw_through_pi_behaves_as_away_from_it() {
    // The same motion, once around 0.5 rad and once across +pi.
    let mut away = AdrcController::new(settings(EsoDiscretization::ZohCurrent)).unwrap();
    let mut across = away;
    let dpsi = [0.0, 0.0232, 0.05, 0.071];
    for (k, d) in dpsi.iter().enumerate() {
        let a = away.step(
            &at(Vector3::new(0.0, 0.0, 0.5 + d), Vector3::zeros()),
            &Reference::hold(Vector3::new(0.0, 0.0, 0.5), 0.0),
            T,
        );
        let raw = 3.13 + d;
        let wrapped = if raw > std::f64::consts::PI {
            raw - 2.0 * std::f64::consts::PI
        } else {
            raw
        };
        let b = across.step(
            &at(Vector3::new(0.0, 0.0, wrapped), Vector3::zeros()),
            &Reference::hold(Vector3::new(0.0, 0.0, 3.13), 0.0),
            T,
        );
        assert!(
            (a.u[2] - b.u[2]).abs() < 1e-6 * (1.0 + a.u[2].abs()),
            "step {k}: {} vs {}",
            a.u[2],
            b.u[2]
        );
    }
}

#[test]
fn eso_uses_the_delivered_input_and_bounds_its_states() {
    let mut s = settings(EsoDiscretization::ZohCurrent);
    s.disturbance_limit_rad_s2 = Vector3::repeat(1.0);
    let mut c = AdrcController::new(s).unwrap();
    let out = c.step(
        &at(Vector3::new(0.1, 0.0, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    // The rotors delivered nothing: the prediction must use u = 0.
    c.delivered(&Delivered {
        u: Vector3::zeros(),
    });
    let y2 = 0.1;
    let out2 = c.step(
        &at(Vector3::new(y2, 0.0, 0.0), Vector3::zeros()),
        &zero_setpoint(),
        T,
    );
    let d = c.diagnostics();
    // With b0 u = 0 and y unchanged the prediction is y: no innovation, z = (0.1, 0, 0).
    assert!((d.z1_rad[0] - 0.1).abs() < 1e-15 && d.z2_rad_s[0].abs() < 1e-15);
    assert!(out2.flags.actuator_saturated);
    let _ = out;
    // A disturbance the model does not know: the vehicle accelerates alone.
    let mut y = 0.1;
    let mut hit = false;
    for k in 0..20 {
        y += 1e-4 * f64::from(k);
        let o = c.step(
            &at(Vector3::new(y, 0.0, 0.0), Vector3::zeros()),
            &zero_setpoint(),
            T,
        );
        c.delivered(&Delivered {
            u: Vector3::zeros(),
        });
        hit |= o.flags.state_limited;
        assert!(c.diagnostics().z3_rad_s2[0].abs() <= 1.0);
    }
    assert!(hit);
}

#[test]
fn step_sizes_beyond_the_limits_are_refused_without_state_change() {
    let mut a = AdrcController::new(settings(EsoDiscretization::ZohCurrent)).unwrap();
    let mut b = a;
    let s = at(Vector3::new(0.1, -0.1, 0.2), Vector3::new(0.1, 0.0, 0.0));
    a.step(&s, &zero_setpoint(), T);
    b.step(&s, &zero_setpoint(), T);
    // wc dt = 20 * 0.06 = 1.2 > 1: refused.
    let held = b.step(&s, &zero_setpoint(), 0.06);
    assert!(held.flags.invalid_dt);
    let mut nan = s;
    nan.attitude = Attitude::Euler {
        eta_rad: Vector3::new(0.0, f64::NAN, 0.0),
    };
    assert!(b.step(&nan, &zero_setpoint(), T).flags.invalid_input);
    assert_eq!(
        a.step(&s, &zero_setpoint(), T),
        b.step(&s, &zero_setpoint(), T)
    );
    // A different but admissible step is taken with re-formed coefficients.
    let o = b.step(&s, &zero_setpoint(), 0.004);
    assert!(!o.flags.invalid_dt);
}

#[test]
fn settings_errors_name_the_field() {
    let mut s = settings(EsoDiscretization::Euler);
    s.observer_bandwidth_rad_s[1] = 900.0; // wo T = 2.25
    let e = AdrcController::new(s).unwrap_err();
    assert_eq!(
        (e.field, e.index),
        ("adrc.observer_bandwidth_rad_s", Some(1))
    );
    // The same bandwidth is fine for the current ESO (poles at exp(-wo T)).
    let mut s = settings(EsoDiscretization::ZohCurrent);
    s.observer_bandwidth_rad_s[1] = 900.0;
    AdrcController::new(s).unwrap();
    let mut s = settings(EsoDiscretization::ZohCurrent);
    s.controller_bandwidth_rad_s[2] = 500.0; // wc T = 1.25
    let e = AdrcController::new(s).unwrap_err();
    assert_eq!(
        (e.field, e.index),
        ("adrc.controller_bandwidth_rad_s", Some(2))
    );
    let mut s = settings(EsoDiscretization::ZohCurrent);
    s.b0[0] = -1.0;
    assert_eq!(AdrcController::new(s).unwrap_err().field, "adrc.b0");
    // f32: b0 = 1e-36 would overflow u.
    let s32 = AdrcSettings::<f32> {
        observer_bandwidth_rad_s: Vector3::repeat(100.0),
        controller_bandwidth_rad_s: Vector3::repeat(20.0),
        b0: Vector3::new(1.0e-36, 2.0e-6, 6.0e-9),
        discretization: EsoDiscretization::ZohCurrent,
        sample_period_s: 0.0025,
        disturbance_limit_rad_s2: Vector3::repeat(1.0e4),
        u_max: Vector3::repeat(1.0e9),
        pitch_guard_rad: 1.3,
        envelope: SensorEnvelope::default(),
    };
    assert_eq!(AdrcController::new(s32).unwrap_err().field, "adrc.b0");
    let a = AdrcSettings::for_airframe(
        Vector3::from(B0),
        &RotorGeometry::hexarotor_eq9(),
        &MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
        Vector3::repeat(10.0),
        Vector3::repeat(50.0),
        T,
    )
    .unwrap();
    AdrcController::new(a).unwrap();
}
