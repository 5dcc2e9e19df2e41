//! The hexarotor's physical parameters and its rotor-to-torque map.
//!
//! | quantity | equation |
//! |---|---|
//! | rotor thrust | T_i = b·ω_i² (eq. 5) |
//! | rotor reaction torque | Q_i = k·ω_i² (eq. 6) |
//! | total thrust | T = Σ T_i (eq. 7) |
//! | collective input | u_T = Σ ω_i² (eq. 8) |
//! | body torques | τ_φ = d(T5 − T2) + d(T6 + T4 − T3 − T1)/2, τ_θ = d·√3/2·(T1 + T6 − T4 − T3), τ_ψ = Q1 − Q2 + Q3 − Q4 + Q5 − Q6 (eq. 9) |
//! | attitude input | u = (ω5² − ω2² + (ω6² + ω4² − ω3² − ω1²)/2, √3/2·(ω1² + ω6² − ω4² − ω3²), ω1² − ω2² + ω3² − ω4² + ω5² − ω6²) (eq. 10) |
//! | input gain | J⁻¹τ = V·u, V = diag(d·b/J_xx, d·b/J_yy, k/J_zz) (eq. 11) |
//!
//! Rotor layout (PAPER-NOTES, following eq. 9): rotors 2 and 5 sit on the body
//! y-axis (full arm `d` in roll, none in pitch); rotors 1, 3, 4, 6 sit at ±30°
//! from the x-axis (arm d/2 in roll, d·√3/2 in pitch); spin directions
//! alternate as the signs of the yaw row. Arrays of six are indexed rotor 1 → `[0]`.
//!
//! The defaults are the paper's Table 1. Note that Table 1's inertia violates
//! the rigid-body triangle inequality (J_xx + J_yy = 0.0715 < J_zz = 0.0728);
//! the simulator uses it as given and does not require the inequality.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_each, require_positive, SimError};

/// √3/2, the pitch lever of rotors 1, 3, 4, 6 per unit arm (eq. 9).
const SQRT3_2: f64 = 0.866_025_403_784_438_6;

/// Physical parameters of the hexarotor (Table 1).
///
/// TOML keys (all optional, defaults from Table 1): `mass_kg` = 1.52,
/// `gravity_m_s2` = 9.81, `arm_m` = 0.275, `thrust_coeff_n_s2` = 2.8625e-7,
/// `torque_coeff_nm_s2` = 4.4212e-10, `inertia_kg_m2` = [0.0358, 0.0357, 0.0728].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// Mass m, kg (Table 1: 1.52).
    pub mass_kg: f64,
    /// Gravitational acceleration g, m/s² (Table 1: 9.81).
    pub gravity_m_s2: f64,
    /// Arm length d, rotor centre to centre of mass, m (Table 1: 0.275).
    pub arm_m: f64,
    /// Thrust coefficient b of eq. 5, N per (rad/s)² (Table 1: 2.8625e-7).
    pub thrust_coeff_n_s2: f64,
    /// Reaction-torque coefficient k of eq. 6, N·m per (rad/s)² (Table 1: 4.4212e-10).
    pub torque_coeff_nm_s2: f64,
    /// Principal moments of inertia (J_xx, J_yy, J_zz), kg·m² (Table 1: 0.0358, 0.0357, 0.0728).
    #[serde(deserialize_with = "crate::toml_input::vehicle_inertia_kg_m2")]
    pub inertia_kg_m2: [f64; 3],
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self::table1()
    }
}

impl VehicleParams {
    /// The paper's nominal vehicle, Table 1.
    pub const fn table1() -> Self {
        Self {
            mass_kg: 1.52,
            gravity_m_s2: 9.81,
            arm_m: 0.275,
            thrust_coeff_n_s2: 2.8625e-7,
            torque_coeff_nm_s2: 4.4212e-10,
            inertia_kg_m2: [0.0358, 0.0357, 0.0728],
        }
    }

