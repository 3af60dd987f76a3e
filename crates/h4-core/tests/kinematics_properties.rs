//! Property tests of the kinematics over the workspace (seeded).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{random_rates, sample_pose, Rng, SpecGeometry};
use h4_core::{DVec4, FkSettings, Params, PlatePose, Robot};

const SAMPLES: usize = 500;

#[test]
fn fk_of_ik_is_the_identity() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(7);
    let settings = FkSettings::default();
    for _ in 0..SAMPLES {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        // Warm start from a nearby guess, as the simulator does.
        let guess = PlatePose::new(
            pose.position + glam::DVec3::splat(0.01),
            pose.alpha_rad - 0.02,
        );
        for found in [
            robot.forward_kinematics(theta, &guess, &settings).unwrap(),
            robot.forward_kinematics_cold(theta, &settings).unwrap(),
        ] {
            let err = (found.position - pose.position).length()
                + (found.alpha_rad - pose.alpha_rad).abs();
            assert!(
                err < 1e-10,
                "pose {pose:?}: FK gave {found:?} (error {err:e})"
            );
        }
    }
}

/// FK's poses close every leg of the geometry the specification defines: |C_i − B_i| = M with
/// B_i computed from θ and C_i from the pose by h4-model.md's formulas (common::SpecGeometry),
/// not through the core's own residual (FK stops only once that residual is below 1e-12 m, so
/// checking it again can never fail). The other kinematics tests compare the core with itself
/// (FK∘IK, J against FK differences); this one catches FK and IK solving a geometry other than
/// the spec's, e.g. an attachment offset on the wrong side, a wrong azimuth or arm sign.
#[test]
fn fk_poses_close_the_legs_of_the_specified_geometry() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let spec = SpecGeometry::new(&params);
    let mut rng = Rng::new(19);
    let settings = FkSettings::default();
    let mut worst: f64 = 0.0;
    for _ in 0..SAMPLES {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        // Motor angles that did not come from IK: FK has to find the pose itself.
        let theta = theta + random_rates(&mut rng, 0.03);
        for found in [
            robot.forward_kinematics(theta, &pose, &settings).unwrap(),
            robot.forward_kinematics_cold(theta, &settings).unwrap(),
        ] {
            for e in spec.closure_errors(theta, &found) {
                worst = worst.max(e.abs());
            }
            // The points the app draws are the spec's points.
            let points = robot.points(theta, &found);
            for i in 0..4 {
                assert!((points.elbows[i] - spec.elbow(i, theta[i])).length() < 1e-15);
                assert!((points.attachments[i] - spec.attachment(i, &found)).length() < 1e-15);
            }
            for k in 0..2 {
                assert!((points.joints[k] - spec.joint(k, &found)).length() < 1e-15);
            }
        }
    }
    // FK stops once its residual is below its tolerance (1e-12 m; 9.7e-13 m seen here); a pose
    // of a different geometry is off by millimetres.
    assert!(
        worst < 2.0 * settings.tolerance_m,
        "closure error {worst:e} m"
    );
}

/// X(θ ± h·θ̇) by forward kinematics, as 4-vectors.
fn poses_along(
    robot: &Robot,
    theta: DVec4,
    rates: DVec4,
    h: f64,
    guess: &PlatePose,
) -> (DVec4, DVec4) {
    let settings = FkSettings::default();
    let at = |th| {
        robot
            .forward_kinematics(th, guess, &settings)
            .unwrap()
            .to_vec4()
    };
    (at(theta + rates * h), at(theta - rates * h))
}

#[test]
fn jacobian_matches_finite_differences() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(11);
    let h = 1e-6;
    for _ in 0..SAMPLES {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let rates = random_rates(&mut rng, 1.0);
        let j = robot.configuration(theta, &pose).jacobian().unwrap();
        let (plus, minus) = poses_along(&robot, theta, rates, h, &pose);
        let fd = (plus - minus) / (2.0 * h);
        let analytic = j * rates;
        let err = (fd - analytic).abs().max_element();
        assert!(
            err < 1e-6 * (1.0 + analytic.abs().max_element()),
            "J·θ̇ {analytic} vs FD {fd}"
        );
    }
}

#[test]
fn jdot_thetadot_matches_finite_differences() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(13);
    let h = 1e-4;
    for _ in 0..SAMPLES {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let rates = random_rates(&mut rng, 3.0);
        // Along θ(t) = θ + θ̇t (θ̈ = 0), Ẍ(0) = J̇θ̇.
        let cfg = robot.configuration(theta, &pose);
        let twist = cfg.twist(rates).unwrap();
        let analytic = cfg.twist_rate_bias(rates, twist).unwrap();
        let (plus, minus) = poses_along(&robot, theta, rates, h, &pose);
        let fd = (plus - 2.0 * pose.to_vec4() + minus) / (h * h);
        let err = (fd - analytic).abs().max_element();
        assert!(
            err < 1e-4 * (1.0 + analytic.abs().max_element()),
            "J̇θ̇ {analytic} vs FD {fd}"
        );
    }
}

#[test]
fn joint_rates_invert_the_twist() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut rng = Rng::new(17);
    for _ in 0..SAMPLES {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let rates = random_rates(&mut rng, 2.0);
        let cfg = robot.configuration(theta, &pose);
        let back = cfg.joint_rates(cfg.twist(rates).unwrap()).unwrap();
        assert!((back - rates).abs().max_element() < 1e-10);
    }
}
