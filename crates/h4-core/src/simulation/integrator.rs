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

/// θ̈ and the plate twist Ẋ at a configuration (closed, or an RK4 stage's) and θ̇; `torque`
/// gives τ from (θ, θ̇).
fn acceleration(
    plant: &Plant,
    configuration: &Configuration,
    theta_dot: DVec4,
    torque: &mut impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<(DVec4, DVec4), StepFailure> {
    let a_inverse = configuration.a_inverse()?;
    let motion = MotionKinematics::from_inverse(configuration, a_inverse, theta_dot);
    let tau = torque(configuration.theta, theta_dot);
    let acc = plant
        .forward_dynamics(&motion, tau, DVec4::ZERO)
        .map_err(StepFailure::Plant)?;
    Ok((acc, motion.twist))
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
    let mut configuration = robot
        .forward_configuration(state.theta, &state.pose, &FkSettings::default())
        .map_err(StepFailure::ForwardKinematics)?;
    integrate_from(
        robot,
        plant,
        state,
        &mut configuration,
        dt_s,
        integrator,
        torque,
    )
}

/// The state at a step's end before X is closed again on θ, with the configuration to close it
/// from (RK4's last stage, or the step's start for Euler).
struct Unclosed<'a> {
    theta: DVec4,
    theta_dot: DVec4,
    pose: PlatePose,
    nearby: &'a Configuration,
}

/// What one plant step integrates, and how.
struct Stepping<'a> {
    robot: &'a Robot,
    plant: &'a Plant,
    dt_s: f64,
    integrator: Integrator,
}

/// One step from the closed configuration `configuration` of `state`, X not closed, handed to
/// `finish` with `configuration` to write the closed end into (the step's 1 kB configurations
/// stay where they are built).
fn unclosed_end<R>(
    stepping: &Stepping<'_>,
    state: &PlantState,
    configuration: &mut Configuration,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
    finish: impl FnOnce(Unclosed<'_>, &mut Configuration) -> Result<R, StepFailure>,
) -> Result<R, StepFailure> {
    let &Stepping {
        robot,
        plant,
        dt_s,
        integrator,
    } = stepping;
    let start = &*configuration;
    let (q0, w0) = (state.theta, state.theta_dot);
    let (a1, x1) = acceleration(plant, start, w0, &mut torque)?;
    let x0 = start.pose.to_vec4();
    let at = |x: DVec4| PlatePose::from_vec4(x);
    match integrator {
        Integrator::SemiImplicitEuler => {
            let w = w0 + a1 * dt_s;
            let nearby = *start;
            let end = Unclosed {
                theta: q0 + w * dt_s,
                theta_dot: w,
                pose: at(x0 + x1 * dt_s),
                nearby: &nearby,
            };
            finish(end, configuration)
        }
        Integrator::Rk4 => {
            // RK4 on (θ, X, θ̇) with Ẋ = J(θ, X)·θ̇: the closure is invariant under this flow,
            // so a stage's (θ, X) leaves it only by the method's truncation error and needs no
            // forward kinematics; its arms and joint offsets are turned from the stage before.
            // The step's end is closed again.
            let stage = |theta, x, nearby: &Configuration| {
                robot.configuration_turned_from(nearby, theta, &at(x))
            };
            let h2 = 0.5 * dt_s;
            let w2 = w0 + a1 * h2;
            let c2 = stage(q0 + w0 * h2, x0 + x1 * h2, start);
            let (a2, x2) = acceleration(plant, &c2, w2, &mut torque)?;
            let w3 = w0 + a2 * h2;
            let c3 = stage(q0 + w2 * h2, x0 + x2 * h2, &c2);
            let (a3, x3) = acceleration(plant, &c3, w3, &mut torque)?;
            let w4 = w0 + a3 * dt_s;
            let c4 = stage(q0 + w3 * dt_s, x0 + x3 * dt_s, &c3);
            let (a4, x4) = acceleration(plant, &c4, w4, &mut torque)?;
            let end = Unclosed {
                theta: q0 + (w0 + 2.0 * w2 + 2.0 * w3 + w4) * (dt_s / 6.0),
                theta_dot: w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt_s / 6.0),
                pose: at(x0 + (x1 + 2.0 * x2 + 2.0 * x3 + x4) * (dt_s / 6.0)),
                nearby: &c4,
            };
            finish(end, configuration)
        }
    }
}

