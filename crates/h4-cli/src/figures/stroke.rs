//! Anti-aliased polylines. plotters' bitmap backend draws wide lines without anti-aliasing,
//! which makes steep stretches of a curve look stepped.

use plotters_backend::{BackendColor, BackendCoord, DrawingBackend, DrawingErrorKind};

/// Largest distance, in pixels, that smoothing may move a vertex.
const MAX_SMOOTHING_SHIFT_PX: f64 = 0.75;

/// plotters hands over whole-pixel vertices, so a dense curve wobbles by up to half a pixel.
/// Each interior vertex moves towards the (1, 2, 1)/4 average of itself and its neighbours, by
/// at most [`MAX_SMOOTHING_SHIFT_PX`]: the wobble is smoothed out, real corners stay put.
fn smoothed(points: &[BackendCoord]) -> Vec<(f64, f64)> {
    let mut distinct: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for p in points {
        let p = (f64::from(p.0), f64::from(p.1));
        if distinct.last() != Some(&p) {
            distinct.push(p);
        }
    }
    let shift = |from: f64, to: f64| {
        from + (to - from).clamp(-MAX_SMOOTHING_SHIFT_PX, MAX_SMOOTHING_SHIFT_PX)
    };
    let mut out = distinct.clone();
    for (i, w) in distinct.windows(3).enumerate() {
        let average = (
            0.25 * (w[0].0 + 2.0 * w[1].0 + w[2].0),
            0.25 * (w[0].1 + 2.0 * w[1].1 + w[2].1),
        );
        if let Some(p) = out.get_mut(i + 1) {
            *p = (shift(w[1].0, average.0), shift(w[1].1, average.1));
        }
    }
    out
}

/// Stroke the polyline through `points` with round joins and caps, `width_px` wide. Each pixel
/// is blended once with its largest coverage, so dense data does not darken the line's edges.
pub(super) fn polyline<DB: DrawingBackend>(
    target: &mut DB,
    points: &[BackendCoord],
    width_px: f64,
    color: BackendColor,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    let Some(first) = points.first() else {
        return Ok(());
    };
    let half = 0.5 * width_px.max(1.0);
    let reach = (half + 1.0).ceil() as i32;
    let (w, h) = target.get_size();
    let (w, h) = (w as i32, h as i32);
    let (mut x0, mut y0, mut x1, mut y1) = (first.0, first.1, first.0, first.1);
    for p in points {
        x0 = x0.min(p.0);
        y0 = y0.min(p.1);
        x1 = x1.max(p.0);
        y1 = y1.max(p.1);
    }
    // The pixels that may be touched, clipped to the image.
    let (x0, y0) = ((x0 - reach).max(0), (y0 - reach).max(0));
    let (x1, y1) = ((x1 + reach).min(w - 1), (y1 + reach).min(h - 1));
    if x0 > x1 || y0 > y1 {
        return Ok(());
    }
    let box_w = (x1 - x0 + 1) as usize;
    let mut coverage = vec![0u8; box_w * (y1 - y0 + 1) as usize];

    let points = smoothed(points);
    let segments = points.windows(2).map(|s| (s[0], s[1]));
    let lone_point = (points.len() == 1).then(|| (points[0], points[0]));
    for ((ax, ay), (bx, by)) in segments.chain(lone_point) {
        let (dx, dy) = (bx - ax, by - ay);
        let length_sq = dx * dx + dy * dy;
        let reach = f64::from(reach);
        // Whole pixels within reach of the segment, inside the box.
        let sx0 = ((ax.min(bx) - reach).floor() as i32).max(x0);
        let sx1 = ((ax.max(bx) + reach).ceil() as i32).min(x1);
        let sy0 = ((ay.min(by) - reach).floor() as i32).max(y0);
        let sy1 = ((ay.max(by) + reach).ceil() as i32).min(y1);
        for py in sy0..=sy1 {
            for px in sx0..=sx1 {
                let (qx, qy) = (f64::from(px) - ax, f64::from(py) - ay);
                let t = if length_sq > 0.0 {
                    ((qx * dx + qy * dy) / length_sq).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let distance = (qx - t * dx).hypot(qy - t * dy);
                let c = (half + 0.5 - distance).clamp(0.0, 1.0);
                if c > 0.0 {
                    let index = (py - y0) as usize * box_w + (px - x0) as usize;
                    if let Some(cell) = coverage.get_mut(index) {
                        *cell = (*cell).max((c * 255.0).round() as u8);
                    }
                }
            }
        }
    }

    for (index, c) in coverage.iter().enumerate() {
        if *c == 0 {
            continue;
        }
        let (px, py) = ((index % box_w) as i32 + x0, (index / box_w) as i32 + y0);
        let ink = BackendColor {
            alpha: color.alpha * f64::from(*c) / 255.0,
            rgb: color.rgb,
        };
        target.draw_pixel((px, py), ink)?;
    }
    Ok(())
}
