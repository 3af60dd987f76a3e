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

/// Runs one Adept cycle from rest at its first point, no prior torque. Metrics cover the whole
/// cycle; `record_every` thins the kept records (1 keeps every plant step).
pub fn run_cycle(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    record_every: usize,
) -> Result<RunReport, SimError> {
    cycle.validate().map_err(|e| SimError::Diverged {
        t_s: 0.0,
        reason: e.to_string(),
    })?;
    let mut sim = Simulation::new(params, config, PlateTrajectory::Adept(cycle))?;
    let rated = sim.params().limits.rated_speed_rad_s;
    let dt = config.plant_dt_s;
    let steps = (cycle.cycle_time_s() / dt).round() as usize;
    let every = record_every.max(1);
    let mut records = Vec::with_capacity(steps / every + 2);
    records.push(*sim.last_record());
    let mut metrics = Metrics::default();
    for k in 1..=steps {
        let r = sim.step()?;
        metrics.add(r, dt, rated);
        if k % every == 0 {
            records.push(*r);
        }
    }
    Ok(RunReport { records, metrics })
}
