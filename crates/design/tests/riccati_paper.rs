//! The paper's LQR (Table 1 in SI units, Table 2 weights) checked against an independent
//! high-precision solution.
//!
//! The 9-state problem of eq. 16 decouples into three 3-state problems, one per axis, with
//! states (x₁, x₂, x₃) = (error, rate, integral), A = [[0,1,0],[0,0,0],[1,0,0]],
//! B = [0; v; 0], Q = diag(q₁, q₂, q₃), scalar r, G = v²/r. Writing out eq. 21 entry by entry:
//!
//! (3,3): q₃ − G·s₂₃² = 0                 → s₂₃ = √(q₃/G)
//! (2,2): 2s₁₂ − G·s₂₂² + q₂ = 0          → s₁₂ = (G·s₂₂² − q₂)/2
//! (2,3): s₁₃ − G·s₂₂·s₂₃ = 0             → s₁₃ = G·s₂₂·s₂₃
//! (1,1): 2s₁₃ − G·s₁₂² + q₁ = 0          → f(s₂₂) = q₁ + 2G·s₂₂·s₂₃ − G(G·s₂₂² − q₂)²/4 = 0
//! (1,2): s₁₁ + s₂₃ − G·s₁₂·s₂₂ = 0       → s₁₁ = G·s₁₂·s₂₂ − s₂₃
//! (1,3): s₃₃ − G·s₁₂·s₂₃ = 0             → s₃₃ = G·s₁₂·s₂₃
//!
//! f has exactly one positive root (f(0) > 0, f convex then concave, f → −∞), the s₂₂ of the
//! stabilising solution. It is bracketed by bisection in f64 and polished by Newton's method
//! in double-double arithmetic (≈ 32 digits), written below — no use of the solver under test.
//! K = (v/r)·(s₁₂, s₂₂, s₂₃) (eq. 23).

use hexadob_design::lqr::{self, InputUnits};
use hexadob_design::paper;
use hexadob_design::riccati::{self, CareSettings};
use nalgebra::DMatrix;

/// Double-double number hi + lo (|lo| ≤ ulp(hi)/2).
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    Dd { hi: s, lo: e }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

impl Dd {
    fn new(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }
    fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let s = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(s.hi, s.lo + t.lo)
    }
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
    fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }
    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        quick_two_sum(p, e)
    }
    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::new(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::new(q2)));
        let q3 = r.hi / o.hi;
        quick_two_sum(q1, q2).add(Dd::new(q3))
    }
    fn sqrt(self) -> Dd {
        // One Newton step on the f64 square root: x + (a − x²)/(2x).
        let x = self.hi.sqrt();
        let xd = Dd::new(x);
        xd.add(self.sub(xd.mul(xd)).div(Dd::new(2.0 * x)))
    }
    fn f64(self) -> f64 {
        self.hi + self.lo
    }
}

/// Per-axis reference solution in double-double.
struct AxisReference {
    /// (s11, s12, s13, s22, s23, s33)
    s: [Dd; 6],
    /// (k1, k2, k3)
    k: [Dd; 3],
}

