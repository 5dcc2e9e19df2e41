//! Control allocation: airframe geometry → effectiveness matrix → rotor speeds.
//!
//! ## Effectiveness (eqs. 8–10)
//! The inputs are in rotor-speed-squared units: u_T = Σ ω_i² (eq. 8) and
//! u = (u_φ, u_θ, u_ψ) of eq. 10, so that J⁻¹τ = V·u (eq. 11). For a rotor
//! at angle α_i from the body x-axis, with arm ρ_i·d and spin s_i = ±1,
//!
//! ```text
//! [u_T; u_φ; u_θ; u_ψ] = M·ω²,  M_{·,i} = [1; ρ_i·sin α_i; ρ_i·cos α_i; s_i]   (4×N)
//! ```
//!
//! The hexarotor of eq. 9 ([`RotorGeometry::hexarotor_eq9`]) has α = (−30°,
//! −90°, −150°, 150°, 90°, 30°), ρ = 1 and s = (+, −, +, −, +, −), which
//! reproduces eq. 10 row by row: rotors 2 and 5 on the y-axis carry the full
//! arm in roll and none in pitch; rotors 1, 3, 4, 6 have d/2 in roll and
//! d·√3/2 in pitch. [`effectiveness`] is a pure function of the geometry.
//!
//! ## Any number of rotors
//! The mixer is generic over the rotor count N (a const parameter, 4 ≤ N ≤
//! [`MAX_ROTORS`], checked when the program is compiled; the default is the
//! paper's [`ROTORS`] = 6) and takes its matrix M either from a
//! [`RotorGeometry`] ([`Mixer::new`]) or directly ([`Mixer::from_effectiveness`]):
//! a simulator or a flight stack computes M from the airframe's 6×N
//! effectiveness (thrust and moments per rotor), normalising the moment rows
//! by the nominal d·b, d·b, k of eq. 11 so that J⁻¹τ = V·u still holds, and
//! the collective row by b so that u_T stays Σ ω² for rotors pushing up with
//! the nominal b. M must have full rank in thrust, roll, pitch and yaw, tested
//! on its singular values ([`rank_test`]).
//!
//! ## Allocation
//! What follows is the default method, `pseudo-inverse`; the others of
//! [`crate::allocation`] share its matrices and its handling of failures.
//! The minimum-norm solution of M·ω² = v is ω² = M⁺·v with M⁺ = Mᵀ(MMᵀ)⁻¹. It
//! is written as ω² = t + c·n, where t = M⁺·[0; u] carries the torques,
//! n = M⁺·e_T is the collective direction (1/6 on every rotor for the
//! hexarotor) and c = u_T.
//!
//! ## Saturation: torques first, thrust gives way
//! Each ω_i² must lie in [ω_min², ω_max²]. As PX4's allocator and ArduPilot's
//! motor mixers do, attitude authority has priority over collective thrust:
//! 1. If the torques t fit inside the limits for some collective c, the
//!    collective is moved to the nearest such c (`thrust_limited`); the torques
//!    are delivered exactly.
//! 2. If they do not, yaw (the weakest and least critical axis) is reduced
//!    first, by the largest factor α ∈ [0, 1] that fits (`yaw_limited`).
//! 3. If roll and pitch alone do not fit, they are scaled down together,
//!    keeping their direction, and yaw is dropped (`roll_pitch_limited`).
//!
//! The feasibility of a torque vector t is linear in the scale: c exists iff
//! maxᵢ (ω_min² − tᵢ)/nᵢ ≤ minⱼ (ω_max² − tⱼ)/nⱼ, i.e. one linear inequality
//! per rotor pair, so every scale factor above is found in closed form from
//! the N² pairs (36 for six rotors), without iteration. The rotors whose plain pseudo-inverse demand
//! fell outside the limits are reported as a bit mask.
//!
//! ## Failed rotors
//! Told that the rotors of a bit mask have failed ([`Mixer::set_failed_rotors`]),
//! the mixer allocates on the reduced matrix M_r of [`crate::reallocation`]:
//! the torques t through its pseudo-inverse over the axes M_r still reaches
//! (yaw dropped first, [`ReachableAxes`]), and the collective along a direction
//! n that loads every remaining rotor positively, as the saturation logic above
//! needs. A torque-free n may not exist: with hexa-X rotor 1 stopped, zero
//! roll, pitch and yaw force its opposite rotor 2 to zero thrust (its share in
//! M_r⁺·e_T is 0), which the rotor range [ω_min², ω_max²] does not allow. So n
//! is the least-squares collective of M_r on thrust, roll and pitch only
//! (M_S⁺·e_T, S = those rows; thrust alone if they are not reachable), each
//! share at least [`MIN_COLLECTIVE_SHARE`] of the largest, and the torque r
//! that n carries per unit collective (M_r·n − e_T; for hexa-X rotor 1 out
//! r = (0, 0, ⅓): yaw) is taken off the torque request, u − c·r with c the
//! requested collective, before the torques are allocated. The saturation
//! logic then clips on the remaining rotors, with one change of priority: yaw
//! gives way before the collective (a hovering vehicle that loses altitude to
//! hold its heading is worse off than one that turns slowly), so while roll and
//! pitch fit at the requested collective, the yaw torques are scaled by the
//! largest α ∈ [0, 1] that fits there; only beyond it does the collective give
//! way as above. At hover it is the yaw compensation that gives way, by the
//! factor that keeps rotor 2 at ω_min, and yaw drifts with the residual
//! (3·ω_min² in u_ψ for that case). A failed rotor is commanded 0.

