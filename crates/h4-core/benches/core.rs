//! Criterion benchmarks of the core: kinematics, dynamics and a whole Adept cycle.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use h4_core::{
    run_cycle, AdeptCycle, ControllerKind, DVec3, DVec4, FkSettings, MotionKinematics, Params,
    Plant, PlantOptions, PlatePose, PlateTrajectory, Robot, SimConfig, SimplifiedModel, Simulation,
    SlicePlane, WorkingMode, WorkspaceSlice,
};

fn kinematics(c: &mut Criterion) {
    let robot = Robot::new(Params::default()).unwrap();
    let pose = PlatePose::new(DVec3::new(0.05, -0.03, -0.50), 0.2);
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    // A warm start as in the simulator: the previous step's pose, 0.1 ms of motion away.
    let guess = PlatePose::new(pose.position + DVec3::new(1e-4, -1e-4, 5e-5), 0.2 - 1e-4);
    let fk = FkSettings::default();
    c.bench_function("ik", |b| {
        b.iter(|| robot.inverse_kinematics(black_box(&pose), WorkingMode::ELBOW_OUT))
    });
    c.bench_function("fk_warm", |b| {
        b.iter(|| robot.forward_kinematics(black_box(theta), black_box(&guess), &fk))
    });
    c.bench_function("fk_cold", |b| {
        b.iter(|| robot.forward_kinematics_cold(black_box(theta), &fk))
    });
    // Every assembly mode (four here), including the cold FK that marks the working one.
    c.bench_function("fk_all_assembly_modes", |b| {
        b.iter(|| robot.assembly_modes(black_box(theta)))
    });
    c.bench_function("jacobian", |b| {
        b.iter(|| {
            robot
                .configuration(black_box(theta), black_box(&pose))
                .jacobian()
        })
    });
}

fn dynamics(c: &mut Criterion) {
    let params = Params::default();
    let robot = Robot::new(params.clone()).unwrap();
    let pose = PlatePose::new(DVec3::new(0.05, -0.03, -0.50), 0.2);
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    let configuration = robot.configuration(theta, &pose);
    let motion = MotionKinematics::new(&configuration, DVec4::new(2.0, -1.0, 0.5, 1.5)).unwrap();
    let model = SimplifiedModel::new(&params);
    let plant = Plant::new(&params, PlantOptions::default());
    let acc = DVec4::new(50.0, -20.0, 10.0, 30.0);
    c.bench_function("simplified_inverse_dynamics", |b| {
        b.iter(|| model.inverse_dynamics(black_box(&motion), black_box(acc), DVec4::ZERO))
    });
    c.bench_function("plant_forward_dynamics", |b| {
        b.iter(|| plant.forward_dynamics(black_box(&motion), black_box(acc), DVec4::ZERO))
    });
}

fn whole_cycle(c: &mut Criterion) {
    let mut group = c.benchmark_group("adept_cycle");
    group.sample_size(20);
    let auto = SimConfig {
        controller: ControllerKind::Dynamic,
        ..SimConfig::default()
    };
    let fixed = auto.with_fixed_step(1e-4);
    for (name, tc, config) in [
        ("dynamic_0.84s", 0.84, auto),
        ("dynamic_0.49s", 0.49, auto),
        ("dynamic_0.84s_fixed_0.1ms", 0.84, fixed),
    ] {
        let cycle = AdeptCycle::new(tc).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                run_cycle(Params::default(), config, black_box(cycle), |r| {
                    black_box(r);
                })
                .unwrap()
            })
        });
    }
    // The plant steps of the default cycle alone, without the start-of-run checks (the
    // trajectory's reachability at 201 points over its outgoing pass): the cost per simulated second of a run that
    // goes on, as in the app.
    let cycle = AdeptCycle::new(0.84).unwrap();
    group.bench_function("dynamic_0.84s_steps_only", |b| {
        b.iter_batched(
            || Simulation::new(Params::default(), auto, PlateTrajectory::Adept(cycle)).unwrap(),
            |mut sim| {
                sim.advance(0.84, |r| {
                    black_box(r);
                })
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

/// A 61×61 horizontal slice at home height (the app's map), and one row of it (a frame's share
/// when the app spreads the slice over frames).
fn workspace(c: &mut Criterion) {
    let robot = Robot::new(Params::default()).unwrap();
    let slice = || {
        WorkspaceSlice::new(
            SlicePlane::Horizontal { z_m: -0.52 },
            0.0,
            WorkingMode::ELBOW_OUT,
            (-0.61, 0.61),
            (-0.61, 0.61),
            0.02,
        )
        .unwrap()
    };
    c.bench_function("workspace_slice_61x61", |b| {
        b.iter(|| slice().filled(black_box(&robot)))
    });
    c.bench_function("transmission", |b| {
        let pose = PlatePose::new(DVec3::new(0.05, -0.03, -0.50), 0.2);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let cfg = robot.configuration(theta, &pose);
        b.iter(|| black_box(&cfg).transmission())
    });
    c.bench_function("limit_check", |b| {
        let pose = PlatePose::new(DVec3::new(0.05, -0.03, -0.50), 0.2);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let cfg = robot.configuration(theta, &pose);
        b.iter(|| robot.check_limits(black_box(&cfg)))
    });
}

criterion_group!(benches, kinematics, dynamics, whole_cycle, workspace);
criterion_main!(benches);
