//! A library-level simulation: load a scenario (a preset file or any TOML),
//! run it, and print the metrics — what `hexadob simulate` does, minus the
//! files and figures.
//!
//! `cargo run --release -p hexadob-sim --example simulate -- crates/study/presets/paper-case3-hover.toml`

use hexadob_sim::{Scenario, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "crates/study/presets/paper-case3-hover.toml".to_string());
    let text = std::fs::read_to_string(&path)?;
    let scenario = Scenario::from_toml_str(&text)?;
    let mut sim = Simulation::new(&scenario, &[])?;
    let d = sim.design();
    println!("{}: {}", scenario.name, scenario.description);
    println!("K row 1 = {:.4e}", d.k.row(0));
    let slowest = d
        .closed_loop_poles
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    println!("slowest closed-loop pole: {slowest:.3e} rad/s");
    let out = sim.run(true, |_| {})?;
    let m = &out.metrics;
    println!("axis   max|e| deg   rms e deg    bound deg   rms(dhat-delta)  rms delta");
    for (name, a) in ["phi", "theta", "psi"].iter().zip(m.axes.as_array()) {
        println!(
            "{name:5} {:12.4e} {:12.4e} {:12.4e} {:14.4e} {:12.4e}",
            a.max_abs_err_deg, a.rms_err_deg, a.ultimate_bound_deg, a.dob_estimate_rms, a.delta_rms
        );
    }
    println!(
        "{} steps in {:.3} s ({:.2e} steps/s)",
        m.steps,
        m.wall_time_s,
        m.steps as f64 / m.wall_time_s
    );
    Ok(())
}
