//! Where a panel's legend goes: the plot corner that its lines cross least.

use plotters::chart::SeriesLabelPosition;

use super::panel::Axes;
use super::{axis, Panel};

/// Samples per unit of normalised path length when counting what a corner would cover.
const SAMPLES_PER_UNIT: f64 = 100.0;

/// The corner, in order of preference upper right, upper left, lower right, lower left, where a
/// legend covering `legend_frac` (width, height) of the plot hides the least of the data.
pub(super) fn emptiest_corner(
    panel: &Panel<'_>,
    axes: &Axes,
    legend_frac: (f64, f64),
) -> SeriesLabelPosition {
    let (fw, fh) = (legend_frac.0.clamp(0.0, 1.0), legend_frac.1.clamp(0.0, 1.0));
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            1.0 - fw,
            1.0,
            1.0 - fh,
            1.0,
        ),
        (SeriesLabelPosition::UpperLeft, 0.0, fw, 1.0 - fh, 1.0),
        (SeriesLabelPosition::LowerRight, 1.0 - fw, 1.0, 0.0, fh),
        (SeriesLabelPosition::LowerLeft, 0.0, fw, 0.0, fh),
    ];
    let mut hidden = [0usize; 4];
    let mut count = |(u, v): (f64, f64)| {
        for (n, (_, u0, u1, v0, v1)) in hidden.iter_mut().zip(&corners) {
            if (*u0..=*u1).contains(&u) && (*v0..=*v1).contains(&v) {
                *n += 1;
            }
        }
    };

    let (sx, sy) = (
        axis::scale_for(axes.x_exponent),
        axis::scale_for(axes.y_exponent),
    );
    let normalised = |x: f64, y: f64| {
        (
            (x * sx - axes.x.lo) / axes.x.span(),
            (y * sy - axes.y.lo) / axes.y.span(),
        )
    };
    for series in &panel.series {
        let mut previous: Option<(f64, f64)> = None;
        for (x, y) in series.x.iter().zip(series.y) {
            let p = normalised(*x, *y);
            if !(p.0.is_finite() && p.1.is_finite()) {
                previous = None;
                continue;
            }
            match previous {
                Some(q) => {
                    // Sample along the segment so that sparse lines still count.
                    let length = (p.0 - q.0).hypot(p.1 - q.1);
                    let steps = (length * SAMPLES_PER_UNIT).ceil().clamp(1.0, 1000.0) as usize;
                    for k in 1..=steps {
                        let t = k as f64 / steps as f64;
                        count((q.0 + t * (p.0 - q.0), q.1 + t * (p.1 - q.1)));
                    }
                }
                None => count(p),
            }
            previous = Some(p);
        }
    }
    for (y, _) in &panel.hlines {
        let v = normalised(0.0, *y).1;
        if v.is_finite() {
            for k in 0..=SAMPLES_PER_UNIT as usize {
                count((k as f64 / SAMPLES_PER_UNIT, v));
            }
        }
    }

    let mut best = 0;
    for (k, n) in hidden.iter().enumerate() {
        if *n < hidden[best] {
            best = k;
        }
    }
    corners[best].0.clone()
}
