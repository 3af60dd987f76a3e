//! The incremental simulator a UI drives: plant at a fixed step, controller sampled at ΔT with
//! zero-order hold, trajectory and settings changeable while it runs.

use glam::DVec4;

use super::config::SimConfig;
use super::error::{HaltReason, SimError};
use super::integrator::{integrate_from, PlantState};
use super::interpolation::JointInterpolant;
use super::reach::{check_reachable, ReachCache};
use super::StepRecord;
use crate::control::{servo_torque, velocity_command, ControllerInput, ControllerKind};
use crate::dynamics::{Plant, SimplifiedModel};
use crate::kinematics::{Configuration, Robot};
use crate::params::Params;
use crate::pose::PlatePose;
use crate::trajectory::{CartesianSample, JointReference, PlateTrajectory, PointToPoint};

/// Tracking error beyond which the run is declared unstable (rad).
const RUNAWAY_ERROR_RAD: f64 = 0.5;
/// Speed, in multiples of the rated speed, beyond which the run is declared runaway.
const RUNAWAY_SPEED_FACTOR: f64 = 10.0;
/// How far past an arm stop (rad) the arm may swing before the run stops.
const STOP_OVERTRAVEL_RAD: f64 = 0.1;
/// The run stops when the plant comes this close to the parallel singularity (Hadamard ratio
/// of A; 0.08 at home, 1e-3 is the limit for targets, so only a runaway gets here).
const HALT_PARALLEL_RATIO: f64 = 2e-4;
/// The run stops when a leg's serial margin falls below this (targets need 0.02).
const HALT_SERIAL_MARGIN: f64 = 0.005;

/// A running simulation of the H4 under one of the paper's controllers.
#[derive(Clone, Debug)]
pub struct Simulation {
    robot: Robot,
    plant: Plant,
    model: SimplifiedModel,
    config: SimConfig,
    /// The plant step `config` resolves to (s).
    plant_dt_s: f64,
    trajectory: PlateTrajectory,
    /// Simulation time at which the trajectory's time 0 falls.
    trajectory_start_s: f64,
    state: PlantState,
    /// The closed configuration of `state`.
    configuration: Configuration,
    time_s: f64,
    next_sample_s: f64,
    command: DVec4,
    /// With a computation delay: the command computed at the last sample, applied at the next.
    pending_command: Option<DVec4>,
    torque_d: DVec4,
    /// θd between the last controller sample and the next.
    reference_segment: Option<JointInterpolant>,
    /// The references of the last sample instant and of the next, built in place: the next
    /// is `references[next_slot]`, for the instant `next_reference_s` (reused when it comes).
    references: [JointReference; 2],
    next_slot: usize,
    next_reference_s: Option<f64>,
    last: StepRecord,
    halted: Option<SimError>,
}

impl Simulation {
    /// Starts at rest at the trajectory's first point, with no prior torque.
    pub fn new(
        params: Params,
        config: SimConfig,
        trajectory: PlateTrajectory,
    ) -> Result<Self, SimError> {
        Self::new_cached(params, config, trajectory, &mut ReachCache::default())
    }

    /// [`Self::new`], its reachability check skipped when `cache` passed this trajectory
    /// for the same robot geometry, limits and working mode.
    pub fn new_cached(
        params: Params,
        config: SimConfig,
        trajectory: PlateTrajectory,
        cache: &mut ReachCache,
    ) -> Result<Self, SimError> {
        let robot = Robot::new(params)?;
        let plant_dt_s = config.validate(robot.params())?;
        cache.check_for(&robot, &trajectory, config.working_mode)?;
        Self::start(robot, config, plant_dt_s, trajectory)
    }

