//! State-space realisations for the robustness analysis of section 4.
//!
//! - [`observer_filter`]: G(s) of eq. 29, per axis g²/(s + g)², realised by
//!   ż₁ = −g·z₁ + g·u, ż₂ = −g·z₂ + g·z₁, y = z₂ (two first-order lags g/(s + g)).
//! - [`disturbance_loop`]: the map Δ → x of eqs. 25 and 30,
//!   x(s) = (sI − A_H)⁻¹·B·(I − G(s))·Δ(s) (the proof of Theorem 9), realised as the series
//!   connection of I − G (y = u − z₂) and the closed loop ẋ = A_H·x + B·y:
//!
//!   d/dt [x; z] = [[A_H, −B·E], [0, A_G]]·[x; z] + [B; B_G]·Δ,  x = [I 0]·[x; z],
//!
//!   with E selecting the z₂ of each axis. Without the observer it is just (A_H, B, I, 0).

use nalgebra::{Complex, DMatrix};

use crate::error::DesignError;
use crate::validate;

/// A linear time-invariant system ẋ = Ax + Bu, y = Cx + Du.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix (n×m).
    pub b: DMatrix<f64>,
    /// Output matrix (p×n).
    pub c: DMatrix<f64>,
    /// Feedthrough (p×m).
    pub d: DMatrix<f64>,
}

impl StateSpace {
    /// Checks shapes and finiteness.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, DesignError> {
        validate::square("A", &a)?;
        let n = a.nrows();
        validate::non_empty("B", &b)?;
        validate::shape("B", &b, n, b.ncols(), "one row per state of A")?;
        validate::non_empty("C", &c)?;
        validate::shape("C", &c, c.nrows(), n, "one column per state of A")?;
        validate::shape(
            "D",
            &d,
            c.nrows(),
            b.ncols(),
            "one row per output, one column per input",
        )?;
        for (name, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            validate::finite(name, m)?;
        }
        Ok(Self { a, b, c, d })
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }

    /// The transfer matrix C·(sI − A)⁻¹·B + D at a complex frequency `s`.
    pub fn transfer_at(&self, s: Complex<f64>) -> Result<DMatrix<Complex<f64>>, DesignError> {
        let n = self.states();
        let m = DMatrix::from_fn(n, n, |i, j| {
            let v = Complex::new(-self.a[(i, j)], 0.0);
            if i == j {
                v + s
            } else {
                v
            }
        });
        let rhs = self.b.map(|x| Complex::new(x, 0.0));
        let x = m.lu().solve(&rhs).ok_or(DesignError::InvalidParameter {
            name: "s".into(),
            value: crate::error::fmt_complex(s),
            reason: "s is an eigenvalue of A (a pole of the transfer)",
        })?;
        Ok(self.c.map(|v| Complex::new(v, 0.0)) * x + self.d.map(|v| Complex::new(v, 0.0)))
    }
}

/// Checks observer bandwidths (eq. 29): positive and finite.
pub(crate) fn check_bandwidths(g: &[f64]) -> Result<(), DesignError> {
    for (i, &v) in g.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(DesignError::InvalidParameter {
                name: format!("g[{i}]"),
                value: crate::error::fmt_num(v),
                reason: "observer bandwidths must be positive and finite (eq. 29)",
            });
        }
    }
    Ok(())
}

/// Eq. 29: G(s) = diag(g_i²/(s + g_i)²) as a state-space system with 2 states per channel
/// (z₁ᵢ, z₂ᵢ): ż₁ = −g·z₁ + g·u, ż₂ = −g·z₂ + g·z₁, y = z₂.
pub fn observer_filter(g: &[f64]) -> Result<StateSpace, DesignError> {
    if g.is_empty() {
        return Err(DesignError::InvalidParameter {
            name: "g".into(),
            value: "[]".into(),
            reason: "at least one observer bandwidth is needed",
        });
    }
    check_bandwidths(g)?;
    let m = g.len();
    let mut a = DMatrix::zeros(2 * m, 2 * m);
    let mut b = DMatrix::zeros(2 * m, m);
    let mut c = DMatrix::zeros(m, 2 * m);
    for (i, &gi) in g.iter().enumerate() {
        let (z1, z2) = (2 * i, 2 * i + 1);
        a[(z1, z1)] = -gi;
        a[(z2, z2)] = -gi;
        a[(z2, z1)] = gi;
        b[(z1, i)] = gi;
        c[(i, z2)] = 1.0;
    }
    StateSpace::new(a, b, c, DMatrix::zeros(m, m))
}

