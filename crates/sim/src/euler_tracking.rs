//! Euler angles read off the plant's quaternion at every controller sample,
//! without a trigonometric call on most samples.
//!
//! Eq. 1 read backwards needs φ = atan2(R₃₂, R₃₃), θ = −asin(R₃₁) and
//! ψ = atan2(R₂₁, R₁₁): three calls into `libm` per sample, on the closed
//! loop's critical path. Their sines and cosines, though, come from R with
//! one square root and one division (with c = cos θ = √(R₃₂² + R₃₃²)):
//!
//! ```text
//! sin φ = R₃₂/c,  cos φ = R₃₃/c,  sin θ = −R₃₁,  sin ψ = R₂₁/c,  cos ψ = R₁₁/c,
//! ```
//!
//! with 1/c formed as c·(1/c²), so that the square root and the division run
//! side by side. Between two samples each angle moves by a small δ from its
//! previous value α₀, whose sine and cosine are kept:
//!
//! ```text
//! φ: tan δ = (R₃₂·cos φ₀ − R₃₃·sin φ₀) / (R₃₃·cos φ₀ + R₃₂·sin φ₀)   (both sides carry c),
//! ψ: tan δ = (R₂₁·cos ψ₀ − R₁₁·sin ψ₀) / (R₁₁·cos ψ₀ + R₂₁·sin ψ₀),
//! θ: sin δ = sin θ·cos θ₀ − cos θ·sin θ₀,
//! δ = atan(t) = t − t³/3 + t⁵/5 − t⁷/7 + …,   δ = asin(x) = x + x³/6 + 3x⁵/40 + 5x⁷/112 + …
//! ```
//!
//! (φ and ψ need no square root: the division by c cancels.)
//! [`EulerTracker::update`] takes that step when every |tan δ| and |sin δ| is
//! below [`EulerTracker::MAX_STEP`] (2⁻⁷, where the series' first omitted
//! terms are below 10⁻¹⁸ rad) and every cos δ > 0; otherwise, every
//! [`EulerTracker::RESYNC_STEPS`] samples, and near the pitch singularity it
//! evaluates eq. 1 exactly with `atan2`/`asin`. Each tracked step adds a few
//! units of 10⁻¹⁶ rad of rounding, so between two exact evaluations the
//! angles stay within 10⁻¹² rad of the exact extraction (2·10⁻¹⁴ rad
//! measured on a tumbling path, tested), far below any effect on the closed
//! loop. The sines and cosines handed to the controller are those of
//! [`EulerAngles::from_quaternion`], bit for bit, either way.

use hexadob_control::attitude::EulerAngles;
use hexadob_control::Real;
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// The z-y-x Euler angles of a slowly moving attitude, sample after sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTracker {
    angles: EulerAngles<f64>,
    sin_psi: f64,
    cos_psi: f64,
    /// Samples since the last exact evaluation.
    since_exact: u32,
}

/// The entries of R (eq. 1) the extraction uses, with cos θ.
struct RotationEntries {
    r11: f64,
    r21: f64,
    r32: f64,
    r33: f64,
    /// R₃₁ clamped to [−1, 1] (= −sin θ).
    r31: f64,
    /// R₃₂² + R₃₃² (= cos² θ).
    cos_sq_theta: f64,
    /// √(R₃₂² + R₃₃²) (= cos θ, before clamping to 1).
    cos_theta: f64,
}

impl RotationEntries {
    #[inline(always)]
    fn of(q_ib: &UnitQuaternion<f64>) -> Self {
        let (w, x, y, z) = (q_ib.w, q_ib.i, q_ib.j, q_ib.k);
        let r11 = 1.0 - 2.0 * (y * y + z * z);
        let r21 = 2.0 * (x * y + w * z);
        let r31 = 2.0 * (x * z - w * y);
        let r32 = 2.0 * (y * z + w * x);
        let r33 = 1.0 - 2.0 * (x * x + y * y);
        let cos_sq_theta = r32 * r32 + r33 * r33;
        Self {
            r11,
            r21,
            r32,
            r33,
            r31: r31.clamp(-1.0, 1.0),
            cos_sq_theta,
            cos_theta: cos_sq_theta.sqrt(),
        }
    }

    /// 1/cos θ as cos θ·(1/cos² θ), as [`EulerAngles::from_quaternion`] forms it.
    #[inline(always)]
    fn inv_cos_theta(&self) -> f64 {
        self.cos_theta * (1.0 / self.cos_sq_theta)
    }
}

impl EulerTracker {
    /// Samples between exact evaluations of eq. 1.
    pub const RESYNC_STEPS: u32 = 1024;
    /// Largest |tan δ| (φ, ψ) or |sin δ| (θ) of a tracked step (about 0.45°).
    pub const MAX_STEP: f64 = 1.0 / 128.0;
    /// cos θ below which the angles are always evaluated exactly.
    const MIN_COS_THETA: f64 = 1e-6;

