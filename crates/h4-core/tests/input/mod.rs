//! Invariants every input must keep, shared by the property tests, the corpus replay and the
//! fuzz targets (`fuzz/` includes this file by path, so it depends on `h4_core` only).
//!
//! Each check returns `Err(description)` instead of panicking, so proptest can shrink on it and
//! the fuzzer can turn it into a crash.
#![allow(dead_code)]

use h4_core::{
    AdeptCycle, DVec4, Gains, IkError, Params, PlatePose, PlateTrajectory, Robot, SimConfig,
    SimError, Simulation, StepRecord, WorkingMode,
};

/// Whether the checks pass over the known bugs of [`known_bug_params`], [`known_bug_gains`]
/// and [`known_bug_pose`] or check them like any other input. None is known now (all three
/// return `None`); the switch stays for the next bug a property finds before its fix lands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KnownBugs {
    Skip,
    Check,
}

impl KnownBugs {
    /// `Check` when `H4_CHECK_KNOWN_BUGS` is set (to see whether a fix works), else `Skip`.
    pub fn from_env() -> Self {
        if std::env::var_os("H4_CHECK_KNOWN_BUGS").is_some() {
            Self::Check
        } else {
            Self::Skip
        }
    }
}

/// Beyond this magnitude a parameter is absurd for any robot (and products of a few such
/// values overflow f64); below its inverse Kv amplifies τd past f64.
const ABSURD: f64 = 1e50;

/// Formerly known bug, now fixed: validation had no upper bounds (huge lengths or home
/// coordinates gave NaN home angles; huge masses, inertias or gravity with a tiny Kv gave
/// infinite commands). Every field is now bounded, so nothing is skipped; kept so
/// `H4_CHECK_KNOWN_BUGS` and the tests that name it keep working.
pub fn known_bug_params(_p: &Params) -> Option<&'static str> {
    None
}

/// Formerly known bug, now fixed: Kp, Kd beyond any sane value or Kv near zero passed
/// validation and overflowed the command. Gains are now checked against their ranges.
pub fn known_bug_gains(_g: &Gains) -> Option<&'static str> {
    None
}

/// Above this, squaring a coordinate overflows (near 1.3e154) and IK's discriminant turns
/// into ∞ − ∞ = NaN, which `< 0` does not catch.
const HUGE_M: f64 = 1e150;

/// Known bug: IK of a finite pose whose coordinates square to ∞ answers Ok with NaN angles
/// (`h4 ik 1e300 0 -0.5 0`) instead of an error.
pub fn known_bug_pose(_pose: &PlatePose) -> Option<&'static str> {
    // Formerly: IK gave NaN angles for coordinates beyond ~1.3e154; now a typed error.
    None
}

/// Every number of a record is finite.
pub fn record_is_finite(r: &StepRecord) -> bool {
    let vecs = [
        r.theta,
        r.theta_dot,
        r.theta_d,
        r.theta_dot_d,
        r.torque,
        r.torque_d,
        r.command,
        r.pose.to_vec4(),
        r.pose_d.to_vec4(),
    ];
    r.t_s.is_finite() && r.closure_error_m.is_finite() && vecs.iter().all(|v| v.is_finite())
}

/// What the documentation promises for gains: Kp in [0, 10⁴] s⁻¹, Kd in [0, 100], Kv in
/// [0.1, 1000] N·m/(rad/s), ΔT in [0.1, 20] ms. Written out here so the test does not trust
/// `Gains::validate` to judge itself.
pub fn gains_documented_valid(g: &Gains) -> bool {
    (0.0..=1e4).contains(&g.kp_per_s)
        && (0.0..=100.0).contains(&g.kd)
        && (0.1..=1000.0).contains(&g.kv_nm_per_rad_s)
        && (1e-4..=0.02).contains(&g.sample_period_s)
}

/// Result of a short run: how it ended, for the tests that want to count outcomes.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEnd {
    /// The simulation refused to start (a typed error).
    Refused(String),
    /// It ran for the whole duration.
    Completed { steps: usize },
    /// It halted with a typed reason after `steps` good steps.
    Halted { steps: usize, reason: String },
    /// Not checked: the input is a known bug (see [`KnownBugs`]).
    KnownBug(&'static str),
}

