//! The rigid body on a spherical joint (no translation): attitude kinematics,
//! Euler's rotation equations, and the z-y-x Euler angles read off the attitude.
//!
//! | quantity | equation |
//! |---|---|
//! | attitude (body → inertial) | R = Rz(ψ)·Ry(θ)·Rx(φ) (eq. 1) |
//! | kinematics | Ṙ = R·Ω× (eq. 2, 3), propagated as the unit quaternion q̇ = ½·q ⊗ (0, Ω) |
//! | dynamics | J·Ω̇ + Ω×J·Ω = τ (eq. 4), i.e. Ω̇ = J⁻¹(τ − Ω×J·Ω), full gyroscopic term |
//! | Euler rates | η̇ = W(η)·Ω, W = [[1, sφ·tθ, cφ·tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]] |
//! | Euler accelerations | η̈ = W(η)·Ω̇ + Ẇ(η, η̇)·Ω |
//! | invariants | H_i = R·J·Ω (inertial angular momentum), E = ½·Ωᵀ·J·Ω |
//!
//! PAPER-NOTES: attitude is propagated singularity-free (quaternion); the Euler
//! angles are outputs only. τ here is the *total* body torque, including any
//! disturbance torque (the w of eq. 4) the caller adds. W is singular at
//! |θ| = π/2 (Remark 5); [`euler_rates`] and [`euler_accelerations`] return
//! non-finite values there.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Attitude and angular velocity of the rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeState {
    /// Attitude, body → inertial (rotates body-frame vectors into the inertial frame).
    pub q_ib: UnitQuaternion<f64>,
    /// Angular velocity Ω in the body frame, rad/s (eq. 4).
    pub omega_b_rad_s: Vector3<f64>,
}

impl AttitudeState {
    /// At rest with attitude given by z-y-x Euler angles (φ, θ, ψ), rad.
    pub fn at_rest(eta_rad: &Vector3<f64>) -> Self {
        Self {
            q_ib: quaternion_from_euler_zyx(eta_rad),
            omega_b_rad_s: Vector3::zeros(),
        }
    }

    /// The z-y-x Euler angles (φ, θ, ψ) of the attitude, rad (eq. 1).
    pub fn euler_zyx_rad(&self) -> Vector3<f64> {
        euler_zyx_rad(&self.q_ib)
    }
}

impl Default for AttitudeState {
    /// Level and at rest.
    fn default() -> Self {
        Self {
            q_ib: UnitQuaternion::identity(),
            omega_b_rad_s: Vector3::zeros(),
        }
    }
}

/// Eq. 4: Ω̇ = J⁻¹(τ − Ω × J·Ω), rad/s², with J = diag(`inertia_diag_kg_m2`).
pub fn angular_acceleration_b(
    inertia_diag_kg_m2: &Vector3<f64>,
    omega_b_rad_s: &Vector3<f64>,
    tau_b_nm: &Vector3<f64>,
) -> Vector3<f64> {
    let h_b = inertia_diag_kg_m2.component_mul(omega_b_rad_s);
    (tau_b_nm - omega_b_rad_s.cross(&h_b)).component_div(inertia_diag_kg_m2)
}

/// Eq. 2 in quaternion form: q̇ = ½·q ⊗ (0, Ω) for body → inertial `q` and body rate Ω.
///
/// `q` need not be of unit norm (RK4 stages are not).
pub fn quaternion_derivative(q: &Quaternion<f64>, omega_b_rad_s: &Vector3<f64>) -> Quaternion<f64> {
    (q * Quaternion::from_imag(*omega_b_rad_s)) * 0.5
}

/// Angular momentum in the inertial frame, H_i = R·J·Ω, kg·m²/s. Constant without torque.
pub fn angular_momentum_i(
    inertia_diag_kg_m2: &Vector3<f64>,
    state: &AttitudeState,
) -> Vector3<f64> {
    state.q_ib * inertia_diag_kg_m2.component_mul(&state.omega_b_rad_s)
}

