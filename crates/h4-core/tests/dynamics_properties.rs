//! Properties of the two dynamic models (seeded).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{point_velocities, random_rates, sample_pose, simpson, Rng, SpecGeometry, SpecPoints};
use h4_core::{
    DMat4, DVec3, DVec4, FkSettings, Inertia, MotionKinematics, Params, Plant, PlantOptions,
    PlatePose, Robot, RodMassModel, SimplifiedModel, WorkingMode,
};

/// Velocities of the spec's points for θ̇ = e_j, j = 1..4 (common::point_velocities).
fn unit_velocities(
    robot: &Robot,
    spec: &SpecGeometry,
    theta: DVec4,
    pose: &PlatePose,
) -> [SpecPoints; 4] {
    std::array::from_fn(|j| {
        let mut e = DVec4::ZERO;
        e[j] = 1.0;
        point_velocities(robot, spec, theta, pose, e)
    })
}

/// ∫ ρ v_a(s)·v_b(s) ds along one rod of length `length`, the velocity linear between its ends
/// (B at s = 0, C at s = M), by Simpson's rule on 64 intervals.
fn rod_integral(
    rho: f64,
    length: f64,
    (a_b, a_c): (DVec3, DVec3),
    (b_b, b_c): (DVec3, DVec3),
) -> f64 {
    let at = |(vb, vc): (DVec3, DVec3), s: f64| vb + (vc - vb) * (s / length);
    rho * simpson(
        |s| at((a_b, a_c), s).dot(at((b_b, b_c), s)),
        0.0,
        length,
        64,
    )
}

/// The kinetic-energy bilinear form T(u, w) = Σ ∫ v_u·v_w dm summed body by body from the
/// model's description in h4-model.md (Inertial parameters), with the rods either distributed
/// (pipe integrated along the rod, a ring at each end) or lumped (half of each rod at each end).
/// `u`, `w` are the point velocities of two motions.
fn kinetic_form(
    i: &Inertia,
    rods: RodMassModel,
    spec: &SpecGeometry,
    u: &SpecPoints,
    w: &SpecPoints,
) -> f64 {
    // Central bar with the payload, turning about z through O_t.
    let mut t =
        i.plate_mass_kg() * u.centre.dot(w.centre) + i.central_bar_inertia_kgm2 * u.alpha * w.alpha;
    // Lateral bars translate with D_k.
    for k in 0..2 {
        t += i.lateral_bar_mass_kg * u.joints[k].dot(w.joints[k]);
    }
    let m = spec.rod_length();
    for leg in 0..4 {
        let (ub, uc) = (u.elbows[leg], u.attachments[leg]);
        let (wb, wc) = (w.elbows[leg], w.attachments[leg]);
        let ends = ub.dot(wb) + uc.dot(wc);
        // Two rods per leg; both move as the B–C line of the parallelogram.
        t += 2.0
            * match rods {
                RodMassModel::Distributed => {
                    rod_integral(i.rod_pipe_mass_kg / m, m, (ub, uc), (wb, wc))
                        + i.rod_ring_mass_kg * ends
                }
                RodMassModel::Lumped => (i.rod_ring_mass_kg + 0.5 * i.rod_pipe_mass_kg) * ends,
            };
    }
    t
}

/// Motor side: the arm and the rotor turn about the motor axis.
fn rotor_form(i: &Inertia, u: DVec4, w: DVec4) -> f64 {
    (i.arm_inertia_kgm2 + i.motor_inertia_kgm2) * u.dot(w)
}

fn max_abs(m: &DMat4) -> f64 {
    m.abs().to_cols_array().iter().cloned().fold(0.0, f64::max)
}

/// Parameters with every mass different, so that a mass used in the wrong place shows.
fn unusual_masses() -> Params {
    let mut p = Params::default();
    let i = &mut p.inertia;
    i.arm_inertia_kgm2 = 3.1e-3;
    i.motor_inertia_kgm2 = 1.7e-3;
    i.rod_pipe_mass_kg = 0.041;
    i.rod_ring_mass_kg = 0.006;
    i.central_bar_mass_kg = 0.37;
    i.central_bar_inertia_kgm2 = 1.3e-3;
    i.lateral_bar_mass_kg = 0.13;
    i.payload_kg = 0.22;
    p
}

