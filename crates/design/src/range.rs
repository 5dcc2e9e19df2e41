//! Exact scalings that bring a CARE with extreme magnitudes into the range of double
//! precision.
//!
//! The stabilising solution of AᵀS + SA − S·G·S + Q = 0 (eq. 21, G = B·R⁻¹·Bᵀ) follows two
//! changes of scale exactly:
//!
//! - **time** (the equation divided by σ): (A, G, Q) → (A/σ, G/σ, Q/σ), S unchanged, the
//!   closed-loop poles divided by σ; G/σ is B·(σR)⁻¹·Bᵀ;
//! - **uniform state scaling** x = d·x̃: (A, G, Q) → (A, G/d², Q·d²), S → d²·S.
//!
//! With σ = 4^s and d = 2^e (powers of two: scaling and unscaling are exact) chosen from the
//! binary exponents ℓ_A, ℓ_G, ℓ_Q of the largest entries of A, G and Q: preferably
//! d² ≈ 1/‖S‖ from the scalar solution S ≈ (‖A‖ + √(‖A‖² + ‖G‖‖Q‖))/‖G‖, i.e.
//!
//! e = round((ℓ_G − max(ℓ_A, (ℓ_G + ℓ_Q)/2))/2)
//!
//! (S̃ ≈ 1: G̃ ≈ Q̃ when √(GQ) dominates A, G̃ ≈ A when A dominates), else G̃ = Q̃ or d = 1,
//! whichever first keeps every term representable (see `choose`); σ brings the largest
//! scaled term to about 1. What remains is the problem's intrinsic spread; when a term then
//! underflows entirely, or the unscaled S or K overflow, the problem is out of range of
//! double precision and [`DesignError::OutOfRange`] says which quantity and how large.
//!
//! The scalings are applied only when some exponent lies beyond ±[`SAFE_LOG2`]: problems in
//! the ordinary range (the paper's included) are solved exactly as without them, bit for
//! bit. G is never formed before scaling: ℓ_G comes from the factor F = B·T·L⁻ᵀ of
//! G = F·Fᵀ (T the input scaling, R̃ = T·R·T = L·Lᵀ), computed on B divided by a power of two.

use nalgebra::{DMatrix, DVector};

use crate::error::{fmt_num, DesignError};

/// Binary exponents beyond which the CARE data are rescaled (squares of such entries, which
/// balancing forms, would leave the range of double precision).
pub(crate) const SAFE_LOG2: i32 = 250;

/// x·2^e, exact unless the result overflows or underflows (applied in steps of at most
/// 2^±1000, each moving towards the result, so no step overflows when the result does not).
pub(crate) fn ldexp(x: f64, e: i32) -> f64 {
    let (mut x, mut e) = (x, e);
    for _ in 0..4 {
        if e > 1000 {
            x *= 2f64.powi(1000);
            e -= 1000;
        } else if e < -1000 {
            x *= 2f64.powi(-1000);
            e += 1000;
        }
    }
    x * 2f64.powi(e.clamp(-1100, 1100))
}

/// `m` with every entry multiplied by 2^e (exactly, see [`ldexp`]).
pub(crate) fn scale_pow2(m: &DMatrix<f64>, e: i32) -> DMatrix<f64> {
    if e == 0 {
        return m.clone();
    }
    m.map(|x| ldexp(x, e))
}

/// ⌊log₂ max|m_ij|⌋, or `None` for a zero matrix.
pub(crate) fn log2_max(m: &DMatrix<f64>) -> Option<i32> {
    let big = m.amax();
    (big > 0.0 && big.is_finite()).then(|| big.log2().floor() as i32)
}

/// 10^(ℓ·log₁₀2) as text, for a magnitude 2^ℓ that may not be representable.
pub(crate) fn pow2_text(l: i32) -> String {
    let decimal = f64::from(l) * std::f64::consts::LOG10_2;
    let v = 10f64.powf(decimal);
    if v.is_finite() && v > 0.0 {
        fmt_num(v)
    } else {
        format!("1e{}", decimal.round())
    }
}

/// The scaling chosen for one problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct RangeScaling {
    /// log₂ σ (even).
    pub(crate) log2_sigma: i32,
    /// log₂ d.
    pub(crate) log2_d: i32,
}

