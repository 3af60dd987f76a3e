//! `h4 min-cycle`: the shortest Adept cycle time within the torque limit and the rated speed.
//!
//! Cycle times are whole milliseconds. A cycle time is feasible when its run (saturation off,
//! the paper's gains) ends without a halt, its peak |τ| is at most the torque limit and its peak
//! motor speed at most the rated speed. Both peaks fall as Tc grows (the feed-forward torque
//! goes as 1/Tm², the speed as 1/Tm) but not strictly: the 1 ms controller samples fall
//! differently on each Tc's segments, so the peaks ripple by a little. So:
//! 1. a coarse scan over the accepted range brackets the boundary above its last failing point;
//! 2. bisection to 1 ms inside that bracket;
//! 3. every Tc within [`WINDOW_MS`] of the answer is run: if one above the answer fails, the
//!    answer moves just above it (and the window is checked again); feasible Tc below the
//!    answer, cut off from it by a failing one, are reported as isolated, not taken.

use anyhow::bail;
use h4_core::{
    AdeptCycle, ControllerKind, ErrorChain, Gains, MotionLaw, Params, PlantStep, SimConfig,
};
use rayon::prelude::*;
use serde::Serialize;

use super::run::{config_with, simulate_outcome};
use crate::cli::{LawArg, MinCycleArgs, OnOff};
use crate::output::print_out;

/// Cycle times checked on each side of the answer (ms).
pub const WINDOW_MS: u32 = 10;
/// Points of the coarse scan, spaced geometrically over the accepted range.
const COARSE_POINTS: u32 = 24;
/// Window checks before giving up on finding a boundary with every Tc above it feasible.
const MAX_WINDOW_CHECKS: usize = 20;
/// Accepted share of a trapezoidal segment spent accelerating (the core clamps to this).
const ACCEL_FRACTION_RANGE: core::ops::RangeInclusive<f64> = 1e-3..=0.5;

/// One cycle time tried.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    pub cycle_time_s: f64,
    pub peak_torque_nm: f64,
    pub peak_speed_rad_s: f64,
    /// Why the run stopped early, if it did (then it is not feasible).
    pub halted: Option<String>,
    #[serde(skip)]
    ms: u32,
}

