//! One fixed plant step of the state (θ, θ̇), forward kinematics solved at the step's end.

use glam::{DMat4, DVec4};

use crate::dynamics::{MotionKinematics, Plant, PlantError};
use crate::kinematics::{Configuration, FkError, FkSettings, Robot, SingularityError};
use crate::linalg::PositiveDefiniteInverse;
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
    /// The default: Runge–Kutta–Nyström of 4th order for θ̈ = f(θ, θ̇) (Nyström's method for
    /// second-order equations that depend on the velocity, as in Kreyszig's *Advanced
    /// Engineering Mathematics*, §21.3). Its second and third stages share one position, so one
    /// configuration and one inverted mass matrix serve both: a step builds two stage
    /// configurations and three mass matrices, RK4 three and four. On the drive's damping it is
    /// RK4: its velocity stages are RK4's.
    #[default]
    Rkn4,
    /// Classical 4th-order Runge–Kutta on (θ, X, θ̇).
    Rk4,
    /// Symplectic (semi-implicit) Euler: one evaluation per step.
    SemiImplicitEuler,
}

impl Integrator {
    /// Short name, as in the CLI's summary: `rkn4`, `rk4`, `semi-implicit-euler`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rkn4 => "rkn4",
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

/// What a stage's θ̈ takes from its configuration alone, not from θ̇: A⁻¹, J = A⁻¹B and M(θ)
/// inverted. Stages at one configuration share it.
struct ConfigurationTerms<'a> {
    configuration: &'a Configuration,
    a_inverse: &'a DMat4,
    jacobian: DMat4,
    mass_inverse: PositiveDefiniteInverse,
}

/// A stage's θ̈, its plate twist Ẋ = Jθ̇ and the plate's acceleration Ẍ = Jθ̈ + J̇θ̇.
#[derive(Clone, Copy)]
struct StageRates {
    theta_ddot: DVec4,
    twist: DVec4,
    twist_rate: DVec4,
}

impl<'a> ConfigurationTerms<'a> {
    #[inline]
    fn new(plant: &Plant, configuration: &'a Configuration) -> Result<Self, StepFailure> {
        let a_inverse = configuration.a_inverse()?;
        let jacobian = configuration.jacobian_from(a_inverse);
        let mass_inverse = plant.inverse_mass_matrix(configuration, &jacobian)?;
        Ok(Self {
            configuration,
            a_inverse,
            jacobian,
            mass_inverse,
        })
    }

    /// The rates at θ̇; `torque` gives τ from (θ, θ̇).
    #[inline]
    fn rates(
        &self,
        plant: &Plant,
        theta_dot: DVec4,
        torque: &mut impl FnMut(DVec4, DVec4) -> DVec4,
    ) -> StageRates {
        let motion = MotionKinematics::from_jacobian(
            self.configuration,
            self.a_inverse,
            self.jacobian,
            theta_dot,
        );
        let tau = torque(self.configuration.theta, theta_dot);
        let theta_ddot = plant.acceleration(&motion, &self.mass_inverse, tau, DVec4::ZERO);
        StageRates {
            theta_ddot,
            twist: motion.twist,
            twist_rate: self.jacobian * theta_ddot + motion.twist_rate_bias,
        }
    }
}

/// The rates at a configuration of its own and θ̇.
#[inline]
fn rates_at(
    plant: &Plant,
    configuration: &Configuration,
    theta_dot: DVec4,
    torque: &mut impl FnMut(DVec4, DVec4) -> DVec4,
) -> Result<StageRates, StepFailure> {
    Ok(ConfigurationTerms::new(plant, configuration)?.rates(plant, theta_dot, torque))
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
/// from (the last stage's, or the step's start for Euler).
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

impl Stepping<'_> {
    /// A stage's configuration at (θ, X): its arms and joint offsets turned from the stage
    /// before. The schemes integrate X with θ (RK4 through Ẋ = J(θ, X)·θ̇, RKN4 through
    /// Ẍ = Jθ̈ + J̇θ̇), and the closure is invariant under that flow, so a stage's (θ, X) leaves it only by the method's truncation error and
    /// needs no forward kinematics. The step's end is closed again.
    #[inline]
    fn stage(&self, theta: DVec4, x: DVec4, nearby: &Configuration) -> Configuration {
        self.robot
            .configuration_turned_from(nearby, theta, &PlatePose::from_vec4(x))
    }
}

