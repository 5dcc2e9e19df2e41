//! Closed-loop runs of the paper presets, with assertions that could fail:
//! initial conditions, the true total disturbance of eq. 26, the observer's
//! Δ̂ = G(s)·Δ (eq. 29), and Case 3 against Case 2.

use hexadob_sim::{RunOutput, Scenario, Simulation};

fn preset(text: &str) -> Scenario {
    Scenario::from_toml_str(text).unwrap()
}

fn run(s: &Scenario) -> RunOutput {
    Simulation::new(s, &[]).unwrap().run(true, |_| {}).unwrap()
}

const CASE1_HOVER: &str = include_str!("../../study/presets/paper-case1-hover.toml");
const CASE2_HOVER: &str = include_str!("../../study/presets/paper-case2-hover.toml");
const CASE3_HOVER: &str = include_str!("../../study/presets/paper-case3-hover.toml");
const CASE3_AGGRESSIVE: &str = include_str!("../../study/presets/paper-case3-aggressive.toml");

#[test]
fn case1_hover_starts_at_minus1_1_0_degrees() {
    let mut s = preset(CASE1_HOVER);
    s.simulation.duration_s = 0.1;
    let out = run(&s);
    let first = out.samples[0];
    assert_eq!(first.t_s, 0.0);
    for (got, want) in first.eta_deg.iter().zip([-1.0, 1.0, 0.0]) {
        assert!((got - want).abs() < 1e-12, "{:?}", first.eta_deg);
    }
}

#[test]
fn case3_hover_errors_are_far_smaller_than_case2_hover() {
    // Measured on the full 30 s presets: ultimate bounds 0.395/0.0270 = 14.6
    // (roll), 0.340/0.0121 = 28 (pitch), 0.181/0.00245 = 74 (yaw).
    let c2 = run(&preset(CASE2_HOVER)).metrics;
    let c3 = run(&preset(CASE3_HOVER)).metrics;
    for ((name, a2), a3) in ["phi", "theta", "psi"]
        .iter()
        .zip(c2.axes.as_array())
        .zip(c3.axes.as_array())
    {
        let ratio = a2.ultimate_bound_deg / a3.ultimate_bound_deg;
        assert!(ratio > 10.0, "{name}: case 2 / case 3 bound ratio {ratio}");
        assert!(a2.rms_err_deg / a3.rms_err_deg > 10.0, "{name}: rms ratio");
    }
}

/// Filters samples of Δ through the exact ZOH discretisation of g²/(s+g)².
fn filter_g(delta: &[f64], g: f64, h: f64) -> Vec<f64> {
    // States (y, y'), y'' = g²(Δ − y) − 2g·y'; x⁺ = x* + Φ(x − x*), x* = (Δ, 0).
    let a = -g;
    let e = (a * h).exp();
    let (p11, p12, p21, p22) = (e * (1.0 - a * h), e * h, -a * a * h * e, e * (1.0 + a * h));
    let (mut y, mut yd) = (0.0, 0.0);
    let mut out = Vec::with_capacity(delta.len());
    for d in delta {
        out.push(y);
        let dy = y - d;
        y = d + p11 * dy + p12 * yd;
        yd = p21 * dy + p22 * yd;
    }
    out
}

#[test]
fn case3_hover_observer_estimates_g_filtered_total_disturbance() {
    let s = preset(CASE3_HOVER);
    let out = run(&s);
    let h = 1.0 / s.controller.rate_hz;
    let g = s.controller.observer_bandwidth_rad_s;
    for (axis, &g_axis) in g.iter().enumerate() {
        let delta: Vec<f64> = out.samples.iter().map(|x| x.delta[axis]).collect();
        let dhat: Vec<f64> = out.samples.iter().map(|x| x.delta_hat[axis]).collect();
        let filtered = filter_g(&delta, g_axis, h);
        let rms = |v: &mut dyn Iterator<Item = f64>| {
            let (mut s, mut n) = (0.0, 0.0);
            for x in v {
                s += x * x;
                n += 1.0;
            }
            (s / n).sqrt()
        };
        let scale = rms(&mut delta.iter().copied());
        let err = rms(&mut dhat.iter().zip(&filtered).map(|(a, b)| a - b));
        // Δ̂ = G(s)·Δ to within 1 % of |Δ|: the observer (eqs. 31–33) sees the
        // same Δ as eq. 26 computes from the plant's own derivative.
        assert!(
            err < 0.01 * scale,
            "axis {axis}: rms(dhat - G delta) {err} vs rms(delta) {scale}"
        );
    }
}

