//! Runs the simulation for the UI: fixed plant steps advanced from wall-clock time at the chosen
//! playback speed, with a cap on the work done per frame, feeding plots, metrics and the trail.

use std::collections::VecDeque;

use glam::DVec3;
use h4_core::{
    Metrics, Params, PlatePose, PlateTrajectory, SimConfig, SimError, Simulation, StepRecord,
};

use crate::error::TargetError;
use crate::history::History;
use crate::settings::{Mode, Settings};

/// Longest wall-clock gap one frame may turn into simulation (a tab that wakes does not try to
/// catch up minutes at once).
const MAX_FRAME_DT_S: f64 = 0.25;
/// Wall-clock budget for stepping per frame; beyond it the simulation runs slower than asked.
const STEP_BUDGET_S: f64 = 0.025;
/// Simulated time kept for the plots and for export.
const HISTORY_AGE_S: f64 = 30.0;
const PLOT_SAMPLE_S: f64 = 0.002;
const EXPORT_SAMPLE_S: f64 = 0.001;
const EXPORT_MAX_RECORDS: usize = 30_000;
const TRAIL_SAMPLE_S: f64 = 0.005;
const TRAIL_LEN: usize = 400;
/// Simulated time advanced by the Step button.
pub const STEP_DURATION_S: f64 = 0.01;

/// Parameters and simulator configuration for the current settings. The plant step is chosen
/// by the core from the dynamics ([`h4_core::PlantStep::Auto`]): stiff gains run with a finer
/// step instead of diverging.
pub fn params_and_config(s: &Settings) -> (Params, SimConfig) {
    let mut params = Params::default();
    params.inertia.payload_kg = s.payload_kg;
    params.inertia.payload_inertia_kgm2 = s.payload_inertia_kgm2;
    let config = SimConfig {
        controller: s.controller,
        gains: s.gains,
        saturation: s.saturation,
        working_mode: s.working_mode,
        computation_delay: s.computation_delay,
        model_payload_kg: (!s.model_knows_payload).then_some(0.0),
        ..SimConfig::default()
    };
    (params, config)
}

/// Metrics of the cycle (or move) in progress and of the last complete one.
#[derive(Clone, Debug, Default)]
pub struct CycleMetrics {
    pub current: Metrics,
    pub last: Option<Metrics>,
    /// Complete cycles so far.
    pub completed: u64,
}

/// How the last frame went, for the status line.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameStats {
    /// Plant steps taken.
    pub steps: usize,
    /// Wall-clock time spent stepping (s).
    pub step_cost_s: f64,
    /// Simulated time advanced over requested (1 when keeping up).
    pub achieved_ratio: f64,
}

/// The live simulation and everything recorded from it.
#[derive(Debug)]
pub struct Runner {
    sim: Option<Simulation>,
    /// Why there is no simulation or why it stopped: shown to the user.
    pub error: Option<SimError>,
    pub playing: bool,
    pub history: History,
    pub previous: Option<History>,
    pub metrics: CycleMetrics,
    pub trail: VecDeque<DVec3>,
    records: Vec<StepRecord>,
    pub last_frame: FrameStats,
    /// Wall-clock cost per simulated second, smoothed (s/s).
    pub cost_per_sim_s: f64,
    /// When the current follow-target move began (simulated s).
    pub move_started_s: f64,
    last_trail_t_s: f64,
    last_export_t_s: f64,
    /// Simulated time owed to the next frame (less than one plant step).
    owed_s: f64,
    /// Simulated and requested (wall × speed) time over the current measuring window.
    window: (f64, f64),
    /// Simulated over requested time in the last complete window.
    speed_ratio: Option<f64>,
}

impl Default for Runner {
    fn default() -> Self {
        Self {
            sim: None,
            error: None,
            playing: false,
            history: History::new(PLOT_SAMPLE_S, HISTORY_AGE_S),
            previous: None,
            metrics: CycleMetrics::default(),
            trail: VecDeque::new(),
            records: Vec::new(),
            last_frame: FrameStats::default(),
            cost_per_sim_s: 0.0,
            move_started_s: 0.0,
            last_trail_t_s: f64::NEG_INFINITY,
            last_export_t_s: f64::NEG_INFINITY,
            owed_s: 0.0,
            window: (0.0, 0.0),
            speed_ratio: None,
        }
    }
}

