//! `h4 run`: one Adept cycle, CSV and JSON summary.

use std::path::Path;

use anyhow::{bail, Context};
use h4_core::{
    run_cycle_outcome_cached, run_cycle_recorded, AdeptCycle, ControllerKind, ErrorChain, Gains,
    Metrics, Params, PlantStep, ReachCache, SimConfig, SimError, StepRecord,
};
use serde::Serialize;

use crate::cli::{ControllerArg, OnOff, RunArgs};
use crate::output::{print_out, Sink};

/// The JSON summary of a run.
#[derive(Debug, Serialize)]
pub struct Summary {
    pub controller: &'static str,
    pub cycle_time_s: f64,
    /// The plate's turn during the transfer (degrees).
    pub rotation_deg: f64,
    pub saturation: bool,
    /// The plant's integrator, how its step was chosen (`auto` or `fixed` by --dt), and the
    /// step that ran (s).
    pub integrator: &'static str,
    pub plant_step: &'static str,
    pub plant_dt_s: f64,
    /// Commands one sample late (`--late`).
    pub computation_delay: bool,
    /// The payload the dynamic model assumed (kg), or null: the true one.
    pub model_payload_kg: Option<f64>,
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Wall time of the simulation itself.
    pub wall_s: f64,
    /// Why the run stopped before the end of the cycle, and when (s); null when it ran to the
    /// end. The metrics then cover the steps before the halt.
    pub halted: Option<String>,
    pub halted_at_s: Option<f64>,
}

impl From<ControllerArg> for ControllerKind {
    fn from(c: ControllerArg) -> Self {
        match c {
            ControllerArg::Pd => Self::Pd,
            ControllerArg::PdFf => Self::PdFeedForward,
            ControllerArg::Dynamic => Self::Dynamic,
        }
    }
}

/// Simulation settings from the arguments.
pub fn config(args: &RunArgs) -> SimConfig {
    let mut gains = Gains::PAPER;
    gains.kp_per_s = args.kp.unwrap_or(gains.kp_per_s);
    gains.kd = args.kd.unwrap_or(gains.kd);
    gains.kv_nm_per_rad_s = args.kv.unwrap_or(gains.kv_nm_per_rad_s);
    gains.sample_period_s = args.sample_period.unwrap_or(gains.sample_period_s);
    SimConfig {
        computation_delay: args.late,
        model_payload_kg: args.model_payload,
        ..config_with(
            args.controller,
            gains,
            args.saturation,
            args.dt.map_or(PlantStep::Auto, PlantStep::Fixed),
        )
    }
}

/// Simulation settings as `h4 run` builds them (shared with `sweep` and `min-cycle`, so their
/// runs are the same runs).
pub fn config_with(
    controller: ControllerArg,
    gains: Gains,
    saturation: OnOff,
    plant_step: PlantStep,
) -> SimConfig {
    SimConfig {
        controller: controller.into(),
        gains,
        saturation: saturation == OnOff::On,
        plant_step,
        ..SimConfig::default()
    }
}

impl Summary {
    fn new(
        config: &SimConfig,
        plant_dt_s: f64,
        cycle: &AdeptCycle,
        metrics: Metrics,
        wall_s: f64,
        halt: Option<&SimError>,
    ) -> Self {
        Self {
            controller: config.controller.name(),
            cycle_time_s: cycle.cycle_time_s(),
            rotation_deg: cycle.rotation_rad().to_degrees(),
            saturation: config.saturation,
            integrator: config.integrator.name(),
            plant_step: match config.plant_step {
                PlantStep::Auto => "auto",
                PlantStep::Fixed(_) => "fixed",
            },
            plant_dt_s,
            computation_delay: config.computation_delay,
            model_payload_kg: config.model_payload_kg,
            metrics,
            wall_s,
            halted: halt.map(|e| match e.halt_reason() {
                Some(reason) => ErrorChain(reason).to_string(),
                None => ErrorChain(e).to_string(),
            }),
            halted_at_s: halt.and_then(|e| match e {
                SimError::Halted { t_s, .. } => Some(*t_s),
                _ => None,
            }),
        }
    }
}

/// Runs one cycle keeping every `record_every`-th record, timing the simulation alone.
pub fn simulate(
    params: Params,
    config: SimConfig,
    cycle_time_s: f64,
    record_every: usize,
) -> anyhow::Result<(Vec<StepRecord>, Summary)> {
    let cycle = AdeptCycle::new(cycle_time_s)?;
    let plant_dt_s = config.plant_dt_s(&params);
    let start = std::time::Instant::now();
    let report = run_cycle_recorded(params, config, cycle, record_every)?;
    let wall_s = start.elapsed().as_secs_f64();
    let summary = Summary::new(&config, plant_dt_s, &cycle, report.metrics, wall_s, None);
    Ok((report.records, summary))
}

/// Runs one cycle, handing every record to `on_record`, timing the simulation alone. A halt is
/// not an error here: the summary then covers the steps before it, and the halt comes with it.
pub fn simulate_outcome(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    on_record: impl FnMut(&StepRecord),
) -> anyhow::Result<(Summary, Option<SimError>)> {
    simulate_outcome_cached(params, config, cycle, &mut ReachCache::default(), on_record)
}

