//! Compensated (twice-the-working-precision) evaluation of the Riccati residual of eq. 21.
//!
//! ℛ(S) = AᵀS + SA − W·Wᵀ + Q with W = S·F, G = F·Fᵀ (F = B·L⁻ᵀ, R = LLᵀ).
//!
//! For problems where AᵀS and SA, or the terms of S·G·S, nearly cancel (cheap control,
//! weakly damped or strongly coupled modes), evaluating ℛ in plain double precision loses
//! most digits, and Newton's method can then only refine S down to that noise. Each entry of
//! ℛ is therefore computed as a single dot product
//!
//! ℛ_ij = Σ_k A_ki·S_kj + Σ_k S_ik·A_kj − Σ_l W_il·W_jl + Q_ij
//!
//! with the error-free transformations TwoProduct (via fused multiply–add) and TwoSum
//! (algorithm Dot2 of T. Ogita, S. M. Rump, S. Oishi, "Accurate sum and dot product",
//! SIAM J. Sci. Comput. 26(6), 2005): the result is as accurate as if computed in twice the
//! working precision and then rounded. W = S·F is computed the same way.

use nalgebra::DMatrix;

/// Accumulator of a compensated sum of products.
#[derive(Clone, Copy, Default)]
struct Dot2 {
    s: f64,
    c: f64,
}

impl Dot2 {
    #[inline]
    fn add_product(&mut self, a: f64, b: f64) {
        let p = a * b;
        let e = a.mul_add(b, -p);
        let t = self.s + p;
        let z = t - self.s;
        let f = (self.s - (t - z)) + (p - z);
        self.s = t;
        self.c += e + f;
    }
    #[inline]
    fn value(self) -> f64 {
        self.s + self.c
    }
}

/// Whether the squares of the entries of `m` can be summed in plain double precision: no
/// entry beyond 2^500, and none below 2^-500 but zero.
pub(crate) fn squares_in_range(m: &DMatrix<f64>) -> bool {
    const BIG: f64 = 3.273_390_607_896_142e150; // 2^500
    const SMALL: f64 = 3.054_936_363_499_605e-151; // 2^-500
    m.iter().all(|x| {
        let a = x.abs();
        a <= BIG && (a >= SMALL || a == 0.0)
    })
}

/// ‖M‖_F without overflow or underflow of the squares: max|m|·‖M/max|m|‖_F.
pub(crate) fn safe_norm(m: &DMatrix<f64>) -> f64 {
    let big = m.amax();
    if !(big.is_finite() && big > 0.0) {
        return big;
    }
    big * m.iter().map(|x| (x / big).powi(2)).sum::<f64>().sqrt()
}

/// W = S·F with compensated dot products.
fn product(s: &DMatrix<f64>, f: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, k, m) = (s.nrows(), s.ncols(), f.ncols());
    DMatrix::from_fn(n, m, |i, j| {
        let mut acc = Dot2::default();
        for l in 0..k {
            acc.add_product(s[(i, l)], f[(l, j)]);
        }
        acc.value()
    })
}

/// The residual ℛ(S) and its three terms' Frobenius norms (‖Q‖, ‖AᵀS + SA‖, ‖SGS‖),
/// all evaluated with compensated dot products. `f` is the gain factor (G = F·Fᵀ).
pub(crate) struct Residual {
    /// ℛ(S), symmetrised.
    pub(crate) matrix: DMatrix<f64>,
    /// ‖ℛ‖_F / max(‖Q‖_F, ‖AᵀS + SA‖_F, ‖SGS‖_F).
    pub(crate) relative: f64,
    /// W = S·F.
    pub(crate) w: DMatrix<f64>,
    /// max(‖Q‖_F, ‖AᵀS + SA‖_F, ‖SGS‖_F).
    pub(crate) scale: f64,
}

pub(crate) fn riccati_residual(
    a: &DMatrix<f64>,
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Residual {
    let n = a.nrows();
    let m = f.ncols();
    let w = product(s, f);
    let mut res = DMatrix::zeros(n, n);
    let mut lin_m = DMatrix::zeros(n, n);
    let mut quad_m = DMatrix::zeros(n, n);
    let (mut lin2, mut quad2) = (0.0, 0.0);
    for j in 0..n {
        for i in 0..=j {
            let mut lin = Dot2::default();
            for k in 0..n {
                lin.add_product(a[(k, i)], s[(k, j)]);
                lin.add_product(s[(i, k)], a[(k, j)]);
            }
            let mut quad = Dot2::default();
            for l in 0..m {
                quad.add_product(w[(i, l)], w[(j, l)]);
            }
            let mut all = lin;
            for l in 0..m {
                all.add_product(-w[(i, l)], w[(j, l)]);
            }
            all.add_product(q[(i, j)], 1.0);
            let v = all.value();
            res[(i, j)] = v;
            res[(j, i)] = v;
            let weight = if i == j { 1.0 } else { 2.0 };
            lin2 += weight * lin.value().powi(2);
            quad2 += weight * quad.value().powi(2);
            (lin_m[(i, j)], lin_m[(j, i)]) = (lin.value(), lin.value());
            (quad_m[(i, j)], quad_m[(j, i)]) = (quad.value(), quad.value());
        }
    }
    let (scale, rn) = if [&res, &lin_m, &quad_m, q]
        .iter()
        .all(|m| squares_in_range(m))
    {
        (q.norm().max(lin2.sqrt()).max(quad2.sqrt()), res.norm())
    } else {
        // Entries whose squares would overflow or underflow: norms by scaled sums.
        (
            safe_norm(q).max(safe_norm(&lin_m)).max(safe_norm(&quad_m)),
            safe_norm(&res),
        )
    };
    let relative = if scale > 0.0 {
        rn / scale
    } else if rn == 0.0 {
        0.0
    } else {
        f64::INFINITY
    };
    Residual {
        matrix: res,
        relative,
        w,
        scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot2_recovers_cancellation() {
        // (1e16 + 1) − 1e16 in one dot product: exact with compensation.
        let mut d = Dot2::default();
        d.add_product(1e16, 1.0);
        d.add_product(1.0, 1.0);
        d.add_product(-1e16, 1.0);
        assert_eq!(d.value(), 1.0);
    }

    #[test]
    fn residual_of_an_exact_scalar_solution_is_zero() {
        // a = 0, f = 1, q = 1: s² = 1 → s = 1.
        let one = DMatrix::from_element(1, 1, 1.0);
        let r = riccati_residual(&DMatrix::zeros(1, 1), &one, &one, &one);
        assert_eq!(r.relative, 0.0);
    }
}
