//! Settings that would overflow in use are refused when the controller is
//! built, with the field named: each of them validated before and made every
//! command NaN (or infinite) while the flags said "nominal". The limits are
//! derived from the input envelope (see `hexadob_control::bounds`); each case
//! here overflows for real inside the default envelope, in f64 and in f32.

use hexadob_control::{
    AttitudeController, ControllerSettings, Discretization, FeedbackLaw, MixerLimits, PidGains,
    Real, RotorGeometry, SettingsError,
};
use nalgebra::{SMatrix, Vector3};

fn v_nominal<T: Real>() -> Vector3<T> {
    Vector3::new(2.1988e-6, 2.2050e-6, 6.0731e-9).map(T::lit)
}

fn base<T: Real>() -> ControllerSettings<T> {
    let k = PidGains::pole_placement(&v_nominal(), &Vector3::new(4.0, 4.0, 2.0).map(T::lit))
        .unwrap()
        .to_gain_matrix();
    ControllerSettings::hexarotor_default(v_nominal(), k)
}

fn with_mixer<T: Real>(speed_max_rad_s: f64) -> ControllerSettings<T> {
    let mut s = base::<T>();
    s.mixer = Some((
        RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: T::lit(1000.0),
            speed_max_rad_s: T::lit(speed_max_rad_s),
        },
    ));
    s
}

fn refused<T: Real>(s: ControllerSettings<T>) -> SettingsError {
    let e = AttitudeController::new(s).expect_err("settings that overflow must be refused");
    assert_eq!(s.validate(), Err(e), "validate() agrees with new()");
    assert!(e.to_string().starts_with(e.field), "{e}");
    e
}

/// The cases, for a precision whose largest finite value is about `max`.
fn cases<T: Real>(max: f64) {
    // g of 1e160 (f64) / 1e20 (f32): g^2 overflows; g·h is also far beyond
    // the stability limit of every discretisation.
    let mut s = base::<T>();
    s.observer.g_obs_rad_s[1] = T::lit(max.sqrt() * 1e6);
    let e = refused(s);
    assert_eq!((e.field, e.index), ("observer.g_obs_rad_s", Some(1)), "{e}");

    // A g that is stable at the design rate but not at the longest accepted
    // step (four periods at 1 kHz): RK4 needs g·h < 2.785.
    let mut s = base::<T>();
    s.observer.g_obs_rad_s[2] = T::lit(1000.0);
    let e = refused(s);
    assert_eq!((e.field, e.index), ("observer.g_obs_rad_s", Some(2)), "{e}");
    s.observer.discretization = Discretization::AdamsBashforth2;
    s.observer.g_obs_rad_s[2] = T::lit(300.0);
    assert_eq!(refused(s).field, "observer.g_obs_rad_s");

    // g^2/V^N, the observer's gain, overflows for a tiny (subnormal, valid) V^N.
    let mut s = base::<T>();
    s.observer.v_nominal[0] = T::lit(0.01 / max);
    let e = refused(s);
    assert_eq!((e.field, e.index), ("observer.v_nominal", Some(0)), "{e}");

    // Rotor speed max of 1e155 (f64) / 2e20 (f32): omega_max^2 overflows.
    let e = refused(with_mixer::<T>(max.sqrt() * 10.0));
    assert_eq!(e.field, "mixer.speed_max_rad_s", "{e}");

    // K entries so large that K·x overflows for errors inside the envelope
    // (|x1| up to 4π plus the prefilter's excursion, |x2| up to ~1300 rad/s).
    let mut s = base::<T>();
    let mut k = SMatrix::<T, 3, 9>::zeros();
    k[(1, 1)] = T::lit(max / 50.0);
    s.law = FeedbackLaw::Lqr(k);
    let e = refused(s);
    assert_eq!((e.field, e.index), ("lqr.k", Some(4)), "{e}");
    let mut k = SMatrix::<T, 3, 9>::zeros();
    k[(2, 5)] = T::lit(max / 500.0);
    s.law = FeedbackLaw::Lqr(k);
    assert_eq!(refused(s).index, Some(17));
    // ... or a modest integral gain with an integral bound near overflow.
    let mut s = base::<T>();
    s.integral_limit_rad_s = Vector3::repeat(T::lit(max / 10.0));
    let e = refused(s);
    assert_eq!(e.field, "lqr.k", "{e}");
    assert!(e.reason.contains("integral_limit_rad_s"), "{e}");

    // The PID law alike: k_d·x2 overflows.
    let mut s = base::<T>();
    let mut g = PidGains::pole_placement(&v_nominal(), &Vector3::repeat(T::lit(4.0))).unwrap();
    g.kd[0] = T::lit(max / 100.0);
    s.law = FeedbackLaw::Pid(g);
    let e = refused(s);
    assert_eq!((e.field, e.index), ("pid.kd", Some(0)), "{e}");

    // A prefilter time constant so short that 1/τ² overflows.
    let mut s = base::<T>();
    s.prefilter_time_constant_s = Some(Vector3::new(
        T::one(),
        T::one(),
        T::lit(1.0 / (max.sqrt() * 10.0)),
    ));
    let e = refused(s);
    assert_eq!(
        (e.field, e.index),
        ("prefilter.time_constant_s", Some(2)),
        "{e}"
    );

    // The same settings at sane values build.
    for s in [base::<T>(), with_mixer::<T>(4000.0)] {
        AttitudeController::new(s).unwrap();
    }
}

