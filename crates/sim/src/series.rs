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
        let frac = (t_s - t0) / (t1 - t0);
        let (v0, v1) = (
            Vector3::from(self.value[k - 1]),
            Vector3::from(self.value[k]),
        );
        v0 + (v1 - v0) * frac
    }
}
