//! How a simulation is run: controller, gains, saturation, and the plant's integration step.

use super::{Integrator, SimError};
use crate::control::{ControllerKind, Gains};
use crate::dynamics::PlantOptions;
use crate::kinematics::WorkingMode;
use crate::params::Params;

/// How long each plant integration step is.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PlantStep {
    /// From what the dynamics need: the longest step, up to [`SimConfig::MAX_AUTO_STEP_S`], that
    /// divides ΔT and keeps the drive's fastest decay stable
    /// ([`SimConfig::stable_plant_step_s`]). 1 ms with the paper's gains.
    Auto,
    /// This step (s), in [`SimConfig::PLANT_STEP_RANGE_S`], dividing ΔT, and stable.
    Fixed(f64),
}

/// How the simulation is run; every field can change between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct SimConfig {
    pub controller: ControllerKind,
    pub gains: Gains,
    /// Clip the driver torque at ±max torque.
    pub saturation: bool,
    pub plant_step: PlantStep,
    pub integrator: Integrator,
    pub plant: PlantOptions,
    pub working_mode: WorkingMode,
    /// The drivers get each velocity command one controller sample late, as when computing it
    /// takes a whole ΔT (off in the paper).
    pub computation_delay: bool,
    /// The payload (kg) the dynamic controller's simplified model assumes; `None`: the true one
    /// (the paper's case: the model knows the payload exactly).
    pub model_payload_kg: Option<f64>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            controller: ControllerKind::Dynamic,
            gains: Gains::PAPER,
            saturation: true,
            plant_step: PlantStep::Auto,
            integrator: Integrator::Rkn4,
            plant: PlantOptions::default(),
            working_mode: WorkingMode::ELBOW_OUT,
            computation_delay: false,
            model_payload_kg: None,
        }
    }
}

impl SimConfig {
    /// Plant steps accepted (s): 5 µs to 10 ms (and never longer than ΔT). The automatic step
    /// stays above 9.9 µs for every accepted gain set.
    pub const PLANT_STEP_RANGE_S: core::ops::RangeInclusive<f64> = 5e-6..=1e-2;
    /// Longest automatic step (s): the paper's four runs agree with a 25 µs reference to within
    /// 0.02 % at this step (BENCHMARKS.md).
    pub const MAX_AUTO_STEP_S: f64 = 1e-3;
    /// |h·λ| kept below this on the fastest decay rate λ; explicit RK4 (and RKN4 on the
    /// damping) is stable to 2.78 on the negative real axis, semi-implicit Euler to 2.
    const STABILITY_FACTOR: f64 = 1.5;
    /// ΔT/h within this of a whole number counts as whole.
    const DIVISOR_TOLERANCE: f64 = 1e-6;

    /// A configuration with a fixed plant step.
    pub fn with_fixed_step(self, plant_dt_s: f64) -> Self {
        Self {
            plant_step: PlantStep::Fixed(plant_dt_s),
            ..self
        }
    }

    /// The longest plant step that integrates the stiffest decay of the drive stably: the servo
    /// Kv (eq. 6), viscous friction and the Coulomb smoothing slope act as a damping of at most
    /// (Kv + c + τc/ε) on an inertia of at least i_mot + I_arm (the rods and plate only add
    /// inertia), so λ ≤ (Kv + c + τc/ε)/(i_mot + I_arm).
    pub fn stable_plant_step_s(&self, params: &Params) -> f64 {
        let f = &params.friction;
        let i = &params.inertia;
        let mut damping = self.gains.kv_nm_per_rad_s;
        if self.plant.friction {
            damping += f.viscous_nm_per_rad_s + f.coulomb_nm / f.coulomb_smoothing_rad_s;
        }
        let rate = damping / (i.motor_inertia_kgm2 + i.arm_inertia_kgm2);
        let factor = match self.integrator {
            // RKN4's velocity stages are RK4's, so the drive's damping sees RK4.
            Integrator::Rkn4 | Integrator::Rk4 => Self::STABILITY_FACTOR,
            Integrator::SemiImplicitEuler => Self::STABILITY_FACTOR * 2.0 / 2.78,
        };
        factor / rate
    }

    /// The plant step this configuration runs at (s), before validation.
    pub fn plant_dt_s(&self, params: &Params) -> f64 {
        match self.plant_step {
            PlantStep::Fixed(dt) => dt,
            PlantStep::Auto => {
                let period = self.gains.sample_period_s;
                let longest = self
                    .stable_plant_step_s(params)
                    .min(Self::MAX_AUTO_STEP_S)
                    .min(period);
                // Bounded: ΔT ≤ 20 ms and a stable step ≥ 1.1e-5 s for accepted gains. The
                // tolerance keeps a ratio a hair above a whole number from costing a step...
                let mut per_sample = (period / longest * (1.0 - Self::DIVISOR_TOLERANCE))
                    .ceil()
                    .clamp(1.0, 1e4);
                // ...unless that leaves the step (by up to the tolerance) above the stable one.
                if period / per_sample > self.stable_plant_step_s(params) {
                    per_sample += 1.0;
                }
                period / per_sample
            }
        }
    }

