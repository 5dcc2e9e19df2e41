//! The available control authority index (ACAI) of Du, Quan and Cai (2015,
//! "Controllability Analysis for Multirotor Helicopter Rotor Degradation and
//! Failure", J. Guidance, Control, and Dynamics 38(5)): how far the hover
//! point lies inside the set of what the rotors can produce.
//!
//! With B the k×N map from rotor inputs u (here rotor speeds squared ω²,
//! each within [u_min,i, u_max,i]; a failed rotor [0, 0]) to the controlled
//! quantities (k = 4: thrust, roll, pitch and yaw moment; k = 3: yaw
//! dropped), the attainable set Ω = {B·u} is a zonotope: the sum of the
//! segments [u_min,j, u_max,j]·b_j. Its facets are parallel to k − 1
//! linearly independent columns; for each such choice S, ξ is the unit
//! normal to those columns (the generalised cross product of the k − 1
//! columns), and the two facets with normal ±ξ lie at the support
//! h(±ξ) = Σ_j max(±ξ·b_j·u_min,j, ±ξ·b_j·u_max,j). The index is
//!
//! ```text
//! ρ(G) = min over S, ± of  h(±ξ) ∓ ξ·G
//! ```
//!
//! the distance from G to the nearest facet plane: positive when G lies
//! inside Ω (it is then the radius of the largest ball around G in Ω: every
//! direction of the controlled quantities can be pushed that far), zero on
//! the boundary, negative outside (not then the distance to Ω, but its sign
//! is what counts: the hover point cannot be held). For hover, G =
//! (m·g, 0, 0, 0). Values within rounding of zero, below [`ZERO_TOLERANCE`]
//! times the largest |b_ij|·u_max,j, are reported as exactly 0. If B has rank
//! below k, Ω is flat (no interior): ρ is 0 when G lies in the span of B and
//! minus G's distance from that span otherwise (with rank k − 1 the formula
//! above gives exactly that; with less, it is computed by projection).
//!
//! The number of facet pairs is C(N, k − 1) (220 for twelve rotors and k = 4);
//! everything is computed in closed form.

use nalgebra::{DMatrix, DVector, Matrix3};

/// Relative size below which ρ counts as zero (see the module documentation).
pub const ZERO_TOLERANCE: f64 = 1e-9;

/// The most rotors [`acai`] accepts.
pub const MAX_ACAI_ROTORS: usize = 16;

/// Why the index cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AcaiError {
    /// The matrix has neither 3 nor 4 rows, or a column count outside 1..=16.
    #[error("acai: B must be 3×N or 4×N with 1 ≤ N ≤ 16, got {rows}×{cols}")]
    Shape {
        /// Rows of B.
        rows: usize,
        /// Columns of B.
        cols: usize,
    },
    /// The bounds or the point do not match B, or are not finite and ordered.
    #[error("acai: {0}")]
    Input(&'static str),
}

/// ρ of the hover point `g` for the attainable set of `b` (k×N, k = 3 or 4)
/// with inputs in [`u_min`, `u_max`] (see the module documentation).
pub fn acai(b: &DMatrix<f64>, u_min: &[f64], u_max: &[f64], g: &[f64]) -> Result<f64, AcaiError> {
    let (k, n) = b.shape();
    if !(k == 3 || k == 4) || n == 0 || n > MAX_ACAI_ROTORS {
        return Err(AcaiError::Shape { rows: k, cols: n });
    }
    if u_min.len() != n || u_max.len() != n {
        return Err(AcaiError::Input(
            "u_min and u_max need one entry per column of B",
        ));
    }
    if g.len() != k {
        return Err(AcaiError::Input("the point G needs one entry per row of B"));
    }
    if !b
        .iter()
        .chain(u_min)
        .chain(u_max)
        .chain(g)
        .all(|x| x.is_finite())
    {
        return Err(AcaiError::Input("B, the bounds and G must be finite"));
    }
    if u_min.iter().zip(u_max).any(|(lo, hi)| lo > hi) {
        return Err(AcaiError::Input("u_min must not exceed u_max"));
    }
    let g = DVector::from_column_slice(g);
    let scale = (0..n)
        .map(|j| b.column(j).amax() * u_max[j].abs().max(u_min[j].abs()))
        .fold(0.0, f64::max);
    let tiny = ZERO_TOLERANCE * scale.max(f64::MIN_POSITIVE);
    let mut best = f64::INFINITY;
    let mut found = false;
    let mut pick = [0usize; 3];
    combinations(n, k - 1, &mut pick, 0, 0, &mut |s| {
        let Some(xi) = normal(b, s) else {
            return;
        };
        found = true;
        let mut h_plus = 0.0;
        let mut h_minus = 0.0;
        for j in 0..n {
            let p = xi.dot(&b.column(j));
            let (a, c) = (p * u_min[j], p * u_max[j]);
            h_plus += a.max(c);
            h_minus += (-a).max(-c);
        }
        let along = xi.dot(&g);
        best = best.min(h_plus - along).min(h_minus + along);
    });
    if !found {
        // Rank below k: Ω is flat. G's distance from the span of B, negated.
        let bt_b = b.transpose() * b;
        let proj = match bt_b
            .clone()
            .pseudo_inverse(1e-12 * bt_b.amax().max(f64::MIN_POSITIVE))
        {
            Ok(p) => b * p * b.transpose() * &g,
            Err(_) => DVector::zeros(k),
        };
        let off = (&g - proj).norm();
        return Ok(if off <= tiny { 0.0 } else { -off });
    }
    Ok(if best.abs() <= tiny { 0.0 } else { best })
}

