//! Which assembly mode a pose is in: the one the robot is built in (reached continuously from
//! home), its twin across the parallel singularity, or another closure of the same motor angles.

use glam::DVec4;

use super::{FkSettings, Robot, WorkingMode};
use crate::pose::PlatePose;

/// Poses closer than this (m, and rad for α) are the same solution of the closure.
const SAME_POSE_TOL: f64 = 1e-6;

/// Where a pose with motor angles θ lies relative to the robot's home assembly mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AssemblySide {
    /// Forward kinematics followed from home to θ lands on this pose: the robot can get here.
    Home,
    /// det A has the other sign than at home: the pose lies across the parallel singularity
    /// (near α = ±90°), and the robot would have to pass through it to get there.
    AcrossParallelSingularity,
    /// Same sign of det A, but θ closes on another pose from home: another assembly mode.
    OtherAssemblyMode,
}

impl AssemblySide {
    /// Plain words for a student.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Home => "reachable from home",
            Self::AcrossParallelSingularity => {
                "across the parallel singularity from home: the robot would pass through it to get there"
            }
            Self::OtherAssemblyMode => {
                "in another assembly mode: these motor angles also close on a different plate pose, the one the robot reaches from home"
            }
        }
    }
}

impl Robot {
    /// Classifies a pose whose motor angles θ = IK(pose) are known. The home configuration is
    /// taken in the elbow-out mode (the only one inside the stops at home).
    pub fn assembly_side(&self, theta: DVec4, pose: &PlatePose) -> AssemblySide {
        let reached = self.forward_kinematics_cold(theta, &FkSettings::default());
        if let Ok(found) = reached {
            let same = (found.position - pose.position).length() < SAME_POSE_TOL
                && (found.alpha_rad - pose.alpha_rad).abs() < SAME_POSE_TOL;
            if same {
                return AssemblySide::Home;
            }
        }
        let home = self.params().geometry.home;
        let det_home = self
            .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
            .map(|t| self.configuration(t, &home).a.determinant());
        let det_here = self.configuration(theta, pose).a.determinant();
        match det_home {
            Ok(d) if d.signum() != det_here.signum() => AssemblySide::AcrossParallelSingularity,
            _ => AssemblySide::OtherAssemblyMode,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use glam::DVec3;

    fn side(x: f64, z: f64, alpha_deg: f64) -> AssemblySide {
        let robot = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(x, 0.0, z), alpha_deg.to_radians());
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        robot.assembly_side(theta, &pose)
    }

    #[test]
    fn ordinary_poses_are_on_the_home_side() {
        assert_eq!(side(0.0, -0.52, 0.0), AssemblySide::Home);
        assert_eq!(side(0.1, -0.45, 45.0), AssemblySide::Home);
        assert_eq!(side(-0.1, -0.55, -60.0), AssemblySide::Home);
    }

    #[test]
    fn a_pose_past_ninety_degrees_is_across_the_singularity() {
        assert_eq!(
            side(0.0, -0.5, 95.0),
            AssemblySide::AcrossParallelSingularity
        );
        assert_eq!(
            side(0.0, -0.5, -95.0),
            AssemblySide::AcrossParallelSingularity
        );
    }
}