    /// Payloads the controller's model may assume (kg), as the plant's own.
    pub const MODEL_PAYLOAD_RANGE_KG: core::ops::RangeInclusive<f64> = 0.0..=100.0;

    /// The parameters the controller's simplified model is built from: the robot's, with the
    /// payload it assumes. A payload it assumes is a point mass: it knows neither the true mass
    /// nor the true payload's inertia.
    pub fn model_params(&self, params: &Params) -> Params {
        let mut model = params.clone();
        if let Some(kg) = self.model_payload_kg {
            model.inertia.payload_kg = kg;
            model.inertia.payload_inertia_kgm2 = 0.0;
        }
        model
    }

    /// Gains in range; the plant step in range, dividing ΔT, and stable for the drive; the
    /// model's payload finite and in range. Returns the step.
    pub fn validate(&self, params: &Params) -> Result<f64, SimError> {
        self.gains.validate()?;
        if let Some(kg) = self.model_payload_kg {
            crate::params::check_in("config.model_payload_kg", kg, &Self::MODEL_PAYLOAD_RANGE_KG)?;
        }
        let range = &Self::PLANT_STEP_RANGE_S;
        let period = self.gains.sample_period_s;
        let max_s = period.min(*range.end());
        let dt = self.plant_dt_s(params);
        if self.plant_step == PlantStep::Auto && dt.is_finite() && dt < *range.start() {
            return Err(SimError::TooStiffForAnyStep {
                needed_s: dt,
                min_s: *range.start(),
            });
        }
        if !(dt.is_finite() && dt >= *range.start() && dt <= max_s) {
            return Err(SimError::PlantStep {
                value_s: dt,
                min_s: *range.start(),
                max_s,
            });
        }
        let per_sample = period / dt;
        if (per_sample - per_sample.round()).abs() > Self::DIVISOR_TOLERANCE * per_sample {
            return Err(SimError::StepNotDivisor {
                value_s: dt,
                sample_period_s: period,
            });
        }
        let stable_s = self.stable_plant_step_s(params);
        if dt > stable_s {
            return Err(SimError::TooStiff {
                value_s: dt,
                max_s: stable_s,
            });
        }
        Ok(dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_step_is_the_sample_period_for_the_paper_gains() {
        let params = Params::default();
        let config = SimConfig::default();
        assert_eq!(config.validate(&params), Ok(1e-3));
    }

    #[test]
    fn auto_step_shortens_for_a_stiff_servo_and_divides_the_period() {
        let params = Params::default();
        let mut config = SimConfig::default();
        config.gains.kv_nm_per_rad_s = 500.0;
        let dt = config.validate(&params).unwrap();
        assert!(dt <= config.stable_plant_step_s(&params), "{dt}");
        let per_sample = 1e-3 / dt;
        assert!(
            (per_sample - per_sample.round()).abs() < 1e-9,
            "{per_sample}"
        );
        // The same step fixed by hand was refused as too stiff at 0.1 ms.
        let fixed = config.with_fixed_step(1e-4);
        assert!(matches!(
            fixed.validate(&params),
            Err(SimError::TooStiff { .. })
        ));
    }

    /// Found by `properties_input::gain_sets_are_refused_or_run_finite`: ΔT/h a hair above a
    /// whole number made the automatic step 2e-7 relative too long for the stiff servo, and an
    /// accepted gain set was refused as too stiff.
    #[test]
    fn the_auto_step_never_exceeds_the_stable_step() {
        let config = SimConfig {
            gains: Gains {
                kp_per_s: 0.0,
                kd: 0.0,
                kv_nm_per_rad_s: 551.243_199_993_828_1,
                sample_period_s: 0.017_196_786_979_620_234,
            },
            controller: ControllerKind::Pd,
            saturation: false,
            ..SimConfig::default()
        };
        let params = Params::default();
        let dt = config.validate(&params);
        assert!(dt.is_ok(), "{dt:?}");
        assert!(config.plant_dt_s(&params) <= config.stable_plant_step_s(&params));
    }

    #[test]
    fn a_step_that_does_not_divide_the_period_is_refused() {
        let config = SimConfig::default().with_fixed_step(3e-4);
        assert!(matches!(
            config.validate(&Params::default()),
            Err(SimError::StepNotDivisor { .. })
        ));
    }

    #[test]
    fn heavy_friction_shortens_the_auto_step() {
        let mut params = Params::default();
        params.friction.coulomb_nm = 1.0;
        let config = SimConfig::default();
        let dt = config.validate(&params).unwrap();
        assert!(dt < 1e-4, "{dt}");
    }
}
