//! Attitude representations and Euler-rate kinematics.
//!
//! Roll, pitch and yaw η = (φ, θ, ψ) are z-y-x Euler angles: the body-to-inertial
//! rotation is R = R_z(ψ)·R_y(θ)·R_x(φ) (eq. 1). From R,
//!
//! φ = atan2(R₃₂, R₃₃),  θ = −asin(R₃₁),  ψ = atan2(R₂₁, R₁₁).
//!
//! The Euler rates follow from the body rates Ω (eq. 2 written for η) as
//! η̇ = W(η)·Ω with
//!
//! ```text
//!        ⎡ 1   sφ·tθ    cφ·tθ  ⎤
//! W(η) = ⎢ 0   cφ       −sφ    ⎥
//!        ⎣ 0   sφ/cθ    cφ/cθ  ⎦
//! ```
//!
//! W is singular at |θ| = π/2 (Remark 5); the controller needs |θ| bounded away
//! from π/2 (Assumption 2). [`euler_rate_matrix`] therefore floors cos θ at
//! cos(θ_max) and reports when |θ| exceeds θ_max, so that a vehicle near the
//! singularity gets a finite, flagged command rather than garbage.

use crate::Real;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// A measured attitude, as an attitude estimator delivers it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attitude<T: Real> {
    /// z-y-x Euler angles η = (φ, θ, ψ) in rad (eq. 1).
    Euler {
        /// Roll, pitch, yaw in rad.
        eta_rad: Vector3<T>,
    },
    /// Unit quaternion of the body-to-inertial rotation; converted to η by
    /// [`EulerAngles::from_quaternion`].
    Quaternion {
        /// Body-to-inertial rotation.
        q_ib: UnitQuaternion<T>,
    },
    /// Euler angles with the sines and cosines of φ and θ already evaluated,
    /// e.g. by an estimator that holds the rotation matrix: the step then
    /// evaluates no trigonometric function for W(η).
    Resolved(EulerAngles<T>),
}

impl<T: Real> Attitude<T> {
    /// The z-y-x Euler angles of this attitude, in rad.
    pub fn eta_rad(&self) -> Vector3<T> {
        match self {
            Attitude::Euler { eta_rad } => *eta_rad,
            Attitude::Quaternion { q_ib } => euler_zyx_from_quaternion(q_ib),
            Attitude::Resolved(e) => e.eta_rad,
        }
    }

    /// The Euler angles with the sines and cosines W(η) needs.
    #[inline]
    pub fn resolve(&self) -> EulerAngles<T> {
        match self {
            Attitude::Euler { eta_rad } => EulerAngles::from_angles(eta_rad),
            Attitude::Quaternion { q_ib } => EulerAngles::from_quaternion(q_ib),
            Attitude::Resolved(e) => *e,
        }
    }
}

/// z-y-x Euler angles η = (φ, θ, ψ) (eq. 1) together with sin φ, cos φ,
/// sin θ, cos θ, the four numbers W(η) and Ẇ are made of.
///
/// Built from angles (two sin/cos pairs) or from a quaternion, where the
/// sines and cosines come from the rotation matrix itself with no further
/// trigonometric call: sin θ = −R₃₁, cos θ = √(R₃₂² + R₃₃²),
/// sin φ = R₃₂/cos θ, cos φ = R₃₃/cos θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerAngles<T: Real> {
    /// η = (φ, θ, ψ), rad.
    pub eta_rad: Vector3<T>,
    /// sin φ.
    pub sin_phi: T,
    /// cos φ.
    pub cos_phi: T,
    /// sin θ.
    pub sin_theta: T,
    /// cos θ (≥ 0, since θ ∈ [−π/2, π/2] for angles read off a rotation).
    pub cos_theta: T,
}

impl<T: Real> EulerAngles<T> {
    /// From the angles η, rad.
    #[inline]
    pub fn from_angles(eta_rad: &Vector3<T>) -> Self {
        let (sin_phi, cos_phi) = eta_rad[0].sin_cos_libm();
        let (sin_theta, cos_theta) = eta_rad[1].sin_cos_libm();
        Self {
            eta_rad: *eta_rad,
            sin_phi,
            cos_phi,
            sin_theta,
            cos_theta,
        }
    }