use crate::allocation::AllocationMethod;
use crate::error::SettingsError;
use crate::reallocation::{collective_direction, reduced_allocation, ReachableAxes};
use crate::Real;
use nalgebra::{Matrix4, SMatrix, SymmetricEigen, Vector3, Vector4};

/// Number of rotors of the paper's hexarotor (eq. 9): the default rotor count N.
pub const ROTORS: usize = 6;

/// The most rotors a mixer may have (PX4 allows 12 too); the rotor bit masks are `u16`.
pub const MAX_ROTORS: usize = 12;

/// The fewest rotors a mixer may have: four independent inputs need four rotors.
pub const MIN_ROTORS: usize = 4;

/// Singular values of M below this fraction of the largest count as zero in
/// [`rank_test`] (a rank-deficient M, to rounding).
pub const RANK_TOLERANCE: f64 = 1e-6;

/// The largest condition number σ_max/σ_min of M (rows scaled to unit norm,
/// see [`rank_test`]) a mixer accepts: beyond it the
/// pseudo-inverse amplifies a small torque request into rotor speeds a
/// thousand times larger than a well-conditioned airframe needs (the
/// near-singular inversion of a hexarotor with a pair of rotors stopped, which
/// gave PX4 ~50x roll gains, has a condition number in the hundreds to
/// thousands). The paper's hexarotor has 1.
pub const MAX_CONDITION_NUMBER: f64 = 1e3;

/// The least share of the collective a remaining rotor gets after a failure,
/// as a fraction of the largest share (see the module documentation): a
/// least-squares share below it (or negative) is raised to it, and the torque
/// this adds is compensated like the rest of the collective's.
pub const MIN_COLLECTIVE_SHARE: f64 = 1e-3;

/// Rotor layout: angle of each arm from the body x-axis, arm length as a
/// fraction of d, and spin direction (the sign of its yaw contribution).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorGeometry<T: Real, const N: usize = ROTORS> {
    /// α_i, rad.
    pub angle_rad: [T; N],
    /// ρ_i: arm length of rotor i over d (1 for a regular hexarotor).
    pub arm_ratio: [T; N],
    /// s_i: +1 or −1, sign of the reaction torque Q_i in the yaw row of eq. 9.
    pub spin: [T; N],
}

impl<T: Real> RotorGeometry<T, ROTORS> {
    /// The layout of eq. 9 / eq. 10.
    pub fn hexarotor_eq9() -> Self {
        let deg = |x: f64| T::lit(x.to_radians());
        Self {
            angle_rad: [
                deg(-30.0),
                deg(-90.0),
                deg(-150.0),
                deg(150.0),
                deg(90.0),
                deg(30.0),
            ],
            arm_ratio: [T::one(); ROTORS],
            spin: [
                T::one(),
                -T::one(),
                T::one(),
                -T::one(),
                T::one(),
                -T::one(),
            ],
        }
    }
}

/// Eqs. 8 and 10: the effectiveness matrix M (4×N) mapping ω² to (u_T, u_φ, u_θ, u_ψ).
pub fn effectiveness<T: Real, const N: usize>(geometry: &RotorGeometry<T, N>) -> SMatrix<T, 4, N> {
    let mut m = SMatrix::<T, 4, N>::zeros();
    for i in 0..N {
        let (s, c) = geometry.angle_rad[i].sin_cos();
        m[(0, i)] = T::one();
        m[(1, i)] = geometry.arm_ratio[i] * s;
        m[(2, i)] = geometry.arm_ratio[i] * c;
        m[(3, i)] = geometry.spin[i];
    }
    m
}

