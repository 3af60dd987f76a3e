//! One fixed plant step of the state (θ, θ̇), forward kinematics solved at every stage.

use glam::DVec4;

use crate::dynamics::{MotionKinematics, Plant, PlantError};
use crate::kinematics::{Configuration, FkError, FkSettings, Robot, SingularityError};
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

impl Integrator {
    /// Short name, as in the CLI's summary: `rk4`, `semi-implicit-euler`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::SemiImplicitEuler => "semi-implicit-euler",
        }
    }
}

/// Why a plant step failed: the plate could not be closed, the velocity model is singular, or
/// the mass matrix cannot be solved.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum StepFailure {
    #[error("the plate cannot be closed on the motor angles")]
    ForwardKinematics(#[from] FkError),
    #[error("the velocity model cannot be inverted")]
    Singular(#[from] SingularityError),
    #[error("the plant's equations of motion cannot be solved")]
    Plant(#[from] PlantError),
}

/// The closed configuration at an RK4 stage.
fn solve_stage(
    robot: &Robot,
    theta: DVec4,
    guess: &PlatePose,
    nearby: &Configuration,
    fk: &FkSettings,
) -> Result<Configuration, StepFailure> {
    robot
        .forward_configuration_stage(theta, guess, nearby, fk)
        .map_err(StepFailure::ForwardKinematics)
}

/// θ̈, the pose and the plate twist at a closed configuration; `torque` gives τ from (θ, θ̇).
fn acceleration(
    plant: &Plant,
    configuration: &Configuration,
    theta_dot: DVec4,
    torque: &mut impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<(DVec4, PlatePose, DVec4), StepFailure> {
    let theta = configuration.theta;
    let pose = configuration.pose;
    let motion = MotionKinematics::new(configuration, theta_dot).map_err(StepFailure::Singular)?;
    let tau = torque(theta, theta_dot);
    let acc = plant
        .forward_dynamics(&motion, tau, DVec4::ZERO)
        .map_err(StepFailure::Plant)?;
    Ok((acc, pose, motion.twist))
}

/// Advances the plant by `dt_s` with the torque law `torque(θ, θ̇)`.
pub fn integrate_step(
    robot: &Robot,
    plant: &Plant,
    state: &PlantState,
    dt_s: f64,
    integrator: Integrator,
    torque: impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<PlantState, StepFailure> {
    let start = robot
        .forward_configuration(state.theta, &state.pose, &FkSettings::default())
        .map_err(StepFailure::ForwardKinematics)?;
    integrate_from(robot, plant, state, &start, dt_s, integrator, torque).map(|(s, _)| s)
}

/// [`integrate_step`] from an already closed configuration of `state`; also returns the closed
/// configuration at the end of the step, to start the next one.
pub(crate) fn integrate_from(
    robot: &Robot,
    plant: &Plant,
    state: &PlantState,
    start: &Configuration,
    dt_s: f64,
    integrator: Integrator,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<(PlantState, Configuration), StepFailure> {
    let fk = FkSettings::default();
    let predict =
        |pose: &PlatePose, twist: DVec4, h: f64| PlatePose::from_vec4(pose.to_vec4() + twist * h);
    let (q0, w0) = (state.theta, state.theta_dot);
    let (a1, p1, x1) = acceleration(plant, start, w0, &mut torque)?;
    let c4;
    let (theta, theta_dot, guess, nearby) = match integrator {
        Integrator::SemiImplicitEuler => {
            let w = w0 + a1 * dt_s;
            (q0 + w * dt_s, w, predict(&p1, x1, dt_s), start)
        }
        Integrator::Rk4 => {
            let h2 = 0.5 * dt_s;
            let c2 = solve_stage(robot, q0 + w0 * h2, &predict(&p1, x1, h2), start, &fk)?;
            let (a2, p2, x2) = acceleration(plant, &c2, w0 + a1 * h2, &mut torque)?;
            let w2 = w0 + a1 * h2;
            let c3 = solve_stage(robot, q0 + w2 * h2, &p2, &c2, &fk)?;
            let (a3, p3, _) = acceleration(plant, &c3, w0 + a2 * h2, &mut torque)?;
            let w3 = w0 + a2 * h2;
            c4 = solve_stage(robot, q0 + w3 * dt_s, &predict(&p3, x2, h2), &c3, &fk)?;
            let (a4, p4, _) = acceleration(plant, &c4, w0 + a3 * dt_s, &mut torque)?;
            let w4 = w0 + a3 * dt_s;
            let theta = q0 + (w0 + 2.0 * w2 + 2.0 * w3 + w4) * (dt_s / 6.0);
            let theta_dot = w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt_s / 6.0);
            // The 4th stage sits at nearly the step's end: the best guess for the final solve.
            (theta, theta_dot, p4, &c4)
        }
    };
    // The step's end from sin θ and cos θ afresh, so the turned arms never drift.
    let end = robot
        .forward_configuration_near(theta, &guess, nearby, &fk)
        .map_err(StepFailure::ForwardKinematics)?;
    let next = PlantState {
        theta,
        theta_dot,
        pose: end.pose,
    };
    Ok((next, end))
}
