//! The automatic plant step: as accurate as a fine fixed step on the paper's runs, and stable
//! where a fixed step would blow up (stiff servo, heavy friction).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{
    run_cycle, AdeptCycle, ControllerKind, Gains, Metrics, Params, PlantOptions, PlantStep,
    SimConfig, SimError, PAPER_SCENARIOS,
};

fn metrics(params: &Params, config: SimConfig, cycle_time_s: f64) -> Result<Metrics, SimError> {
    let cycle = AdeptCycle::new(cycle_time_s).unwrap();
    run_cycle(params.clone(), config, cycle, |_| {})
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Each of Figs. 9–12: max motor error and peak torque within 0.5 % of a 25 µs fixed-step run.
/// (Measured: within 0.02 %.) Would fail if the automatic step were too long for the dynamics
/// or the controller samples and plant steps fell out of line.
#[test]
fn the_automatic_step_matches_a_fine_fixed_step_on_the_paper_runs() {
    let params = Params::default();
    for s in &PAPER_SCENARIOS {
        let auto = metrics(&params, s.config(), s.cycle_time_s).unwrap();
        let fine = metrics(&params, s.config().with_fixed_step(2.5e-5), s.cycle_time_s).unwrap();
        assert_eq!(
            auto.steps() as f64,
            (s.cycle_time_s / 1e-3).round(),
            "1 ms step"
        );
        let error = relative(auto.worst_joint_error_rad(), fine.worst_joint_error_rad());
        let torque = relative(auto.worst_torque_nm(), fine.worst_torque_nm());
        assert!(error < 5e-3, "{}: motor error off by {error:e}", s.label());
        assert!(
            torque < 5e-3,
            "{}: peak torque off by {torque:e}",
            s.label()
        );
    }
}

/// A stiff servo (Kv = 400 N·m/(rad/s)) is refused at a fixed 0.1 ms step, and runs stably
/// with the automatic step. (Kd = 0.5: with a servo this stiff the motor follows the held
/// velocity command at once, so the sampled Kd loop is unstable for Kd > 1 whatever the step.)
#[test]
fn a_stiff_servo_runs_with_a_shorter_step_instead_of_diverging() {
    let params = Params::default();
    let config = SimConfig {
        controller: ControllerKind::Dynamic,
        gains: Gains {
            kv_nm_per_rad_s: 400.0,
            kd: 0.5,
            ..Gains::PAPER
        },
        saturation: false,
        ..SimConfig::default()
    };
    let fixed = metrics(&params, config.with_fixed_step(1e-4), 0.84);
    assert!(matches!(fixed, Err(SimError::TooStiff { .. })), "{fixed:?}");
    // Without the check, 0.1 ms at this Kv is past RK4's stability limit.
    let m = metrics(&params, config, 0.84).unwrap();
    assert!(m.steps() > 840 * 10, "{} steps", m.steps());
    assert!(
        m.worst_joint_error_rad() < 2e-3,
        "{}",
        m.worst_joint_error_rad()
    );
}

/// Heavy Coulomb friction (2 N·m smoothed over 0.01 rad/s: a slope of 200 N·m/(rad/s)) also
/// shortens the step and runs; the friction shows as a larger error than without it.
#[test]
fn heavy_friction_runs_with_a_shorter_step() {
    let mut params = Params::default();
    params.friction.coulomb_nm = 2.0;
    params.friction.viscous_nm_per_rad_s = 0.5;
    let config = SimConfig {
        controller: ControllerKind::Pd,
        saturation: false,
        plant: PlantOptions {
            friction: true,
            ..PlantOptions::default()
        },
        ..SimConfig::default()
    };
    let with = metrics(&params, config, 0.84).unwrap();
    assert!(with.steps() > 840 * 10, "{} steps", with.steps());
    assert!(matches!(config.plant_step, PlantStep::Auto));
    let without = metrics(&Params::default(), config, 0.84).unwrap();
    assert!(
        with.worst_joint_error_rad() > without.worst_joint_error_rad(),
        "{} vs {}",
        with.worst_joint_error_rad(),
        without.worst_joint_error_rad()
    );
}

/// Friction too stiff for any accepted step (100 N·m of Coulomb friction smoothed over
/// 1e-4 rad/s needs a step near 1e-7 s) is refused as such, not as a bad `--dt` nobody gave.
#[test]
fn friction_too_stiff_for_any_step_is_said_so() {
    let mut params = Params::default();
    params.friction.coulomb_nm = 100.0;
    params.friction.viscous_nm_per_rad_s = 100.0;
    params.friction.coulomb_smoothing_rad_s = 1e-4;
    params.validate().unwrap();
    let e = SimConfig::default().validate(&params).unwrap_err();
    let SimError::TooStiffForAnyStep { needed_s, min_s } = e else {
        panic!("{e:?}");
    };
    assert!(needed_s < min_s, "{needed_s} {min_s}");
    assert!(e.to_string().contains("too stiff"), "{e}");
}
