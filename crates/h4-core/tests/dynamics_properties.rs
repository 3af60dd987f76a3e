//! Properties of the two dynamic models (seeded).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{random_rates, sample_pose, Rng};
use h4_core::{
    DMat4, DVec4, FkSettings, MotionKinematics, Params, Plant, PlantOptions, PlatePose, Robot,
    SimplifiedModel, WorkingMode,
};

fn symmetric(m: &DMat4) -> bool {
    let d = *m - m.transpose();
    let scale = m.abs().to_cols_array().iter().cloned().fold(0.0, f64::max);
    d.abs().to_cols_array().iter().all(|v| *v <= 1e-12 * scale)
}

fn positive_definite(m: &DMat4) -> bool {
    // Sylvester's criterion on the leading minors.
    let a = |r: usize, c: usize| m.col(c)[r];
    let m1 = a(0, 0);
    let m2 = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    let m3 = glam::DMat3::from_cols_array(&[
        a(0, 0),
        a(1, 0),
        a(2, 0),
        a(0, 1),
        a(1, 1),
        a(2, 1),
        a(0, 2),
        a(1, 2),
        a(2, 2),
    ])
    .determinant();
    m1 > 0.0 && m2 > 0.0 && m3 > 0.0 && m.determinant() > 0.0
}

#[test]
fn mass_matrices_are_symmetric_positive_definite() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let plant = Plant::new(&params, PlantOptions::default());
    let model = SimplifiedModel::new(&params);
    let mut rng = Rng::new(3);
    for _ in 0..500 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let cfg = robot.configuration(theta, &pose);
        let motion = MotionKinematics::new(&cfg, random_rates(&mut rng, 5.0)).unwrap();
        let (m_plant, _) = plant.mass_matrix_and_bias(&motion);
        let m_model = model.mass_matrix(&motion);
        for m in [m_plant, m_model] {
            assert!(symmetric(&m), "not symmetric: {m}");
            assert!(positive_definite(&m), "not positive definite: {m}");
        }
    }
}

#[test]
fn lumped_plant_agrees_with_the_simplified_model() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let plant = Plant::new(&params, PlantOptions::SIMPLIFIED);
    let model = SimplifiedModel::new(&params);
    let mut rng = Rng::new(5);
    for _ in 0..500 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let cfg = robot.configuration(theta, &pose);
        let motion = MotionKinematics::new(&cfg, random_rates(&mut rng, 10.0)).unwrap();
        let acc = random_rates(&mut rng, 200.0);
        let tau_plant = plant.inverse_dynamics(&motion, acc);
        let tau_model = model.inverse_dynamics(&motion, acc, DVec4::ZERO);
        let err = (tau_plant - tau_model).abs().max_element();
        assert!(
            err < 1e-11 * (1.0 + tau_model.abs().max_element()),
            "{tau_plant} vs {tau_model}"
        );
    }
}

#[test]
fn static_torque_at_home_balances_the_gravity_load() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let plant = Plant::new(&params, PlantOptions::default());
    let home = PlatePose::default();
    let theta = robot
        .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
        .unwrap();
    let cfg = robot.configuration(theta, &home);
    let motion = MotionKinematics::new(&cfg, DVec4::ZERO).unwrap();
    let tau = plant.inverse_dynamics(&motion, DVec4::ZERO);
    // Virtual work: the holding torque is ∂V/∂θ, V the potential energy with the plate following.
    let settings = FkSettings::default();
    let potential = |th: DVec4| {
        let pose = robot.forward_kinematics(th, &home, &settings).unwrap();
        let cfg = robot.configuration(th, &pose);
        let m = MotionKinematics::new(&cfg, DVec4::ZERO).unwrap();
        plant.energy(&m).potential_j
    };
    let h = 1e-6;
    for i in 0..4 {
        let mut e = DVec4::ZERO;
        e[i] = h;
        let dv = (potential(theta + e) - potential(theta - e)) / (2.0 * h);
        assert!(
            (tau[i] - dv).abs() < 1e-6,
            "motor {}: τ {} vs ∂V/∂θ {}",
            i + 1,
            tau[i],
            dv
        );
    }
    // By symmetry all four motors carry the same load; the weight pulls the arms down (θ > 0),
    // so holding needs a negative torque.
    assert!(
        tau.to_array()
            .iter()
            .all(|t| (t - tau.x).abs() < 1e-9 && *t < 0.0),
        "{tau}"
    );
    // Total weight m·g shared by the ż = −0.085 Σθ̇ map: Σ τ ≈ −(weight on plate)·0.085 − arm part.
    let i = &params.inertia;
    let plate_side = i.plate_mass_kg() + 2.0 * i.lateral_bar_mass_kg + 4.0 * i.leg_mass_kg() / 2.0;
    let plate_share = plate_side * i.gravity_m_s2 * 0.0850;
    let arm_share = (0.5 * i.arm_mass_kg + 0.5 * i.leg_mass_kg())
        * i.gravity_m_s2
        * params.geometry.arm_length_m
        * theta.x.cos();
    assert!(
        (tau.x + plate_share + arm_share).abs() < 2e-3,
        "{} vs {}",
        tau.x,
        -(plate_share + arm_share)
    );
}