/// The rank and conditioning of an effectiveness matrix M (4×N), from the
/// singular values σ₁ ≥ … ≥ σ₄ of M with its rows scaled to unit norm (the
/// square roots of the eigenvalues of D·M·Mᵀ·D, D = diag(1/‖row_i‖)): how
/// independent thrust, roll, pitch and yaw are, whatever their units. The
/// paper's hexarotor, whose rows are orthogonal, has σ = (1, 1, 1, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankTest<T: Real> {
    /// The number of σ_i above [`RANK_TOLERANCE`]·σ₁ (4: thrust, roll, pitch
    /// and yaw are independent).
    pub rank: usize,
    /// σ₁/σ₄ (+∞ when σ₄ = 0, NaN when M is not finite).
    pub condition_number: T,
}

impl<T: Real> RankTest<T> {
    /// Whether M is usable by a mixer: rank 4 and a condition number at most
    /// [`MAX_CONDITION_NUMBER`].
    pub fn is_full(&self) -> bool {
        self.rank == 4 && self.condition_number <= T::lit(MAX_CONDITION_NUMBER)
    }
}

/// The rank test of M: singular values from the symmetric eigenproblem of
/// M·Mᵀ (4×4, at most 64 sweeps; a matrix whose eigenvalues do not converge
/// reports rank 0 and a NaN condition number).
pub fn rank_test<T: Real, const N: usize>(m: &SMatrix<T, 4, N>) -> RankTest<T> {
    let fail = RankTest {
        rank: 0,
        condition_number: T::zero() / T::zero(),
    };
    if !m.iter().all(|x| x.is_finite()) {
        return fail;
    }
    // Rows scaled to unit norm: the test is of the axes' independence, not of
    // their units (a zero row is an axis the rotors cannot reach at all).
    let mut scaled = *m;
    for r in 0..4 {
        let norm = m.row(r).norm();
        if norm > T::zero() {
            scaled.row_mut(r).unscale_mut(norm);
        }
    }
    let mmt: Matrix4<T> = scaled * scaled.transpose();
    let Some(eig) = SymmetricEigen::try_new(mmt, T::default_epsilon(), 64) else {
        return fail;
    };
    let (mut top, mut bottom) = (T::zero(), T::max_value().unwrap_or_else(T::one));
    for l in eig.eigenvalues.iter() {
        let sigma = if *l > T::zero() { l.sqrt() } else { T::zero() };
        if sigma > top {
            top = sigma;
        }
        if sigma < bottom {
            bottom = sigma;
        }
    }
    let rank = eig
        .eigenvalues
        .iter()
        .filter(|l| {
            let sigma = if **l > T::zero() { l.sqrt() } else { T::zero() };
            top > T::zero() && sigma > T::lit(RANK_TOLERANCE) * top
        })
        .count();
    RankTest {
        rank,
        condition_number: top / bottom,
    }
}

/// Rotor speed limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MixerLimits<T: Real> {
    /// ω_min, rad/s (≥ 0).
    pub speed_min_rad_s: T,
    /// ω_max, rad/s (> ω_min).
    pub speed_max_rad_s: T,
}

impl<T: Real> MixerLimits<T> {
    /// Checks 0 ≤ ω_min < ω_max, both finite, and that the scalar type holds
    /// the mixer's numbers: ω_max² a normal number (a subnormal square would
    /// round the rotor range by more than its relative precision) and
    /// 2·6·ω_max², the collective cap, finite.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if !(self.speed_min_rad_s.is_finite() && self.speed_min_rad_s >= T::zero()) {
            return Err(SettingsError::new(
                "mixer.speed_min_rad_s",
                "must be finite and non-negative",
            ));
        }
        if !(self.speed_max_rad_s.is_finite() && self.speed_max_rad_s > self.speed_min_rad_s) {
            return Err(SettingsError::new(
                "mixer.speed_max_rad_s",
                "must be finite and greater than speed_min_rad_s",
            ));
        }
        let hi = self.speed_max_rad_s * self.speed_max_rad_s;
        if !(hi >= T::min_positive_normal()) {
            return Err(SettingsError::new(
                "mixer.speed_max_rad_s",
                "is too small for the scalar type: its square must be a normal number \
                 (at least 1.09e-19 rad/s in f32, 1.50e-154 rad/s in f64)",
            ));
        }
        if !(T::lit(COLLECTIVE_CAP) * hi).is_finite() {
            return Err(SettingsError::new(
                "mixer.speed_max_rad_s",
                "is too large for the scalar type: 12·ω_max² must be finite \
                 (at most 5.32e18 rad/s in f32, 3.87e153 rad/s in f64)",
            ));
        }
        Ok(())
    }
}

