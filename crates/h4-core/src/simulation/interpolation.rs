//! θd and θ̇d between controller samples, by cubic Hermite interpolation of the exact joint
//! references at the two sample instants (which the controller computes anyway: θ̇d(t + ΔT) is
//! the feed-forward of eq. 9). On the Adept cycle at ΔT = 1 ms it stays within 2e-8 rad of the
//! exact reference (tests/reference_interpolation.rs), far below any tracking error.

use glam::DVec4;

/// Cubic Hermite segment of θd over [t0, t1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointInterpolant {
    t0: f64,
    t1: f64,
    theta0: DVec4,
    rate0: DVec4,
    theta1: DVec4,
    rate1: DVec4,
}

impl JointInterpolant {
    pub(crate) fn new(
        (t0, theta0, rate0): (f64, DVec4, DVec4),
        (t1, theta1, rate1): (f64, DVec4, DVec4),
    ) -> Self {
        Self {
            t0,
            t1,
            theta0,
            rate0,
            theta1,
            rate1,
        }
    }

    /// θd(t), θ̇d(t), or None when t lies outside the segment.
    pub(crate) fn eval(&self, t: f64) -> Option<(DVec4, DVec4)> {
        let h = self.t1 - self.t0;
        let slack = 1e-9 * h;
        if !(h > 0.0 && t >= self.t0 - slack && t <= self.t1 + slack) {
            return None;
        }
        let s = ((t - self.t0) / h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let theta =
            self.theta0 * h00 + self.rate0 * (h10 * h) + self.theta1 * h01 + self.rate1 * (h11 * h);
        let d00 = (6.0 * s2 - 6.0 * s) / h;
        let d10 = 3.0 * s2 - 4.0 * s + 1.0;
        let d01 = (-6.0 * s2 + 6.0 * s) / h;
        let d11 = 3.0 * s2 - 2.0 * s;
        let rate = self.theta0 * d00 + self.rate0 * d10 + self.theta1 * d01 + self.rate1 * d11;
        Some((theta, rate))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly() {
        let f = |t: f64| DVec4::new(t * t * t, 2.0 * t, -t * t, 1.0);
        let df = |t: f64| DVec4::new(3.0 * t * t, 2.0, -2.0 * t, 0.0);
        let seg = JointInterpolant::new((0.5, f(0.5), df(0.5)), (0.75, f(0.75), df(0.75)));
        for k in 0..=10 {
            let t = 0.5 + 0.025 * k as f64;
            let (th, w) = seg.eval(t).unwrap();
            assert!((th - f(t)).abs().max_element() < 1e-14);
            assert!((w - df(t)).abs().max_element() < 1e-13);
        }
        assert!(seg.eval(0.8).is_none());
    }
}
