//! A straight rest-to-rest move between two poses (the app's drag mode).

use super::{CartesianSample, MotionLaw, TrajectoryError};
use crate::pose::PlatePose;

/// Straight-line move from `from` to `to`, all four coordinates following one law.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointToPoint {
    pub from: PlatePose,
    pub to: PlatePose,
    pub law: MotionLaw,
    duration_s: f64,
}

impl PointToPoint {
    pub fn new(
        from: PlatePose,
        to: PlatePose,
        duration_s: f64,
        law: MotionLaw,
    ) -> Result<Self, TrajectoryError> {
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(TrajectoryError::Invalid {
                field: "duration_s",
                value: duration_s,
            });
        }
        if !from.is_finite() || !to.is_finite() {
            return Err(TrajectoryError::Invalid {
                field: "target pose",
                value: f64::NAN,
            });
        }
        Ok(Self {
            from,
            to,
            law,
            duration_s,
        })
    }

    /// The shortest move whose peak speed stays under `max_speed_m_s` and `max_rate_rad_s`,
    /// and lasting at least `min_duration_s`.
    pub fn with_speed_limits(
        from: PlatePose,
        to: PlatePose,
        max_speed_m_s: f64,
        max_rate_rad_s: f64,
        min_duration_s: f64,
    ) -> Result<Self, TrajectoryError> {
        let law = MotionLaw::Quintic;
        let distance = (to.position - from.position).length();
        let turn = (to.alpha_rad - from.alpha_rad).abs();
        let t = (law.peak_velocity() * distance / max_speed_m_s)
            .max(law.peak_velocity() * turn / max_rate_rad_s)
            .max(min_duration_s);
        Self::new(from, to, t, law)
    }

    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// X, Ẋ, Ẍ at t (holding `to` after the end and `from` before the start).
    pub fn sample(&self, t_s: f64) -> CartesianSample {
        let (s, v, a) = self.law.eval(t_s / self.duration_s);
        let delta = self.to.to_vec4() - self.from.to_vec4();
        let inside = t_s > 0.0 && t_s < self.duration_s;
        let k = if inside { 1.0 } else { 0.0 };
        CartesianSample {
            pose: PlatePose::from_vec4(self.from.to_vec4() + delta * s),
            velocity: delta * (k * v / self.duration_s),
            acceleration: delta * (k * a / (self.duration_s * self.duration_s)),
        }
    }
}