#[test]
fn overflowing_settings_are_refused_with_their_field_f64() {
    cases::<f64>(f64::MAX);
    // The values reported against the old code.
    let mut s = base::<f64>();
    s.observer.g_obs_rad_s = Vector3::repeat(1e160);
    assert_eq!(refused(s).field, "observer.g_obs_rad_s");
    assert_eq!(
        refused(with_mixer::<f64>(1e200)).field,
        "mixer.speed_max_rad_s"
    );
}

#[test]
fn overflowing_settings_are_refused_with_their_field_f32() {
    cases::<f32>(f64::from(f32::MAX));
}

/// A prefilter time constant whose 1/τ² fits, with angles up to 10¹⁰ rad accepted: the
/// reference's r̈ = (p − r)/τ² + … overflowed to ∞ for a setpoint of 10⁹ rad (found by
/// the `controller` fuzz target); refused at build, naming the axis.
fn short_prefilter_is_refused<T: Real>() {
    let max = T::max_value().map_or(f64::MAX, T::to_f64);
    let tau = (2.0 * hexadob_control::bounds::HEADROOM / max).sqrt();
    let mut s = base::<T>();
    s.envelope.max_abs_angle_rad = T::lit(1e10);
    s.prefilter_time_constant_s = Some(Vector3::new(1.0, tau, 1.0).map(T::lit));
    let e = refused(s);
    assert_eq!(
        (e.field, e.index),
        ("prefilter.time_constant_s", Some(1)),
        "{e}"
    );
    assert!(e.reason.contains("second derivative"), "{e}");
    // At the limit: |r̈| ≤ (A + R)/τ² + 2Ṙ/τ ≈ 7A/τ² (R = 2A + τW, Ṙ = W + 2A/τ) against
    // the largest value over the headroom, L: refused at 1.2 L, built at 0.8 L (each of
    // the two terms alone would be within L).
    let (a, limit) = (1e10, max / hexadob_control::bounds::HEADROOM);
    let at =
        |share: f64| Some(Vector3::new(1.0, (7.0 * a / (share * limit)).sqrt(), 1.0).map(T::lit));
    s.prefilter_time_constant_s = at(1.2);
    assert_eq!(refused(s).index, Some(1));
    s.prefilter_time_constant_s = at(0.8);
    assert!(
        AttitudeController::new(s).is_ok(),
        "{:?}",
        AttitudeController::new(s).err()
    );
}

#[test]
fn a_prefilter_whose_second_derivative_overflows_is_refused_f64() {
    short_prefilter_is_refused::<f64>();
}

#[test]
fn a_prefilter_whose_second_derivative_overflows_is_refused_f32() {
    short_prefilter_is_refused::<f32>();
}
