//! How accurately the closed loop is time-stepped: the controller's sample instants, and the
//! order of convergence of the plant integrators when the step is halved.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{AdeptCycle, Params, PlateTrajectory, SimConfig, Simulation};

/// The default dynamic-control Adept run with plant step `dt_s`.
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
            plant_dt_s: dt_s,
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
