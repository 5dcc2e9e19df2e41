//! Property tests of the CARE solver on random stabilisable/detectable systems.
//!
//! A = (M − σ·ρ·I)·10^a with M random (entries in (−1, 1), spectral radius ρ ≈ √(n/3)) and
//! σ ∈ [0.3, 1.5], so that anywhere from about half to none of the modes are unstable;
//! B, C random (m, p ≤ 4 columns/rows, at least n/8) with magnitudes 10^±1.5; Q = CᵀC (rank
//! p, detectable generically); R random SPD with eigenvalues 10^±1.5. (These intrinsic
//! magnitudes still span the regimes from expensive to very cheap control, G·Q/A² ≈ 10^±10;
//! wider ranges reach problems, e.g. cheap control of non-minimum-phase plants with pole
//! ratios of 10⁹, whose stabilising solution is not resolvable in double precision.) The
//! problem is then
//! posed in badly scaled coordinates x = D·x̃, u = T·ũ with D, T diagonal with entries
//! 10^±6 (Ã = D⁻¹AD, B̃ = D⁻¹BT, Q̃ = DQD, R̃ = TRT, whose solution is S̃ = DSD).
//! Checked: small relative residual, S symmetric PSD, A − BK Hurwitz, and that the scaled
//! problem gives the same solution as the unscaled one.

use hexadob_design::riccati::{solve_care, CareSettings, CareSolution};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    n: usize,
    m: usize,
    p: usize,
    a: Vec<f64>,
    a_exp: f64,
    shift: f64,
    b: Vec<f64>,
    b_exp: f64,
    c: Vec<f64>,
    c_exp: f64,
    r: Vec<f64>,
    r_exps: Vec<f64>,
    state_exps: Vec<f64>,
    input_exps: Vec<f64>,
}

/// Entries ±[0.1, 1): never zero, so shrinking cannot make a generic system degenerate
/// (a zero B or C is not stabilisable/detectable).
fn entries(len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        (0.1f64..1.0, prop::bool::ANY).prop_map(|(m, s)| if s { m } else { -m }),
        len,
    )
}