/// Requested collectives are clipped to ±this times ω_max² (twice the most the
/// six rotors of eq. 9 give); with N rotors, 2·N·max_i M_0i.
const COLLECTIVE_CAP: f64 = 2.0 * ROTORS as f64;

/// The outcome of one allocation. Never an error: limits are enforced and reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation<T: Real, const N: usize = ROTORS> {
    /// Commanded ω_i², rad²/s², inside [ω_min², ω_max²].
    pub omega_sq: [T; N],
    /// u_T that these rotor speeds produce (eq. 8).
    pub u_t: T,
    /// u that these rotor speeds produce (eq. 10): the input that reaches the vehicle.
    pub u: Vector3<T>,
    /// Bit i set: rotor i+1's unconstrained demand lay outside its limits.
    pub saturated_rotors: u16,
    /// The collective was moved away from the requested u_T.
    pub thrust_limited: bool,
    /// The yaw input was reduced.
    pub yaw_limited: bool,
    /// Roll and pitch inputs were scaled down.
    pub roll_pitch_limited: bool,
}

/// Minimum-norm allocation with torque-priority desaturation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixer<T: Real, const N: usize = ROTORS> {
    pub(crate) m: SMatrix<T, 4, N>,
    /// M⁺ (N×4).
    m_pinv: SMatrix<T, N, 4>,
    limits: MixerLimits<T>,
    pub(crate) omega_sq_min: T,
    pub(crate) omega_sq_max: T,
    /// Requested collectives are clipped to ±this (2·N·max_i M_0i·ω_max², twice
    /// the most the rotors give) before allocating, so no product in it can overflow.
    pub(crate) u_t_cap: T,
    /// The largest |u_i| the rotors produce on each axis (see [`Mixer::authority`]).
    pub(crate) authority: Vector3<T>,
    /// Bit i: rotor i+1 has failed ([`Mixer::set_failed_rotors`]); 0 when intact.
    pub(crate) failed: u16,
    /// The pseudo-inverse used for the torques: M⁺, or that of M_r over its
    /// reachable axes after a failure.
    pub(crate) torque_pinv: SMatrix<T, N, 4>,
    /// The collective direction n: M⁺·e_T, or the one of the module
    /// documentation after a failure (0 on failed rotors).
    pub(crate) collective: [T; N],
    /// The torque n carries per unit collective (zero when intact).
    pub(crate) collective_torque: Vector3<T>,
    /// The axes the torques are allocated on.
    pub(crate) axes: ReachableAxes,
    /// The algorithm of [`Mixer::allocate`] ([`Mixer::set_allocation`]).
    method: AllocationMethod<T>,
}

impl<T: Real, const N: usize> Mixer<T, N> {
    /// Refuses, when the program is compiled, a rotor count outside
    /// [`MIN_ROTORS`]..=[`MAX_ROTORS`].
    const ROTOR_COUNT: () = assert!(
        N >= MIN_ROTORS && N <= MAX_ROTORS,
        "a mixer has 4 to 12 rotors (MIN_ROTORS..=MAX_ROTORS)"
    );

    /// Builds the mixer from a geometry and limits. Fails if the layout cannot
    /// produce all four of (u_T, u_φ, u_θ, u_ψ) independently, or if the
    /// collective direction does not load every rotor positively.
    pub fn new(
        geometry: &RotorGeometry<T, N>,
        limits: MixerLimits<T>,
    ) -> Result<Self, SettingsError> {
        limits.validate()?;
        for i in 0..N {
            if !(geometry.angle_rad[i].is_finite()
                && geometry.arm_ratio[i].is_finite()
                && geometry.arm_ratio[i] > T::zero())
            {
                return Err(SettingsError::at(
                    "mixer.geometry",
                    i,
                    "needs a finite angle and a positive, finite arm ratio",
                ));
            }
            if !(geometry.spin[i] == T::one() || geometry.spin[i] == -T::one()) {
                return Err(SettingsError::at(
                    "mixer.geometry.spin",
                    i,
                    "must be +1 or -1",
                ));
            }
        }
        Self::from_effectiveness(effectiveness(geometry), limits)
    }