#[test]
fn true_total_disturbance_matches_finite_differences_of_the_error() {
    // Eq. 26, Δ = (V^N)⁻¹·ẍ1 − u, checked against an independent estimate of
    // ẍ1: the central second difference of the recorded tracking error. The
    // input is held over each sample, so ẍ1 jumps at t_k and the difference
    // sees the mean of the accelerations before and after; that, and the
    // O(h²) truncation, bound the agreement (measured: below 1e-3 of |Δ|).
    let s = preset(CASE2_HOVER);
    let out = run(&s);
    let h = 1.0 / s.controller.rate_hz;
    let v = s.vehicle.v_diag();
    for axis in 0..3 {
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for k in 1..out.samples.len() - 1 {
            let e = |j: usize| out.samples[j].err_deg[axis].to_radians();
            let x1_ddot = (e(k + 1) - 2.0 * e(k) + e(k - 1)) / (h * h);
            let u_mean = 0.5 * (out.samples[k].u[axis] + out.samples[k - 1].u[axis]);
            let fd = x1_ddot / v[axis] - u_mean;
            let d = out.samples[k].delta[axis];
            worst = worst.max((fd - d).abs());
            scale = scale.max(d.abs());
        }
        assert!(worst < 1e-3 * scale, "axis {axis}: {worst} vs {scale}");
    }
}

#[test]
fn same_scenario_same_numbers_bit_for_bit() {
    let mut s = preset(CASE3_AGGRESSIVE);
    s.simulation.duration_s = 2.0;
    s.sensors.gyro_noise_std_rad_s = [0.003; 3];
    s.sensors.seed = 7;
    let a = run(&s);
    let b = run(&s);
    assert_eq!(a.samples, b.samples);
    s.sensors.seed = 8;
    let c = run(&s);
    assert_ne!(a.samples, c.samples);
}

