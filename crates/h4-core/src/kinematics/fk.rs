//! Forward kinematics by Newton–Raphson on the closure equations (paper §3.3).
//!
//! f_i(X) = |C_i(X) − B_i(θ)|² − M², whose Jacobian ∂f/∂X is 2A.

use glam::DVec4;

use super::configuration::ArmPoints;
use super::{Configuration, Robot, WorkingMode};
use crate::pose::PlatePose;

/// Newton–Raphson settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkSettings {
    /// Converged when every closure error ||B_iC_i| − M| is below this (m). Default 1e-12.
    pub tolerance_m: f64,
    /// Iterations allowed from a warm start. Default 25.
    pub max_iterations: usize,
    /// Sub-steps of the continuation path used from a cold start. Default 16.
    pub continuation_steps: usize,
}

/// Frozen-Jacobian steps tried by [`Robot::forward_configuration_near`] before full Newton.
const CHORD_ITERATIONS: usize = 3;

impl Default for FkSettings {
    fn default() -> Self {
        Self {
            tolerance_m: 1e-12,
            max_iterations: 25,
            continuation_steps: 16,
        }
    }
}

/// Why forward kinematics failed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FkError {
    #[error("the motor angles are not finite")]
    NonFinite,
    #[error("forward kinematics did not converge after {iterations} iterations (closure error {residual_m:.2e} m)")]
    NotConverged { iterations: usize, residual_m: f64 },
    #[error("forward kinematics met a parallel singularity")]
    Singular,
}

impl Robot {
    /// Warm-started forward kinematics: the plate pose for motor angles θ, starting from `guess`
    /// (the last known pose). Converges quadratically in a few iterations near the answer.
    pub fn forward_kinematics(
        &self,
        theta: DVec4,
        guess: &PlatePose,
        settings: &FkSettings,
    ) -> Result<PlatePose, FkError> {
        self.forward_configuration(theta, guess, settings)
            .map(|c| c.pose)
    }

    /// Forward kinematics returning the whole converged [`Configuration`] (A, B and positions),
    /// so callers need not rebuild it.
    pub fn forward_configuration(
        &self,
        theta: DVec4,
        guess: &PlatePose,
        settings: &FkSettings,
    ) -> Result<Configuration, FkError> {
        if !theta.is_finite() || !guess.is_finite() {
            return Err(FkError::NonFinite);
        }
        let m = self.params().geometry.rod_length_m;
        let arms = self.arm_points(theta);
        let mut x = guess.to_vec4();
        let mut residual = f64::INFINITY;
        for iteration in 0..=settings.max_iterations {
            let pose = PlatePose::from_vec4(x);
            let cfg =
                self.configuration_from_arms(&arms, &pose, self.joint_offsets(pose.alpha_rad));
            let f = DVec4::from_array(cfg.rods.map(|s| s.length_squared() - m * m));
            // ||s| − M| = |f| / (|s| + M) ≈ |f| / 2M.
            residual = (f.abs() / (2.0 * m)).max_element();
            if !residual.is_finite() {
                break;
            }
            if residual < settings.tolerance_m {
                return Ok(cfg);
            }
            if iteration == settings.max_iterations {
                break;
            }
            let Ok(a_inv) = cfg.a_inverse() else {
                return Err(FkError::Singular);
            };
            let step = -(*a_inv * f) * 0.5;
            // Limit a step to a fraction of the rod length so a bad guess cannot fly away.
            let limit = 0.25 * m;
            let len = step.truncate().length().max(step.w.abs() * m);
            let scale = if len > limit { limit / len } else { 1.0 };
            x += step * scale;
        }
        Err(FkError::NotConverged {
            iterations: settings.max_iterations,
            residual_m: residual,
        })
    }

    /// Forward kinematics from a nearby closed configuration (e.g. the previous integration
    /// stage): the first Newton step reuses its A⁻¹ (a chord step), so a good guess costs one
    /// configuration instead of two. Falls back to full Newton when that is not enough.
    pub fn forward_configuration_near(
        &self,
        theta: DVec4,
        guess: &PlatePose,
        nearby: &Configuration,
        settings: &FkSettings,
    ) -> Result<Configuration, FkError> {
        let mut closed = *nearby;
        self.forward_configuration_near_into(theta, guess, nearby, settings, &mut closed)?;
        Ok(closed)
    }

