//! Axis ranges from a panel's data: which points are drawable, the data
//! extent, and the linear and log ranges built around it.

use crate::figure::Panel;

/// Values at or beyond this magnitude are treated like infinities.
pub(crate) const HUGE: f64 = 1e100;

/// Whether a point can be drawn on a panel.
pub(crate) fn drawable(x: f64, y: f64, x_log: bool, y_log: bool) -> bool {
    x.is_finite()
        && y.is_finite()
        && x.abs() < HUGE
        && y.abs() < HUGE
        && (!y_log || y > 0.0)
        && (!x_log || x > 0.0)
}

/// Running minimum and maximum.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    const EMPTY: Extent = Extent {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    fn get(self) -> Span {
        (self.lo <= self.hi).then_some((self.lo, self.hi))
    }
}

/// The smallest and largest value of some data, if there is any.
pub(crate) type Span = Option<(f64, f64)>;

/// The x and y extent of a panel's data, over drawable points only.
pub(crate) fn panel_extent(panel: &Panel) -> (Span, Span) {
    let (mut xe, mut ye) = (Extent::EMPTY, Extent::EMPTY);
    for s in &panel.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if drawable(x, y, panel.x_log, panel.y_log) {
                xe.add(x);
                ye.add(y);
            }
        }
    }
    (xe.get(), ye.get())
}

/// A band around a constant value `c`: ±5 %, or ±1 around zero.
pub(crate) fn constant_band(c: f64) -> (f64, f64) {
    let d = if c == 0.0 { 1.0 } else { c.abs() * 0.05 };
    (c - d, c + d)
}

/// The x axis: exactly the data range (a band if it is a single value).
pub(crate) fn x_axis_range(extent: Span) -> (f64, f64) {
    match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) if is_degenerate(lo, hi) => constant_band(0.5 * (lo + hi)),
        Some(range) => range,
    }
}

/// A linear y axis: the data range plus `pad` of it on both sides.
pub(crate) fn linear_axis_range(extent: Span, pad: f64) -> (f64, f64) {
    match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) if is_degenerate(lo, hi) => constant_band(0.5 * (lo + hi)),
        Some((lo, hi)) => {
            let p = (hi - lo) * pad;
            (lo - p, hi + p)
        }
    }
}

/// A range too narrow to draw ticks in (relative to its magnitude).
pub(crate) fn is_degenerate(lo: f64, hi: f64) -> bool {
    let span = hi - lo;
    span <= lo.abs().max(hi.abs()) * 1e-12
}

/// A log y axis: whole decades around the (positive) data range, so there
/// are always decade ticks, widened by 3 % of its span in log space so data
/// on a decade boundary does not sit on the frame.
pub(crate) fn log_axis_range(extent: Span) -> (f64, f64) {
    let (lo, hi) = match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) => {
            let lo = lo.max(1e-300).log10().floor();
            let hi = hi.log10().ceil();
            (lo, if hi > lo { hi } else { lo + 1.0 })
        }
    };
    let pad = 0.03 * (hi - lo);
    (10f64.powf(lo - pad), 10f64.powf(hi + pad))
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_ranges() {
        assert_eq!(x_axis_range(Some((0.5, 30.0))), (0.5, 30.0));
        assert_eq!(x_axis_range(None), (0.0, 1.0));
        assert_eq!(x_axis_range(Some((2.0, 2.0))), (1.9, 2.1));
        assert_eq!(linear_axis_range(Some((0.0, 10.0)), 0.05), (-0.5, 10.5));
        assert_eq!(linear_axis_range(Some((0.0, 0.0)), 0.05), (-1.0, 1.0));
        let (lo, hi) = linear_axis_range(Some((1e-7, 1e-7)), 0.05);
        assert!(lo < 1e-7 && hi > 1e-7 && hi - lo > 9e-9);
        let (lo, hi) = log_axis_range(Some((2e-7, 3e4)));
        assert!(lo < 1e-7 && lo > 1e-8, "{lo}");
        assert!(hi > 1e5 && hi < 1e6, "{hi}");
        let (lo, hi) = log_axis_range(Some((1e-3, 1e-3)));
        assert!(lo < 1e-3 && hi > 1e-2, "{lo} {hi}");
        let (lo, hi) = log_axis_range(None);
        assert!(lo < 1.0 && hi > 10.0);
    }
}
