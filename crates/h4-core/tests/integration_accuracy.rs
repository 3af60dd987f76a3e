//! How accurately the closed loop is time-stepped: the controller's sample instants, and the
//! order of convergence of the plant integrators when the step is halved.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{
    AdeptCycle, DVec4, Integrator, Params, PlantStep, PlateTrajectory, SimConfig, Simulation,
};

/// An Adept-cycle simulation from rest at its start, default parameters.
fn adept_simulation(config: SimConfig, cycle_time_s: f64) -> Simulation {
    let trajectory = PlateTrajectory::Adept(AdeptCycle::new(cycle_time_s).unwrap());
    Simulation::new(Params::default(), config, trajectory).unwrap()
}

/// With a plant step that divides ΔT, the controller samples (and the held command changes)
/// exactly at the steps that start on a multiple of ΔT. Catches samples firing a step late
/// because the simulation clock, a running sum of steps, drifts by rounding from the sample
/// instants: with a tolerance of 1e-9 of a step this happened from t = 0.73 s with 62.5 µs
/// steps, from t = 1.56 s with 125 µs and from t = 5.67 s with the default 100 µs.
#[test]
fn controller_samples_fall_on_multiples_of_the_sample_period() {
    for (dt_s, duration_s) in [(6.25e-5, 1.0), (1.25e-4, 2.0), (1e-4, 6.0)] {
        let config = SimConfig {
            plant_step: PlantStep::Fixed(dt_s),
            ..SimConfig::default()
        };
        let per_sample = (config.gains.sample_period_s / dt_s).round() as usize;
        let mut sim = adept_simulation(config, 0.84);
        let mut held = sim.last_record().command;
        let (mut step, mut changes, mut off_sample) = (0usize, 0usize, Vec::new());
        sim.advance(duration_s, |r| {
            // Step `step` starts at (step − 1)·dt.
            step += 1;
            if r.command != held {
                held = r.command;
                changes += 1;
                if (step - 1) % per_sample != 0 {
                    off_sample.push(r.t_s - dt_s);
                }
            }
        })
        .unwrap();
        let samples = step / per_sample;
        assert!(
            off_sample.is_empty(),
            "dt {dt_s:e} s: {} of {samples} commands changed between samples, first at t = {:?} s",
            off_sample.len(),
            off_sample.first()
        );
        // The command moves at (nearly) every sample, so the check above has teeth.
        assert!(
            changes * 10 >= samples * 9,
            "{changes} changes in {samples} samples"
        );
    }
}

/// θ and θ̇ at the end of every controller sample period over one cycle.
fn sampled_states(config: SimConfig, cycle_time_s: f64) -> Vec<(DVec4, DVec4)> {
    let mut sim = adept_simulation(config, cycle_time_s);
    let per_sample = (config.gains.sample_period_s / sim.plant_dt_s()).round() as usize;
    let mut states = Vec::new();
    let mut step = 0usize;
    sim.advance(cycle_time_s, |r| {
        step += 1;
        if step % per_sample == 0 {
            states.push((r.theta, r.theta_dot));
        }
    })
    .unwrap();
    states
}

/// Largest |θ − θ_ref| (rad) over the motors and the sample instants of two runs.
fn max_angle_difference(run: &[(DVec4, DVec4)], reference: &[(DVec4, DVec4)]) -> f64 {
    assert_eq!(run.len(), reference.len());
    run.iter()
        .zip(reference)
        .map(|(a, b)| (a.0 - b.0).abs().max_element())
        .fold(0.0, f64::max)
}

/// Errors at plant steps h = 500, 250, 125 µs against a run at 62.5 µs with RK4, and the
/// ratios of successive errors.
fn step_halving(config: SimConfig, cycle_time_s: f64) -> ([f64; 3], [f64; 2]) {
    let reference = sampled_states(
        SimConfig {
            plant_step: PlantStep::Fixed(6.25e-5),
            integrator: Integrator::Rk4,
            ..config
        },
        cycle_time_s,
    );
    let errors = [5e-4, 2.5e-4, 1.25e-4].map(|dt_s| {
        let run = sampled_states(
            SimConfig {
                plant_step: PlantStep::Fixed(dt_s),
                ..config
            },
            cycle_time_s,
        );
        max_angle_difference(&run, &reference)
    });
    (errors, [errors[0] / errors[1], errors[1] / errors[2]])
}