    /// Starts at `q_ib` with the exact extraction.
    pub fn new(q_ib: &UnitQuaternion<f64>) -> Self {
        Self::exact(q_ib, &RotationEntries::of(q_ib))
    }

    /// The angles of the last attitude, with their sines and cosines.
    #[inline]
    pub fn angles(&self) -> &EulerAngles<f64> {
        &self.angles
    }

    /// Samples since the angles were last evaluated exactly (0 right after).
    pub fn samples_since_exact(&self) -> u32 {
        self.since_exact
    }

    /// Moves to the attitude `q_ib` and returns its angles (see the module
    /// documentation for when the step is tracked and when exact).
    #[inline(always)]
    pub fn update(&mut self, q_ib: &UnitQuaternion<f64>) -> &EulerAngles<f64> {
        let r = RotationEntries::of(q_ib);
        self.since_exact += 1;
        let tracked = self.since_exact < Self::RESYNC_STEPS
            && r.cos_theta > Self::MIN_COS_THETA
            && self.track(&r);
        if !tracked {
            *self = Self::exact(q_ib, &r);
        }
        &self.angles
    }

    /// The tracked step; false (and nothing changed) when a step is too large.
    #[inline(always)]
    fn track(&mut self, r: &RotationEntries) -> bool {
        let a = &self.angles;
        let (s_psi0, c_psi0) = (self.sin_psi, self.cos_psi);
        // φ and ψ: c·sin δ and c·cos δ straight from R (no square root on the way).
        let num_phi = r.r32 * a.cos_phi - r.r33 * a.sin_phi;
        let den_phi = r.r33 * a.cos_phi + r.r32 * a.sin_phi;
        let num_psi = r.r21 * c_psi0 - r.r11 * s_psi0;
        let den_psi = r.r11 * c_psi0 + r.r21 * s_psi0;
        let t_phi = num_phi / den_phi;
        let t_psi = num_psi / den_psi;
        // θ: sin δ and cos δ from the new sin θ and cos θ.
        let s_theta = -r.r31;
        let c_theta = if r.cos_theta > 1.0 { 1.0 } else { r.cos_theta };
        let x_theta = s_theta * a.cos_theta - c_theta * a.sin_theta;
        let y_theta = c_theta * a.cos_theta + s_theta * a.sin_theta;
        // One branch for all six tests (false for NaN).
        let small = (t_phi.abs() < Self::MAX_STEP)
            & (x_theta.abs() < Self::MAX_STEP)
            & (t_psi.abs() < Self::MAX_STEP)
            & (den_phi > 0.0)
            & (y_theta > 0.0)
            & (den_psi > 0.0);
        if !small {
            return false;
        }
        let eta = &a.eta_rad;
        let eta_rad = Vector3::new(
            wrap_pi(eta[0] + small_atan(t_phi)),
            eta[1] + small_asin(x_theta),
            wrap_pi(eta[2] + small_atan(t_psi)),
        );
        let inv = r.inv_cos_theta();
        self.angles = EulerAngles {
            eta_rad,
            sin_phi: r.r32 * inv,
            cos_phi: r.r33 * inv,
            sin_theta: s_theta,
            cos_theta: c_theta,
        };
        self.sin_psi = r.r21 * inv;
        self.cos_psi = r.r11 * inv;
        true
    }

    /// Eq. 1 read backwards with `atan2`/`asin`:
    /// [`EulerAngles::from_quaternion`], and sin ψ, cos ψ.
    #[cold]
    fn exact(q_ib: &UnitQuaternion<f64>, r: &RotationEntries) -> Self {
        let angles = EulerAngles::from_quaternion(q_ib);
        let (sin_psi, cos_psi) = if r.cos_theta > Self::MIN_COS_THETA {
            let inv = r.inv_cos_theta();
            (r.r21 * inv, r.r11 * inv)
        } else {
            angles.eta_rad[2].sin_cos_libm()
        };
        Self {
            angles,
            sin_psi,
            cos_psi,
            since_exact: 0,
        }
    }
}

/// atan(t) for |t| < 2⁻⁷ by its series to t⁷, evaluated as
/// t + t³·((−1/3 + t²/5) − t⁴/7).
#[inline(always)]
fn small_atan(t: f64) -> f64 {
    let t2 = t * t;
    let t4 = t2 * t2;
    t + (t * t2) * ((-1.0 / 3.0 + t2 * (1.0 / 5.0)) - t4 * (1.0 / 7.0))
}

/// asin(x) for |x| < 2⁻⁷ by its series to x⁷, evaluated as
/// x + x³·((1/6 + 3x²/40) + 5x⁴/112) so that x⁴ is formed alongside.
#[inline(always)]
fn small_asin(x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    x + (x * x2) * ((1.0 / 6.0 + x2 * (3.0 / 40.0)) + x4 * (5.0 / 112.0))
}

