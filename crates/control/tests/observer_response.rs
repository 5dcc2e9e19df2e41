//! The observer's response to known inputs against Δ̂(s) = G(s)·Δ(s), G = g²/(s + g)² (eq. 29).
//!
//! The observer sees only x1 and the applied u. Holding x1 = 0 and applying
//! u = −Δ makes its input exactly Δ (eq. 26 with ẍ1 = 0), and a step in u is
//! exactly constant over every sample, so the only error left is the
//! discretisation's own: it must shrink at the method's order as h halves.

use hexadob_control::{Discretization, DisturbanceObserver, ObserverSettings};
use nalgebra::Vector3;

const METHODS: [Discretization; 3] = [
    Discretization::Euler,
    Discretization::RungeKutta4,
    Discretization::AdamsBashforth2,
];

fn observer(method: Discretization, g: Vector3<f64>) -> DisturbanceObserver<f64> {
    DisturbanceObserver::new(ObserverSettings {
        g_obs_rad_s: g,
        v_nominal: Vector3::new(2.2e-6, 2.2e-6, 6.1e-9),
        discretization: method,
        enabled: true,
    })
    .unwrap()
}

/// Closed form of a unit step through g²/(s+g)²: 1 − (1 + g·t)·e^(−g·t).
fn step_response(g: f64, t: f64) -> f64 {
    1.0 - (1.0 + g * t) * (-g * t).exp()
}

/// Largest error of Δ̂ against the closed-form step response over 0 ≤ t ≤ 3 s.
fn max_step_error(method: Discretization, h: f64) -> f64 {
    let g = Vector3::new(1.0, 2.0, 5.0);
    let delta = Vector3::new(1.0, -2.0, 0.5);
    let mut obs = observer(method, g);
    let x1 = Vector3::zeros();
    let u = -delta;
    let n = (3.0 / h).round() as usize;
    let mut worst: f64 = 0.0;
    for k in 0..=n {
        let t = k as f64 * h;
        let est = obs.estimate(&x1);
        for i in 0..3 {
            let expected = delta[i] * step_response(g[i], t);
            worst = worst.max((est[i] - expected).abs() / delta[i].abs());
        }
        obs.update(&x1, &u, h);
    }
    worst
}

#[test]
fn step_in_delta_gives_the_filtered_step_response() {
    // At 1 kHz, g up to 5 rad/s: errors of order (g·h)^p.
    let bounds = [
        (Discretization::Euler, 2e-3),
        (Discretization::RungeKutta4, 1e-10),
        // AB2: local constant ~ 1/2 of (g·h)^2 with g = 5, h = 1e-3: 1.25e-5.
        (Discretization::AdamsBashforth2, 2.5e-5),
    ];
    for (method, bound) in bounds {
        let e = max_step_error(method, 1e-3);
        assert!(e < bound, "{method:?}: max error {e:e} above {bound:e}");
    }
}

#[test]
fn discretisations_converge_at_their_order() {
    for method in METHODS {
        let e1 = max_step_error(method, 0.02);
        let e2 = max_step_error(method, 0.01);
        let e3 = max_step_error(method, 0.005);
        let p1 = (e1 / e2).log2();
        let p2 = (e2 / e3).log2();
        let p = f64::from(method.order());
        assert!(
            (p1 - p).abs() < 0.3 && (p2 - p).abs() < 0.3,
            "{method:?}: observed orders {p1:.3}, {p2:.3}, expected {p}"
        );
    }
}

/// Fits a·sin(ωt) + b·cos(ωt) to samples by least squares; returns (gain, phase).
fn fit_sine(t: &[f64], y: &[f64], omega: f64) -> (f64, f64) {
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (ti, yi) in t.iter().zip(y) {
        let (s, c) = (omega * ti).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += yi * s;
        yc += yi * c;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    ((a * a + b * b).sqrt(), b.atan2(a))
}

#[test]
fn sine_in_delta_has_the_gain_and_phase_of_g() {
    let h = 1e-3;
    let g = Vector3::new(1.0, 2.0, 5.0);
    for method in METHODS {
        for omega in [0.5, 1.2, 4.0] {
            let mut obs = observer(method, g);
            let x1 = Vector3::zeros();
            let (mut ts, mut ys) = (Vec::new(), [Vec::new(), Vec::new(), Vec::new()]);
            let n_settle = (20.0 / h) as usize;
            let period = 2.0 * std::f64::consts::PI / omega;
            let n_fit = (4.0 * period / h).round() as usize;
            for k in 0..(n_settle + n_fit) {
                let t = k as f64 * h;
                if k >= n_settle {
                    ts.push(t);
                    let est = obs.estimate(&x1);
                    for i in 0..3 {
                        ys[i].push(est[i]);
                    }
                }
                let delta = (omega * t).sin();
                obs.update(&x1, &Vector3::repeat(-delta), h);
            }
            for i in 0..3 {
                let (gain, phase) = fit_sine(&ts, &ys[i], omega);
                let gi = g[i];
                let expected_gain = gi * gi / (omega * omega + gi * gi);
                // Euler and RK4 hold the sampled input over each step: a delay of
                // h/2. AB2 combines the derivatives at t_k and t_(k-1), which
                // extrapolates the input linearly to the middle of the step, so it
                // has no such delay.
                let hold_delay = if method == Discretization::AdamsBashforth2 {
                    0.0
                } else {
                    h / 2.0
                };
                let expected_phase = -2.0 * (omega / gi).atan() - omega * hold_delay;
                // Euler's own error is O(g·h); RK4 and AB2 leave only the hold.
                let tol = if method == Discretization::Euler {
                    5.0 * gi * h
                } else {
                    2e-5
                };
                assert!(
                    ((gain - expected_gain) / expected_gain).abs() < tol,
                    "{method:?} axis {i} w={omega}: gain {gain} vs {expected_gain}"
                );
                assert!(
                    (phase - expected_phase).abs() < tol,
                    "{method:?} axis {i} w={omega}: phase {phase} vs {expected_phase}"
                );
            }
        }
    }
}
