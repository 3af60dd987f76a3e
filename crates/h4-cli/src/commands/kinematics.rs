//! `h4 ik` and `h4 fk`.

use anyhow::{bail, Context};
use h4_core::{
    AssemblyModes, AssemblySide, DVec3, DVec4, FkSettings, Params, PlatePose, Robot, WorkingMode,
};
use serde::Serialize;

use crate::output::print_out;

/// What `h4 ik` answers.
#[derive(Debug, Serialize)]
struct IkAnswer {
    theta_deg: [f64; 4],
    mode: u8,
    serial_margin: [f64; 4],
    /// Scale-invariant cond(A) (rotation column divided by d), null on the parallel
    /// singularity where it is infinite; and its inverse, 0..1.
    cond_a: Option<f64>,
    parallel_margin: f64,
    /// Why the pose is too close to a singularity for a target (the app refuses it), if it is.
    near_singularity: Option<String>,
    /// On y = 0 at α = 0, where a real articulated plate could roll (h4-model.md).
    near_plate_roll: bool,
    /// Whether the robot can get to the pose from home (see [`AssemblySide`]).
    assembly: AssemblySide,
    /// Physical limits the pose breaks (empty when none).
    limits: Vec<LimitAnswer>,
    /// Semi-axes of the tool's velocity ellipsoid for |θ̇| ≤ 1 rad/s (m/s), the largest α̇
    /// (rad/s) and the force ellipsoid for |τ| ≤ 1 N·m (N); null at a singularity.
    transmission: Option<TransmissionAnswer>,
}

#[derive(Debug, Serialize)]
struct LimitAnswer {
    kind: &'static str,
    message: String,
}

#[derive(Debug, Serialize)]
struct TransmissionAnswer {
    velocity_axes_m_s: [f64; 3],
    rotation_gain: f64,
    force_axes_n: [f64; 3],
}

pub fn ik(params: Params, pose: [f64; 4], mode: u8, json: bool) -> anyhow::Result<()> {
    if mode > 15 {
        bail!("working mode must be 0..15, got {mode}");
    }
    let robot = Robot::new(params)?;
    let pose = PlatePose::new(DVec3::new(pose[0], pose[1], pose[2]), pose[3].to_radians());
    let mode = WorkingMode::from_index(mode);
    let theta = robot
        .inverse_kinematics(&pose, mode)
        .context("no inverse kinematic solution")?;
    let configuration = robot.configuration(theta, &pose);
    let m = configuration.singularity_measures();
    let limits = robot
        .limit_violations(&configuration)
        .iter()
        .map(|v| LimitAnswer {
            kind: v.kind(),
            message: v.to_string(),
        })
        .collect();
    let transmission = configuration
        .transmission()
        .ok()
        .map(|t| TransmissionAnswer {
            velocity_axes_m_s: t.velocity.map(|a| a.length),
            rotation_gain: t.rotation_gain,
            force_axes_n: t.force.map(|a| a.length),
        });
    let answer = IkAnswer {
        theta_deg: theta.to_array().map(f64::to_degrees),
        mode: mode.index(),
        serial_margin: m.serial_margin,
        cond_a: Some(m.cond_a).filter(|c| c.is_finite()),
        parallel_margin: m.parallel_margin(),
        near_singularity: configuration
            .check_well_conditioned()
            .err()
            .map(|e| e.to_string()),
        near_plate_roll: m.near_plate_roll,
        assembly: robot.assembly_side(theta, &pose),
        limits,
        transmission,
    };
    if json {
        return print_out(&serde_json::to_string_pretty(&answer)?);
    }
    let cond_a = answer.cond_a.map_or_else(
        || "∞ (on the parallel singularity)".to_owned(),
        |c| {
            if c < 1e6 {
                format!("{c:.2}")
            } else {
                format!("{c:.2e}")
            }
        },
    );
    let mut text = format!(
        "theta_deg: {}\nmode: {}\nserial_margin: {}\ncond_a: {cond_a}",
        fmt4(answer.theta_deg, 4),
        answer.mode,
        fmt4(answer.serial_margin, 3),
    );
    if let Some(why) = &answer.near_singularity {
        text.push_str(&format!("\nwarning: {why}"));
    }
    for limit in &answer.limits {
        text.push_str(&format!("\nlimit: {}", limit.message));
    }
    if answer.assembly != AssemblySide::Home {
        text.push_str(&format!(
            "\nwarning: the pose is {}",
            answer.assembly.describe()
        ));
    }
    print_out(&text)
}

