//! Tick labels: fixed point with just enough decimals, or scientific
//! notation for large and small values.

/// How the tick labels of one axis are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// Scientific, significant down to the decimal exponent given.
    Scientific(i32),
    /// Each label on its own (log axes: 1e-4, 0.01, 100).
    Log,
}

impl TickFormat {
    /// The format for evenly spaced ticks: fixed point with as many decimals
    /// as the tick step needs, or scientific when the values are large
    /// (≥ 1e5) or small (< 1e-3).
    pub(crate) fn linear(ticks: &[f64]) -> Self {
        let magnitude = ticks.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() {
            step
        } else if magnitude > 0.0 {
            magnitude
        } else {
            1.0
        };
        let exp = last_digit_exponent(step);
        if magnitude >= 1e5 || (magnitude > 0.0 && magnitude < 1e-3) {
            TickFormat::Scientific(exp)
        } else {
            TickFormat::Fixed(usize::try_from(-exp).unwrap_or(0).min(12))
        }
    }

    pub(crate) fn format(self, v: f64) -> String {
        match self {
            TickFormat::Fixed(decimals) => clean_zero(format!("{v:.decimals$}")),
            TickFormat::Scientific(exp) => {
                if v.abs() < 10f64.powi(exp) * 1e-3 {
                    return "0".into();
                }
                let own = v.abs().log10().floor() as i32;
                let digits = usize::try_from(own - exp).unwrap_or(0).min(10);
                scientific(v, digits)
            }
            TickFormat::Log => {
                let a = v.abs();
                if (1e-3..1e5).contains(&a) {
                    let decimals = usize::try_from(-(a.log10().floor() as i32)).unwrap_or(0);
                    trim_decimals(format!("{v:.decimals$}"))
                } else {
                    scientific(v, 1)
                }
            }
        }
    }
}

/// The decimal exponent of the last significant digit of `step`
/// (0.25 → -2, 5 → 0, 2000 → 3).
pub(crate) fn last_digit_exponent(step: f64) -> i32 {
    let top = step.log10().floor() as i32;
    for k in 0..4 {
        let e = top - k;
        let q = step / 10f64.powi(e);
        let mut digits = q.round();
        if (q - digits).abs() <= 1e-6 * q.abs().max(1.0) {
            // 9.99999e-6 rounds to 10e-6: the digit is one place higher.
            let mut e = e;
            while digits >= 10.0 && digits % 10.0 == 0.0 {
                digits /= 10.0;
                e += 1;
            }
            return e;
        }
    }
    top - 3
}

/// `v` in scientific notation with up to `digits` mantissa decimals, trailing
/// zeros dropped: `2e-4`, `1.5e7`, `-3.25e-6`.
pub(crate) fn scientific(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim_decimals(mantissa.to_string())),
        None => s,
    }
}

/// Drops trailing zeros (and a trailing point) after a decimal point.
pub(crate) fn trim_decimals(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `-0.00` → `0.00`.
pub(crate) fn clean_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_readable() {
        let f = TickFormat::linear(&[0.0, 1e-4, 2e-4, 3e-4]);
        assert_eq!(f.format(2e-4), "2e-4");
        assert_eq!(f.format(0.0), "0");
        assert_eq!(f.format(-1e-4), "-1e-4");
        let f = TickFormat::linear(&[1.5e-7, 2e-7, 2.5e-7]);
        assert_eq!(f.format(1.5e-7), "1.5e-7");
        assert_eq!(f.format(2e-7), "2e-7");
        let f = TickFormat::linear(&[0.0, 0.5, 1.0, 1.5]);
        assert_eq!(f.format(0.5), "0.5");
        assert_eq!(f.format(1.0), "1.0");
        assert_eq!(f.format(-0.0), "0.0");
        let f = TickFormat::linear(&[0.0, 0.25, 0.5]);
        assert_eq!(f.format(0.25), "0.25");
        let f = TickFormat::linear(&[0.0, 2000.0, 4000.0, 10000.0]);
        assert_eq!(f.format(10000.0), "10000");
        let f = TickFormat::linear(&[0.0, 2e5, 4e5]);
        assert_eq!(f.format(4e5), "4e5");
        assert_eq!(f.format(0.0), "0");
        let f = TickFormat::linear(&[1.5e5, 1.75e5, 2e5]);
        assert_eq!(f.format(1.75e5), "1.75e5");
        let f = TickFormat::linear(&[0.30000000000000004, 0.4]);
        assert_eq!(f.format(0.30000000000000004), "0.3");
        let f = TickFormat::linear(&[1.00001, 1.00002]);
        assert_eq!(f.format(1.00002), "1.00002");
        assert_eq!(TickFormat::Log.format(1e-7), "1e-7");
        assert_eq!(TickFormat::Log.format(0.01), "0.01");
        assert_eq!(TickFormat::Log.format(100.0), "100");
        assert_eq!(TickFormat::Log.format(2e5), "2e5");
        assert_eq!(TickFormat::linear(&[]).format(3.0), "3");
    }
}
