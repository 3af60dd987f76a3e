//! `h4 min-cycle`: the shortest Adept cycle time within the torque limit and the rated speed.
//!
//! The search is the core's ([`h4_core::MinCycleSearch`]: coarse scan, bisection to 1 ms, a
//! window check around the answer); here each batch of cycle times it asks for runs on every
//! core, and the answer is printed.

use anyhow::bail;
use h4_core::{
    probe_cycle, AdeptCycle, ControllerKind, CycleProbe, Gains, Limits, MinCycleSearch, MotionLaw,
    Params, PlantStep, SimConfig, MIN_CYCLE_WINDOW_MS,
};
use rayon::prelude::*;
use serde::Serialize;

use super::run::config_with;
use crate::cli::{LawArg, MinCycleArgs, OnOff};
use crate::output::print_out;

/// What `min-cycle` prints as JSON.
#[derive(Debug, Serialize)]
pub struct MinCycle {
    pub cycle_time_s: f64,
    /// `torque` or `speed`: the limit the cycle 1 ms shorter breaks (the larger excess if both).
    pub binding: &'static str,
    /// At the answer.
    pub peak_torque_nm: f64,
    pub peak_speed_rad_s: f64,
    pub controller: &'static str,
    pub law: String,
    pub torque_limit_nm: f64,
    pub rated_speed_rad_s: f64,
    /// The cycle 1 ms shorter, which breaks a limit.
    pub shorter: CycleProbe,
    /// Whether every Tc within `window_ms` of the answer fell on its side of it at the first
    /// check (failing below, feasible above).
    pub monotone_near_answer: bool,
    pub window_ms: u32,
    /// Feasible cycle times below the answer, cut off from it by failing ones (s).
    pub isolated_feasible_below_s: Vec<f64>,
    /// Simulated cycles in all.
    pub runs: usize,
}

/// The problem: the runs' settings and the limits.
#[derive(Debug)]
pub struct Search {
    pub params: Params,
    pub config: SimConfig,
    pub law: MotionLaw,
    pub torque_limit_nm: f64,
    pub rated_speed_rad_s: f64,
}

impl Search {
    /// The paper's cycle with this law (its cycle time is the search's to set).
    fn template(&self) -> anyhow::Result<AdeptCycle> {
        let mut cycle = AdeptCycle::new(1.0)?;
        cycle.law = self.law;
        Ok(cycle)
    }

    pub fn run(&self) -> anyhow::Result<MinCycle> {
        let template = self.template()?;
        let mut search =
            MinCycleSearch::new(&template, self.torque_limit_nm, self.rated_speed_rad_s)?;
        let found = loop {
            if let Some(outcome) = search.outcome() {
                break outcome.map_err(Clone::clone)?.clone();
            }
            let probes = search
                .wanted()
                .par_iter()
                .map(|&ms| probe_cycle(&self.params, self.config, &template, ms))
                .collect::<Result<Vec<_>, _>>()?;
            search.give(&probes);
        };
        Ok(MinCycle {
            cycle_time_s: found.answer.cycle_time_s,
            binding: found.binding.name(),
            peak_torque_nm: found.answer.peak_torque_nm,
            peak_speed_rad_s: found.answer.peak_speed_rad_s,
            controller: self.config.controller.name(),
            law: h4_core::law_description(self.law),
            torque_limit_nm: self.torque_limit_nm,
            rated_speed_rad_s: self.rated_speed_rad_s,
            shorter: found.shorter,
            monotone_near_answer: found.monotone_near_answer,
            window_ms: MIN_CYCLE_WINDOW_MS,
            isolated_feasible_below_s: found.isolated_feasible_below_s,
            runs: found.runs,
        })
    }
}

/// The law from the options.
pub fn motion_law(law: LawArg, accel_fraction: Option<f64>) -> anyhow::Result<MotionLaw> {
    match (law, accel_fraction) {
        (LawArg::Quintic, None) => Ok(MotionLaw::Quintic),
        (LawArg::Cycloidal, None) => Ok(MotionLaw::Cycloidal),
        (LawArg::Trapezoidal, fraction) => {
            let accel_fraction = fraction.unwrap_or(1.0 / 3.0);
            if !MotionLaw::ACCEL_FRACTION_RANGE.contains(&accel_fraction) {
                bail!(
                    "--accel-fraction must be in [{}, {}], got {accel_fraction:?}",
                    MotionLaw::ACCEL_FRACTION_RANGE.start(),
                    MotionLaw::ACCEL_FRACTION_RANGE.end()
                );
            }
            Ok(MotionLaw::TrapezoidalVelocity { accel_fraction })
        }
        (_, Some(_)) => bail!("--accel-fraction goes with --law trapezoidal only"),
    }
}

/// The search `min-cycle` runs for these options.
pub fn search(params: Params, args: &MinCycleArgs) -> anyhow::Result<Search> {
    let law = motion_law(args.law, args.accel_fraction)?;
    let torque_limit_nm = args.torque_limit.unwrap_or(params.limits.max_torque_nm);
    let range = Limits::MAX_TORQUE_RANGE_NM;
    if !range.contains(&torque_limit_nm) {
        bail!(
            "--torque-limit must be in [{}, {}] N·m, got {torque_limit_nm:.3e}",
            range.start(),
            range.end()
        );
    }
    let config = config_with(args.controller, Gains::PAPER, OnOff::Off, PlantStep::Auto);
    config.validate(&params)?;
    Ok(Search {
        rated_speed_rad_s: params.limits.rated_speed_rad_s,
        params,
        config,
        law,
        torque_limit_nm,
    })
}

pub fn min_cycle(params: Params, args: &MinCycleArgs) -> anyhow::Result<()> {
    let found = search(params, args)?.run()?;
    if args.json {
        return print_out(&serde_json::to_string_pretty(&found)?);
    }
    let label = match found.controller {
        "pd" => ControllerKind::Pd.label(),
        "pd-ff" => ControllerKind::PdFeedForward.label(),
        _ => ControllerKind::Dynamic.label(),
    };
    print_out(&format!(
        "{label}, {} law: shortest cycle {:.3} s, bound by {}\n  at {:.3} s: peak torque {:.3} N·m (limit {}), peak speed {:.2} rad/s (rated {:.2})\n  at {:.3} s: peak torque {:.3} N·m, peak speed {:.2} rad/s{}\n  {} runs{}",
        found.law,
        found.cycle_time_s,
        found.binding,
        found.cycle_time_s,
        found.peak_torque_nm,
        found.torque_limit_nm,
        found.peak_speed_rad_s,
        found.rated_speed_rad_s,
        found.shorter.cycle_time_s,
        found.shorter.peak_torque_nm,
        found.shorter.peak_speed_rad_s,
        found.shorter.halted.as_ref().map(|h| format!(", halted: {h}")).unwrap_or_default(),
        found.runs,
        if found.monotone_near_answer {
            format!("; monotone within {} ms of the answer", found.window_ms)
        } else {
            format!("; not monotone within {} ms of the answer (see --json)", found.window_ms)
        }
    ))
}
