//! What the step accepts: every non-finite number of a measurement or a
//! reference, wherever it sits, raises `invalid_input` and holds the last
//! command; settings are checked field by field, by `validate` and by
//! `new` alike; `reset` gives back the controller `new` built.

mod common;

use common::{limits, settings, with_mixer};
use hexadob_control::{
    Attitude, AttitudeController, Command, ControllerSettings, FeedbackLaw, Measurement, PidGains,
    Reference, RotorGeometry,
};
use nalgebra::{UnitQuaternion, Vector3};

const U_T: f64 = 5.2e7;

fn good_measurement() -> Measurement<f64> {
    Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.01, -0.02, 0.03),
        },
        omega_b_rad_s: Vector3::new(0.1, 0.0, -0.1),
    }
}

/// A controller that has taken one good step, and that step's command.
fn started() -> (AttitudeController<f64>, Command<f64>) {
    let mut c = AttitudeController::new(settings(true)).unwrap();
    let cmd = *c.step(
        &good_measurement(),
        &Reference::hold(Vector3::zeros(), U_T),
        1e-3,
    );
    assert!(cmd.flags.is_nominal());
    (c, cmd)
}

fn assert_held(m: &Measurement<f64>, r: &Reference<f64>, what: &str) {
    let (mut c, good) = started();
    let held = *c.step(m, r, 1e-3);
    assert!(held.flags.invalid_input, "{what} was accepted");
    assert!(!held.flags.is_nominal(), "{what}: flags say nominal");
    assert!(!held.flags.invalid_dt, "{what}: the step size was fine");
    // With a bad step size as well, both are flagged.
    let (mut c, _) = started();
    let both = c.step(m, r, f64::NAN).flags;
    assert!(both.invalid_input && both.invalid_dt, "{what}: {both:?}");
    assert_eq!(held.u, good.u, "{what}: the last command is not held");
    assert_eq!(
        c.observer().state(),
        started().0.observer().state(),
        "{what}"
    );
}

#[test]
fn any_non_finite_reference_number_is_refused() {
    let m = good_measurement();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..3 {
            let mut p = Vector3::zeros();
            p[i] = bad;
            assert_held(&m, &Reference::hold(p, U_T), &format!("p[{i}] = {bad}"));
            let trajectory = |r: Vector3<f64>, r_dot: Vector3<f64>| Reference::Trajectory {
                r_rad: r,
                r_dot_rad_s: r_dot,
                u_t: U_T,
            };
            assert_held(
                &m,
                &trajectory(p, Vector3::zeros()),
                &format!("r[{i}] = {bad}"),
            );
            assert_held(
                &m,
                &trajectory(Vector3::zeros(), p),
                &format!("r_dot[{i}] = {bad}"),
            );
        }
        assert_held(
            &m,
            &Reference::hold(Vector3::zeros(), bad),
            &format!("u_T = {bad}"),
        );
        let trajectory = Reference::Trajectory {
            r_rad: Vector3::zeros(),
            r_dot_rad_s: Vector3::zeros(),
            u_t: bad,
        };
        assert_held(&m, &trajectory, &format!("trajectory u_T = {bad}"));
    }
    // Finite but huge numbers whose sum overflows are valid.
    let (mut c, _) = started();
    let huge = Reference::Trajectory {
        r_rad: Vector3::new(1.0e308, 1.0e308, 0.0),
        r_dot_rad_s: Vector3::new(1.0e308, 0.0, 0.0),
        u_t: 1.0e308,
    };
    assert!(!c.step(&m, &huge, 1e-3).flags.invalid_input);
}

#[test]
fn any_non_finite_measurement_number_is_refused() {
    let r = Reference::hold(Vector3::zeros(), U_T);
    let good = good_measurement();
    for bad in [f64::NAN, f64::INFINITY] {
        for i in 0..3 {
            let mut eta = Vector3::new(0.01, -0.02, 0.03);
            eta[i] = bad;
            let m = Measurement {
                attitude: Attitude::Euler { eta_rad: eta },
                ..good
            };
            assert_held(&m, &r, &format!("eta[{i}] = {bad}"));
            let mut omega = good.omega_b_rad_s;
            omega[i] = bad;
            let m = Measurement {
                omega_b_rad_s: omega,
                ..good
            };
            assert_held(&m, &r, &format!("omega[{i}] = {bad}"));
        }
        let q = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(bad, 0.0, 0.0, 1.0));
        let m = Measurement {
            attitude: Attitude::Quaternion { q_ib: q },
            ..good
        };
        assert_held(&m, &r, &format!("quaternion w = {bad}"));
    }
}

