//! The shortest Adept cycle time within the torque limit and the rated speed, as a search that
//! asks for runs and is given their results: the CLI runs each batch on every core, the app one
//! run at a time within its frames.
//!
//! Cycle times are whole milliseconds. A cycle time is feasible when its run ends without a
//! halt, its peak |τ| is at most the torque limit and its peak motor speed at most the rated
//! speed. Both peaks fall as Tc grows (the feed-forward torque goes as 1/Tm², the speed as
//! 1/Tm) but not strictly: the controller samples fall differently on each Tc's segments, so
//! the peaks ripple by a little. So:
//! 1. a coarse scan over the accepted range brackets the boundary above its last failing point;
//! 2. bisection to 1 ms inside that bracket;
//! 3. every Tc within [`WINDOW_MS`] of the answer is run: if one above the answer fails, the
//!    answer moves just above it (and the window is checked again); feasible Tc below the
//!    answer, cut off from it by a failing one, are reported as isolated, not taken.

use super::{run_cycle_outcome, Metrics, SimConfig, SimError};
use crate::params::Params;
use crate::trajectory::{AdeptCycle, MotionLaw};

/// Cycle times checked on each side of the answer (ms).
pub const WINDOW_MS: u32 = 10;
/// Points of the coarse scan, spaced geometrically over the accepted range.
const COARSE_POINTS: u32 = 24;
/// Window checks before giving up on finding a boundary with every Tc above it feasible.
const MAX_WINDOW_CHECKS: usize = 20;

/// One cycle time tried.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Probe {
    pub cycle_time_s: f64,
    pub peak_torque_nm: f64,
    pub peak_speed_rad_s: f64,
    /// Why the run stopped early, if it did (then it is not feasible).
    pub halted: Option<String>,
    #[cfg_attr(feature = "serde", serde(skip))]
    pub ms: u32,
}

impl Probe {
    /// The probe of the cycle of `ms` milliseconds from its run's metrics and halt.
    pub fn of(ms: u32, metrics: &Metrics, halt: Option<&SimError>) -> Self {
        Self {
            cycle_time_s: f64::from(ms) * 1e-3,
            peak_torque_nm: metrics.worst_torque_nm(),
            peak_speed_rad_s: metrics.peak_speed_rad_s,
            halted: halt.map(|e| match e.halt_reason() {
                Some(reason) => crate::ErrorChain(reason).to_string(),
                None => crate::ErrorChain(e).to_string(),
            }),
            ms,
        }
    }
}

/// The limit that sets the shortest cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    Torque,
    Speed,
}

impl Binding {
    /// `torque` or `speed`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Torque => "torque",
            Self::Speed => "speed",
        }
    }
}

/// What the search found.
#[derive(Clone, Debug, PartialEq)]
pub struct MinCycle {
    /// The run at the answer.
    pub answer: Probe,
    /// The limit the cycle 1 ms shorter breaks (the larger excess if both).
    pub binding: Binding,
    /// The cycle 1 ms shorter, which breaks a limit.
    pub shorter: Probe,
    /// Whether every Tc within [`WINDOW_MS`] of the answer fell on its side of it at the first
    /// check (failing below, feasible above).
    pub monotone_near_answer: bool,
    /// Feasible cycle times below the answer, cut off from it by failing ones (s).
    pub isolated_feasible_below_s: Vec<f64>,
    /// Cycles run in all.
    pub runs: usize,
}

/// Why there is no shortest cycle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MinCycleError {
    #[error("the torque limit must be a positive number of N·m, got {0:?}")]
    BadTorqueLimit(f64),
    #[error("even the shortest accepted cycle ({cycle_time_s} s) keeps peak torque {peak_torque_nm:.2} N·m ≤ {torque_limit_nm} N·m and peak speed {peak_speed_rad_s:.2} ≤ {rated_speed_rad_s:.2} rad/s: the limits do not bind")]
    LimitsDoNotBind {
        cycle_time_s: f64,
        peak_torque_nm: f64,
        torque_limit_nm: f64,
        peak_speed_rad_s: f64,
        rated_speed_rad_s: f64,
    },
    #[error("no cycle time up to {cycle_time_s} s stays within the limits: at {cycle_time_s} s the peak torque is {peak_torque_nm:.2} N·m (limit {torque_limit_nm}), the peak speed {peak_speed_rad_s:.2} rad/s (rated {rated_speed_rad_s:.2}){halted}")]
    NoneFeasible {
        cycle_time_s: f64,
        peak_torque_nm: f64,
        torque_limit_nm: f64,
        peak_speed_rad_s: f64,
        rated_speed_rad_s: f64,
        /// ", and it halted: why", or empty.
        halted: String,
    },
    #[error("the limits are not monotone in the cycle time above {0} s: no cycle time with every one within {WINDOW_MS} ms above it feasible was found")]
    NotMonotone(f64),
    #[error("the cycle of {0} s failed the limits once and held them once")]
    Inconsistent(f64),
    #[error("the cycle of {0} s breaks the limits")]
    LongestFails(f64),
    #[error("the runs given do not match the cycle times asked for")]
    WrongProbes,
    #[error("a cycle could not be run")]
    Run(#[from] SimError),
}

