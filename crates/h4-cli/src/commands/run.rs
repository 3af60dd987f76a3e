//! `h4 run`: one Adept cycle, CSV and JSON summary.

use std::io::Write;

use anyhow::Context;
use h4_core::{run_cycle, AdeptCycle, ControllerKind, Metrics, Params, SimConfig, StepRecord};
use serde::Serialize;

use super::print_out;
use crate::cli::{ControllerArg, OnOff, RunArgs};

/// The JSON summary of a run.
#[derive(Debug, Serialize)]
pub struct Summary {
    pub controller: &'static str,
    pub cycle_time_s: f64,
    pub saturation: bool,
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Wall time of the simulation itself.
    pub wall_s: f64,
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
pub fn config(params: &Params, args: &RunArgs) -> SimConfig {
    let mut gains = params.gains;
    gains.kp_per_s = args.kp.unwrap_or(gains.kp_per_s);
    gains.kd = args.kd.unwrap_or(gains.kd);
    gains.kv_nm_per_rad_s = args.kv.unwrap_or(gains.kv_nm_per_rad_s);
    gains.sample_period_s = args.sample_period.unwrap_or(gains.sample_period_s);
    SimConfig {
        controller: args.controller.into(),
        gains,
        saturation: args.saturation == OnOff::On,
        plant_dt_s: args.dt,
        ..SimConfig::default()
    }
}

/// Runs one cycle, timing the simulation alone.
pub fn simulate(
    params: Params,
    config: SimConfig,
    cycle_time_s: f64,
    record_every: usize,
) -> anyhow::Result<(Vec<StepRecord>, Summary)> {
    let cycle = AdeptCycle::new(cycle_time_s)?;
    let start = std::time::Instant::now();
    let report = run_cycle(params, config, cycle, record_every)?;
    let wall_s = start.elapsed().as_secs_f64();
    let summary = Summary {
        controller: config.controller.name(),
        cycle_time_s,
        saturation: config.saturation,
        metrics: report.metrics,
        wall_s,
    };
    Ok((report.records, summary))
}

pub fn run(params: Params, args: &RunArgs) -> anyhow::Result<()> {
    let config = config(&params, args);
    let (records, summary) = simulate(params, config, args.cycle_time, args.record_every)?;
    if let Some(path) = &args.csv {
        write_csv(path, &records)?;
    }
    let json = serde_json::to_string_pretty(&summary)?;
    match args.summary_json.as_deref() {
        Some("-") => print_out(&json),
        Some(path) => std::fs::write(path, json + "\n")
            .with_context(|| format!("cannot write summary to {path}"))?,
        None => print_out(&human_summary(&summary)),
    }
    Ok(())
}

pub fn write_csv(path: &std::path::Path, records: &[StepRecord]) -> anyhow::Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "{}", StepRecord::CSV_HEADER)?;
    for r in records {
        writeln!(out, "{}", r.csv_row())?;
    }
    out.flush()?;
    Ok(())
}

fn human_summary(s: &Summary) -> String {
    let m = &s.metrics;
    let mrad = m.max_joint_error_rad.map(|e| format!("{:.3}", e * 1e3));
    let rms = m.rms_joint_error_rad.map(|e| format!("{:.3}", e * 1e3));
    let tau = m.peak_torque_nm.map(|t| format!("{t:.2}"));
    format!(
        "{} at Tc = {} s (saturation {}):\n  max joint error [mrad]: {}\n  rms joint error [mrad]: {}\n  max plate error [mm]: x {:.3}, y {:.3}, z {:.3}\n  peak torque [N·m]: {}\n  saturated: {:.1} % of the time\n  peak speed: {:.2} rad/s\n  max closure error: {:.1e} m\n  simulated {:.3} s in {:.1} ms",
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
        s.wall_s * 1e3
    )
}
