//! INDI against its equations (Paparazzi `stabilization_indi`), step by step
//! by hand: attitude error → rate reference → desired angular acceleration →
//! increment on the filtered actuator state; the actuator model and the
//! measured-rotor-speed path; the G2 yaw term; bad input; settings errors.

use hexadob_control::rivals::{IndiController, IndiSettings};
use hexadob_control::{
    Attitude, Delivered, FlightController, MixerLimits, Reference, RotorGeometry, SensorData,
    SensorEnvelope,
};
use nalgebra::Vector3;
use std::f64::consts::PI;

const T: f64 = 1.0 / 512.0;

fn settings() -> IndiSettings<f64> {
    IndiSettings {
        g1: Vector3::new(2.0e-6, 2.0e-6, 6.0e-9),
        g2_yaw_s: 0.0,
        ref_err_per_s2: Vector3::repeat(600.0),
        ref_rate_per_s: Vector3::repeat(28.0),
        filter_cutoff_hz: 8.0,
        rate_feedback_cutoff_hz: None,
        max_rate_rad_s: Vector3::repeat(6.0),
        actuator_time_constant_s: 0.03,
        u_max: Vector3::new(5.0e7, 5.0e7, 5.0e7),
        geometry: RotorGeometry::hexarotor_eq9(),
        sample_period_s: T,
        envelope: SensorEnvelope::default(),
    }
}

fn level(omega: Vector3<f64>) -> SensorData<f64> {
    SensorData {
        attitude: Attitude::Euler {
            eta_rad: Vector3::zeros(),
        },
        omega_b_rad_s: omega,
        rotor_speed_rad_s: None,
    }
}

/// Paparazzi's Butterworth2LowPass at 8 Hz and 512 Hz: (a0, a1, b0) with
/// tau = 1/(2 pi fc), K = T/(2 tau), p = K^2 + K/Q + 1, Q = 0.7071.
#[allow(clippy::approx_constant)] // Paparazzi's literal Q
fn butterworth() -> (f64, f64, f64) {
    let tau = 1.0 / (2.0 * PI * 8.0);
    let k = T / (2.0 * tau);
    let p = k * k + k / 0.7071 + 1.0;
    (
        2.0 * (k * k - 1.0) / p,
        (k * k - k / 0.7071 + 1.0) / p,
        k * k / p,
    )
}

#[test]
fn two_steps_of_a_roll_setpoint_by_hand() {
    let mut c = IndiController::new(settings()).unwrap();
    let r = Reference::hold(Vector3::new(0.1, 0.0, 0.0), 0.0);

    // Step 1, level and at rest. q_e = (cos 0.05, sin 0.05, 0, 0);
    // rate reference = (600/28) sin 0.05; nu = 28 (rate_ref - 0);
    // filters start at the sample, so the angular acceleration is 0 and the
    // actuator state is 0: u = nu / G1.
    let out1 = c.step(&level(Vector3::zeros()), &r, T);
    let rate_ref = 600.0 / 28.0 * 0.05f64.sin(); // 1.07098 rad/s
    let nu = 28.0 * rate_ref; // 29.9875 rad/s^2
    let d = c.diagnostics();
    assert!((d.rate_reference_rad_s[0] - rate_ref).abs() < 1e-14);
    assert!((d.accel_reference_rad_s2[0] - nu).abs() < 1e-12);
    assert_eq!(d.angular_accel_rad_s2, Vector3::zeros());
    let u1 = nu / 2.0e-6; // 1.49937e7
    assert!((out1.u[0] - u1).abs() < 1e-6);
    assert!(out1.u[1].abs() < 1e-9 && out1.u[2].abs() < 1e-9);
    assert!(out1.flags.is_nominal(), "{:?}", out1.flags);

    // Step 2: the gyro reads 0.05 rad/s of roll.
    // Actuator model: u_act = 0 + a (u1 - 0), a = 1 - exp(-T/0.03) (= 0.0630).
    // Both filters from their all-zero history: y = b0 x; the derivative of
    // the filtered rate is (y0 - y-1)/T = b0 0.05 / T.
    let (_, _, b0) = butterworth();
    let a = 1.0 - (-T / 0.03f64).exp();
    let act_f = b0 * a * u1;
    let accel = b0 * 0.05 / T;
    let out2 = c.step(&level(Vector3::new(0.05, 0.0, 0.0)), &r, T);
    let d = c.diagnostics();
    assert!((d.actuator_filtered[0] - act_f).abs() < 1e-6);
    assert!((d.angular_accel_rad_s2[0] - accel).abs() < 1e-12);
    let nu2 = 28.0 * (rate_ref - 0.05);
    let u2 = act_f + (nu2 - accel) / 2.0e-6;
    assert!((out2.u[0] - u2).abs() < 1e-5, "{} vs {u2}", out2.u[0]);

    // Step 3: history (x-1, x-2) and (y0, y-1) in the difference equation.
    let (a0, _, _) = butterworth();
    let rate_y1 = b0 * 0.05;
    let rate_y2 = b0 * 0.05 + 2.0 * b0 * 0.05 - a0 * rate_y1;
    c.step(&level(Vector3::new(0.05, 0.0, 0.0)), &r, T);
    let accel3 = (rate_y2 - rate_y1) / T;
    assert!((c.diagnostics().angular_accel_rad_s2[0] - accel3).abs() < 1e-11);
}