    /// Builds the mixer from its matrix M (4×N, rows u_T, u_φ, u_θ, u_ψ of
    /// eqs. 8 and 10 per ω_i²) and limits. Fails if M is not finite, if its
    /// rank in thrust, roll, pitch and yaw is below 4 or its condition number
    /// above [`MAX_CONDITION_NUMBER`] ([`rank_test`] gives both numbers), or
    /// if the collective direction does not load every rotor positively.
    pub fn from_effectiveness(
        m: SMatrix<T, 4, N>,
        limits: MixerLimits<T>,
    ) -> Result<Self, SettingsError> {
        let () = Self::ROTOR_COUNT;
        limits.validate()?;
        for (i, x) in m.iter().enumerate() {
            if !x.is_finite() {
                return Err(SettingsError::at(
                    "mixer.effectiveness",
                    i,
                    "must be finite (column-major index)",
                ));
            }
        }
        let mmt: Matrix4<T> = m * m.transpose();
        let inv = mmt.try_inverse().ok_or(SettingsError::new(
            "mixer.geometry",
            "cannot produce thrust, roll, pitch and yaw independently (M has rank < 4)",
        ))?;
        let m_pinv = m.transpose() * inv;
        // A singular M M^T may still invert in floating point; check M M+ = I.
        let residual = (m * m_pinv - Matrix4::identity()).abs().max();
        if !(residual < T::lit(1e-4)) {
            return Err(SettingsError::new(
                "mixer.geometry",
                "cannot produce thrust, roll, pitch and yaw independently (M has rank < 4)",
            ));
        }
        if !rank_test(&m).is_full() {
            return Err(SettingsError::new(
                "mixer.geometry",
                "is too close to losing thrust, roll, pitch or yaw: the condition number of M \
                 exceeds 1000 (MAX_CONDITION_NUMBER)",
            ));
        }
        for i in 0..N {
            if !(m_pinv[(i, 0)] > T::zero()) {
                return Err(SettingsError::at(
                    "mixer.geometry",
                    i,
                    "collective thrust must load every rotor positively",
                ));
            }
        }
        let lo = limits.speed_min_rad_s * limits.speed_min_rad_s;
        let hi = limits.speed_max_rad_s * limits.speed_max_rad_s;
        let mut authority = Vector3::zeros();
        for axis in 0..3 {
            let (mut most, mut least) = (T::zero(), T::zero());
            for i in 0..N {
                let (a, b) = (m[(axis + 1, i)] * lo, m[(axis + 1, i)] * hi);
                most += if a > b { a } else { b };
                least += if a < b { a } else { b };
            }
            authority[axis] = if most > -least { most } else { -least };
        }
        if !authority.iter().all(|a| a.is_finite()) {
            return Err(SettingsError::new(
                "mixer.geometry",
                "the torque authority (arm ratios times ω_max², eq. 10) overflows the scalar type",
            ));
        }
        // 2·N·max_i |M_0i| (12 for eq. 9: six rotors, a row of ones).
        let mut row_max = T::zero();
        for i in 0..N {
            let x = m[(0, i)].abs();
            if x > row_max {
                row_max = x;
            }
        }
        // Exactly 12·ω_max² for eq. 9 (the product with 1 is exact).
        let u_t_cap = T::lit(2.0 * N as f64) * row_max * hi;
        if !u_t_cap.is_finite() {
            return Err(SettingsError::new(
                "mixer.speed_max_rad_s",
                "is too large for the scalar type: 2·N·ω_max² (times the largest collective \
                 coefficient) must be finite",
            ));
        }
        let mut collective = [T::zero(); N];
        for (i, c) in collective.iter_mut().enumerate() {
            *c = m_pinv[(i, 0)];
        }
        Ok(Self {
            m,
            m_pinv,
            limits,
            omega_sq_min: lo,
            omega_sq_max: hi,
            u_t_cap,
            authority,
            failed: 0,
            torque_pinv: m_pinv,
            collective,
            collective_torque: Vector3::zeros(),
            axes: ReachableAxes::All,
            method: AllocationMethod::PseudoInverse,
        })
    }

