//! The distributions a `[[dispersion]]` draws from, and the standard normal
//! Φ, φ and Φ⁻¹ they need.
//!
//! | distribution | parameters | draw from u ~ U(0, 1) | mean | variance |
//! |---|---|---|---|---|
//! | uniform | a = low < b = high | a + (b − a)·u | (a + b)/2 | (b − a)²/12 |
//! | normal | μ = mean, σ = std_dev > 0 | μ + σ·Φ⁻¹(u) | μ | σ² |
//! | truncated-normal | μ, σ, a = low < b = high | μ + σ·Φ⁻¹(Φ(α) + u·Z), α = (a − μ)/σ, β = (b − μ)/σ, Z = Φ(β) − Φ(α) | μ + σ(φ(α) − φ(β))/Z | σ²[1 + (αφ(α) − βφ(β))/Z − ((φ(α) − φ(β))/Z)²] |
//! | log-uniform | 0 < a < b | exp(ln a + u·ln(b/a)) | (b − a)/ln(b/a) | (b² − a²)/(2 ln(b/a)) − mean² |
//! | choice | values vᵢ, weights wᵢ > 0 (default equal) | the first i with u·Σw < Σ_{j≤i} w_j | Σ wᵢvᵢ/Σw | Σ wᵢ(vᵢ − mean)²/Σw |
//!
//! Every draw takes exactly one 64-bit word of the generator (its top 53 bits
//! make u), so that the words a run consumes do not depend on the values drawn,
//! and every draw is by inversion (no rejection loop, no library sampler whose
//! algorithm could change between versions: the same seed gives the same bits
//! for ever); every draw grows with the word. A truncated normal wholly above
//! its mean is drawn as the mirror of one below it, where Φ keeps its relative
//! precision (Φ(x) = erfc(−x/√2)/2).
//! Φ⁻¹ is Acklam's rational approximation (relative error 1.15·10⁻⁹) refined by
//! one Newton step on Φ: Φ(Φ⁻¹(p)) = p within 4·10⁻¹⁶, and within a relative
//! 10⁻¹¹ in the far tail (p down to 10⁻³⁰⁰).

use rand::RngCore;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// The half-width, in standard deviations, over which a normal dispersion is
/// checked before the runs (its draws fall outside with probability 2·10⁻⁹).
pub const NORMAL_CHECK_SIGMAS: f64 = 6.0;

/// A distribution of one scalar.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on [low, high] (high itself only by rounding).
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Normal N(mean, std_dev²).
    Normal {
        /// μ.
        mean: f64,
        /// σ > 0.
        std_dev: f64,
    },
    /// N(mean, std_dev²) conditioned on [low, high].
    TruncatedNormal {
        /// μ of the parent normal.
        mean: f64,
        /// σ of the parent normal.
        std_dev: f64,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// ln x uniform on [ln low, ln high).
    LogUniform {
        /// Lower bound, > 0.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// One of `values`, with probabilities proportional to `weights`.
    Choice {
        /// The values.
        values: Vec<f64>,
        /// Their weights (positive, as many as the values).
        weights: Vec<f64>,
    },
}

/// u ∈ [0, 1) from the top 53 bits of `word`.
#[inline]
pub fn unit_closed_open(word: u64) -> f64 {
    (word >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// u ∈ (0, 1) from the top 52 bits of `word` (the midpoints of the 2⁵² cells,
/// all exactly representable).
#[inline]
pub fn unit_open(word: u64) -> f64 {
    ((word >> 12) as f64 + 0.5) * (1.0 / 4_503_599_627_370_496.0)
}

/// φ(x), the standard normal density.
pub fn normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * PI).sqrt()
}

/// Φ(x), the standard normal distribution function, with relative precision in
/// the lower tail.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * FRAC_1_SQRT_2)
}

/// Φ⁻¹(p) for p ∈ (0, 1); −∞ at 0, +∞ at 1, NaN outside.
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    // Work in the lower half, where 1 − p is exact for p ≥ 1/2 (Sterbenz).
    let (q, sign) = if p > 0.5 { (1.0 - p, -1.0) } else { (p, 1.0) };
    let mut x = acklam_lower(q);
    // One Newton step on Φ(x) − q = 0: from a relative error of 10⁻⁹ to about 10⁻¹⁸.
    if x.is_finite() {
        x -= (normal_cdf(x) - q) * (2.0 * PI).sqrt() * (0.5 * x * x).exp();
    }
    sign * x
}