/// Step halving on the default dynamic-control Adept cycle (0.84 s; the torque stays far from
/// the limit, so the servo never clips). The controller holds its command over whole plant
/// steps, switching it only at step boundaries, so between switches the plant is smooth and
/// both fourth-order schemes keep their order: RK4's error shrinks 17.4× and 17.7× per halving
/// (16× plus a little from the next order), RKN4's (the default) likewise. Semi-implicit Euler
/// gives 2×, a third-order scheme would give 8×; broken RK4 variants tried gave 3.8–4.8× (wrong
/// weights 1-3-1-1), 8.7–9.3× (last stage from a2), 14.6 then 11.6× (third stage placed at
/// θ̇0), 2.3–3.0× (torque held over the step); a controller sample firing a step late left the
/// error flat (1.0×). The error at 125 µs, 9e-11 rad, also bounds that of the default 100 µs
/// step, far below the tracking error of 0.55 mrad. The servo rules this error, and the two
/// schemes share their velocity stages, so it cannot tell them apart; their position stages are
/// tested on a free swing (`integrator.rs`).
#[test]
fn rk4_and_rkn4_converge_at_fourth_order_on_the_adept_cycle() {
    assert_eq!(SimConfig::default().integrator, Integrator::Rkn4);
    for integrator in [Integrator::Rkn4, Integrator::Rk4] {
        let config = SimConfig {
            integrator,
            ..SimConfig::default()
        };
        let (errors, ratios) = step_halving(config, 0.84);
        eprintln!("{integrator:?}: errors {errors:?} rad, ratios {ratios:.2?}");
        for r in ratios {
            assert!(
                (12.0..24.0).contains(&r),
                "{integrator:?} halving ratios {ratios:?} (errors {errors:?})"
            );
        }
        assert!(
            errors[2] < 1e-9,
            "{integrator:?} error at 125 µs: {:e} rad",
            errors[2]
        );
    }

    // Semi-implicit Euler: first order (1.99× per halving), 1.5e-4 rad off at 125 µs.
    let euler = SimConfig {
        integrator: Integrator::SemiImplicitEuler,
        ..SimConfig::default()
    };
    let (errors, ratios) = step_halving(euler, 0.84);
    eprintln!("semi-implicit Euler: errors {errors:?} rad, ratios {ratios:.2?}");
    for r in ratios {
        assert!(
            (1.6..2.5).contains(&r),
            "Euler halving ratios {ratios:?} (errors {errors:?})"
        );
    }
}

/// The fast cycle (0.49 s) with the torque limit on: the servo clips inside plant steps, a
/// kink both fourth-order schemes step over, so the observed order drops (RK4: ratios 8.6× and
/// 4.2×; RKN4 alike) but the error at 125 µs stays near 1e-7 rad. Catches a torque law evaluated
/// once per step instead of at every stage (4e-5 rad at 125 µs).
#[test]
fn fourth_order_schemes_stay_accurate_when_the_servo_clips() {
    assert!(SimConfig::default().saturation);
    for integrator in [Integrator::Rkn4, Integrator::Rk4] {
        let config = SimConfig {
            integrator,
            ..SimConfig::default()
        };
        let (errors, ratios) = step_halving(config, 0.49);
        eprintln!("{integrator:?} with clipping: errors {errors:?} rad, ratios {ratios:.2?}");
        assert!(
            errors[2] < 1e-6,
            "{integrator:?} error at 125 µs: {:e} rad",
            errors[2]
        );
        assert!(
            ratios.iter().all(|r| *r > 2.5),
            "{integrator:?} ratios {ratios:?}"
        );
    }
}