#[test]
fn validate_and_new_refuse_the_same_settings_naming_the_field() {
    let mut cases: Vec<(ControllerSettings<f64>, &str, Option<usize>)> = Vec::new();
    let mut s = settings(true);
    s.integral_limit_rad_s[1] = 0.0;
    cases.push((s, "state.integral_limit_rad_s", Some(1)));
    let mut s = settings(true);
    s.observer.g_obs_rad_s[2] = f64::NAN;
    cases.push((s, "observer.g_obs_rad_s", Some(2)));
    let mut s = settings(true);
    if let FeedbackLaw::Lqr(k) = &mut s.law {
        k[(0, 4)] = f64::INFINITY;
    }
    cases.push((s, "lqr.k", Some(12)));
    let mut s = settings(true);
    s.law = FeedbackLaw::Pid(PidGains {
        kp: Vector3::repeat(1.0),
        ki: Vector3::new(1.0, -1.0, 1.0),
        kd: Vector3::repeat(1.0),
    });
    cases.push((s, "pid.ki", Some(1)));
    let mut s = settings(true);
    s.pitch_guard_rad = 2.0;
    cases.push((s, "state.pitch_guard_rad", None));
    let mut s = settings(true);
    s.prefilter_time_constant_s = Some(Vector3::new(1.0, 1.0, -1.0));
    cases.push((s, "prefilter.time_constant_s", Some(2)));
    let mut s = with_mixer(1000.0, 4000.0);
    s.mixer = Some((RotorGeometry::hexarotor_eq9(), limits(4000.0, 1000.0)));
    cases.push((s, "mixer.speed_max_rad_s", None));
    for (s, field, index) in cases {
        let e = s.validate().unwrap_err();
        assert_eq!((e.field, e.index), (field, index), "{e}");
        assert_eq!(AttitudeController::new(s).unwrap_err(), e);
    }
    assert_eq!(settings(true).validate(), Ok(()));
    assert_eq!(with_mixer(1000.0, 4000.0).validate(), Ok(()));
}

#[test]
fn reset_and_accessors_report_the_controller_state() {
    let s = with_mixer(1000.0, 4000.0);
    let mut c = AttitudeController::new(s).unwrap();
    assert_eq!(c.settings(), &s);
    assert_eq!(c.mixer().map(|m| *m.limits()), Some(limits(1000.0, 4000.0)));
    assert!(AttitudeController::new(settings(true))
        .unwrap()
        .mixer()
        .is_none());
    let fresh = c;
    let r = Reference::hold(Vector3::new(0.1, -0.1, 0.2), U_T);
    let m = good_measurement();
    let mut first = None;
    for k in 0..200 {
        let cmd = *c.step(&m, &r, 1e-3);
        assert_eq!(c.last_command(), &cmd, "step {k}");
        first.get_or_insert(cmd);
    }
    assert_ne!(c.last_command().state.x3, Vector3::zeros());
    // A held command is the last one too.
    let nan = Measurement {
        omega_b_rad_s: Vector3::repeat(f64::NAN),
        ..m
    };
    let held = *c.step(&nan, &r, 1e-3);
    assert_eq!(c.last_command(), &held);
    // After reset the controller is the one `new` built: same first command, bit for bit.
    c.reset();
    assert_eq!(c.last_command(), fresh.last_command());
    assert_eq!(*c.step(&m, &r, 1e-3), first.unwrap());
    // The prefilter starts where it is set: r and ṙ of the next step.
    let (r0, rd0) = (Vector3::new(0.05, 0.0, -0.02), Vector3::new(0.0, 0.3, 0.1));
    c.reset_prefilter(r0, rd0);
    let cmd = *c.step(&m, &r, 1e-3);
    assert_eq!((cmd.reference.r_rad, cmd.reference.r_dot_rad_s), (r0, rd0));
}

#[test]
fn integral_clamp_is_flagged_from_the_step_that_sees_x3_at_its_limit() {
    let mut s = settings(false);
    s.integral_limit_rad_s = Vector3::repeat(1e-3);
    let mut c = AttitudeController::new(s).unwrap();
    let m = Measurement {
        attitude: Attitude::Euler {
            eta_rad: Vector3::new(0.15, 0.0, 0.0),
        },
        omega_b_rad_s: Vector3::zeros(),
    };
    let r = Reference::Trajectory {
        r_rad: Vector3::zeros(),
        r_dot_rad_s: Vector3::zeros(),
        u_t: U_T,
    };
    // x3 grows by h·x1 = 1.5e-4 a step: clamped to its limit 1e-3 by the
    // 7th integration, which the 8th step (k = 7) sees.
    for k in 0..20 {
        let cmd = *c.step(&m, &r, 1e-3);
        let at_limit = cmd.state.x3[0] >= 1e-3;
        assert_eq!(cmd.flags.integral_clamped, at_limit, "step {k}: {cmd:?}");
        assert_eq!(at_limit, k >= 7, "step {k}: x3 = {}", cmd.state.x3[0]);
        assert!(cmd.state.x3[0] <= 1e-3);
    }
}
