//! Allocation after rotor failures: the reduced matrix, the axes it can still
//! reach, and its pseudo-inverse over those axes only.
//!
//! With the rotors of the bit mask `failed` stopped, their columns of M (4×N,
//! eqs. 8 and 10) are removed (set to zero): M_r. Inverting M_r on all four
//! axes is wrong when it has lost rank or is nearly singular: the
//! pseudo-inverse then turns a small torque request into rotor speeds orders
//! of magnitude larger (the ~50× roll gains of PX4's first hexarotor
//! failure handling with a pair of rotors stopped). Instead the axes are
//! tested in order of priority and dropped from the back, yaw first:
//!
//! 1. thrust, roll, pitch and yaw, if M_r passes the rank test of
//!    [`crate::mixer::rank_test`] (rows at unit norm, rank 4, condition number
//!    at most [`MAX_CONDITION_NUMBER`]);
//! 2. else thrust, roll and pitch (yaw left to drift), if their three rows pass
//!    the same test (rank 3, the same threshold);
//! 3. else thrust alone.
//!
//! The pseudo-inverse over the kept rows S is M_rᵀ·(M_S·M_Sᵀ)⁻¹ on those rows
//! and zero on the dropped ones: a dropped axis' request moves no rotor, and
//! a failed rotor's row of the pseudo-inverse is zero.

use crate::mixer::{MAX_CONDITION_NUMBER, RANK_TOLERANCE};
use crate::Real;
use nalgebra::{Matrix4, SMatrix, SymmetricEigen};

/// The axes the allocator still controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReachableAxes {
    /// Thrust, roll, pitch and yaw.
    All,
    /// Thrust, roll and pitch: yaw is dropped.
    NoYaw,
    /// Thrust only: roll, pitch and yaw are dropped.
    ThrustOnly,
}

/// The allocation on the rotors left after `failed` ([`reduced_allocation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reallocation<T: Real, const N: usize> {
    /// M_r: M with the failed rotors' columns zero.
    pub effectiveness: SMatrix<T, 4, N>,
    /// The pseudo-inverse over the kept axes (N×4; zero columns for dropped
    /// axes, zero rows for failed rotors).
    pub pseudo_inverse: SMatrix<T, N, 4>,
    /// The axes kept.
    pub axes: ReachableAxes,
    /// Rank of M_r on all four axes (rows at unit norm).
    pub rank: usize,
    /// Condition number of M_r on all four axes (rows at unit norm; +∞ when
    /// rank-deficient).
    pub condition_number: T,
}

/// Rank and condition number of the rows `keep` of `m`, rows scaled to unit
/// norm; the dropped rows are replaced by unit eigenvalues, which lie between
/// the largest and the smallest of the kept ones (their mean is 1) and so
/// change neither.
fn rows_test<T: Real, const N: usize>(m: &SMatrix<T, 4, N>, keep: [bool; 4]) -> (usize, T) {
    let nan = T::zero() / T::zero();
    if !m.iter().all(|x| x.is_finite()) {
        return (0, nan);
    }
    let mut scaled = *m;
    for (r, &k) in keep.iter().enumerate() {
        let norm = m.row(r).norm();
        if !k {
            scaled.row_mut(r).fill(T::zero());
        } else if norm > T::zero() {
            scaled.row_mut(r).unscale_mut(norm);
        }
    }
    let g = padded_gram(&scaled, keep);
    let Some(eig) = SymmetricEigen::try_new(g, T::default_epsilon(), 64) else {
        return (0, nan);
    };
    let sigma = eig
        .eigenvalues
        .map(|l| if l > T::zero() { l.sqrt() } else { T::zero() });
    let top = sigma.max();
    let bottom = sigma.min();
    let dropped = keep.iter().filter(|k| !**k).count();
    let above = sigma
        .iter()
        .filter(|s| top > T::zero() && **s > T::lit(RANK_TOLERANCE) * top)
        .count();
    (above.saturating_sub(dropped), top / bottom)
}

/// The pseudo-inverse of `m` over the rows `keep` (zero columns for the others).
fn pinv_rows<T: Real, const N: usize>(
    m: &SMatrix<T, 4, N>,
    keep: [bool; 4],
) -> Option<SMatrix<T, N, 4>> {
    let mut ms = *m;
    for (r, &k) in keep.iter().enumerate() {
        if !k {
            ms.row_mut(r).fill(T::zero());
        }
    }
    Some(ms.transpose() * padded_gram(&ms, keep).try_inverse()?)
}

