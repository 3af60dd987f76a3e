//! Kinematic quantities the dynamic models share at a state (θ, θ̇).

use glam::{DMat4, DVec4};

use crate::kinematics::{Configuration, SingularityError};

/// J, Ẋ = Jθ̇ and J̇θ̇ at one configuration and joint velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionKinematics<'a> {
    pub configuration: &'a Configuration,
    pub theta_dot: DVec4,
    /// J = A⁻¹B.
    pub jacobian: DMat4,
    /// Ẋ.
    pub twist: DVec4,
    /// J̇θ̇ = A⁻¹c: Ẍ when θ̈ = 0.
    pub twist_rate_bias: DVec4,
}

impl<'a> MotionKinematics<'a> {
    pub fn new(
        configuration: &'a Configuration,
        theta_dot: DVec4,
    ) -> Result<Self, SingularityError> {
        let jacobian = configuration.jacobian()?;
        let twist = jacobian * theta_dot;
        let twist_rate_bias = configuration.twist_rate_bias(theta_dot, twist)?;
        Ok(Self {
            configuration,
            theta_dot,
            jacobian,
            twist,
            twist_rate_bias,
        })
    }

    /// Jᵀ·w = B·(A⁻ᵀw): maps a plate-space force (f, m_z) to motor torques.
    pub fn transpose_map(&self, w: DVec4) -> DVec4 {
        self.jacobian.transpose() * w
    }
}
