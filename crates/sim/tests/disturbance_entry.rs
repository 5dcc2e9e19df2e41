//! Where w enters the closed loop (PAPER-NOTES, "Units of w(t)"), checked on
//! the recorded samples of real runs.
//!
//! - Input entry: the plant sees V·(u + w) with the scenario's true V = s∘V(true
//!   vehicle), so on a motion about one body axis (no gyroscopic term, W(η)
//!   constant along it) eq. 26 gives exactly Δ = (V/V^N − 1)·u + (V/V^N)·w,
//!   sample by sample.
//! - Torque entry: w in N·m. A torque-entry run with w_τ = J∘V∘w (true J and
//!   V) is the same run as the input-entry one with w, with ideal actuation
//!   and with rotors, to rounding.

use hexadob_sim::{RunOutput, Scenario, Simulation, TimeSeries};
use nalgebra::Vector3;

const PAPER_CASE3_HOVER: &str = include_str!("../../study/presets/paper-case3-hover.toml");
const TUNED_CASE3_HOVER: &str = include_str!("../../study/presets/tuned-case3-hover.toml");

fn run(s: &Scenario, series: &[TimeSeries]) -> (RunOutput, Vector3<f64>) {
    let mut sim = Simulation::new(s, series).unwrap();
    let v = sim.v_true();
    (sim.run(true, |_| {}).unwrap(), v)
}

/// A PID loop (its gain is diagonal, so the other axes stay exactly at
/// rest) with w on `axis` only: a sine, a constant and a step.
fn single_axis(axis: usize, entry: &str) -> Scenario {
    let mut amplitude = [0.0; 3];
    amplitude[axis] = [4.0e4, 3.0e4, 2.0e6][axis];
    let mut text = format!(
        r#"
        [uncertainty]
        input_gain_scale = [1.9, 1.7, 1.5]
        [uncertainty.vehicle]
        thrust_coeff = 1.1
        torque_coeff = 0.9
        inertia = [1.2, 0.8, 1.1]
        [disturbance]
        entry = "{entry}"
        [[disturbance.sine]]
        amplitude = {amplitude:?}
        frequency_rad_s = [3.0, 3.0, 3.0]
        phase_rad = [0.3, 0.3, 0.3]
        [[disturbance.constant]]
        value = {constant:?}
        [[disturbance.step]]
        time_s = 0.7
        value = {step:?}
        [controller]
        kind = "pid"
        [simulation]
        duration_s = 2.0
        "#,
        constant = amplitude.map(|a| 0.5 * a),
        step = amplitude.map(|a| -2.0 * a),
    );
    text.push('\n');
    Scenario::from_toml_str(&text).unwrap()
}

/// V and V^N of a scenario, from its own sections.
fn gains(s: &Scenario) -> (Vector3<f64>, Vector3<f64>) {
    let truth = s.vehicle.scaled(&s.uncertainty.vehicle);
    let v = Vector3::from(s.uncertainty.input_gain_scale).component_mul(&truth.v_diag());
    (v, s.vehicle.v_diag())
}

#[test]
fn input_entry_total_disturbance_is_eq26_sample_by_sample() {
    for axis in 0..3 {
        let s = single_axis(axis, "input");
        let (v, v_n) = gains(&s);
        let (out, v_sim) = run(&s, &[]);
        assert_eq!(v_sim, v, "the plant's V is the scenario's");
        let ratio = v[axis] / v_n[axis];
        let mut moved = 0.0_f64;
        for (k, x) in out.samples.iter().enumerate() {
            let (u, w) = (x.u[axis], x.w[axis]);
            let expected = (ratio - 1.0) * u + ratio * w;
            let scale = ratio * (u.abs() + w.abs());
            assert!(
                (x.delta[axis] - expected).abs() <= 1e-12 * scale,
                "axis {axis}, sample {k}: Δ = {} but (V/V^N − 1)·u + (V/V^N)·w = {expected}",
                x.delta[axis]
            );
            for other in (0..3).filter(|&j| j != axis) {
                assert_eq!(x.delta[other], 0.0, "axis {other} at sample {k}");
                assert_eq!(x.eta_deg[other], 0.0, "axis {other} at sample {k}");
            }
            moved = moved.max(x.eta_deg[axis].abs());
        }
        assert!(moved > 1e-3, "axis {axis} barely moved: {moved} deg");
    }
}

/// The same scenario with every w component scaled per axis by `factor`.
fn scaled_w(s: &Scenario, entry: hexadob_sim::Entry, factor: Vector3<f64>) -> Scenario {
    let mut t = s.clone();
    t.disturbance.entry = entry;
    for sine in &mut t.disturbance.sine {
        sine.amplitude = std::array::from_fn(|j| sine.amplitude[j] * factor[j]);
    }
    for gust in &mut t.disturbance.gust {
        gust.std_dev = std::array::from_fn(|j| gust.std_dev[j] * factor[j]);
    }
    t
}

/// Largest difference of the attitudes of two runs over the largest attitude, and that largest attitude.
fn attitude_difference(a: &RunOutput, b: &RunOutput) -> (f64, f64) {
    let (mut diff, mut size) = (0.0_f64, 0.0_f64);
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for j in 0..3 {
            diff = diff.max((x.eta_deg[j] - y.eta_deg[j]).abs());
            size = size.max(x.eta_deg[j].abs());
        }
    }
    (diff / size, size)
}

