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
//! Integration: classic RK4 ([`Plant::step_rk4`], any torque), or for a
//! torque that depends on time only ([`Plant::step_rk4_timed`], what the
//! simulator uses) the same RK4 step arranged so that the attitude update is
//! one quaternion product (see its documentation).
//!
//! PAPER-NOTES: attitude is propagated singularity-free (quaternion); the Euler
//! angles are outputs only. τ here is the *total* body torque, including any
//! disturbance torque (the w of eq. 4) the caller adds. W is singular at
//! |θ| = π/2 (Remark 5); [`euler_rates`] and [`euler_accelerations`] return
//! non-finite values there.

use hexadob_control::attitude::EulerAngles;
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

    /// The Euler angles of the attitude with their sines and cosines (eq. 1).
    #[inline]
    pub fn euler_angles(&self) -> EulerAngles<f64> {
        EulerAngles::from_quaternion(&self.q_ib)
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
/// φ, ψ ∈ (−π, π], θ ∈ [−π/2, π/2]. The same extraction as the flight code's
/// [`EulerAngles::from_quaternion`].
pub fn euler_zyx_rad(q_ib: &UnitQuaternion<f64>) -> Vector3<f64> {
    EulerAngles::from_quaternion(q_ib).eta_rad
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
    euler_accelerations_at(
        &EulerAngles::from_angles(eta_rad),
        omega_b_rad_s,
        omega_dot_b_rad_s2,
    )
}

/// [`euler_accelerations`] at an attitude whose sines and cosines are known.
///
/// Written out with a = cφ·Ω_y − sφ·Ω_z and b = sφ·Ω_y + cφ·Ω_z (and a′, b′
/// the same of Ω̇): η̇ = (Ω_x + tθ·b, a, b/cθ), W·Ω̇ = (Ω̇_x + tθ·b′, a′, b′/cθ),
/// ∂W/∂φ·Ω = (tθ·a, −b, a/cθ), ∂W/∂θ·Ω = (b/cθ², 0, tθ·b/cθ).
#[inline]
pub fn euler_accelerations_at(
    attitude: &EulerAngles<f64>,
    omega_b_rad_s: &Vector3<f64>,
    omega_dot_b_rad_s2: &Vector3<f64>,
) -> Vector3<f64> {
    let (sp, cp) = (attitude.sin_phi, attitude.cos_phi);
    let sec = 1.0 / attitude.cos_theta;
    let tt = attitude.sin_theta * sec;
    let (w, wd) = (omega_b_rad_s, omega_dot_b_rad_s2);
    let a = cp * w[1] - sp * w[2];
    let b = sp * w[1] + cp * w[2];
    let ad = cp * wd[1] - sp * wd[2];
    let bd = sp * wd[1] + cp * wd[2];
    let phi_dot = w[0] + tt * b;
    let theta_dot = a;
    Vector3::new(
        wd[0] + tt * bd + phi_dot * (tt * a) + theta_dot * (b * sec * sec),
        ad - phi_dot * b,
        bd * sec + phi_dot * (a * sec) + theta_dot * (tt * b * sec),
    )
}

/// The rigid body: principal inertia and state, integrated by fixed-step RK4.
#[derive(Debug, Clone, Copy)]
pub struct Plant {
    /// Principal moments (J_xx, J_yy, J_zz), kg·m² (eq. 4).
    inertia_kg_m2: Vector3<f64>,
    /// 1/J per axis, 1/(kg·m²).
    inv_inertia: Vector3<f64>,
    /// Gyroscopic coefficients of eq. 4 for diagonal J:
    /// ((J_yy − J_zz)/J_xx, (J_zz − J_xx)/J_yy, (J_xx − J_yy)/J_zz).
    gyro: Vector3<f64>,
    /// The step-size constants of [`Plant::step_rk4_timed`], for the last step size.
    rk4: Rk4Constants,
    /// Current attitude and angular velocity.
    pub state: AttitudeState,
}

impl PartialEq for Plant {
    /// Same inertia and state (the cached step constants do not count).
    fn eq(&self, other: &Self) -> bool {
        self.inertia_kg_m2 == other.inertia_kg_m2 && self.state == other.state
    }
}

/// The constants of one RK4 step of size h that do not depend on the state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rk4Constants {
    /// h, s (NaN before the first step).
    h: f64,
    half: f64,
    quarter: f64,
    sixth: f64,
    twelfth: f64,
    /// (h/2)·g, h·g and (h/6)·g for the gyroscopic coefficients g.
    g_half: Vector3<f64>,
    g_h: Vector3<f64>,
    g_sixth: Vector3<f64>,
}