/// One step from the closed configuration `configuration` of `state`, X not closed, handed to
/// `finish` with `configuration` to write the closed end into (the step's 1 kB configurations
/// stay where they are built). Every scheme starts from the rates at the step's start.
fn unclosed_end<R>(
    stepping: &Stepping<'_>,
    state: &PlantState,
    configuration: &mut Configuration,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
    finish: impl FnOnce(Unclosed<'_>, &mut Configuration) -> Result<R, StepFailure>,
) -> Result<R, StepFailure> {
    let first = rates_at(stepping.plant, configuration, state.theta_dot, &mut torque)?;
    let start = StepStart { state, first };
    match stepping.integrator {
        Integrator::SemiImplicitEuler => euler_end(stepping, &start, configuration, finish),
        Integrator::Rk4 => rk4_end(stepping, &start, configuration, torque, finish),
        Integrator::Rkn4 => rkn4_end(stepping, &start, configuration, torque, finish),
    }
}

/// A step's start: the state and the rates at its closed configuration.
struct StepStart<'a> {
    state: &'a PlantState,
    first: StageRates,
}

/// Semi-implicit Euler: θ̇ first, then θ and X with it.
fn euler_end<R>(
    stepping: &Stepping<'_>,
    &StepStart { state, first }: &StepStart<'_>,
    configuration: &mut Configuration,
    finish: impl FnOnce(Unclosed<'_>, &mut Configuration) -> Result<R, StepFailure>,
) -> Result<R, StepFailure> {
    let (h, start) = (stepping.dt_s, *configuration);
    let w = state.theta_dot + first.theta_ddot * h;
    let end = Unclosed {
        theta: state.theta + w * h,
        theta_dot: w,
        pose: PlatePose::from_vec4(start.pose.to_vec4() + first.twist * h),
        nearby: &start,
    };
    finish(end, configuration)
}

/// Classical RK4 on (θ, X, θ̇) with Ẋ = J(θ, X)·θ̇.
fn rk4_end<R>(
    stepping: &Stepping<'_>,
    &StepStart { state, first }: &StepStart<'_>,
    configuration: &mut Configuration,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
    finish: impl FnOnce(Unclosed<'_>, &mut Configuration) -> Result<R, StepFailure>,
) -> Result<R, StepFailure> {
    let plant = stepping.plant;
    let (h, h2) = (stepping.dt_s, 0.5 * stepping.dt_s);
    let start = &*configuration;
    let (q0, w0, x0) = (state.theta, state.theta_dot, start.pose.to_vec4());
    let (a1, x1) = (first.theta_ddot, first.twist);
    let w2 = w0 + a1 * h2;
    let c2 = stepping.stage(q0 + w0 * h2, x0 + x1 * h2, start);
    let StageRates {
        theta_ddot: a2,
        twist: x2,
        ..
    } = rates_at(plant, &c2, w2, &mut torque)?;
    let w3 = w0 + a2 * h2;
    let c3 = stepping.stage(q0 + w2 * h2, x0 + x2 * h2, &c2);
    let StageRates {
        theta_ddot: a3,
        twist: x3,
        ..
    } = rates_at(plant, &c3, w3, &mut torque)?;
    let w4 = w0 + a3 * h;
    let c4 = stepping.stage(q0 + w3 * h, x0 + x3 * h, &c3);
    let StageRates {
        theta_ddot: a4,
        twist: x4,
        ..
    } = rates_at(plant, &c4, w4, &mut torque)?;
    let end = Unclosed {
        theta: q0 + (w0 + 2.0 * w2 + 2.0 * w3 + w4) * (h / 6.0),
        theta_dot: w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (h / 6.0),
        pose: PlatePose::from_vec4(x0 + (x1 + 2.0 * x2 + 2.0 * x3 + x4) * (h / 6.0)),
        nearby: &c4,
    };
    finish(end, configuration)
}

/// Runge–Kutta–Nyström of 4th order on the positions (θ, X) with their second derivatives θ̈
/// and Ẍ = Jθ̈ + J̇θ̇: stages 2 and 3 both sit at (θ, X) + h/2·(θ̇, Ẋ) + h²/8·(θ̈, Ẍ) of the
/// step's start, with θ̇ + h/2·θ̈ of stages 1 and 2; stage 4 at + h·(θ̇, Ẋ) + h²/2·(θ̈, Ẍ)₃.
/// Then θ₁ = θ + h·θ̇ + h²/6·(θ̈₁ + θ̈₂ + θ̈₃), θ̇₁ = θ̇ + h/6·(θ̈₁ + 2θ̈₂ + 2θ̈₃ + θ̈₄), X₁ as θ₁.
fn rkn4_end<R>(
    stepping: &Stepping<'_>,
    &StepStart { state, first }: &StepStart<'_>,
    configuration: &mut Configuration,
    mut torque: impl FnMut(DVec4, DVec4) -> DVec4,
    finish: impl FnOnce(Unclosed<'_>, &mut Configuration) -> Result<R, StepFailure>,
) -> Result<R, StepFailure> {
    let plant = stepping.plant;
    let h = stepping.dt_s;
    let (h2, hh2, hh6, hh8) = (0.5 * h, 0.5 * h * h, h * h / 6.0, 0.125 * h * h);
    let start = &*configuration;
    let (q0, w0, x0) = (state.theta, state.theta_dot, start.pose.to_vec4());
    let (a1, v0, xa1) = (first.theta_ddot, first.twist, first.twist_rate);
    let c23 = stepping.stage(q0 + w0 * h2 + a1 * hh8, x0 + v0 * h2 + xa1 * hh8, start);
    let middle = ConfigurationTerms::new(plant, &c23)?;
    let r2 = middle.rates(plant, w0 + a1 * h2, &mut torque);
    let r3 = middle.rates(plant, w0 + r2.theta_ddot * h2, &mut torque);
    let (a3, xa3) = (r3.theta_ddot, r3.twist_rate);
    let c4 = stepping.stage(q0 + w0 * h + a3 * hh2, x0 + v0 * h + xa3 * hh2, &c23);
    let a4 = rates_at(plant, &c4, w0 + a3 * h, &mut torque)?.theta_ddot;
    let a2 = r2.theta_ddot;
    let end = Unclosed {
        theta: q0 + w0 * h + (a1 + a2 + a3) * hh6,
        theta_dot: w0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (h / 6.0),
        pose: PlatePose::from_vec4(x0 + v0 * h + (xa1 + r2.twist_rate + xa3) * hh6),
        nearby: &c4,
    };
    finish(end, configuration)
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

    /// θ after 40 ms of a fast swing (the drive weakly damped, so the motion is ruled by the
    /// mass matrix and the velocity products, not by the servo's damping) with steps of h, h/2
    /// and h/4 against h/16: both fourth-order schemes shrink the error about 16× per halving.
    /// Measured: RKN4 16.0× and 16.4×, RK4 16.0× and 16.1×; RKN4 without the h²/8·θ̈₁ term of
    /// its middle stages, 4×.
    #[test]
    fn both_fourth_order_schemes_converge_on_a_free_swing() {
        let robot = Robot::new(Params::default()).unwrap();
        let plant = Plant::new(robot.params(), PlantOptions::default());
        let pose = PlatePose::new(DVec3::new(0.08, -0.05, -0.5), 0.3);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let start = PlantState {
            theta,
            theta_dot: DVec4::new(4.0, -3.0, 2.0, 3.5),
            pose,
        };
        let swing = |integrator, steps: u32| {
            let dt_s = 0.04 / f64::from(steps);
            let mut state = start;
            let mut configuration = robot.configuration(theta, &pose);
            for _ in 0..steps {
                state = integrate_from(
                    &robot,
                    &plant,
                    &state,
                    &mut configuration,
                    dt_s,
                    integrator,
                    |_, w| DVec4::splat(0.5) - 0.05 * w,
                )
                .unwrap();
            }
            state.theta
        };
        for integrator in [Integrator::Rkn4, Integrator::Rk4] {
            let reference = swing(integrator, 640);
            let errors =
                [40, 80, 160].map(|n| (swing(integrator, n) - reference).abs().max_element());
            let ratios = [errors[0] / errors[1], errors[1] / errors[2]];
            eprintln!("{integrator:?}: errors {errors:?} rad, ratios {ratios:.1?}");
            assert!(
                ratios.iter().all(|r| (13.0..20.0).contains(r)),
                "{integrator:?}: ratios {ratios:?}, errors {errors:?}"
            );
        }
    }

    /// X, integrated with θ (RK4 through Ẋ = Jθ̇, RKN4 through Ẍ = Jθ̈ + J̇θ̇), ends a step of a
    /// fast motion on the closure of eq. 1 to the method's local error, O(h⁵): the distance to
    /// the pose forward kinematics closes on the step's θ is 7.7e-12 m (RK4) and 1.4e-11 m
    /// (RKN4) at h = 1 ms and shrinks about 32× when h is halved. Measured on wrong schemes: the
    /// last stage placed from the second stage's twist, 2.1e-10 m; X stepped by Euler
    /// (X + Ẋ·h), 1.3e-4 m.
    #[test]
    fn fourth_order_schemes_end_a_step_on_the_closure() {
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
        for integrator in [Integrator::Rkn4, Integrator::Rk4] {
            let (full, half) = (distance(integrator, 1e-3), distance(integrator, 5e-4));
            eprintln!("{integrator:?}: {full:e} m at 1 ms, {half:e} m at 0.5 ms");
            assert!(
                full < 3e-11,
                "{integrator:?}'s X is {full:e} m off the closure"
            );
            assert!(full / half > 20.0, "halving h: {full:e} → {half:e} m");
        }
        let euler = distance(Integrator::SemiImplicitEuler, 1e-3);
        assert!(
            euler > 1e-7,
            "Euler's X is only {euler:e} m off the closure"
        );
    }
}