/// Where the search is.
#[derive(Clone, Debug, PartialEq)]
enum Phase {
    Coarse,
    Bisect { bad: u32, good: u32 },
    Window { good: u32 },
    Done(MinCycle),
    Failed(MinCycleError),
}

/// The search: the limits, the accepted range, the phase, and the runs wanted next.
#[derive(Clone, Debug, PartialEq)]
pub struct MinCycleSearch {
    torque_limit_nm: f64,
    rated_speed_rad_s: f64,
    /// Accepted cycle times (ms).
    lo: u32,
    hi: u32,
    phase: Phase,
    wanted: Vec<u32>,
    runs: usize,
    monotone: bool,
    window_checks: usize,
}

impl MinCycleSearch {
    /// A search for cycles like `template` (its law and dwell; its cycle time is ignored)
    /// within these limits.
    pub fn new(
        template: &AdeptCycle,
        torque_limit_nm: f64,
        rated_speed_rad_s: f64,
    ) -> Result<Self, MinCycleError> {
        if !(torque_limit_nm.is_finite() && torque_limit_nm > 0.0) {
            return Err(MinCycleError::BadTorqueLimit(torque_limit_nm));
        }
        // Both small whole numbers of ms (0.04 s and 10 s for the paper's cycle).
        let lo = (2.0 * template.dwell_s * 1e3).floor().clamp(0.0, 1e6) as u32 + 1;
        let hi = (AdeptCycle::MAX_CYCLE_TIME_S * 1e3).round() as u32;
        let ratio = f64::from(hi) / f64::from(lo);
        let mut coarse: Vec<u32> = (0..COARSE_POINTS)
            .map(|i| {
                let x = f64::from(lo) * ratio.powf(f64::from(i) / f64::from(COARSE_POINTS - 1));
                (x.round() as u32).clamp(lo, hi)
            })
            .collect();
        coarse.dedup();
        Ok(Self {
            torque_limit_nm,
            rated_speed_rad_s,
            lo,
            hi,
            phase: Phase::Coarse,
            wanted: coarse,
            runs: 0,
            monotone: true,
            window_checks: 0,
        })
    }

    /// The cycle times (ms) to run next, in order; they may run in parallel. Empty when the
    /// search has ended.
    pub fn wanted(&self) -> &[u32] {
        &self.wanted
    }

    /// The answer or why there is none, once the search has ended.
    pub fn outcome(&self) -> Option<Result<&MinCycle, &MinCycleError>> {
        match &self.phase {
            Phase::Done(found) => Some(Ok(found)),
            Phase::Failed(e) => Some(Err(e)),
            _ => None,
        }
    }

    /// Cycles run so far.
    pub fn runs(&self) -> usize {
        self.runs
    }

    pub fn feasible(&self, p: &Probe) -> bool {
        p.halted.is_none()
            && p.peak_torque_nm <= self.torque_limit_nm
            && p.peak_speed_rad_s <= self.rated_speed_rad_s
    }

    /// Gives the runs of [`Self::wanted`], in its order; the search moves on.
    pub fn give(&mut self, probes: &[Probe]) {
        let matches = probes.len() == self.wanted.len()
            && probes.iter().zip(&self.wanted).all(|(p, ms)| p.ms == *ms);
        if !matches {
            return self.fail(MinCycleError::WrongProbes);
        }
        self.runs += probes.len();
        self.wanted.clear();
        match self.phase.clone() {
            Phase::Coarse => self.after_coarse(probes),
            Phase::Bisect { bad, good } => self.after_bisect(bad, good, &probes[0]),
            Phase::Window { good } => self.after_window(good, probes),
            Phase::Done(_) | Phase::Failed(_) => {}
        }
    }

    fn fail(&mut self, e: MinCycleError) {
        self.wanted.clear();
        self.phase = Phase::Failed(e);
    }

    fn after_coarse(&mut self, coarse: &[Probe]) {
        let Some(last_bad) = coarse.iter().rposition(|p| !self.feasible(p)) else {
            let p = &coarse[0];
            return self.fail(MinCycleError::LimitsDoNotBind {
                cycle_time_s: p.cycle_time_s,
                peak_torque_nm: p.peak_torque_nm,
                torque_limit_nm: self.torque_limit_nm,
                peak_speed_rad_s: p.peak_speed_rad_s,
                rated_speed_rad_s: self.rated_speed_rad_s,
            });
        };
        let Some(first_good) = coarse.get(last_bad + 1) else {
            let p = &coarse[last_bad];
            return self.fail(MinCycleError::NoneFeasible {
                cycle_time_s: p.cycle_time_s,
                peak_torque_nm: p.peak_torque_nm,
                torque_limit_nm: self.torque_limit_nm,
                peak_speed_rad_s: p.peak_speed_rad_s,
                rated_speed_rad_s: self.rated_speed_rad_s,
                halted: p
                    .halted
                    .as_ref()
                    .map(|h| format!(", and it halted: {h}"))
                    .unwrap_or_default(),
            });
        };
        self.bisect(coarse[last_bad].ms, first_good.ms);
    }

