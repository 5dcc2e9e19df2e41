//! Samples outside the input envelope (absurd or non-positive step sizes, a
//! stall, garbage or non-finite measurements and references) change no state:
//! the controller that received one gives, from the next sample on, bit for
//! bit the commands of a twin that never did, and rejected samples before the
//! first accepted one leave the controller fresh. Before any accepted sample
//! the held command is the safe idle, not stopped motors.
//!
//! Every case runs in f64 and f32, on four controllers: LQR + observer (RK4,
//! bumpless) with ideal actuation and with the eq. 9 mixer, LQR + observer
//! (Euler, zero start), and the PID baseline (AB2 observer tracked, not fed back).

use hexadob_control::attitude::{quaternion_from_euler_zyx, EulerAngles};
use hexadob_control::{
    Attitude, AttitudeController, Command, ControllerSettings, Discretization, FeedbackLaw,
    Measurement, MixerLimits, ObserverStart, PidGains, Real, Reference, RotorGeometry,
};
use nalgebra::{SMatrix, UnitQuaternion, Vector3};

const H_S: f64 = 1e-3;

fn v_nominal<T: Real>() -> Vector3<T> {
    Vector3::new(2.1988e-6, 2.2050e-6, 6.0731e-9).map(T::lit)
}

fn lqr_gain<T: Real>() -> SMatrix<T, 3, 9> {
    // A coupled gain (not diagonal), in the range a Table 2 design gives.
    SMatrix::<f64, 3, 9>::from_fn(|i, j| {
        let base = [4.0e6, 1.2e6, 2.0e5][j / 3] / [1.0, 1.0, 300.0][i];
        if i == j % 3 {
            base
        } else {
            0.01 * base
        }
    })
    .map(T::lit)
}

fn rotors<T: Real>() -> (RotorGeometry<T>, MixerLimits<T>) {
    (
        RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: T::lit(1000.0),
            speed_max_rad_s: T::lit(4000.0),
        },
    )
}

/// The four controllers of the module documentation.
fn variants<T: Real>() -> Vec<ControllerSettings<T>> {
    let mut dob = ControllerSettings::hexarotor_default(v_nominal(), lqr_gain());
    dob.observer.g_obs_rad_s = Vector3::new(20.0, 20.0, 10.0).map(T::lit);
    let mut mixed = dob;
    mixed.mixer = Some(rotors());
    let mut euler = dob;
    euler.observer.discretization = Discretization::Euler;
    euler.observer_start = ObserverStart::Zero;
    let mut pid = dob;
    pid.law = FeedbackLaw::Pid(
        PidGains::pole_placement(&v_nominal(), &Vector3::new(6.0, 6.0, 3.0).map(T::lit)).unwrap(),
    );
    pid.observer.enabled = false;
    pid.observer.discretization = Discretization::AdamsBashforth2;
    vec![dob, mixed, euler, pid]
}

/// Sample k of a smooth, ordinary stream: attitude and rates of a vehicle
/// swinging by a few degrees, a setpoint that steps every 0.5 s, hover collective.
fn good<T: Real>(k: usize) -> (Measurement<T>, Reference<T>) {
    let t = k as f64 * H_S;
    let eta = Vector3::new(
        0.05 * (1.3 * t).sin(),
        -0.04 * (0.9 * t + 0.5).cos(),
        0.2 * (0.3 * t).sin(),
    );
    let omega = Vector3::new(
        0.065 * (1.3 * t).cos(),
        0.036 * (0.9 * t + 0.5).sin(),
        0.06 * (0.3 * t).cos(),
    );
    let sign = if (k / 500) % 2 == 0 { 1.0 } else { -1.0 };
    let p = Vector3::new(0.1, -0.05, 0.3) * sign;
    (
        Measurement {
            attitude: Attitude::Euler {
                eta_rad: eta.map(T::lit),
            },
            omega_b_rad_s: omega.map(T::lit),
        },
        Reference::hold(p.map(T::lit), T::lit(6.0 * 2946.0 * 2946.0)),
    )
}