impl RangeScaling {
    /// No scaling.
    pub(crate) const NONE: RangeScaling = RangeScaling {
        log2_sigma: 0,
        log2_d: 0,
    };

    /// Whether any scaling is applied.
    pub(crate) fn is_active(&self) -> bool {
        *self != Self::NONE
    }
}

/// The scaled data of a CARE: Ã = A/σ, B̃ = B·T/(d·√σ), Q̃ = d²·Q/σ (R̃ = T·R·T is the
/// caller's), so that B̃·R̃⁻¹·B̃ᵀ = G/(d²σ) as above.
pub(crate) struct Scaled {
    pub(crate) scaling: RangeScaling,
    /// When G̃ = B̃·R̃⁻¹·B̃ᵀ underflows against A (negligible beyond double precision): why an
    /// unstable mode then cannot be stabilised within the range of doubles.
    pub(crate) g_lost: Option<String>,
    /// The largest entries of A, B·R⁻¹·Bᵀ and Q, for messages (set when extreme).
    pub(crate) magnitudes: Option<String>,
    pub(crate) a: DMatrix<f64>,
    pub(crate) b: DMatrix<f64>,
    pub(crate) q: DMatrix<f64>,
}

/// Binary exponent below which a scaled term counts as lost (2^-1000 is just above the
/// smallest normal double, 2^-1022) and above which the scaled S counts as overflowing.
const LOST_LOG2: f64 = 1000.0;

/// The scaling for the exponents ℓ_A, ℓ_G, ℓ_Q (None: a zero matrix).
///
/// Prefers d² = 1/S (S̃ ≈ 1, S from the scalar solution of an unstable mode if A has one,
/// else of a stable mode), then G̃ = Q̃, then d = 1, if every nonzero term stays above
/// 2^-1000 after the time scaling that brings the largest term to 1 (but the one the
/// equation does not need, see below) and that S̃ within 2^±1000. Otherwise it searches d
/// for the fewest of those conditions broken while
/// B̃ stays a normal double and, if A has a mode with Re λ ≥ 0 (`unstable`), G̃ above
/// 2^-1000 (Q may then be negligible against the unstable part of S), else Q̃ (G may then be
/// negligible: the Lyapunov equation of a stable A). A term lost beyond double precision is
/// negligible in the sums it enters (without A, S = (Q/G)^½ in structure). `None` if no d
/// keeps what is required: the spread of the magnitudes exceeds double precision.
fn choose(
    l_a: Option<i32>,
    l_g: Option<i32>,
    l_q: Option<i32>,
    unstable: bool,
) -> Option<RangeScaling> {
    let (a, g, q) = (l_a.map(f64::from), l_g.map(f64::from), l_q.map(f64::from));
    let gq = g.zip(q).map(|(g, q)| (g + q) / 2.0);
    let top = match (a, gq) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    };
    // log₂ of the scalar solution of an unstable mode, (‖A‖ + √(‖A‖² + ‖G‖‖Q‖))/‖G‖, and of
    // a stable one, ‖Q‖/(‖A‖ + √(‖A‖² + ‖G‖‖Q‖)) (‖Q‖/‖A‖ without G).
    let l_s = match (g, top) {
        (Some(g), Some(top)) => Some(top - g),
        _ => q.zip(a).map(|(q, a)| q - a),
    };
    let l_s_stable = q.zip(top).map(|(q, top)| q - top);
    // For x = 2·log₂ d: the scaling, whether Q̃ and B̃ are kept, and how many of the other
    // conditions fail.
    let with = |log2_d: i32| {
        let x = f64::from(2 * log2_d);
        let terms = [a, g.map(|g| g - x), q.map(|q| q + x)];
        let largest = terms
            .iter()
            .flatten()
            .fold(f64::NEG_INFINITY, |m, &t| m.max(t));
        let log2_sigma = if largest.is_finite() {
            2 * (largest / 2.0).round() as i32
        } else {
            0
        };
        let sigma = f64::from(log2_sigma);
        let lost = |t: &Option<f64>| t.is_some_and(|t| t - sigma < -LOST_LOG2);
        // B̃ only needs to be a normal double: K is formed from it brought near 1. With an
        // unstable mode G must stay (it stabilises it) while Q may be negligible against the
        // unstable part of S; with A Hurwitz, Q must stay (S comes from it) while G may go.
        let b_kept = g.is_none_or(|g| (g - x - sigma) / 2.0 >= -1020.0);
        let required = b_kept
            && if unstable {
                !lost(&terms[1])
            } else {
                !lost(&terms[2])
            };
        // The part of S that matters: of the unstable modes if there are any (the stable
        // modes' part is then negligible against it), else of the stable ones.
        let l_s_main = if unstable { l_s } else { l_s_stable };
        // Not counted: the term the equation does not need (Q with an unstable mode, G
        // with a Hurwitz A), which is required or free above.
        let broken = usize::from(lost(&terms[0]))
            + usize::from(l_s_main.is_some_and(|s| (s + x).abs() > LOST_LOG2));
        (RangeScaling { log2_sigma, log2_d }, required, broken)
    };
    let mut preferred = Vec::with_capacity(3);
    if let Some(l_s) = if unstable { l_s } else { l_s_stable } {
        preferred.push((-l_s / 2.0).round() as i32);
    }
    if let Some((g, q)) = g.zip(q) {
        preferred.push(((g - q) / 4.0).round() as i32);
    }
    preferred.push(0);
    if let Some(c) = preferred.iter().map(|&d| with(d)).find(|c| c.1 && c.2 == 0) {
        return Some(c.0);
    }
    // d over the whole range (2^±1100), nearest the first preference among the best.
    let first = preferred[0];
    (-1100..=1100)
        .map(with)
        .filter(|c| c.1)
        .min_by_key(|c| (c.2, (c.0.log2_d - first).abs()))
        .map(|c| c.0)
}

