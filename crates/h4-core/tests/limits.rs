//! The physical limits: which poses break them, checked against the specification's geometry.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, SpecGeometry};
use h4_core::{
    AdeptCycle, DVec3, LimitViolation, Params, PlatePose, PlateTrajectory, ReferenceError, Robot,
    SimConfig, SimError, Simulation, WorkingMode,
};

fn at(robot: &Robot, x: f64, y: f64, z: f64, alpha_deg: f64) -> Vec<LimitViolation> {
    let pose = PlatePose::new(DVec3::new(x, y, z), alpha_deg.to_radians());
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    robot.limit_violations(&robot.configuration(theta, &pose))
}

#[test]
fn the_adept_cycle_and_home_break_no_limit() {
    let robot = Robot::new(Params::default()).unwrap();
    assert_eq!(at(&robot, 0.0, 0.0, -0.52, 0.0), vec![]);
    let cycle = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
    for k in 0..=200 {
        let pose = cycle.sample(0.84 * k as f64 / 200.0).pose;
        let c = robot
            .trackable_configuration(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        assert!(robot.check_limits(&c).is_ok());
    }
}

/// Turning the plate at the centre: clear up to 74°, then a rod of leg 1 meets lateral bar 2
/// (both rods and the bar are drawn this way in the app).
#[test]
fn turning_the_plate_far_makes_a_rod_hit_the_other_lateral_bar() {
    let robot = Robot::new(Params::default()).unwrap();
    assert_eq!(at(&robot, 0.0, 0.0, -0.52, 74.0), vec![]);
    let far = at(&robot, 0.0, 0.0, -0.52, 76.0);
    assert!(
        far.iter()
            .any(|v| matches!(v, LimitViolation::RodHitsLateralBar { leg: 1, bar: 2, .. })),
        "{far:?}"
    );
    // Symmetrically at −76°, and never any rod–rod or tilt limit at the centre.
    let far_negative = at(&robot, 0.0, 0.0, -0.52, -76.0);
    assert!(far_negative
        .iter()
        .all(|v| matches!(v, LimitViolation::RodHitsLateralBar { .. })));
    assert!(!far_negative.is_empty());
}

/// The tilt is the rod's angle out of the plane normal to the motor axis, from the spec's
/// points: asin |(C_i − B_i)·y_ai| / M; beyond the 45° default it is reported for that leg.
#[test]
fn ball_joint_tilt_matches_the_spec_geometry() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let spec = SpecGeometry::new(&params);
    let mut rng = Rng::new(5);
    let mut tilted = 0;
    for _ in 0..3000 {
        let pose = PlatePose::new(
            DVec3::new(
                rng.uniform(-0.4, 0.4),
                rng.uniform(-0.4, 0.4),
                rng.uniform(-0.75, -0.3),
            ),
            rng.uniform(-0.5, 0.5),
        );
        let Ok(theta) = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) else {
            continue;
        };
        let cfg = robot.configuration(theta, &pose);
        let violations = robot.limit_violations(&cfg);
        for (i, leg) in robot.legs().iter().enumerate() {
            let rod = spec.attachment(i, &pose) - spec.elbow(i, theta[i]);
            let want = (rod.dot(leg.motor_axis).abs() / rod.length()).asin();
            let got = robot.ball_joint_tilt_rad(&cfg, i);
            assert!((got - want).abs() < 1e-12);
            let reported = violations
                .iter()
                .any(|v| matches!(v, LimitViolation::BallJointTilt { leg, .. } if *leg == i + 1));
            assert_eq!(
                reported,
                want > 45f64.to_radians(),
                "leg {} tilt {want}",
                i + 1
            );
            tilted += usize::from(reported);
        }
    }
    assert!(tilted > 20, "only {tilted} tilted legs sampled");
}

#[test]
fn a_target_beyond_a_limit_is_refused_with_the_limit() {
    let mut sim = Simulation::new(
        Params::default(),
        SimConfig::default(),
        PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap()),
    )
    .unwrap();
    let target = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 78f64.to_radians());
    assert!(matches!(
        sim.move_to(target),
        Err(SimError::TargetUnreachable(ReferenceError::Limit(
            LimitViolation::RodHitsLateralBar { .. }
        )))
    ));
}
