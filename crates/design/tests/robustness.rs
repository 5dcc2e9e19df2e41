//! Section 4: G(s), the closed-loop disturbance transfer, and δ_G of Theorem 9.

use hexadob_design::lqr::{design_attitude_lqr, InputUnits};
use hexadob_design::paper;
use hexadob_design::riccati::CareSettings;
use hexadob_design::robustness::{
    delta_g, delta_g_sweep, disturbance_to_error, log_grid, observer_filter_response, L1Settings,
};
use nalgebra::{Complex, SMatrix, Vector3};

/// A_H = −a·I with B feeding x1 of each axis directly: each output's response
/// to Δ_j is (I − G(s))/(s + a) alone.
fn decoupled(a: f64) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>) {
    let a_h = SMatrix::<f64, 9, 9>::identity() * -a;
    let mut b = SMatrix::<f64, 9, 3>::zeros();
    for i in 0..3 {
        b[(i, i)] = 1.0;
    }
    (a_h, b)
}

/// ∫|h| for h(t) = α e^{−at} + β e^{−gt} + γ t e^{−gt}, the partial fractions of
/// (s² + 2gs)/((s + a)(s + g)²), by composite Simpson on a fine uniform grid.
fn l1_closed_form(a: f64, g: f64) -> f64 {
    let alpha = (a * a - 2.0 * a * g) / ((g - a) * (g - a));
    let gamma = -g * g / (a - g);
    let beta = 1.0 - alpha;
    let h = |t: f64| alpha * (-a * t).exp() + beta * (-g * t).exp() + gamma * t * (-g * t).exp();
    let t_end = 60.0 / a.min(g);
    let n = 2_000_000;
    let dt = t_end / n as f64;
    let mut s = h(0.0).abs() + h(t_end).abs();
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * h(i as f64 * dt).abs();
    }
    s * dt / 3.0
}

#[test]
fn delta_g_matches_an_independent_l1_integral() {
    for (a, g) in [(0.7, 2.0), (3.0, 1.0)] {
        let (a_h, b) = decoupled(a);
        let d = delta_g(&a_h, &b, &Vector3::repeat(g), &L1Settings::default()).unwrap();
        let expected = l1_closed_form(a, g);
        // The stated error estimate covers the true error, and is small.
        let err = (d.value - expected).abs();
        assert!(
            err <= d.error_estimate && d.error_estimate < 2e-6 * expected,
            "a={a} g={g}: {} vs {expected} (estimate {:e})",
            d.value,
            d.error_estimate
        );
        assert!(d.converged);
        // Rows of x2, x3 see nothing.
        assert_eq!(d.row_norms[5], 0.0);
    }
}

#[test]
fn delta_g_of_the_paper_design_falls_as_the_bandwidth_grows() {
    let lqr = design_attitude_lqr(
        &paper::v_nominal(),
        &paper::q_weight(),
        &paper::r_weight(),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .unwrap();
    let a_h = lqr.closed_loop_matrix();
    let g0 = Vector3::new(1.0, 2.0, 5.0);
    let sweep = delta_g_sweep(
        &a_h,
        &lqr.b,
        &g0,
        &[0.5, 1.0, 2.0, 4.0, 8.0],
        &L1Settings::default(),
    )
    .unwrap();
    for pair in sweep.windows(2) {
        assert!(
            pair[1].1.value < pair[0].1.value,
            "delta_G did not fall: c={} {} -> c={} {}",
            pair[0].0,
            pair[0].1.value,
            pair[1].0,
            pair[1].1.value
        );
    }
    // The error estimate is small against the value.
    for (_, d) in &sweep {
        assert!(d.error_estimate < 1e-3 * d.value, "{d:?}");
    }
}

#[test]
fn frequency_response_equals_direct_evaluation() {
    let lqr = design_attitude_lqr(
        &paper::v_nominal(),
        &paper::q_weight(),
        &paper::r_weight(),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .unwrap();
    let a_h = lqr.closed_loop_matrix();
    let g = Vector3::new(1.0, 2.0, 5.0);
    for w in log_grid(1e-4, 10.0, 7).unwrap() {
        let with = disturbance_to_error(&a_h, &lqr.b, Some(&g), w).unwrap();
        let without = disturbance_to_error(&a_h, &lqr.b, None, w).unwrap();
        // Each column j of the observer map is the open map times 1 - G_j(jw).
        for i in 0..3 {
            for j in 0..3 {
                let f = Complex::new(1.0, 0.0) - observer_filter_response(g[j], w);
                let expected = without[(i, j)] * f;
                assert!((with[(i, j)] - expected).norm() <= 1e-12 * expected.norm().max(1e-300));
            }
        }
        // The decoupled diagonal without observer: x1_i/Δ_i = V_i / (s³ + V k_d s² + V k_p s + V k_i) · s
        // written from the closed-loop characteristic polynomial of axis i.
        for i in 0..3 {
            let v = paper::v_nominal()[i];
            let (kp, kd, ki) = (lqr.k[(i, i)], lqr.k[(i, i + 3)], lqr.k[(i, i + 6)]);
            let s = Complex::new(0.0, w);
            let expected = s * v / (s * s * s + s * s * (v * kd) + s * (v * kp) + v * ki);
            assert!(
                (without[(i, i)] - expected).norm() <= 1e-8 * expected.norm(),
                "axis {i} w={w}: {} vs {expected}",
                without[(i, i)]
            );
        }
    }
}

#[test]
fn bad_inputs_are_rejected() {
    let (a_h, b) = decoupled(1.0);
    assert!(delta_g(
        &a_h,
        &b,
        &Vector3::new(1.0, -1.0, 1.0),
        &L1Settings::default()
    )
    .is_err());
    let unstable = SMatrix::<f64, 9, 9>::identity();
    let e = delta_g(&unstable, &b, &Vector3::repeat(1.0), &L1Settings::default()).unwrap_err();
    assert!(e.to_string().contains("not Hurwitz"), "{e}");
    let bad = L1Settings {
        rel_tol: 0.0,
        ..L1Settings::default()
    };
    assert!(delta_g(&a_h, &b, &Vector3::repeat(1.0), &bad).is_err());
}
