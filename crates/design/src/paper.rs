//! The paper's numbers: Table 1 (vehicle, SI units) and Table 2 (controller weights and
//! observer bandwidths).
//!
//! V^N = diag(d·b/J_xx, d·b/J_yy, k/J_zz) is the nominal input gain of eq. 14 (J⁻¹τ = V·u,
//! eq. 11, with u in rad²/s²), ≈ (2.199·10⁻⁶, 2.205·10⁻⁶, 6.073·10⁻⁹).

use nalgebra::{Matrix3, SMatrix, Vector3};

/// Table 1: arm length d (m), rotor centre to centre of mass.
pub const ARM_LENGTH: f64 = 0.275;
/// Table 1: thrust coefficient b (N·s²).
pub const THRUST_COEFFICIENT: f64 = 2.8625e-7;
/// Table 1: drag (yaw moment) coefficient k (N·m·s²).
pub const DRAG_COEFFICIENT: f64 = 4.4212e-10;
/// Table 1: moment of inertia J_xx (kg·m²).
pub const JXX: f64 = 0.0358;
/// Table 1: moment of inertia J_yy (kg·m²).
pub const JYY: f64 = 0.0357;
/// Table 1: moment of inertia J_zz (kg·m²).
pub const JZZ: f64 = 0.0728;

/// The diagonal of V^N = diag(d·b/J_xx, d·b/J_yy, k/J_zz) (1/(kg·m²)·N·m·s², i.e. rad/s² per
/// rad²/s²).
pub fn v_nominal() -> Vector3<f64> {
    Vector3::new(
        ARM_LENGTH * THRUST_COEFFICIENT / JXX,
        ARM_LENGTH * THRUST_COEFFICIENT / JYY,
        DRAG_COEFFICIENT / JZZ,
    )
}

/// Table 2: state weight Q = diag(700, 700, 700, 1, 1, 1, 0.002, 0.002, 15) of eq. 20, in the
/// state order x = (x₁; x₂; x₃) = (attitude error; its rate; its integral).
pub fn q_weight() -> SMatrix<f64, 9, 9> {
    SMatrix::<f64, 9, 9>::from_diagonal(&SMatrix::<f64, 9, 1>::from_column_slice(&[
        700.0, 700.0, 700.0, 1.0, 1.0, 1.0, 0.002, 0.002, 15.0,
    ]))
}

/// Table 2: input weight r = diag(1000, 1000, 1000) of eq. 20.
pub fn r_weight() -> Matrix3<f64> {
    Matrix3::from_diagonal_element(1000.0)
}

/// Table 2: observer bandwidths (g_φ, g_θ, g_ψ) = (1, 2, 5) rad/s of eq. 29.
pub fn observer_bandwidths() -> Vector3<f64> {
    Vector3::new(1.0, 2.0, 5.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn v_nominal_matches_the_quoted_values() {
        let v = v_nominal();
        assert!((v[0] / 2.199e-6 - 1.0).abs() < 1e-3);
        assert!((v[1] / 2.205e-6 - 1.0).abs() < 1e-3);
        assert!((v[2] / 6.073e-9 - 1.0).abs() < 1e-3);
    }
}