    /// Tells the mixer which rotors have failed (bit i: rotor i+1; bits of
    /// rotors beyond N are ignored, 0 restores the intact allocation): from
    /// now on it allocates on the reduced matrix (see the module
    /// documentation). No allocation of memory; returns the axes the torques
    /// are allocated on.
    pub fn set_failed_rotors(&mut self, failed: u16) -> ReachableAxes {
        let all: u16 = if N >= 16 { u16::MAX } else { (1u16 << N) - 1 };
        let failed = failed & all;
        self.failed = failed;
        if failed == 0 {
            self.torque_pinv = self.m_pinv;
            for i in 0..N {
                self.collective[i] = self.m_pinv[(i, 0)];
            }
            self.collective_torque = Vector3::zeros();
            self.axes = ReachableAxes::All;
            return self.axes;
        }
        let r = reduced_allocation(&self.m, failed);
        self.torque_pinv = r.pseudo_inverse;
        self.axes = r.axes;
        let n = collective_direction(&r.effectiveness, failed, T::lit(MIN_COLLECTIVE_SHARE));
        self.collective = n;
        let w = SMatrix::<T, N, 1>::from_column_slice(&n);
        let v = r.effectiveness * w;
        self.collective_torque = Vector3::new(v[1], v[2], v[3]);
        self.axes
    }

    /// The failed rotors the mixer was told of (bit i: rotor i+1).
    pub fn failed_rotors(&self) -> u16 {
        self.failed
    }

    /// The axes the torques are allocated on ([`ReachableAxes::All`] when intact).
    pub fn reachable_axes(&self) -> ReachableAxes {
        self.axes
    }

    /// The torque authority: per axis, the largest |u_i| (eq. 10) any rotor
    /// speeds within the limits produce, max over ω_j² ∈ [ω_min², ω_max²] of
    /// |Σ_j M_ij·ω_j²|, rad²/s². The input that reaches the vehicle never
    /// exceeds it; for the hexarotor of eq. 9 it is 2·(ω_max² − ω_min²) in
    /// roll, √3·(ω_max² − ω_min²) in pitch and 3·(ω_max² − ω_min²) in yaw.
    pub fn authority(&self) -> &Vector3<T> {
        &self.authority
    }

    /// The safe idle: the least collective the rotors can give with zero
    /// torque, i.e. [`Mixer::allocate`] of (u_T = 0, u = 0): every rotor at
    /// ω_min for a symmetric layout such as eq. 9 (spinning, not stopped).
    pub fn idle(&self) -> Allocation<T, N> {
        self.allocate_pseudo_inverse(T::zero(), &Vector3::zeros())
    }

    /// The effectiveness matrix M (4×N).
    pub fn effectiveness(&self) -> &SMatrix<T, 4, N> {
        &self.m
    }

    /// The pseudo-inverse M⁺ (N×4).
    pub fn pseudo_inverse(&self) -> &SMatrix<T, N, 4> {
        &self.m_pinv
    }

    /// The rotor speed limits.
    pub fn limits(&self) -> &MixerLimits<T> {
        &self.limits
    }

    /// Eqs. 8 and 10, forward: (u_T, u) produced by rotor speeds squared.
    pub fn forward(&self, omega_sq: &[T; N]) -> (T, Vector3<T>) {
        let w = SMatrix::<T, N, 1>::from_column_slice(omega_sq);
        let v = self.m * w;
        (v[0], Vector3::new(v[1], v[2], v[3]))
    }

    /// The plain minimum-norm allocation ω² = M⁺·(u_T, u), without limits.
    pub fn unconstrained(&self, u_t: T, u: &Vector3<T>) -> [T; N] {
        let w = self.m_pinv * Vector4::new(u_t, u[0], u[1], u[2]);
        let mut out = [T::zero(); N];
        out.copy_from_slice(w.as_slice());
        out
    }

    /// Chooses the algorithm of [`Mixer::allocate`] (validated; the default
    /// is [`AllocationMethod::PseudoInverse`]). The safe idle stays that of
    /// the pseudo-inverse whatever the method.
    pub fn set_allocation(&mut self, method: AllocationMethod<T>) -> Result<(), SettingsError> {
        method.validate()?;
        self.method = method;
        Ok(())
    }

    /// The algorithm of [`Mixer::allocate`].
    pub fn allocation(&self) -> &AllocationMethod<T> {
        &self.method
    }

    /// Allocates (u_T, u) to the rotors within the limits with the chosen
    /// [`AllocationMethod`] (see [`crate::allocation`]).
    pub fn allocate(&self, u_t: T, u: &Vector3<T>) -> Allocation<T, N> {
        match &self.method {
            AllocationMethod::PseudoInverse => self.allocate_pseudo_inverse(u_t, u),
            AllocationMethod::SequentialDesaturation => crate::desaturation::allocate(self, u_t, u),
            AllocationMethod::WeightedLeastSquares(s) => crate::wls::allocate(self, s, u_t, u),
        }
    }

