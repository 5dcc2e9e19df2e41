//! Quaternion operations the rivals' attitude loops are written in.
//!
//! Quaternions are q = (w, x, y, z) with the Hamilton product, body-to-inertial
//! (`q_ib` maps body coordinates to inertial ones), as nalgebra's and as PX4's
//! `matrix::Quaternion` and Paparazzi's "NED to body" quaternions are. The
//! attitude error from q to a setpoint q_d is q_e = q⁻¹ ⊗ q_d, a rotation
//! expressed in the body frame.

use crate::Real;
use nalgebra::{Quaternion, Vector3};

/// The body z-axis in inertial coordinates: the third column of R(q)
/// (PX4's `dcm_z`): (2(wy + xz), 2(yz − wx), w² − x² − y² + z²).
#[inline]
pub fn dcm_z<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    let two = T::lit(2.0);
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    Vector3::new(
        two * (w * y + x * z),
        two * (y * z - w * x),
        w * w - x * x - y * y + z * z,
    )
}

/// The shortest rotation taking direction `src` onto `dst` (PX4's
/// `Quaternion(src, dst)` constructor with its ε = 10⁻⁵): the half-way
/// quaternion (src·dst + |src||dst|, src × dst) normalised; for opposite
/// vectors (|src × dst| < ε and src·dst < 0) a 180° turn about
/// src × e, e the coordinate axis least aligned with src.
pub fn from_two_vectors<T: Real>(src: &Vector3<T>, dst: &Vector3<T>) -> Quaternion<T> {
    let eps = T::lit(1e-5);
    let mut cr = src.cross(dst);
    let dot = src.dot(dst);
    let w;
    if cr.norm() < eps && dot < T::zero() {
        let a = src.abs();
        let e = if a[0] < a[1] {
            if a[0] < a[2] {
                Vector3::x()
            } else {
                Vector3::z()
            }
        } else if a[1] < a[2] {
            Vector3::y()
        } else {
            Vector3::z()
        };
        w = T::zero();
        cr = src.cross(&e);
    } else {
        w = dot + (src.norm_squared() * dst.norm_squared()).sqrt();
    }
    let q = Quaternion::new(w, cr[0], cr[1], cr[2]);
    normalized(&q)
}

/// q/|q| (PX4's `normalize`; the zero quaternion stays zero rather than NaN).
#[inline]
pub fn normalized<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    let n = q.norm();
    if n > T::zero() {
        q / n
    } else {
        *q
    }
}

/// PX4's `canonical()`: q or −q, whichever has its first component that is
/// not within 10⁻⁶ of zero positive (the representative of the rotation with
/// angle in [0, π]).
#[inline]
pub fn canonical<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    let tol = T::lit(1e-6);
    for c in [q.w, q.i, q.j, q.k] {
        if c.abs() > tol {
            return if c < T::zero() { -q } else { *q };
        }
    }
    *q
}

/// Paparazzi's `float_quat_wrap_shortest`: q or −q with w ≥ 0.
#[inline]
pub fn wrap_shortest<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    if q.w < T::zero() {
        -q
    } else {
        *q
    }
}

/// The conjugate: the inverse of a unit quaternion.
#[inline]
pub fn inverse<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    q.conjugate()
}

/// The inertial z-axis in body coordinates, R(q)ᵀ·e_z (PX4's
/// `q.inversed().dcm_z()`): the body-frame direction of a world yaw rate.
#[inline]
pub fn world_z_in_body<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    dcm_z(&inverse(q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn dcm_z_is_third_column_of_rotation() {
        let q = UnitQuaternion::from_euler_angles(0.3_f64, -0.4, 1.2);
        let r = q.to_rotation_matrix();
        assert!((dcm_z(q.quaternion()) - r.matrix().column(2)).norm() < 1e-15);
        assert!((world_z_in_body(q.quaternion()) - r.matrix().row(2).transpose()).norm() < 1e-15);
    }

    #[test]
    fn two_vector_rotation_maps_src_onto_dst() {
        let src = Vector3::new(0.1_f64, -0.3, 0.9).normalize();
        let dst = Vector3::new(-0.5_f64, 0.2, 0.7).normalize();
        let q = UnitQuaternion::from_quaternion(from_two_vectors(&src, &dst));
        assert!((q * src - dst).norm() < 1e-14);
        // The shortest arc: its axis is perpendicular to both.
        assert!(q.axis().unwrap().dot(&src).abs() < 1e-14);
        // Opposite vectors: a half turn that still maps src to -src.
        let q = UnitQuaternion::from_quaternion(from_two_vectors(&src, &(-src)));
        assert!((q * src + src).norm() < 1e-12);
    }

    #[test]
    fn canonical_has_non_negative_first_significant_component() {
        let q = Quaternion::new(-0.5_f64, 0.5, -0.5, 0.5);
        assert_eq!(canonical(&q), -q);
        let q = Quaternion::new(1e-7_f64, -0.6, 0.8, 0.0);
        assert_eq!(canonical(&q), -q);
        assert_eq!(
            wrap_shortest(&Quaternion::new(-1.0_f64, 0.0, 0.0, 0.0)).w,
            1.0
        );
    }
}