/// α wrapped to (−π, π] after a step of less than π.
#[inline(always)]
fn wrap_pi(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// a − b wrapped to (−π, π].
    fn angle_diff(a: f64, b: f64) -> f64 {
        wrap_pi(a - b)
    }

    /// A tumbling attitude sampled at 1 kHz: rates of a few rad/s about an
    /// axis that wanders, through ψ = ±π and φ = ±π.
    fn tumbling(n: usize) -> Vec<UnitQuaternion<f64>> {
        let mut q = UnitQuaternion::from_euler_angles(3.0, 0.4, -3.1);
        let h = 1e-3;
        (0..n)
            .map(|k| {
                let t = k as f64 * h;
                let omega = Vector3::new(
                    3.0 * (0.7 * t).sin() + 1.0,
                    1.5 * (1.3 * t).cos(),
                    -4.0 + 2.0 * (0.3 * t).sin(),
                );
                q = UnitQuaternion::from_scaled_axis(omega * h) * q;
                q
            })
            .collect()
    }

    #[test]
    fn tracked_angles_stay_within_1e_12_rad_of_eq_1_and_resync_exactly() {
        let path = tumbling(5000);
        let mut tracker = EulerTracker::new(&path[0]);
        let (mut worst, mut tracked) = (0.0_f64, 0);
        let (mut wrapped_phi, mut wrapped_psi) = (false, false);
        let mut previous = *tracker.angles();
        for q in &path[1..] {
            let got = *tracker.update(q);
            let exact = EulerAngles::from_quaternion(q);
            for i in 0..3 {
                worst = worst.max(angle_diff(got.eta_rad[i], exact.eta_rad[i]).abs());
                assert!(got.eta_rad[i] > -PI && got.eta_rad[i] <= PI);
            }
            // The sines and cosines are R's own, bit for bit.
            assert_eq!(got.sin_phi, exact.sin_phi);
            assert_eq!(got.cos_phi, exact.cos_phi);
            assert_eq!(got.sin_theta, exact.sin_theta);
            assert_eq!(got.cos_theta, exact.cos_theta);
            if tracker.samples_since_exact() == 0 {
                assert_eq!(got, exact);
            } else {
                tracked += 1;
            }
            wrapped_phi |= (got.eta_rad[0] - previous.eta_rad[0]).abs() > PI;
            wrapped_psi |= (got.eta_rad[2] - previous.eta_rad[2]).abs() > PI;
            previous = got;
        }
        assert!(worst < 1e-12, "worst deviation {worst:e} rad");
        // Most samples were tracked (the others: four resynchronisations and
        // the fast passes near gimbal lock).
        assert!(tracked > 4500, "{tracked} of 4999 samples tracked");
        assert!(wrapped_phi && wrapped_psi, "the path crosses ±π in φ and ψ");
    }

    #[test]
    fn a_large_step_is_evaluated_exactly() {
        let q0 = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let mut tracker = EulerTracker::new(&q0);
        let small = UnitQuaternion::from_euler_angles(0.1005, 0.2, 0.3);
        tracker.update(&small);
        assert_eq!(tracker.samples_since_exact(), 1);
        // 1° in yaw: sin δ = 0.017 > 2⁻⁷.
        let jump = UnitQuaternion::from_euler_angles(0.1005, 0.2, 0.3 + 1f64.to_radians());
        let got = *tracker.update(&jump);
        assert_eq!(tracker.samples_since_exact(), 0);
        assert_eq!(got, EulerAngles::from_quaternion(&jump));
    }

    #[test]
    fn near_the_pitch_singularity_the_angles_are_exact() {
        let q0 = UnitQuaternion::from_euler_angles(0.2, PI / 2.0 - 1e-3, 0.1);
        let mut tracker = EulerTracker::new(&q0);
        let q1 = UnitQuaternion::from_euler_angles(0.2, PI / 2.0 - 1e-9, 0.1);
        let got = *tracker.update(&q1);
        assert!(got.cos_theta < 1e-6);
        assert_eq!(tracker.samples_since_exact(), 0);
        assert_eq!(got, EulerAngles::from_quaternion(&q1));
    }

    #[test]
    fn small_series_match_libm_to_rounding() {
        for i in 0..=1000 {
            let x = (i as f64 / 1000.0 - 0.5) * 2.0 * EulerTracker::MAX_STEP;
            let asin = x.asin_libm();
            assert!((small_asin(x) - asin).abs() <= 2.0 * f64::EPSILON * asin.abs());
            let atan = x.atan2_libm(1.0);
            assert!((small_atan(x) - atan).abs() <= 2.0 * f64::EPSILON * atan.abs());
        }
    }
}