    /// Checks every parameter is positive and finite; errors are named `vehicle.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_at("vehicle")
    }

    /// As [`VehicleParams::validate`], naming fields `<prefix>.<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_positive(&format!("{prefix}.mass_kg"), self.mass_kg)?;
        require_positive(&format!("{prefix}.gravity_m_s2"), self.gravity_m_s2)?;
        require_positive(&format!("{prefix}.arm_m"), self.arm_m)?;
        require_positive(
            &format!("{prefix}.thrust_coeff_n_s2"),
            self.thrust_coeff_n_s2,
        )?;
        require_positive(
            &format!("{prefix}.torque_coeff_nm_s2"),
            self.torque_coeff_nm_s2,
        )?;
        require_each(
            &format!("{prefix}.inertia_kg_m2"),
            &self.inertia_kg_m2,
            require_positive,
        )
    }

    /// Eq. 11: diagonal of the input gain V = diag(d·b/J_xx, d·b/J_yy, k/J_zz):
    /// angular acceleration (rad/s²) per unit of input u (rad²/s²), so J⁻¹τ = V·u.
    pub fn v_diag(&self) -> Vector3<f64> {
        let db = self.arm_m * self.thrust_coeff_n_s2;
        let [jxx, jyy, jzz] = self.inertia_kg_m2;
        Vector3::new(db / jxx, db / jyy, self.torque_coeff_nm_s2 / jzz)
    }

    /// Hover speed squared of each rotor, ω² = m·g/(6·b), rad²/s².
    ///
    /// PAPER-NOTES: each rotor carries m·g/6 (the paper's `u_T = sqrt(m g / 6 b)`
    /// is this per-rotor speed, not the sum of eq. 8).
    pub fn hover_rotor_speed_sq_rad2_s2(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2 / (6.0 * self.thrust_coeff_n_s2)
    }

    /// Hover speed of each rotor, ω = √(m·g/(6·b)), rad/s.
    pub fn hover_rotor_speed_rad_s(&self) -> f64 {
        self.hover_rotor_speed_sq_rad2_s2().sqrt()
    }

    /// The inertia matrix J = diag(J_xx, J_yy, J_zz) of eq. 4, kg·m².
    pub fn inertia(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.inertia_diag_kg_m2())
    }

    /// The principal moments (J_xx, J_yy, J_zz) as a vector, kg·m².
    pub fn inertia_diag_kg_m2(&self) -> Vector3<f64> {
        Vector3::from(self.inertia_kg_m2)
    }

    /// Eq. 9: body torques (τ_φ, τ_θ, τ_ψ) in N·m from the six rotor speeds
    /// squared (rad²/s², rotor 1 at `[0]`), with T_i = b·ω_i² (eq. 5) and
    /// Q_i = k·ω_i² (eq. 6).
    pub fn rotor_torques_b_nm(&self, omega_sq_rad2_s2: &[f64; 6]) -> Vector3<f64> {
        let d = self.arm_m;
        let t = omega_sq_rad2_s2.map(|w2| self.thrust_coeff_n_s2 * w2);
        let q = omega_sq_rad2_s2.map(|w2| self.torque_coeff_nm_s2 * w2);
        let [t1, t2, t3, t4, t5, t6] = t;
        let [q1, q2, q3, q4, q5, q6] = q;
        Vector3::new(
            d * (t5 - t2) + (t6 + t4 - t3 - t1) * d / 2.0,
            (t1 + t6 - t4 - t3) * d * SQRT3_2,
            q1 - q2 + q3 - q4 + q5 - q6,
        )
    }

    /// Eq. 7: total thrust T = Σ b·ω_i², N.
    pub fn total_thrust_n(&self, omega_sq_rad2_s2: &[f64; 6]) -> f64 {
        self.thrust_coeff_n_s2 * omega_sq_rad2_s2.iter().sum::<f64>()
    }

    /// This vehicle with each parameter multiplied by its factor in `scales`
    /// (gravity is not scaled). Used to make the "true" vehicle differ from the
    /// nominal one.
    pub fn scaled(&self, scales: &VehicleScales) -> VehicleParams {
        let [sx, sy, sz] = scales.inertia;
        let [jxx, jyy, jzz] = self.inertia_kg_m2;
        VehicleParams {
            mass_kg: self.mass_kg * scales.mass,
            gravity_m_s2: self.gravity_m_s2,
            arm_m: self.arm_m * scales.arm,
            thrust_coeff_n_s2: self.thrust_coeff_n_s2 * scales.thrust_coeff,
            torque_coeff_nm_s2: self.torque_coeff_nm_s2 * scales.torque_coeff,
            inertia_kg_m2: [jxx * sx, jyy * sy, jzz * sz],
        }
    }
}