#[test]
fn measured_rotor_speeds_give_the_actuator_state() {
    let mut c = IndiController::new(settings()).unwrap();
    let w = [1000.0, 1000.0, 1000.0, 1100.0, 1100.0, 1100.0];
    let s = SensorData {
        rotor_speed_rad_s: Some(w),
        ..level(Vector3::zeros())
    };
    let out = c.step(&s, &Reference::hold(Vector3::zeros(), 0.0), T);
    // Eq. 10 written out: u_phi = (w5^2 - w2^2) + (w6^2 + w4^2 - w3^2 - w1^2)/2,
    // u_theta = (w1^2 + w6^2 - w4^2 - w3^2) sqrt3/2, u_psi = w1^2 - w2^2 + w3^2 - w4^2 + w5^2 - w6^2.
    let sq = w.map(|x| x * x);
    let u_act = Vector3::new(
        (sq[4] - sq[1]) + (sq[5] + sq[3] - sq[2] - sq[0]) / 2.0,
        (sq[0] + sq[5] - sq[3] - sq[2]) * 3f64.sqrt() / 2.0,
        sq[0] - sq[1] + sq[2] - sq[3] + sq[4] - sq[5],
    );
    // Level, at rest, zero setpoint: no increment, u = the actuator state.
    assert!((c.diagnostics().actuator_filtered - u_act).norm() < 1e-6);
    assert!((out.u - u_act).norm() < 1e-6);
}

#[test]
fn g2_feeds_the_last_yaw_increment_back() {
    let mut s = settings();
    s.g2_yaw_s = 3.0e-11; // G2_d = G2/T = 1.536e-8, larger than G1_r
    let mut c = IndiController::new(s).unwrap();
    let r = Reference::hold(Vector3::new(0.0, 0.0, 0.001), 0.0);
    let g2d = 3.0e-11 / T;
    let out1 = c.step(&level(Vector3::zeros()), &r, T);
    let nu = 28.0 * (600.0 / 28.0 * 0.0005f64.sin()); // 0.3 rad/s^2
    let du1 = nu / (6.0e-9 + g2d); // 1.40e7, below u_max
    assert!((out1.u[2] - du1).abs() < 1e-9 * du1.abs());
    c.step(&level(Vector3::zeros()), &r, T);
    let d = c.diagnostics();
    // Step 2: v = nu - 0 + G2_d du1, du = v/(G1 + G2_d).
    let du2 = (nu + g2d * du1) / (6.0e-9 + g2d);
    assert!((d.increment[2] - du2).abs() < 1e-9 * du2.abs());
}

#[test]
fn delivered_input_drives_the_actuator_model() {
    let mut c = IndiController::new(settings()).unwrap();
    let r = Reference::hold(Vector3::new(0.1, 0.0, 0.0), 0.0);
    let out = c.step(&level(Vector3::zeros()), &r, T);
    // Only 1e6 of the requested roll input reached the rotors.
    c.delivered(&Delivered {
        u: Vector3::new(1.0e6, out.u[1], out.u[2]),
    });
    let out2 = c.step(&level(Vector3::zeros()), &r, T);
    let (_, _, b0) = butterworth();
    let a = 1.0 - (-T / 0.03f64).exp();
    assert!((c.diagnostics().actuator_filtered[0] - b0 * a * 1.0e6).abs() < 1e-9);
    assert!(out2.flags.actuator_saturated);
    let out3 = c.step(&level(Vector3::zeros()), &r, T);
    assert!(!out3.flags.actuator_saturated);
}