/// Rotational kinetic energy E = ½·Ωᵀ·J·Ω, J. Constant without torque.
pub fn kinetic_energy_j(inertia_diag_kg_m2: &Vector3<f64>, omega_b_rad_s: &Vector3<f64>) -> f64 {
    0.5 * omega_b_rad_s.dot(&inertia_diag_kg_m2.component_mul(omega_b_rad_s))
}

/// Eq. 1 read backwards: z-y-x Euler angles (φ, θ, ψ), rad, of R = Rz(ψ)·Ry(θ)·Rx(φ).
///
/// θ = −asin(R31) (R31 clamped to [−1, 1]), φ = atan2(R32, R33), ψ = atan2(R21, R11);
/// φ, ψ ∈ (−π, π], θ ∈ [−π/2, π/2].
pub fn euler_zyx_rad(q_ib: &UnitQuaternion<f64>) -> Vector3<f64> {
    let r = q_ib.to_rotation_matrix();
    let r = r.matrix();
    let theta = -r[(2, 0)].clamp(-1.0, 1.0).asin();
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    Vector3::new(phi, theta, psi)
}

/// Eq. 1: the attitude R = Rz(ψ)·Ry(θ)·Rx(φ) for z-y-x Euler angles (φ, θ, ψ), rad.
pub fn quaternion_from_euler_zyx(eta_rad: &Vector3<f64>) -> UnitQuaternion<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), eta_rad.z);
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), eta_rad.y);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), eta_rad.x);
    rz * ry * rx
}

/// The Euler-rate matrix W(η) of η̇ = W(η)·Ω (z-y-x angles, body rates).
pub fn euler_rate_matrix(eta_rad: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = eta_rad.x.sin_cos();
    let (st, ct) = eta_rad.y.sin_cos();
    let tt = st / ct;
    Matrix3::new(1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct)
}

/// Euler-angle rates η̇ = W(η)·Ω, rad/s.
pub fn euler_rates(eta_rad: &Vector3<f64>, omega_b_rad_s: &Vector3<f64>) -> Vector3<f64> {
    euler_rate_matrix(eta_rad) * omega_b_rad_s
}

/// Euler-angle accelerations η̈ = W(η)·Ω̇ + Ẇ(η, η̇)·Ω, rad/s², exact.
///
/// Ẇ = φ̇·∂W/∂φ + θ̇·∂W/∂θ (W does not depend on ψ), with
/// ∂W/∂φ = [[0, cφ·tθ, −sφ·tθ], [0, −sφ, −cφ], [0, cφ/cθ, −sφ/cθ]] and
/// ∂W/∂θ = [[0, sφ/cθ², cφ/cθ²], [0, 0, 0], [0, sφ·tθ/cθ, cφ·tθ/cθ]].
/// The simulator uses η̈ for the true total disturbance Δ = (V^N)⁻¹·ẍ1 − u (eq. 26).
pub fn euler_accelerations(
    eta_rad: &Vector3<f64>,
    omega_b_rad_s: &Vector3<f64>,
    omega_dot_b_rad_s2: &Vector3<f64>,
) -> Vector3<f64> {
    let w = euler_rate_matrix(eta_rad);
    let eta_dot = w * omega_b_rad_s;
    let (sp, cp) = eta_rad.x.sin_cos();
    let (st, ct) = eta_rad.y.sin_cos();
    let tt = st / ct;
    let sec = 1.0 / ct;
    #[rustfmt::skip]
    let dw_dphi = Matrix3::new(
        0.0, cp * tt, -sp * tt,
        0.0, -sp, -cp,
        0.0, cp * sec, -sp * sec,
    );
    #[rustfmt::skip]
    let dw_dtheta = Matrix3::new(
        0.0, sp * sec * sec, cp * sec * sec,
        0.0, 0.0, 0.0,
        0.0, sp * tt * sec, cp * tt * sec,
    );
    let w_dot = dw_dphi * eta_dot.x + dw_dtheta * eta_dot.y;
    w * omega_dot_b_rad_s2 + w_dot * omega_b_rad_s
}