/// The map Δ → x of Theorem 9: (sI − A_H)⁻¹·B·(I − G(s)) with the observer filter of eq. 29
/// (`g = Some(bandwidths)`, one per column of B), or (sI − A_H)⁻¹·B without (`None`).
/// The outputs are all n states of A_H.
pub fn disturbance_loop(
    a_h: &DMatrix<f64>,
    b: &DMatrix<f64>,
    g: Option<&[f64]>,
) -> Result<StateSpace, DesignError> {
    validate::square("A_H", a_h)?;
    let n = a_h.nrows();
    validate::non_empty("B", b)?;
    validate::shape("B", b, n, b.ncols(), "one row per state of A_H")?;
    validate::finite("A_H", a_h)?;
    validate::finite("B", b)?;
    let m = b.ncols();
    let Some(g) = g else {
        return StateSpace::new(
            a_h.clone(),
            b.clone(),
            DMatrix::identity(n, n),
            DMatrix::zeros(n, m),
        );
    };
    if g.len() != m {
        return Err(DesignError::InvalidParameter {
            name: "g".into(),
            value: format!("{} bandwidths", g.len()),
            reason: "one observer bandwidth per column of B is needed",
        });
    }
    let filter = observer_filter(g)?;
    let nz = filter.states();
    let mut a = DMatrix::zeros(n + nz, n + nz);
    let mut bb = DMatrix::zeros(n + nz, m);
    a.view_mut((0, 0), (n, n)).copy_from(a_h);
    a.view_mut((n, n), (nz, nz)).copy_from(&filter.a);
    // x receives B·(Δ − G·Δ) = B·Δ − B·C_G·z.
    a.view_mut((0, n), (n, nz)).copy_from(&(-(b * &filter.c)));
    bb.view_mut((0, 0), (n, m)).copy_from(b);
    bb.view_mut((n, 0), (nz, m)).copy_from(&filter.b);
    let mut c = DMatrix::zeros(n, n + nz);
    c.view_mut((0, 0), (n, n)).fill_with_identity();
    StateSpace::new(a, bb, c, DMatrix::zeros(n, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_realisation_matches_eq_29() {
        let f = observer_filter(&[2.0, 5.0]).expect("filter");
        for w in [0.1, 1.0, 7.0] {
            let s = Complex::new(0.0, w);
            let h = f.transfer_at(s).expect("transfer");
            for (i, g) in [2.0f64, 5.0].iter().enumerate() {
                let exact = Complex::new(g * g, 0.0) / ((s + g) * (s + g));
                assert!((h[(i, i)] - exact).norm() < 1e-14);
            }
            assert_eq!(h[(0, 1)], Complex::new(0.0, 0.0));
        }
    }

    #[test]
    fn loop_with_observer_is_the_product() {
        let a_h = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let with = disturbance_loop(&a_h, &b, Some(&[1.5])).expect("loop");
        let without = disturbance_loop(&a_h, &b, None).expect("loop");
        let s = Complex::new(0.3, 0.8);
        let g = Complex::new(2.25, 0.0) / ((s + 1.5) * (s + 1.5));
        let hw = with.transfer_at(s).expect("with");
        let h0 = without.transfer_at(s).expect("without");
        for i in 0..2 {
            assert!((hw[(i, 0)] - h0[(i, 0)] * (Complex::new(1.0, 0.0) - g)).norm() < 1e-14);
        }
    }
}