    /// The pseudo-inverse allocation within the limits, torques first (the
    /// module documentation). Non-finite inputs are treated as zero; a
    /// collective beyond ±12·ω_max² (twice what six rotors give;
    /// 2·N·max_i M_0i·ω_max² with N) as that bound.
    pub fn allocate_pseudo_inverse(&self, u_t: T, u: &Vector3<T>) -> Allocation<T, N> {
        let finite = |x: T| if x.is_finite() { x } else { T::zero() };
        let u_t = crate::envelope::clip(finite(u_t), self.u_t_cap);
        let u = u.map(finite);
        let lo = self.omega_sq_min;
        let hi = self.omega_sq_max;

        let active = !self.failed;
        // The torques to allocate: after a failure, less what the collective
        // carries (module documentation).
        let u_req = if self.failed == 0 {
            u
        } else {
            u - self.collective_torque * u_t
        };
        let p = &self.torque_pinv;
        let n = self.collective;
        let mut rp = [T::zero(); N];
        let mut yaw = [T::zero(); N];
        let mut saturated_rotors = 0u16;
        for i in 0..N {
            if active & (1 << i) == 0 {
                continue;
            }
            rp[i] = p[(i, 1)] * u_req[0] + p[(i, 2)] * u_req[1];
            yaw[i] = p[(i, 3)] * u_req[2];
            let demand = rp[i] + yaw[i] + n[i] * u_t;
            if demand < lo || demand > hi {
                saturated_rotors |= 1 << i;
            }
        }

        // Torque scales: alpha on yaw, beta on roll/pitch.
        let (mut alpha, mut beta) = (T::one(), T::one());
        // An axis the reduced matrix no longer reaches is not delivered.
        let mut yaw_limited = self.axes != ReachableAxes::All && u_req[2] != T::zero();
        let mut roll_pitch_limited = self.axes == ReachableAxes::ThrustOnly
            && (u_req[0] != T::zero() || u_req[1] != T::zero());
        let full = add(&rp, &yaw);
        // After a failure, yaw gives way before the collective does.
        let yaw_before_thrust = if self.failed == 0 {
            None
        } else {
            yaw_scale_at_collective(&rp, &yaw, &n, u_t, lo, hi, active)
        };
        if let Some(a) = yaw_before_thrust {
            alpha = a;
            yaw_limited |= a < T::one();
        } else if !feasible(&full, &n, lo, hi, active) {
            yaw_limited = true;
            if feasible(&rp, &n, lo, hi, active) {
                alpha = largest_feasible_scale(&rp, &yaw, &n, lo, hi, active);
            } else {
                alpha = T::zero();
                roll_pitch_limited = true;
                beta = largest_feasible_scale(&[T::zero(); N], &rp, &n, lo, hi, active);
            }
        }
        let mut t = [T::zero(); N];
        for i in 0..N {
            t[i] = beta * rp[i] + alpha * yaw[i];
        }
        let (c_min, c_max) = collective_interval(&t, &n, lo, hi, active);
        let c = if u_t < c_min {
            c_min
        } else if u_t > c_max {
            c_max
        } else {
            u_t
        };
        // Only the collective moved if the torques were kept; compare with a
        // tolerance so rounding in the interval does not raise the flag.
        let tol = T::default_epsilon() * T::lit(64.0) * (hi + u_t.abs());
        let thrust_limited = (c - u_t).abs() > tol;

        let mut omega_sq = [T::zero(); N];
        for i in 0..N {
            if active & (1 << i) == 0 {
                continue;
            }
            let w = t[i] + c * n[i];
            omega_sq[i] = if w < lo {
                lo
            } else if w > hi {
                hi
            } else {
                w
            };
        }
        let (u_t_out, u_out) = self.forward(&omega_sq);
        if self.failed != 0 {
            // After a failure the collective carries a torque (its direction
            // is fitted on the rotors left), so moving it from u_T to c moves
            // that torque too: an axis is flagged whenever what is delivered
            // differs from the request beyond rounding.
            let m_max = self.m.iter().fold(T::zero(), |a, x| a.max(x.abs()));
            let t_tol = tol * T::lit(N as f64) * m_max;
            let differs = |a: T, b: T| (a - b).abs() > t_tol;
            yaw_limited |= differs(u_out[2], u[2]);
            roll_pitch_limited |= differs(u_out[0], u[0]) || differs(u_out[1], u[1]);
        }
        Allocation {
            omega_sq,
            u_t: u_t_out,
            u: u_out,
            saturated_rotors,
            thrust_limited,
            yaw_limited,
            roll_pitch_limited,
        }
    }
}