    /// Eq. 1 read backwards from a body-to-inertial unit quaternion: θ in
    /// [−π/2, π/2], φ and ψ in (−π, π].
    ///
    /// Only the five entries of R that the extraction needs are formed; asin's
    /// argument is clamped to [−1, 1] so rounding cannot produce NaN. At
    /// cos θ = 0 (gimbal lock) φ is whatever atan2 returns and its sine and
    /// cosine are taken from it.
    #[inline]
    pub fn from_quaternion(q_ib: &UnitQuaternion<T>) -> Self {
        let one = T::one();
        let two = T::lit(2.0);
        let (w, x, y, z) = (q_ib.w, q_ib.i, q_ib.j, q_ib.k);
        let r11 = one - two * (y * y + z * z);
        let r21 = two * (x * y + w * z);
        let r31 = two * (x * z - w * y);
        let r32 = two * (y * z + w * x);
        let r33 = one - two * (x * x + y * y);
        let s = if r31 > one {
            one
        } else if r31 < -one {
            -one
        } else {
            r31
        };
        let phi = r32.atan2_libm(r33);
        let eta_rad = Vector3::new(phi, -s.asin_libm(), r21.atan2_libm(r11));
        let cos_sq_theta = r32 * r32 + r33 * r33;
        let cos_theta = cos_sq_theta.sqrt();
        let (sin_phi, cos_phi) = if cos_theta > T::lit(1e-6) {
            // 1/cos θ as cos θ·(1/cos² θ): the root and the division run side by side.
            let inv = cos_theta * (one / cos_sq_theta);
            (r32 * inv, r33 * inv)
        } else {
            phi.sin_cos_libm()
        };
        Self {
            eta_rad,
            sin_phi,
            cos_phi,
            sin_theta: -s,
            cos_theta: if cos_theta > one { one } else { cos_theta },
        }
    }

    /// The Euler rates η̇ = W(η)·Ω (cos θ floored at `cos_theta_min` as in
    /// [`EulerAngles::rate_matrix`]), written out: with b = sφ·Ω_y + cφ·Ω_z,
    /// η̇ = (Ω_x + tθ·b, cφ·Ω_y − sφ·Ω_z, b/cθ). Returns η̇ and whether the
    /// floor was active.
    #[inline]
    pub fn euler_rates(&self, omega_b_rad_s: &Vector3<T>, cos_theta_min: T) -> (Vector3<T>, bool) {
        let (sec, guarded) = self.guarded_sec_theta(cos_theta_min);
        let (sphi, cphi) = (self.sin_phi, self.cos_phi);
        let (p, q, r) = (omega_b_rad_s[0], omega_b_rad_s[1], omega_b_rad_s[2]);
        let b = sphi * q + cphi * r;
        let rates = Vector3::new(p + self.sin_theta * sec * b, cphi * q - sphi * r, b * sec);
        (rates, guarded)
    }

    /// 1/cos θ with cos θ floored at `cos_theta_min` (the guard of Remark 5),
    /// and whether the floor was active (also for a NaN cos θ).
    #[inline(always)]
    fn guarded_sec_theta(&self, cos_theta_min: T) -> (T, bool) {
        let guarded = !(self.cos_theta >= cos_theta_min);
        let ctheta = if guarded {
            cos_theta_min
        } else {
            self.cos_theta
        };
        (T::one() / ctheta, guarded)
    }

    /// Whether every angle and trigonometric value is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.eta_rad.iter().all(|x| x.is_finite())
            && self.sin_phi.is_finite()
            && self.cos_phi.is_finite()
            && self.sin_theta.is_finite()
            && self.cos_theta.is_finite()
    }

    /// The Euler-rate matrix W(η) of η̇ = W(η)·Ω, with cos θ floored at
    /// `cos_theta_min` (> 0) to stay finite near the singularity of Remark 5.
    ///
    /// Returns W and whether the floor was active (|θ| beyond the guard).
    #[inline]
    pub fn rate_matrix(&self, cos_theta_min: T) -> (Matrix3<T>, bool) {
        let (sphi, cphi, stheta) = (self.sin_phi, self.cos_phi, self.sin_theta);
        // One division: 1/cos θ, then products.
        let (sec, guarded) = self.guarded_sec_theta(cos_theta_min);
        let ttheta = stheta * sec;
        let zero = T::zero();
        let w = Matrix3::new(
            T::one(),
            sphi * ttheta,
            cphi * ttheta,
            zero,
            cphi,
            -sphi,
            zero,
            sphi * sec,
            cphi * sec,
        );
        (w, guarded)
    }
}

/// Eq. 1 read backwards: z-y-x Euler angles (φ, θ, ψ) of a body-to-inertial
/// rotation, θ in [−π/2, π/2] (see [`EulerAngles::from_quaternion`]).
pub fn euler_zyx_from_quaternion<T: Real>(q_ib: &UnitQuaternion<T>) -> Vector3<T> {
    EulerAngles::from_quaternion(q_ib).eta_rad
}

/// Body-to-inertial unit quaternion of z-y-x Euler angles (eq. 1):
/// q = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ).
pub fn quaternion_from_euler_zyx<T: Real>(eta_rad: &Vector3<T>) -> UnitQuaternion<T> {
    // nalgebra's from_euler_angles(roll, pitch, yaw) is exactly R_z(yaw) R_y(pitch) R_x(roll).
    UnitQuaternion::from_euler_angles(eta_rad[0], eta_rad[1], eta_rad[2])
}