/// M·Mᵀ of `m` (whose dropped rows are zero) with a one on the diagonal of
/// each dropped row, so that it inverts block by block.
fn padded_gram<T: Real, const N: usize>(m: &SMatrix<T, 4, N>, keep: [bool; 4]) -> Matrix4<T> {
    let mut g: Matrix4<T> = m * m.transpose();
    for (r, &k) in keep.iter().enumerate() {
        if !k {
            g[(r, r)] = T::one();
        }
    }
    g
}

/// Recomputes the allocation of `m` (4×N) with the rotors of the bit mask
/// `failed` stopped, dropping the axes the rest cannot reach (yaw first; see
/// the module documentation). Never fails: with every rotor failed the result
/// is thrust only, with a zero pseudo-inverse.
pub fn reduced_allocation<T: Real, const N: usize>(
    m: &SMatrix<T, 4, N>,
    failed: u16,
) -> Reallocation<T, N> {
    let mut mr = *m;
    for i in 0..N {
        if failed & (1 << i) != 0 {
            mr.column_mut(i).fill(T::zero());
        }
    }
    let limit = T::lit(MAX_CONDITION_NUMBER);
    let (rank, condition_number) = rows_test(&mr, [true; 4]);
    let candidates = [
        (ReachableAxes::All, [true; 4], 4),
        (ReachableAxes::NoYaw, [true, true, true, false], 3),
    ];
    for (axes, keep, need) in candidates {
        let (r, c) = rows_test(&mr, keep);
        if r == need && c <= limit {
            if let Some(p) = pinv_rows(&mr, keep) {
                return Reallocation {
                    effectiveness: mr,
                    pseudo_inverse: p,
                    axes,
                    rank,
                    condition_number,
                };
            }
        }
    }
    let keep = [true, false, false, false];
    Reallocation {
        effectiveness: mr,
        pseudo_inverse: pinv_rows(&mr, keep).unwrap_or_else(SMatrix::zeros),
        axes: ReachableAxes::ThrustOnly,
        rank,
        condition_number,
    }
}

