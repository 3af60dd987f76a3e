//! Why a simulation cannot start, or why a running one stopped.
//!
//! Each error says what happened in its own words; the cause, when there is one, is its
//! [`std::error::Error::source`] (print the chain with [`crate::ErrorChain`]).

use super::StepFailure;
use crate::params::ParamsError;
use crate::trajectory::{ReferenceError, TrajectoryError};

/// Why the simulation cannot start or go on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    #[error(
        "plant step must be in [{min_s:?} s, {max_s:?} s] and no longer than ΔT, got {value_s:?} s"
    )]
    PlantStep {
        value_s: f64,
        min_s: f64,
        max_s: f64,
    },
    #[error("the plant step {value_s:?} s must divide ΔT = {sample_period_s:?} s a whole number of times")]
    StepNotDivisor { value_s: f64, sample_period_s: f64 },
    /// The servo and friction are too stiff for the plant step: explicit integration would blow
    /// up (see [`crate::SimConfig::stable_plant_step_s`]).
    #[error("the plant step {value_s:?} s is too long for these gains and friction: at most {max_s:.2e} s is stable")]
    TooStiff { value_s: f64, max_s: f64 },
    /// No accepted plant step is stable: the automatic one would be below the shortest.
    #[error("the gains and friction are too stiff to simulate: they need a plant step of {needed_s:.1e} s, under the shortest allowed {min_s:?} s (lower Kv or the friction, or smooth the Coulomb friction more)")]
    TooStiffForAnyStep { needed_s: f64, min_s: f64 },
    #[error("the trajectory leaves the workspace at t = {t_s:.3} s")]
    Unreachable {
        t_s: f64,
        #[source]
        source: ReferenceError,
    },
    #[error("the target is out of reach")]
    TargetUnreachable(#[source] ReferenceError),
    #[error("the simulation stopped at t = {t_s:.4} s: {reason}{}", if reason.is_instability() { "; the closed loop is unstable (check the gains, ΔT and the torque limit)" } else { "" })]
    Halted { t_s: f64, reason: HaltReason },
}

impl SimError {
    /// The halt reason when the run stopped while running.
    pub fn halt_reason(&self) -> Option<&HaltReason> {
        match self {
            Self::Halted { reason, .. } => Some(reason),
            _ => None,
        }
    }
}

/// Why a running simulation stopped. All but [`HaltReason::ArmStop`] mean the closed loop went
/// unstable (gains, ΔT or torque limit); the variants say how it showed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HaltReason {
    #[error("the state is no longer a finite number")]
    NonFinite,
    #[error("the plate turned into the parallel singularity (α = {:.0}°)", .alpha_rad.to_degrees())]
    ParallelSingularity { alpha_rad: f64 },
    #[error("leg {leg} stretched into a serial singularity (arm and rod aligned)")]
    SerialSingularity { leg: usize },
    #[error("motor {motor} is {:.0}° off its reference", .error_rad.abs().to_degrees())]
    JointRunaway { motor: usize, error_rad: f64 },
    #[error("motor {motor} spins at {speed_rad_s:.3} rad/s, over {factor}× its rated {rated_rad_s} rad/s")]
    OverSpeed {
        motor: usize,
        speed_rad_s: f64,
        factor: f64,
        rated_rad_s: f64,
    },
    #[error("arm {arm} hit its mechanical stop at {:.1}°", .angle_rad.to_degrees())]
    ArmStop { arm: usize, angle_rad: f64 },
    #[error("the plant step failed")]
    Step(#[from] StepFailure),
    #[error("the desired trajectory has no joint reference")]
    Reference(#[from] ReferenceError),
    #[error("the dynamic model cannot give the feed-forward torque")]
    Model(#[source] crate::kinematics::SingularityError),
}

impl HaltReason {
    /// Whether the stop means the closed loop is unstable (rather than a mechanical stop).
    pub fn is_instability(&self) -> bool {
        !matches!(self, Self::ArmStop { .. })
    }
}