fn add<T: Real, const N: usize>(a: &[T; N], b: &[T; N]) -> [T; N] {
    let mut out = *a;
    for i in 0..N {
        out[i] += b[i];
    }
    out
}

/// After a failure: the largest α ∈ [0, 1] for which lo ≤ rpᵢ + α·yawᵢ +
/// u_T·nᵢ ≤ hi on every rotor of `active`, the collective kept at the request
/// u_T; `None` if roll and pitch alone do not fit at u_T.
fn yaw_scale_at_collective<T: Real, const N: usize>(
    rp: &[T; N],
    yaw: &[T; N],
    n: &[T; N],
    u_t: T,
    lo: T,
    hi: T,
    active: u16,
) -> Option<T> {
    let mut alpha = T::one();
    for i in 0..N {
        if active & (1 << i) == 0 {
            continue;
        }
        let base = rp[i] + u_t * n[i];
        if !(base >= lo && base <= hi) {
            return None;
        }
        let w = base + alpha * yaw[i];
        if w > hi {
            alpha = (hi - base) / yaw[i];
        } else if w < lo {
            alpha = (lo - base) / yaw[i];
        }
    }
    Some(alpha)
}

/// The interval of collectives c for which lo ≤ tᵢ + c·nᵢ ≤ hi on every
/// rotor of the bit mask `active` (empty when c_min > c_max).
fn collective_interval<T: Real, const N: usize>(
    t: &[T; N],
    n: &[T; N],
    lo: T,
    hi: T,
    active: u16,
) -> (T, T) {
    let mut c_min = -T::max_value().unwrap_or_else(T::one);
    let mut c_max = T::max_value().unwrap_or_else(T::one);
    for i in 0..N {
        if active & (1 << i) == 0 {
            continue;
        }
        let a = (lo - t[i]) / n[i];
        let b = (hi - t[i]) / n[i];
        if a > c_min {
            c_min = a;
        }
        if b < c_max {
            c_max = b;
        }
    }
    (c_min, c_max)
}

fn feasible<T: Real, const N: usize>(t: &[T; N], n: &[T; N], lo: T, hi: T, active: u16) -> bool {
    let (c_min, c_max) = collective_interval(t, n, lo, hi, active);
    c_min <= c_max
}

/// Largest s ∈ [0, 1] such that the torques `base + s·dir` fit on the rotors
/// of the bit mask `active`, assuming `base` fits.
///
/// Feasibility is the set of pair conditions
/// (lo − baseᵢ − s·dirᵢ)/nᵢ ≤ (hi − baseⱼ − s·dirⱼ)/nⱼ for all i, j,
/// i.e. s·(dirⱼ/nⱼ − dirᵢ/nᵢ) ≤ (hi − baseⱼ)/nⱼ − (lo − baseᵢ)/nᵢ.
fn largest_feasible_scale<T: Real, const N: usize>(
    base: &[T; N],
    dir: &[T; N],
    n: &[T; N],
    lo: T,
    hi: T,
    active: u16,
) -> T {
    // Per-rotor terms, divided once: the pair loop then only subtracts.
    let mut slope_of = [T::zero(); N];
    let mut room_hi = [T::zero(); N];
    let mut room_lo = [T::zero(); N];
    for i in 0..N {
        let inv = T::one() / n[i];
        slope_of[i] = dir[i] * inv;
        room_hi[i] = (hi - base[i]) * inv;
        room_lo[i] = (lo - base[i]) * inv;
    }
    let mut s = T::one();
    for i in 0..N {
        if active & (1 << i) == 0 {
            continue;
        }
        for j in 0..N {
            if active & (1 << j) == 0 {
                continue;
            }
            let slope = slope_of[j] - slope_of[i];
            if slope > T::zero() {
                let room = room_hi[j] - room_lo[i];
                // s·slope ≤ room, checked without dividing unless it binds.
                if room < s * slope {
                    s = if room > T::zero() {
                        room / slope
                    } else {
                        T::zero()
                    };
                }
            }
        }
    }
    s
}
