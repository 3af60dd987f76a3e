//! A batch run of one Adept cycle, as in the paper's figures, at once or a slice at a time.

use super::{Metrics, ReachCache, SimConfig, SimError, Simulation, StepRecord};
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
    on_record: impl FnMut(&StepRecord),
) -> Result<CycleOutcome, SimError> {
    run_cycle_outcome_cached(params, config, cycle, &mut ReachCache::default(), on_record)
}

/// [`run_cycle_outcome`], the cycle's reachability check skipped when `cache` passed it for
/// the same robot geometry, limits and working mode (runs that differ in their gains).
pub fn run_cycle_outcome_cached(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    cache: &mut ReachCache,
    mut on_record: impl FnMut(&StepRecord),
) -> Result<CycleOutcome, SimError> {
    let mut run = CycleRun::new_cached(params, config, cycle, cache)?;
    on_record(run.simulation().last_record());
    loop {
        if let Some(outcome) = run.advance(usize::MAX, &mut on_record) {
            return Ok(outcome);
        }
    }
}

/// One Adept cycle run a slice at a time (a gain map in the app's frame, say): the same steps,
/// records and outcome as [`run_cycle_outcome`].
#[derive(Debug)]
pub struct CycleRun {
    sim: Simulation,
    metrics: Metrics,
    steps_left: usize,
    rated_speed_rad_s: f64,
}

impl CycleRun {
    /// A run from rest at the cycle's first point; refused as [`run_cycle_outcome`] refuses.
    pub fn new(params: Params, config: SimConfig, cycle: AdeptCycle) -> Result<Self, SimError> {
        Self::new_cached(params, config, cycle, &mut ReachCache::default())
    }

    /// [`Self::new`], the cycle's reachability check skipped when `cache` passed it for the
    /// same robot geometry, limits and working mode ([`Simulation::new_cached`]).
    pub fn new_cached(
        params: Params,
        config: SimConfig,
        cycle: AdeptCycle,
        cache: &mut ReachCache,
    ) -> Result<Self, SimError> {
        cycle.validate()?;
        let sim = Simulation::new_cached(params, config, PlateTrajectory::Adept(cycle), cache)?;
        // Both validated: Tc ≤ AdeptCycle::MAX_CYCLE_TIME_S, dt in SimConfig::PLANT_STEP_RANGE_S.
        let steps_left = (cycle.cycle_time_s() / sim.plant_dt_s()).round() as usize;
        Ok(Self {
            rated_speed_rad_s: sim.params().limits.rated_speed_rad_s,
            sim,
            metrics: Metrics::default(),
            steps_left,
        })
    }

    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// Plant steps still to run.
    pub fn steps_left(&self) -> usize {
        self.steps_left
    }

    /// Runs up to `max_steps` more plant steps, handing each record to `on_record`; the outcome
    /// once the cycle has ended or halted (then every later call returns it again).
    pub fn advance(
        &mut self,
        max_steps: usize,
        mut on_record: impl FnMut(&StepRecord),
    ) -> Option<CycleOutcome> {
        let dt = self.sim.plant_dt_s();
        for _ in 0..max_steps.min(self.steps_left) {
            match self.sim.step() {
                Ok(r) => {
                    self.metrics.add(r, dt, self.rated_speed_rad_s);
                    self.steps_left -= 1;
                    on_record(r);
                }
                // Every error of a running simulation is its halt (`Simulation::step`).
                Err(halt) => {
                    self.steps_left = 0;
                    return Some(CycleOutcome {
                        metrics: self.metrics,
                        halt: Some(halt),
                    });
                }
            }
        }
        (self.steps_left == 0).then(|| CycleOutcome {
            metrics: self.metrics,
            halt: self.sim.halted().cloned(),
        })
    }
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
