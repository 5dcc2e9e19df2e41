//! Decimation in pixel space: a long series reduced to the first, lowest,
//! highest and last point of each pixel column, split where points are not
//! drawable.

/// A point kept for drawing: data coordinates and its pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) px: (i32, i32),
}

/// A raw data point and its index in the series.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    index: usize,
    x: f64,
    y: f64,
}

/// The samples of one pixel column: first, lowest, highest and last.
pub(crate) struct Column {
    column: i64,
    first: Sample,
    min: Sample,
    max: Sample,
    last: Sample,
}

impl Column {
    fn new(column: i64, s: Sample) -> Self {
        Column {
            column,
            first: s,
            min: s,
            max: s,
            last: s,
        }
    }

    fn add(&mut self, s: Sample) {
        if s.y < self.min.y {
            self.min = s;
        }
        if s.y > self.max.y {
            self.max = s;
        }
        self.last = s;
    }

    /// Appends the column's samples in series order, skipping repeats and
    /// samples on the same pixel as the point before.
    fn flush_into(self, out: &mut Vec<Point>, to_px: &impl Fn(f64, f64) -> (i32, i32)) {
        let mut picks = [self.first, self.min, self.max, self.last];
        picks.sort_by_key(|s| s.index);
        let mut previous = None;
        for s in picks {
            if previous == Some(s.index) {
                continue;
            }
            previous = Some(s.index);
            let px = to_px(s.x, s.y);
            if out.last().is_some_and(|q| q.px == px) {
                continue;
            }
            out.push(Point { x: s.x, y: s.y, px });
        }
    }
}

/// How [`decimate`] sees the plot.
pub(crate) struct PixelGrid<D, C, P> {
    /// Whether a point can be drawn at all (finite, on the axis).
    pub(crate) drawable: D,
    /// The pixel column of an x value (only equality matters).
    pub(crate) column: C,
    /// The pixel of a drawable point.
    pub(crate) to_px: P,
}

/// Reduces a series to what can be seen: consecutive points in the same
/// pixel column collapse to the first, lowest, highest and last of them (so
/// every peak stays), repeated pixels are dropped, and the series is split
/// into separate lines wherever a point is not drawable (NaN, infinite, off
/// a log axis). Only the kept points are mapped to pixels.
pub(crate) fn decimate<D, C, P>(
    xs: &[f64],
    ys: &[f64],
    grid: &PixelGrid<D, C, P>,
) -> Vec<Vec<Point>>
where
    D: Fn(f64, f64) -> bool,
    C: Fn(f64) -> i64,
    P: Fn(f64, f64) -> (i32, i32),
{
    let mut segments = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    let mut open: Option<Column> = None;
    for (index, (&x, &y)) in xs.iter().zip(ys).enumerate() {
        if !(grid.drawable)(x, y) {
            if let Some(c) = open.take() {
                c.flush_into(&mut current, &grid.to_px);
            }
            if !current.is_empty() {
                segments.push(std::mem::take(&mut current));
            }
            continue;
        }
        let sample = Sample { index, x, y };
        let column = (grid.column)(x);
        match open.as_mut() {
            Some(c) if c.column == column => c.add(sample),
            _ => {
                if let Some(c) = open.take() {
                    c.flush_into(&mut current, &grid.to_px);
                }
                open = Some(Column::new(column, sample));
            }
        }
    }
    if let Some(c) = open.take() {
        c.flush_into(&mut current, &grid.to_px);
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axes::drawable;

    #[test]
    fn decimation_keeps_extrema_and_shrinks_long_series() {
        let n = 30_000;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let mut ys: Vec<f64> = xs.iter().map(|x| (x * 200.0).sin()).collect();
        ys[12_345] = 7.5;
        ys[23_456] = -3.25;
        // 800 columns, 400 rows.
        let grid = PixelGrid {
            drawable: |_: f64, _: f64| true,
            column: |x: f64| (x * 800.0).floor() as i64,
            to_px: |x: f64, y: f64| ((x * 800.0) as i32, (200.0 - y * 20.0) as i32),
        };
        let segments = decimate(&xs, &ys, &grid);
        assert_eq!(segments.len(), 1);
        let kept = &segments[0];
        assert!(kept.len() <= 4 * 801, "{} points kept", kept.len());
        assert!(kept.len() >= 800);
        assert!(kept.iter().any(|p| p.y == 7.5), "max lost");
        assert!(kept.iter().any(|p| p.y == -3.25), "min lost");
        assert_eq!(kept.first().map(|p| p.x), Some(0.0));
        assert_eq!(kept.last().map(|p| p.x), xs.last().copied());
        // Order is preserved.
        assert!(kept.windows(2).all(|w| w[0].x <= w[1].x));
    }

    #[test]
    fn decimation_breaks_lines_at_undrawable_points() {
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let ys = [1.0, f64::NAN, 2.0, 3.0, f64::INFINITY, 4.0];
        let grid = PixelGrid {
            drawable: |x: f64, y: f64| drawable(x, y, false, false),
            column: |x: f64| (x * 100.0).floor() as i64,
            to_px: |x: f64, y: f64| ((x * 100.0) as i32, (y * 100.0) as i32),
        };
        let segments = decimate(&xs, &ys, &grid);
        let ys_kept: Vec<Vec<f64>> = segments
            .iter()
            .map(|s| s.iter().map(|p| p.y).collect())
            .collect();
        assert_eq!(ys_kept, vec![vec![1.0], vec![2.0, 3.0], vec![4.0]]);
        assert!(decimate(&[], &[], &grid).is_empty());
    }
}
