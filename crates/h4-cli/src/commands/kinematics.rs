//! `h4 ik` and `h4 fk`.

use anyhow::{bail, Context};
use h4_core::{DVec3, DVec4, FkSettings, Params, PlatePose, Robot, WorkingMode};

use super::print_out;

pub fn ik(params: Params, pose: [f64; 4], mode: u8) -> anyhow::Result<()> {
    if mode > 15 {
        bail!("working mode must be 0..15, got {mode}");
    }
    let robot = Robot::new(params)?;
    let pose = PlatePose::new(DVec3::new(pose[0], pose[1], pose[2]), pose[3].to_radians());
    let mode = WorkingMode::from_index(mode);
    let theta = robot
        .inverse_kinematics(&pose, mode)
        .context("no inverse kinematic solution")?;
    let m = robot.configuration(theta, &pose).singularity_measures();
    print_out(&format!(
        "theta_deg: {}\nmode: {}\nserial_margin: {}\ncond_a: {:.1}",
        fmt4(theta.to_array().map(f64::to_degrees), 4),
        mode.index(),
        fmt4(m.serial_margin, 3),
        m.cond_a
    ));
    Ok(())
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
    ));
    Ok(())
}

fn fmt4(v: [f64; 4], decimals: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.decimals$}")).collect();
    format!("[{}]", parts.join(", "))
}
