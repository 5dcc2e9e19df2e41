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
        // Each column j of the observer map is the open map times 1 − G_j(jω). "with" comes
        // from the 15-state realisation, "without" from (A_H, B): independent evaluations,
        // compared relative to the column's size (off-axis entries are rounding noise).
        for j in 0..3 {
            let f = Complex::new(1.0, 0.0) - observer_filter_response(g[j], w);
            let col = (0..3)
                .map(|i| (without[(i, j)] * f).norm())
                .fold(0.0, f64::max);
            for i in 0..3 {
                let expected = without[(i, j)] * f;
                assert!(
                    (with[(i, j)] - expected).norm() <= 1e-10 * col,
                    "w={w} ({i},{j}): {} vs {expected}",
                    with[(i, j)]
                );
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

// ---- The general L1 norm against closed forms ----

use hexadob_design::frequency::{
    disturbance_to_error_response, frequency_response, observer_filter_frequency_response,
};
use hexadob_design::robustness::l1_norm;
use hexadob_design::system::{disturbance_loop, observer_filter, StateSpace};
use nalgebra::DMatrix;

fn ss(a: &[f64], n: usize, b: &[f64], m: usize, c: &[f64], p: usize) -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(n, n, a),
        DMatrix::from_row_slice(n, m, b),
        DMatrix::from_row_slice(p, n, c),
        DMatrix::zeros(p, m),
    )
    .expect("valid system")
}

fn assert_l1(sys: &StateSpace, exact: f64, what: &str) {
    let r = l1_norm(sys, &L1Settings::default()).expect("stable system");
    let err = (r.value - exact).abs();
    assert!(
        err <= r.error_estimate.max(1e-14 * exact),
        "{what}: {} vs {exact}: error {err:e} above the estimate {:e}",
        r.value,
        r.error_estimate
    );
    assert!(r.converged, "{what}: not converged: {r:?}");
    assert!(
        r.error_estimate <= 1e-6 * exact,
        "{what}: estimate {:e}",
        r.error_estimate
    );
}

#[test]
fn l1_of_a_first_order_lag_is_one_over_a() {
    for a in [1e-3, 1.0, 50.0] {
        assert_l1(
            &ss(&[-a], 1, &[1.0], 1, &[1.0], 1),
            1.0 / a,
            &format!("e^(-{a} t)"),
        );
    }
}

#[test]
fn l1_of_a_lightly_damped_oscillator() {
    // h(t) = e^{−ζt}·sin t: ∫|h| = Σ_k e^{−ζkπ}·(1 + e^{−ζπ})/(1 + ζ²) = coth(ζπ/2)/(1 + ζ²),
    // with a sign change every π: 100+ kinks for ζ = 0.01.
    for zeta in [0.5f64, 0.05, 0.01] {
        let sys = ss(
            &[-zeta, 1.0, -1.0, -zeta],
            2,
            &[0.0, 1.0],
            1,
            &[1.0, 0.0],
            1,
        );
        let x = zeta * std::f64::consts::PI / 2.0;
        let exact = (x.cosh() / x.sinh()) / (1.0 + zeta * zeta);
        assert_l1(&sys, exact, &format!("damped sine zeta={zeta}"));
    }
}

#[test]
fn l1_of_a_stiff_response_with_a_sign_change() {
    // h(t) = e^{−0.001t} − 2e^{−5t}: negative until t* = ln 2/4.999, then positive.
    // ∫|h| = ∫h + 2∫₀^{t*}(−h) = (1000 − 0.4) + 2[(2/5)(1 − e^{−5t*}) − 1000(1 − e^{−0.001t*})].
    let sys = ss(
        &[-0.001, 0.0, 0.0, -5.0],
        2,
        &[1.0, 1.0],
        1,
        &[1.0, -2.0],
        1,
    );
    let ts = 2f64.ln() / 4.999;
    let neg = 0.4 * (1.0 - (-5.0 * ts).exp()) - 1000.0 * (-(-0.001 * ts).exp_m1());
    let exact = 999.6 + 2.0 * neg;
    assert_l1(&sys, exact, "stiff sign change");
}