#[test]
fn torque_entry_of_j_v_w_is_the_input_entry_of_w() {
    use hexadob_sim::Entry;
    // Ideal actuation: the paper's Case 3 hover (w of eq. 48 at the input).
    let mut paper = Scenario::from_toml_str(PAPER_CASE3_HOVER).unwrap();
    paper.simulation.duration_s = 3.0;
    // Rotors with limits and lag, noise and gusts: the tuned Case 3 hover (w a torque).
    let mut tuned = Scenario::from_toml_str(TUNED_CASE3_HOVER).unwrap();
    tuned.simulation.duration_s = 3.0;
    tuned.simulation.settle_time_s = None;
    for base in [paper, tuned] {
        let truth = base.vehicle.scaled(&base.uncertainty.vehicle);
        let (v, _) = gains(&base);
        let jv = truth.inertia_diag_kg_m2().component_mul(&v);
        let input = match base.disturbance.entry {
            Entry::Input => base.clone(),
            Entry::Torque => scaled_w(&base, Entry::Input, jv.map(|x| 1.0 / x)),
        };
        let torque = scaled_w(&input, Entry::Torque, jv);
        let (a, _) = run(&input, &[]);
        let (b, _) = run(&torque, &[]);
        for (x, y) in a.samples.iter().zip(&b.samples) {
            for j in 0..3 {
                assert!((y.w[j] - jv[j] * x.w[j]).abs() <= 1e-12 * y.w[j].abs().max(1e-300));
            }
        }
        let (rel, size) = attitude_difference(&a, &b);
        assert!(
            size > 1e-3,
            "{}: the disturbance barely acts ({size} deg)",
            base.name
        );
        // Only the rounding of J·V·w against (J·V)·w separates the two runs.
        assert!(
            rel < 1e-9,
            "{}: attitudes differ by {rel:e} of {size} deg",
            base.name
        );
    }
}

/// A roll-only w from a CSV series with knots on the 1 ms grid, so that w is
/// linear within every controller step.
const SERIES_CSV: &str = "t_s,w_phi,w_theta,w_psi
0.0, 0.0, 0.0, 0.0
0.2, 4.0e4, 0.0, 0.0
0.45, -2.0e4, 0.0, 0.0
0.8, 1.0e4, 0.0, 0.0
1.0, 1.0e4, 0.0, 0.0
";

/// w(t) of [`SERIES_CSV`] on roll, interpolated here from the knots.
fn series_w_phi(t: f64) -> f64 {
    let knots = [
        (0.0, 0.0),
        (0.2, 4.0e4),
        (0.45, -2.0e4),
        (0.8, 1.0e4),
        (1.0, 1.0e4),
    ];
    if t >= 1.0 {
        return 1.0e4;
    }
    let k = knots.iter().rposition(|(tk, _)| *tk <= t).unwrap();
    let ((t0, w0), (t1, w1)) = (knots[k], knots[k + 1]);
    w0 + (w1 - w0) * (t - t0) / (t1 - t0)
}

#[test]
fn a_varying_series_reaches_the_plant_at_the_right_times() {
    let series = TimeSeries::from_csv_str(SERIES_CSV).unwrap();
    let mut s = single_axis(0, "input");
    s.disturbance.sine.clear();
    s.disturbance.constant.clear();
    s.disturbance.step.clear();
    s.disturbance.series = vec![hexadob_sim::disturbance::SeriesSpec {
        file: "w.csv".into(),
    }];
    s.simulation.duration_s = 1.2;
    let (out, v) = run(&s, &[series]);
    let (_, v_n) = gains(&s);
    let h = 1.0 / s.controller.rate_hz;
    let ratio = v[0] / v_n[0];
    // Roll alone moves: φ̈ = V·(u_k + w(t)) with u held and w linear over
    // [t_k, t_k + h], integrated exactly here (the plant's RK4 is exact for
    // such inputs but for the rounding and its quaternion kinematics, which
    // are exact to (φ̇·h)⁵ along one axis).
    let (mut phi, mut rate) = (0.0_f64, 0.0_f64);
    let mut worst = 0.0_f64;
    for (k, x) in out.samples.iter().enumerate() {
        let t = k as f64 * h;
        let w = series_w_phi(t);
        assert!(
            (x.w[0] - w).abs() <= 1e-9 * 4.0e4,
            "sample {k}: w {} vs {w}",
            x.w[0]
        );
        let expected = (ratio - 1.0) * x.u[0] + ratio * w;
        assert!(
            (x.delta[0] - expected).abs() <= 1e-12 * ratio * (x.u[0].abs() + w.abs()),
            "sample {k}: Δ {} vs {expected}",
            x.delta[0]
        );
        worst = worst.max((x.eta_deg[0] - phi.to_degrees()).abs());
        let w_next = series_w_phi(t + h);
        phi += rate * h + v[0] * h * h * (x.u[0] / 2.0 + w / 3.0 + w_next / 6.0);
        rate += v[0] * h * (x.u[0] + (w + w_next) / 2.0);
    }
    let peak = out
        .samples
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.eta_deg[0].abs()));
    assert!(peak > 1e-3, "w barely moves the vehicle: {peak} deg");
    assert!(
        worst < 1e-9 * peak,
        "roll differs from the exact response to the series by {worst:e} deg of {peak} deg"
    );
}
