//! One fixed-step RK4 step of the rigid-body plant (eqs. 2, 4) with a
//! time-varying torque, Table 1 inertia.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_sim::plant::{AttitudeState, Plant};
use hexadob_sim::vehicle::VehicleParams;
use nalgebra::Vector3;

fn bench_rk4_step(c: &mut Criterion) {
    let vehicle = VehicleParams::table1();
    let start = Plant::new(
        vehicle.inertia_diag_kg_m2(),
        AttitudeState {
            q_ib: hexadob_sim::plant::quaternion_from_euler_zyx(&Vector3::new(0.1, -0.2, 0.3)),
            omega_b_rad_s: Vector3::new(0.5, -0.3, 0.8),
        },
    );
    c.bench_function("plant rk4 step", |b| {
        let mut plant = start;
        b.iter(|| {
            plant.step_rk4(black_box(1.0), black_box(1e-3), |t, _s| {
                Vector3::new(1e-3 * t.sin(), 2e-3, -1e-3)
            });
            black_box(&plant.state);
        });
    });
}

criterion_group!(benches, bench_rk4_step);
criterion_main!(benches);