/// Builds a simulation and runs it for `duration_s`, checking every record it hands out.
/// Any `SimError` is fine (it is typed); a record with a non-finite number is not, and neither
/// is an error whose message shows a NaN computed from finite input.
pub fn run_short(
    params: &Params,
    config: SimConfig,
    trajectory: PlateTrajectory,
    duration_s: f64,
    known: KnownBugs,
) -> Result<RunEnd, String> {
    if known == KnownBugs::Skip {
        if let Some(bug) = known_bug_gains(&config.gains).or(known_bug_params(params)) {
            return Ok(RunEnd::KnownBug(bug));
        }
    }
    let mut sim = match Simulation::new(params.clone(), config, trajectory) {
        Ok(sim) => sim,
        Err(e) => return Ok(RunEnd::Refused(e.to_string())),
    };
    if !record_is_finite(sim.last_record()) {
        return Err(format!(
            "the rest record of a new simulation is not finite: {:?}",
            sim.last_record()
        ));
    }
    let mut steps = 0;
    let mut bad: Option<(usize, StepRecord)> = None;
    let result = sim.advance(duration_s, |r| {
        steps += 1;
        if bad.is_none() && !record_is_finite(r) {
            bad = Some((steps, *r));
        }
    });
    if let Some((step, r)) = bad {
        return Err(format!("step {step} handed out a non-finite record: {r:?}"));
    }
    match result {
        Ok(_) => Ok(RunEnd::Completed { steps }),
        Err(e @ SimError::Halted { .. }) => {
            let reason = e.to_string();
            if reason.contains("NaN") {
                return Err(format!("the halt reason shows a NaN: {reason}"));
            }
            Ok(RunEnd::Halted { steps, reason })
        }
        Err(e) => Err(format!(
            "a running simulation stopped with {e:?}, not a halt"
        )),
    }
}

/// What an accepted parameter set must give: a robot, finite home angles, and short runs
/// (hold at home, and the Adept cycle at 0.84 s) that are finite or stop with a typed error.
pub fn accepted_params(
    params: &Params,
    duration_s: f64,
    known: KnownBugs,
) -> Result<Vec<RunEnd>, String> {
    if known == KnownBugs::Skip {
        if let Some(bug) = known_bug_params(params) {
            return Ok(vec![RunEnd::KnownBug(bug)]);
        }
    }
    let robot = Robot::new(params.clone())
        .map_err(|e| format!("validated parameters make no robot: {e}"))?;
    let home = params.geometry.home;
    let theta = robot
        .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
        .map_err(|e| format!("validated home has no IK: {e}"))?;
    if !theta.is_finite() {
        return Err(format!("home IK gives non-finite angles {theta:?}"));
    }
    let config = SimConfig::default();
    let mut ends = Vec::new();
    ends.push(run_short(
        params,
        config,
        PlateTrajectory::Hold(home),
        duration_s,
        known,
    )?);
    let cycle = AdeptCycle::new(0.84).map_err(|e| e.to_string())?;
    ends.push(run_short(
        params,
        config,
        PlateTrajectory::Adept(cycle),
        duration_s,
        known,
    )?);
    Ok(ends)
}

/// `Params::from_json` on any text: an error, or parameters that keep [`accepted_params`].
pub fn params_text(
    text: &str,
    duration_s: f64,
    known: KnownBugs,
) -> Result<Option<Vec<RunEnd>>, String> {
    match Params::from_json(text) {
        Ok(params) => accepted_params(&params, duration_s, known).map(Some),
        Err(_) => Ok(None),
    }
}

/// IK on any pose: finite angles inside the stops, or a typed error that makes sense.
pub fn ik_pose(
    robot: &Robot,
    pose: &PlatePose,
    mode: WorkingMode,
    known: KnownBugs,
) -> Result<(), String> {
    if known == KnownBugs::Skip && known_bug_pose(pose).is_some() {
        return Ok(());
    }
    let result = robot.inverse_kinematics(pose, mode);
    if !pose.is_finite() && result != Err(IkError::NonFinite) {
        return Err(format!(
            "non-finite pose {pose:?} gave {result:?}, not IkError::NonFinite"
        ));
    }
    match result {
        Ok(theta) => check_angles(robot, theta).map_err(|e| format!("IK of {pose:?}: {e}")),
        Err(IkError::Unreachable { leg, excess_m, .. }) => {
            if !(1..=4).contains(&leg) || excess_m.is_nan() || excess_m < 0.0 {
                return Err(format!(
                    "IK of {pose:?}: unreachable with leg {leg}, excess {excess_m} m"
                ));
            }
            Ok(())
        }
        Err(IkError::OutOfRange { leg, angle_rad, .. }) => {
            if !(1..=4).contains(&leg) || !angle_rad.is_finite() {
                return Err(format!(
                    "IK of {pose:?}: out of range with leg {leg}, angle {angle_rad}"
                ));
            }
            Ok(())
        }
        Err(IkError::NonFinite) => {
            if pose.is_finite() {
                return Err(format!("finite pose {pose:?} called non-finite"));
            }
            Ok(())
        }
        Err(IkError::AlphaBeyondOneTurn { alpha_rad }) => {
            if alpha_rad.abs() <= std::f64::consts::TAU {
                return Err(format!("α = {alpha_rad} rad called beyond one turn"));
            }
            Ok(())
        }
    }
}

fn check_angles(robot: &Robot, theta: DVec4) -> Result<(), String> {
    if !theta.is_finite() {
        return Err(format!("non-finite angles {theta:?}"));
    }
    let l = &robot.params().limits;
    for a in theta.to_array() {
        if a < l.arm_min_rad || a > l.arm_max_rad {
            return Err(format!("angle {a} outside the stops"));
        }
    }
    Ok(())
}
