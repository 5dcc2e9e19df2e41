//! One run of a Monte Carlo campaign on `paper-case3-hover-dispersed`: the draw
//! (seed, dispersed values, the run's validated scenario) and the build of its
//! simulation (controller design, vehicle, disturbance), the work a campaign
//! does per run besides the closed loop itself.

use criterion::{criterion_group, criterion_main, Criterion};
use hexadob_sim::monte_carlo::MonteCarlo;
use hexadob_sim::{Scenario, Simulation};
use std::hint::black_box;

fn monte_carlo(c: &mut Criterion) {
    let scenario = Scenario::from_toml_str(include_str!(
        "../../study/presets/paper-case3-hover-dispersed.toml"
    ))
    .expect("preset parses");
    let campaign = MonteCarlo::new(&scenario, 1).expect("dispersions resolve");
    let mut k = 0u64;
    c.bench_function("monte_carlo_draw_one_run", |b| {
        b.iter(|| {
            k += 1;
            black_box(campaign.draw(k).expect("draws"))
        })
    });
    let draw = campaign.draw(7).expect("draws");
    c.bench_function("monte_carlo_build_one_run", |b| {
        b.iter(|| black_box(Simulation::new(&draw.scenario, &[]).expect("builds")))
    });
}

criterion_group!(benches, monte_carlo);
criterion_main!(benches);
