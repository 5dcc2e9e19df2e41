//! A disturbance time series w(t_k) read from a file (`[[disturbance.series]]`): three
//! axes at strictly increasing times, linearly interpolated and held at its ends, parsed
//! from CSV with every error naming the line.

use hexadob_design::error::Num;
use nalgebra::Vector3;

use crate::error::{require_each, require_finite, SimError};

/// A time series w(t_k) (three axes) with strictly increasing times,
/// linearly interpolated and held at its ends.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    t_s: Vec<f64>,
    value: Vec<[f64; 3]>,
}

/// The header a CSV series must have.
pub const SERIES_CSV_HEADER: [&str; 4] = ["t_s", "w_phi", "w_theta", "w_psi"];

impl TimeSeries {
    /// A series from times (s, strictly increasing, finite) and values (finite).
    ///
    /// Errors name `series.t_s[k]`/`series.value[k]`, or `series` if empty or the lengths differ.
    pub fn new(t_s: Vec<f64>, value: Vec<[f64; 3]>) -> Result<Self, SimError> {
        if t_s.is_empty() {
            return Err(SimError::invalid(
                "series",
                "must have at least one sample, got none",
            ));
        }
        if t_s.len() != value.len() {
            return Err(SimError::invalid(
                "series",
                format!(
                    "must have as many values as times, got {} times and {} values",
                    t_s.len(),
                    value.len()
                ),
            ));
        }
        for (k, (&t, v)) in t_s.iter().zip(value.iter()).enumerate() {
            require_finite(&format!("series.t_s[{k}]"), t)?;
            require_each(&format!("series.value[{k}]"), v, require_finite)?;
            if k > 0 && t <= t_s[k - 1] {
                return Err(SimError::invalid(
                    format!("series.t_s[{k}]"),
                    format!(
                        "must be greater than the previous time {}, got {}",
                        Num(t_s[k - 1]),
                        Num(t)
                    ),
                ));
            }
        }
        Ok(Self { t_s, value })
    }

    /// Parses CSV text with header `t_s,w_phi,w_theta,w_psi` and one sample a line.
    ///
    /// Fields are separated by commas (no quoting) and may be padded with
    /// spaces; `\n` or `\r\n` line ends; blank lines and lines starting with
    /// `#` are skipped (but counted for line numbers). Errors ([`SimError::BadSeries`]) name the line (1-based) and
    /// the reason: wrong header, wrong column count, a field that is not a
    /// number or not finite, a time not greater than the previous one, no data.
    pub fn from_csv_str(text: &str) -> Result<Self, SimError> {
        let header = SERIES_CSV_HEADER.join(",");
        let mut rows = text
            .lines()
            .zip(1_u64..)
            .map(|(l, n)| (l.trim(), n))
            .filter(|(l, _)| !l.is_empty() && !l.starts_with('#'));
        let header_line = match rows.next() {
            None => {
                return Err(SimError::BadSeries {
                    line: 1,
                    reason: format!("empty text, expected the header `{header}`"),
                })
            }
            Some((l, line)) => {
                if l.split(',').map(str::trim).ne(SERIES_CSV_HEADER) {
                    return Err(SimError::BadSeries {
                        line,
                        reason: format!("header must be `{header}`, got `{l}`"),
                    });
                }
                line
            }
        };
        let mut t_s: Vec<f64> = Vec::new();
        let mut value = Vec::new();
        let mut last_line = header_line;
        for (l, line) in rows {
            last_line = line;
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if fields.len() != 4 {
                return Err(SimError::BadSeries {
                    line,
                    reason: format!("expected 4 columns, got {}", fields.len()),
                });
            }
            let mut nums = [0.0_f64; 4];
            for ((x, field), name) in nums.iter_mut().zip(&fields).zip(SERIES_CSV_HEADER) {
                *x = field.parse().map_err(|_| SimError::BadSeries {
                    line,
                    reason: format!("{name} is not a number: `{field}`"),
                })?;
                if !x.is_finite() {
                    return Err(SimError::BadSeries {
                        line,
                        reason: format!("{name} must be finite, got {}", Num(*x)),
                    });
                }
            }
            let [t, a, b, c] = nums;
            if let Some(&prev) = t_s.last() {
                if t <= prev {
                    return Err(SimError::BadSeries {
                        line,
                        reason: format!(
                            "t_s must be strictly increasing: {} s is not greater than the previous {} s",
                            Num(t),
                            Num(prev)
                        ),
                    });
                }
            }
            t_s.push(t);
            value.push([a, b, c]);
        }
        if t_s.is_empty() {
            return Err(SimError::BadSeries {
                line: last_line + 1,
                reason: "no data rows after the header".to_owned(),
            });
        }
        Ok(Self { t_s, value })
    }

