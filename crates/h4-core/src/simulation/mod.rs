//! Deterministic fixed-step simulation of plant, drivers and sampled controller.

mod batch;
mod config;
mod error;
mod integrator;
mod interpolation;
mod metrics;
mod record;
mod simulator;

pub use batch::{
    run_cycle, run_cycle_outcome, run_cycle_recorded, CycleOutcome, CycleRun, RunReport,
};
pub use config::{PlantStep, SimConfig};
pub use error::{HaltReason, SimError};
pub use integrator::{integrate_step, Integrator, PlantState, StepFailure};
pub use metrics::Metrics;
pub use record::StepRecord;
pub use simulator::Simulation;