/// Acklam's approximation of Φ⁻¹(q) for q ∈ (0, 1/2].
fn acklam_lower(q: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    if q < P_LOW {
        let t = (-2.0 * q.ln()).sqrt();
        (((((C[0] * t + C[1]) * t + C[2]) * t + C[3]) * t + C[4]) * t + C[5])
            / ((((D[0] * t + D[1]) * t + D[2]) * t + D[3]) * t + 1.0)
    } else {
        let s = q - 0.5;
        let r = s * s;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * s
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Whether a truncated normal with standardised lower bound α lies wholly above
/// its mean, and is drawn (and its mass computed) as the mirror of one below it.
/// At α = 0 either way gives the same distribution.
pub fn mirrors_into_lower_tail(alpha: f64) -> bool {
    alpha > 0.0
}

impl Distribution {
    /// Its name in the scenario file.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Uniform { .. } => "uniform",
            Self::Normal { .. } => "normal",
            Self::TruncatedNormal { .. } => "truncated-normal",
            Self::LogUniform { .. } => "log-uniform",
            Self::Choice { .. } => "choice",
        }
    }

    /// One draw, from one word of `rng`.
    pub fn sample(&self, rng: &mut impl RngCore) -> f64 {
        self.at_word(rng.next_u64())
    }

    /// The draw that the generator word `word` makes.
    pub fn at_word(&self, word: u64) -> f64 {
        match self {
            Self::Uniform { low, high } => {
                let x = low + (high - low) * unit_closed_open(word);
                x.min(*high)
            }
            Self::Normal { mean, std_dev } => mean + std_dev * normal_quantile(unit_open(word)),
            Self::TruncatedNormal {
                mean,
                std_dev,
                low,
                high,
            } => {
                let alpha = (low - mean) / std_dev;
                let beta = (high - mean) / std_dev;
                // Mirror an interval above the mean into the lower tail, and use
                // 1 − u there, so that draws grow with the word as elsewhere.
                let mirrored = mirrors_into_lower_tail(alpha);
                let (a, b, u) = if mirrored {
                    (-beta, -alpha, 1.0 - unit_open(word))
                } else {
                    (alpha, beta, unit_open(word))
                };
                let (pa, pb) = (normal_cdf(a), normal_cdf(b));
                let z = normal_quantile(pa + u * (pb - pa)).clamp(a, b);
                let z = if mirrored { -z } else { z };
                (mean + std_dev * z).clamp(*low, *high)
            }
            Self::LogUniform { low, high } => {
                let x = (low.ln() + unit_closed_open(word) * (high / low).ln()).exp();
                x.clamp(*low, *high)
            }
            Self::Choice { values, weights } => {
                let total: f64 = weights.iter().sum();
                let target = unit_closed_open(word) * total;
                let mut cumulative = 0.0;
                for (v, w) in values.iter().zip(weights) {
                    cumulative += w;
                    if target < cumulative {
                        return *v;
                    }
                }
                values.last().copied().unwrap_or(f64::NAN)
            }
        }
    }

    /// The analytic mean.
    pub fn mean(&self) -> f64 {
        match self {
            Self::Uniform { low, high } => 0.5 * (low + high),
            Self::Normal { mean, .. } => *mean,
            Self::TruncatedNormal { mean, std_dev, .. } => {
                let (alpha, beta, z) = self.standardised_bounds();
                mean + std_dev * (normal_pdf(alpha) - normal_pdf(beta)) / z
            }
            Self::LogUniform { low, high } => (high - low) / (high / low).ln(),
            Self::Choice { values, weights } => {
                let total: f64 = weights.iter().sum();
                values.iter().zip(weights).map(|(v, w)| v * w).sum::<f64>() / total
            }
        }
    }

    /// The analytic variance.
    pub fn variance(&self) -> f64 {
        match self {
            Self::Uniform { low, high } => (high - low).powi(2) / 12.0,
            Self::Normal { std_dev, .. } => std_dev * std_dev,
            Self::TruncatedNormal { std_dev, .. } => {
                let (alpha, beta, z) = self.standardised_bounds();
                let (pa, pb) = (normal_pdf(alpha), normal_pdf(beta));
                // φ(±∞)·(±∞) is 0.
                let edge = |x: f64, p: f64| if x.is_finite() { x * p } else { 0.0 };
                let m = (pa - pb) / z;
                std_dev * std_dev * (1.0 + (edge(alpha, pa) - edge(beta, pb)) / z - m * m)
            }
            Self::LogUniform { low, high } => {
                let l = (high / low).ln();
                let m = (high - low) / l;
                (high * high - low * low) / (2.0 * l) - m * m
            }
            Self::Choice { values, weights } => {
                let total: f64 = weights.iter().sum();
                let m = self.mean();
                values
                    .iter()
                    .zip(weights)
                    .map(|(v, w)| w * (v - m) * (v - m))
                    .sum::<f64>()
                    / total
            }
        }
    }

    /// (α, β, Z) of a truncated normal (unused for the others).
    fn standardised_bounds(&self) -> (f64, f64, f64) {
        match self {
            Self::TruncatedNormal {
                mean,
                std_dev,
                low,
                high,
            } => {
                let alpha = (low - mean) / std_dev;
                let beta = (high - mean) / std_dev;
                let z = if mirrors_into_lower_tail(alpha) {
                    normal_cdf(-alpha) - normal_cdf(-beta)
                } else {
                    normal_cdf(beta) - normal_cdf(alpha)
                };
                (alpha, beta, z)
            }
            _ => (f64::NAN, f64::NAN, f64::NAN),
        }
    }

    /// The values checked against the scenario before any run: the bounds of the
    /// support (μ ± [`NORMAL_CHECK_SIGMAS`]·σ for a normal) or every choice.
    pub fn checked_values(&self) -> Vec<f64> {
        match self {
            Self::Uniform { low, high }
            | Self::TruncatedNormal { low, high, .. }
            | Self::LogUniform { low, high } => vec![*low, *high],
            Self::Normal { mean, std_dev } => vec![
                mean - NORMAL_CHECK_SIGMAS * std_dev,
                mean + NORMAL_CHECK_SIGMAS * std_dev,
            ],
            Self::Choice { values, .. } => values.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn quantile_and_cdf_match_known_values_and_each_other() {
        // Known values of Φ⁻¹ (Abramowitz & Stegun table 26.5; to 16 digits).
        for (p, x) in [
            (0.5, 0.0),
            (0.975, 1.959_963_984_540_053_6),
            (0.95, 1.644_853_626_951_471_5),
            (0.99, 2.326_347_874_040_840_8),
            (0.841_344_746_068_542_9, 1.0),
            (1e-10, -6.361_340_902_404_056),
        ] {
            let got = normal_quantile(p);
            assert!(
                (got - x).abs() <= 4e-15 * x.abs().max(1.0),
                "Φ⁻¹({p}) = {got:e}, want {x:e}"
            );
            // The upper tail, to the rounding of 1 − p.
            assert!(
                (normal_quantile(1.0 - p) + x).abs() <= 1e-6 * x.abs().max(1.0),
                "{p}"
            );
        }
        assert!((normal_cdf(1.0) - 0.841_344_746_068_542_9).abs() < 3e-16);
        assert!((normal_cdf(-1.959_963_984_540_054) - 0.025).abs() < 1e-17);
        // Round trip across the range, tails included.
        for k in 1..2000 {
            let p = f64::from(k) / 2000.0;
            let back = normal_cdf(normal_quantile(p));
            assert!((back - p).abs() < 4e-16, "{p}: {back}");
        }
        for e in 3..300 {
            let p = 10f64.powi(-e);
            let back = normal_cdf(normal_quantile(p));
            assert!((back / p - 1.0).abs() < 1e-11, "{p}: {back}");
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
        assert!(normal_quantile(1.5).is_nan() && normal_quantile(-0.1).is_nan());
        assert!(normal_quantile(f64::NAN).is_nan());
        assert!((normal_pdf(0.0) - 0.398_942_280_401_432_7).abs() < 1e-16);
    }

    #[test]
    fn unit_maps_cover_their_intervals() {
        assert_eq!(unit_closed_open(0), 0.0);
        assert_eq!(unit_closed_open(u64::MAX), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(unit_closed_open(1 << 63), 0.5);
        assert!(unit_open(0) > 0.0 && unit_open(u64::MAX) < 1.0);
        assert_eq!(unit_open(0), 2f64.powi(-53));
        assert_eq!(unit_open(u64::MAX), 1.0 - 2f64.powi(-53));
    }

    fn all() -> Vec<Distribution> {
        vec![
            Distribution::Uniform {
                low: 0.85,
                high: 1.15,
            },
            Distribution::Normal {
                mean: 2.0,
                std_dev: 0.3,
            },
            Distribution::TruncatedNormal {
                mean: 1.0,
                std_dev: 0.2,
                low: 0.8,
                high: 1.5,
            },
            // Wholly above the mean: drawn by mirroring.
            Distribution::TruncatedNormal {
                mean: 0.0,
                std_dev: 1.0,
                low: 1.0,
                high: 3.0,
            },
            Distribution::TruncatedNormal {
                mean: 0.0,
                std_dev: 1.0,
                low: -4.0,
                high: -2.5,
            },
            Distribution::LogUniform {
                low: 0.01,
                high: 10.0,
            },
            Distribution::Choice {
                values: vec![0.0, 1.0, 2.0, 3.0],
                weights: vec![1.0; 4],
            },
            Distribution::Choice {
                values: vec![-1.0, 5.0],
                weights: vec![3.0, 1.0],
            },
        ]
    }

    /// Sample mean and variance of 200 000 draws against the analytic ones,
    /// within 5 standard errors (the variance's from the fourth moment).
    #[test]
    fn sample_moments_match_the_analytic_moments() {
        let n = 200_000;
        for (i, d) in all().iter().enumerate() {
            let mut rng = ChaCha8Rng::seed_from_u64(42 + i as u64);
            let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut rng)).collect();
            let mean = xs.iter().sum::<f64>() / n as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let m4 = xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64;
            let se_mean = (d.variance() / n as f64).sqrt();
            let se_var = ((m4 - var * var) / n as f64).sqrt();
            assert!(
                (mean - d.mean()).abs() < 5.0 * se_mean,
                "{d:?}: mean {mean} vs {} (se {se_mean})",
                d.mean()
            );
            assert!(
                (var - d.variance()).abs() < 5.0 * se_var,
                "{d:?}: variance {var} vs {} (se {se_var})",
                d.variance()
            );
            let checked = d.checked_values();
            let (lo, hi) = (
                checked.iter().copied().fold(f64::INFINITY, f64::min),
                checked.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            if !matches!(d, Distribution::Normal { .. }) {
                assert!(
                    xs.iter().all(|x| (lo..=hi).contains(x)),
                    "{d:?} stays in its support"
                );
            }
        }
    }

    #[test]
    fn analytic_moments_are_the_textbook_ones() {
        // Standard normal truncated to [0, ∞): mean √(2/π), variance 1 − 2/π.
        let half = Distribution::TruncatedNormal {
            mean: 0.0,
            std_dev: 1.0,
            low: 0.0,
            high: f64::INFINITY,
        };
        assert!((half.mean() - (2.0 / PI).sqrt()).abs() < 1e-15);
        assert!((half.variance() - (1.0 - 2.0 / PI)).abs() < 1e-15);
        let lu = Distribution::LogUniform {
            low: 1.0,
            high: std::f64::consts::E,
        };
        assert!((lu.mean() - (std::f64::consts::E - 1.0)).abs() < 1e-15);
        let u = Distribution::Uniform {
            low: 1.0,
            high: 4.0,
        };
        assert_eq!((u.mean(), u.variance()), (2.5, 0.75));
        let c = Distribution::Choice {
            values: vec![-1.0, 5.0],
            weights: vec![3.0, 1.0],
        };
        assert_eq!((c.mean(), c.variance()), (0.5, 6.75));
        let n = Distribution::Normal {
            mean: 2.0,
            std_dev: 0.5,
        };
        assert_eq!((n.mean(), n.variance()), (2.0, 0.25));
        assert_eq!(n.checked_values(), vec![-1.0, 5.0]);
    }

    #[test]
    fn draws_at_the_ends_of_the_word_range() {
        let u = Distribution::Uniform {
            low: 2.0,
            high: 3.0,
        };
        assert_eq!(u.at_word(0), 2.0);
        assert!(u.at_word(u64::MAX) <= 3.0 && u.at_word(u64::MAX) > 2.999_999);
        assert_eq!(u.at_word(1 << 63), 2.5);
        let n = Distribution::Normal {
            mean: 1.0,
            std_dev: 2.0,
        };
        assert!((n.at_word(1 << 63) - 1.0).abs() < 1e-12);
        let t = Distribution::TruncatedNormal {
            mean: 0.0,
            std_dev: 1.0,
            low: 30.0,
            high: 31.0,
        };
        assert!(
            (30.0..=31.0).contains(&t.at_word(0)) && (30.0..=31.0).contains(&t.at_word(u64::MAX))
        );
        assert!(
            t.at_word(0) < t.at_word(u64::MAX),
            "mirroring keeps the order of the draws"
        );
        let lu = Distribution::LogUniform {
            low: 0.1,
            high: 10.0,
        };
        assert!((lu.at_word(1 << 63) - 1.0).abs() < 1e-15);
        assert!((lu.at_word(0) - 0.1).abs() < 1e-16);
        let c = Distribution::Choice {
            values: vec![7.0, 8.0],
            weights: vec![1.0, 3.0],
        };
        assert_eq!(c.at_word(0), 7.0);
        assert_eq!(c.at_word((1 << 62) - (1 << 11)), 7.0);
        assert_eq!(c.at_word(1 << 62), 8.0);
        assert_eq!(c.at_word(u64::MAX), 8.0);
        let names: Vec<&str> = all().iter().map(Distribution::name).collect();
        assert_eq!(
            names,
            [
                "uniform",
                "normal",
                "truncated-normal",
                "truncated-normal",
                "truncated-normal",
                "log-uniform",
                "choice",
                "choice"
            ]
        );
    }
}
