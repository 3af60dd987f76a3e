//! Kinematics, dynamics and control of the H4 parallel robot.
//!
//! The model follows Choi et al., "Design and Control of a Novel 4-DOFs Parallel Robot H4"
//! (ICRA 2003), completed by `shared/design/h4-model.md`. Equation numbers in the docs are the
//! paper's. f64 and SI units throughout; angles in radians.

mod control;
mod dynamics;
mod kinematics;
mod linalg;
mod model_limits;
mod params;
mod pose;
mod scenarios;
mod simulation;
#[cfg(test)]
mod test_noise;
mod trajectory;

pub use control::axis_loop_stability;
pub use control::sampled_loop_stability;
pub use control::sampled_loop_stability_at;
pub use control::servo_torque;
pub use control::velocity_command;
pub use control::CommandTiming;
pub use control::ControllerInput;
pub use control::ControllerKind;
pub use control::Gains;
pub use control::InstabilityCause;
pub use control::LoopStability;
pub use control::LoopVerdict;
pub use control::ServoOutput;
pub use control::StabilityError;
pub use control::MARGINAL_RINGING_RATIO;
pub use dynamics::Energy;
pub use dynamics::MotionKinematics;
pub use dynamics::Plant;
pub use dynamics::PlantError;
pub use dynamics::PlantOptions;
pub use dynamics::RodMassModel;
pub use dynamics::SimplifiedModel;
pub use kinematics::AssemblyError;
pub use kinematics::AssemblyMode;
pub use kinematics::AssemblyModes;
pub use kinematics::AssemblySide;
pub use kinematics::Branch;
pub use kinematics::Configuration;
pub use kinematics::FkError;
pub use kinematics::FkSettings;
pub use kinematics::IkError;
pub use kinematics::Leg;
pub use kinematics::LimitViolation;
pub use kinematics::Robot;
pub use kinematics::RobotPoints;
pub use kinematics::SingularityError;
pub use kinematics::SingularityMeasures;
pub use kinematics::WorkingMode;
pub use kinematics::WorkspaceCell;
pub use kinematics::WorkspaceSlice;
pub use kinematics::MAX_ASSEMBLY_MODES;
pub use kinematics::{Semiaxis, Transmission};
pub use kinematics::{SlicePlane, WorkspaceError, MAX_SLICE_CELLS};
pub use kinematics::{PLATE_ROLL_BAND_M, PLATE_ROLL_BAND_RAD};
pub use model_limits::{model_limits_text, ModelLimit, MODEL_LIMITS};
pub use params::Friction;
pub use params::Geometry;
pub use params::Inertia;
pub use params::Limits;
pub use params::Params;
pub use params::ParamsError;
pub use pose::PlatePose;
pub use scenarios::{PaperScenario, PAPER_SCENARIOS};
pub use simulation::integrate_step;
pub use simulation::run_cycle;
pub use simulation::run_cycle_outcome;
pub use simulation::run_cycle_outcome_cached;
pub use simulation::run_cycle_recorded;
pub use simulation::CycleOutcome;
pub use simulation::CycleRun;
pub use simulation::HaltReason;
pub use simulation::Integrator;
pub use simulation::Metrics;
pub use simulation::PlantState;
pub use simulation::PlantStep;
pub use simulation::ReachCache;
pub use simulation::RunReport;
pub use simulation::SimConfig;
pub use simulation::SimError;
pub use simulation::Simulation;
pub use simulation::StepFailure;
pub use simulation::StepRecord;
pub use simulation::{
    cycle_of, law_description, min_cycle_time, probe_cycle, Binding, CycleProbe, MinCycle,
    MinCycleError, MinCycleSearch, MIN_CYCLE_WINDOW_MS,
};
pub use trajectory::AdeptCycle;
pub use trajectory::CartesianSample;
pub use trajectory::JointReference;
pub use trajectory::MotionLaw;
pub use trajectory::PlateTrajectory;
pub use trajectory::PointToPoint;
pub use trajectory::ReferenceError;
pub use trajectory::TrajectoryError;

pub use glam::{DMat4, DVec3, DVec4};

/// Shows an error with its chain of causes, "what: why: why", on one line.
#[derive(Debug, Clone, Copy)]
pub struct ErrorChain<'a>(pub &'a dyn std::error::Error);

impl std::fmt::Display for ErrorChain<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)?;
        let mut cause = self.0.source();
        while let Some(e) = cause {
            write!(f, ": {e}")?;
            cause = e.source();
        }
        Ok(())
    }
}