/// The mass matrices of the plant (both rod models) and of the simplified model (eq. 5)
/// against M_ij = T(e_i, e_j) built body by body from point velocities found by finite
/// differences of forward kinematics on the spec's geometry, never through the core's J or T_k.
/// (The old test checked symmetry, which holds by construction.) Catches a wrong rod
/// coefficient (pipe/3, pipe/6, rings), a lateral bar or rod attached to the wrong joint, a
/// sign in T_k, a missing rotor, plate or payload term; an asymmetric M fails too, since the
/// reference is symmetric.
#[test]
fn mass_matrices_match_a_sum_over_the_bodies() {
    for params in [Params::default(), unusual_masses()] {
        let robot = Robot::new(params.clone()).unwrap();
        let spec = SpecGeometry::new(&params);
        let i = &params.inertia;
        let distributed = Plant::new(&params, PlantOptions::default());
        let lumped = Plant::new(&params, PlantOptions::SIMPLIFIED);
        let model = SimplifiedModel::new(&params);
        let mut rng = Rng::new(3);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let (pose, theta) = sample_pose(&robot, &mut rng);
            let cfg = robot.configuration(theta, &pose);
            let motion = MotionKinematics::new(&cfg, random_rates(&mut rng, 5.0)).unwrap();
            let v = unit_velocities(&robot, &spec, theta, &pose);
            let reference = |rods: RodMassModel| {
                DMat4::from_cols_array_2d(&std::array::from_fn(|c| {
                    std::array::from_fn(|r| {
                        let (mut er, mut ec) = (DVec4::ZERO, DVec4::ZERO);
                        er[r] = 1.0;
                        ec[c] = 1.0;
                        rotor_form(i, er, ec) + kinetic_form(i, rods, &spec, &v[r], &v[c])
                    })
                }))
            };
            let want_distributed = reference(RodMassModel::Distributed);
            let want_lumped = reference(RodMassModel::Lumped);
            for (got, want, what) in [
                (
                    distributed.mass_matrix_and_bias(&motion).0,
                    want_distributed,
                    "plant",
                ),
                (
                    lumped.mass_matrix_and_bias(&motion).0,
                    want_lumped,
                    "lumped plant",
                ),
                (model.mass_matrix(&motion), want_lumped, "simplified model"),
            ] {
                let err = max_abs(&(got - want)) / max_abs(&want);
                worst = worst.max(err);
                assert!(err < 1e-9, "{what}: {got} vs {want} (relative {err:e})");
            }
        }
        eprintln!("mass matrices: worst relative difference {worst:.1e}");
    }
}

