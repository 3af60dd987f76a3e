//! Whether a plate trajectory stays within reach: IK in the working mode, clear of both
//! singularities and within the physical limits, sampled finely over the poses of one pass.

use super::SimError;
use crate::kinematics::{Robot, WorkingMode};
use crate::params::{Geometry, Limits, Params};
use crate::trajectory::PlateTrajectory;

/// Points a whole pass would be checked at before it is accepted: the spacing of the check.
const REACH_CHECK_SAMPLES: usize = 400;

/// The last trajectory found within reach, keyed on the robot's geometry and limits and the
/// working mode it was checked for. Runs that differ only in what is not in the key (gains,
/// masses, friction, the controller) skip the check: a gain map's cells, a sweep's rows.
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
    /// Checks `trajectory` for the robot of `params` in `mode` (skipped as
    /// [`Simulation::new_cached`](super::Simulation::new_cached) skips it), so that runs
    /// started from this cache do not check it again.
    pub fn check(
        &mut self,
        params: &Params,
        trajectory: &PlateTrajectory,
        mode: WorkingMode,
    ) -> Result<(), SimError> {
        self.check_for(&Robot::new(params.clone())?, trajectory, mode)
    }

    /// [`check_reachable`], unless the last trajectory this cache passed is `trajectory` for the
    /// same geometry, limits and mode.
    pub(crate) fn check_for(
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

/// Checks that the trajectory stays reachable, sampled finely over the part of a pass that
/// holds all its poses ([`PlateTrajectory::pose_span_s`]: reach depends on the pose alone), at
/// the spacing of [`REACH_CHECK_SAMPLES`] over a pass.
pub(crate) fn check_reachable(
    robot: &Robot,
    trajectory: &PlateTrajectory,
    mode: WorkingMode,
) -> Result<(), SimError> {
    trajectory.validate()?;
    let span = trajectory.pose_span_s();
    let n = if span > 0.0 {
        let share = (span / trajectory.duration_s()).clamp(0.0, 1.0);
        (REACH_CHECK_SAMPLES as f64 * share).ceil() as usize
    } else {
        0
    };
    for k in 0..=n {
        let t_s = if n == 0 {
            0.0
        } else {
            span * k as f64 / n as f64
        };
        robot
            .trackable_configuration(&trajectory.sample(t_s).pose, mode)
            .map_err(|source| SimError::Unreachable { t_s, source })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Branch;
    use crate::trajectory::{AdeptCycle, TrajectoryError};

    /// A cycle whose ends are in reach but whose lift is not (raised 0.4 m, to z = −0.12 m, at
    /// x = ±0.15 m) is refused, at a time inside its move: the check samples the path between
    /// the ends, not the ends alone. A negative dwell, which would leave part of the return
    /// unchecked, is refused as such.
    #[test]
    fn a_cycle_out_of_reach_between_its_ends_is_refused() {
        let robot = Robot::new(Params::default()).unwrap();
        let mode = WorkingMode::ELBOW_OUT;
        let mut high = AdeptCycle::new(0.84).unwrap();
        for end in [high.start, high.end] {
            assert!(robot.trackable_configuration(&end, mode).is_ok());
        }
        high.height_m = 0.4;
        match check_reachable(&robot, &PlateTrajectory::Adept(high), mode) {
            Err(SimError::Unreachable { t_s, .. }) => {
                assert!(t_s > high.dwell_s && t_s < high.outgoing_pass_s(), "{t_s}");
            }
            other => panic!("{other:?}"),
        }
        let mut negative = AdeptCycle::new(0.84).unwrap();
        negative.dwell_s = -0.01;
        assert!(matches!(
            check_reachable(&robot, &PlateTrajectory::Adept(negative), mode),
            Err(SimError::Trajectory(TrajectoryError::Invalid {
                field: "dwell_s",
                ..
            }))
        ));
    }

    /// A cache seeded as if it had passed a cycle that is out of reach (turned to 89°: a rod
    /// hits a lateral bar on the way) skips the check for exactly that key, and runs it,
    /// refusing the cycle, when any one part of the key differs.
    #[test]
    fn the_check_is_skipped_for_its_key_only() {
        let params = Params::default();
        let out_of_reach = |deg: f64| {
            PlateTrajectory::Adept(AdeptCycle::with_rotation(0.84, deg.to_radians()).unwrap())
        };
        let mode = WorkingMode::ELBOW_OUT;
        let seeded = ReachCache(Some(Checked {
            trajectory: out_of_reach(89.0),
            mode,
            geometry: params.geometry.clone(),
            limits: params.limits.clone(),
        }));
        let check = |params: &Params, degrees: f64, mode: WorkingMode| {
            seeded.clone().check(params, &out_of_reach(degrees), mode)
        };
        assert_eq!(check(&params, 89.0, mode), Ok(()));
        let mut other_mode = mode;
        other_mode.0[0] = Branch::ElbowIn;
        let mut longer_rods = params.clone();
        longer_rods.geometry.rod_length_m += 1e-3;
        let mut wider_stops = params.clone();
        wider_stops.limits.arm_max_rad += 1e-3;
        let unseeded = ReachCache::default().check(&params, &out_of_reach(89.0), mode);
        for (case, result) in [
            ("another trajectory", check(&params, 88.0, mode)),
            ("another working mode", check(&params, 89.0, other_mode)),
            ("another geometry", check(&longer_rods, 89.0, mode)),
            ("other limits", check(&wider_stops, 89.0, mode)),
            ("no cache", unseeded),
        ] {
            assert!(
                matches!(result, Err(SimError::Unreachable { .. })),
                "{case}: {result:?}"
            );
        }
    }
}
