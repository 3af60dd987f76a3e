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

/// A cycle that ran to its end or stopped part-way.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleOutcome {
    /// Over the steps that completed: the whole cycle, or up to the halt.
    pub metrics: Metrics,
    /// Why and when the run stopped early ([`SimError::Halted`]), if it did.
    pub halt: Option<SimError>,
}

/// Runs one Adept cycle from rest at its first point, no prior torque, and hands every record
/// (the initial rest state first, then each plant step) to `on_record`; memory does not grow
/// with the run's length. Metrics cover the whole cycle.
///
/// A run that halts (the closed loop went unstable, an arm hit its stop) is an error; see
/// [`run_cycle_outcome`] for the metrics up to the halt.
pub fn run_cycle(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    on_record: impl FnMut(&StepRecord),
) -> Result<Metrics, SimError> {
    let outcome = run_cycle_outcome(params, config, cycle, on_record)?;
    match outcome.halt {
        Some(halt) => Err(halt),
        None => Ok(outcome.metrics),
    }
}

/// [`run_cycle`], but a run that halts is not an error: the outcome carries the metrics over
/// the steps before the halt and the halt itself. Errors are only those that keep the run from
/// starting (parameters, configuration, an unreachable trajectory).
pub fn run_cycle_outcome(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    mut on_record: impl FnMut(&StepRecord),
) -> Result<CycleOutcome, SimError> {
    cycle.validate()?;
    let mut sim = Simulation::new(params, config, PlateTrajectory::Adept(cycle))?;
    let rated = sim.params().limits.rated_speed_rad_s;
    let dt = sim.plant_dt_s();
    // Both validated: Tc ≤ AdeptCycle::MAX_CYCLE_TIME_S, dt in SimConfig::PLANT_STEP_RANGE_S.
    let steps = (cycle.cycle_time_s() / dt).round() as usize;
    on_record(sim.last_record());
    let mut metrics = Metrics::default();
    for _ in 0..steps {
        match sim.step() {
            Ok(r) => {
                metrics.add(r, dt, rated);
                on_record(r);
            }
            // Every error of a running simulation is its halt (`Simulation::step`).
            Err(halt) => {
                return Ok(CycleOutcome {
                    metrics,
                    halt: Some(halt),
                })
            }
        }
    }
    Ok(CycleOutcome {
        metrics,
        halt: None,
    })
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
