//! Statistics of a campaign, with their confidence.
//!
//! - **Failure probability**: f failures in n runs estimate p = f/n; its 95 %
//!   interval is Wilson's score interval (Wilson 1927; Newcombe 1998, method 3),
//!   (p̂ + z²/2n ± z·√(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = Φ⁻¹(0.975). Unlike
//!   the Wald interval it stays inside [0, 1] and does not collapse to a point
//!   at f = 0, the usual case of a good controller. [`FailureCount`] streams.
//! - **Quantiles**: the sample p-quantile is R's and NumPy's default (type 7):
//!   with the sorted values x₍₁₎ ≤ … ≤ x₍ₙ₎ and h = (n − 1)p, x₍⌊h⌋+1₎ +
//!   (h − ⌊h⌋)(x₍⌊h⌋+2₎ − x₍⌊h⌋+1₎). Its 95 % interval is distribution-free,
//!   [x₍ₗ₎, x₍ᵤ₎]: the number of values below the true quantile ξ_p is
//!   Binomial(n, p), so P(x₍ₗ₎ ≤ ξ_p ≤ x₍ᵤ₎) ≥ B(u − 1) − B(l − 1) with B
//!   the binomial distribution function; l is the largest rank with
//!   B(l − 1) ≤ 2.5 % and u the smallest with B(u − 1) ≥ 97.5 %. When n is
//!   too small for such ranks to exist (n < 72 for the 95th percentile, n < 368
//!   for the 99th: x₍ₙ₎ is below ξ_p with probability pⁿ > 2.5 %) the
//!   interval is absent, not invented.
//! - **Streaming**: [`FailureCount`] and [`Moments`] (count, mean, variance by
//!   Welford's update, min, max) take one value at a time and merge across
//!   shards; [`UpperTail`] keeps, of a campaign of known size, only the largest
//!   values the upper quantiles and their intervals need (about 5 % of them for
//!   the 95th percentile), and gives the same numbers as sorting everything.

use crate::distributions::normal_quantile;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Φ⁻¹(0.975), the z of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// A closed interval [low, high].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// Wilson's score interval for `failures` out of `runs` at normal quantile `z`
/// (`None` for no runs, or more failures than runs).
pub fn wilson_interval(failures: u64, runs: u64, z: f64) -> Option<Interval> {
    if runs == 0 || failures > runs {
        return None;
    }
    let n = runs as f64;
    let p = failures as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At p = 0 (p = 1) the lower (upper) end is 0 (1) exactly: centre and half are
    // then equal in exact arithmetic, and their rounded difference is not.
    Some(Interval {
        low: if failures == 0 {
            0.0
        } else {
            (centre - half).max(0.0)
        },
        high: if failures == runs {
            1.0
        } else {
            (centre + half).min(1.0)
        },
    })
}

/// Failures counted one run at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FailureCount {
    /// Runs seen.
    pub runs: u64,
    /// Of which failed.
    pub failures: u64,
}

impl FailureCount {
    /// Counts one run.
    pub fn add(&mut self, failed: bool) {
        self.runs += 1;
        self.failures += u64::from(failed);
    }

    /// Adds another shard's counts.
    pub fn merge(&mut self, other: &Self) {
        self.runs += other.runs;
        self.failures += other.failures;
    }

    /// f/n (`None` before any run).
    pub fn probability(&self) -> Option<f64> {
        (self.runs > 0).then(|| self.failures as f64 / self.runs as f64)
    }

    /// The Wilson 95 % interval of the failure probability.
    pub fn wilson_95(&self) -> Option<Interval> {
        wilson_interval(self.failures, self.runs, Z_95)
    }
}