    /// At rest at the first point of a trajectory found reachable.
    fn start(
        robot: Robot,
        config: SimConfig,
        plant_dt_s: f64,
        trajectory: PlateTrajectory,
    ) -> Result<Self, SimError> {
        let start = robot
            .joint_reference(&trajectory.sample(0.0), config.working_mode)
            .map_err(|source| SimError::Unreachable { t_s: 0.0, source })?;
        let plant = Plant::new(robot.params(), config.plant);
        let model = SimplifiedModel::new(&config.model_params(robot.params()));
        let state = PlantState {
            theta: start.theta,
            theta_dot: DVec4::ZERO,
            pose: start.plate.pose,
        };
        let mut sim = Self {
            robot,
            plant,
            model,
            config,
            plant_dt_s,
            trajectory,
            trajectory_start_s: 0.0,
            state,
            configuration: start.configuration,
            time_s: 0.0,
            next_sample_s: 0.0,
            command: DVec4::ZERO,
            pending_command: None,
            torque_d: DVec4::ZERO,
            reference_segment: None,
            references: [start; 2],
            next_slot: 1,
            next_reference_s: None,
            last: rest_record(&state),
            halted: None,
        };
        sim.last = sim.record_at_rest(&start);
        Ok(sim)
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    pub fn params(&self) -> &Params {
        self.robot.params()
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The plant integration step in use (s).
    pub fn plant_dt_s(&self) -> f64 {
        self.plant_dt_s
    }

    pub fn trajectory(&self) -> &PlateTrajectory {
        &self.trajectory
    }

    /// Time since the current trajectory started (s).
    pub fn trajectory_time_s(&self) -> f64 {
        self.time_s - self.trajectory_start_s
    }

    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// The record of the last step (or of the initial rest state).
    pub fn last_record(&self) -> &StepRecord {
        &self.last
    }

    /// Why the run stopped, if it did.
    pub fn halted(&self) -> Option<&SimError> {
        self.halted.as_ref()
    }

    /// Back to rest at the start of the current trajectory, t = 0, cleared of any halt.
    pub fn reset(&mut self) -> Result<(), SimError> {
        let fresh = Self::new(self.robot.params().clone(), self.config, self.trajectory)?;
        *self = fresh;
        Ok(())
    }

    /// Replaces the trajectory; its time 0 is now. Rejected (nothing changes) if any part of it
    /// is out of reach.
    pub fn set_trajectory(&mut self, trajectory: PlateTrajectory) -> Result<(), SimError> {
        check_reachable(&self.robot, &trajectory, self.config.working_mode)?;
        self.trajectory = trajectory;
        self.trajectory_start_s = self.time_s;
        self.reference_segment = None;
        self.next_reference_s = None;
        Ok(())
    }

    /// A point-to-point move from the current desired pose to `target`, speed-limited.
    pub fn move_to(&mut self, target: PlatePose) -> Result<(), SimError> {
        self.robot
            .trackable_configuration(&target, self.config.working_mode)
            .map_err(SimError::TargetUnreachable)?;
        let from = self.desired_at(self.time_s).pose;
        let p2p = PointToPoint::with_speed_limits(from, target, 0.8, 4.0, 0.15)?;
        self.set_trajectory(PlateTrajectory::Move(p2p))
    }

    /// Switches controller, gains, saturation or plant step (validated; takes effect at the
    /// next step). Plant options take effect at once.
    pub fn set_config(&mut self, config: SimConfig) -> Result<(), SimError> {
        let plant_dt_s = config.validate(self.robot.params())?;
        if config.working_mode != self.config.working_mode {
            check_reachable(&self.robot, &self.trajectory, config.working_mode)?;
        }
        if config.plant != self.config.plant {
            self.plant = Plant::new(self.robot.params(), config.plant);
        }
        if config.model_payload_kg != self.config.model_payload_kg {
            self.model = SimplifiedModel::new(&config.model_params(self.robot.params()));
        }
        if !config.computation_delay {
            self.pending_command = None;
        }
        if config.gains.sample_period_s != self.config.gains.sample_period_s {
            self.next_sample_s = self
                .next_sample_s
                .min(self.time_s + config.gains.sample_period_s);
        }
        self.config = config;
        self.plant_dt_s = plant_dt_s;
        self.next_reference_s = None;
        Ok(())
    }

    /// New robot parameters. Masses, limits and friction (e.g. the payload) change in flight;
    /// new geometry restarts the run at rest. The trajectory must stay reachable.
    pub fn set_params(&mut self, params: Params) -> Result<(), SimError> {
        if params.geometry != self.robot.params().geometry {
            *self = Self::new(params, self.config, self.trajectory)?;
            return Ok(());
        }
        let robot = Robot::new(params)?;
        let plant_dt_s = self.config.validate(robot.params())?;
        check_reachable(&robot, &self.trajectory, self.config.working_mode)?;
        self.plant = Plant::new(robot.params(), self.config.plant);
        self.model = SimplifiedModel::new(&self.config.model_params(robot.params()));
        self.robot = robot;
        self.plant_dt_s = plant_dt_s;
        self.next_reference_s = None;
        Ok(())
    }

    fn desired_at(&self, t_s: f64) -> CartesianSample {
        self.trajectory.sample(t_s - self.trajectory_start_s)
    }

    /// Xd now: from the reference computed for the next sample instant when this step ends on
    /// it (every step when the plant step is ΔT, the last of each sample period otherwise),
    /// else sampled from the trajectory.
    fn desired_pose_now(&self) -> PlatePose {
        match self.next_reference_s {
            Some(t_s) if self.is_now(t_s) => self.references[self.next_slot].plate.pose,
            _ => self.desired_at(self.time_s).pose,
        }
    }

    /// Whether the instant `t_s` is the clock's now: they may differ by rounding only, well
    /// under half a step.
    fn is_now(&self, t_s: f64) -> bool {
        (t_s - self.time_s).abs() < 0.5 * self.plant_dt_s
    }

    fn reference_at(&self, t_s: f64) -> Result<JointReference, SimError> {
        self.robot
            .joint_reference(&self.desired_at(t_s), self.config.working_mode)
            .map_err(|e| halted(t_s, e.into()))
    }

    /// Builds the reference at `t_s` into `self.references[slot]`.
    fn reference_into(&mut self, t_s: f64, slot: usize) -> Result<(), SimError> {
        let desired = self.desired_at(t_s);
        self.robot
            .joint_reference_into(
                &desired,
                self.config.working_mode,
                &mut self.references[slot],
            )
            .map_err(|e| halted(t_s, e.into()))
    }

    /// Samples the controller at the current time and holds its command.
    fn sample_controller(&mut self) -> Result<(), SimError> {
        let gains = self.config.gains;
        // The previous sample computed this instant's reference, unless something reset it.
        let now_slot = self.next_slot;
        if !self
            .next_reference_s
            .take()
            .is_some_and(|t_s| self.is_now(t_s))
        {
            self.reference_into(self.time_s, now_slot)?;
        }
        let next_s = self.time_s + gains.sample_period_s;
        self.next_slot = 1 - now_slot;
        self.reference_into(next_s, self.next_slot)?;
        self.next_reference_s = Some(next_s);
        let (now, next) = (&self.references[now_slot], &self.references[self.next_slot]);
        self.reference_segment = Some(JointInterpolant::new(
            (self.time_s, now.theta, now.theta_dot),
            (next_s, next.theta, next.theta_dot),
        ));
        self.torque_d = if self.config.controller == ControllerKind::Dynamic {
            self.model
                .torque_for_plate_motion(
                    &now.configuration,
                    now.plate.velocity,
                    now.plate.acceleration,
                    now.theta_ddot,
                    DVec4::ZERO,
                )
                .map_err(|e| halted(self.time_s, HaltReason::Model(e)))?
        } else {
            DVec4::ZERO
        };
        let input = ControllerInput {
            theta_d: now.theta,
            theta_dot_d: now.theta_dot,
            theta_dot_d_next: next.theta_dot,
            torque_d: self.torque_d,
            theta: self.state.theta,
            theta_dot: self.state.theta_dot,
        };
        let computed = velocity_command(self.config.controller, &gains, &input);
        self.command = if self.config.computation_delay {
            // The drivers get what the last sample computed (at the first sample: nothing new).
            self.pending_command
                .replace(computed)
                .unwrap_or(self.command)
        } else {
            computed
        };
        Ok(())
    }

    /// One plant step of [`Self::plant_dt_s`]. After a halt every call returns the halt.
    pub fn step(&mut self) -> Result<&StepRecord, SimError> {
        if let Some(h) = &self.halted {
            return Err(h.clone());
        }
        match self.try_step() {
            Ok(()) => Ok(&self.last),
            Err(e) => {
                self.halted = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Steps until `duration_s` more has been simulated, calling `on_step` after each step.
    /// Returns the number of steps taken.
    pub fn advance(
        &mut self,
        duration_s: f64,
        mut on_step: impl FnMut(&StepRecord),
    ) -> Result<usize, SimError> {
        let end = self.time_s + duration_s.max(0.0);
        let mut steps = 0;
        while self.time_s + 0.5 * self.plant_dt_s < end {
            on_step(self.step()?);
            steps += 1;
        }
        Ok(steps)
    }

    fn try_step(&mut self) -> Result<(), SimError> {
        let dt = self.plant_dt_s;
        // Sample at the step start nearest the sample instant. The clock and the sample instants
        // are both running sums of rounded increments and drift apart by many ulps (by 6e-14 s
        // after 0.7 s with 62.5 µs steps, by 1e-13 s after 6 s with 0.1 ms steps), so a tolerance
        // of a tiny fraction of a step let samples fire one step late; half a step cannot be
        // crossed by rounding, and when the step divides ΔT it picks exactly the sample instants.
        let tolerance = 0.5 * dt;
        if self.time_s + tolerance >= self.next_sample_s {
            self.sample_controller()?;
            while self.next_sample_s <= self.time_s + tolerance {
                self.next_sample_s += self.config.gains.sample_period_s;
            }
        }
        let kv = self.config.gains.kv_nm_per_rad_s;
        let limit = self
            .config
            .saturation
            .then_some(self.robot.params().limits.max_torque_nm);
        let command = self.command;
        let start = servo_torque(kv, command, self.state.theta_dot, limit);
        let mut saturated = start.saturated;
        let next = integrate_from(
            &self.robot,
            &self.plant,
            &self.state,
            &mut self.configuration,
            dt,
            self.config.integrator,
            |_, theta_dot| {
                let out = servo_torque(kv, command, theta_dot, limit);
                for (s, o) in saturated.iter_mut().zip(out.saturated) {
                    *s |= o;
                }
                out.torque
            },
        )
        .map_err(|e| halted(self.time_s + dt, e.into()))?;
        self.time_s += dt;
        self.state = next;
        let pose_d = self.desired_pose_now();
        let interpolated = self.reference_segment.and_then(|seg| seg.eval(self.time_s));
        let (theta_d, theta_dot_d) = match interpolated {
            Some(d) => d,
            None => {
                let exact = self.reference_at(self.time_s)?;
                (exact.theta, exact.theta_dot)
            }
        };
        let closure = self.configuration.closure_errors_m().abs().max_element();
        self.last = StepRecord {
            t_s: self.time_s,
            theta: next.theta,
            theta_dot: next.theta_dot,
            theta_d,
            theta_dot_d,
            torque: start.torque,
            torque_d: self.torque_d,
            command,
            pose: next.pose,
            pose_d,
            saturated,
            over_speed: next
                .theta_dot
                .abs()
                .cmpgt(DVec4::splat(self.robot.params().limits.rated_speed_rad_s))
                .into(),
            closure_error_m: closure,
        };
        self.check_runaway()
    }

    fn check_runaway(&self) -> Result<(), SimError> {
        let r = &self.last;
        runaway(r, &self.configuration, self.robot.params())
            .map_or(Ok(()), |reason| Err(halted(r.t_s, reason)))
    }

    fn record_at_rest(&self, start: &JointReference) -> StepRecord {
        StepRecord {
            theta_d: start.theta,
            pose_d: start.plate.pose,
            ..rest_record(&self.state)
        }
    }
}

fn halted(t_s: f64, reason: HaltReason) -> SimError {
    SimError::Halted { t_s, reason }
}

/// The first sign, if any, that the run has left the region where it can go on.
fn runaway(r: &StepRecord, configuration: &Configuration, params: &Params) -> Option<HaltReason> {
    if !(r.theta.is_finite() && r.theta_dot.is_finite() && r.pose.is_finite()) {
        return Some(HaltReason::NonFinite);
    }
    if configuration.parallel_ratio() < HALT_PARALLEL_RATIO {
        return Some(HaltReason::ParallelSingularity {
            alpha_rad: r.pose.alpha_rad,
        });
    }
    let limits = &params.limits;
    let error = r.joint_error();
    (0..4).find_map(|i| {
        let speed = r.theta_dot[i].abs();
        let angle = r.theta[i];
        if error[i].abs() > RUNAWAY_ERROR_RAD {
            Some(HaltReason::JointRunaway {
                motor: i + 1,
                error_rad: error[i],
            })
        } else if speed > RUNAWAY_SPEED_FACTOR * limits.rated_speed_rad_s {
            Some(HaltReason::OverSpeed {
                motor: i + 1,
                speed_rad_s: speed,
                factor: RUNAWAY_SPEED_FACTOR,
                rated_rad_s: limits.rated_speed_rad_s,
            })
        } else if configuration.serial_margin_below(i, HALT_SERIAL_MARGIN) {
            Some(HaltReason::SerialSingularity { leg: i + 1 })
        } else if angle < limits.arm_min_rad - STOP_OVERTRAVEL_RAD
            || angle > limits.arm_max_rad + STOP_OVERTRAVEL_RAD
        {
            Some(HaltReason::ArmStop {
                arm: i + 1,
                angle_rad: angle,
            })
        } else {
            None
        }
    })
}

fn rest_record(state: &PlantState) -> StepRecord {
    StepRecord {
        t_s: 0.0,
        theta: state.theta,
        theta_dot: DVec4::ZERO,
        theta_d: state.theta,
        theta_dot_d: DVec4::ZERO,
        torque: DVec4::ZERO,
        torque_d: DVec4::ZERO,
        command: DVec4::ZERO,
        pose: state.pose,
        pose_d: state.pose,
        saturated: [false; 4],
        over_speed: [false; 4],
        closure_error_m: 0.0,
    }
}
