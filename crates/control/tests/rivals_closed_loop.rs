//! Every controller behind the common interface, in closed loop with a
//! linear double integrator per axis (η̈ = V·u_delivered + d, the gyro reads
//! η̇), through the crate's mixer with its delivered-input feedback: each one
//! brings a 10° error on every axis back to the setpoint, in f64 and f32.

use hexadob_control::rivals::{
    AdrcController, AdrcSettings, IndiController, IndiSettings, Px4Controller, Px4Settings,
};
use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, Delivered, FlightController, Mixer,
    MixerLimits, PidGains, Real, Reference, RotorGeometry, SensorData,
};
use nalgebra::Vector3;

const RATE_HZ: f64 = 400.0;

/// The plant's input gain: the paper's V^N on roll and pitch (Table 1, eq. 11),
/// a yaw gain of 1e-6 (a vehicle with usable yaw authority).
fn v<T: Real>() -> Vector3<T> {
    Vector3::new(2.1988e-6, 2.2050e-6, 1.0e-6).map(T::lit)
}

fn limits<T: Real>() -> MixerLimits<T> {
    MixerLimits {
        speed_min_rad_s: T::lit(1000.0),
        speed_max_rad_s: T::lit(4000.0),
    }
}

struct Run {
    final_error_deg: f64,
    peak_error_deg: f64,
}

/// Runs `seconds` from η = (10°, −10°, 10°) at rest towards a zero setpoint,
/// with a constant disturbing acceleration `d_rad_s2`.
fn run<T: Real>(c: &mut dyn FlightController<T>, seconds: f64, d_rad_s2: Vector3<f64>) -> Run {
    let mixer = Mixer::new(&RotorGeometry::hexarotor_eq9(), limits::<T>()).unwrap();
    let h = 1.0 / RATE_HZ;
    let v = v::<f64>();
    let mut eta = Vector3::repeat(10f64.to_radians());
    eta[1] = -eta[1];
    let mut rate = Vector3::<f64>::zeros();
    let reference = Reference::hold(Vector3::zeros(), T::lit(6.0 * 2500.0f64.powi(2)));
    let mut peak: f64 = 0.0;
    let steps = (seconds * RATE_HZ) as usize;
    for _ in 0..steps {
        let s = SensorData {
            attitude: Attitude::Euler {
                eta_rad: eta.map(T::lit),
            },
            omega_b_rad_s: rate.map(T::lit),
            rotor_speed_rad_s: None,
        };
        let out = c.step(&s, &reference, T::lit(h));
        assert!(
            !out.flags.invalid_input && !out.flags.invalid_dt,
            "{}: {:?}",
            c.name(),
            out.flags
        );
        let a = mixer.allocate(out.u_t, &out.u);
        c.delivered(&Delivered::from_allocation(&a));
        let acc = v.component_mul(&a.u.map(|x| x.to_f64())) + d_rad_s2;
        eta += rate * h + acc * (h * h / 2.0);
        rate += acc * h;
        peak = peak.max(eta.amax());
    }
    Run {
        final_error_deg: eta.amax().to_degrees(),
        peak_error_deg: peak.to_degrees(),
    }
}

fn px4<T: Real>() -> Px4Controller<T> {
    let mut s = Px4Settings::px4_defaults(&RotorGeometry::hexarotor_eq9(), T::lit(4000.0)).unwrap();
    s.sample_period_s = T::lit(1.0 / RATE_HZ);
    Px4Controller::new(s).unwrap()
}

fn indi<T: Real>() -> IndiController<T> {
    let mut s = IndiSettings::for_airframe(
        v::<T>(),
        RotorGeometry::hexarotor_eq9(),
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        T::one(),
        T::lit(1.0 / RATE_HZ),
    )
    .unwrap();
    // The test plant's rotors follow their command at once.
    s.actuator_time_constant_s = T::lit(0.002);
    s.filter_cutoff_hz = T::lit(20.0);
    IndiController::new(s).unwrap()
}

fn adrc<T: Real>() -> AdrcController<T> {
    let s = AdrcSettings::for_airframe(
        v::<T>(),
        &RotorGeometry::hexarotor_eq9(),
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        Vector3::repeat(T::lit(40.0)),
        T::lit(1.0 / RATE_HZ),
    )
    .unwrap();
    AdrcController::new(s).unwrap()
}

fn lqr_dob<T: Real>() -> AttitudeController<T> {
    let k = PidGains::pole_placement(&v::<T>(), &Vector3::repeat(T::lit(4.0)))
        .unwrap()
        .to_gain_matrix();
    let mut s = ControllerSettings::hexarotor_default(v::<T>(), k);
    s.prefilter_time_constant_s = None;
    s.observer.g_obs_rad_s = Vector3::repeat(T::lit(20.0));
    s.mixer = Some((RotorGeometry::hexarotor_eq9(), limits()));
    AttitudeController::new(s).unwrap()
}

fn all<T: Real>() -> Vec<Box<dyn FlightController<T>>> {
    vec![
        Box::new(px4::<T>()),
        Box::new(indi::<T>()),
        Box::new(adrc::<T>()),
        Box::new(lqr_dob::<T>()),
    ]
}

fn converges<T: Real>(d: Vector3<f64>) {
    for mut c in all::<T>() {
        let r = run(c.as_mut(), 8.0, d);
        assert!(
            r.final_error_deg < 0.05,
            "{}: final error {:.4} deg",
            c.name(),
            r.final_error_deg
        );
        assert!(
            r.peak_error_deg < 15.0,
            "{}: peak error {:.2} deg",
            c.name(),
            r.peak_error_deg
        );
    }
}

#[test]
fn every_controller_converges_from_10_degrees_f64() {
    converges::<f64>(Vector3::zeros());
}

#[test]
fn every_controller_converges_from_10_degrees_f32() {
    converges::<f32>(Vector3::zeros());
}

#[test]
fn every_controller_rejects_a_constant_disturbance() {
    // 2, -2, 0.5 rad/s^2: an offset centre of gravity and a yaw trim error.
    converges::<f64>(Vector3::new(2.0, -2.0, 0.5));
}

#[test]
fn reset_restarts_every_controller() {
    for mut c in all::<f64>() {
        let first = run(c.as_mut(), 1.0, Vector3::zeros());
        c.reset();
        let again = run(c.as_mut(), 1.0, Vector3::zeros());
        assert_eq!(first.final_error_deg, again.final_error_deg, "{}", c.name());
    }
}