/// Count, mean, variance, min and max, one value at a time (Welford), mergeable
/// (Chan et al.). NaN values are counted apart and left out of the rest.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    /// Values taken (NaN excluded).
    pub count: u64,
    /// NaN values seen.
    pub nan_count: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Moments {
    /// Takes one value.
    pub fn add(&mut self, x: f64) {
        if x.is_nan() {
            self.nan_count += 1;
            return;
        }
        if self.count == 0 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        self.count += 1;
        let d = x - self.mean;
        self.mean += d / self.count as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Adds another shard's values.
    pub fn merge(&mut self, other: &Self) {
        if other.count == 0 {
            self.nan_count += other.nan_count;
            return;
        }
        if self.count == 0 {
            let nan = self.nan_count;
            *self = *other;
            self.nan_count += nan;
            return;
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = na + nb;
        let d = other.mean - self.mean;
        self.mean += d * nb / n;
        self.m2 += other.m2 + d * d * na * nb / n;
        self.count += other.count;
        self.nan_count += other.nan_count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// The mean (`None` before any value).
    pub fn mean(&self) -> Option<f64> {
        (self.count > 0).then_some(self.mean)
    }

    /// The sample variance, n − 1 in the denominator (`None` below two values).
    pub fn variance(&self) -> Option<f64> {
        (self.count > 1).then(|| self.m2 / (self.count - 1) as f64)
    }

    /// The smallest value.
    pub fn min(&self) -> Option<f64> {
        (self.count > 0).then_some(self.min)
    }

    /// The largest value.
    pub fn max(&self) -> Option<f64> {
        (self.count > 0).then_some(self.max)
    }
}

/// The type-7 p-quantile of `sorted` (ascending, finite); `None` if empty.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    let frac = h - lo as f64;
    let x = sorted[lo];
    Some(match sorted.get(lo + 1) {
        Some(&next) => x + frac * (next - x),
        None => x,
    })
}

/// The 1-based ranks (l, u) of the distribution-free interval [x₍ₗ₎, x₍ᵤ₎] for
/// the p-quantile of n values at `confidence` (see the module doc), or `None`
/// when n is too small.
pub fn order_statistic_ranks(n: u64, p: f64, confidence: f64) -> Option<(u64, u64)> {
    if n == 0 || !inside_unit_interval(p) || !inside_unit_interval(confidence) {
        return None;
    }
    let tail = 0.5 * (1.0 - confidence);
    let cdf = BinomialCdf::new(n, p);
    // l: largest j ≥ 1 with B(j − 1) ≤ tail; u: smallest j ≤ n with B(j − 1) ≥ 1 − tail.
    // Below the window B is 0 and above it 1, so only the window need be scanned.
    let mut l = None;
    let mut u = None;
    for j in cdf.first.max(1)..=cdf.last.saturating_add(1).min(n) {
        let below = cdf.at(j - 1);
        if below <= tail {
            l = Some(j);
        }
        if u.is_none() && below >= 1.0 - tail {
            u = Some(j);
        }
    }
    // 1 ≤ l and u ≤ n by the scan's range, and l < u since B(l − 1) ≤ tail < 1/2 <
    // 1 − tail ≤ B(u − 1) with B non-decreasing.
    l.zip(u)
}

/// 0 < x < 1.
fn inside_unit_interval(x: f64) -> bool {
    x > 0.0 && x < 1.0
}

/// P(Binomial(n, p) ≤ i) over the window where it moves (mode ± 40σ).
struct BinomialCdf {
    first: u64,
    last: u64,
    /// B(first), B(first + 1), …, B(last).
    cumulative: Vec<f64>,
}

impl BinomialCdf {
    fn new(n: u64, p: f64) -> Self {
        let nf = n as f64;
        let sd = (nf * p * (1.0 - p)).sqrt();
        let mode = (nf * p).floor();
        let reach = 40.0 * sd + 10.0;
        let first = (mode - reach).max(0.0) as u64;
        let last = ((mode + reach) as u64).min(n);
        let ln_n = libm::lgamma(nf + 1.0);
        let (lp, lq) = (p.ln(), (-p).ln_1p());
        let pmf: Vec<f64> = (first..=last)
            .map(|i| {
                let i = i as f64;
                (ln_n - libm::lgamma(i + 1.0) - libm::lgamma(nf - i + 1.0) + i * lp + (nf - i) * lq)
                    .exp()
            })
            .collect();
        let total: f64 = pmf.iter().sum();
        let mut running = 0.0;
        let cumulative = pmf
            .iter()
            .map(|x| {
                running += x / total;
                running
            })
            .collect();
        Self {
            first,
            last,
            cumulative,
        }
    }

    /// B(i).
    fn at(&self, i: u64) -> f64 {
        if i < self.first {
            0.0
        } else if i > self.last {
            1.0
        } else {
            self.cumulative[(i - self.first) as usize]
        }
    }
}

/// A quantile with its distribution-free 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantileEstimate {
    /// The type-7 sample quantile.
    pub value: f64,
    /// [x₍ₗ₎, x₍ᵤ₎], absent when the sample is too small.
    pub interval_95: Option<Interval>,
}

/// p50, p95, p99 and max of one metric over a campaign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricSummary {
    /// Values summarised.
    pub count: u64,
    /// Median (no interval).
    pub p50: f64,
    /// 95th percentile.
    pub p95: QuantileEstimate,
    /// 99th percentile.
    pub p99: QuantileEstimate,
    /// Largest value.
    pub max: f64,
}

