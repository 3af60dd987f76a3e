//! Bad input is a typed error, never a panic or a NaN.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{
    run_cycle, run_cycle_outcome, AdeptCycle, ControllerKind, DVec3, Gains, HaltReason, IkError,
    Params, ParamsError, PlantStep, PlatePose, PlateTrajectory, ReferenceError, Robot, SimConfig,
    SimError, Simulation, SingularityError, StepFailure, TrajectoryError, WorkingMode,
};

fn adept_sim() -> Simulation {
    Simulation::new(
        Params::default(),
        SimConfig::default(),
        PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap()),
    )
    .unwrap()
}

#[test]
fn unreachable_target_is_refused_and_the_run_goes_on() {
    let mut sim = adept_sim();
    sim.advance(0.05, |_| {}).unwrap();
    let before = *sim.trajectory();
    let err = sim
        .move_to(PlatePose::new(DVec3::new(0.0, 0.0, -1.5), 0.0))
        .unwrap_err();
    match err {
        SimError::TargetUnreachable(ReferenceError::Ik(IkError::Unreachable {
            leg,
            excess_m,
            ..
        })) => {
            assert!((1..=4).contains(&leg));
            assert!(excess_m > 0.0);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_eq!(*sim.trajectory(), before);
    sim.advance(0.05, |_| {}).unwrap();
    assert!(sim.halted().is_none());
}

#[test]
fn non_finite_and_negative_parameters_are_rejected() {
    let mut p = Params::default();
    p.geometry.rod_length_m = f64::NAN;
    assert!(matches!(
        Robot::new(p),
        Err(ParamsError::NotFinite {
            field: "geometry.rod_length_m",
            ..
        })
    ));
    let mut p = Params::default();
    p.inertia.arm_mass_kg = -0.1;
    assert!(matches!(
        p.validate(),
        Err(ParamsError::OutOfRange {
            field: "inertia.arm_mass_kg",
            ..
        })
    ));
    let mut p = Params::default();
    p.limits.arm_min_rad = 1.0;
    p.limits.arm_max_rad = 0.5;
    assert!(matches!(p.validate(), Err(ParamsError::ArmRange { .. })));
    let e = Params::from_json("{ not json").unwrap_err();
    assert!(matches!(e, ParamsError::Json(_)));
}

#[test]
fn zero_or_negative_cycle_time_is_rejected() {
    for t in [0.0, -0.84, 0.03, 10.5, 1e9, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(AdeptCycle::new(t), Err(TrajectoryError::CycleTime { .. })),
            "{t}"
        );
    }
}

#[test]
fn invalid_gains_are_rejected_before_running() {
    let mut sim = adept_sim();
    let mut config = *sim.config();
    config.gains = Gains {
        kv_nm_per_rad_s: 0.0,
        ..Gains::PAPER
    };
    assert!(matches!(
        sim.set_config(config),
        Err(SimError::Params(ParamsError::OutOfRange {
            field: "gains.kv_nm_per_rad_s",
            ..
        }))
    ));
    config.gains = Gains {
        kp_per_s: f64::NAN,
        ..Gains::PAPER
    };
    assert!(sim.set_config(config).is_err());
    config.gains = Gains::PAPER;
    config.plant_step = PlantStep::Fixed(0.0);
    assert!(matches!(
        sim.set_config(config),
        Err(SimError::PlantStep { .. })
    ));
    assert_eq!(sim.config().gains, Gains::PAPER);
}

#[test]
fn unstable_gains_stop_the_run_with_a_reason() {
    // Kp·ΔT = 3 makes the sampled position loop unstable.
    let config = SimConfig {
        controller: ControllerKind::Pd,
        gains: Gains {
            kp_per_s: 3000.0,
            kd: 0.0,
            ..Gains::PAPER
        },
        saturation: false,
        ..SimConfig::default()
    };
    let err = run_cycle(
        Params::default(),
        config,
        AdeptCycle::new(0.84).unwrap(),
        |_| {},
    )
    .unwrap_err();
    match err {
        SimError::Halted { t_s, reason } => {
            assert!(t_s > 0.0 && t_s < 0.84, "{t_s}");
            assert!(reason.is_instability(), "{reason:?}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// The same unstable run through `run_cycle_outcome`: not an error but an outcome with the
/// halt `run_cycle` reports and the metrics of the steps before it.
#[test]
fn a_halted_run_keeps_its_metrics_up_to_the_halt() {
    let config = SimConfig {
        controller: ControllerKind::Pd,
        gains: Gains {
            kp_per_s: 3000.0,
            kd: 0.0,
            ..Gains::PAPER
        },
        saturation: false,
        ..SimConfig::default()
    };
    let cycle = AdeptCycle::new(0.84).unwrap();
    let err = run_cycle(Params::default(), config, cycle, |_| {}).unwrap_err();
    let mut records = 0usize;
    let outcome = run_cycle_outcome(Params::default(), config, cycle, |_| records += 1).unwrap();
    assert_eq!(outcome.halt.as_ref(), Some(&err));
    let SimError::Halted { t_s, .. } = err else {
        panic!("unexpected {err:?}");
    };
    let m = &outcome.metrics;
    // The rest record, then one per completed step; the halting step is not in the metrics.
    assert_eq!(records as u64, m.steps() + 1);
    assert!(
        m.simulated_s > 0.0 && m.simulated_s < t_s,
        "{} vs {t_s}",
        m.simulated_s
    );
    assert!(m.worst_joint_error_rad().is_finite() && m.worst_torque_nm().is_finite());
    // A run that does not halt gives what run_cycle gives.
    let fine = SimConfig::default();
    let outcome = run_cycle_outcome(Params::default(), fine, cycle, |_| {}).unwrap();
    assert_eq!(outcome.halt, None);
    assert_eq!(
        outcome.metrics,
        run_cycle(Params::default(), fine, cycle, |_| {}).unwrap()
    );
}

/// The Adept cycle with Kp = 5000 s⁻¹ and Kd = 0: far past the stable range at ΔT = 1 ms.
fn high_gain_adept(controller: ControllerKind, saturation: bool) -> Simulation {
    let config = SimConfig {
        controller,
        gains: Gains {
            kp_per_s: 5000.0,
            kd: 0.0,
            ..Gains::PAPER
        },
        saturation,
        ..SimConfig::default()
    };
    let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
    Simulation::new(Params::default(), config, trajectory).unwrap()
}

#[test]
fn a_halted_simulation_keeps_reporting_its_halt() {
    let mut sim = high_gain_adept(ControllerKind::Pd, false);
    let err = sim
        .advance(0.84, |r| assert!(r.theta.is_finite()))
        .unwrap_err();
    assert_eq!(sim.halted(), Some(&err));
    assert_eq!(sim.step().unwrap_err(), err);
    assert!(sim.last_record().theta.is_finite());
    sim.reset().unwrap();
    assert!(sim.halted().is_none());
}

#[test]
fn singular_pose_is_reported() {
    let robot = Robot::new(Params::default()).unwrap();
    // α = 90° at the centre: A is singular (parallel singularity), though IK has a solution.
    let pose = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 90.5_f64.to_radians());
    let plate = h4_core::CartesianSample::at_rest(pose);
    assert!(matches!(
        robot.joint_reference(&plate, WorkingMode::ELBOW_OUT),
        Err(ReferenceError::Singular(SingularityError::Parallel { .. }))
    ));
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    let cond = robot
        .configuration(theta, &pose)
        .singularity_measures()
        .cond_a;
    assert!(cond > 1e3, "cond(A) at 90.5° = {cond}");
    // A move to it is refused before it starts.
    let mut sim = adept_sim();
    assert!(matches!(
        sim.move_to(pose),
        Err(SimError::TargetUnreachable(ReferenceError::Singular(_)))
    ));
    // With the stops opened, the deepest pose IK still solves has arm and rod nearly aligned:
    // a serial singularity, refused as a target.
    let mut params = Params::default();
    params.limits.arm_max_rad = 2.5;
    let robot = Robot::new(params.clone()).unwrap();
    let at = |z: f64| PlatePose::new(DVec3::new(0.0, 0.0, z), 0.0);
    let mut z = -0.70;
    while robot
        .inverse_kinematics(&at(z - 1e-6), WorkingMode::ELBOW_OUT)
        .is_ok()
    {
        z -= 1e-6;
    }
    let edge = at(z);
    let mut sim = Simulation::new(
        params,
        SimConfig::default(),
        PlateTrajectory::Hold(PlatePose::default()),
    )
    .unwrap();
    let refused = sim.move_to(edge);
    assert!(
        matches!(
            refused,
            Err(SimError::TargetUnreachable(ReferenceError::Singular(
                SingularityError::Serial { .. }
            )))
        ),
        "{edge:?}: {refused:?}"
    );
}

#[test]
fn a_runaway_into_a_singularity_is_called_unstable() {
    // Found in the app: Kp 5000, Kd 0 with the torque limit drifts the plate towards α = ±90°
    // (the parallel singularity) before any joint error reaches the runaway threshold; which
    // way it turns is chaotic too (−90° with RK4, +90° with RKN4).
    let mut sim = high_gain_adept(ControllerKind::Dynamic, true);
    let err = sim
        .advance(6.0, |r| assert!(r.theta.is_finite()))
        .unwrap_err();
    // The drift is chaotic: rounding-level changes of the integrator decide whether a joint
    // error passes the runaway threshold first, the halt check catches the singularity, or the
    // plate can no longer be closed within a step. Each is the loop's instability; near the
    // singularity the plate has turned far.
    let alpha = sim.last_record().pose.alpha_rad;
    match err {
        SimError::Halted {
            reason:
                reason @ (HaltReason::ParallelSingularity { .. }
                | HaltReason::Step(StepFailure::ForwardKinematics(_))),
            ..
        } => {
            assert!(reason.is_instability());
            assert!(alpha.abs() > 1.0, "α = {alpha} rad");
        }
        SimError::Halted {
            reason: reason @ HaltReason::JointRunaway { .. },
            ..
        } => assert!(reason.is_instability()),
        other => panic!("unexpected {other:?}"),
    }
}