fn step_good<T: Real>(c: &mut AttitudeController<T>, k: usize) -> Command<T> {
    let (m, r) = good::<T>(k);
    *c.step(&m, &r, T::lit(H_S))
}

fn all_finite<T: Real>(c: &Command<T>) -> bool {
    let vectors = [
        c.u,
        c.u_lqr,
        c.u_dist,
        c.u_applied,
        c.delta_hat,
        c.state.x1,
        c.state.x2,
        c.state.x3,
        c.reference.r_rad,
        c.reference.r_dot_rad_s,
        c.reference.r_ddot_rad_s2,
    ];
    vectors.iter().all(|v| v.iter().all(|x| x.is_finite()))
        && c.u_t.is_finite()
        && c.omega_sq.iter().all(|x| x.is_finite())
}

/// After `warm_up` good samples, controller `a` receives the extra sample
/// `bad`; its twin `b` does not. Both then receive the same 1.5 s of good
/// samples: every command must be the same, bit for bit.
fn assert_no_state_change<T: Real>(
    settings: ControllerSettings<T>,
    warm_up: usize,
    bad: impl FnOnce(&mut AttitudeController<T>) -> Command<T>,
    what: &str,
) -> Command<T> {
    let mut a = AttitudeController::new(settings).unwrap();
    for k in 0..warm_up {
        step_good(&mut a, k);
    }
    let mut b = a;
    let rejected = bad(&mut a);
    assert!(all_finite(&rejected), "{what}: {rejected:?}");
    for k in warm_up..warm_up + 1500 {
        let (ca, cb) = (step_good(&mut a, k), step_good(&mut b, k));
        assert!(all_finite(&ca), "{what}: step {k}");
        assert_eq!(ca, cb, "{what}: step {k} differs from the twin's");
    }
    rejected
}

fn absurd_step_sizes<T: Real>(huge_dt_s: f64) {
    let dts = [
        huge_dt_s,
        10.0,
        0.0,
        -1e-3,
        -1e300,
        1e-12,
        0.2e-3,
        5e-3,
        f64::NAN,
        f64::INFINITY,
    ];
    for (v, settings) in variants::<T>().into_iter().enumerate() {
        for dt in dts {
            for warm_up in [0, 700] {
                let what = format!("variant {v}, dt = {dt:e} s after {warm_up} samples");
                let cmd = assert_no_state_change(
                    settings,
                    warm_up,
                    |c| {
                        let (m, r) = good::<T>(warm_up);
                        *c.step(&m, &r, T::lit(dt))
                    },
                    &what,
                );
                assert!(cmd.flags.invalid_dt, "{what}");
            }
        }
    }
}

#[test]
fn one_absurd_step_size_or_stall_changes_no_state_f64() {
    absurd_step_sizes::<f64>(1e100);
}

#[test]
fn one_absurd_step_size_or_stall_changes_no_state_f32() {
    absurd_step_sizes::<f32>(1e30);
}

