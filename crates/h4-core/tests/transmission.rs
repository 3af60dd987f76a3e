//! Velocity and force ellipsoids against finite differences of forward kinematics.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{sample_pose, Rng};
use h4_core::{DVec4, FkSettings, Params, PlatePose, Robot};

/// Ẋ along θ̇ by central differences of forward kinematics (warm-started at the pose).
fn plate_velocity(robot: &Robot, pose: &PlatePose, theta: DVec4, theta_dot: DVec4) -> DVec4 {
    let h = 1e-6;
    let fk = |t: DVec4| {
        robot
            .forward_kinematics(t, pose, &FkSettings::default())
            .unwrap()
            .to_vec4()
    };
    (fk(theta + theta_dot * h) - fk(theta - theta_dot * h)) / (2.0 * h)
}

#[test]
fn velocity_axes_are_reached_by_unit_motor_speeds_and_never_exceeded() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(41);
    for _ in 0..60 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let cfg = robot.configuration(theta, &pose);
        let t = cfg.transmission().unwrap();
        let j = cfg.jacobian().unwrap();
        for axis in t.velocity {
            // The motor speeds that produce this axis: J_tᵀu/σ = Jᵀ(u, 0)/σ, a unit vector.
            let u = axis.direction.extend(0.0);
            let rates = (j.transpose() * u) / axis.length;
            assert!(
                (rates.length() - 1.0).abs() < 1e-9,
                "|θ̇| = {}",
                rates.length()
            );
            let v = plate_velocity(&robot, &pose, theta, rates).truncate();
            assert!(
                (v - axis.length * axis.direction).length() < 1e-6 * axis.length.max(1e-3),
                "{v} vs {axis:?}"
            );
        }
        // No unit motor speed moves the tool faster than the longest axis.
        let longest = t.velocity[0].length;
        for _ in 0..20 {
            let rates = common::random_rates(&mut rng, 1.0).normalize();
            let v = plate_velocity(&robot, &pose, theta, rates);
            assert!(v.truncate().length() <= longest * (1.0 + 1e-6));
            assert!(v.w.abs() <= t.rotation_gain * (1.0 + 1e-6));
        }
        assert!(
            t.velocity[0].length >= t.velocity[1].length
                && t.velocity[1].length >= t.velocity[2].length
        );
    }
}

/// Virtual work: the plate wrench w = J⁻ᵀτ does, on any small motion, the work τ·δθ.
#[test]
fn force_axes_balance_the_motor_torques_by_virtual_work() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(77);
    for _ in 0..60 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let cfg = robot.configuration(theta, &pose);
        let t = cfg.transmission().unwrap();
        let j = cfg.jacobian().unwrap();
        let j_inv_t = j.inverse().transpose();
        for axis in t.force {
            // The unit torques whose force is this axis: Fᵀu/φ = J⁻¹(u, 0)/φ (F: the first
            // three rows of J⁻ᵀ).
            let u = axis.direction;
            let tau = (j.inverse() * u.extend(0.0)) / axis.length;
            assert!((tau.length() - 1.0).abs() < 1e-9, "|τ| = {}", tau.length());
            let wrench = j_inv_t * tau;
            assert!((wrench.truncate() - axis.length * u).length() < 1e-9 * axis.length);
            for _ in 0..5 {
                let rates = common::random_rates(&mut rng, 1.0);
                let twist = plate_velocity(&robot, &pose, theta, rates);
                let (motor_power, plate_power) = (tau.dot(rates), wrench.dot(twist));
                assert!(
                    (motor_power - plate_power).abs() < 1e-6 * (1.0 + motor_power.abs()),
                    "{motor_power} vs {plate_power}"
                );
            }
        }
    }
}

/// The plate-roll note of the reduced model applies on y = 0 at α = 0 (the Adept path), not
/// off that plane or with the plate turned.
#[test]
fn the_plate_roll_note_holds_on_the_adept_plane_only() {
    let robot = Robot::new(Params::default()).unwrap();
    let at = |y: f64, alpha_deg: f64| {
        let pose = PlatePose::new(h4_core::DVec3::new(0.1, y, -0.5), alpha_deg.to_radians());
        let theta = robot
            .inverse_kinematics(&pose, h4_core::WorkingMode::ELBOW_OUT)
            .unwrap();
        robot
            .configuration(theta, &pose)
            .singularity_measures()
            .near_plate_roll
    };
    assert!(at(0.0, 0.0));
    assert!(at(0.004, 0.3));
    assert!(!at(0.02, 0.0));
    assert!(!at(0.0, 5.0));
}
