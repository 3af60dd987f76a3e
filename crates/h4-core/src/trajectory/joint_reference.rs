//! Joint-space reference θd, θ̇d, θ̈d from a plate trajectory, through IK and the velocity model.

use glam::DVec4;

use super::CartesianSample;
use crate::kinematics::{Configuration, IkError, Robot, SingularityError, WorkingMode};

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
}

impl Robot {
    /// θd = IK(Xd), θ̇d = B⁻¹A·Ẋd, θ̈d = B⁻¹(A·Ẍd − c).
    pub fn joint_reference(
        &self,
        plate: &CartesianSample,
        mode: WorkingMode,
    ) -> Result<JointReference, ReferenceError> {
        let theta = self.inverse_kinematics(&plate.pose, mode)?;
        let configuration = self.configuration(theta, &plate.pose);
        configuration.check_well_conditioned()?;
        let theta_dot = configuration.joint_rates(plate.velocity)?;
        let theta_ddot =
            configuration.joint_accelerations(theta_dot, plate.velocity, plate.acceleration)?;
        Ok(JointReference {
            theta,
            theta_dot,
            theta_ddot,
            plate: *plate,
            configuration,
        })
    }
}
