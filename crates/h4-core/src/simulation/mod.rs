//! Deterministic fixed-step simulation of plant, drivers and sampled controller.

mod batch;
mod integrator;
mod interpolation;
mod metrics;
mod record;
mod simulator;

pub use batch::{run_cycle, RunReport};
pub use integrator::{integrate_step, Integrator, PlantState, StepFailure};
pub use metrics::Metrics;
pub use record::StepRecord;
pub use simulator::{SimConfig, SimError, Simulation};