impl Runner {
    /// Achieved over requested playback speed, measured while playing.
    pub fn speed_ratio(&self) -> Option<f64> {
        if self.playing {
            self.speed_ratio.filter(|r| r.is_finite())
        } else {
            None
        }
    }

    pub fn sim(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    pub fn time_s(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, Simulation::time_s)
    }

    /// Records kept for export (every millisecond of simulated time).
    pub fn records(&self) -> &[StepRecord] {
        &self.records
    }

    /// Starts a fresh run for the settings' mode. The previous run's plots become the overlay.
    /// `from` is where a follow-target run starts and holds (the robot's current pose); the
    /// caller then sends it to the target with [`Self::move_to`].
    pub fn rebuild(&mut self, s: &Settings, from: Option<PlatePose>) {
        self.archive_run();
        self.sim = None;
        self.error = None;
        if !s.mode.is_dynamic() {
            self.playing = false;
            return;
        }
        let (params, config) = params_and_config(s);
        let built = match s.mode {
            Mode::Adept => s
                .adept_cycle()
                .map_err(SimError::from)
                .and_then(|cycle| Simulation::new(params, config, PlateTrajectory::Adept(cycle))),
            _ => Self::holding(params, config, from.unwrap_or(s.target)),
        };
        match built {
            Ok(sim) => self.sim = Some(sim),
            Err(e) => self.error = Some(e),
        }
    }

    /// A simulation holding `pose`, or home when `pose` is out of reach (a link's target, say):
    /// the robot stays on screen, and the target panel says why the target cannot be held.
    fn holding(params: Params, config: SimConfig, pose: PlatePose) -> Result<Simulation, SimError> {
        let home = params.geometry.home;
        match Simulation::new(params.clone(), config, PlateTrajectory::Hold(pose)) {
            Err(SimError::TargetUnreachable(_) | SimError::Unreachable { .. }) => {
                Simulation::new(params, config, PlateTrajectory::Hold(home))
            }
            built => built,
        }
    }

    /// Moves the current plots to the overlay and clears everything recorded. A run that
    /// diverged is not kept: its huge values would set the overlay's scale and flatten the new
    /// run, and there is nothing in it to compare against; the older overlay stays.
    fn archive_run(&mut self) {
        let fresh = History::new(PLOT_SAMPLE_S, HISTORY_AGE_S);
        let old = core::mem::replace(&mut self.history, fresh);
        let diverged = self.error.is_some();
        if !old.is_empty() && !diverged {
            self.previous = Some(old);
        }
        self.metrics = CycleMetrics::default();
        self.trail.clear();
        self.records.clear();
        self.last_trail_t_s = f64::NEG_INFINITY;
        self.last_export_t_s = f64::NEG_INFINITY;
        self.owed_s = 0.0;
        self.move_started_s = 0.0;
    }

    /// Back to rest at the start of the run.
    pub fn reset(&mut self, s: &Settings) {
        let from = self.sim.as_ref().map(|sim| sim.trajectory().start());
        self.rebuild(s, from);
    }

    /// Sends the plate to `target` (follow-target mode). Returns the reason when it cannot.
    pub fn move_to(&mut self, target: PlatePose) -> Result<(), TargetError> {
        let Some(sim) = self.sim.as_mut() else {
            return Err(TargetError::NoSimulation);
        };
        sim.move_to(target)?;
        self.metrics.current = Metrics::default();
        self.move_started_s = sim.time_s();
        self.playing = true;
        Ok(())
    }

    /// Applies controller, gains, saturation and payload to the running simulation.
    pub fn apply_settings(&mut self, s: &Settings) {
        let Some(sim) = self.sim.as_mut() else {
            return;
        };
        let (params, config) = params_and_config(s);
        let result = sim.set_config(config).and_then(|()| sim.set_params(params));
        if let Err(e) = result {
            self.error = Some(e);
            self.playing = false;
        }
    }