/// Eq. 10: attitude input u (rad²/s²) from the six rotor speeds squared.
pub fn attitude_input_rad2_s2(omega_sq_rad2_s2: &[f64; 6]) -> Vector3<f64> {
    let [w1, w2, w3, w4, w5, w6] = *omega_sq_rad2_s2;
    Vector3::new(
        (w5 - w2) + (w6 + w4 - w3 - w1) / 2.0,
        (w1 + w6 - w4 - w3) * SQRT3_2,
        w1 - w2 + w3 - w4 + w5 - w6,
    )
}

/// Eq. 8: collective input u_T = Σ ω_i² (rad²/s²).
pub fn collective_input_rad2_s2(omega_sq_rad2_s2: &[f64; 6]) -> f64 {
    omega_sq_rad2_s2.iter().sum()
}

/// Multiplicative factors turning a nominal vehicle into the "true" one
/// ([`VehicleParams::scaled`]).
///
/// The input gain of eq. 11 scales as V ∝ arm·thrust_coeff/inertia (roll,
/// pitch) and torque_coeff/inertia (yaw); "V^Δ is 90 % of V^N" (PAPER-NOTES,
/// Cases 2 and 3) is, e.g., `thrust_coeff = 1.9, torque_coeff = 1.9`.
///
/// TOML keys (all optional, default 1.0): `mass`, `arm`, `thrust_coeff`,
/// `torque_coeff`, `inertia` = [1.0, 1.0, 1.0].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleScales {
    /// Factor on `mass_kg` (default 1.0).
    pub mass: f64,
    /// Factor on `arm_m` (default 1.0).
    pub arm: f64,
    /// Factor on `thrust_coeff_n_s2` (default 1.0).
    pub thrust_coeff: f64,
    /// Factor on `torque_coeff_nm_s2` (default 1.0).
    pub torque_coeff: f64,
    /// Factors on `inertia_kg_m2`, per axis (default [1.0, 1.0, 1.0]).
    #[serde(deserialize_with = "crate::toml_input::uncertainty_vehicle_inertia")]
    pub inertia: [f64; 3],
}

impl Default for VehicleScales {
    fn default() -> Self {
        Self {
            mass: 1.0,
            arm: 1.0,
            thrust_coeff: 1.0,
            torque_coeff: 1.0,
            inertia: [1.0; 3],
        }
    }
}

impl VehicleScales {
    /// Checks every factor is positive and finite; errors are named `vehicle_scales.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_at("vehicle_scales")
    }

    /// As [`VehicleScales::validate`], naming fields `<prefix>.<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_positive(&format!("{prefix}.mass"), self.mass)?;
        require_positive(&format!("{prefix}.arm"), self.arm)?;
        require_positive(&format!("{prefix}.thrust_coeff"), self.thrust_coeff)?;
        require_positive(&format!("{prefix}.torque_coeff"), self.torque_coeff)?;
        require_each(
            &format!("{prefix}.inertia"),
            &self.inertia,
            require_positive,
        )
    }
}
