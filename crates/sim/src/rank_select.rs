//! Exact order statistics of a campaign in memory independent of its size:
//! radix selection over a source of values that can be read again.
//!
//! Each f64 maps to the u64 key that orders as `f64::total_cmp` does ([`key`]:
//! all bits flipped for a negative sign, else the sign bit flipped), so the
//! r-th smallest value is the value of the r-th smallest key. The keys are
//! found a byte at a time, in [`PASSES`] (8) reads of the source:
//!
//! 1. the first read counts n and the histogram of the keys' top byte;
//!    n gives the 1-based ranks needed (for a [`MetricSummary`]: the type-7
//!    ranks of p50, p95, p99 and their neighbours, the order-statistic
//!    interval ranks of p95 and p99, the max n), and the histogram's running
//!    sum the bucket holding each rank and its rank within the bucket;
//! 2. each later read counts, of the values whose key starts with a bucket
//!    holding a needed rank, the next byte, and so on: after the eighth
//!    read every needed rank's key, hence its value, is known bit for bit.
//!
//! ## Memory
//!
//! Per channel (metric), one 256-entry u32 histogram per bucket still
//! holding a needed rank (at most one per rank): 1 KiB each, whatever the
//! number of values. (16-bit digits would halve the reads but cost 256 KiB a
//! histogram, tens of MB over ten metrics.) NaN values are left out, as
//! [`summarize`] leaves them out, and the results are the same bits as
//! `summarize`'s: the same ranks read through the same formulas.
//!
//! [`summarize`]: crate::stats::summarize

use crate::stats::{estimate_by_rank, order_statistic_ranks, type7_ranks, MetricSummary};

/// Bits found per read.
const DIGIT_BITS: u32 = 8;

/// Reads of the source: 64 bits, 8 at a time.
pub const PASSES: u32 = 64 / DIGIT_BITS;

/// Buckets of a histogram.
const BUCKETS: usize = 1 << DIGIT_BITS;

/// The u64 that orders as `x` does under `f64::total_cmp`.
pub fn key(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits ^ (1 << 63)
    }
}

/// The f64 of a [`key`].
pub fn value_of_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k ^ (1 << 63) } else { !k })
}

/// One needed rank on its way to its key.
#[derive(Debug, Clone, Copy)]
struct Target {
    /// The 1-based rank among all values.
    rank: u64,
    /// The key's bits found so far.
    prefix: u64,
    /// Its 1-based rank among the values whose key starts with `prefix`.
    within: u64,
}

/// One channel's state between reads.
#[derive(Debug, Clone, Default)]
struct Channel {
    n: u64,
    targets: Vec<Target>,
    /// The distinct prefixes of the targets, ascending, and their histograms
    /// of the next digit.
    groups: Vec<(u64, Vec<u32>)>,
}

impl Channel {
    /// Counts `k` in the read `pass` (0-based).
    fn count(&mut self, pass: u32, k: u64) {
        let shift = 64 - DIGIT_BITS * (pass + 1);
        let digit = ((k >> shift) as usize) & (BUCKETS - 1);
        if pass == 0 {
            self.n += 1;
            self.groups[0].1[digit] += 1;
            return;
        }
        let prefix = k >> (shift + DIGIT_BITS);
        if let Ok(g) = self.groups.binary_search_by_key(&prefix, |(p, _)| *p) {
            self.groups[g].1[digit] += 1;
        }
    }

    /// After the read `pass`: moves each target one digit on, then sets up the
    /// next read's histograms.
    fn advance(&mut self, pass: u32, ranks: &dyn Fn(u64) -> Vec<u64>) {
        if pass == 0 {
            let mut r = ranks(self.n);
            r.sort_unstable();
            r.dedup();
            self.targets = r
                .into_iter()
                .filter(|&r| r >= 1 && r <= self.n)
                .map(|rank| Target {
                    rank,
                    prefix: 0,
                    within: rank,
                })
                .collect();
        }
        for t in &mut self.targets {
            let g = self
                .groups
                .binary_search_by_key(&t.prefix, |(p, _)| *p)
                .expect("each target's prefix has its group");
            let hist = &self.groups[g].1;
            let mut below = 0u64;
            for (digit, &c) in hist.iter().enumerate() {
                let c = u64::from(c);
                if t.within <= below + c {
                    t.prefix = (t.prefix << DIGIT_BITS) | digit as u64;
                    t.within -= below;
                    break;
                }
                below += c;
            }
        }
        let mut prefixes: Vec<u64> = self.targets.iter().map(|t| t.prefix).collect();
        prefixes.dedup();
        self.groups = if pass + 1 < PASSES {
            prefixes
                .into_iter()
                .map(|p| (p, vec![0; BUCKETS]))
                .collect()
        } else {
            Vec::new()
        };
    }

