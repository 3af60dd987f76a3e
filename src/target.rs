//! The target pose: inverse kinematics for it, and what the UI reports about it.

use glam::DVec4;
use h4_core::{CartesianSample, PlatePose, Robot, SingularityMeasures, WorkingMode};

/// A reachable pose with its motor angles and singularity measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved {
    pub pose: PlatePose,
    pub theta: DVec4,
    pub measures: SingularityMeasures,
}

/// Solves eq. (2) for the pose and checks it is not (nearly) singular. The error is the core's
/// message, ready for the UI.
pub fn solve(robot: &Robot, pose: PlatePose) -> Result<Solved, String> {
    let reference = robot
        .joint_reference(&CartesianSample::at_rest(pose), WorkingMode::ELBOW_OUT)
        .map_err(|e| e.to_string())?;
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
    pub error: Option<String>,
}

impl KinematicState {
    /// Starts at `pose`, or at the robot's home if that is not reachable.
    pub fn new(robot: &Robot, pose: PlatePose) -> Option<Self> {
        let mut error = None;
        let solved = match solve(robot, pose) {
            Ok(s) => s,
            Err(e) => {
                error = Some(e);
                solve(robot, robot.params().geometry.home).ok()?
            }
        };
        Some(Self {
            last_good: solved,
            error,
        })
    }

    /// Tries a new target; on failure the robot stays where it was and the reason is kept.
    pub fn set_target(&mut self, robot: &Robot, pose: PlatePose) {
        match solve(robot, pose) {
            Ok(s) => {
                self.last_good = s;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }
}
