//! One step of every controller behind the common interface (PX4 cascade,
//! INDI with its actuator model or measured rotor speeds, ADRC, and the
//! paper's LQR + observer for comparison), f64 and f32, in closed loop with
//! a stand-in double integrator per axis at 400 Hz, ideal actuation.

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_control::rivals::{
    AdrcController, AdrcSettings, IndiController, IndiSettings, Px4Controller, Px4Settings,
};
use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, FlightController, MixerLimits, PidGains,
    Real, Reference, RotorGeometry, SensorData,
};
use nalgebra::Vector3;
use std::hint::black_box;

const H: f64 = 1.0 / 400.0;

fn v<T: Real>() -> Vector3<T> {
    Vector3::new(2.1988e-6, 2.2050e-6, 1.0e-6).map(T::lit)
}

fn limits<T: Real>() -> MixerLimits<T> {
    MixerLimits {
        speed_min_rad_s: T::lit(1000.0),
        speed_max_rad_s: T::lit(4000.0),
    }
}

fn px4<T: Real>() -> Px4Controller<T> {
    let mut s = Px4Settings::px4_defaults(&RotorGeometry::hexarotor_eq9(), T::lit(4000.0))
        .expect("valid airframe");
    s.sample_period_s = T::lit(H);
    Px4Controller::new(s).expect("valid settings")
}

fn indi<T: Real>() -> IndiController<T> {
    let s = IndiSettings::for_airframe(
        v::<T>(),
        RotorGeometry::hexarotor_eq9(),
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        T::one(),
        T::lit(H),
    )
    .expect("valid airframe");
    IndiController::new(s).expect("valid settings")
}

fn adrc<T: Real>() -> AdrcController<T> {
    let s = AdrcSettings::for_airframe(
        v::<T>(),
        &RotorGeometry::hexarotor_eq9(),
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        Vector3::repeat(T::lit(40.0)),
        T::lit(H),
    )
    .expect("valid airframe");
    AdrcController::new(s).expect("valid settings")
}

fn lqr_dob<T: Real>() -> AttitudeController<T> {
    let k = PidGains::pole_placement(&v::<T>(), &Vector3::repeat(T::lit(4.0)))
        .expect("valid gains")
        .to_gain_matrix();
    let mut s = ControllerSettings::hexarotor_default(v::<T>(), k);
    s.prefilter_time_constant_s = None;
    AttitudeController::new(s).expect("valid settings")
}

/// Steps `c` against the stand-in plant; restarts the manoeuvre every 2 s.
fn bench_step<T: Real, C: FlightController<T>>(
    c: &mut Criterion,
    name: &str,
    mut ctl: C,
    rotor_speeds: bool,
) {
    let reference = Reference::hold(
        Vector3::new(0.1, -0.05, 0.2).map(T::lit),
        T::lit(6.0 * 2500.0f64.powi(2)),
    );
    let h = T::lit(H);
    let v = v::<T>();
    let mut eta = Vector3::<T>::zeros();
    let mut rate = Vector3::<T>::zeros();
    let hover = T::lit(2500.0);
    let mut k = 0u32;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            if k % 800 == 0 {
                eta = Vector3::zeros();
                rate = Vector3::zeros();
                ctl.reset();
            }
            let s = SensorData {
                attitude: Attitude::Euler { eta_rad: eta },
                omega_b_rad_s: rate,
                rotor_speed_rad_s: rotor_speeds.then_some([hover; 6]),
            };
            let out = ctl.step(black_box(&s), black_box(&reference), h);
            let acc = v.component_mul(&black_box(out).u);
            eta += rate * h;
            rate += acc * h;
        })
    });
}

fn benches(c: &mut Criterion) {
    bench_step::<f64, _>(c, "px4_step_f64", px4::<f64>(), false);
    bench_step::<f32, _>(c, "px4_step_f32", px4::<f32>(), false);
    bench_step::<f64, _>(c, "indi_step_f64", indi::<f64>(), false);
    bench_step::<f32, _>(c, "indi_step_f32", indi::<f32>(), false);
    bench_step::<f64, _>(c, "indi_step_f64_rotor_speeds", indi::<f64>(), true);
    bench_step::<f64, _>(c, "adrc_step_f64", adrc::<f64>(), false);
    bench_step::<f32, _>(c, "adrc_step_f32", adrc::<f32>(), false);
    bench_step::<f64, _>(c, "lqr_dob_step_f64_trait", lqr_dob::<f64>(), false);
    bench_step::<f32, _>(c, "lqr_dob_step_f32_trait", lqr_dob::<f32>(), false);
}

criterion_group!(rivals_step, benches);
criterion_main!(rivals_step);