    /// [`Robot::forward_configuration_near`] written into `closed` (left as it was when it
    /// fails), which spares a hot caller copying the 1 kB configuration out of the `Result`.
    pub(crate) fn forward_configuration_near_into(
        &self,
        theta: DVec4,
        guess: &PlatePose,
        nearby: &Configuration,
        settings: &FkSettings,
        closed: &mut Configuration,
    ) -> Result<(), FkError> {
        let arms = self.arm_points(theta);
        if !arms.theta.is_finite() || !guess.is_finite() {
            return Err(FkError::NonFinite);
        }
        let Ok(a_inv) = nearby.a_inverse() else {
            *closed = self.forward_configuration(arms.theta, guess, settings)?;
            return Ok(());
        };
        // Positions only, A⁻¹ frozen; each iteration shrinks the error by about the relative
        // change of A since `nearby` (~1e-4 within a plant step).
        let mut x = *guess;
        for iteration in 0..=CHORD_ITERATIONS {
            let offsets = self.joint_offsets(x.alpha_rad);
            let f = self.closure_function(&arms, &x, &offsets);
            let residual = (f.abs() / (2.0 * self.params().geometry.rod_length_m)).max_element();
            let last = iteration == CHORD_ITERATIONS;
            if residual < 0.01 * settings.tolerance_m || (last && residual < settings.tolerance_m) {
                *closed = self.configuration_from_arms(&arms, &x, offsets);
                return Ok(());
            }
            if last || !residual.is_finite() {
                break;
            }
            x = PlatePose::from_vec4(x.to_vec4() - (*a_inv * f) * 0.5);
        }
        *closed = self.forward_configuration(arms.theta, &x, settings)?;
        Ok(())
    }

    /// f_i = |C_i(X) − B_i(θ)|² − M², the closure of eq. (1) squared.
    fn closure_function(
        &self,
        arms: &ArmPoints,
        pose: &PlatePose,
        joint_offsets: &[glam::DVec3; 2],
    ) -> DVec4 {
        let m = self.params().geometry.rod_length_m;
        DVec4::from_array(std::array::from_fn(|i| {
            (self.attachment(i, pose, joint_offsets) - arms.elbows[i]).length_squared() - m * m
        }))
    }

    /// Forward kinematics without a guess: follows θ from the home configuration in small
    /// steps (continuation), so it lands on the home assembly mode (plate below the base).
    pub fn forward_kinematics_cold(
        &self,
        theta: DVec4,
        settings: &FkSettings,
    ) -> Result<PlatePose, FkError> {
        if !theta.is_finite() {
            return Err(FkError::NonFinite);
        }
        let home = self.params().geometry.home;
        let Ok(theta_home) = self.inverse_kinematics(&home, WorkingMode::ELBOW_OUT) else {
            return Err(FkError::NotConverged {
                iterations: 0,
                residual_m: f64::INFINITY,
            });
        };
        let mut pose = home;
        let steps = settings.continuation_steps.max(1);
        let mut done = 0.0;
        let mut stride = 1.0 / steps as f64;
        while done < 1.0 {
            let next = (done + stride).min(1.0);
            let theta_next = theta_home + (theta - theta_home) * next;
            match self.forward_kinematics(theta_next, &pose, settings) {
                Ok(p) => {
                    pose = p;
                    done = next;
                }
                Err(e) if stride < 1e-4 => return Err(e),
                Err(_) => stride *= 0.5,
            }
        }
        Ok(pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use glam::DVec3;

    #[test]
    fn cold_start_recovers_an_off_centre_pose() {
        let robot = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(0.12, -0.08, -0.45), 0.4);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let found = robot
            .forward_kinematics_cold(theta, &FkSettings::default())
            .unwrap();
        assert!((found.position - pose.position).length() < 1e-10);
        assert!((found.alpha_rad - pose.alpha_rad).abs() < 1e-10);
    }

    #[test]
    fn non_finite_angles_are_an_error() {
        let robot = Robot::new(Params::default()).unwrap();
        let theta = DVec4::new(f64::NAN, 0.0, 0.0, 0.0);
        assert_eq!(
            robot.forward_kinematics(theta, &PlatePose::default(), &FkSettings::default()),
            Err(FkError::NonFinite)
        );
    }
}
