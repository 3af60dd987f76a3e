#![allow(clippy::unwrap_used, clippy::print_stdout)]
use h4_core::*;
use std::hint::black_box;
fn time<T>(name: &str, n: usize, mut f: impl FnMut() -> T) {
    let t0 = std::time::Instant::now();
    for _ in 0..n { black_box(f()); }
    println!("{name}: {:.0} ns", t0.elapsed().as_nanos() as f64 / n as f64);
}
fn main() {
    let p = Params::default();
    let robot = Robot::new(p.clone()).unwrap();
    let pose = PlatePose::new(DVec3::new(0.05, 0.02, -0.5), 0.1);
    let theta = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT).unwrap();
    let guess = PlatePose::new(pose.position + DVec3::splat(1e-7), 0.1);
    let plant = Plant::new(&p, PlantOptions::default());
    let cfg = robot.configuration(theta, &pose);
    let motion = MotionKinematics::new(cfg, DVec4::splat(1.0)).unwrap();
    let fk = FkSettings::default();
    time("ik", 100000, || robot.inverse_kinematics(black_box(&pose), WorkingMode::ELBOW_OUT));
    time("configuration", 100000, || robot.configuration(black_box(theta), black_box(&pose)));
    time("fk warm", 100000, || robot.forward_configuration(black_box(theta), black_box(&guess), &fk));
    time("motion", 100000, || MotionKinematics::new(black_box(cfg), DVec4::splat(1.0)));
    time("plant M,b", 100000, || plant.mass_matrix_and_bias(black_box(&motion)));
    time("plant fd", 100000, || plant.forward_dynamics(black_box(&motion), DVec4::ONE, DVec4::ZERO));
    let c = AdeptCycle::new(0.84).unwrap();
    time("joint ref", 100000, || robot.joint_reference(&c.sample(black_box(0.3)), WorkingMode::ELBOW_OUT));
}
