//! `h4 ik` and `h4 fk`.

use anyhow::{bail, Context};
use h4_core::{AssemblySide, DVec3, DVec4, FkSettings, Params, PlatePose, Robot, WorkingMode};
use serde::Serialize;

use crate::output::print_out;

/// What `h4 ik` answers.
#[derive(Debug, Serialize)]
struct IkAnswer {
    theta_deg: [f64; 4],
    mode: u8,
    serial_margin: [f64; 4],
    /// Scale-invariant cond(A) (rotation column divided by d) and its inverse, 0..1.
    cond_a: f64,
    parallel_margin: f64,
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
        // Infinite exactly at the parallel singularity: said as a large finite number.
        cond_a: m.cond_a.min(f64::MAX),
        parallel_margin: m.parallel_margin(),
        assembly: robot.assembly_side(theta, &pose),
        limits,
        transmission,
    };
    if json {
        return print_out(&serde_json::to_string_pretty(&answer)?);
    }
    let mut text = format!(
        "theta_deg: {}\nmode: {}\nserial_margin: {}\ncond_a: {:.2}",
        fmt4(answer.theta_deg, 4),
        answer.mode,
        fmt4(answer.serial_margin, 3),
        answer.cond_a
    );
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

fn fmt4(v: [f64; 4], decimals: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.decimals$}")).collect();
    format!("[{}]", parts.join(", "))
}