impl Rk4Constants {
    fn new(h: f64, g: &Vector3<f64>) -> Self {
        let half = 0.5 * h;
        let sixth = h / 6.0;
        Self {
            h,
            half,
            quarter: 0.5 * half,
            sixth,
            twelfth: 0.5 * sixth,
            g_half: g.map(|x| half * x),
            g_h: g.map(|x| h * x),
            g_sixth: g.map(|x| sixth * x),
        }
    }
}

/// The 7-dimensional (q, Ω) state or its time derivative, as plain numbers
/// (q = (w, i, j, k)).
#[derive(Debug, Clone, Copy)]
struct Flat {
    q: [f64; 4],
    omega: [f64; 3],
}

impl Flat {
    /// `self + (h_q·d.q, h_omega·d.omega)`.
    #[inline(always)]
    fn axpy(&self, h_q: f64, h_omega: f64, d: &Flat) -> Flat {
        let mut out = *self;
        for i in 0..4 {
            out.q[i] += h_q * d.q[i];
        }
        for i in 0..3 {
            out.omega[i] += h_omega * d.omega[i];
        }
        out
    }
}

impl Plant {
    /// A plant with principal moments `inertia_kg_m2` (kg·m²) in `state`.
    pub fn new(inertia_kg_m2: Vector3<f64>, state: AttitudeState) -> Self {
        Self {
            inertia_kg_m2,
            inv_inertia: inertia_kg_m2.map(|j| 1.0 / j),
            gyro: Vector3::new(
                (inertia_kg_m2[1] - inertia_kg_m2[2]) / inertia_kg_m2[0],
                (inertia_kg_m2[2] - inertia_kg_m2[0]) / inertia_kg_m2[1],
                (inertia_kg_m2[0] - inertia_kg_m2[1]) / inertia_kg_m2[2],
            ),
            // Replaced at the first step (no step size is NaN).
            rk4: Rk4Constants::new(f64::NAN, &Vector3::zeros()),
            state,
        }
    }

    /// Principal moments (J_xx, J_yy, J_zz), kg·m².
    pub fn inertia_kg_m2(&self) -> &Vector3<f64> {
        &self.inertia_kg_m2
    }

    /// Eq. 4 at the current state for body torque `tau_b_nm`: Ω̇, rad/s², in
    /// the form the RK4 steps use, Ω̇_x = τ_x/J_xx + (J_yy − J_zz)/J_xx·Ω_y·Ω_z
    /// and cyclically (equal to [`angular_acceleration_b`] up to rounding).
    #[inline]
    pub fn angular_acceleration_b(&self, tau_b_nm: &Vector3<f64>) -> Vector3<f64> {
        let w = &self.state.omega_b_rad_s;
        let (inv_j, g) = (&self.inv_inertia, &self.gyro);
        Vector3::new(
            tau_b_nm[0] * inv_j[0] + g[0] * (w[1] * w[2]),
            tau_b_nm[1] * inv_j[1] + g[1] * (w[2] * w[0]),
            tau_b_nm[2] * inv_j[2] + g[2] * (w[0] * w[1]),
        )
    }

    /// Inertial angular momentum H_i = R·J·Ω of the current state, kg·m²/s.
    pub fn angular_momentum_i(&self) -> Vector3<f64> {
        angular_momentum_i(&self.inertia_kg_m2, &self.state)
    }

