//! One full controller step (prefilter, state assembly, LQR, observer RK4,
//! mixer with limits), f32 and f64.

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, Measurement, MixerLimits, PidGains, Real,
    Reference, RotorGeometry,
};
use nalgebra::Vector3;
use std::hint::black_box;

fn controller<T: Real>(mixer: bool) -> AttitudeController<T> {
    let v = Vector3::new(2.1988e-6, 2.2050e-6, 6.0731e-9).map(T::lit);
    let k = PidGains::pole_placement(&v, &Vector3::new(4.0, 4.0, 2.0).map(T::lit))
        .expect("valid gains")
        .to_gain_matrix();
    let mut s = ControllerSettings::hexarotor_default(v, k);
    if mixer {
        s.mixer = Some((
            RotorGeometry::hexarotor_eq9(),
            MixerLimits {
                speed_min_rad_s: T::lit(1200.0),
                speed_max_rad_s: T::lit(4200.0),
            },
        ));
    }
    AttitudeController::new(s).expect("valid settings")
}

/// One step of the controller in closed loop with a trivial stand-in plant
/// (a double integrator per axis, 9 flops), so the observer sees consistent
/// signals. `setpoint_rad`: a small setpoint keeps the rotors inside their
/// limits (the normal case); a large one saturates them on many steps.
fn bench_step<T: Real>(c: &mut Criterion, name: &str, mixer: bool, setpoint_rad: f64) {
    let mut ctl = controller::<T>(mixer);
    let p = Vector3::new(1.0, -0.5, 2.0) * setpoint_rad;
    let reference = Reference::hold(p.map(T::lit), T::lit(5.2e7));
    let v = Vector3::new(2.1988e-6, 2.2050e-6, 6.0731e-9).map(T::lit) * T::lit(1.9);
    let h = T::lit(1e-3);
    let mut eta = Vector3::<T>::zeros();
    let mut rate = Vector3::<T>::zeros();
    let mut k = 0u32;
    c.bench_function(name, |b| {
        b.iter(|| {
            // Restart the manoeuvre every 2 s of simulated time.
            k = k.wrapping_add(1);
            if k % 2000 == 0 {
                eta = Vector3::zeros();
                rate = Vector3::zeros();
                ctl.reset();
            }
            let m = Measurement {
                attitude: Attitude::Euler { eta_rad: eta },
                omega_b_rad_s: rate,
            };
            let cmd = ctl.step(black_box(&m), black_box(&reference), h);
            let acc = v.component_mul(&cmd.u_applied);
            black_box(cmd);
            eta += rate * h;
            rate += acc * h;
        })
    });
}

fn benches(c: &mut Criterion) {
    bench_step::<f64>(c, "controller_step_f64_ideal", false, 1e-4);
    bench_step::<f64>(c, "controller_step_f64_mixer", true, 1e-4);
    bench_step::<f64>(c, "controller_step_f64_mixer_saturated", true, 0.1);
    bench_step::<f32>(c, "controller_step_f32_ideal", false, 1e-4);
    bench_step::<f32>(c, "controller_step_f32_mixer", true, 1e-4);
    bench_step::<f32>(c, "controller_step_f32_mixer_saturated", true, 0.1);
}

criterion_group!(controller_step, benches);
criterion_main!(controller_step);
