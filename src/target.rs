//! The target pose: inverse kinematics for it, and what the UI reports about it.

use glam::DVec4;
use h4_core::{
    AssemblySide, IkError, PlatePose, ReferenceError, Robot, SingularityMeasures, WorkingMode,
};

use crate::error::TargetError;

/// A reachable pose with its motor angles and singularity measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved {
    pub pose: PlatePose,
    pub theta: DVec4,
    pub measures: SingularityMeasures,
    /// In another working mode than all-out: the arm stop the pose breaks. It is drawn anyway,
    /// to show the mode; a real H4 could not be there.
    pub beyond_stops: Option<IkError>,
}

/// Solves eq. (2) for the pose in the working mode, checks it is not (nearly) singular, breaks
/// no physical limit, and that the robot can get there from home without passing the parallel
/// singularity.
pub fn solve(robot: &Robot, pose: PlatePose, mode: WorkingMode) -> Result<Solved, TargetError> {
    let configuration = match robot.trackable_configuration(&pose, mode) {
        Err(ReferenceError::Ik(stop @ IkError::OutOfRange { .. }))
            if mode != WorkingMode::ELBOW_OUT =>
        {
            return beyond_stops(robot, pose, mode, stop);
        }
        other => other?,
    };
    match robot.assembly_side(configuration.theta, &pose) {
        AssemblySide::Home => {}
        other => return Err(TargetError::Assembly(other)),
    }
    Ok(Solved {
        pose,
        theta: configuration.theta,
        measures: configuration.singularity_measures(),
        beyond_stops: None,
    })
}

/// A pose of another working mode that eq. (2) solves only beyond the arm stops: shown, with
/// the stop it breaks, if it is clear of singularities.
fn beyond_stops(
    robot: &Robot,
    pose: PlatePose,
    mode: WorkingMode,
    stop: IkError,
) -> Result<Solved, TargetError> {
    let theta = robot
        .inverse_kinematics_ignoring_stops(&pose, mode)
        .map_err(ReferenceError::from)?;
    let configuration = robot.configuration(theta, &pose);
    configuration
        .check_well_conditioned()
        .map_err(ReferenceError::from)?;
    Ok(Solved {
        pose,
        theta,
        measures: configuration.singularity_measures(),
        beyond_stops: Some(stop),
    })
}

/// Kinematic mode: the robot sits at the last reachable target.
#[derive(Clone, Debug)]
pub struct KinematicState {
    pub last_good: Solved,
    /// Why the current target is not reachable, if it is not.
    pub error: Option<TargetError>,
    mode: WorkingMode,
}

impl KinematicState {
    /// Starts at `pose`, or at the robot's home if that is not reachable.
    pub fn new(robot: &Robot, pose: PlatePose, mode: WorkingMode) -> Option<Self> {
        let mut error = None;
        let solved = match solve(robot, pose, mode) {
            Ok(s) => s,
            Err(e) => {
                error = Some(e);
                solve(robot, robot.params().geometry.home, mode).ok()?
            }
        };
        Some(Self {
            last_good: solved,
            error,
            mode,
        })
    }

    /// Switches the working mode: the robot jumps to the target's solution in the new mode
    /// (a real robot would pass a serial singularity), or stays and says why not.
    pub fn set_working_mode(&mut self, robot: &Robot, mode: WorkingMode, target: PlatePose) {
        self.mode = mode;
        self.set_target(robot, target);
    }

    /// Tries a new target; on failure the robot stays where it was and the reason is kept.
    pub fn set_target(&mut self, robot: &Robot, pose: PlatePose) {
        match solve(robot, pose, self.mode) {
            Ok(s) => {
                self.last_good = s;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }
}
