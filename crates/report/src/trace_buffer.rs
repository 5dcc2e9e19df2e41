//! What the figures of a run are drawn from: the recorded samples, in bounded memory.
//!
//! Up to [`RAW_SAMPLES`] recorded samples (65.5 s at 1 kHz: every built-in preset) are kept
//! as they are, and the figures are drawn from every one of them. Beyond, each trace (each
//! of the 27 plotted quantities: η, r, e, u, Δ̂, Δ, w per axis and the six rotor speeds) is
//! reduced to min/max-preserving buckets: the run is cut into [`MIN_BUCKETS`] to
//! 2·[`MIN_BUCKETS`] equal runs of consecutive samples (2^k samples each, doubling as the run
//! grows), and each bucket keeps its first, lowest, highest and last sample. With at least
//! 2048 buckets across a plot at most 800 pixels wide, every pixel column still sees its
//! extremes (the figures' own decimation keeps the first, lowest, highest and last point of
//! each column), so peaks and envelopes look as drawn from all samples; only the points
//! between them are gone. Memory: at most 27 × 4096 × 4 points, under 8 MB, however long the
//! run.

use hexadob_sim::Sample;

/// Samples kept as they are before the traces are reduced to buckets.
pub const RAW_SAMPLES: usize = 1 << 16;

/// Fewest buckets per trace once reduced (the count stays below twice this).
pub const MIN_BUCKETS: usize = 2048;

/// The plotted quantities of a sample, in the order of [`values`].
const CHANNELS: usize = 27;

/// One plotted quantity of the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Attitude η, deg, axis 0..3.
    Eta(usize),
    /// Reference r, deg.
    Ref(usize),
    /// Tracking error η − r, deg.
    Err(usize),
    /// Input u.
    U(usize),
    /// Estimate Δ̂.
    DeltaHat(usize),
    /// True total disturbance Δ.
    Delta(usize),
    /// External disturbance w.
    W(usize),
    /// Rotor speed, rad/s, rotor 0..6.
    Rotor(usize),
}

impl Channel {
    /// Position in [`values`] (an axis or rotor beyond its range maps to the last one).
    fn index(self) -> usize {
        let (group, i, n) = match self {
            Channel::Eta(i) => (0, i, 3),
            Channel::Ref(i) => (3, i, 3),
            Channel::Err(i) => (6, i, 3),
            Channel::U(i) => (9, i, 3),
            Channel::DeltaHat(i) => (12, i, 3),
            Channel::Delta(i) => (15, i, 3),
            Channel::W(i) => (18, i, 3),
            Channel::Rotor(i) => (21, i, 6),
        };
        group + i.min(n - 1)
    }
}

/// The 27 plotted values of a sample.
fn values(s: &Sample) -> [f64; CHANNELS] {
    let mut v = [0.0; CHANNELS];
    let groups = [
        &s.eta_deg,
        &s.ref_deg,
        &s.err_deg,
        &s.u,
        &s.delta_hat,
        &s.delta,
        &s.w,
    ];
    for (g, values) in groups.iter().enumerate() {
        v[3 * g..3 * g + 3].copy_from_slice(&values[..]);
    }
    for (slot, speed) in v[21..].iter_mut().zip(s.rotor_speed_rad_s.iter()) {
        *slot = *speed;
    }
    v
}

/// A kept sample of one trace: its number in the run, time and value.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    index: u64,
    t_s: f64,
    y: f64,
}

/// The first, lowest, highest and last sample of a run of consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bucket {
    first: Point,
    min: Point,
    max: Point,
    last: Point,
}

impl Bucket {
    fn new(p: Point) -> Self {
        Bucket {
            first: p,
            min: p,
            max: p,
            last: p,
        }
    }

    fn add(&mut self, p: Point) {
        if p.y < self.min.y || self.min.y.is_nan() {
            self.min = p;
        }
        if p.y > self.max.y || self.max.y.is_nan() {
            self.max = p;
        }
        self.last = p;
    }

    /// `self` followed by `next`.
    fn merged(self, next: Bucket) -> Bucket {
        let mut b = self;
        b.add(next.min);
        b.add(next.max);
        b.last = next.last;
        b
    }

    /// Its distinct points in time order.
    fn points(&self, out: &mut Vec<Point>) {
        let mut picks = [self.first, self.min, self.max, self.last];
        picks.sort_by_key(|p| p.index);
        for p in picks {
            if out.last().is_none_or(|q| q.index != p.index) {
                out.push(p);
            }
        }
    }
}

/// Buckets of 2^k samples per trace.
#[derive(Debug, Clone)]
struct Buckets {
    width: u64,
    traces: Vec<Vec<Bucket>>,
}

impl Buckets {
    fn add(&mut self, index: u64, t_s: f64, v: &[f64; CHANNELS]) {
        let bucket = (index / self.width) as usize;
        for (trace, &y) in self.traces.iter_mut().zip(v) {
            let p = Point { index, t_s, y };
            match trace.get_mut(bucket) {
                Some(b) => b.add(p),
                None => trace.push(Bucket::new(p)),
            }
        }
        if self.traces[0].len() >= 2 * MIN_BUCKETS {
            for trace in &mut self.traces {
                *trace = trace
                    .chunks(2)
                    .map(|pair| match pair {
                        [a, b] => a.merged(*b),
                        [a] => *a,
                        _ => unreachable!("chunks(2) yields one or two"),
                    })
                    .collect();
            }
            self.width *= 2;
        }
    }
}

