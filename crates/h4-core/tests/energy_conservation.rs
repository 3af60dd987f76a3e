//! With zero torque and friction off, the plant conserves energy.
//!
//! This checks that the plant's velocity-product and gravity forces are consistent with its own
//! mass matrix and potential; it cannot tell whether those are right (a wrong rod coefficient
//! conserves its own wrong energy). `dynamics_properties` checks M, the rods' kinetic energy and
//! the potential against independent sums over the bodies.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{
    integrate_step, DVec4, Integrator, MotionKinematics, Params, Plant, PlantOptions, PlantState,
    PlatePose, Robot, WorkingMode,
};

fn energy(robot: &Robot, plant: &Plant, s: &PlantState) -> f64 {
    let cfg = robot.configuration(s.theta, &s.pose);
    plant
        .energy(&MotionKinematics::new(&cfg, s.theta_dot).unwrap())
        .total_j()
}

/// Largest |E(t) − E(0)| over `steps` steps of 0.1 ms, relative to the energy in motion.
fn drift(integrator: Integrator, gravity_m_s2: f64, theta_dot: DVec4, steps: usize) -> f64 {
    let mut params = Params::default();
    params.inertia.gravity_m_s2 = gravity_m_s2;
    let robot = Robot::new(params.clone()).unwrap();
    let options = PlantOptions {
        friction: false,
        ..PlantOptions::default()
    };
    let plant = Plant::new(&params, options);
    let pose = PlatePose::default();
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    let mut state = PlantState {
        theta,
        theta_dot,
        pose,
    };
    let e0 = energy(&robot, &plant, &state);
    let kinetic = |s: &PlantState| {
        let cfg = robot.configuration(s.theta, &s.pose);
        plant
            .energy(&MotionKinematics::new(&cfg, s.theta_dot).unwrap())
            .kinetic_j
    };
    let mut worst: f64 = 0.0;
    let mut peak_kinetic = kinetic(&state);
    for _ in 0..steps {
        state =
            integrate_step(&robot, &plant, &state, 1e-4, integrator, |_, _| DVec4::ZERO).unwrap();
        worst = worst.max((energy(&robot, &plant, &state) - e0).abs());
        peak_kinetic = peak_kinetic.max(kinetic(&state));
    }
    // Relative to the kinetic energy, the part of the energy that is not a choice of datum.
    worst / peak_kinetic
}

#[test]
fn energy_is_conserved_over_one_second_without_gravity() {
    // A drift in x, a slow turn and a sink in z: the plate coasts through the workspace.
    let (x, a, z) = (0.1, 0.02, 0.05);
    let rates = DVec4::new(x + a + z, x - a + z, -x + a + z, -x - a + z);
    for integrator in [Integrator::Rkn4, Integrator::Rk4] {
        let d = drift(integrator, 0.0, rates, 10_000);
        assert!(d < 1e-8, "{integrator:?}: relative drift {d:e}");
    }
}

#[test]
fn energy_is_conserved_falling_under_gravity() {
    // Released from rest, the unpowered robot falls; 0.25 s keeps it clear of full extension.
    for integrator in [Integrator::Rkn4, Integrator::Rk4] {
        let d = drift(integrator, 9.81, DVec4::ZERO, 2_500);
        assert!(d < 1e-8, "{integrator:?}: relative drift {d:e}");
    }
}