/// Largest attitude difference between two runs, deg.
fn max_diff(a: &RunOutput, b: &RunOutput) -> f64 {
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(x, y)| (0..3).map(move |i| (x.eta_deg[i] - y.eta_deg[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn halving_the_plant_step_shrinks_the_change_at_rk4_order() {
    // Aggressive references at a coarse 50 Hz control rate, so the plant's
    // integration error stands well above rounding.
    let mut s = preset(CASE3_AGGRESSIVE);
    s.simulation.duration_s = 6.0;
    s.controller.rate_hz = 50.0;
    let runs: Vec<RunOutput> = [1, 2, 4]
        .iter()
        .map(|n| {
            let mut t = s.clone();
            t.simulation.plant_steps_per_control = *n;
            run(&t)
        })
        .collect();
    let d12 = max_diff(&runs[0], &runs[1]);
    let d24 = max_diff(&runs[1], &runs[2]);
    let ratio = d12 / d24;
    // RK4: error ~ h^4, so differences shrink ~16x per halving.
    assert!(
        (11.0..23.0).contains(&ratio),
        "ratio {ratio} (d12 {d12:e}, d24 {d24:e})"
    );
}

/// The f32 flight code's command is within 2·10⁻⁵ of the f64 one relative
/// to |u| (`control/tests/closed_loop.rs`, `f32_and_f64_controllers_agree`).
/// In the closed loop that rounding is an input error of 2·10⁻⁵·|u| beside
/// the residual disturbance (1 − G)·Δ that sets the ultimate bound, and with
/// the observer compensating |u| ≈ |Δ|: the bound moves by at most
/// 2·10⁻⁵/|1 − G(jω)|, ω the frequency of w (eq. 48) on that axis. For g =
/// (1, 2, 5) rad/s that is 1.7·10⁻⁵, 2.2·10⁻⁵ and 1.0·10⁻⁴ (measured:
/// 1.3·10⁻⁵, 4.7·10⁻⁶, 3.7·10⁻⁶).
#[test]
fn f32_flight_code_tracks_like_f64() {
    const F32_COMMAND_REL: f64 = 2e-5;
    let mut s = preset(CASE3_HOVER);
    s.simulation.duration_s = 10.0;
    s.simulation.settle_time_s = Some(5.0);
    let a = run(&s).metrics;
    s.controller.precision = hexadob_sim::scenario::Precision::F32;
    let b = run(&s).metrics;
    let g = s.controller.observer_bandwidth_rad_s;
    let omega = s.disturbance.sine[0].frequency_rad_s;
    for (i, (x, y)) in a.axes.as_array().iter().zip(b.axes.as_array()).enumerate() {
        let (w, g) = (omega[i], g[i]);
        // |1 − G(jω)| for G = g²/(s + g)² (eq. 29).
        let residual = w * (w * w + 4.0 * g * g).sqrt() / (w * w + g * g);
        let tolerance = F32_COMMAND_REL / residual;
        let rel = (x.ultimate_bound_deg - y.ultimate_bound_deg).abs() / x.ultimate_bound_deg;
        assert!(
            rel < tolerance,
            "axis {i}: f32 vs f64 bound {} vs {} deg: {rel:e} apart, above {tolerance:e}",
            x.ultimate_bound_deg,
            y.ultimate_bound_deg
        );
    }
}

#[test]
fn zero_observer_start_kicks_by_g_squared_x1_over_v_and_bumpless_does_not() {
    // Case 3's observer on Case 1's initial attitude (−1°, 1°, 0°): with
    // q1 = q2 = 0 the first estimate is Δ̂ = g²·(x1 − q2)/V^N = g²·x1(0)/V^N
    // (eq. 30), and u carries −Δ̂ (eq. 33); the bumpless start gives Δ̂ = 0.
    let mut s = preset(CASE3_HOVER);
    s.simulation.initial_attitude_deg = [-1.0, 1.0, 0.0];
    s.simulation.duration_s = 0.2;
    s.controller.observer_start = hexadob_control::ObserverStart::Bumpless;
    let bumpless = run(&s);
    s.controller.observer_start = hexadob_control::ObserverStart::Zero;
    let zero = run(&s);
    let g = s.controller.observer_bandwidth_rad_s;
    let v = s.vehicle.v_diag();
    let (b0, z0) = (&bumpless.samples[0], &zero.samples[0]);
    assert_eq!(b0.delta_hat, [0.0; 3]);
    for i in 0..3 {
        let x1 = z0.err_deg[i].to_radians();
        let kick = g[i] * g[i] * x1 / v[i];
        assert!(
            (z0.delta_hat[i] - kick).abs() <= 1e-12 * kick.abs(),
            "axis {i}: Δ̂(0) = {} vs g²·x1/V^N = {kick}",
            z0.delta_hat[i]
        );
        // Same u_LQR at the first sample; the zero start adds u_dist = −Δ̂.
        let du = z0.u[i] - b0.u[i];
        assert!(
            (du + kick).abs() <= 1e-9 * kick.abs().max(1.0),
            "axis {i}: {du} vs {}",
            -kick
        );
    }
    // The kick is large against the bumpless start's first input on roll and pitch.
    assert!(z0.delta_hat[0].abs() > 10.0 * b0.u[0].abs());
}
