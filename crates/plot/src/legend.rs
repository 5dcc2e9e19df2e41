//! Legend placement: the corner of the plotting area that no drawn line
//! crosses, or, when every corner has data in it, outside the plotting area
//! (to its right), so a legend never hides data.

use crate::decimate::Point;
use plotters::chart::SeriesLabelPosition;

/// Where a panel's legend goes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum LegendSpot {
    /// In this corner of the plotting area, which no drawn line crosses.
    Inside(SeriesLabelPosition),
    /// Right of the plotting area, top-aligned with it.
    Outside,
}

/// Where a legend box of `size` goes for lines `series` drawn in the
/// plotting area `area`: the emptiest corner if no line piece crosses it,
/// otherwise outside.
pub(crate) fn place_legend(
    area: ((i32, i32), (i32, i32)),
    size: (i32, i32),
    series: &[Vec<Vec<Point>>],
) -> LegendSpot {
    match pick_legend_corner(area, size, series) {
        (0, corner) => LegendSpot::Inside(corner),
        _ => LegendSpot::Outside,
    }
}

/// The corner for a legend box of `size` inside the plotting area `area`
/// (top-left pixel, width and height) that the fewest drawn line pieces
/// cross, and how many cross it; ties go to upper right, upper left, lower
/// right, lower left.
pub(crate) fn pick_legend_corner(
    area: ((i32, i32), (i32, i32)),
    size: (i32, i32),
    series: &[Vec<Vec<Point>>],
) -> (usize, SeriesLabelPosition) {
    // plotters keeps the legend 5 px from the plotting area's edges.
    let ((ax, ay), (aw, ah)) = area;
    let (w, h) = size;
    let left = ax + 5;
    let right = ax + aw - w - 5;
    let top = ay + 5;
    let bottom = ay + ah - h - 5;
    let candidates = [
        (SeriesLabelPosition::UpperRight, right, top),
        (SeriesLabelPosition::UpperLeft, left, top),
        (SeriesLabelPosition::LowerRight, right, bottom),
        (SeriesLabelPosition::LowerLeft, left, bottom),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, x, y) in candidates {
        let rect = (x, y, x + w, y + h);
        let hits = series
            .iter()
            .flatten()
            .map(|segment| crossings(segment, rect))
            .sum::<usize>();
        if hits < best.0 {
            best = (hits, pos);
        }
    }
    if best.0 == usize::MAX {
        best.0 = 0;
    }
    best
}

/// How many pieces of a polyline (its segments, or its only point) touch
/// the rectangle `(x0, y0, x1, y1)`.
pub(crate) fn crossings(segment: &[Point], rect: (i32, i32, i32, i32)) -> usize {
    match segment {
        [] => 0,
        [p] => usize::from(segment_hits_rect(p.px, p.px, rect)),
        _ => segment
            .windows(2)
            .filter(|w| segment_hits_rect(w[0].px, w[1].px, rect))
            .count(),
    }
}

/// Whether the line from `a` to `b` touches the rectangle (Liang–Barsky).
pub(crate) fn segment_hits_rect(
    a: (i32, i32),
    b: (i32, i32),
    (x0, y0, x1, y1): (i32, i32, i32, i32),
) -> bool {
    let (ax, ay) = (f64::from(a.0), f64::from(a.1));
    let (dx, dy) = (f64::from(b.0) - ax, f64::from(b.1) - ay);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, ax - f64::from(x0)),
        (dx, f64::from(x1) - ax),
        (-dy, ay - f64::from(y0)),
        (dy, f64::from(y1) - ay),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        let p = |x: i32, y: i32| Point {
            x: 0.0,
            y: 0.0,
            px: (x, y),
        };
        let area = ((0, 0), (400, 300));
        // A line through the upper right corner only.
        let series = vec![vec![vec![p(200, 0), p(400, 100)]]];
        assert_eq!(
            pick_legend_corner(area, (100, 50), &series),
            (0, SeriesLabelPosition::UpperLeft)
        );
        assert_eq!(
            place_legend(area, (100, 50), &series),
            LegendSpot::Inside(SeriesLabelPosition::UpperLeft)
        );
        // A line across the whole top.
        let series = vec![vec![vec![p(0, 20), p(400, 20)]]];
        assert_eq!(
            pick_legend_corner(area, (100, 50), &series),
            (0, SeriesLabelPosition::LowerRight)
        );
        assert_eq!(
            pick_legend_corner(area, (100, 50), &[]),
            (0, SeriesLabelPosition::UpperRight)
        );
    }

    #[test]
    fn legend_leaves_the_plot_when_every_corner_has_data() {
        let p = |x: i32, y: i32| Point {
            x: 0.0,
            y: 0.0,
            px: (x, y),
        };
        let area = ((0, 0), (400, 300));
        // A noise band over the whole height: every corner is crossed.
        let band: Vec<Point> = (0..=400)
            .step_by(4)
            .map(|x| p(x, if x % 8 == 0 { 2 } else { 298 }))
            .collect();
        let series = vec![vec![band]];
        let (hits, _) = pick_legend_corner(area, (100, 50), &series);
        assert!(hits > 0);
        assert_eq!(place_legend(area, (100, 50), &series), LegendSpot::Outside);
    }
}