/// The rigid body: principal inertia and state, integrated by fixed-step RK4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// Principal moments (J_xx, J_yy, J_zz), kg·m² (eq. 4).
    pub inertia_kg_m2: Vector3<f64>,
    /// Current attitude and angular velocity.
    pub state: AttitudeState,
}

/// Time derivative of the 7-dimensional (q, Ω) state.
#[derive(Debug, Clone, Copy)]
struct Derivative {
    q_dot: Quaternion<f64>,
    omega_dot_b_rad_s2: Vector3<f64>,
}

impl Plant {
    /// A plant with principal moments `inertia_kg_m2` (kg·m²) in `state`.
    pub fn new(inertia_kg_m2: Vector3<f64>, state: AttitudeState) -> Self {
        Self {
            inertia_kg_m2,
            state,
        }
    }

    /// Eq. 4 at the current state for body torque `tau_b_nm`: Ω̇, rad/s².
    pub fn angular_acceleration_b(&self, tau_b_nm: &Vector3<f64>) -> Vector3<f64> {
        angular_acceleration_b(&self.inertia_kg_m2, &self.state.omega_b_rad_s, tau_b_nm)
    }

    /// Inertial angular momentum H_i = R·J·Ω of the current state, kg·m²/s.
    pub fn angular_momentum_i(&self) -> Vector3<f64> {
        angular_momentum_i(&self.inertia_kg_m2, &self.state)
    }

    /// Kinetic energy ½·Ωᵀ·J·Ω of the current state, J.
    pub fn kinetic_energy_j(&self) -> f64 {
        kinetic_energy_j(&self.inertia_kg_m2, &self.state.omega_b_rad_s)
    }

    /// One classic fixed-step fourth-order Runge–Kutta step of length `dt_s`
    /// from time `t_s` on the 7-dimensional (q, Ω) state of eqs. 2 and 4.
    ///
    /// `torque(t, state)` gives the total body torque (N·m) and is called at the
    /// stage times t, t + h/2, t + h/2, t + h, with the stage state (its
    /// quaternion normalised for the call), so time-varying disturbances and
    /// motor lag enter at the right instants. The quaternion is renormalised
    /// after the step.
    pub fn step_rk4(
        &mut self,
        t_s: f64,
        dt_s: f64,
        mut torque: impl FnMut(f64, &AttitudeState) -> Vector3<f64>,
    ) {
        let h = dt_s;
        let q0 = *self.state.q_ib.quaternion();
        let w0 = self.state.omega_b_rad_s;
        let mut f = |t: f64, q: &Quaternion<f64>, w: &Vector3<f64>| -> Derivative {
            let stage = AttitudeState {
                q_ib: UnitQuaternion::new_normalize(*q),
                omega_b_rad_s: *w,
            };
            let tau = torque(t, &stage);
            Derivative {
                q_dot: quaternion_derivative(q, w),
                omega_dot_b_rad_s2: angular_acceleration_b(&self.inertia_kg_m2, w, &tau),
            }
        };
        let k1 = f(t_s, &q0, &w0);
        let k2 = f(
            t_s + 0.5 * h,
            &(q0 + k1.q_dot * (0.5 * h)),
            &(w0 + k1.omega_dot_b_rad_s2 * (0.5 * h)),
        );
        let k3 = f(
            t_s + 0.5 * h,
            &(q0 + k2.q_dot * (0.5 * h)),
            &(w0 + k2.omega_dot_b_rad_s2 * (0.5 * h)),
        );
        let k4 = f(
            t_s + h,
            &(q0 + k3.q_dot * h),
            &(w0 + k3.omega_dot_b_rad_s2 * h),
        );
        let q1 = q0 + (k1.q_dot + (k2.q_dot + k3.q_dot) * 2.0 + k4.q_dot) * (h / 6.0);
        let w1 = w0
            + (k1.omega_dot_b_rad_s2
                + (k2.omega_dot_b_rad_s2 + k3.omega_dot_b_rad_s2) * 2.0
                + k4.omega_dot_b_rad_s2)
                * (h / 6.0);
        self.state = AttitudeState {
            q_ib: UnitQuaternion::new_normalize(q1),
            omega_b_rad_s: w1,
        };
    }
}
