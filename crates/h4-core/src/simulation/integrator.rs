//! One fixed plant step of the state (θ, θ̇), forward kinematics solved at every stage.

use glam::DVec4;

use crate::dynamics::{MotionKinematics, Plant};
use crate::kinematics::{FkSettings, Robot};
use crate::pose::PlatePose;

/// Plant state: motor angles and speeds, and the plate pose they close on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    pub theta: DVec4,
    pub theta_dot: DVec4,
    /// X = FK(θ), kept to warm-start the next solve.
    pub pose: PlatePose,
}

/// Time-stepping scheme.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta (default).
    #[default]
    Rk4,
    /// Symplectic (semi-implicit) Euler: one evaluation per step.
    SemiImplicitEuler,
}

/// Why a step failed: forward kinematics, a singular configuration or a singular mass matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure(pub String);

/// θ̈ and the plate twist at a state; `torque` gives τ from (θ, θ̇).
fn acceleration(
    robot: &Robot,
    plant: &Plant,
    theta: DVec4,
    theta_dot: DVec4,
    guess: &PlatePose,
    torque: &mut impl FnMut(DVec4, DVec4) -> DVec4,
    fk: &FkSettings,
) -> Result<(DVec4, PlatePose, DVec4), StepFailure> {
    let pose = robot
        .forward_kinematics(theta, guess, fk)
        .map_err(|e| StepFailure(e.to_string()))?;
    let motion = MotionKinematics::new(robot.configuration(theta, &pose), theta_dot)
        .map_err(|e| StepFailure(e.to_string()))?;
    let tau = torque(theta, theta_dot);
    let acc = plant
        .forward_dynamics(&motion, tau, DVec4::ZERO)
        .map_err(|e| StepFailure(e.to_string()))?;
    Ok((acc, pose, motion.twist))
}

/// Advances the plant by `dt_s` with the torque law `torque(θ, θ̇)`.
pub fn integrate_step(
    robot: &Robot,
    plant: &Plant,
    state: &PlantState,
    dt_s: f64,
    integrator: Integrator,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<PlantState, StepFailure> {
    let fk = FkSettings::default();
    let predict = |pose: &PlatePose, twist: DVec4, h: f64| PlatePose::from_vec4(pose.to_vec4() + twist * h);
    let (q0, w0) = (state.theta, state.theta_dot);
    let (a1, p1, x1) = acceleration(robot, plant, q0, w0, &state.pose, &mut torque, &fk)?;
    let (theta, theta_dot, guess) = match integrator {
        Integrator::SemiImplicitEuler => {
            let w = w0 + a1 * dt_s;
            (q0 + w * dt_s, w, predict(&p1, x1, dt_s))
        }
        Integrator::Rk4 => {
            let h2 = 0.5 * dt_s;
            let (a2, p2, x2) =
                acceleration(robot, plant, q0 + w0 * h2, w0 + a1 * h2, &predict(&p1, x1, h2), &mut torque, &fk)?;
            let w2 = w0 + a1 * h2;
            let (a3, p3, _) =
                acceleration(robot, plant, q0 + w2 * h2, w0 + a2 * h2, &p2, &mut torque, &fk)?;
            let w3 = w0 + a2 * h2;
            let (a4, _, _) =
                acceleration(robot, plant, q0 + w3 * dt_s, w0 + a3 * dt_s, &predict(&p3, x2, h2), &mut torque, &fk)?;
            let w4 = w0 + a3 * dt_s;
            let theta = q0 + (w0 + 2.0 * w2 + 2.0 * w3 + w4) * (dt_s / 6.0);
            let theta_dot = w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt_s / 6.0);
            (theta, theta_dot, predict(&p1, x1, dt_s))
        }
    };
    let pose = robot
        .forward_kinematics(theta, &guess, &fk)
        .map_err(|e| StepFailure(e.to_string()))?;
    Ok(PlantState {
        theta,
        theta_dot,
        pose,
    })
}