/// Calls `f` with every increasing choice of `r` indices from 0..n.
fn combinations(
    n: usize,
    r: usize,
    pick: &mut [usize; 3],
    depth: usize,
    start: usize,
    f: &mut dyn FnMut(&[usize]),
) {
    if depth == r {
        f(&pick[..r]);
        return;
    }
    for i in start..n {
        pick[depth] = i;
        combinations(n, r, pick, depth + 1, i + 1, f);
    }
}

/// The unit normal to the columns `s` of `b` (k − 1 of them), by the
/// generalised cross product; `None` if they are not independent.
fn normal(b: &DMatrix<f64>, s: &[usize]) -> Option<DVector<f64>> {
    let k = b.nrows();
    let mut xi = DVector::zeros(k);
    for i in 0..k {
        // Minor with row i removed, rows of the remaining coordinates.
        let rows: Vec<usize> = (0..k).filter(|&r| r != i).collect();
        let det = match k {
            3 => {
                let m = nalgebra::Matrix2::from_fn(|r, c| b[(rows[r], s[c])]);
                m.determinant()
            }
            _ => {
                let m = Matrix3::from_fn(|r, c| b[(rows[r], s[c])]);
                m.determinant()
            }
        };
        xi[i] = if i % 2 == 0 { det } else { -det };
    }
    let norm = xi.norm();
    let size: f64 = s.iter().map(|&j| b.column(j).norm()).product();
    if norm.is_nan() || norm <= 1e-9 * size {
        return None;
    }
    Some(xi / norm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_is_orthogonal_to_its_columns_and_a_cofactor_of_the_determinant() {
        let b = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 2.0, 0.5, -1.0, 0.0, 1.0, 3.0, 2.0, 1.0, -1.0, 1.0, 0.0, 2.0, 0.0, 1.0, 1.0,
            ],
        );
        let xi = normal(&b, &[0, 1, 2]).unwrap();
        for j in 0..3 {
            assert!(xi.dot(&b.column(j)).abs() < 1e-12);
        }
        // ξ·b_3 equals det(B) over the norm of the cofactor vector, up to sign.
        let d = nalgebra::Matrix4::from_fn(|r, c| b[(r, c)]).determinant();
        let unnormalised = {
            let mut v = 0.0;
            for i in 0..4 {
                let rows: Vec<usize> = (0..4).filter(|&r| r != i).collect();
                let m = Matrix3::from_fn(|r, c| b[(rows[r], c)]);
                let cof = if i % 2 == 0 {
                    m.determinant()
                } else {
                    -m.determinant()
                };
                v += cof * cof;
            }
            v.sqrt()
        };
        assert!((xi.dot(&b.column(3)).abs() - d.abs() / unnormalised).abs() < 1e-12);
    }

    #[test]
    fn a_cube_gives_the_distance_to_its_nearest_side() {
        // The unit cube [0, 1]³ (B = I): from (0.2, 0.5, 0.5) the nearest
        // face is x = 0 at 0.2; from outside (−0.1, 0.5, 0.5), −0.1.
        let b = DMatrix::identity(3, 3);
        let r = acai(&b, &[0.0; 3], &[1.0; 3], &[0.2, 0.5, 0.5]).unwrap();
        assert!((r - 0.2).abs() < 1e-15);
        let r = acai(&b, &[0.0; 3], &[1.0; 3], &[-0.1, 0.5, 0.5]).unwrap();
        assert!((r + 0.1).abs() < 1e-15);
        // A flat set (rank 2): G in its plane gives 0, off it the distance.
        let flat = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(
            acai(&flat, &[0.0; 2], &[1.0; 2], &[0.5, 0.5, 0.0]).unwrap(),
            0.0
        );
        let r = acai(&flat, &[0.0; 2], &[1.0; 2], &[0.5, 0.5, 0.3]).unwrap();
        assert!((r + 0.3).abs() < 1e-12);
    }

    #[test]
    fn bad_shapes_and_inputs_are_refused() {
        let b = DMatrix::identity(5, 5);
        assert!(matches!(
            acai(&b, &[0.0; 5], &[1.0; 5], &[0.0; 5]),
            Err(AcaiError::Shape { rows: 5, cols: 5 })
        ));
        let b = DMatrix::identity(3, 3);
        assert!(acai(&b, &[0.0; 2], &[1.0; 3], &[0.0; 3]).is_err());
        assert!(acai(&b, &[0.0; 3], &[1.0; 3], &[f64::NAN, 0.0, 0.0]).is_err());
        assert!(acai(&b, &[1.0; 3], &[0.0; 3], &[0.0; 3]).is_err());
    }
}