fn estimate(sorted_tail: &[f64], n: u64, p: f64) -> Option<QuantileEstimate> {
    // `sorted_tail` holds the largest values x₍ₙ₋ₘ₊₁₎ … x₍ₙ₎, m = its length.
    let m = sorted_tail.len() as u64;
    estimate_by_rank(n, p, |r| {
        // 1-based rank r of the whole sample.
        let from = n - m + 1;
        (r >= from && r <= n).then(|| sorted_tail[(r - from) as usize])
    })
}

/// The 1-based ranks the type-7 p-quantile of n values reads: ⌊h⌋ + 1 and,
/// when there is one, the next, h = (n − 1)p.
pub(crate) fn type7_ranks(n: u64, p: f64) -> (u64, Option<u64>) {
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as u64 + 1;
    (lo, (lo < n).then_some(lo + 1))
}

/// The p-quantile of n values (n ≥ 1) with its interval, from `rank` (the
/// value x₍ᵣ₎ of 1-based rank r, `None` where unknown).
pub(crate) fn estimate_by_rank(
    n: u64,
    p: f64,
    rank: impl Fn(u64) -> Option<f64>,
) -> Option<QuantileEstimate> {
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as u64 + 1;
    let frac = h - h.floor();
    let x = rank(lo)?;
    let value = match rank(lo + 1) {
        Some(next) => x + frac * (next - x),
        None => x,
    };
    let interval_95 = match order_statistic_ranks(n, p, 0.95) {
        Some((l, u)) => Some(Interval {
            low: rank(l)?,
            high: rank(u)?,
        }),
        None => None,
    };
    Some(QuantileEstimate { value, interval_95 })
}

/// Summarises `values` (NaN left out); `None` if none is left.
pub fn summarize(values: &[f64]) -> Option<MetricSummary> {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as u64;
    Some(MetricSummary {
        count: n,
        p50: quantile_sorted(&sorted, 0.5)?,
        p95: estimate(&sorted, n, 0.95)?,
        p99: estimate(&sorted, n, 0.99)?,
        max: *sorted.last()?,
    })
}

/// An f64 ordered by `total_cmp`, for the heap.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ordered(f64);

impl Eq for Ordered {}

impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The largest values of a campaign of known size n, as many as its p95, p99,
/// max and their intervals need: memory ∝ (1 − 0.95)·n, not n. NaN values are
/// left out (and the campaign size is then the count of the others: give
/// [`UpperTail::new`] the number of values that will not be NaN, e.g. of completed runs,
/// or use [`summarize`]).
#[derive(Debug, Clone)]
pub struct UpperTail {
    n: u64,
    keep: usize,
    seen: u64,
    heap: BinaryHeap<Reverse<Ordered>>,
}

impl UpperTail {
    /// For a campaign that will add `n` values.
    pub fn new(n: u64) -> Self {
        // The lowest rank any estimate reads: the p95 interval's lower rank, or the
        // type-7 rank ⌊(n − 1)·0.95⌋ + 1 when the interval is absent.
        let type7 = ((n.saturating_sub(1)) as f64 * 0.95).floor() as u64 + 1;
        let lowest = order_statistic_ranks(n, 0.95, 0.95).map_or(type7, |(l, _)| l.min(type7));
        let keep = (n + 1).saturating_sub(lowest.max(1)) as usize;
        Self {
            n,
            keep: keep.max(1),
            seen: 0,
            heap: BinaryHeap::with_capacity(keep.max(1) + 1),
        }
    }

    /// Takes one value.
    pub fn add(&mut self, x: f64) {
        if x.is_nan() {
            return;
        }
        self.seen += 1;
        self.heap.push(Reverse(Ordered(x)));
        if self.heap.len() > self.keep {
            self.heap.pop();
        }
    }

