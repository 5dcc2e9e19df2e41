//! The CARE solver over the whole range of double precision: A, B, Q, R each scaled by
//! 10^e with e anywhere in [−300, 300].
//!
//! - Scalar problems have the closed form s = (a + h)·r/b² with h = √(a² + b²q/r): whenever
//!   s, k = b·s/r and the pole −h lie within 10^±250 the solver must find them (to 10⁻¹²);
//!   any answer it gives must be right; when it refuses, it must say that the problem is out
//!   of range — never panic, never claim that it is not stabilisable or has no solution.
//! - Problems stabilisable and detectable by construction (B and Q of full rank, random A)
//!   must be solved (small residual, A − BK Hurwitz) or refused with an honest reason: out
//!   of range, an eigenvalue numerically on the imaginary axis, too ill-conditioned, or no
//!   convergence — never "not stabilisable", "not detectable" or "no stabilising solution".
//! - Any problem at all, stabilisable or not, gives an answer or an error in bounded time.

use hexadob_design::riccati::{solve_care, CareSettings};
use hexadob_design::DesignError;
use nalgebra::DMatrix;
use proptest::prelude::*;

/// A number m·2^e with a wide exponent, for the closed form beyond the range of f64.
#[derive(Debug, Clone, Copy)]
struct Wide {
    m: f64,
    e: i32,
}

impl Wide {
    fn of(x: f64) -> Wide {
        if x == 0.0 {
            return Wide { m: 0.0, e: 0 };
        }
        let e = x.abs().log2().floor() as i32;
        Wide {
            m: x * 2f64.powi(-e.clamp(-1000, 1000)) * 2f64.powi(-(e - e.clamp(-1000, 1000))),
            e,
        }
    }
    fn mul(self, o: Wide) -> Wide {
        Wide::of(self.m * o.m).shift(self.e + o.e)
    }
    fn div(self, o: Wide) -> Wide {
        Wide::of(self.m / o.m).shift(self.e - o.e)
    }
    fn sqrt(self) -> Wide {
        let (m, e) = if self.e % 2 == 0 {
            (self.m, self.e)
        } else {
            (self.m * 2.0, self.e - 1)
        };
        Wide::of(m.sqrt()).shift(e / 2)
    }
    fn add(self, o: Wide) -> Wide {
        if self.m == 0.0 {
            return o;
        }
        if o.m == 0.0 {
            return self;
        }
        let e = self.e.max(o.e);
        let d = |w: Wide| w.m * 2f64.powi((w.e - e).max(-1100));
        Wide::of(d(self) + d(o)).shift(e)
    }
    fn shift(self, k: i32) -> Wide {
        Wide {
            m: self.m,
            e: self.e + k,
        }
    }
    fn value(self) -> f64 {
        if self.e > 1100 {
            return f64::INFINITY * self.m.signum();
        }
        if self.e < -1200 {
            return 0.0;
        }
        let half = self.e / 2;
        self.m * 2f64.powi(half) * 2f64.powi(self.e - half)
    }
}

/// The scalar closed form s = (a + h)/g, h = √(a² + g·q), g = b²/r, and k = b·s/r, with a
/// wide exponent (the answer may be representable where h and g are not); also h, minus the
/// closed-loop pole.
fn scalar_solution(a: f64, b: f64, q: f64, r: f64) -> (f64, f64, f64) {
    let (aw, bw, qw, rw) = (Wide::of(a), Wide::of(b.abs()), Wide::of(q), Wide::of(r));
    let g = bw.mul(bw).div(rw);
    let h = aw.mul(aw).add(g.mul(qw)).sqrt();
    // For a < 0, a + h = g·q/(h − a) avoids the cancellation.
    let s = if a >= 0.0 {
        aw.add(h).div(g)
    } else {
        qw.div(h.add(Wide::of(-a)))
    };
    let k = bw.mul(s).div(rw);
    (s.value(), k.value() * b.signum(), h.value())
}

/// Within 10^±250: the solver must find S, K and the poles there (beyond, intermediate
/// products of the method may leave double precision and it may refuse, honestly).
fn is_ordinary(x: f64) -> bool {
    x.is_finite() && (1e-250..1e250).contains(&x.abs())
}

