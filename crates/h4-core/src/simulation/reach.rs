//! Whether a plate trajectory stays within reach: IK in the working mode, clear of both
//! singularities and within the physical limits, sampled finely over one pass.

use super::SimError;
use crate::kinematics::{Robot, WorkingMode};
use crate::params::{Geometry, Limits};
use crate::trajectory::PlateTrajectory;

/// Points checked along a trajectory before it is accepted.
const REACH_CHECK_SAMPLES: usize = 400;

/// The last trajectory found within reach, with what its check read: the robot's geometry and
/// limits and the working mode. Runs that differ only in what the check does not read (gains,
/// masses, friction, the controller) skip it: a gain map's cells, a sweep's rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReachCache(Option<Checked>);

#[derive(Clone, Debug, PartialEq)]
struct Checked {
    trajectory: PlateTrajectory,
    mode: WorkingMode,
    geometry: Geometry,
    limits: Limits,
}

impl ReachCache {
    /// [`check_reachable`], unless the last trajectory this cache passed is `trajectory` for the
    /// same geometry, limits and mode.
    pub(crate) fn check(
        &mut self,
        robot: &Robot,
        trajectory: &PlateTrajectory,
        mode: WorkingMode,
    ) -> Result<(), SimError> {
        let params = robot.params();
        let known = self.0.as_ref().is_some_and(|c| {
            c.trajectory == *trajectory
                && c.mode == mode
                && c.geometry == params.geometry
                && c.limits == params.limits
        });
        if !known {
            check_reachable(robot, trajectory, mode)?;
            self.0 = Some(Checked {
                trajectory: *trajectory,
                mode,
                geometry: params.geometry.clone(),
                limits: params.limits.clone(),
            });
        }
        Ok(())
    }
}

/// Checks that the trajectory stays reachable, sampled finely over one pass.
pub(crate) fn check_reachable(
    robot: &Robot,
    trajectory: &PlateTrajectory,
    mode: WorkingMode,
) -> Result<(), SimError> {
    let duration = trajectory.duration_s();
    let n = if duration > 0.0 {
        REACH_CHECK_SAMPLES
    } else {
        0
    };
    for k in 0..=n {
        let t_s = if n == 0 {
            0.0
        } else {
            duration * k as f64 / n as f64
        };
        robot
            .trackable_configuration(&trajectory.sample(t_s).pose, mode)
            .map_err(|source| SimError::Unreachable { t_s, source })?;
    }
    Ok(())
}
