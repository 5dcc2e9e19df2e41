//! The sensor models of `hexadob_sim::sensors` inside the closed loop, with
//! known answers:
//!
//! - a delay of d samples makes the controller's first reaction to a
//!   disturbance come exactly d samples later, and bit for bit the same;
//! - a constant gyro bias b gives the first command −K₂·b (x1 = 0, x2 = b);
//!   the integral then drives the attitude error to zero, or, clamped at
//!   its limit L, leaves the steady error that the PID law predicts.

use hexadob_control::attitude::euler_rate_matrix;
use hexadob_sim::{RunOutput, Scenario, Simulation};
use nalgebra::Vector3;

fn run(s: &Scenario) -> RunOutput {
    Simulation::new(s, &[]).unwrap().run(true, |_| {}).unwrap()
}

/// At rest on the reference until a step disturbance at t = 0.5005 s,
/// halfway through the interval of sample 500.
fn step_at_half_second(delay_samples: u32) -> Scenario {
    Scenario::from_toml_str(&format!(
        r#"
        [uncertainty]
        input_gain_scale = [1.9, 1.9, 1.9]
        [[disturbance.step]]
        time_s = 0.5005
        value = [4.0e4, -3.0e4, 2.0e6]
        [sensors]
        delay_samples = {delay_samples}
        [controller]
        kind = "lqr+dob"
        observer_bandwidth_rad_s = [20.0, 20.0, 20.0]
        [simulation]
        duration_s = 0.7
        "#
    ))
    .unwrap()
}

#[test]
fn delay_of_d_samples_shifts_the_first_reaction_by_d_samples() {
    let undelayed = run(&step_at_half_second(0));
    // w acts from within sample 500's interval; the attitude it moves is
    // first measured at 501.
    let first = undelayed
        .samples
        .iter()
        .position(|x| x.u != [0.0; 3])
        .unwrap();
    assert_eq!(first, 501);
    for d in [1_usize, 4, 25] {
        let delayed = run(&step_at_half_second(d as u32));
        for (k, (x, y)) in undelayed.samples.iter().zip(&delayed.samples).enumerate() {
            if k <= first {
                // Until the first reaction the plant sees the same inputs.
                assert_eq!(x.eta_deg, y.eta_deg, "delay {d}, sample {k}");
            }
            if k < first + d {
                assert_eq!(
                    y.u,
                    [0.0; 3],
                    "delay {d}: reaction before sample {}",
                    first + d
                );
            }
        }
        assert_eq!(
            delayed.samples[first + d].u,
            undelayed.samples[first].u,
            "delay {d}: the first reaction is not the undelayed one, {d} samples later"
        );
    }
}

/// The PID baseline (diagonal gain: K₁ = diag(k_p), K₂ = diag(k_d), K₃ =
/// diag(k_i)) on the nominal vehicle with a gyro bias, no disturbance.
fn biased(integral_limit_rad_s: f64) -> Scenario {
    Scenario::from_toml_str(&format!(
        r#"
        [sensors]
        gyro_bias_rad_s = [0.01, -0.02, 0.005]
        [controller]
        kind = "pid"
        integral_limit_rad_s = {integral_limit_rad_s}
        [simulation]
        duration_s = 12.0
        "#
    ))
    .unwrap()
}

/// (k_p, k_d, k_i) per axis from the design's K.
fn pid_gains(s: &Scenario) -> [Vector3<f64>; 3] {
    let k = Simulation::new(s, &[]).unwrap().design().k;
    for i in 0..3 {
        for j in 0..9 {
            if j % 3 != i {
                assert_eq!(k[(i, j)], 0.0, "PID gain is diagonal");
            }
        }
    }
    [0, 3, 6].map(|c| Vector3::from_fn(|i, _| k[(i, c + i)]))
}

#[test]
fn gyro_bias_gives_the_first_command_and_the_steady_error_the_law_predicts() {
    let b = Vector3::new(0.01, -0.02, 0.005);
    // Unclamped: the integral settles at x3 = −(k_d/k_i)·b and the error at 0.
    let free = biased(1000.0);
    let [kp, kd, ki] = pid_gains(&free);
    let out = run(&free);
    // At rest on the reference: x1 = 0, x3 = 0, x2 = W(0)·b = b.
    let u0 = Vector3::from(out.samples[0].u);
    assert_eq!(u0, -kd.component_mul(&b));
    let peak = out
        .samples
        .iter()
        .flat_map(|x| x.err_deg)
        .fold(0.0_f64, |m, e| m.max(e.abs()));
    assert!(peak > 0.05, "the bias barely acts: {peak} deg");
    let last = out.samples.last().unwrap();
    for j in 0..3 {
        assert!(
            last.err_deg[j].abs() < 1e-6 * peak,
            "axis {j}: the integral leaves {} deg",
            last.err_deg[j]
        );
    }

    // Clamped at L below k_d·|b|/k_i: x3 = −L·sign(b), and at rest (Ω = 0,
    // measured rate b) the law's u = 0 needs k_p∘x1 + k_d∘(W(x1)·b) + k_i∘x3 = 0,
    // solved here by fixed-point iteration (W − I is of the order of x1).
    let limit = 1e-4;
    let clamped = biased(limit);
    let x3 = b.map(|x| -limit * x.signum());
    for j in 0..3 {
        assert!(
            kd[j] * b[j].abs() > ki[j] * limit,
            "axis {j} would not clamp"
        );
    }
    let mut x1 = Vector3::zeros();
    for _ in 0..50 {
        let (w, _) = euler_rate_matrix(&x1, 80f64.to_radians().cos());
        x1 = -(kd.component_mul(&(w * b)) + ki.component_mul(&x3)).component_div(&kp);
    }
    let out = run(&clamped);
    let last = out.samples.last().unwrap();
    for j in 0..3 {
        let expected = x1[j].to_degrees();
        assert!(
            (last.err_deg[j] - expected).abs() < 1e-9 * expected.abs(),
            "axis {j}: steady error {} deg, the clamped integral predicts {expected} deg",
            last.err_deg[j]
        );
    }
}