/// What `min-cycle` found.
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
    pub shorter: Probe,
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
    /// The cycle of `ms` milliseconds with this law.
    pub fn cycle(&self, ms: u32) -> anyhow::Result<AdeptCycle> {
        let mut cycle = AdeptCycle::new(f64::from(ms) * 1e-3)?;
        cycle.law = self.law;
        Ok(cycle)
    }

    /// Runs the cycle of `ms` milliseconds.
    pub fn probe(&self, ms: u32) -> anyhow::Result<Probe> {
        let cycle = self.cycle(ms)?;
        let (summary, halt) = simulate_outcome(self.params.clone(), self.config, cycle, |_| {})?;
        Ok(Probe {
            cycle_time_s: cycle.cycle_time_s(),
            peak_torque_nm: summary.metrics.worst_torque_nm(),
            peak_speed_rad_s: summary.metrics.peak_speed_rad_s,
            halted: halt.map(|e| match e.halt_reason() {
                Some(reason) => ErrorChain(reason).to_string(),
                None => ErrorChain(&e).to_string(),
            }),
            ms,
        })
    }

    pub fn feasible(&self, p: &Probe) -> bool {
        p.halted.is_none()
            && p.peak_torque_nm <= self.torque_limit_nm
            && p.peak_speed_rad_s <= self.rated_speed_rad_s
    }

    fn probe_all(&self, ms: &[u32]) -> anyhow::Result<Vec<Probe>> {
        ms.par_iter().map(|&t| self.probe(t)).collect()
    }

    /// The accepted cycle times in ms: above the two dwells, at most the core's maximum.
    fn range_ms(&self) -> anyhow::Result<(u32, u32)> {
        let dwell_s = self.cycle(1000)?.dwell_s;
        // Both small whole numbers of ms (0.04 s and 10 s for the paper's cycle).
        let lo = (2.0 * dwell_s * 1e3).floor() as u32 + 1;
        let hi = (AdeptCycle::MAX_CYCLE_TIME_S * 1e3).round() as u32;
        Ok((lo, hi))
    }

    pub fn run(&self) -> anyhow::Result<MinCycle> {
        let (lo, hi) = self.range_ms()?;
        let mut runs = 0usize;
        // 1. Coarse scan: geometric points from lo to hi.
        let ratio = f64::from(hi) / f64::from(lo);
        let mut grid: Vec<u32> = (0..COARSE_POINTS)
            .map(|i| {
                let x = f64::from(lo) * ratio.powf(f64::from(i) / f64::from(COARSE_POINTS - 1));
                (x.round() as u32).clamp(lo, hi)
            })
            .collect();
        grid.dedup();
        let coarse = self.probe_all(&grid)?;
        runs += coarse.len();
        let Some(last_bad) = coarse.iter().rposition(|p| !self.feasible(p)) else {
            bail!(
                "even the shortest accepted cycle ({} s) keeps peak torque {:.2} N·m ≤ {} N·m and peak speed {:.2} ≤ {:.2} rad/s: the limits do not bind",
                coarse[0].cycle_time_s,
                coarse[0].peak_torque_nm,
                self.torque_limit_nm,
                coarse[0].peak_speed_rad_s,
                self.rated_speed_rad_s
            );
        };
        let Some(first_good) = coarse.get(last_bad + 1) else {
            let p = &coarse[last_bad];
            bail!(
                "no cycle time up to {} s stays within the limits: at {} s the peak torque is {:.2} N·m (limit {}), the peak speed {:.2} rad/s (rated {:.2}){}",
                p.cycle_time_s,
                p.cycle_time_s,
                p.peak_torque_nm,
                self.torque_limit_nm,
                p.peak_speed_rad_s,
                self.rated_speed_rad_s,
                p.halted.as_ref().map(|h| format!(", and it halted: {h}")).unwrap_or_default()
            );
        };
        // 2. Bisection: `bad` fails, `good` holds.
        let (mut bad, mut good) = (coarse[last_bad].ms, first_good.ms);
        while good - bad > 1 {
            let mid = bad + (good - bad) / 2;
            let p = self.probe(mid)?;
            runs += 1;
            if self.feasible(&p) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        // 3. The window around the answer; a failure at or above it moves the answer above
        // that failure, and the new answer's window is checked again.
        let mut monotone = true;
        let mut checks = 0;
        let (window, fail_at) = loop {
            checks += 1;
            if checks > MAX_WINDOW_CHECKS {
                bail!(
                    "the limits are not monotone in the cycle time above {} s: no cycle time with every one within {WINDOW_MS} ms above it feasible was found",
                    f64::from(good) * 1e-3
                );
            }
            let from = good.saturating_sub(WINDOW_MS).max(lo);
            let to = (good + WINDOW_MS).min(hi);
            let ms: Vec<u32> = (from..=to).collect();
            let window = self.probe_all(&ms)?;
            runs += window.len();
            // The runs are deterministic, so `good − 1`, which failed before, fails again.
            let Some(fail_at) = window.iter().rposition(|p| !self.feasible(p)) else {
                bail!(
                    "the cycle of {} s failed the limits once and held them once",
                    f64::from(good - 1) * 1e-3
                );
            };
            let failing = window[fail_at].ms;
            if failing < good {
                break (window, fail_at);
            }
            monotone = false;
            if failing >= hi {
                bail!(
                    "the cycle of {} s breaks the limits",
                    window[fail_at].cycle_time_s
                );
            }
            good = failing + 1;
        };
        // Every probe above `fail_at` holds the limits, and `good` is in the window.
        let (Some(shorter), Some(answer)) = (window.get(fail_at), window.get(fail_at + 1)) else {
            bail!("no cycle time above the last failing one in the window");
        };
        let (shorter, answer) = (shorter.clone(), answer.clone());
        let isolated: Vec<f64> = window
            .iter()
            .take(fail_at)
            .filter(|p| self.feasible(p))
            .map(|p| p.cycle_time_s)
            .collect();
        if !isolated.is_empty() {
            monotone = false;
        }
        Ok(MinCycle {
            cycle_time_s: answer.cycle_time_s,
            binding: self.binding(&shorter, &answer),
            peak_torque_nm: answer.peak_torque_nm,
            peak_speed_rad_s: answer.peak_speed_rad_s,
            controller: self.config.controller.name(),
            law: law_name(self.law),
            torque_limit_nm: self.torque_limit_nm,
            rated_speed_rad_s: self.rated_speed_rad_s,
            shorter,
            monotone_near_answer: monotone,
            window_ms: WINDOW_MS,
            isolated_feasible_below_s: isolated,
            runs,
        })
    }

    /// The limit the failing cycle just below the answer breaks; the larger excess if both; if
    /// it halted instead, the limit the answer comes closest to.
    fn binding(&self, shorter: &Probe, answer: &Probe) -> &'static str {
        let p = if shorter.halted.is_none() {
            shorter
        } else {
            answer
        };
        let torque = p.peak_torque_nm / self.torque_limit_nm;
        let speed = p.peak_speed_rad_s / self.rated_speed_rad_s;
        if torque >= speed {
            "torque"
        } else {
            "speed"
        }
    }
}

fn law_name(law: MotionLaw) -> String {
    match law {
        MotionLaw::Quintic => "quintic".into(),
        MotionLaw::Cycloidal => "cycloidal".into(),
        MotionLaw::TrapezoidalVelocity { accel_fraction } => {
            format!("trapezoidal (accel fraction {accel_fraction})")
        }
    }
}

/// The law from the options.
pub fn motion_law(law: LawArg, accel_fraction: Option<f64>) -> anyhow::Result<MotionLaw> {
    match (law, accel_fraction) {
        (LawArg::Quintic, None) => Ok(MotionLaw::Quintic),
        (LawArg::Cycloidal, None) => Ok(MotionLaw::Cycloidal),
        (LawArg::Trapezoidal, fraction) => {
            let accel_fraction = fraction.unwrap_or(1.0 / 3.0);
            if !ACCEL_FRACTION_RANGE.contains(&accel_fraction) {
                bail!(
                    "--accel-fraction must be in [{}, {}], got {accel_fraction:?}",
                    ACCEL_FRACTION_RANGE.start(),
                    ACCEL_FRACTION_RANGE.end()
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
    if !(torque_limit_nm.is_finite() && torque_limit_nm > 0.0) {
        bail!("--torque-limit must be a positive number of N·m, got {torque_limit_nm:?}");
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
