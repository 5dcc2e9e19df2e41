//! Rotor-loss detection and isolation from the disturbance observer's Δ̂.
//!
//! ## The signature of a lost rotor
//! The mixer's matrix M (4×N, [`crate::mixer`]) maps ω² to (u_T, u): column
//! j, m_j = (m_Tj, m_φj, m_θj, m_ψj), is what rotor j adds per unit of ω_j².
//! When rotor j stops while commanded ω_j², the torque it was to deliver goes
//! missing; the observer, fed the input the mixer believes it delivered,
//! attributes it to the total disturbance (eq. 26): Δ steps by about
//!
//! ```text
//! σ_j = −(m_φj, m_θj, m_ψj)·ω_j²      (the signature of rotor j, rad²/s²)
//! ```
//!
//! scaled per axis by the true-to-nominal input gain V/V^N (Assumption 1: in
//! (0, 2)), and Δ̂ = G(s)·Δ follows it with the lag of eq. 29. The collective
//! m_Tj·ω_j² it carried is lost too; the attitude observer does not see it, but
//! the reallocation that follows the isolation ([`crate::reallocation`]) puts
//! it back on the remaining rotors.
//!
//! ## The test, per controller step
//! Roll and pitch carry the isolation: their observer bandwidths are the high
//! ones, and the roll/pitch parts of the flown layouts' signatures point in
//! distinct directions (the rotors' arm angles), while the yaw part only
//! tells the two spins apart. With d = (Δ̂_φ, Δ̂_θ) and s_j = (σ_φj, σ_θj),
//! for every rotor j not already failed and carrying at least
//! `min_collective_share` of its even share of the collective (a rotor near
//! idle has too small a signature to tell from the disturbances in flight):
//!
//! - the share of rotor j's loss the estimate shows, a_j = d·s_j / |s_j|²;
//! - the alignment c_j = d·s_j / (|d|·|s_j|), the cosine of their angle.
//!
//! Rotor j is a candidate when a_j ≥ `min_loss_fraction` and c_j ≥
//! `min_alignment`. When several are (rotors at one arm angle: coaxial pairs),
//! the yaw part decides: only those whose yaw share Δ̂_ψ·σ_ψj / σ_ψj² is at
//! least `min_loss_fraction` stay, and there must be exactly one. A rotor is
//! isolated once it has been the single candidate for `persistence_s` without
//! a break; it is then latched (a rotor does not come back) and the
//! controller reallocates without it ([`crate::AttitudeController`]), exactly
//! as when it is told ([`crate::AttitudeController::set_failed_rotors`]).
//!
//! ## Why these defaults
//! - `min_alignment` = 0.95: a cone of 18.2° about each signature, less than
//!   half the 45° between neighbouring rotor arms of an octarotor (60° for a
//!   hexa, 90° for a quad), so the cones of rotors at different arm angles
//!   never overlap; a torque along no rotor's column (pure roll on a hexa-X,
//!   30° from the nearest arm) is outside all of them.
//! - `min_loss_fraction` = 0.6: the estimate must show at least 60 % of the
//!   torque the rotor was producing. After a loss Δ̂ settles at the whole
//!   signature times V/V^N (1 on the nominal vehicle); the external torques of
//!   the tuned hover and aggressive scenarios stay well below 60 % of a
//!   hover rotor's roll/pitch torque (their false-alarm tests in
//!   crates/sim/tests measure it).
//! - `persistence_s` = 0.02 s: twenty samples at 1 kHz, so one outlier (a
//!   sensor spike moves Δ̂ for a few samples) cannot isolate a rotor, and a
//!   fifth of a 100 ms detection budget.
//! - `min_collective_share` = 0.5: a rotor below half its even share of the
//!   collective is not tested.
//!
//! Everything is a few multiply-adds per rotor: no allocation, no division by
//! zero (rotors with a zero signature are skipped), never a NaN (a
//! non-finite Δ̂ or command breaks the persistence and tests no rotor).

use crate::error::SettingsError;
use crate::Real;
use nalgebra::{SMatrix, Vector3};