/// [`integrate_step`] from the closed configuration `configuration` of `state`, which becomes
/// the closed configuration at the step's end (left as it was when the step fails).
pub(crate) fn integrate_from(
    robot: &Robot,
    plant: &Plant,
    state: &PlantState,
    configuration: &mut Configuration,
    dt_s: f64,
    integrator: Integrator,
    torque: impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<PlantState, StepFailure> {
    let close = |end: Unclosed<'_>, closed: &mut Configuration| {
        // The step's end from sin θ and cos θ afresh, so the turned arms never drift.
        robot.forward_configuration_near_into(
            end.theta,
            &end.pose,
            end.nearby,
            &FkSettings::default(),
            closed,
        )?;
        Ok(PlantState {
            theta: end.theta,
            theta_dot: end.theta_dot,
            pose: closed.pose,
        })
    };
    let stepping = Stepping {
        robot,
        plant,
        dt_s,
        integrator,
    };
    unclosed_end(&stepping, state, configuration, torque, close)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Params, PlantOptions, WorkingMode};
    use glam::DVec3;

    /// RK4's X, integrated with θ through Ẋ = Jθ̇, ends a step of a fast motion on the closure
    /// of eq. 1 to RK4's local error, O(h⁵): the distance to the pose forward kinematics closes
    /// on the step's θ is 7.7e-12 m at h = 1 ms and shrinks about 32× when h is halved. Measured
    /// on wrong schemes: the last stage placed from the second stage's twist, 2.1e-10 m; X
    /// stepped by Euler (X + Ẋ·h), 1.3e-4 m.
    #[test]
    fn rk4_ends_a_step_on_the_closure() {
        let robot = Robot::new(Params::default()).unwrap();
        let plant = Plant::new(robot.params(), PlantOptions::default());
        let pose = PlatePose::new(DVec3::new(0.08, -0.05, -0.5), 0.3);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let start = robot.configuration(theta, &pose);
        let state = PlantState {
            theta,
            theta_dot: DVec4::new(4.0, -3.0, 2.0, 3.5),
            pose,
        };
        let torque = |_: DVec4, theta_dot: DVec4| DVec4::splat(2.0) - 0.5 * theta_dot;
        let distance = |integrator, dt_s| {
            let to_closure = |end: Unclosed<'_>, _: &mut Configuration| {
                let closed = robot.forward_configuration_near(
                    end.theta,
                    &end.pose,
                    end.nearby,
                    &FkSettings::default(),
                )?;
                Ok((end.pose.to_vec4() - closed.pose.to_vec4())
                    .abs()
                    .max_element())
            };
            let stepping = Stepping {
                robot: &robot,
                plant: &plant,
                dt_s,
                integrator,
            };
            let mut scratch = start;
            unclosed_end(&stepping, &state, &mut scratch, torque, to_closure).unwrap()
        };
        let (full, half) = (
            distance(Integrator::Rk4, 1e-3),
            distance(Integrator::Rk4, 5e-4),
        );
        eprintln!("RK4: {full:e} m at 1 ms, {half:e} m at 0.5 ms");
        assert!(full < 3e-11, "RK4's X is {full:e} m off the closure");
        assert!(full / half > 20.0, "halving h: {full:e} → {half:e} m");
        let euler = distance(Integrator::SemiImplicitEuler, 1e-3);
        assert!(
            euler > 1e-7,
            "Euler's X is only {euler:e} m off the closure"
        );
    }
}
