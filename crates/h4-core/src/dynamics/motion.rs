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
        let a_inverse = configuration.a_inverse()?;
        let jacobian = configuration.jacobian_from(a_inverse);
        Ok(Self::from_jacobian(
            configuration,
            a_inverse,
            jacobian,
            theta_dot,
        ))
    }

    /// [`Self::new`] from A⁻¹ and J = A⁻¹B already at hand: the singularity checked once, and
    /// stages at one configuration share them.
    #[inline]
    pub(crate) fn from_jacobian(
        configuration: &'a Configuration,
        a_inverse: &DMat4,
        jacobian: DMat4,
        theta_dot: DVec4,
    ) -> Self {
        let twist = jacobian * theta_dot;
        let twist_rate_bias = configuration.twist_rate_bias_from(a_inverse, theta_dot, twist);
        Self {
            configuration,
            theta_dot,
            jacobian,
            twist,
            twist_rate_bias,
        }
    }

    /// Jᵀ·w = B·(A⁻ᵀw): maps a plate-space force (f, m_z) to motor torques.
    pub fn transpose_map(&self, w: DVec4) -> DVec4 {
        self.jacobian.transpose() * w
    }
}