    /// Bisection between a failing `bad` and a feasible `good`; the window once they touch.
    fn bisect(&mut self, bad: u32, good: u32) {
        if good - bad > 1 {
            self.phase = Phase::Bisect { bad, good };
            self.wanted = vec![bad + (good - bad) / 2];
        } else {
            self.window(good);
        }
    }

    fn after_bisect(&mut self, bad: u32, good: u32, p: &Probe) {
        if self.feasible(p) {
            self.bisect(bad, p.ms);
        } else {
            self.bisect(p.ms, good);
        }
    }

    /// Asks for every Tc within [`WINDOW_MS`] of `good`.
    fn window(&mut self, good: u32) {
        self.window_checks += 1;
        if self.window_checks > MAX_WINDOW_CHECKS {
            return self.fail(MinCycleError::NotMonotone(f64::from(good) * 1e-3));
        }
        let from = good.saturating_sub(WINDOW_MS).max(self.lo);
        let to = (good + WINDOW_MS).min(self.hi);
        self.phase = Phase::Window { good };
        self.wanted = (from..=to).collect();
    }

    /// A failure at or above the answer moves it above that failure (and the new answer's
    /// window is checked again); else the answer stands.
    fn after_window(&mut self, good: u32, window: &[Probe]) {
        // The runs are deterministic, so `good − 1`, which failed before, fails again.
        let Some(fail_at) = window.iter().rposition(|p| !self.feasible(p)) else {
            return self.fail(MinCycleError::Inconsistent(f64::from(good - 1) * 1e-3));
        };
        let failing = window[fail_at].ms;
        if failing >= good {
            self.monotone = false;
            if failing >= self.hi {
                return self.fail(MinCycleError::LongestFails(window[fail_at].cycle_time_s));
            }
            return self.window(failing + 1);
        }
        // Every probe above `fail_at` holds the limits, and `good` is in the window.
        let (Some(shorter), Some(answer)) = (window.get(fail_at), window.get(fail_at + 1)) else {
            return self.fail(MinCycleError::Inconsistent(f64::from(good) * 1e-3));
        };
        let isolated: Vec<f64> = window
            .iter()
            .take(fail_at)
            .filter(|p| self.feasible(p))
            .map(|p| p.cycle_time_s)
            .collect();
        let monotone = self.monotone && isolated.is_empty();
        self.phase = Phase::Done(MinCycle {
            binding: self.binding(shorter, answer),
            answer: answer.clone(),
            shorter: shorter.clone(),
            monotone_near_answer: monotone,
            isolated_feasible_below_s: isolated,
            runs: self.runs,
        });
    }

    /// The limit the failing cycle just below the answer breaks; the larger excess if both; if
    /// it halted instead, the limit the answer comes closest to.
    fn binding(&self, shorter: &Probe, answer: &Probe) -> Binding {
        let p = if shorter.halted.is_none() {
            shorter
        } else {
            answer
        };
        let torque = p.peak_torque_nm / self.torque_limit_nm;
        let speed = p.peak_speed_rad_s / self.rated_speed_rad_s;
        if torque >= speed {
            Binding::Torque
        } else {
            Binding::Speed
        }
    }
}

/// Runs the cycle of `ms` milliseconds shaped like `template` (path, law, dwell, corners).
pub fn probe_cycle(
    params: &Params,
    config: SimConfig,
    template: &AdeptCycle,
    ms: u32,
) -> Result<Probe, SimError> {
    let cycle = cycle_of(template, ms)?;
    let outcome = run_cycle_outcome(params.clone(), config, cycle, |_| {})?;
    Ok(Probe::of(ms, &outcome.metrics, outcome.halt.as_ref()))
}

/// `template` with a cycle time of `ms` milliseconds.
pub fn cycle_of(template: &AdeptCycle, ms: u32) -> Result<AdeptCycle, SimError> {
    let mut cycle = *template;
    cycle.set_cycle_time(f64::from(ms) * 1e-3)?;
    cycle.validate()?;
    Ok(cycle)
}

/// Runs the whole search one cycle after another.
pub fn min_cycle_time(
    params: &Params,
    config: SimConfig,
    template: &AdeptCycle,
    torque_limit_nm: f64,
) -> Result<MinCycle, MinCycleError> {
    let mut search =
        MinCycleSearch::new(template, torque_limit_nm, params.limits.rated_speed_rad_s)?;
    loop {
        if let Some(outcome) = search.outcome() {
            return outcome.cloned().map_err(Clone::clone);
        }
        let probes = search
            .wanted()
            .iter()
            .map(|&ms| probe_cycle(params, config, template, ms))
            .collect::<Result<Vec<_>, _>>()?;
        search.give(&probes);
    }
}

/// The law's name as `min-cycle` reports it.
pub fn law_description(law: MotionLaw) -> String {
    match law {
        MotionLaw::Quintic => "quintic".into(),
        MotionLaw::Cycloidal => "cycloidal".into(),
        MotionLaw::TrapezoidalVelocity { accel_fraction } => {
            format!("trapezoidal (accel fraction {accel_fraction})")
        }
    }
}