/// The Euler-rate matrix W(η) of η̇ = W(η)·Ω, with cos θ floored at
/// `cos_theta_min` (> 0) to stay finite near the singularity of Remark 5
/// (see [`EulerAngles::rate_matrix`]).
///
/// Returns W and whether the floor was active (|θ| beyond the guard).
pub fn euler_rate_matrix<T: Real>(eta_rad: &Vector3<T>, cos_theta_min: T) -> (Matrix3<T>, bool) {
    EulerAngles::from_angles(eta_rad).rate_matrix(cos_theta_min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quaternion_round_trip_matches_euler_angles() {
        let eta = Vector3::new(0.3_f64, -0.7, 2.5);
        let q = quaternion_from_euler_zyx(&eta);
        assert_relative_eq!(euler_zyx_from_quaternion(&q), eta, epsilon = 1e-12);
    }

    #[test]
    fn extraction_matches_rotation_matrix_of_eq1() {
        let (phi, theta, psi): (f64, f64, f64) = (0.2, 0.4, -1.1);
        let (s_f, c_f) = phi.sin_cos();
        let (s_t, c_t) = theta.sin_cos();
        let (s_p, c_p) = psi.sin_cos();
        // Eq. 1 written out.
        let r = Matrix3::new(
            c_t * c_p,
            s_f * s_t * c_p - c_f * s_p,
            c_f * s_t * c_p + s_f * s_p,
            c_t * s_p,
            s_f * s_t * s_p + c_f * c_p,
            c_f * s_t * s_p - s_f * c_p,
            -s_t,
            s_f * c_t,
            c_f * c_t,
        );
        let q = quaternion_from_euler_zyx(&Vector3::new(phi, theta, psi));
        assert_relative_eq!(q.to_rotation_matrix().into_inner(), r, epsilon = 1e-12);
    }

    #[test]
    fn w_maps_body_rates_to_euler_rates() {
        // Differentiate eta along a rotation with constant body rate numerically.
        let eta0 = Vector3::new(0.3_f64, 0.5, -0.2);
        let omega = Vector3::new(0.4, -0.3, 0.8);
        let q0 = quaternion_from_euler_zyx(&eta0);
        let h = 1e-6;
        let q1 = q0 * UnitQuaternion::from_scaled_axis(omega * h);
        let eta_dot_fd = (euler_zyx_from_quaternion(&q1) - eta0) / h;
        let (w, guarded) = euler_rate_matrix(&eta0, 1e-3);
        assert!(!guarded);
        assert_relative_eq!(w * omega, eta_dot_fd, epsilon = 1e-5);
    }

    #[test]
    fn guard_keeps_w_finite_and_flags() {
        let eta = Vector3::new(0.0_f64, core::f64::consts::FRAC_PI_2, 0.0);
        let (w, guarded) = euler_rate_matrix(&eta, 0.05);
        assert!(guarded);
        assert!(w.iter().all(|x| x.is_finite()));
        let (_, nan_guarded) = euler_rate_matrix(&Vector3::new(0.0, f64::NAN, 0.0), 0.05);
        assert!(nan_guarded);
    }

    #[test]
    fn trig_from_quaternion_matches_trig_of_the_angles() {
        for eta in [
            Vector3::new(0.3_f64, -0.7, 2.5),
            Vector3::new(-2.9, 1.2, -0.4),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let q = quaternion_from_euler_zyx(&eta);
            let e = EulerAngles::from_quaternion(&q);
            let a = EulerAngles::from_angles(&e.eta_rad);
            assert_relative_eq!(e.eta_rad, eta, epsilon = 1e-12);
            for (x, y) in [
                (e.sin_phi, a.sin_phi),
                (e.cos_phi, a.cos_phi),
                (e.sin_theta, a.sin_theta),
                (e.cos_theta, a.cos_theta),
            ] {
                assert!((x - y).abs() < 1e-15, "{x} vs {y}");
            }
        }
        // Gimbal lock: cos theta = 0 still gives a unit (sin, cos) pair for phi.
        let q =
            quaternion_from_euler_zyx(&Vector3::new(0.2_f64, core::f64::consts::FRAC_PI_2, 0.1));
        let e = EulerAngles::from_quaternion(&q);
        assert!(e.is_finite());
        assert!((e.sin_phi.powi(2) + e.cos_phi.powi(2) - 1.0).abs() < 1e-12);
        assert!(e.cos_theta.abs() < 1e-6);
    }

    #[test]
    fn written_out_rates_equal_the_matrix_product() {
        for (eta, cmin) in [
            (Vector3::new(0.3_f64, -0.7, 2.5), 0.1),
            (Vector3::new(-2.9, 1.5, -0.4), 0.2),
        ] {
            let e = EulerAngles::from_angles(&eta);
            let omega = Vector3::new(0.4, -1.3, 0.8);
            let (w, g1) = e.rate_matrix(cmin);
            let (rates, g2) = e.euler_rates(&omega, cmin);
            assert_eq!(g1, g2);
            assert_relative_eq!(rates, w * omega, epsilon = 1e-14);
        }
    }
}