fn case(n_range: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Case> {
    (n_range, 1usize..=4, 1usize..=4).prop_flat_map(|(n, m, p)| {
        // At least one input and one output per 8 states: single-input systems with 20–30
        // states and several unstable modes are numerically uncontrollable (the LQR is then
        // as ill-conditioned as pole placement), which is not what this test is about.
        let m = m.max(n.div_ceil(8)).min(n);
        let p = p.max(n.div_ceil(8)).min(n);
        (
            entries(n * n),
            (-1.5f64..1.5, 0.3f64..1.5),
            entries(n * m),
            -1.5f64..1.5,
            entries(p * n),
            -1.5f64..1.5,
            entries(m * m),
            prop::collection::vec(-1.5f64..1.5, m),
            prop::collection::vec(-6.0f64..6.0, n),
            prop::collection::vec(-6.0f64..6.0, m),
        )
            .prop_map(
                move |(
                    a,
                    (a_exp, shift),
                    b,
                    b_exp,
                    c,
                    c_exp,
                    r,
                    r_exps,
                    state_exps,
                    input_exps,
                )| Case {
                    n,
                    m,
                    p,
                    a,
                    a_exp,
                    shift,
                    b,
                    b_exp,
                    c,
                    c_exp,
                    r,
                    r_exps,
                    state_exps,
                    input_exps,
                },
            )
    })
}

struct Data {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
}

fn base_data(c: &Case) -> Data {
    let (n, m, p) = (c.n, c.m, c.p);
    let rho = (n as f64 / 3.0).sqrt();
    let a = (DMatrix::from_row_slice(n, n, &c.a) - DMatrix::identity(n, n) * (c.shift * rho))
        * 10f64.powf(c.a_exp);
    let b = DMatrix::from_row_slice(n, m, &c.b) * 10f64.powf(c.b_exp);
    let cm = DMatrix::from_row_slice(p, n, &c.c) * 10f64.powf(c.c_exp);
    let q = cm.transpose() * &cm;
    // R = U·diag(10^e)·Uᵀ with U orthogonal (QR of a random matrix).
    let u = DMatrix::from_row_slice(m, m, &c.r).qr().q();
    let e = DMatrix::from_diagonal(&DVector::from_iterator(
        m,
        c.r_exps.iter().map(|x| 10f64.powf(*x)),
    ));
    let r = &u * e * u.transpose();
    let r = (&r + r.transpose()) * 0.5;
    Data { a, b, q, r }
}

fn scaled(d: &Data, c: &Case) -> (Data, DVector<f64>) {
    let ds = DVector::from_iterator(c.n, c.state_exps.iter().map(|x| 10f64.powf(*x)));
    let ts = DVector::from_iterator(c.m, c.input_exps.iter().map(|x| 10f64.powf(*x)));
    let dm = DMatrix::from_diagonal(&ds);
    let dinv = DMatrix::from_diagonal(&ds.map(|x| 1.0 / x));
    let tm = DMatrix::from_diagonal(&ts);
    let q = &dm * &d.q * &dm;
    let r = &tm * &d.r * &tm;
    (
        Data {
            a: &dinv * &d.a * &dm,
            b: &dinv * &d.b * &tm,
            q: (&q + q.transpose()) * 0.5,
            r: (&r + r.transpose()) * 0.5,
        },
        ds,
    )
}

fn solve(d: &Data) -> Result<CareSolution, hexadob_design::DesignError> {
    solve_care(&d.a, &d.b, &d.q, &d.r, &CareSettings::default())
}

/// Smallest eigenvalue of the unit-diagonal scaling of S (scale-free PSD test).
fn scaled_min_eigenvalue(s: &DMatrix<f64>) -> f64 {
    let n = s.nrows();
    let w = DVector::from_fn(n, |i, _| {
        let d = s[(i, i)];
        if d > 0.0 {
            1.0 / d.sqrt()
        } else {
            1.0
        }
    });
    let sh = DMatrix::from_fn(n, n, |i, j| s[(i, j)] * w[i] * w[j]);
    // Bounded iteration (nalgebra's `new` would iterate without limit).
    SymmetricEigen::try_new(sh, f64::EPSILON, 10_000)
        .expect("the symmetric QR converges")
        .eigenvalues
        .min()
}

/// Rounding-error level of the relative residual, estimated here independently of the
/// solver: the first-order effect of rounding the entries of S,
/// ε·(2‖|A|ᵀ|S|‖ + 2‖|S|·|F|·|SF|ᵀ‖ + ‖Q‖) / max(‖Q‖, ‖AᵀS + SA‖, ‖SGS‖) with G = FFᵀ.
/// It exceeds ε when AᵀS and SA cancel.
fn residual_floor(d: &Data, s: &DMatrix<f64>) -> f64 {
    let l = d.r.clone().cholesky().expect("R positive definite").l();
    let f = l
        .solve_lower_triangular(&d.b.transpose())
        .expect("triangular solve")
        .transpose();
    let w = s * &f;
    let as_ = d.a.transpose() * s;
    let den =
        d.q.norm()
            .max((&as_ + as_.transpose()).norm())
            .max((&w * w.transpose()).norm());
    let sa = s.abs();
    let num = 2.0 * (d.a.abs().transpose() * &sa).norm()
        + 2.0 * (&sa * f.abs() * w.abs().transpose()).norm()
        + d.q.norm();
    f64::EPSILON * num / den
}

fn check(c: &Case) -> Result<(), TestCaseError> {
    let base = base_data(c);
    let (sc, ds) = scaled(&base, c);
    let sol = solve(&sc).map_err(|e| TestCaseError::fail(format!("scaled problem: {e}")))?;
    let res = sol.diagnostics.relative_residual;
    let floor = residual_floor(&sc, &sol.s);
    prop_assert!(
        res <= 1e-12_f64.max(floor),
        "relative residual {res:e} above the rounding-error level {floor:e}"
    );
    prop_assert_eq!(&sol.s, &sol.s.transpose(), "S not symmetric");
    let lmin = scaled_min_eigenvalue(&sol.s);
    prop_assert!(lmin >= -1e-7, "S not PSD: scaled λ_min = {lmin:e}");
    for p in &sol.closed_loop_poles {
        prop_assert!(
            p.re < 0.0,
            "closed-loop pole {p} not in the left half-plane"
        );
    }
    // K has the shape m×n and the poles are those of A − BK.
    prop_assert_eq!(sol.k.shape(), (c.m, c.n));
    // Same answer as the unscaled problem: S̃ = D·S·D, compared entrywise in the unit-diagonal
    // scaling (|ΔS_ij| relative to √(S_ii·S_jj), which is scale-invariant).
    let sol0 = solve(&base).map_err(|e| TestCaseError::fail(format!("unscaled problem: {e}")))?;
    let dm = DMatrix::from_diagonal(&ds);
    let back = &dm * &sol0.s * &dm;
    let n = c.n;
    let diag = |i: usize| back[(i, i)].abs().max(sol.s[(i, i)].abs());
    let mut worst = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let scale = (diag(i) * diag(j)).sqrt();
            let d = (sol.s[(i, j)] - back[(i, j)]).abs();
            if d > 0.0 {
                worst = worst.max(d / scale);
            }
        }
    }
    prop_assert!(
        worst <= 1e-6,
        "scaled and unscaled solutions differ by {worst:e}"
    );
    Ok(())
}

/// A fixed seed keeps CI deterministic; set PROPTEST_RNG_SEED to explore other cases.
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::with_cases(cases);
    if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
        base
    } else {
        ProptestConfig {
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x4845_5841),
            ..base
        }
    }
}

proptest! {
    #![proptest_config(config(48))]
    #[test]
    fn small_random_systems(c in case(1..=6)) {
        check(&c)?;
    }
}

proptest! {
    // Debug-mode solves of 30 states take about a second: few cases for large n.
    #![proptest_config(config(6))]
    #[test]
    fn large_random_systems(c in case(7..=30)) {
        check(&c)?;
    }
}