/// Measurements and references outside the envelope, finite or not.
fn garbage<T: Real>(huge: f64) -> Vec<(&'static str, Measurement<T>, Reference<T>)> {
    let (m, r) = good::<T>(0);
    let l = |x: f64| T::lit(x);
    let euler = |eta: Vector3<f64>| Attitude::Euler {
        eta_rad: eta.map(T::lit),
    };
    let u_t = l(6.0 * 2946.0 * 2946.0);
    let resolved = |sin_phi: f64| {
        let mut e = EulerAngles::from_angles(&Vector3::new(l(0.1), l(0.0), l(0.0)));
        e.sin_phi = l(sin_phi);
        Attitude::Resolved(e)
    };
    let q = quaternion_from_euler_zyx(&Vector3::new(l(0.1), l(0.2), l(0.3))).into_inner();
    vec![
        (
            "attitude 1e10 rad",
            Measurement {
                attitude: euler(Vector3::new(1e10, 0.0, 0.0)),
                ..m
            },
            r,
        ),
        (
            "attitude -huge",
            Measurement {
                attitude: euler(Vector3::new(0.0, 0.0, -huge)),
                ..m
            },
            r,
        ),
        (
            "roll rate 1e6 rad/s",
            Measurement {
                omega_b_rad_s: Vector3::new(l(1e6), l(0.0), l(0.0)),
                ..m
            },
            r,
        ),
        (
            "rates +-huge",
            Measurement {
                omega_b_rad_s: Vector3::new(l(huge), l(huge), l(-huge)),
                ..m
            },
            r,
        ),
        (
            "sin phi = 3 from an estimator",
            Measurement {
                attitude: resolved(3.0),
                ..m
            },
            r,
        ),
        (
            "NaN quaternion",
            Measurement {
                attitude: Attitude::Quaternion {
                    q_ib: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                        T::lit(f64::NAN),
                        q.i,
                        q.j,
                        q.k,
                    )),
                },
                ..m
            },
            r,
        ),
        (
            "NaN pitch rate",
            Measurement {
                omega_b_rad_s: Vector3::new(l(0.0), T::lit(f64::NAN), l(0.0)),
                ..m
            },
            r,
        ),
        (
            "infinite yaw",
            Measurement {
                attitude: euler(Vector3::new(0.0, 0.0, f64::INFINITY)),
                ..m
            },
            r,
        ),
        (
            "setpoint 1e10 rad",
            m,
            Reference::hold(Vector3::new(l(0.0), l(1e10), l(0.0)), u_t),
        ),
        (
            "setpoint NaN",
            m,
            Reference::hold(Vector3::new(T::lit(f64::NAN), l(0.0), l(0.0)), u_t),
        ),
        (
            "collective infinite",
            m,
            Reference::hold(Vector3::zeros(), l(f64::INFINITY)),
        ),
        (
            "trajectory rate 1e9 rad/s",
            m,
            Reference::Trajectory {
                r_rad: Vector3::zeros(),
                r_dot_rad_s: Vector3::new(l(0.0), l(0.0), l(1e9)),
                u_t,
            },
        ),
        (
            "trajectory -inf",
            m,
            Reference::Trajectory {
                r_rad: Vector3::new(l(f64::NEG_INFINITY), l(0.0), l(0.0)),
                r_dot_rad_s: Vector3::zeros(),
                u_t,
            },
        ),
    ]
}

fn garbage_samples<T: Real>(huge: f64) {
    for (v, settings) in variants::<T>().into_iter().enumerate() {
        for (what, m, r) in garbage::<T>(huge) {
            for dt in [H_S, 10.0] {
                let what = format!("variant {v}, {what}, dt = {dt} s");
                let mut before = None;
                let held = assert_no_state_change(
                    settings,
                    900,
                    |c| {
                        before = Some(*c.last_command());
                        *c.step(&m, &r, T::lit(dt))
                    },
                    &what,
                );
                let before = before.unwrap();
                assert!(!held.flags.is_nominal(), "{what}");
                assert_eq!(held.u, before.u, "{what}: the last command is held");
                assert_eq!(held.omega_sq, before.omega_sq, "{what}");
                assert_eq!(held.u_applied, before.u_applied, "{what}");
            }
        }
    }
}

#[test]
fn garbage_measurements_and_references_change_no_state_f64() {
    garbage_samples::<f64>(1e300);
}

#[test]
fn garbage_measurements_and_references_change_no_state_f32() {
    garbage_samples::<f32>(1e30);
}