/// B·T·2^e, entry by entry (T = diag(`t`), powers of two), exact unless out of range.
fn b_times_t(b: &DMatrix<f64>, t: &DVector<f64>, e: i32) -> DMatrix<f64> {
    DMatrix::from_fn(b.nrows(), b.ncols(), |i, j| {
        let tj = t[j].log2().round() as i32;
        if e == 0 {
            // The plain product, as the unscaled solver forms it.
            b[(i, j)] * t[j]
        } else {
            ldexp(b[(i, j)], tj + e)
        }
    })
}

/// Chooses and applies the scaling for A, B (with input scaling `t`, R̃ = `r_t`) and Q.
///
/// `gain_factor(b, r)` returns F with F·Fᵀ = B·R⁻¹·Bᵀ (the solver's own); `unstable()`
/// whether A has an eigenvalue with Re λ ≥ 0 (asked only for extreme data). Fails with
/// [`DesignError::OutOfRange`] when the scaled G or Q underflows to zero although B or Q is
/// not zero.
pub(crate) fn scale_problem(
    a: &DMatrix<f64>,
    unstable: impl Fn() -> bool,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    t: &DVector<f64>,
    r_t: &DMatrix<f64>,
    gain_factor: impl Fn(&DMatrix<f64>, &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError>,
) -> Result<Scaled, DesignError> {
    let l_a = log2_max(a);
    let l_q = log2_max(q);
    let l_b = log2_max(b);
    // ℓ_G from F of B/2^ℓ_B (entries ≤ 1 times T ≤ 2^512: no overflow).
    let l_g = match l_b {
        Some(lb) => {
            let f1 = gain_factor(&b_times_t(b, t, -lb), r_t)?;
            log2_max(&f1).map(|lf| 2 * (lb + lf))
        }
        None => None,
    };
    let beyond = |l: Option<i32>| l.is_some_and(|l| l.abs() > SAFE_LOG2);
    let name = |l: Option<i32>| l.map_or_else(|| "0".to_owned(), |l| format!("≈ {}", pow2_text(l)));
    let magnitudes = format!(
        "largest entries of A {}, of B·R⁻¹·Bᵀ {}, of Q {}",
        name(l_a),
        name(l_g),
        name(l_q)
    );
    let extreme = beyond(l_a) || beyond(l_g) || beyond(l_q);
    let unstable = extreme && unstable();
    let scaling = if extreme {
        choose(l_a, l_g, l_q, unstable).ok_or_else(|| DesignError::OutOfRange {
            what: format!(
                "the magnitudes spread beyond double precision ({magnitudes}): no scaling keeps them all"
            ),
        })?
    } else {
        RangeScaling::NONE
    };
    let (ls, ld) = (scaling.log2_sigma, scaling.log2_d);
    let g_scaled = l_g.map(|g| g - 2 * ld - ls);
    let g_lost = match (g_scaled, l_a) {
        (Some(gs), Some(a)) if f64::from(gs) < -LOST_LOG2 => Some(format!(
            "the input term B·R⁻¹·Bᵀ is negligible beyond double precision against A ({magnitudes}): an unstable mode of A would need S of about {}",
            pow2_text(a - l_g.unwrap_or(0))
        )),
        _ => None,
    };
    let scaled = Scaled {
        scaling,
        g_lost,
        magnitudes: extreme.then(|| magnitudes.clone()),
        a: scale_pow2(a, -ls),
        b: b_times_t(b, t, -ld - ls / 2),
        q: scale_pow2(q, 2 * ld - ls),
    };
    if scaling.is_active() {
        if l_b.is_some() && scaled.b.amax() < f64::MIN_POSITIVE {
            return Err(DesignError::OutOfRange {
                what: format!(
                    "the input term B·R⁻¹·Bᵀ is negligible beyond double precision against A and Q ({magnitudes})"
                ),
            });
        }
        // (With an unstable mode Q may be negligible against the unstable part of S.)
        if l_q.is_some() && scaled.q.amax() < f64::MIN_POSITIVE && !unstable {
            return Err(DesignError::OutOfRange {
                what: format!(
                    "the weight Q is negligible beyond double precision against A and B·R⁻¹·Bᵀ ({magnitudes})"
                ),
            });
        }
        if !(crate::linalg::all_finite(&scaled.a)
            && crate::linalg::all_finite(&scaled.b)
            && crate::linalg::all_finite(&scaled.q))
        {
            return Err(DesignError::OutOfRange {
                what: format!("the data cannot be brought into range ({magnitudes})"),
            });
        }
    }
    Ok(scaled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldexp_is_exact_across_the_range() {
        assert_eq!(ldexp(1.5, 0), 1.5);
        assert_eq!(ldexp(3.0, -2), 0.75);
        assert_eq!(
            ldexp(1e300, -2000),
            1e300 * 2f64.powi(-1000) * 2f64.powi(-1000)
        );
        assert_eq!(ldexp(ldexp(1e-300, 1500), -1500), 1e-300);
        assert_eq!(ldexp(1.0, 2000), f64::INFINITY);
        assert_eq!(ldexp(1.0, -2000), 0.0);
    }

    #[test]
    fn ordinary_problems_are_left_alone() {
        let a = DMatrix::from_element(2, 2, 1.0);
        let b = DMatrix::from_element(2, 1, 2e-6);
        let q = DMatrix::from_element(2, 2, 700.0);
        let t = DVector::from_element(1, 1.0 / 32.0);
        let r = DMatrix::from_element(1, 1, 1000.0 / 1024.0);
        let s = scale_problem(&a, || true, &b, &q, &t, &r, |b, _| Ok(b.clone())).unwrap();
        assert_eq!(s.scaling, RangeScaling::NONE);
        assert_eq!(s.a, a);
        assert_eq!(s.q, q);
        assert_eq!(s.b, b * (1.0 / 32.0));
    }

    #[test]
    fn extreme_problems_come_out_near_one() {
        // A ≈ 1, G = B² ≈ 2^1000 (via B = 2^500), Q ≈ 1.
        let a = DMatrix::from_element(1, 1, 1.0);
        let b = DMatrix::from_element(1, 1, 2f64.powi(500));
        let q = DMatrix::from_element(1, 1, 1.0);
        let t = DVector::from_element(1, 1.0);
        let r = DMatrix::from_element(1, 1, 1.0);
        let s = scale_problem(&a, || true, &b, &q, &t, &r, |b, _| Ok(b.clone())).unwrap();
        // √(GQ) = 2^500 dominates A: d⁴ = G/Q, σ = √(GQ).
        assert_eq!(s.scaling.log2_d, 250);
        assert_eq!(s.scaling.log2_sigma, 500);
        let g = s.b[(0, 0)].powi(2);
        assert_eq!(g, 1.0);
        assert_eq!(s.q[(0, 0)], 1.0);
        assert_eq!(s.a[(0, 0)], 2f64.powi(-500));
    }
}