    /// Adds another shard's values (of the same campaign).
    pub fn merge(&mut self, other: &Self) {
        self.seen += other.seen;
        for v in &other.heap {
            self.heap.push(*v);
            if self.heap.len() > self.keep {
                self.heap.pop();
            }
        }
    }

    /// Values kept.
    pub fn kept(&self) -> usize {
        self.heap.len()
    }

    /// p95, p99 (with intervals) and max, once all `n` values are in (`None`
    /// before, or for an empty campaign).
    pub fn summary(&self) -> Option<(QuantileEstimate, QuantileEstimate, f64)> {
        if self.seen != self.n || self.n == 0 {
            return None;
        }
        let mut tail: Vec<f64> = self.heap.iter().map(|Reverse(Ordered(x))| *x).collect();
        tail.sort_by(f64::total_cmp);
        Some((
            estimate(&tail, self.n, 0.95)?,
            estimate(&tail, self.n, 0.99)?,
            *tail.last()?,
        ))
    }
}

/// Φ⁻¹ at (1 + confidence)/2: the z of a two-sided interval.
pub fn two_sided_z(confidence: f64) -> f64 {
    normal_quantile(0.5 * (1.0 + confidence))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// No failures: the interval starts at 0 exactly (not at a rounding residue
    /// such as 7e-18); all failures: it ends at 1 exactly. The other end is
    /// z²/(n + z²) from the closed form.
    #[test]
    fn wilson_ends_are_exact_at_no_and_all_failures() {
        for n in [1_u64, 3, 20, 100, 2000, 1_000_000] {
            let none = wilson_interval(0, n, Z_95).unwrap();
            let all = wilson_interval(n, n, Z_95).unwrap();
            let edge = Z_95 * Z_95 / (n as f64 + Z_95 * Z_95);
            assert_eq!(none.low, 0.0, "0/{n}: {none:?}");
            assert_eq!(all.high, 1.0, "{n}/{n}: {all:?}");
            assert!((none.high - edge).abs() < 1e-12, "0/{n}: {none:?}");
            assert!((all.low - (1.0 - edge)).abs() < 1e-12, "{n}/{n}: {all:?}");
        }
        // One failure is not the zero case: its lower end is positive.
        assert!(wilson_interval(1, 20, Z_95).unwrap().low > 0.0);
        assert!(wilson_interval(19, 20, Z_95).unwrap().high < 1.0);
    }

    /// Newcombe (1998), Statistics in Medicine 17:857–872, Table I, method 3
    /// (Wilson score interval without continuity correction), to 4 decimals.
    #[test]
    fn wilson_matches_newcombes_published_intervals() {
        for (f, n, low, high) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let i = wilson_interval(f, n, Z_95).unwrap();
            assert!((i.low - low).abs() < 5e-5, "{f}/{n}: {i:?}");
            assert!((i.high - high).abs() < 5e-5, "{f}/{n}: {i:?}");
        }
        // All failures mirrors none; the ends stay in [0, 1].
        let all = wilson_interval(20, 20, Z_95).unwrap();
        assert!(
            (all.low - (1.0 - 0.1611)).abs() < 5e-5 && all.high == 1.0,
            "{all:?}"
        );
        assert_eq!(wilson_interval(0, 0, Z_95), None);
        assert_eq!(wilson_interval(3, 2, Z_95), None);
        assert_eq!(wilson_interval(0, 20, Z_95).unwrap().low, 0.0);
        assert!((two_sided_z(0.95) - Z_95).abs() < 1e-15);
    }

    #[test]
    fn failure_counts_stream_and_merge() {
        let mut a = FailureCount::default();
        assert_eq!(a.probability(), None);
        assert_eq!(a.wilson_95(), None);
        for k in 0..263 {
            a.add(k < 81);
        }
        assert_eq!((a.runs, a.failures), (263, 81));
        assert_eq!(a.probability(), Some(81.0 / 263.0));
        let mut b = FailureCount::default();
        b.add(true);
        b.add(false);
        a.merge(&b);
        assert_eq!((a.runs, a.failures), (265, 82));
        assert_eq!(a.wilson_95(), wilson_interval(82, 265, Z_95));
    }

    #[test]
    fn moments_stream_merge_and_skip_nan() {
        let xs = [3.0, -1.0, 4.0, 1.5, 9.0, 2.5];
        let mut all = Moments::default();
        assert_eq!(
            (all.mean(), all.variance(), all.min(), all.max()),
            (None, None, None, None)
        );
        xs.iter().for_each(|&x| all.add(x));
        all.add(f64::NAN);
        let mean = xs.iter().sum::<f64>() / 6.0;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / 5.0;
        assert!((all.mean().unwrap() - mean).abs() < 1e-15);
        assert!((all.variance().unwrap() - var).abs() < 1e-14);
        assert_eq!(
            (all.min(), all.max(), all.count, all.nan_count),
            (Some(-1.0), Some(9.0), 6, 1)
        );
        let (mut a, mut b) = (Moments::default(), Moments::default());
        xs[..2].iter().for_each(|&x| a.add(x));
        xs[2..].iter().for_each(|&x| b.add(x));
        b.add(f64::NAN);
        a.merge(&b);
        assert!((a.mean().unwrap() - mean).abs() < 1e-15);
        assert!((a.variance().unwrap() - var).abs() < 1e-14);
        assert_eq!(
            (a.min(), a.max(), a.count, a.nan_count),
            (Some(-1.0), Some(9.0), 6, 1)
        );
        let mut empty = Moments::default();
        empty.add(f64::NAN);
        empty.merge(&a);
        assert_eq!(
            (empty.count, empty.nan_count, empty.max()),
            (6, 2, Some(9.0))
        );
        let mut c = a;
        c.merge(&Moments {
            nan_count: 3,
            ..Moments::default()
        });
        assert_eq!((c.count, c.nan_count, c.mean()), (6, 4, a.mean()));
        let mut one = Moments::default();
        one.add(2.0);
        assert_eq!((one.variance(), one.mean()), (None, Some(2.0)));
    }

    #[test]
    fn type7_quantiles_are_numpys() {
        let sorted = [1.0, 2.0, 4.0, 8.0, 16.0];
        // numpy.quantile([1, 2, 4, 8, 16], [0, .5, .95, .99, 1, .3]).
        assert_eq!(quantile_sorted(&sorted, 0.0), Some(1.0));
        assert_eq!(quantile_sorted(&sorted, 0.5), Some(4.0));
        assert!((quantile_sorted(&sorted, 0.95).unwrap() - 14.4).abs() < 1e-12);
        assert!((quantile_sorted(&sorted, 0.99).unwrap() - 15.68).abs() < 1e-12);
        assert_eq!(quantile_sorted(&sorted, 1.0), Some(16.0));
        assert!((quantile_sorted(&sorted, 0.3).unwrap() - 2.4).abs() < 1e-12);
        assert_eq!(quantile_sorted(&[], 0.5), None);
        assert_eq!(quantile_sorted(&sorted, 1.5), None);
        assert_eq!(quantile_sorted(&[7.0], 0.99), Some(7.0));
    }

    /// P(Binomial(n, p) ≤ i) as 1 − the upper tail summed term by term from pⁿ (an
    /// independent reference for p ≥ 1/2 and moderate n).
    fn binomial_cdf_naive(n: u64, p: f64, i: u64) -> f64 {
        let mut term = p.powi(n as i32);
        let mut upper = 0.0;
        for j in (i + 1..=n).rev() {
            upper += term;
            term *= j as f64 / (n - j + 1) as f64 * (1.0 - p) / p;
        }
        1.0 - upper
    }

    #[test]
    fn order_statistic_ranks_are_the_textbook_ones() {
        // The median of 100 values: [x(40), x(61)] (Conover, Practical Nonparametric
        // Statistics, the 95 % interval for the median).
        assert_eq!(order_statistic_ranks(100, 0.5, 0.95), Some((40, 61)));
        for (n, p) in [
            (100, 0.95),
            (400, 0.99),
            (1000, 0.95),
            (72, 0.95),
            (500, 0.99),
            (368, 0.99),
        ] {
            let (l, u) = order_statistic_ranks(n, p, 0.95).unwrap();
            let b = |i: u64| binomial_cdf_naive(n, p, i);
            assert!(b(l - 1) <= 0.025 && b(l) > 0.025, "n {n} p {p}: l {l}");
            assert!(
                b(u - 1) >= 0.975 && (u < 2 || b(u - 2) < 0.975),
                "n {n} p {p}: u {u}"
            );
            assert!(b(u - 1) - b(l - 1) >= 0.95);
        }
        // Too few values for an upper end: 1 − p^n < 97.5 % below n = 72 (p95), 368 (p99).
        assert_eq!(order_statistic_ranks(71, 0.95, 0.95), None);
        assert_eq!(order_statistic_ranks(367, 0.99, 0.95), None);
        assert_eq!(order_statistic_ranks(0, 0.5, 0.95), None);
        assert_eq!(order_statistic_ranks(10, 0.0, 0.95), None);
        assert_eq!(order_statistic_ranks(10, 0.5, 1.0), None);
        assert_eq!(order_statistic_ranks(100, 0.5, 0.0), None);
        assert_eq!(order_statistic_ranks(1_000_000, 0.5, 1.0), None);
        assert!(
            inside_unit_interval(0.5) && !inside_unit_interval(0.0) && !inside_unit_interval(1.0)
        );
        // Large n: the ranks sit about 1.96 σ either side of n·p.
        let (l, u) = order_statistic_ranks(1_000_000, 0.99, 0.95).unwrap();
        let sd = (1e6f64 * 0.99 * 0.01).sqrt();
        assert!((l as f64 - (990_000.0 - 1.96 * sd)).abs() < 3.0, "{l}");
        assert!((u as f64 - (990_000.0 + 1.96 * sd)).abs() < 3.0, "{u}");
    }

    /// The interval covers the true quantile of U(0, 1) in at least 95 % of 2000 trials
    /// (less 3 standard errors), and not in all of them.
    #[test]
    fn quantile_intervals_cover_the_true_quantile() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (n, p) in [(200usize, 0.95), (1000, 0.99)] {
            let trials = 2000;
            let mut covered = 0;
            for _ in 0..trials {
                let xs: Vec<f64> = (0..n)
                    .map(|_| crate::distributions::unit_open(rng.next_u64()))
                    .collect();
                let s = summarize(&xs).unwrap();
                let est = if p == 0.95 { s.p95 } else { s.p99 };
                let i = est.interval_95.unwrap();
                assert!(i.low <= est.value && est.value <= i.high);
                covered += usize::from(i.low <= p && p <= i.high);
            }
            let rate = covered as f64 / trials as f64;
            let se = (0.95f64 * 0.05 / trials as f64).sqrt();
            assert!(rate >= 0.95 - 3.0 * se && rate < 1.0, "n {n} p {p}: {rate}");
        }
    }

    #[test]
    fn summaries_and_the_upper_tail_agree() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in [1u64, 2, 10, 59, 100, 1000, 5000] {
            let xs: Vec<f64> = (0..n)
                .map(|_| crate::distributions::unit_open(rng.next_u64()) * 10.0)
                .collect();
            let full = summarize(&xs).unwrap();
            let mut sorted = xs.clone();
            sorted.sort_by(f64::total_cmp);
            assert_eq!(full.count, n);
            assert_eq!(full.max, sorted[n as usize - 1]);
            assert_eq!(Some(full.p50), quantile_sorted(&sorted, 0.5));
            assert_eq!(Some(full.p95.value), quantile_sorted(&sorted, 0.95));
            assert_eq!(Some(full.p99.value), quantile_sorted(&sorted, 0.99));
            match order_statistic_ranks(n, 0.95, 0.95) {
                Some((l, u)) => assert_eq!(
                    full.p95.interval_95,
                    Some(Interval {
                        low: sorted[l as usize - 1],
                        high: sorted[u as usize - 1]
                    })
                ),
                None => assert_eq!(full.p95.interval_95, None),
            }
            // Streamed in two shards.
            let mut a = UpperTail::new(n);
            let mut b = UpperTail::new(n);
            assert_eq!(a.summary(), None);
            let half = xs.len() / 2;
            xs[..half].iter().for_each(|&x| a.add(x));
            xs[half..].iter().for_each(|&x| b.add(x));
            a.add(f64::NAN);
            a.merge(&b);
            assert_eq!(a.summary(), Some((full.p95, full.p99, full.max)), "n {n}");
            if n >= 1000 {
                assert!(a.kept() < n as usize / 10, "n {n}: kept {}", a.kept());
            }
        }
        assert_eq!(summarize(&[f64::NAN]), None);
        assert_eq!(summarize(&[1.0, f64::NAN, 3.0]).unwrap().count, 2);
        assert_eq!(UpperTail::new(0).summary(), None);
    }
}