/// The recorded samples of a run as the figures need them, in bounded memory (module doc).
#[derive(Debug, Clone, Default)]
pub struct TraceBuffer {
    raw: Vec<Sample>,
    buckets: Option<Buckets>,
    count: u64,
}

impl TraceBuffer {
    /// An empty buffer.
    pub fn new() -> Self {
        Self::default()
    }

    /// The buffer of these samples.
    #[cfg(test)]
    pub fn of(samples: &[Sample]) -> Self {
        let mut b = Self::new();
        for s in samples {
            b.push(s);
        }
        b
    }

    /// Adds the next recorded sample.
    pub fn push(&mut self, s: &Sample) {
        let index = self.count;
        self.count += 1;
        if let Some(buckets) = &mut self.buckets {
            buckets.add(index, s.t_s, &values(s));
            return;
        }
        if self.raw.len() < RAW_SAMPLES {
            self.raw.push(*s);
            return;
        }
        // The first sample past the raw limit: reduce what is kept to buckets of the width
        // that gives between MIN_BUCKETS and twice that.
        let mut width = 1u64;
        while (self.count).div_ceil(width) >= 2 * MIN_BUCKETS as u64 {
            width *= 2;
        }
        let mut buckets = Buckets {
            width,
            traces: (0..CHANNELS)
                .map(|_| Vec::with_capacity(2 * MIN_BUCKETS))
                .collect(),
        };
        for (k, r) in self.raw.iter().enumerate() {
            buckets.add(k as u64, r.t_s, &values(r));
        }
        buckets.add(index, s.t_s, &values(s));
        self.raw = Vec::new();
        self.buckets = Some(buckets);
    }

    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Whether the traces were reduced to buckets (the run had more than [`RAW_SAMPLES`]).
    pub fn is_reduced(&self) -> bool {
        self.buckets.is_some()
    }

    /// The times and values of one trace: every sample, or the buckets' kept points.
    pub fn trace(&self, channel: Channel) -> (Vec<f64>, Vec<f64>) {
        let c = channel.index();
        match &self.buckets {
            None => (
                self.raw.iter().map(|s| s.t_s).collect(),
                self.raw.iter().map(|s| values(s)[c]).collect(),
            ),
            Some(b) => {
                let mut points = Vec::with_capacity(4 * b.traces[c].len());
                for bucket in &b.traces[c] {
                    bucket.points(&mut points);
                }
                (
                    points.iter().map(|p| p.t_s).collect(),
                    points.iter().map(|p| p.y).collect(),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: u64) -> Sample {
        let t = k as f64 * 1e-3;
        // A slow sine with a one-sample spike every 100 003 samples.
        let spike = if k % 100_003 == 50_000 { 1000.0 } else { 0.0 };
        let y = (t * 0.7).sin() + spike;
        Sample {
            t_s: t,
            eta_deg: [y, -y, 2.0 * y],
            ref_deg: [0.0; 3],
            err_deg: [y; 3],
            u: [t; 3],
            delta_hat: [0.0; 3],
            delta: [0.0; 3],
            w: [1.0; 3],
            rotor_speed_rad_s: [k as f64; 6].into(),
        }
    }

    #[test]
    fn short_runs_keep_every_sample() {
        let samples: Vec<Sample> = (0..RAW_SAMPLES as u64).map(sample).collect();
        let b = TraceBuffer::of(&samples);
        assert!(!b.is_reduced());
        let (t, y) = b.trace(Channel::Eta(1));
        assert_eq!(t, samples.iter().map(|s| s.t_s).collect::<Vec<_>>());
        assert_eq!(y, samples.iter().map(|s| s.eta_deg[1]).collect::<Vec<_>>());
        let (_, r) = b.trace(Channel::Rotor(5));
        assert_eq!(r[7], 7.0);
    }

    #[test]
    fn long_runs_keep_every_extreme_in_bounded_memory() {
        for n in [RAW_SAMPLES as u64 + 1, 400_000, 1_000_003] {
            let mut b = TraceBuffer::new();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..n {
                let s = sample(k);
                lo = lo.min(s.eta_deg[2]);
                hi = hi.max(s.eta_deg[2]);
                b.push(&s);
            }
            assert!(b.is_reduced());
            let (t, y) = b.trace(Channel::Eta(2));
            assert!(t.len() <= 4 * 2 * MIN_BUCKETS, "{} points", t.len());
            assert!(t.len() >= 2 * MIN_BUCKETS, "{} points", t.len());
            // In time order, first and last sample kept, global extremes (the spikes) kept.
            assert!(t.windows(2).all(|w| w[0] < w[1]));
            assert_eq!(t[0], 0.0);
            assert_eq!(*t.last().unwrap(), (n - 1) as f64 * 1e-3);
            assert_eq!(y.iter().copied().fold(f64::INFINITY, f64::min), lo);
            assert_eq!(y.iter().copied().fold(f64::NEG_INFINITY, f64::max), hi);
            let spikes = y.iter().filter(|v| **v > 500.0).count() as u64;
            assert_eq!(spikes, (n + 100_003 - 50_001) / 100_003);
            // Every kept point is a real sample of that trace.
            for (tk, yk) in t.iter().zip(&y) {
                let k = (tk / 1e-3).round() as u64;
                assert_eq!(sample(k).eta_deg[2], *yk);
            }
        }
    }
}
