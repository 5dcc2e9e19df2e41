//! The whole controller in a loop with a linear stand-in plant
//! η̈ = V·(u + w), V = 1.9·V^N (the paper's V^Δ = 0.9·V^N), integrated exactly
//! for inputs held over each step. Checks that the observer estimates the
//! total disturbance of eq. 26 and that compensating it (eq. 18) shrinks the
//! tracking error, and the flags of the step.

mod common;

use common::{settings, v_nominal, with_mixer, LinearPlant};
use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, FeedbackLaw, Measurement, Reference,
};
use nalgebra::Vector3;

struct Run {
    max_err_late: Vector3<f64>,
    max_est_err_late: Vector3<f64>,
    delta_scale: Vector3<f64>,
}

/// Runs 10 s at 1 kHz with disturbance w(t) in input units.
fn run(observer: bool) -> Run {
    let mut plant = LinearPlant::new(v_nominal() * 1.9);
    let mut c = AttitudeController::new(settings(observer)).unwrap();
    let h = 1e-3;
    let mut max_err_late: Vector3<f64> = Vector3::zeros();
    let mut max_est_err_late: Vector3<f64> = Vector3::zeros();
    let mut delta_scale: Vector3<f64> = Vector3::zeros();
    for k in 0..10_000 {
        let t = k as f64 * h;
        let w = Vector3::new(
            3.0e4 + 2.0e4 * (1.2 * t).sin(),
            -2.0e4 + 1.5e4 * (0.8 * t + 1.0).sin(),
            1.0e6 * (0.5 * t).sin(),
        );
        let cmd = c.step(
            &plant.measure(),
            &Reference::hold(Vector3::zeros(), 5.2e7),
            h,
        );
        // Exact step of the double integrator with u + w held.
        let acc = plant.step(&cmd.u_applied, &w, h);
        // Eq. 26: the true total disturbance, Delta = (V^N)^-1 x1_ddot - u.
        let delta = acc.component_div(&v_nominal()) - cmd.u_applied;
        if t >= 5.0 {
            for i in 0..3 {
                max_err_late[i] = max_err_late[i].max(cmd.state.x1[i].abs());
                max_est_err_late[i] = max_est_err_late[i].max((cmd.delta_hat[i] - delta[i]).abs());
                delta_scale[i] = delta_scale[i].max(delta[i].abs());
            }
        }
    }
    Run {
        max_err_late,
        max_est_err_late,
        delta_scale,
    }
}

#[test]
fn observer_estimates_the_total_disturbance_and_cancels_it() {
    let lqr = run(false);
    let dob = run(true);
    for i in 0..3 {
        // Delta-hat follows Delta to within 10 % of its size (g = 40 rad/s).
        assert!(
            dob.max_est_err_late[i] < 0.1 * dob.delta_scale[i],
            "axis {i}: estimate error {} vs |Delta| {}",
            dob.max_est_err_late[i],
            dob.delta_scale[i]
        );
        // And compensation shrinks the error at least tenfold: the residual
        // disturbance is (1 - G(jw))·Delta, |1 - G(jw)| ~ 2w/g, so the theory
        // predicts g/(2w) = 17, 25 and 40 for w = 1.2, 0.8, 0.5 rad/s.
        assert!(
            dob.max_err_late[i] * 10.0 < lqr.max_err_late[i],
            "axis {i}: with observer {} rad, without {} rad",
            dob.max_err_late[i],
            lqr.max_err_late[i]
        );
    }
}

