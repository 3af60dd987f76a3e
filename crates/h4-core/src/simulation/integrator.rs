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

/// The configuration at an RK4 stage (θ, X), not closed: X is integrated with θ (Ẋ = Jθ̇),
/// so it leaves the closure (eq. 1) only by the method's truncation error, and the step's end
/// is closed again. The arms and joint offsets are turned from `nearby`'s.
fn stage_configuration(
    robot: &Robot,
    theta: DVec4,
    pose: &PlatePose,
    nearby: &Configuration,
) -> Configuration {
    robot.configuration_turned_from(nearby, theta, pose)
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
            // RK4 on (θ, X, θ̇) with Ẋ = J(θ, X)·θ̇: the closure is invariant under this flow,
            // so the stages need no forward kinematics.
            let h2 = 0.5 * dt_s;
            let x0 = p1.to_vec4();
            let at = |x: DVec4| PlatePose::from_vec4(x);
            let w2 = w0 + a1 * h2;
            let c2 = stage_configuration(robot, q0 + w0 * h2, &at(x0 + x1 * h2), start);
            let (a2, _, x2) = acceleration(plant, &c2, w2, &mut torque)?;
            let w3 = w0 + a2 * h2;
            let c3 = stage_configuration(robot, q0 + w2 * h2, &at(x0 + x2 * h2), &c2);
            let (a3, _, x3) = acceleration(plant, &c3, w3, &mut torque)?;
            let w4 = w0 + a3 * dt_s;
            c4 = stage_configuration(robot, q0 + w3 * dt_s, &at(x0 + x3 * dt_s), &c3);
            let (a4, _, x4) = acceleration(plant, &c4, w4, &mut torque)?;
            let theta = q0 + (w0 + 2.0 * w2 + 2.0 * w3 + w4) * (dt_s / 6.0);
            let theta_dot = w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt_s / 6.0);
            let pose = at(x0 + (x1 + 2.0 * x2 + 2.0 * x3 + x4) * (dt_s / 6.0));
            (theta, theta_dot, pose, &c4)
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
