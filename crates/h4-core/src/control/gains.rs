//! The controller's gains and sample period (paper §5.1), with the ranges they may take.

use core::ops::RangeInclusive;

use crate::params::{check_in, ParamsError};

/// Control gains and sample period. They belong to the run ([`crate::SimConfig`]), not to the
/// robot ([`crate::Params`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Gains {
    /// Position gain Kp of eq. (7) (paper: 100 s⁻¹).
    pub kp_per_s: f64,
    /// Velocity gain Kd of eq. (7) (paper: 2.5, dimensionless).
    pub kd: f64,
    /// Driver velocity-servo gain Kv of eq. (6) (paper: 11 N·m/(rad/s)).
    pub kv_nm_per_rad_s: f64,
    /// Controller sample period ΔT (1 ms).
    pub sample_period_s: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Gains {
    /// The paper's gains: Kp = 100 s⁻¹, Kd = 2.5, Kv = 11 N·m/(rad/s), ΔT = 1 ms.
    pub const PAPER: Self = Self {
        kp_per_s: 100.0,
        kd: 2.5,
        kv_nm_per_rad_s: 11.0,
        sample_period_s: 1e-3,
    };
    /// Accepted Kp (s⁻¹): wide enough to make the loop unstable on purpose.
    pub const KP_RANGE_PER_S: RangeInclusive<f64> = 0.0..=10_000.0;
    /// Accepted Kd.
    pub const KD_RANGE: RangeInclusive<f64> = 0.0..=100.0;
    /// Accepted Kv (N·m/(rad/s)).
    pub const KV_RANGE_NM_PER_RAD_S: RangeInclusive<f64> = 0.1..=1_000.0;
    /// Accepted ΔT (s): 0.1 ms to 20 ms.
    pub const SAMPLE_PERIOD_RANGE_S: RangeInclusive<f64> = 1e-4..=0.02;

    /// Every gain finite and inside its range.
    pub fn validate(&self) -> Result<(), ParamsError> {
        check_in("gains.kp_per_s", self.kp_per_s, &Self::KP_RANGE_PER_S)?;
        check_in("gains.kd", self.kd, &Self::KD_RANGE)?;
        check_in(
            "gains.kv_nm_per_rad_s",
            self.kv_nm_per_rad_s,
            &Self::KV_RANGE_NM_PER_RAD_S,
        )?;
        check_in(
            "gains.sample_period_s",
            self.sample_period_s,
            &Self::SAMPLE_PERIOD_RANGE_S,
        )
    }
}
