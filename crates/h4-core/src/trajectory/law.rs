//! Normalised rest-to-rest motion laws s(τ), τ ∈ [0, 1], s(0) = 0, s(1) = 1.

/// Shape of a rest-to-rest segment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MotionLaw {
    /// s = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and acceleration at both ends; the default).
    #[default]
    Quintic,
    /// s = τ − sin(2πτ)/2π (zero velocity and acceleration at both ends).
    Cycloidal,
    /// Constant acceleration for `accel_fraction` of the time, cruise, constant deceleration.
    TrapezoidalVelocity { accel_fraction: f64 },
}

impl MotionLaw {
    /// The share of a move a trapezoidal law may spend accelerating (and again decelerating).
    pub const ACCEL_FRACTION_RANGE: core::ops::RangeInclusive<f64> = 1e-3..=0.5;

    /// A trapezoidal law's fraction must lie in [`Self::ACCEL_FRACTION_RANGE`] (NaN does not).
    pub fn validate(&self) -> Result<(), super::TrajectoryError> {
        match *self {
            Self::TrapezoidalVelocity { accel_fraction }
                if !Self::ACCEL_FRACTION_RANGE.contains(&accel_fraction) =>
            {
                Err(super::TrajectoryError::Invalid {
                    field: "law.accel_fraction",
                    value: accel_fraction,
                })
            }
            _ => Ok(()),
        }
    }

    /// A trapezoidal law's acceleration share, held to [`Self::ACCEL_FRACTION_RANGE`]: a share
    /// out of range, which [`Self::validate`] refuses, is evaluated as the nearest in range.
    fn accel_share(accel_fraction: f64) -> f64 {
        let range = Self::ACCEL_FRACTION_RANGE;
        accel_fraction.clamp(*range.start(), *range.end())
    }

    /// (s, ds/dτ, d²s/dτ²) at τ, clamped to [0, 1].
    pub fn eval(&self, tau: f64) -> (f64, f64, f64) {
        let t = tau.clamp(0.0, 1.0);
        match *self {
            Self::Quintic => {
                let t2 = t * t;
                let t3 = t2 * t;
                (
                    t3 * (10.0 - 15.0 * t + 6.0 * t2),
                    30.0 * t2 * (1.0 - 2.0 * t + t2),
                    60.0 * t * (1.0 - 3.0 * t + 2.0 * t2),
                )
            }
            Self::Cycloidal => {
                use std::f64::consts::TAU;
                let (s, c) = (TAU * t).sin_cos();
                (t - s / TAU, 1.0 - c, TAU * s)
            }
            Self::TrapezoidalVelocity { accel_fraction } => {
                let a = Self::accel_share(accel_fraction);
                let v = 1.0 / (1.0 - a);
                let acc = v / a;
                if t < a {
                    (0.5 * acc * t * t, acc * t, acc)
                } else if t <= 1.0 - a {
                    (v * (t - 0.5 * a), v, 0.0)
                } else {
                    let r = 1.0 - t;
                    (1.0 - 0.5 * acc * r * r, acc * r, -acc)
                }
            }
        }
    }

    /// Peak of ds/dτ (1.875 for the quintic law).
    pub fn peak_velocity(&self) -> f64 {
        match *self {
            Self::Quintic => 1.875,
            Self::Cycloidal => 2.0,
            Self::TrapezoidalVelocity { accel_fraction } => {
                1.0 / (1.0 - Self::accel_share(accel_fraction))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_are_rest_to_rest_with_consistent_derivatives() {
        let laws = [
            MotionLaw::Quintic,
            MotionLaw::Cycloidal,
            MotionLaw::TrapezoidalVelocity {
                accel_fraction: 0.25,
            },
        ];
        for law in laws {
            assert_eq!(law.eval(0.0).0, 0.0);
            assert!((law.eval(1.0).0 - 1.0).abs() < 1e-15, "{law:?}");
            assert!(law.eval(0.0).1.abs() < 1e-15 && law.eval(1.0).1.abs() < 1e-12);
            let h = 1e-6;
            for i in 1..50 {
                let t = i as f64 / 50.0 + 0.003;
                let (s0, v0, a0) = law.eval(t);
                let (sp, vp, _) = law.eval(t + h);
                let (sm, vm, _) = law.eval(t - h);
                assert!(
                    ((sp - sm) / (2.0 * h) - v0).abs() < 1e-6,
                    "{law:?} velocity at {t}"
                );
                assert!(
                    ((vp - vm) / (2.0 * h) - a0).abs() < 1e-4,
                    "{law:?} accel at {t}"
                );
                assert!((0.0..=1.0).contains(&s0));
                assert!(v0 <= law.peak_velocity() + 1e-12);
            }
        }
    }
}
