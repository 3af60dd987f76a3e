//! The paper's qualitative results (§5.3, Figs. 9–13) with its gains, Kp = 100, Kd = 2.5,
//! Kv = 11, ΔT = 1 ms, on the high-fidelity plant.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::SpecGeometry;
use h4_core::{
    run_cycle, AdeptCycle, ControllerKind, Metrics, Params, PlateTrajectory, SimConfig, Simulation,
};

fn run(controller: ControllerKind, cycle_time_s: f64, saturation: bool) -> Metrics {
    let config = SimConfig {
        controller,
        saturation,
        ..SimConfig::default()
    };
    run_cycle(
        Params::default(),
        config,
        AdeptCycle::new(cycle_time_s).unwrap(),
        |_| {},
    )
    .unwrap()
}

#[test]
fn dynamic_control_beats_feed_forward_which_beats_pd() {
    let pd = run(ControllerKind::Pd, 0.84, false).worst_joint_error_rad();
    let ff = run(ControllerKind::PdFeedForward, 0.84, false).worst_joint_error_rad();
    let dynamic = run(ControllerKind::Dynamic, 0.84, false).worst_joint_error_rad();
    // "Several times": at least three times.
    assert!(pd > 3.0 * ff, "PD {pd} vs PD+FF {ff}");
    assert!(ff > 3.0 * dynamic, "PD+FF {ff} vs dynamic {dynamic}");
    // PD lags by tens of mrad, PD+FF by a few mrad, dynamic control under 1 mrad.
    assert!(pd > 0.01, "PD {pd}");
    assert!((1e-3..1e-2).contains(&ff), "PD+FF {ff}");
    assert!(dynamic < 1e-3, "dynamic {dynamic}");
}

#[test]
fn dynamic_control_torques_match_fig_13() {
    let slow = run(ControllerKind::Dynamic, 0.84, false);
    let fast = run(ControllerKind::Dynamic, 0.49, false);
    assert!(
        slow.worst_torque_nm() <= 5.0,
        "0.84 s peak {}",
        slow.worst_torque_nm()
    );
    assert!(
        fast.worst_torque_nm() > 14.0,
        "0.49 s peak {}",
        fast.worst_torque_nm()
    );
    // The faster cycle tracks worse even with dynamic control.
    assert!(fast.worst_joint_error_rad() > slow.worst_joint_error_rad());
    assert!(
        fast.peak_speed_rad_s < 23.56,
        "the Adept cycle stays under the rated speed"
    );
}

#[test]
fn saturation_caps_the_torque_at_fourteen_newton_metres() {
    let limited = run(ControllerKind::Dynamic, 0.49, true);
    assert!(
        limited.worst_torque_nm() <= 14.0 + 1e-12,
        "{}",
        limited.worst_torque_nm()
    );
    assert!(limited.saturated_fraction > 0.0);
    let free = run(ControllerKind::Dynamic, 0.49, false);
    assert!(limited.worst_joint_error_rad() > free.worst_joint_error_rad());
}

#[test]
fn a_run_covers_one_cycle_and_keeps_the_closure() {
    let m = run(ControllerKind::Pd, 0.84, false);
    assert!((m.simulated_s - 0.84).abs() < 1e-9, "{}", m.simulated_s);
    // The automatic plant step is ΔT = 1 ms for the paper's gains: 840 steps.
    assert_eq!(m.steps(), 840);
    // Every recorded pose closes the legs at the recorded motor angles, checked by the spec's
    // geometry (common::SpecGeometry) rather than the core's closure residual, which FK drives
    // below 1e-12 m by construction. Catches a record pairing θ with a pose it does not close
    // on: the pose of the step before or a stage's predicted pose (off by ~1e-4 m, the motion
    // of one step), or a pose of another assembly mode or geometry.
    let params = Params::default();
    let spec = SpecGeometry::new(&params);
    let config = SimConfig {
        controller: ControllerKind::Pd,
        saturation: false,
        ..SimConfig::default()
    };
    let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
    let mut sim = Simulation::new(params, config, trajectory).unwrap();
    let mut worst: f64 = 0.0;
    let steps = sim
        .advance(0.84, |r| {
            for e in spec.closure_errors(r.theta, &r.pose) {
                worst = worst.max(e.abs());
            }
        })
        .unwrap();
    assert_eq!(steps, 840);
    // FK's tolerance is 1e-12 m (1e-16 m seen); one step of motion is ~1e-3 m.
    assert!(worst < 2e-12, "closure error {worst:e} m");
}