fn axis_reference(v: f64, r: f64, q1: f64, q2: f64, q3: f64) -> AxisReference {
    let (vd, rd) = (Dd::new(v), Dd::new(r));
    let g = vd.mul(vd).div(rd);
    let (q1d, q2d, q3d) = (Dd::new(q1), Dd::new(q2), Dd::new(q3));
    let s23 = q3d.div(g).sqrt();
    let quarter = Dd::new(0.25);
    let two = Dd::new(2.0);
    let f = |y: Dd| {
        let w = g.mul(y).mul(y).sub(q2d);
        q1d.add(two.mul(g).mul(y).mul(s23))
            .sub(g.mul(w).mul(w).mul(quarter))
    };
    let df = |y: Dd| {
        // 2G·s23 − G·(G·y² − q2)·G·y
        let w = g.mul(y).mul(y).sub(q2d);
        two.mul(g).mul(s23).sub(g.mul(w).mul(g).mul(y))
    };
    // Bracket in f64: f(0) > 0, find f(hi) < 0, bisect.
    let ff = |y: f64| f(Dd::new(y)).f64();
    assert!(ff(0.0) > 0.0);
    let mut hi = 1.0;
    while ff(hi) > 0.0 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ff(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut y = Dd::new(0.5 * (lo + hi));
    for _ in 0..4 {
        y = y.sub(f(y).div(df(y)));
    }
    let s22 = y;
    let s12 = g.mul(s22).mul(s22).sub(q2d).mul(Dd::new(0.5));
    let s13 = g.mul(s22).mul(s23);
    let s11 = g.mul(s12).mul(s22).sub(s23);
    let s33 = g.mul(s12).mul(s23);
    let vr = vd.div(rd);
    AxisReference {
        s: [s11, s12, s13, s22, s23, s33],
        k: [vr.mul(s12), vr.mul(s22), vr.mul(s23)],
    }
}

fn references() -> Vec<AxisReference> {
    let v = paper::v_nominal();
    let q = paper::q_weight();
    let r = paper::r_weight();
    (0..3)
        .map(|i| {
            axis_reference(
                v[i],
                r[(i, i)],
                q[(i, i)],
                q[(3 + i, 3 + i)],
                q[(6 + i, 6 + i)],
            )
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn design(units: InputUnits) -> lqr::AttitudeLqr {
    lqr::design_attitude_lqr(
        &paper::v_nominal(),
        &paper::q_weight(),
        &paper::r_weight(),
        units,
        &CareSettings::default(),
    )
    .expect("the paper's LQR is solvable")
}

/// Largest relative error of K against the reference, and the largest off-axis entry of K
/// relative to its row.
fn k_errors(k: &nalgebra::SMatrix<f64, 3, 9>) -> (f64, f64) {
    let refs = references();
    let mut worst = 0.0f64;
    let mut off = 0.0f64;
    for (i, axis) in refs.iter().enumerate() {
        let row_norm = k.row(i).norm();
        for j in 0..9 {
            let (block, within) = (j / 3, j % 3);
            if within == i {
                worst = worst.max(rel(k[(i, j)], axis.k[block].f64()));
            } else {
                off = off.max(k[(i, j)].abs() / row_norm);
            }
        }
    }
    (worst, off)
}

#[test]
fn reference_satisfies_its_own_riccati_equation() {
    // Guard against a wrong derivation: plug the reference S into eq. 21 in f64.
    let v = paper::v_nominal();
    let refs = references();
    let mut s = DMatrix::zeros(9, 9);
    for (i, axis) in refs.iter().enumerate() {
        let idx = [i, 3 + i, 6 + i];
        let [s11, s12, s13, s22, s23, s33] = axis.s.map(|x| x.f64());
        let m = [[s11, s12, s13], [s12, s22, s23], [s13, s23, s33]];
        for a in 0..3 {
            for b in 0..3 {
                s[(idx[a], idx[b])] = m[a][b];
            }
        }
    }
    let (a, b) = lqr::attitude_model(&v).expect("model");
    let a = DMatrix::from_column_slice(9, 9, a.as_slice());
    let b = DMatrix::from_column_slice(9, 3, b.as_slice());
    let q = DMatrix::from_column_slice(9, 9, paper::q_weight().as_slice());
    let r = DMatrix::from_column_slice(3, 3, paper::r_weight().as_slice());
    let res = riccati::relative_residual(&a, &b, &q, &r, &s).expect("residual");
    assert!(res < 1e-14, "reference residual {res:e}");
    // S spans 3 to 5e16, as the project notes say.
    let diag: Vec<f64> = (0..9).map(|i| s[(i, i)]).collect();
    let (lo, hi) = diag
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    assert!(lo > 2.0 && lo < 4.0 && hi > 4e16 && hi < 6e16, "{diag:?}");
}

#[test]
fn paper_form_residual_and_gain_match_the_high_precision_solution() {
    let d = design(InputUnits::RotorSpeedSquared);
    assert!(
        d.diagnostics.relative_residual <= 1e-12,
        "residual {:e}",
        d.diagnostics.relative_residual
    );
    let (worst, off) = k_errors(&d.k);
    assert!(worst <= 1e-9, "K relative error {worst:e}");
    assert!(off <= 1e-12, "off-axis coupling in K {off:e}");
}

#[test]
fn acceleration_form_residual_and_gain_match_the_high_precision_solution() {
    let d = design(InputUnits::Acceleration);
    assert!(
        d.diagnostics.relative_residual <= 1e-12,
        "residual {:e}",
        d.diagnostics.relative_residual
    );
    let (worst, off) = k_errors(&d.k);
    assert!(worst <= 1e-9, "K relative error {worst:e}");
    assert!(off <= 1e-12, "off-axis coupling in K {off:e}");
}

#[test]
fn both_forms_give_the_same_s_and_consistent_gains() {
    let p = design(InputUnits::RotorSpeedSquared);
    let acc = design(InputUnits::Acceleration);
    let v = paper::v_nominal();
    let refs = references();
    for (i, axis) in refs.iter().enumerate() {
        let idx = [i, 3 + i, 6 + i];
        let pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
        for (n, &(a, b)) in pairs.iter().enumerate() {
            let exact = axis.s[n].f64();
            for s in [&p.s, &acc.s] {
                let e = rel(s[(idx[a], idx[b])], exact);
                assert!(e <= 1e-9, "S[{},{}] relative error {e:e}", idx[a], idx[b]);
            }
        }
    }
    // K = diag(1/v)·K' in both designs.
    for d in [&p, &acc] {
        for i in 0..3 {
            for j in 0..9 {
                let k = d.k[(i, j)];
                let from_acc = d.k_acceleration[(i, j)] / v[i];
                assert!((k - from_acc).abs() <= 1e-14 * d.k.row(i).norm());
            }
        }
    }
    // The acceleration-form S also solves the paper-form equation.
    let (a, b) = lqr::attitude_model(&v).expect("model");
    let res = riccati::relative_residual(
        &DMatrix::from_column_slice(9, 9, a.as_slice()),
        &DMatrix::from_column_slice(9, 3, b.as_slice()),
        &DMatrix::from_column_slice(9, 9, paper::q_weight().as_slice()),
        &DMatrix::from_column_slice(3, 3, paper::r_weight().as_slice()),
        &DMatrix::from_column_slice(9, 9, acc.s.as_slice()),
    )
    .expect("residual");
    assert!(res <= 1e-12, "cross-form residual {res:e}");
}

#[test]
fn closed_loop_poles_are_the_roots_of_the_per_axis_characteristic_polynomial() {
    // Per axis, A − BK has the characteristic polynomial s³ + v·k₂·s² + v·k₁·s + v·k₃.
    let d = design(InputUnits::RotorSpeedSquared);
    let v = paper::v_nominal();
    let refs = references();
    assert_eq!(d.closed_loop_poles.len(), 9);
    let mut matched = [0usize; 3];
    for p in &d.closed_loop_poles {
        assert!(p.re < 0.0);
        // The literal design is slow: all poles near 1e-3 rad/s.
        assert!(p.norm() > 5e-4 && p.norm() < 2e-3, "{p}");
        let mut best = (f64::INFINITY, 0);
        for (i, axis) in refs.iter().enumerate() {
            let [k1, k2, k3] = axis.k.map(|x| x.f64());
            let c = [v[i] * k3, v[i] * k1, v[i] * k2, 1.0];
            let val = ((p * c[3] + c[2]) * p + c[1]) * p + c[0];
            let scale = p.norm().powi(3) + c[2] * p.norm().powi(2) + c[1] * p.norm() + c[0];
            if val.norm() / scale < best.0 {
                best = (val.norm() / scale, i);
            }
        }
        assert!(
            best.0 < 1e-9,
            "pole {p} is not a root of any axis polynomial"
        );
        matched[best.1] += 1;
    }
    assert_eq!(matched, [3, 3, 3]);
}

#[test]
fn gains_do_not_depend_on_the_input_units_of_r() {
    // Scaling r and the input together leaves K' invariant; scaling V^N by c scales K by 1/c.
    let v = paper::v_nominal();
    let base = design(InputUnits::RotorSpeedSquared);
    let d2 = lqr::design_attitude_lqr(
        &(v * 2.0),
        &paper::q_weight(),
        &(paper::r_weight() * 4.0),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .expect("solve");
    for i in 0..3 {
        for j in 0..9 {
            let row = base.k.row(i).norm();
            assert!((d2.k[(i, j)] * 2.0 - base.k[(i, j)]).abs() <= 1e-12 * row);
        }
    }
}
