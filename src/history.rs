//! Bounded time series for the live plots: one contiguous buffer per series, so plots can
//! borrow their points instead of copying them every frame.

use egui_plot::PlotPoint;
use h4_core::StepRecord;

/// Motors, plate axes.
pub const MOTORS: usize = 4;
pub const AXES: usize = 3;

/// A series bounded by length; trimmed in chunks so pushing stays O(1) amortised.
#[derive(Clone, Debug, Default)]
pub struct Series {
    points: Vec<PlotPoint>,
}

impl Series {
    fn push(&mut self, x: f64, y: f64, max_len: usize) {
        self.points.push(PlotPoint::new(x, y));
        if self.points.len() > 2 * max_len {
            let excess = self.points.len() - max_len;
            self.points.drain(..excess);
        }
    }

    /// Points with x ≥ `from_x` (the series is sorted in x).
    pub fn since(&self, from_x: f64) -> &[PlotPoint] {
        let start = self.points.partition_point(|p| p.x < from_x);
        &self.points[start..]
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }
}

/// Plot data of one run, in display units: mrad, mm, N·m, rad/s; x is simulated time (s).
#[derive(Clone, Debug)]
pub struct History {
    pub joint_error_mrad: [Series; MOTORS],
    pub plate_error_mm: [Series; AXES],
    pub torque_nm: [Series; MOTORS],
    pub speed_rad_s: [Series; MOTORS],
    /// Simulated time between kept samples (s).
    sample_period_s: f64,
    last_t_s: f64,
    max_len: usize,
}

impl History {
    /// Keeps a sample every `sample_period_s`, at most `max_age_s` worth of them.
    pub fn new(sample_period_s: f64, max_age_s: f64) -> Self {
        let max_len = (max_age_s / sample_period_s).ceil().max(16.0) as usize;
        Self {
            joint_error_mrad: Default::default(),
            plate_error_mm: Default::default(),
            torque_nm: Default::default(),
            speed_rad_s: Default::default(),
            sample_period_s,
            last_t_s: f64::NEG_INFINITY,
            max_len,
        }
    }

    /// Adds a step if a sample period has passed since the last kept one. Non-finite values
    /// are not kept (plots never show NaN).
    pub fn record(&mut self, r: &StepRecord) {
        if r.t_s < self.last_t_s + self.sample_period_s * 0.999 {
            return;
        }
        let e = r.joint_error();
        let p = r.plate_error();
        if !(e.is_finite() && p.is_finite() && r.torque.is_finite() && r.theta_dot.is_finite()) {
            return;
        }
        self.last_t_s = r.t_s;
        let (t, n) = (r.t_s, self.max_len);
        for i in 0..MOTORS {
            self.joint_error_mrad[i].push(t, e[i] * 1e3, n);
            self.torque_nm[i].push(t, r.torque[i], n);
            self.speed_rad_s[i].push(t, r.theta_dot[i], n);
        }
        for i in 0..AXES {
            self.plate_error_mm[i].push(t, p[i] * 1e3, n);
        }
    }

    /// Samples held per series.
    pub fn len(&self) -> usize {
        self.joint_error_mrad[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Time of the newest sample, if any.
    pub fn latest_t_s(&self) -> Option<f64> {
        self.last_t_s.is_finite().then_some(self.last_t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_stays_bounded_and_sorted() {
        let mut s = Series::default();
        for k in 0..10_000 {
            s.push(f64::from(k), 0.0, 100);
        }
        assert!(s.len() <= 200);
        assert_eq!(s.since(9_950.0).len(), 50);
    }
}