/// The rods' kinetic energy from the plant (`Plant::energy`, with every other body massless)
/// against ½∫ρ|v(s)|² ds integrated numerically along each rod, v linear in s between the
/// elbow B and the plate attachment C, plus the rings as point masses at B and C. The end
/// velocities come two ways: finite differences of forward kinematics on the spec's geometry
/// (independent of the core's velocity model), and the core's twist (ṗ_C = T_k·Ẋ, ṗ_B =
/// θ̇·∂B/∂θ), which isolates the rod term from the kinematics. Energy conservation cannot catch
/// a wrong rod coefficient (the plant's forces derive from the same M); this does, and the
/// lumped rods, whose energy differs by m/12·|v_B − v_C|² per rod, must fail it by far.
#[test]
fn rod_kinetic_energy_matches_integration_along_the_rods() {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let spec = SpecGeometry::new(&params);
    let mut rods_only = params.clone();
    let i = &mut rods_only.inertia;
    i.arm_inertia_kgm2 = 0.0;
    i.arm_mass_kg = 0.0;
    i.motor_inertia_kgm2 = 0.0;
    i.central_bar_mass_kg = 0.0;
    i.central_bar_inertia_kgm2 = 0.0;
    i.lateral_bar_mass_kg = 0.0;
    let i = &rods_only.inertia;
    let distributed = Plant::new(&rods_only, PlantOptions::default());
    let lumped = Plant::new(&rods_only, PlantOptions::SIMPLIFIED);
    let m = spec.rod_length();
    let rho = i.rod_pipe_mass_kg / m;
    // Two rods per leg, each moving as the leg's B–C line (a parallelogram).
    let integrated = |elbows: [DVec3; 4], attachments: [DVec3; 4]| -> f64 {
        (0..4)
            .map(|leg| {
                let (vb, vc) = (elbows[leg], attachments[leg]);
                let v = |s: f64| vb + (vc - vb) * (s / m);
                let pipe = 0.5 * rho * simpson(|s| v(s).length_squared(), 0.0, m, 64);
                let rings = 0.5 * i.rod_ring_mass_kg * (vb.length_squared() + vc.length_squared());
                2.0 * (pipe + rings)
            })
            .sum()
    };
    let mut rng = Rng::new(23);
    let (mut worst_fd, mut worst_twist, mut smallest_gap) = (0.0_f64, 0.0_f64, f64::INFINITY);
    for _ in 0..200 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let theta_dot = random_rates(&mut rng, 5.0);
        let cfg = robot.configuration(theta, &pose);
        let motion = MotionKinematics::new(&cfg, theta_dot).unwrap();
        let plant = distributed.energy(&motion).kinetic_j;

        let v = point_velocities(&robot, &spec, theta, &pose, theta_dot);
        let by_differences = integrated(v.elbows, v.attachments);
        let twist = motion.twist;
        let by_twist = integrated(
            std::array::from_fn(|leg| theta_dot[leg] * cfg.elbow_tangents[leg]),
            std::array::from_fn(|leg| {
                let r = cfg.joint_offsets[robot.legs()[leg].joint];
                twist.truncate() + twist.w * DVec3::new(-r.y, r.x, 0.0)
            }),
        );
        let err_fd = (plant - by_differences).abs() / by_differences;
        let err_twist = (plant - by_twist).abs() / by_twist;
        assert!(
            err_fd < 1e-10 && err_twist < 1e-13,
            "plant rods {plant} J vs integrated {by_differences} J (differences), {by_twist} J (twist)"
        );
        worst_fd = worst_fd.max(err_fd);
        worst_twist = worst_twist.max(err_twist);
        let gap = (lumped.energy(&motion).kinetic_j - by_differences).abs() / by_differences;
        smallest_gap = smallest_gap.min(gap);
    }
    eprintln!(
        "rod kinetic energy: relative difference {worst_fd:.1e} (differences), \
         {worst_twist:.1e} (twist); lumped rods off by at least {smallest_gap:.1e}"
    );
    assert!(
        smallest_gap > 1e3 * worst_fd,
        "the test cannot tell the rod models apart"
    );
}

/// The plant's potential energy against Σ m·g·z over the bodies, heights from the spec's
/// geometry: plate and payload at O_t, lateral bars at D_k, arms' centres at L/2, each pipe's
/// centre midway between B and C, rings at B and C. The static-torque test below and the
/// energy test rely on `Plant::energy`'s potential; this catches a weight put at the wrong
/// height or left out (e.g. the rods' weight all on the plate, the arm's at the elbow).
#[test]
fn potential_energy_matches_the_heights_of_the_bodies() {
    for params in [Params::default(), unusual_masses()] {
        let robot = Robot::new(params.clone()).unwrap();
        let spec = SpecGeometry::new(&params);
        let plant = Plant::new(&params, PlantOptions::default());
        let i = &params.inertia;
        let mut rng = Rng::new(29);
        for _ in 0..200 {
            let (pose, theta) = sample_pose(&robot, &mut rng);
            let cfg = robot.configuration(theta, &pose);
            let motion = MotionKinematics::new(&cfg, DVec4::ZERO).unwrap();
            let p = spec.points(theta, &pose);
            let mut mz = i.plate_mass_kg() * p.centre.z
                + i.lateral_bar_mass_kg * (p.joints[0].z + p.joints[1].z);
            for leg in 0..4 {
                let (zb, zc) = (p.elbows[leg].z, p.attachments[leg].z);
                mz += i.arm_mass_kg * 0.5 * (spec.motor(leg).z + zb)
                    + 2.0 * i.rod_pipe_mass_kg * 0.5 * (zb + zc)
                    + 2.0 * i.rod_ring_mass_kg * (zb + zc);
            }
            let want = i.gravity_m_s2 * mz;
            let got = plant.energy(&motion).potential_j;
            assert!(
                (got - want).abs() < 1e-12 * want.abs(),
                "{got} J vs {want} J"
            );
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