pub fn fk(params: Params, theta_deg: [f64; 4]) -> anyhow::Result<()> {
    let robot = Robot::new(params)?;
    let theta = DVec4::from_array(theta_deg.map(f64::to_radians));
    let pose = robot
        .forward_kinematics_cold(theta, &FkSettings::default())
        .context("no forward kinematic solution")?;
    let closure = robot
        .configuration(theta, &pose)
        .closure_errors_m()
        .abs()
        .max_element();
    print_out(&format!(
        "position_m: [{:.6}, {:.6}, {:.6}]\nalpha_deg: {:.4}\nclosure_error_m: {closure:.1e}",
        pose.position.x,
        pose.position.y,
        pose.position.z,
        pose.alpha_rad.to_degrees()
    ))
}

/// One entry of `h4 fk --all`.
#[derive(Debug, Serialize)]
struct FkSolution {
    position_m: [f64; 3],
    alpha_deg: f64,
    closure_error_m: f64,
    /// The pose the robot reaches continuously from home.
    working: bool,
    /// Home, across the parallel singularity (det A of the other sign), or another mode.
    assembly: AssemblySide,
    /// Physical limits the pose breaks (arm stops, ball joints, rods), by kind.
    limits: Vec<&'static str>,
}

/// `h4 fk --all`: every assembly mode of the motor angles, sorted by z.
pub fn fk_all(params: Params, theta_deg: [f64; 4], json: bool) -> anyhow::Result<()> {
    let robot = Robot::new(params)?;
    let theta = DVec4::from_array(theta_deg.map(f64::to_radians));
    let modes = robot
        .assembly_modes(theta)
        .context("no forward kinematic solution")?;
    let list: Vec<FkSolution> = modes
        .iter()
        .map(|m| FkSolution {
            position_m: m.pose.position.to_array(),
            alpha_deg: m.pose.alpha_rad.to_degrees(),
            closure_error_m: m.closure_error_m,
            working: m.is_working(),
            assembly: m.side,
            limits: limit_kinds(&robot, theta, &m.pose),
        })
        .collect();
    if json {
        return print_out(&serde_json::to_string_pretty(&list)?);
    }
    print_out(&solutions_table(&modes))
}

/// The kinds of the physical limits a pose breaks, each once.
fn limit_kinds(robot: &Robot, theta: DVec4, pose: &PlatePose) -> Vec<&'static str> {
    let mut kinds: Vec<&'static str> = robot
        .limit_violations(&robot.configuration(theta, pose))
        .iter()
        .map(|v| v.kind())
        .collect();
    kinds.dedup();
    kinds
}

/// The plain-text table of `h4 fk --all`.
fn solutions_table(modes: &AssemblyModes) -> String {
    let mut text = format!(
        "{:>10} {:>10} {:>10} {:>10} {:>9}  {:<5} note",
        "x_m", "y_m", "z_m", "alpha_deg", "closure_m", "det_A"
    );
    for m in modes {
        let p = m.pose.position;
        let note = match m.side {
            AssemblySide::Home => "working: reached from home",
            AssemblySide::AcrossParallelSingularity => "across the parallel singularity",
            AssemblySide::OtherAssemblyMode => "other assembly mode",
        };
        text.push_str(&format!(
            "\n{:>10.6} {:>10.6} {:>10.6} {:>10.4} {:>9.1e}  {:<5} {note}{}",
            no_minus_zero(p.x, 6),
            no_minus_zero(p.y, 6),
            no_minus_zero(p.z, 6),
            no_minus_zero(m.pose.alpha_rad.to_degrees(), 4),
            m.closure_error_m,
            if m.det_a < 0.0 { "-" } else { "+" },
            if m.near_parallel_singularity {
                " (near the parallel singularity)"
            } else {
                ""
            }
        ));
    }
    if modes.working_index().is_none() {
        text.push_str(
            "\nnone of these is reached from home: following θ from home meets a singularity",
        );
    }
    text
}

/// 0 for a value that would print as −0 with `decimals` decimals.
fn no_minus_zero(v: f64, decimals: i32) -> f64 {
    if v.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        v
    }
}

fn fmt4(v: [f64; 4], decimals: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.decimals$}")).collect();
    format!("[{}]", parts.join(", "))
}