#[test]
fn rejected_first_samples_leave_the_controller_fresh() {
    fn check<T: Real>(huge: f64, huge_dt_s: f64) {
        for (v, settings) in variants::<T>().into_iter().enumerate() {
            let mut a = AttitudeController::new(settings).unwrap();
            let mut fresh = a;
            let (m, r) = good::<T>(0);
            for (what, gm, gr) in garbage::<T>(huge) {
                let cmd = *a.step(&gm, &gr, T::lit(H_S));
                assert!(all_finite(&cmd) && !cmd.flags.is_nominal(), "{v}: {what}");
            }
            for dt in [huge_dt_s, 10.0, 0.0, -1.0, f64::NAN] {
                let cmd = *a.step(&m, &r, T::lit(dt));
                assert!(all_finite(&cmd) && cmd.flags.invalid_dt, "{v}: dt {dt}");
            }
            for k in 0..3000 {
                let (ca, cb) = (step_good(&mut a, k), step_good(&mut fresh, k));
                assert_eq!(ca, cb, "variant {v}, step {k}");
            }
        }
    }
    check::<f64>(1e300, 1e100);
    check::<f32>(1e30, 1e30);
}

#[test]
fn an_invalid_first_sample_holds_the_safe_idle_with_rotors_spinning() {
    fn check<T: Real>() {
        let mut s = variants::<T>()[0];
        s.mixer = Some(rotors());
        let lo = 1000.0_f64 * 1000.0;
        let idle_ok = |c: &Command<T>, what: &str| {
            for w in c.omega_sq {
                let w = w.to_f64();
                assert!(
                    (w - lo).abs() <= 1e-5 * lo,
                    "{what}: omega^2 = {w}, not the idle {lo}"
                );
            }
            assert_eq!(c.u, Vector3::zeros(), "{what}");
            assert!(
                c.u_applied.iter().all(|x| x.to_f64().abs() <= 1e-3 * lo),
                "{what}"
            );
            assert!((c.u_t.to_f64() - 6.0 * lo).abs() <= 1e-5 * lo, "{what}");
            assert!(!c.flags.is_nominal(), "{what}");
        };
        let mut c = AttitudeController::new(s).unwrap();
        idle_ok(c.last_command(), "before the first step");
        let (m, r) = good::<T>(0);
        for (what, gm, gr) in garbage::<T>(1e30) {
            let cmd = *c.step(&gm, &gr, T::lit(H_S));
            idle_ok(&cmd, what);
            let cmd = *c.step(&gm, &gr, T::lit(f64::NAN));
            idle_ok(&cmd, what);
        }
        // The first accepted sample ends the idle; a reset brings it back.
        let first = *c.step(&m, &r, T::lit(H_S));
        assert!(first.omega_sq.iter().any(|w| (w.to_f64() - lo).abs() > 1.0));
        c.reset();
        idle_ok(c.last_command(), "after reset");
        let (gm, gr) = (garbage::<T>(1e30)[0].1, r);
        let cmd = *c.step(&gm, &gr, T::lit(H_S));
        idle_ok(&cmd, "invalid first sample after reset");
    }
    check::<f64>();
    check::<f32>();
}

#[test]
fn rejection_flags_say_why_and_safe_idle_ends_with_the_first_valid_sample() {
    let mut c = AttitudeController::new(variants::<f64>()[0]).unwrap();
    assert!(c.last_command().flags.safe_idle);
    let (m, r) = good::<f64>(0);
    let nan = Measurement {
        omega_b_rad_s: Vector3::new(0.0, f64::NAN, 0.0),
        ..m
    };
    let absurd = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(1e10, 0.0, 0.0),
        },
        ..m
    };
    let f = c.step(&nan, &r, H_S).flags;
    assert!(f.invalid_input && !f.out_of_envelope && !f.invalid_dt && f.safe_idle);
    assert!(f.rejected());
    let f = c.step(&absurd, &r, 10.0).flags;
    assert!(!f.invalid_input && f.out_of_envelope && f.invalid_dt && f.safe_idle);
    // A valid measurement with a bad step: a command, over a step of zero length.
    let f = c.step(&m, &r, 0.0).flags;
    assert!(f.invalid_dt && !f.invalid_input && !f.out_of_envelope && !f.safe_idle);
    let f = c.step(&m, &r, H_S).flags;
    assert!(f.is_nominal() && !f.rejected(), "{f:?}");
    let f = c.step(&absurd, &r, H_S).flags;
    assert!(f.out_of_envelope && !f.invalid_input && !f.invalid_dt && !f.safe_idle);
}