fn honest_refusal(e: &DesignError) -> bool {
    matches!(
        e,
        DesignError::OutOfRange { .. }
            | DesignError::ImaginaryAxisEigenvalue { .. }
            | DesignError::IllConditioned { .. }
            | DesignError::NoConvergence { .. }
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn scalar_problems_are_solved_or_out_of_range(
        a0 in prop_oneof![-2.0..-0.1f64, 0.1..2.0f64, Just(0.0)],
        b0 in 0.1..2.0f64,
        q0 in 0.1..2.0f64,
        r0 in 0.1..2.0f64,
        ea in -300i32..=300,
        eb in -300i32..=300,
        eq in -300i32..=300,
        er in -300i32..=300,
    ) {
        let p = |x: f64, e: i32| x * 10f64.powi(e);
        let (a, b, q, r) = (p(a0, ea), p(b0, eb), p(q0, eq), p(r0, er));
        prop_assume!([a, b, q, r].iter().all(|x| x.is_finite() && (*x == 0.0 || x.abs() > 1e-300)));
        let one = |x: f64| DMatrix::from_element(1, 1, x);
        let (s, k, h) = scalar_solution(a, b, q, r);
        match solve_care(&one(a), &one(b), &one(q), &one(r), &CareSettings::default()) {
            Ok(sol) => {
                // Near the ends of the range (subnormal numbers) only absolute accuracy.
                let close = |got: f64, want: f64| {
                    want.is_finite() && (got - want).abs() <= (1e-12 * want.abs()).max(1e-300)
                };
                let (got_s, got_k) = (sol.s[(0, 0)], sol.k[(0, 0)]);
                prop_assert!(close(got_s, s), "s {got_s:e} vs {s:e}");
                prop_assert!(close(got_k, k), "k {got_k:e} vs {k:e}");
            }
            Err(e) => {
                prop_assert!(
                    !(is_ordinary(s) && is_ordinary(k) && is_ordinary(h)),
                    "refused a problem with s = {s:e}, k = {k:e}, pole −{h:e}: {e}"
                );
                prop_assert!(
                    matches!(e, DesignError::OutOfRange { .. }),
                    "s = {s:e}, k = {k:e}, pole −{h:e}: {e}"
                );
            }
        }
    }

    #[test]
    fn full_rank_problems_are_solved_or_honestly_refused(
        n in 1usize..=4,
        seed in proptest::collection::vec(-1.0..1.0f64, 16),
        qd in proptest::collection::vec(0.1..2.0f64, 4),
        ea in -300i32..=300,
        eb in -300i32..=300,
        eq in -300i32..=300,
        er in -300i32..=300,
    ) {
        let p = |e: i32| 10f64.powi(e);
        let a = DMatrix::from_fn(n, n, |i, j| seed[i * 4 + j] * p(ea));
        let b = DMatrix::<f64>::identity(n, n) * p(eb);
        let q = DMatrix::from_fn(n, n, |i, j| if i == j { qd[i] * p(eq) } else { 0.0 });
        let r = DMatrix::<f64>::identity(n, n) * p(er);
        match solve_care(&a, &b, &q, &r, &CareSettings::default()) {
            Ok(sol) => {
                prop_assert!(sol.s.iter().chain(sol.k.iter()).all(|x| x.is_finite()));
                prop_assert!(sol.diagnostics.relative_residual <= 1e-8);
                prop_assert!(
                    sol.closed_loop_poles.iter().all(|l| l.re < 0.0),
                    "{:?}",
                    sol.closed_loop_poles
                );
            }
            Err(e) => prop_assert!(honest_refusal(&e), "{e}"),
        }
    }

    #[test]
    fn any_problem_ends_with_an_answer_or_an_error(
        n in 1usize..=3,
        m in 1usize..=2,
        seed in proptest::collection::vec(prop_oneof![Just(0.0), -1.0..1.0f64], 30),
        ea in -300i32..=300,
        eb in -300i32..=300,
        eq in -300i32..=300,
        er in -300i32..=300,
    ) {
        let p = |e: i32| 10f64.powi(e);
        let a = DMatrix::from_fn(n, n, |i, j| seed[i * 3 + j] * p(ea));
        let b = DMatrix::from_fn(n, m, |i, j| seed[9 + i * 2 + j] * p(eb));
        let c = DMatrix::from_fn(n, n, |i, j| seed[15 + i * 3 + j]);
        let q = (c.transpose() * &c) * p(eq);
        let r = DMatrix::from_fn(m, m, |i, j| if i == j { (1.0 + seed[24 + i].abs()) * p(er) } else { 0.0 });
        // Only termination without a panic is asserted: any of the errors may be right.
        let _ = solve_care(&a, &b, &q, &r, &CareSettings::default());
    }
}

#[test]
fn the_reported_extremes_get_true_answers() {
    let one = |x: f64| DMatrix::from_element(1, 1, x);
    let solve = |a: f64, b: f64, q: f64, r: f64| {
        solve_care(&one(a), &one(b), &one(q), &one(r), &CareSettings::default())
    };
    // R = 1e-308: s = 1e-154, k = 1e154, both representable.
    let sol = solve(1.0, 1.0, 1.0, 1e-308).expect("cheap control is solvable");
    let (s, k, _) = scalar_solution(1.0, 1.0, 1.0, 1e-308);
    assert!((sol.s[(0, 0)] - s).abs() <= 1e-12 * s && (sol.k[(0, 0)] - k).abs() <= 1e-12 * k);
    // R = 1e150: a stabilisable model, expensive control; s = 2e150.
    let sol = solve(1.0, 1.0, 1.0, 1e150).expect("expensive control is solvable");
    assert!((sol.s[(0, 0)] / 2e150 - 1.0).abs() < 1e-12);
    // A = 1e150, B = 1e-150: s ≈ 2e450 does not exist in double precision.
    let e = solve(1e150, 1e-150, 1.0, 1.0).expect_err("s ≈ 2e450");
    assert!(matches!(e, DesignError::OutOfRange { .. }), "{e}");
    let text = e.to_string();
    assert!(text.contains("numerically representable range"), "{text}");
    assert!(!text.contains("not stabilisable"), "{text}");
    assert!(text.len() < 400, "{text}");
    // The whole system scaled by 1e300 has the solution of the unscaled one.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::<f64>::identity(2, 2);
    let r = one(1.0);
    let plain = solve_care(&a, &b, &q, &r, &CareSettings::default()).expect("solves");
    let big = solve_care(
        &(&a * 1e300),
        &(&b * 1e300),
        &(&q * 1e300),
        &(&r * 1e300),
        &CareSettings::default(),
    )
    .expect("the scaled system solves");
    // With A, B, Q, R all scaled by c the CARE is c times the original one (B·R⁻¹·Bᵀ scales
    // by c² / c): S and K = R⁻¹BᵀS are unchanged.
    let (k_plain, k_big) = (&plain.k, &big.k);
    assert!(
        (k_big - k_plain).abs().max() <= 1e-12 * k_plain.abs().max(),
        "{k_big} vs {k_plain}"
    );
    assert!((&big.s - &plain.s).abs().max() <= 1e-12 * plain.s.abs().max());
}