#[test]
fn rate_reference_and_input_bounds_flag() {
    let mut s = settings();
    s.u_max = Vector3::repeat(1.0e6);
    let mut c = IndiController::new(s).unwrap();
    // 1 rad of roll: (600/28) sin 0.5 = 10.3 rad/s, bounded to 6.
    let out = c.step(
        &level(Vector3::zeros()),
        &Reference::hold(Vector3::new(1.0, 0.0, 0.0), 0.0),
        T,
    );
    assert!(out.flags.rate_limited && out.flags.output_limited);
    assert_eq!(c.diagnostics().rate_reference_rad_s[0], 6.0);
    assert_eq!(out.u[0], 1.0e6);
}

#[test]
fn bad_samples_hold_the_output_and_change_nothing() {
    let mut a = IndiController::new(settings()).unwrap();
    let mut b = a;
    let r = Reference::hold(Vector3::new(0.1, -0.1, 0.2), 0.0);
    let good = level(Vector3::new(0.1, 0.2, -0.1));
    a.step(&good, &r, T);
    let first = b.step(&good, &r, T);
    let mut inf = good;
    inf.omega_b_rad_s[2] = f64::INFINITY;
    let held = b.step(&inf, &r, T);
    assert!(held.flags.invalid_input);
    assert_eq!(held.u, first.u);
    let held = b.step(
        &good,
        &Reference::hold(Vector3::new(f64::NAN, 0.0, 0.0), 0.0),
        T,
    );
    assert!(held.flags.invalid_input);
    let held = b.step(&good, &r, f64::NAN);
    assert!(held.flags.invalid_dt);
    assert_eq!(a.step(&good, &r, T), b.step(&good, &r, T));
}

#[test]
fn settings_errors_name_the_field() {
    let mut s = settings();
    s.g1[2] = 0.0;
    let e = IndiController::new(s).unwrap_err();
    assert_eq!((e.field, e.index), ("indi.g1", Some(2)));
    let mut s = settings();
    s.filter_cutoff_hz = 300.0; // above 256 Hz
    assert_eq!(
        IndiController::new(s).unwrap_err().field,
        "indi.filter_cutoff_hz"
    );
    let mut s = settings();
    s.rate_feedback_cutoff_hz = Some(Vector3::new(20.0, -1.0, 20.0));
    assert_eq!(
        IndiController::new(s).unwrap_err().field,
        "indi.rate_feedback_cutoff_hz"
    );
    // In f32 a G1 of 1e-34 would make the increment overflow: refused.
    let s32 = IndiSettings::<f32> {
        g1: Vector3::new(1.0e-34, 2.0e-6, 6.0e-9),
        g2_yaw_s: 0.0,
        ref_err_per_s2: Vector3::repeat(600.0),
        ref_rate_per_s: Vector3::repeat(28.0),
        filter_cutoff_hz: 8.0,
        rate_feedback_cutoff_hz: None,
        max_rate_rad_s: Vector3::repeat(6.0),
        actuator_time_constant_s: 0.03,
        u_max: Vector3::repeat(5.0e7),
        geometry: RotorGeometry::hexarotor_eq9(),
        sample_period_s: T as f32,
        envelope: SensorEnvelope::default(),
    };
    assert_eq!(IndiController::new(s32).unwrap_err().field, "indi.g1");
    // for_airframe: the ideal inner loop s^2 + 2 zeta wn s + wn^2.
    let a = IndiSettings::for_airframe(
        Vector3::new(2.0e-6, 2.0e-6, 6.0e-9),
        RotorGeometry::hexarotor_eq9(),
        &MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
        Vector3::new(10.0, 10.0, 5.0),
        0.8,
        T,
    )
    .unwrap();
    assert_eq!(a.ref_rate_per_s, Vector3::new(16.0, 16.0, 8.0));
    assert_eq!(a.ref_err_per_s2, Vector3::new(200.0, 200.0, 50.0));
}

#[test]
fn attitude_error_takes_the_short_way_round() {
    let mut c = IndiController::new(settings()).unwrap();
    // A yaw setpoint of 2 pi - 0.1 is -0.1 rad away: q_sp has w = cos(pi - 0.05) < 0,
    // the error is wrapped to w >= 0 and its z part is -sin 0.05.
    c.step(
        &level(Vector3::zeros()),
        &Reference::hold(Vector3::new(0.0, 0.0, 2.0 * PI - 0.1), 0.0),
        T,
    );
    let want = -600.0 / 28.0 * 0.05f64.sin();
    assert!((c.diagnostics().rate_reference_rad_s[2] - want).abs() < 1e-12);
}