#[test]
fn f32_and_f64_controllers_agree() {
    // Same inputs to both; the f32 controller's u stays within 2e-5 of the
    // f64 one relative to the size of u (measured: 4.4e-6; f32 resolves 6e-8,
    // and the observer's x1 - q2 difference loses a few bits of it).
    let s64 = settings(true);
    let mut c64 = AttitudeController::new(s64).unwrap();
    let s32 = ControllerSettings::<f32> {
        law: match s64.law {
            FeedbackLaw::Lqr(k) => FeedbackLaw::Lqr(k.cast::<f32>()),
            FeedbackLaw::Pid(_) => unreachable!(),
        },
        observer: hexadob_control::ObserverSettings {
            g_obs_rad_s: s64.observer.g_obs_rad_s.cast(),
            v_nominal: s64.observer.v_nominal.cast(),
            discretization: s64.observer.discretization,
            enabled: true,
        },
        observer_start: s64.observer_start,
        integral_limit_rad_s: s64.integral_limit_rad_s.cast(),
        freeze_integral_on_saturation: true,
        pitch_guard_rad: s64.pitch_guard_rad as f32,
        prefilter_time_constant_s: s64.prefilter_time_constant_s.map(|v| v.cast()),
        mixer: None,
        mixer_effectiveness: None,
        allocation: hexadob_control::AllocationMethod::PseudoInverse,
        envelope: hexadob_control::InputEnvelope::at_rate_hz(1000.0),
        max_abs_u: s64.max_abs_u.cast(),
        fault_detection: None,
    };
    let mut c32 = AttitudeController::new(s32).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..5000 {
        let t = k as f64 * 1e-3;
        let eta = Vector3::new(
            0.02 * (0.7 * t).sin(),
            -0.01 * (1.3 * t).cos(),
            0.05 * (0.2 * t).sin(),
        );
        let omega = Vector3::new(
            0.014 * (0.7 * t).cos(),
            0.013 * (1.3 * t).sin(),
            0.01 * (0.2 * t).cos(),
        );
        let p = Vector3::new(0.1, 0.0, -0.1);
        let m64 = Measurement {
            attitude: Attitude::Euler { eta_rad: eta },
            omega_b_rad_s: omega,
        };
        let m32 = Measurement {
            attitude: Attitude::Euler {
                eta_rad: eta.cast::<f32>(),
            },
            omega_b_rad_s: omega.cast::<f32>(),
        };
        let a = c64.step(&m64, &Reference::hold(p, 5.2e7), 1e-3);
        let b = c32.step(&m32, &Reference::hold(p.cast(), 5.2e7), 1e-3);
        for i in 0..3 {
            let scale = a.u.norm().max(1.0);
            let e = (a.u[i] - f64::from(b.u[i])).abs() / scale;
            worst = worst.max(e);
        }
    }
    assert!(worst < 2e-5, "f32 vs f64 relative difference {worst:e}");
}

#[test]
fn bad_measurements_hold_the_last_command_and_raise_flags() {
    let mut c = AttitudeController::new(settings(true)).unwrap();
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.01, 0.0, 0.0),
        },
        omega_b_rad_s: Vector3::zeros(),
    };
    let r = Reference::hold(Vector3::zeros(), 5.2e7);
    let good = *c.step(&m, &r, 1e-3);
    assert!(good.flags.is_nominal());
    let nan = Measurement {
        omega_b_rad_s: Vector3::new(f64::NAN, 0.0, 0.0),
        ..m
    };
    let held = c.step(&nan, &r, 1e-3);
    assert!(held.flags.invalid_input);
    assert_eq!(held.u, good.u);
    let bad_dt = c.step(&m, &r, 0.0);
    assert!(bad_dt.flags.invalid_dt && !bad_dt.flags.invalid_input);
    assert!(bad_dt.u.iter().all(|x| x.is_finite()));
    // Infinite inputs are invalid, wherever they are; huge finite ones whose
    // sum overflows are finite but outside the input envelope.
    let inf_ref = Reference::hold(Vector3::new(0.0, f64::INFINITY, 0.0), 5.2e7);
    assert!(c.step(&m, &inf_ref, 1e-3).flags.invalid_input);
    let opposite = Measurement {
        omega_b_rad_s: Vector3::new(f64::INFINITY, f64::NEG_INFINITY, 0.0),
        ..m
    };
    assert!(c.step(&opposite, &r, 1e-3).flags.invalid_input);
    let huge = Measurement {
        omega_b_rad_s: Vector3::new(1.0e308, 1.0e308, 0.0),
        ..m
    };
    let held = c.step(&huge, &r, 1e-3);
    assert!(!held.flags.invalid_input && held.flags.out_of_envelope);
}

