//! A plotters coordinate axis whose tick marks are chosen by us (`axis::ticks`).
//!
//! plotters' own `with_key_points` wrapper cannot be used here: on an `f64` range it loses the
//! value formatter that `configure_mesh` requires (plotters 0.3.7).

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// A linear axis from `lo` to `hi` (axis units) with ticks at `ticks`.
#[derive(Debug, Clone)]
pub(super) struct TickedAxis {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.hi - self.lo;
        let fraction = if span > 0.0 {
            (value - self.lo) / span
        } else {
            0.5
        };
        let pixels = f64::from(limit.1 - limit.0) * fraction;
        // Far outside the plot (a clipped segment's far end) still maps to a sane pixel.
        limit.0 + pixels.round().clamp(-1e6, 1e6) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Light (minor) grid lines are not drawn.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}