/// Settings of the rotor-loss detector (see the module documentation for the
/// test and the reasoning behind the defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultDetectionSettings<T: Real> {
    /// Least share a_j of rotor j's roll/pitch signature Δ̂ must show. Default 0.6.
    pub min_loss_fraction: T,
    /// Least cosine c_j between Δ̂ and the signature in roll/pitch. Default 0.95 (18.2°).
    pub min_alignment: T,
    /// How long one rotor must stay the single candidate, s. Default 0.02 s.
    pub persistence_s: T,
    /// Least ω_j², as a share of the collective u_T/N, for rotor j to be
    /// tested. Default 0.5.
    pub min_collective_share: T,
}

impl<T: Real> Default for FaultDetectionSettings<T> {
    fn default() -> Self {
        Self {
            min_loss_fraction: T::lit(0.6),
            min_alignment: T::lit(0.95),
            persistence_s: T::lit(0.02),
            min_collective_share: T::lit(0.5),
        }
    }
}

impl<T: Real> FaultDetectionSettings<T> {
    /// Checks every setting; the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let f = self.min_loss_fraction;
        if !(f.is_finite() && f > T::zero() && f <= T::lit(10.0)) {
            return Err(SettingsError::new(
                "fault_detection.min_loss_fraction",
                "must lie in (0, 10]: a share of the rotor's signature",
            ));
        }
        let c = self.min_alignment;
        if !(c.is_finite() && c > T::zero() && c < T::one()) {
            return Err(SettingsError::new(
                "fault_detection.min_alignment",
                "must lie in (0, 1): the cosine of an angle",
            ));
        }
        let p = self.persistence_s;
        if !(p.is_finite() && p >= T::zero() && p <= T::lit(10.0)) {
            return Err(SettingsError::new(
                "fault_detection.persistence_s",
                "must lie in [0, 10] s",
            ));
        }
        let s = self.min_collective_share;
        if !(s.is_finite() && s > T::zero() && s <= T::one()) {
            return Err(SettingsError::new(
                "fault_detection.min_collective_share",
                "must lie in (0, 1]",
            ));
        }
        Ok(())
    }
}

/// No candidate rotor.
const NONE: usize = usize::MAX;

/// The detector's state: the candidate rotor, how long it has been one, and
/// the rotors isolated so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultDetector<T: Real, const N: usize> {
    settings: FaultDetectionSettings<T>,
    /// The single candidate of the last step (0-based), or [`NONE`].
    candidate: usize,
    /// How long `candidate` has been the single candidate, s.
    held_s: T,
    /// Bit i: rotor i + 1 isolated (latched).
    isolated: u16,
}