    /// Kinetic energy ½·Ωᵀ·J·Ω of the current state, J.
    pub fn kinetic_energy_j(&self) -> f64 {
        kinetic_energy_j(&self.inertia_kg_m2, &self.state.omega_b_rad_s)
    }

    /// Eqs. 2 and 4 at the state `x` under torque `tau`, written out:
    /// 2·q̇ = q ⊗ (0, Ω) (the factor ½ is applied by the caller) and, for
    /// diagonal J, Ω̇_x = τ_x/J_xx + (J_yy − J_zz)/J_xx·Ω_y·Ω_z and cyclically,
    /// which is J⁻¹(τ − Ω × J·Ω).
    #[inline(always)]
    fn derivative(&self, x: &Flat, tau: &Vector3<f64>) -> Flat {
        let [w, a, b, c] = x.q;
        let [p, q, r] = x.omega;
        Flat {
            q: [
                -(a * p + b * q + c * r),
                w * p + (b * r - c * q),
                w * q + (c * p - a * r),
                w * r + (a * q - b * p),
            ],
            omega: [
                tau[0] * self.inv_inertia[0] + self.gyro[0] * (q * r),
                tau[1] * self.inv_inertia[1] + self.gyro[1] * (r * p),
                tau[2] * self.inv_inertia[2] + self.gyro[2] * (p * q),
            ],
        }
    }

    /// One classic fixed-step fourth-order Runge–Kutta step of length `dt_s`
    /// from time `t_s` on the 7-dimensional (q, Ω) state of eqs. 2 and 4.
    ///
    /// `torque(t, state)` gives the total body torque (N·m) and is called at the
    /// stage times t, t + h/2, t + h/2, t + h, with the stage state (its
    /// quaternion normalised for the call), so time-varying disturbances and
    /// motor lag enter at the right instants. The quaternion is renormalised
    /// after the step.
    #[inline]
    pub fn step_rk4(
        &mut self,
        t_s: f64,
        dt_s: f64,
        mut torque: impl FnMut(f64, &AttitudeState) -> Vector3<f64>,
    ) {
        let times = [t_s, t_s + 0.5 * dt_s, t_s + 0.5 * dt_s, t_s + dt_s];
        self.rk4_core(dt_s, |stage, x| {
            let state = AttitudeState {
                q_ib: UnitQuaternion::new_normalize(Quaternion::new(
                    x.q[0], x.q[1], x.q[2], x.q[3],
                )),
                omega_b_rad_s: Vector3::new(x.omega[0], x.omega[1], x.omega[2]),
            };
            torque(times[stage], &state)
        });
    }