    /// Advances by a frame's wall-clock time (when playing).
    pub fn frame(&mut self, wall_dt_s: f64, s: &Settings) {
        self.last_frame = FrameStats::default();
        if !self.playing {
            return;
        }
        let wall_dt_s = if wall_dt_s.is_finite() {
            wall_dt_s.max(0.0)
        } else {
            0.0
        };
        let want = wall_dt_s.min(MAX_FRAME_DT_S) * s.playback_speed + self.owed_s;
        let done = self.advance(want, s, Some(STEP_BUDGET_S));
        // Only carry over rounding, not a deficit from running out of budget.
        self.owed_s = (want - done).clamp(0.0, self.plant_dt_s());
        if want > 0.0 {
            self.last_frame.achieved_ratio = done / want;
        }
        // Measured against unclamped wall time, so slow frames count too; a long gap (a hidden
        // tab) is not a slowdown anyone watched, so it is left out.
        if wall_dt_s < 1.0 {
            self.window.0 += done;
            self.window.1 += wall_dt_s * s.playback_speed;
            if self.window.1 >= s.playback_speed {
                self.speed_ratio = Some(self.window.0 / self.window.1);
                self.window = (0.0, 0.0);
            }
        }
    }

    /// One Step button press.
    pub fn single_step(&mut self, s: &Settings) {
        self.playing = false;
        self.advance(STEP_DURATION_S, s, None);
    }

    fn plant_dt_s(&self) -> f64 {
        self.sim
            .as_ref()
            .map_or(SimConfig::MAX_AUTO_STEP_S, Simulation::plant_dt_s)
    }