    /// Bytes its data take (32 per row: the time and three values).
    pub fn table_bytes(&self) -> u64 {
        32 * self.t_s.len() as u64
    }

    /// Sample times, s.
    pub fn t_s(&self) -> &[f64] {
        &self.t_s
    }

    /// Sample values (φ, θ, ψ axes).
    pub fn values(&self) -> &[[f64; 3]] {
        &self.value
    }

    /// Linear interpolation; the first value before the first time, the last after the last.
    ///
    /// Finite for every finite series, whatever its magnitudes: between two samples the
    /// value lies between theirs (also where their difference, or that of their times,
    /// overflows a double), and at a sample time it is that sample's value exactly.
    pub fn value(&self, t_s: f64) -> Vector3<f64> {
        let n = self.t_s.len();
        // `new` and `from_csv_str` guarantee n ≥ 1.
        let first = self.value.first().copied().unwrap_or([0.0; 3]);
        let last = self.value.last().copied().unwrap_or([0.0; 3]);
        if n < 2 || t_s.is_nan() || t_s <= self.t_s[0] {
            return Vector3::from(first);
        }
        if t_s >= self.t_s[n - 1] {
            return Vector3::from(last);
        }
        // First index with t_k > t; 1 ≤ k ≤ n − 1 here.
        let k = self.t_s.partition_point(|&tk| tk <= t_s);
        let (t0, t1) = (self.t_s[k - 1], self.t_s[k]);
        let frac = fraction(t_s, t0, t1);
        let (v0, v1) = (self.value[k - 1], self.value[k]);
        Vector3::new(
            lerp(v0[0], v1[0], frac),
            lerp(v0[1], v1[1], frac),
            lerp(v0[2], v1[2], frac),
        )
    }
}

/// (t − t0)/(t1 − t0) in [0, 1] for t0 ≤ t < t1, all finite; the differences are taken
/// at half scale where they overflow (times near ±`f64::MAX`).
fn fraction(t: f64, t0: f64, t1: f64) -> f64 {
    let span = t1 - t0;
    let frac = if span.is_finite() {
        (t - t0) / span
    } else {
        (0.5 * t - 0.5 * t0) / (0.5 * t1 - 0.5 * t0)
    };
    frac.clamp(0.0, 1.0)
}

