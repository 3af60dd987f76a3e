//! The target pose: inverse kinematics for it, and what the UI reports about it.

use glam::DVec4;
use h4_core::{AssemblySide, CartesianSample, PlatePose, Robot, SingularityMeasures, WorkingMode};

use crate::error::TargetError;

/// A reachable pose with its motor angles and singularity measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved {
    pub pose: PlatePose,
    pub theta: DVec4,
    pub measures: SingularityMeasures,
}

/// Solves eq. (2) for the pose in the working mode, checks it is not (nearly) singular, and
/// that the robot can get there from home without passing the parallel singularity.
pub fn solve(robot: &Robot, pose: PlatePose, mode: WorkingMode) -> Result<Solved, TargetError> {
    let reference = robot.joint_reference(&CartesianSample::at_rest(pose), mode)?;
    match robot.assembly_side(reference.theta, &pose) {
        AssemblySide::Home => {}
        other => return Err(TargetError::Assembly(other)),
    }
    Ok(Solved {
        pose,
        theta: reference.theta,
        measures: reference.configuration.singularity_measures(),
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