impl<T: Real, const N: usize> FaultDetector<T, N> {
    /// A detector with validated `settings`, nothing isolated.
    pub fn new(settings: FaultDetectionSettings<T>) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self {
            settings,
            candidate: NONE,
            held_s: T::zero(),
            isolated: 0,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &FaultDetectionSettings<T> {
        &self.settings
    }

    /// The rotors isolated so far (bit i: rotor i + 1).
    pub fn isolated(&self) -> u16 {
        self.isolated
    }

    /// The rotor (0-based) that is the single candidate now, if any.
    pub fn candidate(&self) -> Option<usize> {
        (self.candidate != NONE).then_some(self.candidate)
    }

    /// Back to nothing isolated and no candidate.
    pub fn reset(&mut self) {
        self.candidate = NONE;
        self.held_s = T::zero();
        self.isolated = 0;
    }

    /// The signature σ_j (module documentation) of rotor `j` commanded
    /// `omega_sq_j`, rad²/s².
    pub fn signature(m: &SMatrix<T, 4, N>, j: usize, omega_sq_j: T) -> Vector3<T> {
        Vector3::new(m[(1, j)], m[(2, j)], m[(3, j)]) * (-omega_sq_j)
    }

    /// The single rotor (0-based) the estimate `delta_hat` points at, given the
    /// mixer's M, the commanded ω² that Δ̂ was built under, the rotors already
    /// known failed (bit mask) and the collective u_T: the test of the module
    /// documentation without persistence.
    pub fn single_candidate(
        &self,
        delta_hat: &Vector3<T>,
        m: &SMatrix<T, 4, N>,
        omega_sq: &[T; N],
        failed: u16,
        u_t: T,
    ) -> Option<usize> {
        let s = &self.settings;
        let finite = delta_hat.iter().all(|x| x.is_finite()) && u_t.is_finite();
        if !finite {
            return None;
        }
        let (dx, dy, dz) = (delta_hat[0], delta_hat[1], delta_hat[2]);
        let d_norm_sq = dx * dx + dy * dy;
        let floor = s.min_collective_share * u_t / T::lit(N as f64);
        let mut first = NONE;
        let mut count = 0usize;
        let mut yaw_first = NONE;
        let mut yaw_count = 0usize;
        for (j, w) in omega_sq.iter().enumerate() {
            let w = *w;
            if failed & (1 << j) != 0 || !w.is_finite() || w < floor || w <= T::zero() {
                continue;
            }
            let sig = Self::signature(m, j, w);
            let s_norm_sq = sig[0] * sig[0] + sig[1] * sig[1];
            if !(s_norm_sq > T::zero() && s_norm_sq.is_finite()) {
                continue;
            }
            let dot = dx * sig[0] + dy * sig[1];
            // a_j ≥ f  ⇔  d·s ≥ f·|s|²;  c_j ≥ c  ⇔  d·s ≥ 0 and (d·s)² ≥ c²·|d|²·|s|².
            let share_ok = dot >= s.min_loss_fraction * s_norm_sq;
            let c = s.min_alignment;
            let aligned = dot > T::zero() && dot * dot >= c * c * d_norm_sq * s_norm_sq;
            if !(share_ok && aligned) {
                continue;
            }
            if count == 0 {
                first = j;
            }
            count += 1;
            let yaw_sq = sig[2] * sig[2];
            if yaw_sq > T::zero() && dz * sig[2] >= s.min_loss_fraction * yaw_sq {
                if yaw_count == 0 {
                    yaw_first = j;
                }
                yaw_count += 1;
            }
        }
        match (count, yaw_count) {
            (1, _) => Some(first),
            (0, _) => None,
            (_, 1) => Some(yaw_first),
            _ => None,
        }
    }

    /// One step of length `h_s`: tests Δ̂ (see [`FaultDetector::single_candidate`])
    /// and returns the rotor (0-based) isolated in this step, if any (it is then
    /// in [`FaultDetector::isolated`]). A step without a single candidate, or
    /// with a non-finite `h_s`, breaks the persistence.
    pub fn update(
        &mut self,
        delta_hat: &Vector3<T>,
        m: &SMatrix<T, 4, N>,
        omega_sq: &[T; N],
        failed: u16,
        u_t: T,
        h_s: T,
    ) -> Option<usize> {
        let failed = failed | self.isolated;
        let candidate = if h_s.is_finite() && h_s >= T::zero() {
            self.single_candidate(delta_hat, m, omega_sq, failed, u_t)
        } else {
            None
        };
        let Some(j) = candidate else {
            self.candidate = NONE;
            self.held_s = T::zero();
            return None;
        };
        if j == self.candidate {
            self.held_s += h_s;
        } else {
            self.candidate = j;
            self.held_s = h_s;
        }
        if self.held_s >= self.settings.persistence_s {
            self.isolated |= 1 << j;
            self.candidate = NONE;
            self.held_s = T::zero();
            return Some(j);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mixer::{effectiveness, RotorGeometry};

    /// Hover share of each rotor of the paper's hexarotor, rad²/s² (2946.5² rad²/s²).
    const HOVER_SQ: f64 = 8.682e6;
    /// A step size that sums exactly: 20 steps make 20/1024 s.
    const H: f64 = 1.0 / 1024.0;

    fn eq9() -> SMatrix<f64, 4, 6> {
        effectiveness(&RotorGeometry::<f64, 6>::hexarotor_eq9())
    }

    fn detector() -> FaultDetector<f64, 6> {
        FaultDetector::new(FaultDetectionSettings {
            persistence_s: 20.0 * H,
            ..FaultDetectionSettings::default()
        })
        .unwrap()
    }

    /// Steps `delta_hat` until a rotor is isolated (at most `max` steps):
    /// the rotor and the number of steps.
    fn run(
        d: &mut FaultDetector<f64, 6>,
        delta_hat: Vector3<f64>,
        failed: u16,
        max: usize,
    ) -> Option<(usize, usize)> {
        let m = eq9();
        let w = [HOVER_SQ; 6];
        (1..=max).find_map(|k| {
            d.update(&delta_hat, &m, &w, failed, 6.0 * HOVER_SQ, H)
                .map(|j| (j, k))
        })
    }

    #[test]
    fn the_signature_of_each_eq9_rotor_is_its_lost_torque() {
        // α = (−30°, −90°, −150°, 150°, 90°, 30°), s = (+, −, +, −, +, −) (eq. 9):
        // losing ω² of rotor j removes (sin α_j, cos α_j, s_j)·ω² from u.
        let h3 = 3f64.sqrt() / 2.0;
        let expected = [
            [-0.5, h3, 1.0],
            [-1.0, 0.0, -1.0],
            [-0.5, -h3, 1.0],
            [0.5, -h3, -1.0],
            [1.0, 0.0, 1.0],
            [0.5, h3, -1.0],
        ];
        let m = eq9();
        for (j, e) in expected.iter().enumerate() {
            let sig = FaultDetector::<f64, 6>::signature(&m, j, 2.0);
            for axis in 0..3 {
                assert!(
                    (sig[axis] + 2.0 * e[axis]).abs() < 1e-12,
                    "rotor {} axis {axis}: {sig:?}",
                    j + 1
                );
            }
        }
    }

    #[test]
    fn a_step_of_one_rotors_loss_is_isolated_to_that_rotor_after_the_persistence() {
        let m = eq9();
        for j in 0..6 {
            // The whole loss, the loss seen through a true gain 1.65 x V^N, and
            // 70 % of it: each isolates rotor j after exactly 20 steps.
            for scale in [1.0, 1.65, 0.7] {
                let mut d = detector();
                let delta_hat = FaultDetector::<f64, 6>::signature(&m, j, HOVER_SQ) * scale;
                assert_eq!(
                    run(&mut d, delta_hat, 0, 100),
                    Some((j, 20)),
                    "rotor {}",
                    j + 1
                );
                assert_eq!(d.isolated(), 1 << j);
                // Latched: the same estimate isolates nothing more.
                assert_eq!(run(&mut d, delta_hat, 0, 100), None);
                assert_eq!(d.isolated(), 1 << j);
            }
        }
    }

    #[test]
    fn less_than_the_loss_fraction_or_a_failed_rotor_isolates_nothing() {
        let m = eq9();
        for j in 0..6 {
            let sig = FaultDetector::<f64, 6>::signature(&m, j, HOVER_SQ);
            assert_eq!(run(&mut detector(), sig * 0.59, 0, 1000), None);
            assert_eq!(run(&mut detector(), sig, 1 << j, 1000), None);
        }
    }

    #[test]
    fn a_torque_step_along_no_rotors_column_isolates_nothing() {
        // Pure pitch lies 30° from the nearest arms (±30°, ±150°) of eq. 9:
        // outside every 18.2° cone, whatever its size or sign.
        for size in [0.5, 1.0, 3.0, 10.0, -1.0, -10.0] {
            let delta_hat = Vector3::new(0.0, size * HOVER_SQ, 0.3 * HOVER_SQ);
            assert_eq!(run(&mut detector(), delta_hat, 0, 1000), None, "{size}");
        }
        // Midway between rotors 1 and 2 (α = −60°, 30° from each): the loss
        // of both at once is along neither column.
        let m = eq9();
        let s1 = FaultDetector::<f64, 6>::signature(&m, 0, HOVER_SQ);
        let s2 = FaultDetector::<f64, 6>::signature(&m, 1, HOVER_SQ);
        assert_eq!(run(&mut detector(), s1 + s2, 0, 1000), None);
    }

    #[test]
    fn one_bad_sample_neither_isolates_nor_poisons() {
        let m = eq9();
        let w = [HOVER_SQ; 6];
        let sig = FaultDetector::<f64, 6>::signature(&m, 3, HOVER_SQ);
        let mut d = detector();
        // 19 steps of the loss, one NaN sample: the persistence restarts.
        for _ in 0..19 {
            assert_eq!(d.update(&sig, &m, &w, 0, 6.0 * HOVER_SQ, H), None);
        }
        let nan = Vector3::new(f64::NAN, 0.0, 0.0);
        assert_eq!(d.update(&nan, &m, &w, 0, 6.0 * HOVER_SQ, H), None);
        assert_eq!(d.candidate(), None);
        assert_eq!(run(&mut d, sig, 0, 100), Some((3, 20)));
        // A single huge sample between quiet ones isolates nothing.
        let mut d = detector();
        for k in 0..200 {
            let x = if k == 50 {
                sig * 100.0
            } else {
                Vector3::zeros()
            };
            assert_eq!(d.update(&x, &m, &w, 0, 6.0 * HOVER_SQ, H), None);
        }
        assert_eq!(d.isolated(), 0);
    }

    #[test]
    fn a_rotor_near_idle_is_not_tested() {
        let m = eq9();
        let mut w = [HOVER_SQ; 6];
        w[2] = 0.49 * HOVER_SQ; // below half its even share of u_T = 6 x hover
        let sig = FaultDetector::<f64, 6>::signature(&m, 2, 0.49 * HOVER_SQ);
        let mut d = detector();
        for _ in 0..100 {
            assert_eq!(d.update(&sig, &m, &w, 0, 6.0 * HOVER_SQ, H), None);
        }
    }

    #[test]
    fn coaxial_rotors_are_told_apart_by_yaw() {
        // A coaxial quad: rotors 1 and 2 share arm 0°, 3 and 4 arm 180°; their
        // spins are opposite.
        let g = RotorGeometry::<f64, 4> {
            angle_rad: [0.0, 0.0, core::f64::consts::PI, core::f64::consts::PI],
            arm_ratio: [1.0; 4],
            spin: [1.0, -1.0, 1.0, -1.0],
        };
        let m = effectiveness(&g);
        let w = [HOVER_SQ; 4];
        let s2 = FaultDetector::<f64, 4>::signature(&m, 1, HOVER_SQ);
        let settings = FaultDetectionSettings {
            persistence_s: 20.0 * H,
            ..FaultDetectionSettings::default()
        };
        let d = FaultDetector::<f64, 4>::new(settings).unwrap();
        assert_eq!(d.single_candidate(&s2, &m, &w, 0, 4.0 * HOVER_SQ), Some(1));
        // Without the yaw part rotors 1 and 2 cannot be told apart.
        let rp = Vector3::new(s2[0], s2[1], 0.0);
        assert_eq!(d.single_candidate(&rp, &m, &w, 0, 4.0 * HOVER_SQ), None);
    }

    #[test]
    fn bad_settings_are_refused_naming_the_field() {
        let ok = FaultDetectionSettings::<f64>::default();
        assert_eq!(ok.validate(), Ok(()));
        let cases = [
            (
                FaultDetectionSettings {
                    min_loss_fraction: 0.0,
                    ..ok
                },
                "fault_detection.min_loss_fraction",
            ),
            (
                FaultDetectionSettings {
                    min_alignment: 1.0,
                    ..ok
                },
                "fault_detection.min_alignment",
            ),
            (
                FaultDetectionSettings {
                    min_alignment: f64::NAN,
                    ..ok
                },
                "fault_detection.min_alignment",
            ),
            (
                FaultDetectionSettings {
                    persistence_s: -1e-3,
                    ..ok
                },
                "fault_detection.persistence_s",
            ),
            (
                FaultDetectionSettings {
                    min_collective_share: 1.5,
                    ..ok
                },
                "fault_detection.min_collective_share",
            ),
        ];
        for (s, field) in cases {
            assert_eq!(s.validate().unwrap_err().field, field);
            assert_eq!(FaultDetector::<f64, 6>::new(s).unwrap_err().field, field);
        }
    }

    #[test]
    fn f32_isolates_like_f64() {
        let m = eq9().map(|x| x as f32);
        let w = [HOVER_SQ as f32; 6];
        let mut d = FaultDetector::<f32, 6>::new(FaultDetectionSettings {
            persistence_s: 20.0 / 1024.0,
            ..FaultDetectionSettings::default()
        })
        .unwrap();
        let sig = FaultDetector::<f32, 6>::signature(&m, 4, HOVER_SQ as f32);
        let k = (1..=100).find(|_| {
            d.update(&sig, &m, &w, 0, 6.0 * HOVER_SQ as f32, 1.0 / 1024.0)
                .is_some()
        });
        assert_eq!((k, d.isolated()), (Some(20), 1 << 4));
    }
}