/// v0 + (v1 − v0)·frac, kept between v0 and v1; where v1 − v0 overflows (values of opposite
/// signs near ±`f64::MAX`), the weighted sum v0·(1 − frac) + v1·frac, which cannot.
fn lerp(v0: f64, v1: f64, frac: f64) -> f64 {
    let diff = v1 - v0;
    let v = if diff.is_finite() {
        v0 + diff * frac
    } else {
        v0 * (1.0 - frac) + v1 * frac
    };
    v.clamp(v0.min(v1), v0.max(v1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(rows: &[(f64, f64)]) -> TimeSeries {
        let t = rows.iter().map(|r| r.0).collect();
        let v = rows.iter().map(|r| [r.1, -r.1, 0.5 * r.1]).collect();
        TimeSeries::new(t, v).unwrap()
    }

    /// Values near ±f64::MAX: v1 − v0 overflows, and v0 + inf·0 was NaN at the sample
    /// time itself; the midpoint of −MAX and MAX is 0.
    #[test]
    fn extreme_values_interpolate_finitely_between_them() {
        let m = f64::MAX;
        let s = series(&[(0.0, -m), (1.0, m), (2.0, 1e308), (3.0, -1e308)]);
        for (t, want) in [(0.0, -m), (0.5, 0.0), (1.0, m), (2.0, 1e308), (2.5, 0.0)] {
            let w = s.value(t);
            assert_eq!(w, Vector3::new(want, -want, 0.5 * want), "t = {t}");
        }
        let w = s.value(0.25);
        assert!((w[0] / m + 0.5).abs() < 1e-15, "{w}");
        for k in 0..=3000 {
            let t = f64::from(k) * 1e-3;
            let w = s.value(t);
            assert!(w.iter().all(|x| x.is_finite()), "t = {t}: {w}");
        }
    }

    /// Times near ±f64::MAX: t1 − t0 and t − t0 overflow (inf/inf was NaN).
    #[test]
    fn extreme_times_interpolate_finitely_between_them() {
        let m = f64::MAX;
        let s = series(&[(-m, 2.0), (m, 4.0)]);
        assert_eq!(s.value(0.0), Vector3::new(3.0, -3.0, 1.5));
        assert_eq!(s.value(-m), Vector3::new(2.0, -2.0, 1.0));
        assert_eq!(s.value(m), Vector3::new(4.0, -4.0, 2.0));
        assert_eq!(s.value(0.5 * m)[0], 3.5);
        let s = series(&[(-m, -m), (m, m)]);
        assert_eq!(s.value(0.0), Vector3::zeros());
        assert!((s.value(0.5 * m)[0] / (0.5 * m) - 1.0).abs() < 1e-15);
        for x in [-0.75 * m, -1.0, 1e-300, 1e300, 0.99 * m] {
            let w = s.value(x);
            assert!(
                w.iter().all(|v| v.is_finite() && v.abs() <= m),
                "t = {x}: {w}"
            );
        }
    }

    /// A huge value followed by a small one: v0 + (v1 − v0)·frac cancels to 0 just before
    /// the second sample (v1 − v0 rounds to −v0 and frac to 1), outside both samples; the
    /// value is kept between them (inputs found by the `series` fuzz target).
    #[test]
    fn cancellation_stays_between_the_samples() {
        let s = series(&[(-19.0, 1e308), (0.0, 300.0)]);
        assert_eq!(
            s.value(0f64.next_down()),
            Vector3::new(300.0, -300.0, 150.0)
        );
        let big = 7.777e110;
        let s = series(&[(-3.8e-307, big), (0.0, 3.0)]);
        let w = s.value(0f64.next_down());
        assert!(w[0] >= 3.0 && w[0] <= big, "{w}");
        assert!(w[2] >= 1.5 && w[2] <= 0.5 * big, "{w}");
    }

    /// Ordinary values keep the plain formula, bit for bit, and stay between the samples.
    #[test]
    fn ordinary_values_are_the_plain_interpolation() {
        let s = series(&[(0.0, 1.0), (0.3, 7.0), (1.1, -2.5)]);
        for k in 0..=200 {
            let t = f64::from(k) * 0.006;
            let (j, t0, t1) = if t < 0.3 {
                (1, 0.0, 0.3)
            } else {
                (2, 0.3, 1.1)
            };
            let (v0, v1) = (s.values()[j - 1][0], s.values()[j][0]);
            let plain = v0 + (v1 - v0) * ((t - t0) / (t1 - t0));
            let w = s.value(t)[0];
            assert_eq!(
                w.to_bits(),
                plain.clamp(v0.min(v1), v0.max(v1)).to_bits(),
                "t = {t}"
            );
            assert!(w >= v0.min(v1) && w <= v0.max(v1), "t = {t}");
        }
        assert_eq!(s.value(f64::NAN)[0], 1.0);
        assert_eq!(s.value(f64::NEG_INFINITY)[0], 1.0);
        assert_eq!(s.value(f64::INFINITY)[0], -2.5);
    }

    #[test]
    fn fraction_and_lerp_stay_in_range() {
        let m = f64::MAX;
        assert_eq!(fraction(0.0, -m, m), 0.5);
        assert_eq!(fraction(1.0, 0.0, 4.0), 0.25);
        assert_eq!(fraction(-m, -m, m), 0.0);
        assert_eq!(lerp(-m, m, 0.5), 0.0);
        assert_eq!(lerp(-m, m, 1.0), m);
        assert_eq!(lerp(m, -m, 0.0), m);
        assert_eq!(lerp(1.0, 3.0, 0.5), 2.0);
        assert_eq!(lerp(3.0, 1.0, 0.25), 2.5);
        // Rounding that would step past the end is held at it.
        assert_eq!(lerp(0.1, 0.3, 1.0), 0.3);
    }
}
