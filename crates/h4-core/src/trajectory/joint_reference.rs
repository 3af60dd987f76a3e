//! Joint-space reference θd, θ̇d, θ̈d from a plate trajectory, through IK and the velocity model.

use glam::DVec4;

use super::CartesianSample;
use crate::kinematics::{
    Configuration, IkError, LimitViolation, Robot, SingularityError, WorkingMode,
};
use crate::pose::PlatePose;

/// Desired motor motion at one instant, with the plate motion it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference {
    pub theta: DVec4,
    pub theta_dot: DVec4,
    pub theta_ddot: DVec4,
    pub plate: CartesianSample,
    pub configuration: Configuration,
}

/// Why a plate sample has no joint reference.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    #[error(transparent)]
    Ik(#[from] IkError),
    #[error(transparent)]
    Singular(#[from] SingularityError),
    #[error(transparent)]
    Limit(#[from] LimitViolation),
}

impl Robot {
    /// θd = IK(Xd), θ̇d = B⁻¹A·Ẋd, θ̈d = B⁻¹(A·Ẍd − c). Checks the singularities, not the
    /// physical limits (see [`Robot::trackable_configuration`]).
    pub fn joint_reference(
        &self,
        plate: &CartesianSample,
        mode: WorkingMode,
    ) -> Result<JointReference, ReferenceError> {
        let configuration = self.conditioned_configuration(&plate.pose, mode)?;
        let (theta_dot, theta_ddot) = joint_rates(&configuration, plate)?;
        Ok(JointReference {
            theta: configuration.theta,
            theta_dot,
            theta_ddot,
            plate: *plate,
            configuration,
        })
    }

    /// [`Robot::joint_reference`] written into `reference` (which holds a meaningless mix of
    /// old and new parts when this fails): a run's reference is about 1 kB, and building it in
    /// place spares copying it out of each `Result` on the way.
    pub(crate) fn joint_reference_into(
        &self,
        plate: &CartesianSample,
        mode: WorkingMode,
        reference: &mut JointReference,
    ) -> Result<(), ReferenceError> {
        let (arms, offsets) = self.inverse_arm_points(&plate.pose, mode)?;
        reference.configuration = self.configuration_from_arms(&arms, &plate.pose, offsets);
        let configuration = &reference.configuration;
        configuration.check_well_conditioned()?;
        (reference.theta_dot, reference.theta_ddot) = joint_rates(configuration, plate)?;
        reference.theta = configuration.theta;
        reference.plate = *plate;
        Ok(())
    }

    /// The configuration at a desired pose if it can be tracked: IK exists in `mode`, the
    /// configuration keeps clear of both singularities (the checks of [`Robot::joint_reference`]
    /// without the rates) and breaks none of the robot's physical limits.
    pub fn trackable_configuration(
        &self,
        pose: &PlatePose,
        mode: WorkingMode,
    ) -> Result<Configuration, ReferenceError> {
        let configuration = self.conditioned_configuration(pose, mode)?;
        self.check_limits(&configuration)?;
        Ok(configuration)
    }

    /// IK in `mode` and a configuration clear of both singularities. The physical limits are
    /// left to [`Robot::trackable_configuration`], which a simulation applies to its whole
    /// trajectory before it runs.
    fn conditioned_configuration(
        &self,
        pose: &PlatePose,
        mode: WorkingMode,
    ) -> Result<Configuration, ReferenceError> {
        let (arms, offsets) = self.inverse_arm_points(pose, mode)?;
        let configuration = self.configuration_from_arms(&arms, pose, offsets);
        configuration.check_well_conditioned()?;
        Ok(configuration)
    }
}

/// θ̇d = B⁻¹A·Ẋd and θ̈d = B⁻¹(A·Ẍd − c) at the configuration of the plate sample's pose.
fn joint_rates(
    configuration: &Configuration,
    plate: &CartesianSample,
) -> Result<(DVec4, DVec4), SingularityError> {
    let theta_dot = configuration.joint_rates(plate.velocity)?;
    let theta_ddot =
        configuration.joint_accelerations(theta_dot, plate.velocity, plate.acceleration)?;
    Ok((theta_dot, theta_ddot))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{AdeptCycle, PlateTrajectory};
    use crate::Params;
    use glam::DVec3;

    /// The simulator's reference, built in place over the last one, is the public one field
    /// for field, and refuses what that refuses, with the same error.
    #[test]
    fn a_reference_built_in_place_is_the_fresh_one() {
        let robot = Robot::new(Params::default()).unwrap();
        let cycle = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
        let mode = WorkingMode::ELBOW_OUT;
        let mut in_place = robot.joint_reference(&cycle.sample(0.0), mode).unwrap();
        for k in 1..=84 {
            let sample = cycle.sample(f64::from(k) * 0.01);
            let fresh = robot.joint_reference(&sample, mode).unwrap();
            robot
                .joint_reference_into(&sample, mode, &mut in_place)
                .unwrap();
            assert_eq!(in_place, fresh, "sample {k}");
        }
        // Refused by IK (out of reach) and by the conditioning (α = 90°: the parallel
        // singularity), the same way.
        let far = PlatePose::new(DVec3::new(0.0, 0.0, -1.2), 0.0);
        let turned = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 90_f64.to_radians());
        for (pose, singular) in [(far, false), (turned, true)] {
            let sample = CartesianSample::at_rest(pose);
            let fresh = robot.joint_reference(&sample, mode).err();
            assert_eq!(
                matches!(fresh, Some(ReferenceError::Singular(_))),
                singular,
                "{fresh:?}"
            );
            assert!(fresh.is_some());
            let built = robot.joint_reference_into(&sample, mode, &mut in_place);
            assert_eq!(built.err(), fresh);
        }
    }
}