#[test]
fn pitch_near_ninety_degrees_is_flagged_not_garbage() {
    let mut c = AttitudeController::new(settings(true)).unwrap();
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.0, 89.9f64.to_radians(), 0.0),
        },
        omega_b_rad_s: Vector3::new(0.1, 0.0, 0.1),
    };
    let cmd = c.step(&m, &Reference::hold(Vector3::zeros(), 5.2e7), 1e-3);
    assert!(cmd.flags.near_singularity);
    assert!(cmd.u.iter().all(|x| x.is_finite()));
}

#[test]
fn quaternion_and_euler_measurements_give_the_same_command() {
    let eta = Vector3::new(0.1, -0.2, 0.3);
    let q = hexadob_control::attitude::quaternion_from_euler_zyx(&eta);
    let mut a = AttitudeController::new(settings(true)).unwrap();
    let mut b = a;
    let r = Reference::hold(Vector3::zeros(), 5.2e7);
    let omega = Vector3::new(0.1, 0.0, -0.1);
    let ca = a.step(
        &Measurement {
            attitude: Attitude::Euler { eta_rad: eta },
            omega_b_rad_s: omega,
        },
        &r,
        1e-3,
    );
    let cb = b.step(
        &Measurement {
            attitude: Attitude::Quaternion { q_ib: q },
            omega_b_rad_s: omega,
        },
        &r,
        1e-3,
    );
    assert!((ca.u - cb.u).norm() < 1e-9 * ca.u.norm());
}

#[test]
fn mixer_saturation_is_reported_and_observer_sees_applied_input() {
    let mut c = AttitudeController::new(with_mixer(2000.0, 3200.0)).unwrap();
    // A large roll error demands more than the rotors can give.
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.5, 0.0, 0.0),
        },
        omega_b_rad_s: Vector3::zeros(),
    };
    let cmd = c.step(
        &m,
        &Reference::hold(Vector3::zeros(), 6.0 * 2946.0f64.powi(2)),
        1e-3,
    );
    assert!(cmd.flags.roll_pitch_limited);
    assert!(cmd.flags.saturated_rotors != 0);
    assert!(cmd.u_applied[0].abs() < cmd.u[0].abs());
    assert!(cmd.u_applied[0] * cmd.u[0] > 0.0);
    for w in cmd.omega_sq {
        assert!((2000.0f64.powi(2) - 1e-6..=3200.0f64.powi(2) + 1e-6).contains(&w));
    }
}

#[test]
fn rotor_speeds_come_from_the_mixer_only() {
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.01, -0.02, 0.03),
        },
        omega_b_rad_s: Vector3::zeros(),
    };
    let u_t = 6.0 * 2946.0f64.powi(2);
    let reference = Reference::hold(Vector3::zeros(), u_t);
    // Ideal actuation: u reaches the vehicle as commanded, no rotor is modelled.
    let mut ideal = AttitudeController::new(settings(true)).unwrap();
    let cmd = ideal.step(&m, &reference, 1e-3);
    assert_eq!(cmd.omega_sq, [0.0; 6]);
    assert_eq!(cmd.u_applied, cmd.u);
    assert_eq!(cmd.u_t, u_t);
    // With the mixer the six ω² lie within the limits and deliver the
    // collective the command reports (eq. 8).
    let mut mixed = AttitudeController::new(with_mixer(1000.0, 6000.0)).unwrap();
    let cmd = mixed.step(&m, &reference, 1e-3);
    let sum: f64 = cmd.omega_sq.iter().sum();
    assert!(
        (sum - cmd.u_t).abs() < 1e-9 * cmd.u_t,
        "Σω² = {sum}, u_T = {}",
        cmd.u_t
    );
    let limits = 1000.0f64.powi(2) * (1.0 - 1e-12)..=6000.0f64.powi(2) * (1.0 + 1e-12);
    assert!(cmd.omega_sq.iter().all(|w| limits.contains(w)));
}
