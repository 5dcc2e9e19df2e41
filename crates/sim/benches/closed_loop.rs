//! The closed loop of `paper-case3-aggressive` (1 kHz control, RK4 plant),
//! without recording: controller steps per second is 1000 × the number of
//! simulated seconds divided by the time reported here for 1 s.

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_sim::{Scenario, Simulation};
use std::hint::black_box;

fn closed_loop(c: &mut Criterion) {
    let mut scenario = Scenario::from_toml_str(include_str!(
        "../../study/presets/paper-case3-aggressive.toml"
    ))
    .expect("preset parses");
    scenario.simulation.duration_s = 1.0;
    let sim = Simulation::new(&scenario, &[]).expect("preset builds");
    c.bench_function("paper_case3_aggressive_1s_1000_steps", |b| {
        b.iter(|| {
            let mut run = sim.clone();
            black_box(run.run(false, |_| {}).expect("runs"))
        })
    });
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