    /// [`Plant::step_rk4`] for a torque that depends on time only (actuator
    /// commands, motor lag, w(t)), given at the stage times t, t + h/2 and
    /// t + h as `tau_b_nm` (N·m): the same RK4 step, arranged so that the
    /// attitude waits for one quaternion product only.
    ///
    /// Eq. 4 does not involve q, so the stages of Ω come first. The
    /// kinematics q̇ = q ⊗ p(t), p = (0, Ω/2), are linear in q with
    /// right-multiplication by p, so each RK4 stage of q is q₀ times a
    /// quaternion built from the Ω stages alone: with p₁…p₄ the stage values,
    ///
    /// ```text
    /// s_a = 1 + (h/2)·p₁,  t₂ = s_a ⊗ p₂,  s_b = 1 + (h/2)·t₂,  t₃ = s_b ⊗ p₃,
    /// s_c = 1 + h·t₃,      t₄ = s_c ⊗ p₄,
    /// q₁ = q₀ ⊗ m,  m = 1 + (h/6)·(p₁ + 2·t₂ + 2·t₃ + t₄),
    /// ```
    ///
    /// which is algebraically the staged RK4 (k₂ = q₀ ⊗ t₂, and so on). The
    /// Ω stages likewise keep the torque part off the chain from one stage to
    /// the next (see the comments in the code). Only the rounding differs
    /// from [`Plant::step_rk4`] (tested).
    #[inline]
    pub fn step_rk4_timed(&mut self, dt_s: f64, tau_b_nm: &[Vector3<f64>; 3]) {
        if dt_s.to_bits() != self.rk4.h.to_bits() {
            self.rk4 = Rk4Constants::new(dt_s, &self.gyro);
        }
        let k = self.rk4;
        let (h, half, sixth) = (k.h, k.half, k.sixth);
        let w0 = self.state.omega_b_rad_s;
        let w0 = [w0[0], w0[1], w0[2]];
        let inv_j = &self.inv_inertia;
        // τ/J at the three stage times.
        let at = tau_b_nm.map(|t| [t[0] * inv_j[0], t[1] * inv_j[1], t[2] * inv_j[2]]);
        // Eq. 4 per stage: Ω̇ = τ/J + g∘P(Ω) with P(Ω) = (Ω_y·Ω_z, Ω_z·Ω_x, Ω_x·Ω_y).
        // Each RK4 stage Ω₀ + c·Ω̇ is formed as (Ω₀ + c·τ/J) + (c·g)∘P(Ω),
        // where only the product P(Ω) waits for the previous stage.
        let products = |w: &[f64; 3]| [w[1] * w[2], w[2] * w[0], w[0] * w[1]];
        let (g_half, g_h) = (&k.g_half, &k.g_h);
        let stage = |c: f64, cg: &Vector3<f64>, a: &[f64; 3], pw: &[f64; 3]| {
            let mut out = [0.0; 3];
            for i in 0..3 {
                out[i] = (w0[i] + c * a[i]) + cg[i] * pw[i];
            }
            out
        };
        let pr1 = products(&w0);
        let wa = stage(half, g_half, &at[0], &pr1);
        let pr2 = products(&wa);
        let wb = stage(half, g_half, &at[1], &pr2);
        let pr3 = products(&wb);
        let wc = stage(h, g_h, &at[1], &pr3);
        let pr4 = products(&wc);
        // Ω₁ = Ω₀ + (h/6)·Σ weights·(τ/J + g∘P) = (Ω₀ + (h/6)·Σ τ/J) + (h/6)·g∘Σ P.
        let mut w1 = [0.0; 3];
        for i in 0..3 {
            let torque_part = w0[i] + sixth * (at[0][i] + 4.0 * at[1][i] + at[2][i]);
            let gyro_part = k.g_sixth[i] * ((pr1[i] + 2.0 * (pr2[i] + pr3[i])) + pr4[i]);
            w1[i] = torque_part + gyro_part;
        }
        // Kinematics with the stage rates Ω themselves (p = Ω/2, the ½ folded
        // into the coefficients): t′ = 2·t.
        let quarter = k.quarter;
        let s_a = [1.0, quarter * w0[0], quarter * w0[1], quarter * w0[2]];
        let t2 = mul_pure(&s_a, &wa);
        let s_b = [
            1.0 + quarter * t2[0],
            quarter * t2[1],
            quarter * t2[2],
            quarter * t2[3],
        ];
        let t3 = mul_pure(&s_b, &wb);
        let s_c = [1.0 + half * t3[0], half * t3[1], half * t3[2], half * t3[3]];
        let t4 = mul_pure(&s_c, &wc);
        let twelfth = k.twelfth;
        let mut m = [1.0, 0.0, 0.0, 0.0];
        for i in 0..4 {
            let w0i = if i == 0 { 0.0 } else { w0[i - 1] };
            m[i] += twelfth * (w0i + 2.0 * (t2[i] + t3[i]) + t4[i]);
        }
        let q0 = self.state.q_ib.quaternion().coords;
        let q1 = mul(&[q0[3], q0[0], q0[1], q0[2]], &m);
        self.state = AttitudeState {
            q_ib: renormalized(&q1),
            omega_b_rad_s: Vector3::new(w1[0], w1[1], w1[2]),
        };
    }

