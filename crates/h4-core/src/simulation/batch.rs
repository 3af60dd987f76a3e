//! A batch run of one Adept cycle, as in the paper's figures.

use super::{Metrics, SimConfig, SimError, Simulation, StepRecord};
use crate::params::Params;
use crate::trajectory::{AdeptCycle, PlateTrajectory};

/// Records and metrics of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// Every `record_every`-th step, plus the initial state.
    pub records: Vec<StepRecord>,
    /// Over every step of the run.
    pub metrics: Metrics,
}

/// Runs one Adept cycle from rest at its first point, no prior torque, and hands every record
/// (the initial rest state first, then each plant step) to `on_record`; memory does not grow
/// with the run's length. Metrics cover the whole cycle.
pub fn run_cycle(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    mut on_record: impl FnMut(&StepRecord),
) -> Result<Metrics, SimError> {
    cycle.validate()?;
    let mut sim = Simulation::new(params, config, PlateTrajectory::Adept(cycle))?;
    let rated = sim.params().limits.rated_speed_rad_s;
    let dt = sim.plant_dt_s();
    // Both validated: Tc ≤ AdeptCycle::MAX_CYCLE_TIME_S, dt in SimConfig::PLANT_STEP_RANGE_S.
    let steps = (cycle.cycle_time_s() / dt).round() as usize;
    on_record(sim.last_record());
    let mut metrics = Metrics::default();
    for _ in 0..steps {
        let r = sim.step()?;
        metrics.add(r, dt, rated);
        on_record(r);
    }
    Ok(metrics)
}

/// [`run_cycle`] keeping every `record_every`-th step (1 keeps all) in memory, plus the
/// initial state.
pub fn run_cycle_recorded(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    record_every: usize,
) -> Result<RunReport, SimError> {
    let every = record_every.max(1);
    let mut records = Vec::new();
    let mut k = 0usize;
    let metrics = run_cycle(params, config, cycle, |r| {
        if k % every == 0 {
            records.push(*r);
        }
        k += 1;
    })?;
    Ok(RunReport { records, metrics })
}