/// The collective direction n on the rotors left after `failed` (see
/// [`crate::mixer`], "Failed rotors"): the least-squares collective of `mr`
/// (M_r, failed columns zero) on thrust, roll and pitch, M_S⁺·e_T with S
/// those rows if they pass the rank test, else on thrust alone; each remaining
/// rotor's share raised to at least `min_share` times the largest; 0 on failed
/// rotors. With every rotor failed, all zero.
pub fn collective_direction<T: Real, const N: usize>(
    mr: &SMatrix<T, 4, N>,
    failed: u16,
    min_share: T,
) -> [T; N] {
    let keep = [true, true, true, false];
    let (r, c) = rows_test(mr, keep);
    let pinv = if r == 3 && c <= T::lit(MAX_CONDITION_NUMBER) {
        pinv_rows(mr, keep)
    } else {
        None
    }
    .or_else(|| pinv_rows(mr, [true, false, false, false]))
    .unwrap_or_else(SMatrix::zeros);
    let mut n = [T::zero(); N];
    let mut top = T::zero();
    for (i, share) in n.iter_mut().enumerate() {
        if failed & (1 << i) == 0 {
            *share = pinv[(i, 0)];
            if *share > top {
                top = *share;
            }
        }
    }
    let floor = min_share * top;
    for (i, share) in n.iter_mut().enumerate() {
        if failed & (1 << i) == 0 && !(*share >= floor) {
            *share = floor;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mixer::{effectiveness, RotorGeometry};

    /// PX4's hexa-X order: 90−, −90+, −30−, 150+, 30+, −150−.
    fn hexa_x() -> SMatrix<f64, 4, 6> {
        effectiveness(&RotorGeometry::<f64, 6> {
            angle_rad: [90f64, -90.0, -30.0, 150.0, 30.0, -150.0].map(f64::to_radians),
            arm_ratio: [1.0; 6],
            spin: [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
        })
    }

    #[test]
    fn no_failure_keeps_every_axis_and_the_plain_pseudo_inverse() {
        let m = hexa_x();
        let r = reduced_allocation(&m, 0);
        assert_eq!((r.axes, r.rank), (ReachableAxes::All, 4));
        let plain = m.transpose() * (m * m.transpose()).try_inverse().unwrap();
        assert!((r.pseudo_inverse - plain).abs().max() < 1e-14);
    }

    #[test]
    fn a_hexa_with_a_pair_stopped_drops_yaw_and_keeps_bounded_gains() {
        // PX4 #28589's case: hexa-X rotors 1 and 2 (the pair on the y-axis)
        // stopped. On the four left, 3 (−30°, CW), 4 (150°, CCW), 5 (30°,
        // CCW), 6 (−150°, CW), the roll row is (−½, ½, ½, −½) and the yaw row
        // (−1, 1, 1, −1): parallel, rank 3. Roll and yaw cannot both be had.
        let m = hexa_x();
        let r = reduced_allocation(&m, 0b11);
        assert_eq!(r.rank, 3);
        assert_eq!(r.axes, ReachableAxes::NoYaw);
        // Failed rotors get nothing; yaw requests move no rotor.
        for j in 0..4 {
            assert_eq!(r.pseudo_inverse[(0, j)], 0.0);
            assert_eq!(r.pseudo_inverse[(1, j)], 0.0);
        }
        for i in 0..6 {
            assert_eq!(r.pseudo_inverse[(i, 3)], 0.0);
        }
        // The kept axes are delivered exactly: M_r·M_r⁺ is the identity on
        // thrust, roll, pitch.
        let p = r.effectiveness * r.pseudo_inverse;
        for a in 0..3 {
            for b in 0..3 {
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((p[(a, b)] - want).abs() < 1e-12, "{p}");
            }
        }
        // Bounded gains, by hand: roll on rotors 3..6 is ±½ each, so a unit
        // roll request asks ∓½ of ω² per rotor (min norm: 1/(4·¼)·½); pitch
        // ±√3/2 → ±1/(2√3). No entry beyond the intact hexa's largest (⅓).
        let intact = reduced_allocation(&m, 0).pseudo_inverse.abs().max();
        assert!((intact - 1.0 / 3.0).abs() < 1e-12);
        assert!(
            (r.pseudo_inverse[(2, 1)] - (-0.5)).abs() < 1e-12,
            "{}",
            r.pseudo_inverse
        );
        assert!((r.pseudo_inverse.abs().max() - 0.5).abs() < 1e-12);
        // Inverting all four axes instead, with the pair only nearly stopped
        // (5e-4 of its effectiveness, as a scaled column): full rank but a
        // condition number in the thousands, and gains hundreds of times the
        // intact ones. The reduced allocation refuses exactly that matrix.
        let mut nearly = m;
        nearly.column_mut(0).scale_mut(5e-4);
        nearly.column_mut(1).scale_mut(5e-4);
        let naive = nearly.transpose() * (nearly * nearly.transpose()).try_inverse().unwrap();
        assert!(naive.abs().max() > 50.0 * intact, "{}", naive.abs().max());
        let (rank, cond) = rows_test(&nearly, [true; 4]);
        assert_eq!(rank, 4);
        assert!(cond > MAX_CONDITION_NUMBER, "{cond}");
        let r = reduced_allocation(&nearly, 0);
        assert_eq!(r.axes, ReachableAxes::NoYaw);
        assert!(r.pseudo_inverse.abs().max() < 0.51, "{}", r.pseudo_inverse);
    }

    #[test]
    fn one_rotor_out_of_a_hexa_x_keeps_all_four_axes() {
        // Five rotors left: M_r keeps rank 4 and a moderate condition number.
        let r = reduced_allocation(&hexa_x(), 0b1);
        assert_eq!((r.axes, r.rank), (ReachableAxes::All, 4));
        assert!(r.condition_number < 10.0, "{}", r.condition_number);
        // Every rotor failed: thrust only, nothing to allocate.
        let r = reduced_allocation(&hexa_x(), 0b11_1111);
        assert_eq!((r.axes, r.rank), (ReachableAxes::ThrustOnly, 0));
        assert_eq!(r.pseudo_inverse, SMatrix::<f64, 6, 4>::zeros());
    }

    #[test]
    fn an_ill_conditioned_roll_pitch_pair_falls_back_to_the_thrust_only_collective() {
        // Thrust (1, 1, 1, 2), roll (1, −1, 1, −1) and a pitch row within 1e-4
        // of roll: rank 3 on thrust, roll and pitch, but a condition number far
        // above the limit. The collective then comes from thrust alone,
        // n = t / |t|² = (1, 1, 1, 2) / 7, not from the least squares over the
        // three rows (which would mix in the roll row, as t·roll = −1 ≠ 0).
        let mr = SMatrix::<f64, 4, 4>::from_row_slice(&[
            1.0, 1.0, 1.0, 2.0, //
            1.0, -1.0, 1.0, -1.0, //
            1.0001, -0.9999, 0.9999, -1.0001, //
            1.0, -1.0, -1.0, 1.0,
        ]);
        let (rank, cond) = rows_test(&mr, [true, true, true, false]);
        assert_eq!(rank, 3);
        assert!(cond > MAX_CONDITION_NUMBER, "{cond}");
        let n = collective_direction(&mr, 0, 1e-3);
        let expected = [1.0 / 7.0, 1.0 / 7.0, 1.0 / 7.0, 2.0 / 7.0];
        for (a, b) in n.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{n:?}");
        }
    }
}
