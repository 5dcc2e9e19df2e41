//! The PX4 port against PX4's equations: single steps computed by hand, and
//! a recorded 80-step sequence (attitudes, gyro rates, setpoints, allocator
//! caps) whose expected outputs were computed independently by
//! `tests/reference/px4_reference.py` (plain Python, PX4's equations) and
//! stored in `tests/reference/px4_sequence.csv`.

use hexadob_control::rivals::{px4_torque_scale, Px4Controller, Px4Params, Px4Settings};
use hexadob_control::{
    Attitude, Delivered, FlightController, Real, Reference, RotorGeometry, SensorData,
    SensorEnvelope,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::f64::consts::PI;

const DT: f64 = 1.0 / 400.0;

fn settings<T: Real>(params: Px4Params<T>) -> Px4Settings<T> {
    Px4Settings {
        params,
        torque_scale: px4_torque_scale(&RotorGeometry::hexarotor_eq9(), T::lit(4000.0)).unwrap(),
        sample_period_s: T::lit(DT),
        envelope: SensorEnvelope::default(),
    }
}

fn sensors(q: UnitQuaternion<f64>, omega: Vector3<f64>) -> SensorData<f64> {
    SensorData {
        attitude: Attitude::Quaternion { q_ib: q },
        omega_b_rad_s: omega,
        rotor_speed_rad_s: None,
    }
}

/// PX4's LowPassFilter2p coefficients for fs = 400 Hz, fc = 40 Hz, written out.
fn biquad_40_at_400() -> (f64, f64, f64) {
    let ohm = (PI / 10.0).tan();
    let c = 1.0 + 2.0 * (PI / 4.0).cos() * ohm + ohm * ohm;
    let b0 = ohm * ohm / c;
    let a1 = 2.0 * (ohm * ohm - 1.0) / c;
    let a2 = (1.0 - 2.0 * (PI / 4.0).cos() * ohm + ohm * ohm) / c;
    (b0, a1, a2)
}

#[test]
fn first_steps_of_a_roll_setpoint_by_hand() {
    let mut c = Px4Controller::new(settings(Px4Params::px4_defaults())).unwrap();
    let level = UnitQuaternion::identity();
    let reference = Reference::hold(Vector3::new(0.1, 0.0, 0.0), 0.0);

    // Step 1: level, at rest. The setpoint is a pure roll of 0.1 rad, so the
    // tilt-only setpoint is the setpoint itself, q_mix = 1 and
    // q_e = (cos 0.05, sin 0.05, 0, 0): e = 2 sin 0.05 on roll.
    let out = c.step(&sensors(level, Vector3::zeros()), &reference, DT);
    let e = 2.0 * 0.05f64.sin(); // 0.0999583
    let d = c.diagnostics();
    assert!((d.attitude_error_rad - Vector3::new(e, 0.0, 0.0)).norm() < 1e-15);
    let sp = 6.5 * e; // MC_ROLL_P: 0.649729 rad/s, below 220 deg/s
    assert!((d.rate_setpoint_rad_s[0] - sp).abs() < 1e-14);
    // First sample: the gyro filter starts at the sample (0), alpha = 0.
    // tau = K (P e_rate + I_0 - D alpha) + FF sp = 0.15 * sp.
    let tau = 0.15 * sp; // 0.0974594
    assert!((d.torque_normalized[0] - tau).abs() < 1e-14);
    assert!(d.torque_normalized[1].abs() < 1e-15 && d.torque_normalized[2].abs() < 1e-15);
    // u = g tau with g = sqrt6 * omega_max^2 (hexarotor of eq. 9).
    let g = 6f64.sqrt() * 4000.0f64.powi(2);
    assert!((out.u[0] - g * tau).abs() < 1e-6);
    assert!(out.flags.is_nominal(), "{:?}", out.flags);
    // Integral after the step: i_factor = 1 - (sp / 400 deg/s)^2, times I e dt.
    let f = 1.0 - (sp / 400f64.to_radians()).powi(2);
    let i1 = f * 0.2 * sp * DT; // 3.23e-4
    assert!((d.rate_integral[0] - i1).abs() < 1e-16);

    // Step 2: the gyro reads 0.1 rad/s of roll. LowPassFilter2p from zero
    // state: w0 = 0.1, y = b0 w0. The derivative of the filtered rate, then
    // the D-term AlphaFilter: alpha = dt/(dt + 1/(2 pi 20 Hz)).
    let (b0, _, _) = biquad_40_at_400();
    c.step(&sensors(level, Vector3::new(0.1, 0.0, 0.0)), &reference, DT);
    let d = c.diagnostics();
    let rate_f = b0 * 0.1; // 0.00674553
    assert!((d.rate_filtered_rad_s[0] - rate_f).abs() < 1e-16);
    let a = DT / (DT + 1.0 / (2.0 * PI * 20.0)); // 0.239057
    let accel = a * rate_f / DT; // 0.64502 rad/s^2
    assert!((d.angular_accel_rad_s2[0] - accel).abs() < 1e-12);
    let tau2 = 0.15 * (sp - rate_f) + i1 - 0.003 * accel;
    assert!((d.torque_normalized[0] - tau2).abs() < 1e-14);
}

#[test]
fn yaw_weight_keeps_a_fraction_of_the_yaw_error_and_rescales_the_gain() {
    let mut c = Px4Controller::new(settings(Px4Params::px4_defaults())).unwrap();
    // Level vehicle, setpoint yaw 0.5 rad: no tilt error, q_mix = yaw(0.5);
    // the weighted setpoint is yaw(0.4 * 0.5) = yaw(0.2), e_z = 2 sin(0.1),
    // and the yaw P gain is MC_YAW_P / MC_YAW_WEIGHT = 2.8/0.4 = 7.
    let out = c.step(
        &sensors(UnitQuaternion::identity(), Vector3::zeros()),
        &Reference::hold(Vector3::new(0.0, 0.0, 0.5), 0.0),
        DT,
    );
    let d = c.diagnostics();
    let e = 2.0 * 0.1f64.sin(); // 0.199667
    assert!((d.attitude_error_rad - Vector3::new(0.0, 0.0, e)).norm() < 1e-15);
    assert!((d.rate_setpoint_rad_s[2] - 7.0 * e).abs() < 1e-14); // 1.39767 rad/s
                                                                 // Yaw torque: K P e_rate = 0.2 * 7e, through the 2 Hz AlphaFilter from 0.
    let a = DT / (DT + 1.0 / (2.0 * PI * 2.0)); // 0.0304
    assert!((d.torque_normalized[2] - a * 0.2 * 7.0 * e).abs() < 1e-15);
    assert!(out.u[0].abs() < 1e-9 && out.u[1].abs() < 1e-9);
}

#[test]
fn rate_limit_clamps_and_flags() {
    let mut c = Px4Controller::new(settings(Px4Params::px4_defaults())).unwrap();
    // 1 rad of roll error: 6.5 * 2 sin(0.5) = 6.23 rad/s > 220 deg/s = 3.84 rad/s.
    let out = c.step(
        &sensors(UnitQuaternion::identity(), Vector3::zeros()),
        &Reference::hold(Vector3::new(1.0, 0.0, 0.0), 0.0),
        DT,
    );
    assert!(out.flags.rate_limited);
    assert_eq!(c.diagnostics().rate_setpoint_rad_s[0], 220f64.to_radians());
}

#[test]
fn integration_is_frozen_only_in_the_saturated_direction() {
    let mut c = Px4Controller::new(settings(Px4Params::px4_defaults())).unwrap();
    let level = UnitQuaternion::identity();
    let up = Reference::hold(Vector3::new(0.1, 0.0, 0.0), 0.0);
    let out = c.step(&sensors(level, Vector3::zeros()), &up, DT);
    let i1 = c.diagnostics().rate_integral[0];
    assert!(i1 > 0.0);
    // The allocator delivered only half of the positive roll torque.
    c.delivered(&Delivered {
        u: Vector3::new(0.5 * out.u[0], out.u[1], out.u[2]),
    });
    let out = c.step(&sensors(level, Vector3::zeros()), &up, DT);
    let d = *c.diagnostics();
    assert!(d.saturation_positive[0] && !d.saturation_negative[0]);
    assert!(out.flags.actuator_saturated && out.flags.state_limited);
    // Positive rate error, positive saturation: the integral holds.
    assert_eq!(d.rate_integral[0], i1);
    // Still saturated positively, but now the error is negative: it integrates.
    c.delivered(&Delivered {
        u: Vector3::new(0.5 * out.u[0], out.u[1], out.u[2]),
    });
    let down = Reference::hold(Vector3::new(-0.1, 0.0, 0.0), 0.0);
    c.step(&sensors(level, Vector3::zeros()), &down, DT);
    let sp = 6.5 * 2.0 * (-0.05f64).sin();
    let f = 1.0 - (sp / 400f64.to_radians()).powi(2);
    assert!((c.diagnostics().rate_integral[0] - (i1 + f * 0.2 * sp * DT)).abs() < 1e-16);
}

#[test]
fn bad_samples_hold_the_output_and_change_nothing() {
    let mut a = Px4Controller::new(settings(Px4Params::px4_defaults())).unwrap();
    let mut b = a;
    let r = Reference::hold(Vector3::new(0.1, -0.2, 0.3), 0.0);
    let good = sensors(
        UnitQuaternion::from_euler_angles(0.02, 0.01, 0.0),
        Vector3::new(0.1, 0.0, -0.1),
    );
    let first = a.step(&good, &r, DT);
    b.step(&good, &r, DT);
    let mut nan = good;
    nan.omega_b_rad_s[1] = f64::NAN;
    let held = b.step(&nan, &r, DT);
    assert!(held.flags.invalid_input && !held.flags.invalid_dt);
    assert_eq!(held.u, first.u);
    let held = b.step(&good, &r, -1.0);
    assert!(held.flags.invalid_dt);
    // The next good step is the same as if the bad ones never happened.
    assert_eq!(a.step(&good, &r, DT), b.step(&good, &r, DT));
}

/// The sequence file: a header line with dt and ω_max, a column line, rows.
struct Sequence {
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Sequence {
    fn load() -> Self {
        let text = include_str!("reference/px4_sequence.csv");
        let mut lines = text.lines();
        let meta: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(meta[1].parse::<f64>().unwrap(), DT);
        assert_eq!(meta[3].parse::<f64>().unwrap(), 4000.0);
        let columns = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Self { columns, rows }
    }

    fn get(&self, row: usize, name: &str) -> f64 {
        let i = self.columns.iter().position(|c| c == name).unwrap();
        self.rows[row][i].parse().unwrap()
    }

    fn vec(&self, row: usize, prefix: &str) -> Vector3<f64> {
        Vector3::new(
            self.get(row, &format!("{prefix}0")),
            self.get(row, &format!("{prefix}1")),
            self.get(row, &format!("{prefix}2")),
        )
    }

    fn text(&self, row: usize, name: &str) -> &str {
        let i = self.columns.iter().position(|c| c == name).unwrap();
        &self.rows[row][i]
    }
}

fn reference_params<T: Real>() -> Px4Params<T> {
    let text = include_str!("reference/px4_params.csv");
    let pairs: Vec<(&str, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (name, value) = l.split_once(',').unwrap();
            (name, value.parse().unwrap())
        })
        .collect();
    assert_eq!(pairs.len(), Px4Params::<f64>::NAMES.len());
    Px4Params::from_params(&pairs).unwrap()
}

/// Runs the recorded sequence; `tol(x)` is the allowed error for a value of size x.
fn replay<T: Real>(tol: impl Fn(f64) -> f64) {
    let seq = Sequence::load();
    let mut c = Px4Controller::new(settings(reference_params::<T>())).unwrap();
    let check = |k: usize, what: &str, got: Vector3<T>, want: Vector3<f64>| {
        for i in 0..3 {
            let (g, w) = (got[i].to_f64(), want[i]);
            assert!(
                (g - w).abs() <= tol(w),
                "step {k} {what}[{i}]: port {g}, PX4 equations {w}"
            );
        }
    };
    for k in 0..seq.rows.len() {
        let q = Quaternion::new(
            T::lit(seq.get(k, "qw")),
            T::lit(seq.get(k, "qx")),
            T::lit(seq.get(k, "qy")),
            T::lit(seq.get(k, "qz")),
        );
        let s = SensorData {
            attitude: Attitude::Quaternion {
                q_ib: UnitQuaternion::new_unchecked(q),
            },
            omega_b_rad_s: seq.vec(k, "w").map(T::lit),
            rotor_speed_rad_s: None,
        };
        let r = seq.vec(k, "r").map(T::lit);
        let reference = match seq.text(k, "mode") {
            "setpoint" => Reference::hold(r, T::zero()),
            _ => Reference::Trajectory {
                r_rad: r,
                r_dot_rad_s: seq.vec(k, "rdot").map(T::lit),
                u_t: T::zero(),
            },
        };
        let out = c.step(&s, &reference, T::lit(DT));
        let d = *c.diagnostics();
        check(k, "rate_sp", d.rate_setpoint_rad_s, seq.vec(k, "rate_sp"));
        check(k, "tau", d.torque_normalized, seq.vec(k, "tau"));
        check(k, "integral", d.rate_integral, seq.vec(k, "int"));
        let g = c.settings().torque_scale.map(|x| x.to_f64());
        check(
            k,
            "u/g",
            out.u.component_div(&c.settings().torque_scale),
            seq.vec(k, "u").component_div(&g),
        );
        for i in 0..3 {
            assert_eq!(
                d.saturation_positive[i],
                seq.get(k, &format!("sat_pos{i}")) == 1.0,
                "step {k}"
            );
            assert_eq!(
                d.saturation_negative[i],
                seq.get(k, &format!("sat_neg{i}")) == 1.0,
                "step {k}"
            );
        }
        // The allocator delivers the request within the recorded caps.
        let cap = seq.vec(k, "cap");
        let delivered = Vector3::from_fn(|i, _| {
            let u = out.u[i].to_f64();
            T::lit(u.clamp(-cap[i], cap[i]))
        });
        c.delivered(&Delivered { u: delivered });
    }
}

#[test]
fn replays_the_recorded_sequence_as_px4s_equations_give_it_f64() {
    replay::<f64>(|x| 1e-10 * (1.0 + x.abs()));
}

#[test]
fn replays_the_recorded_sequence_in_f32() {
    // Single precision: the same trajectory to within f32 rounding carried by
    // the filters and integrators.
    replay::<f32>(|x| 2e-4 * (1.0 + x.abs()));
}
