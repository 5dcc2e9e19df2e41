//! Benchmark: the paper's 9-state CARE (Table 1 in SI units, Table 2 weights), in both input
//! units, and δ_G of Theorem 9 for the resulting design.

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_design::lqr::{design_attitude_lqr, InputUnits};
use hexadob_design::paper;
use hexadob_design::riccati::CareSettings;
use hexadob_design::robustness::{delta_g, L1Settings};
use std::hint::black_box;

fn care(c: &mut Criterion) {
    let (v, q, r) = (paper::v_nominal(), paper::q_weight(), paper::r_weight());
    let settings = CareSettings::default();
    c.bench_function("care_paper_9_state", |bench| {
        bench.iter(|| {
            design_attitude_lqr(
                black_box(&v),
                black_box(&q),
                black_box(&r),
                InputUnits::RotorSpeedSquared,
                &settings,
            )
        })
    });
    c.bench_function("care_paper_9_state_acceleration_units", |bench| {
        bench.iter(|| {
            design_attitude_lqr(
                black_box(&v),
                black_box(&q),
                black_box(&r),
                InputUnits::Acceleration,
                &settings,
            )
        })
    });
    if let Ok(d) = design_attitude_lqr(&v, &q, &r, InputUnits::RotorSpeedSquared, &settings) {
        let a_h = d.closed_loop_matrix();
        let g = paper::observer_bandwidths();
        c.bench_function("delta_g_paper", |bench| {
            bench.iter(|| delta_g(black_box(&a_h), &d.b, &g, &L1Settings::default()))
        });
    }
}

criterion_group!(benches, care);
criterion_main!(benches);