/// [`simulate_outcome`], the cycle's reachability check skipped when `cache` passed it (a
/// sweep's rows differ only in their gains).
pub fn simulate_outcome_cached(
    params: Params,
    config: SimConfig,
    cycle: AdeptCycle,
    cache: &mut ReachCache,
    on_record: impl FnMut(&StepRecord),
) -> anyhow::Result<(Summary, Option<SimError>)> {
    let plant_dt_s = config.plant_dt_s(&params);
    let start = std::time::Instant::now();
    let outcome = run_cycle_outcome_cached(params, config, cycle, cache, on_record)?;
    let wall_s = start.elapsed().as_secs_f64();
    let summary = Summary::new(
        &config,
        plant_dt_s,
        &cycle,
        outcome.metrics,
        wall_s,
        outcome.halt.as_ref(),
    );
    Ok((summary, outcome.halt))
}

/// Runs one cycle and streams every `record_every`-th record as CSV into `csv` (if any), so
/// memory does not grow with the run. A halt comes with the summary of the steps before it.
fn simulate_streaming(
    params: Params,
    config: SimConfig,
    args: &RunArgs,
    mut csv: Option<&mut Sink>,
) -> anyhow::Result<(Summary, Option<SimError>)> {
    let cycle = AdeptCycle::with_rotation(args.cycle_time, args.rotation_deg.to_radians())?;
    let every = args.record_every.get();
    if let Some(out) = csv.as_deref_mut() {
        out.line(StepRecord::CSV_HEADER)?;
    }
    let mut write_error = None;
    let mut k = 0usize;
    let (summary, halt) = simulate_outcome(params, config, cycle, |r| {
        if let (Some(out), None, true) = (csv.as_deref_mut(), &write_error, k % every == 0) {
            write_error = out.line(&r.csv_row()).err();
        }
        k += 1;
    })?;
    if let Some(e) = write_error {
        return Err(e).context("cannot write the CSV");
    }
    Ok((summary, halt))
}

pub fn run(params: Params, args: &RunArgs) -> anyhow::Result<()> {
    let csv_to_stdout = args.csv.as_deref() == Some(Path::new("-"));
    let json_to_stdout = args.summary_json.as_deref() == Some("-");
    if csv_to_stdout && json_to_stdout {
        bail!("--csv - and --summary-json - cannot both write to stdout");
    }
    let config = config(args);
    let mut csv = args.csv.as_deref().map(Sink::open).transpose()?;
    let (summary, halt) = simulate_streaming(params, config, args, csv.as_mut())?;
    if let Some(out) = csv {
        out.finish().context("cannot write the CSV")?;
    }
    let json = serde_json::to_string_pretty(&summary)?;
    match args.summary_json.as_deref() {
        Some("-") => print_out(&json)?,
        Some(path) => std::fs::write(path, json + "\n")
            .with_context(|| format!("cannot write summary to {path}"))?,
        // The CSV owns stdout: the human summary goes to stderr.
        None if csv_to_stdout => eprint_summary(&human_summary(&summary)),
        None => print_out(&human_summary(&summary))?,
    }
    // The CSV and the summary cover the steps before a halt; the halt is still the outcome.
    halt.map_or(Ok(()), |h| Err(h.into()))
}

/// Writes the paper command's CSV files.
pub fn write_csv(path: &Path, records: &[StepRecord]) -> anyhow::Result<()> {
    let mut out = Sink::open(path)?;
    out.line(StepRecord::CSV_HEADER)?;
    for r in records {
        out.line(&r.csv_row())?;
    }
    out.finish()
        .with_context(|| format!("cannot write {}", path.display()))
}

#[allow(clippy::print_stderr)]
fn eprint_summary(text: &str) {
    eprintln!("{text}");
}

fn human_summary(s: &Summary) -> String {
    let m = &s.metrics;
    let mrad = m.max_joint_error_rad.map(|e| format!("{:.3}", e * 1e3));
    let rms = m.rms_joint_error_rad.map(|e| format!("{:.3}", e * 1e3));
    let tau = m.peak_torque_nm.map(|t| format!("{t:.2}"));
    let halted = match (&s.halted, s.halted_at_s) {
        (Some(reason), Some(t_s)) => format!("\n  halted at t = {t_s:.4} s: {reason}"),
        (Some(reason), None) => format!("\n  halted: {reason}"),
        _ => String::new(),
    };
    format!(
        "{} at Tc = {} s (saturation {}):\n  max joint error [mrad]: {}\n  rms joint error [mrad]: {}\n  max plate error [mm]: x {:.3}, y {:.3}, z {:.3}\n  peak torque [N·m]: {}\n  saturated: {:.1} % of the time\n  peak speed: {:.2} rad/s\n  max closure error: {:.1e} m\n  simulated {:.3} s in {:.1} ms{}",
        s.controller,
        s.cycle_time_s,
        if s.saturation { "on" } else { "off" },
        mrad.join(", "),
        rms.join(", "),
        m.max_plate_error_m[0] * 1e3,
        m.max_plate_error_m[1] * 1e3,
        m.max_plate_error_m[2] * 1e3,
        tau.join(", "),
        m.saturated_fraction * 100.0,
        m.peak_speed_rad_s,
        m.max_closure_error_m,
        m.simulated_s,
        s.wall_s * 1e3,
        halted
    )
}