    /// Classic RK4 on (q, Ω); `torque(stage, x)` for stages 0..4.
    #[inline(always)]
    fn rk4_core(&mut self, h: f64, mut torque: impl FnMut(usize, &Flat) -> Vector3<f64>) {
        let half = 0.5 * h;
        let q0 = self.state.q_ib.quaternion().coords;
        let w0 = self.state.omega_b_rad_s;
        let x0 = Flat {
            q: [q0[3], q0[0], q0[1], q0[2]],
            omega: [w0[0], w0[1], w0[2]],
        };
        // `derivative` returns 2·q̇: the quaternion coefficients carry ½.
        let k1 = self.derivative(&x0, &torque(0, &x0));
        let x = x0.axpy(0.5 * half, half, &k1);
        let k2 = self.derivative(&x, &torque(1, &x));
        let x = x0.axpy(0.5 * half, half, &k2);
        let k3 = self.derivative(&x, &torque(2, &x));
        let x = x0.axpy(half, h, &k3);
        let k4 = self.derivative(&x, &torque(3, &x));
        let sixth = h / 6.0;
        let mut x1 = x0;
        for i in 0..4 {
            x1.q[i] += (0.5 * sixth) * (k1.q[i] + 2.0 * (k2.q[i] + k3.q[i]) + k4.q[i]);
        }
        for i in 0..3 {
            x1.omega[i] += sixth * (k1.omega[i] + 2.0 * (k2.omega[i] + k3.omega[i]) + k4.omega[i]);
        }
        self.state = AttitudeState {
            q_ib: renormalized(&x1.q),
            omega_b_rad_s: Vector3::new(x1.omega[0], x1.omega[1], x1.omega[2]),
        };
    }
}

/// The Hamilton product a ⊗ b of quaternions (w, x, y, z).
#[inline(always)]
fn mul(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - (a[1] * b[1] + a[2] * b[2] + a[3] * b[3]),
        a[0] * b[1] + a[1] * b[0] + (a[2] * b[3] - a[3] * b[2]),
        a[0] * b[2] + a[2] * b[0] + (a[3] * b[1] - a[1] * b[3]),
        a[0] * b[3] + a[3] * b[0] + (a[1] * b[2] - a[2] * b[1]),
    ]
}

/// a ⊗ (0, v) for a quaternion a = (w, x, y, z) and a pure quaternion v.
#[inline(always)]
fn mul_pure(a: &[f64; 4], v: &[f64; 3]) -> [f64; 4] {
    [
        -(a[1] * v[0] + a[2] * v[1] + a[3] * v[2]),
        a[0] * v[0] + (a[2] * v[2] - a[3] * v[1]),
        a[0] * v[1] + (a[3] * v[0] - a[1] * v[2]),
        a[0] * v[2] + (a[1] * v[1] - a[2] * v[0]),
    ]
}

/// q/|q| for q = (w, x, y, z) after an integration step. Near unit norm
/// (|q|² = 1 + δ, |δ| < 10⁻⁶, always the case after an RK4 step from a unit
/// quaternion) one Newton step for 1/√(1 + δ), 1 − δ/2, is exact to rounding
/// (its error is 3δ²/8 < 4·10⁻¹³ at the bound and far below f64's resolution
/// for the δ ~ 10⁻¹⁵ of a step); otherwise the square root is taken.
#[inline(always)]
fn renormalized(q: &[f64; 4]) -> UnitQuaternion<f64> {
    let n = q[0] * q[0] + q[1] * q[1] + (q[2] * q[2] + q[3] * q[3]);
    let delta = n - 1.0;
    let scale = if delta.abs() < 1e-6 {
        1.0 - 0.5 * delta
    } else {
        1.0 / n.sqrt()
    };
    UnitQuaternion::new_unchecked(Quaternion::new(
        q[0] * scale,
        q[1] * scale,
        q[2] * scale,
        q[3] * scale,
    ))
}