    /// The value of 1-based rank r, if it was a target.
    fn value(&self, r: u64) -> Option<f64> {
        self.targets
            .binary_search_by_key(&r, |t| t.rank)
            .ok()
            .map(|i| value_of_key(self.targets[i].prefix))
    }
}

/// The values of given ranks in each of `channels` streams, found in
/// [`PASSES`] reads of `source`.
///
/// `source` is called once per read and must hand every value to its visitor
/// as `(channel, value)`, the same values each time (their order is free).
/// `ranks` gives, from a channel's count n of non-NaN values, the 1-based
/// ranks wanted (any order, repeats allowed; those outside 1..=n are
/// dropped). The result is, per channel, n and a lookup of the wanted ranks.
pub fn select_ranks<E, S>(
    channels: usize,
    ranks: &dyn Fn(u64) -> Vec<u64>,
    mut source: S,
) -> Result<Vec<Selected>, E>
where
    S: FnMut(&mut dyn FnMut(usize, f64)) -> Result<(), E>,
{
    let mut state: Vec<Channel> = (0..channels)
        .map(|_| Channel {
            groups: vec![(0, vec![0; BUCKETS])],
            ..Channel::default()
        })
        .collect();
    for pass in 0..PASSES {
        if pass > 0 && state.iter().all(|c| c.groups.is_empty()) {
            break;
        }
        source(&mut |channel, x| {
            if !x.is_nan() {
                state[channel].count(pass, key(x));
            }
        })?;
        for c in &mut state {
            c.advance(pass, ranks);
        }
    }
    Ok(state.into_iter().map(Selected).collect())
}

/// One channel's selected ranks.
#[derive(Debug, Clone)]
pub struct Selected(Channel);

impl Selected {
    /// Values counted (NaN excluded).
    pub fn count(&self) -> u64 {
        self.0.n
    }

    /// The value of 1-based rank r, if it was asked for.
    pub fn rank(&self, r: u64) -> Option<f64> {
        self.0.value(r)
    }
}

/// The ranks a [`MetricSummary`] of n values reads (see the module doc).
pub fn summary_ranks(n: u64) -> Vec<u64> {
    if n == 0 {
        return Vec::new();
    }
    let mut r = vec![n];
    for p in [0.5, 0.95, 0.99] {
        let (lo, next) = type7_ranks(n, p);
        r.push(lo);
        r.extend(next);
    }
    for p in [0.95, 0.99] {
        if let Some((l, u)) = order_statistic_ranks(n, p, 0.95) {
            r.extend([l, u]);
        }
    }
    r
}

/// The summary of a channel selected at [`summary_ranks`]: the same bits as
/// [`crate::stats::summarize`] of its values; `None` for no values.
pub fn summary_of(s: &Selected) -> Option<MetricSummary> {
    let n = s.count();
    if n == 0 {
        return None;
    }
    let rank = |r: u64| (r <= n).then(|| s.rank(r)).flatten();
    // p50 as `quantile_sorted` forms it.
    let h = (n - 1) as f64 * 0.5;
    let lo = h.floor() as u64 + 1;
    let frac = h - h.floor();
    let x = rank(lo)?;
    let p50 = match rank(lo + 1) {
        Some(next) => x + frac * (next - x),
        None => x,
    };
    Some(MetricSummary {
        count: n,
        p50,
        p95: estimate_by_rank(n, 0.95, rank)?,
        p99: estimate_by_rank(n, 0.99, rank)?,
        max: rank(n)?,
    })
}

