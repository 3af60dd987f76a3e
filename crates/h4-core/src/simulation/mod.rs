//! Deterministic fixed-step simulation of plant, drivers and sampled controller.

mod batch;
mod config;
mod error;
mod integrator;
mod interpolation;
mod metrics;
mod min_cycle;
mod reach;
mod record;
mod simulator;

pub use batch::{
    run_cycle, run_cycle_outcome, run_cycle_outcome_cached, run_cycle_recorded, CycleOutcome,
    CycleRun, RunReport,
};
pub use config::{PlantStep, SimConfig};
pub use error::{HaltReason, SimError};
pub use integrator::{integrate_step, Integrator, PlantState, StepFailure};
pub use metrics::Metrics;
pub use min_cycle::{
    cycle_of, law_description, min_cycle_time, probe_cycle, Binding, MinCycle, MinCycleError,
    MinCycleSearch, Probe as CycleProbe, WINDOW_MS as MIN_CYCLE_WINDOW_MS,
};
pub use reach::ReachCache;
pub use record::StepRecord;
pub use simulator::Simulation;