#[test]
fn l1_takes_the_largest_row_and_counts_the_feedthrough() {
    // Two outputs: y1 = x1 + x2 (h = e^{−t} + e^{−2t}·... per input), y2 = D·u only.
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 3.0, -0.5]),
    )
    .expect("system");
    let r = l1_norm(&sys, &L1Settings::default()).expect("l1");
    // Row 1: ∫e^{−t} + ∫e^{−2t} = 1.5; row 2: |3| + |−0.5| = 3.5.
    assert!((r.row_norms[0] - 1.5).abs() < 1e-5, "{}", r.row_norms[0]);
    assert!((r.row_norms[1] - 3.5).abs() < 1e-15);
    assert!((r.value - 3.5).abs() < 1e-15);
}

/// ∫|h| for h(t) = α e^{−at} + β e^{−gt} + γ t e^{−gt} (the partial fractions of
/// (s² + 2gs)/((s + a)(s + g)²)), integrated exactly between the roots of h, which are found
/// by bisection on a fine scan — an evaluation independent of matrix exponentials.
fn l1_partial_fractions(a: f64, g: f64) -> f64 {
    let alpha = a * (a - 2.0 * g) / ((g - a) * (g - a));
    let beta = g * g / ((a - g) * (a - g));
    let gamma = g * g / (g - a);
    let h = |t: f64| alpha * (-a * t).exp() + (beta + gamma * t) * (-g * t).exp();
    // Antiderivative H with H(∞) = 0.
    let big_h = |t: f64| {
        -alpha / a * (-a * t).exp() - (beta / g + gamma * (t / g + 1.0 / (g * g))) * (-g * t).exp()
    };
    let t_end = 80.0 / a.min(g);
    let n = 200_000;
    let mut roots = vec![];
    let mut prev = h(0.0);
    for i in 1..=n {
        let t = t_end * i as f64 / n as f64;
        let v = h(t);
        if prev * v < 0.0 {
            let (mut lo, mut hi) = (t_end * (i - 1) as f64 / n as f64, t);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if h(mid) * prev > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        prev = v;
    }
    let mut pts = vec![0.0];
    pts.extend(roots);
    let mut total = 0.0;
    for w in pts.windows(2) {
        total += (big_h(w[1]) - big_h(w[0])).abs();
    }
    total + big_h(*pts.last().expect("at least t = 0")).abs()
}

#[test]
fn delta_g_of_a_first_order_loop_matches_partial_fractions() {
    // A_H = −a (one state per axis), B = 1: T(s) = (I − G(s))/(s + a), including a stiff case
    // (a = 0.01 against g = 1).
    for (a, g) in [(0.7, 2.0), (3.0, 1.0), (0.01, 1.0)] {
        let sys = disturbance_loop(
            &DMatrix::from_element(1, 1, -a),
            &DMatrix::from_element(1, 1, 1.0),
            Some(&[g]),
        )
        .expect("loop");
        let exact = l1_partial_fractions(a, g);
        assert_l1(&sys, exact, &format!("a={a} g={g}"));
    }
}

fn paper_design() -> hexadob_design::lqr::AttitudeLqr {
    design_attitude_lqr(
        &paper::v_nominal(),
        &paper::q_weight(),
        &paper::r_weight(),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .expect("paper design")
}

#[test]
fn delta_g_of_the_paper_design_is_accurate_and_bounded_below_by_the_frequency_response() {
    let lqr = paper_design();
    let a_h = lqr.closed_loop_matrix();
    let g = paper::observer_bandwidths();
    let d = delta_g(&a_h, &lqr.b, &g, &L1Settings::default()).expect("delta_G");
    assert!(d.converged, "{d:?}");
    assert!(d.error_estimate <= 1e-6 * d.value, "{d:?}");
    // ∫|h_kj| ≥ |T_kj(jω)| for every ω, so δ_G ≥ max_ω max_k Σ_j |T_kj(jω)|.
    let sys = disturbance_loop(
        &DMatrix::from_column_slice(9, 9, a_h.as_slice()),
        &DMatrix::from_column_slice(9, 3, lqr.b.as_slice()),
        Some(g.as_slice()),
    )
    .expect("loop");
    let r = frequency_response(&sys, &log_grid(1e-6, 1e2, 400).expect("grid")).expect("response");
    let mut lower = 0.0f64;
    for h in &r.values {
        for k in 0..9 {
            lower = lower.max((0..3).map(|j| h[(k, j)].norm()).sum());
        }
    }
    assert!(
        lower <= d.value * (1.0 + 1e-9),
        "lower bound {lower} above delta_G {}",
        d.value
    );
    // and not far below it (the responses are smooth, so the bounds are of the same order).
    assert!(
        lower >= 0.1 * d.value,
        "lower bound {lower} vs delta_G {}",
        d.value
    );
}

#[test]
fn observer_filter_realisation_matches_its_formula() {
    let g = Vector3::new(1.0, 2.0, 5.0);
    let omega = log_grid(1e-2, 1e3, 60).expect("grid");
    let formula = observer_filter_frequency_response(&g, &omega).expect("formula");
    let realised = frequency_response(&observer_filter(g.as_slice()).expect("filter"), &omega)
        .expect("realised");
    for axis in 0..3 {
        let mag = formula.magnitude(axis, axis);
        let ph = formula.phase_deg(axis, axis);
        let mag_r = realised.magnitude(axis, axis);
        let ph_r = realised.phase_deg(axis, axis);
        for (k, &w) in omega.iter().enumerate() {
            let gi = g[axis];
            assert!((mag[k] - gi * gi / (w * w + gi * gi)).abs() <= 1e-14);
            assert!((ph[k] + 2.0 * (w / gi).atan().to_degrees()).abs() <= 1e-9);
            assert!((mag_r[k] - mag[k]).abs() <= 1e-12 * mag[k]);
            assert!((ph_r[k] - ph[k]).abs() <= 1e-9);
        }
    }
}

#[test]
fn disturbance_map_over_a_grid_matches_the_per_axis_closed_form() {
    // Per axis, x₁/Δ = v·s/(s³ + v k₂ s² + v k₁ s + v k₃) without the observer, times
    // 1 − g²/(s + g)² with it.
    let lqr = paper_design();
    let a_h = lqr.closed_loop_matrix();
    let g = paper::observer_bandwidths();
    let omega = log_grid(1e-5, 1e2, 50).expect("grid");
    let with = disturbance_to_error_response(&a_h, &lqr.b, Some(&g), &omega).expect("with");
    let without = disturbance_to_error_response(&a_h, &lqr.b, None, &omega).expect("without");
    for (k, &w) in omega.iter().enumerate() {
        let s = Complex::new(0.0, w);
        for i in 0..3 {
            let v = paper::v_nominal()[i];
            let (k1, k2, k3) = (lqr.k[(i, i)], lqr.k[(i, i + 3)], lqr.k[(i, i + 6)]);
            let open = s * v / (s * s * s + s * s * (v * k2) + s * (v * k1) + v * k3);
            let f = Complex::new(1.0, 0.0) - observer_filter_response(g[i], w);
            let got0 = without.values[k][(i, i)];
            let got1 = with.values[k][(i, i)];
            assert!((got0 - open).norm() <= 1e-8 * open.norm(), "w={w} axis {i}");
            assert!(
                (got1 - open * f).norm() <= 1e-8 * (open * f).norm(),
                "w={w} axis {i}"
            );
        }
    }
    // The observer suppresses the disturbance at low frequency: |x₁/Δ| much smaller.
    let m_with = with.magnitude(0, 0);
    let m_without = without.magnitude(0, 0);
    assert!(m_with[0] < 1e-3 * m_without[0]);
}

#[test]
fn system_shapes_are_checked() {
    let e = StateSpace::new(
        DMatrix::zeros(2, 2),
        DMatrix::zeros(3, 1),
        DMatrix::zeros(1, 2),
        DMatrix::zeros(1, 1),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            hexadob_design::DesignError::DimensionMismatch { name: "B", .. }
        ),
        "{e}"
    );
    let e = disturbance_loop(
        &DMatrix::from_element(1, 1, -1.0),
        &DMatrix::from_element(1, 1, 1.0),
        Some(&[1.0, 2.0]),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("one observer bandwidth per column"),
        "{e}"
    );
}

#[test]
#[ignore = "prints the paper's delta_G sweep; run with --ignored --nocapture"]
fn print_paper_delta_g() {
    let lqr = paper_design();
    let a_h = lqr.closed_loop_matrix();
    let sweep = delta_g_sweep(
        &a_h,
        &lqr.b,
        &paper::observer_bandwidths(),
        &[0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0],
        &L1Settings::default(),
    )
    .expect("sweep");
    for (c, d) in sweep {
        println!(
            "c={c}: delta_G = {:.9e} ± {:.1e} (tail {:.1e}, {} samples, horizon {:.3e} s)",
            d.value, d.error_estimate, d.tail_bound, d.samples, d.horizon_s
        );
    }
}