/// The summaries of `channels` streams (see [`select_ranks`] for `source`).
pub fn summarize_streams<E, S>(channels: usize, source: S) -> Result<Vec<Option<MetricSummary>>, E>
where
    S: FnMut(&mut dyn FnMut(usize, f64)) -> Result<(), E>,
{
    Ok(select_ranks(channels, &summary_ranks, source)?
        .iter()
        .map(summary_of)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::summarize;
    use proptest::prelude::*;

    #[test]
    fn keys_order_as_total_cmp_and_invert() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            5e-324,
            1.0,
            f64::MAX,
            f64::INFINITY,
        ];
        for w in xs.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} {}", w[0], w[1]);
        }
        for x in xs {
            assert_eq!(value_of_key(key(x)).to_bits(), x.to_bits());
        }
        assert_eq!(key(0.0), 1 << 63);
        assert_eq!(key(-0.0), (1 << 63) - 1);
    }

    fn streamed(xs: &[f64]) -> Option<MetricSummary> {
        let mut reads = 0;
        let out = summarize_streams::<(), _>(1, |visit| {
            reads += 1;
            xs.iter().for_each(|&x| visit(0, x));
            Ok(())
        })
        .unwrap();
        assert!(reads <= PASSES);
        out[0]
    }

    /// Bit for bit, since PartialEq would equate 0.0 and −0.0.
    fn bits(s: Option<MetricSummary>) -> String {
        format!(
            "{:?}",
            s.map(|s| {
                let q = |e: crate::stats::QuantileEstimate| {
                    (
                        e.value.to_bits(),
                        e.interval_95.map(|i| (i.low.to_bits(), i.high.to_bits())),
                    )
                };
                (
                    s.count,
                    s.p50.to_bits(),
                    q(s.p95),
                    q(s.p99),
                    s.max.to_bits(),
                )
            })
        )
    }

    #[test]
    fn small_and_degenerate_samples_match_the_sorting_summary() {
        let cases: Vec<Vec<f64>> = vec![
            vec![],
            vec![f64::NAN],
            vec![2.5],
            vec![-0.0],
            vec![0.0, -0.0],
            vec![-0.0, 0.0, -0.0],
            vec![3.0; 500],
            vec![1.0, f64::NAN, -2.0],
            (0..1000).map(|i| f64::from(i % 7) - 3.0).collect(),
            (0..400)
                .map(|i| 1.0 + f64::from(i) * f64::EPSILON)
                .collect(),
        ];
        for xs in cases {
            assert_eq!(bits(streamed(&xs)), bits(summarize(&xs)), "{xs:?}");
        }
    }

    #[test]
    fn channels_are_selected_independently_in_one_set_of_reads() {
        let a: Vec<f64> = (0..300).map(|i| f64::from(i) * 0.5).collect();
        let b: Vec<f64> = (0..90).map(|i| -f64::from(i)).collect();
        let out = summarize_streams::<(), _>(3, |visit| {
            a.iter().for_each(|&x| visit(0, x));
            b.iter().for_each(|&x| visit(2, x));
            Ok(())
        })
        .unwrap();
        assert_eq!(bits(out[0]), bits(summarize(&a)));
        assert_eq!(out[1], None);
        assert_eq!(bits(out[2]), bits(summarize(&b)));
    }

    #[test]
    fn a_failing_read_is_the_error() {
        let e = summarize_streams(1, |_| Err("gone")).unwrap_err();
        assert_eq!(e, "gone");
    }

    /// Values with many ties, both zeros, both signs, NaN and extremes.
    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => (-20i32..20).prop_map(|i| f64::from(i) * 0.25),
            2 => any::<f64>(),
            1 => Just(-0.0),
            1 => Just(0.0),
            1 => Just(f64::NAN),
            1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(5e-324)],
        ]
    }

    proptest! {
        #[test]
        fn streaming_summaries_are_the_sorting_ones_bit_for_bit(
            xs in prop::collection::vec(value(), 0..1200),
        ) {
            prop_assert_eq!(bits(streamed(&xs)), bits(summarize(&xs)));
        }

        #[test]
        fn any_wanted_rank_is_the_sorted_value(
            xs in prop::collection::vec(value(), 1..300),
            picks in prop::collection::vec(0.0f64..1.0, 1..20),
        ) {
            let mut sorted: Vec<f64> = xs.iter().copied().filter(|x| !x.is_nan()).collect();
            sorted.sort_by(f64::total_cmp);
            let n = sorted.len() as u64;
            let wanted: Vec<u64> = picks.iter().map(|p| 1 + (p * n as f64) as u64).collect();
            let w = wanted.clone();
            let s = select_ranks::<(), _>(1, &move |_| w.clone(), |visit| {
                xs.iter().for_each(|&x| visit(0, x));
                Ok(())
            }).unwrap();
            prop_assert_eq!(s[0].count(), n);
            for r in wanted {
                let got = s[0].rank(r).map(f64::to_bits);
                let expected = sorted.get(r as usize - 1).map(|x| x.to_bits());
                prop_assert_eq!(got, expected, "rank {}", r);
            }
        }
    }
}