    /// Steps up to `duration_s` of simulated time; returns how much was simulated.
    fn advance(&mut self, duration_s: f64, s: &Settings, budget_s: Option<f64>) -> f64 {
        let Some(sim) = self.sim.as_mut() else {
            return 0.0;
        };
        let start_wall = web_time::Instant::now();
        let dt = sim.plant_dt_s();
        let rated = sim.params().limits.rated_speed_rad_s;
        let t0 = sim.time_s();
        let end = t0 + duration_s;
        let cycle_s = match sim.trajectory() {
            PlateTrajectory::Adept(c) => Some(c.cycle_time_s()),
            _ => None,
        };
        let mut steps = 0_usize;
        let mut end_early = false;
        while sim.time_s() + 0.5 * dt < end {
            let cycle_before = cycle_s.map(|tc| (sim.trajectory_time_s() / tc + 1e-9).floor());
            match sim.step() {
                Ok(r) => {
                    let r = *r;
                    steps += 1;
                    self.metrics.current.add(&r, dt, rated);
                    // The step that ends a cycle closes its metrics; without looping, playback
                    // stops there, on the cycle's last sample.
                    if let (Some(tc), Some(before)) = (cycle_s, cycle_before) {
                        if (sim.trajectory_time_s() / tc + 1e-9).floor() > before {
                            self.metrics.completed += 1;
                            self.metrics.last = Some(core::mem::take(&mut self.metrics.current));
                            if !s.looping {
                                self.playing = false;
                                end_early = true;
                            }
                        }
                    }
                    self.history.record(&r);
                    if r.t_s >= self.last_trail_t_s + TRAIL_SAMPLE_S {
                        self.last_trail_t_s = r.t_s;
                        self.trail.push_back(r.pose.position);
                        while self.trail.len() > TRAIL_LEN {
                            self.trail.pop_front();
                        }
                    }
                    if r.t_s >= self.last_export_t_s + EXPORT_SAMPLE_S * 0.999 {
                        self.last_export_t_s = r.t_s;
                        self.records.push(r);
                        if self.records.len() > 2 * EXPORT_MAX_RECORDS {
                            let excess = self.records.len() - EXPORT_MAX_RECORDS;
                            self.records.drain(..excess);
                        }
                    }
                }
                Err(e) => {
                    self.error = Some(e);
                    self.playing = false;
                    break;
                }
            }
            if end_early {
                break;
            }
            if steps % 64 == 0 && budget_s.is_some_and(|b| start_wall.elapsed().as_secs_f64() > b) {
                break;
            }
        }
        let simulated = sim.time_s() - t0;
        let cost = start_wall.elapsed().as_secs_f64();
        if simulated > 0.0 {
            let per_s = cost / simulated;
            self.cost_per_sim_s = if self.cost_per_sim_s > 0.0 {
                0.9 * self.cost_per_sim_s + 0.1 * per_s
            } else {
                per_s
            };
        }
        self.last_frame.steps = steps;
        self.last_frame.step_cost_s = cost;
        simulated
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_motion_law_and_corners_shape_the_adept_run() {
        let peak_torque = |settings: &Settings| {
            let mut runner = Runner::default();
            runner.rebuild(settings, None);
            runner.playing = true;
            runner.advance(settings.cycle_time_s, settings, None);
            assert!(runner.error.is_none(), "{:?}", runner.error);
            let last = runner.metrics.last.as_ref().map(Metrics::worst_torque_nm);
            last.unwrap_or(f64::NAN)
        };
        let paper = Settings::default();
        let rounded = Settings {
            motion_law: crate::settings::LawChoice::Cycloidal,
            corner_overlap: 0.1,
            ..Settings::default()
        };
        let mut runner = Runner::default();
        runner.rebuild(&rounded, None);
        let Some(PlateTrajectory::Adept(cycle)) = runner.sim().map(Simulation::trajectory) else {
            panic!("an Adept run");
        };
        assert_eq!(cycle.law, h4_core::MotionLaw::Cycloidal);
        assert!((cycle.corner_overlap - 0.1).abs() < 1e-12);
        let (a, b) = (peak_torque(&paper), peak_torque(&rounded));
        assert!(
            a.is_finite() && b.is_finite() && (a - b).abs() > 0.05,
            "{a} vs {b} N·m"
        );
    }

    #[test]
    fn the_controller_timing_and_model_settings_reach_the_simulation() {
        let (_, paper) = params_and_config(&Settings::default());
        assert!(!paper.computation_delay);
        assert_eq!(
            paper.model_payload_kg, None,
            "the paper's model knows the payload"
        );
        let settings = Settings {
            computation_delay: true,
            model_knows_payload: false,
            payload_kg: 1.5,
            ..Settings::default()
        };
        let (params, config) = params_and_config(&settings);
        assert!(config.computation_delay);
        assert_eq!(config.model_payload_kg, Some(0.0));
        assert!(
            (params.inertia.payload_kg - 1.5).abs() < 1e-12,
            "the plate still carries it"
        );
    }

    /// An hour of simulated Adept cycling, as a classroom PC left playing: every buffer stays
    /// within its bound and the run neither halts nor drifts out of step with the cycle.
    #[test]
    fn an_hour_of_cycling_keeps_memory_bounded() {
        let settings = Settings::default();
        let mut runner = Runner::default();
        runner.rebuild(&settings, None);
        runner.playing = true;
        let mut peak = (0, 0, 0);
        for _ in 0..360 {
            let done = runner.advance(10.0, &settings, None);
            assert!((done - 10.0).abs() < 1e-6, "simulated {done} s of 10");
            peak.0 = peak.0.max(runner.history.len());
            peak.1 = peak.1.max(runner.records.len());
            peak.2 = peak.2.max(runner.trail.len());
        }
        assert!(runner.error.is_none(), "{:?}", runner.error);
        let t = runner.time_s();
        assert!((t - 3600.0).abs() < 1e-3, "t = {t}");
        // 30 s of plot history at 2 ms (trimmed in chunks: at most twice that), at most
        // 2 × 30 000 export records, 400 trail points.
        let history_max = 2 * (HISTORY_AGE_S / PLOT_SAMPLE_S).ceil() as usize + 1;
        assert!(peak.0 <= history_max, "history {} > {history_max}", peak.0);
        assert!(peak.1 <= 2 * EXPORT_MAX_RECORDS, "records {}", peak.1);
        assert!(peak.2 <= TRAIL_LEN, "trail {}", peak.2);
        // Every cycle of the hour counted: the loop stayed in step with Tc.
        let cycles = (3600.0 / settings.cycle_time_s).floor() as u64;
        assert!(
            runner.metrics.completed.abs_diff(cycles) <= 1,
            "{} cycles counted, {cycles} expected",
            runner.metrics.completed
        );
        let last = runner
            .metrics
            .last
            .as_ref()
            .map(Metrics::worst_joint_error_rad);
        assert!(
            last.is_some_and(|e| e < 1e-3),
            "last cycle's error {last:?}"
        );
    }
}
