//! The shortest Adept cycle for the current controller, gains, law and payload (torque
//! saturation off, so the peak torque shows), searched by the core's [`MinCycleSearch`] and run
//! a slice of plant steps at a time within the frame, like the gain map.

use h4_core::{
    cycle_of, AdeptCycle, CycleProbe, CycleRun, MinCycle, MinCycleError, MinCycleSearch, Params,
    SimConfig,
};

use crate::settings::Settings;

/// Plant steps run between two looks at the clock.
const STEPS_PER_CHECK: usize = 32;

/// A search under way or ended.
#[derive(Debug)]
pub struct MinCycleJob {
    search: MinCycleSearch,
    params: Params,
    config: SimConfig,
    template: AdeptCycle,
    /// Results of the batch asked for, so far, and the cycle being run.
    done: Vec<CycleProbe>,
    running: Option<(u32, CycleRun)>,
    /// A cycle that could not be run (the search cannot go on).
    failure: Option<MinCycleError>,
    /// The limits the answer keeps (N·m, rad/s).
    pub torque_limit_nm: f64,
    pub rated_speed_rad_s: f64,
}

/// Where the job is, for the panel.
#[derive(Clone, Debug, PartialEq)]
pub enum JobStatus<'a> {
    Running { runs: usize },
    Found(&'a MinCycle),
    Failed(String),
}

impl MinCycleJob {
    /// A search for the scenario of `settings`, without torque saturation.
    pub fn new(settings: &Settings) -> Result<Self, String> {
        let words = |e: &dyn std::error::Error| crate::error::describe(e);
        let template = settings.adept_cycle().map_err(|e| words(&e))?;
        let (params, mut config) = crate::runner::params_and_config(settings);
        config.saturation = false;
        let (torque_limit_nm, rated_speed_rad_s) =
            (params.limits.max_torque_nm, params.limits.rated_speed_rad_s);
        let search = MinCycleSearch::new(&template, torque_limit_nm, rated_speed_rad_s)
            .map_err(|e| words(&e))?;
        Ok(Self {
            search,
            params,
            config,
            template,
            done: Vec::new(),
            running: None,
            failure: None,
            torque_limit_nm,
            rated_speed_rad_s,
        })
    }

    pub fn status(&self) -> JobStatus<'_> {
        if let Some(e) = &self.failure {
            return JobStatus::Failed(crate::error::describe(e));
        }
        match self.search.outcome() {
            Some(Ok(found)) => JobStatus::Found(found),
            Some(Err(e)) => JobStatus::Failed(crate::error::describe(e)),
            None => JobStatus::Running {
                runs: self.search.runs() + self.done.len(),
            },
        }
    }

    /// What the panel says: the answer and its binding limit, or progress, or why not.
    pub fn summary(&self) -> String {
        match self.status() {
            JobStatus::Running { runs } => format!("Searching: {runs} cycles run…"),
            JobStatus::Failed(why) => format!("No shortest cycle: {why}."),
            JobStatus::Found(found) => {
                let (a, s) = (&found.answer, &found.shorter);
                let limit = match found.binding {
                    h4_core::Binding::Torque => format!(
                        "the torque binds: {:.2} N·m at {:.3} s, over {} N·m at {:.3} s",
                        a.peak_torque_nm, a.cycle_time_s, self.torque_limit_nm, s.cycle_time_s
                    ),
                    h4_core::Binding::Speed => format!(
                        "the speed binds: {:.2} rad/s at {:.3} s, over the rated {:.2} rad/s at {:.3} s",
                        a.peak_speed_rad_s, a.cycle_time_s, self.rated_speed_rad_s, s.cycle_time_s
                    ),
                };
                format!(
                    "Shortest cycle {:.3} s: {limit}. Saturation off, these gains, law and payload; {} cycles run{}.",
                    a.cycle_time_s,
                    found.runs,
                    if found.monotone_near_answer {
                        ""
                    } else {
                        "; the limits ripple near the answer"
                    }
                )
            }
        }
    }

    /// The shortest cycle time found (s).
    pub fn answer_s(&self) -> Option<f64> {
        match self.status() {
            JobStatus::Found(found) => Some(found.answer.cycle_time_s),
            _ => None,
        }
    }

    pub fn is_complete(&self) -> bool {
        self.failure.is_some() || self.search.outcome().is_some()
    }

    /// Runs cycles until about `budget` of wall time has gone, and at least one slice (a cycle
    /// started or [`STEPS_PER_CHECK`] steps of one), so the search moves on whatever the budget.
    pub fn advance(&mut self, budget: web_time::Duration) {
        let start = web_time::Instant::now();
        while !self.is_complete() {
            if let Err(e) = self.advance_steps() {
                self.fail(e);
            }
            if start.elapsed() >= budget {
                break;
            }
        }
    }

    fn fail(&mut self, e: MinCycleError) {
        self.running = None;
        self.failure = Some(e);
    }

    fn advance_steps(&mut self) -> Result<(), MinCycleError> {
        let Some((ms, run)) = self.running.as_mut() else {
            let Some(&ms) = self.search.wanted().get(self.done.len()) else {
                let batch = core::mem::take(&mut self.done);
                self.search.give(&batch);
                return Ok(());
            };
            let cycle = cycle_of(&self.template, ms)?;
            let run = CycleRun::new(self.params.clone(), self.config, cycle)?;
            self.running = Some((ms, run));
            return Ok(());
        };
        if let Some(outcome) = run.advance(STEPS_PER_CHECK, |_| {}) {
            self.done
                .push(CycleProbe::of(*ms, &outcome.metrics, outcome.halt.as_ref()));
            self.running = None;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run a slice at a time, the search finds what the core finds running it at once (the
    /// CLI's test checks that answer against the limits).
    #[test]
    fn the_sliced_search_finds_the_cores_answer() {
        let settings = Settings::default();
        let mut job = MinCycleJob::new(&settings).unwrap();
        let mut frames = 0;
        while !job.is_complete() {
            job.advance(web_time::Duration::from_millis(4));
            frames += 1;
            assert!(frames < 100_000);
        }
        let (params, mut config) = crate::runner::params_and_config(&settings);
        config.saturation = false;
        let template = settings.adept_cycle().unwrap();
        let direct =
            h4_core::min_cycle_time(&params, config, &template, params.limits.max_torque_nm)
                .unwrap();
        assert_eq!(job.status(), JobStatus::Found(&direct));
        // The paper's setup: between 0.49 s (over 14 N·m) and 0.84 s, torque-bound.
        let t = direct.answer.cycle_time_s;
        assert!(t > 0.49 && t < 0.84, "{t}");
        assert_eq!(direct.binding, h4_core::Binding::Torque);
    }

    /// With no budget, a call runs one slice: the search is spread over as many frames as it
    /// has slices (each run of at least 0.49 s is several slices), however fast the machine.
    #[test]
    fn with_no_budget_a_call_runs_one_slice() {
        let mut job = MinCycleJob::new(&Settings::default()).unwrap();
        let mut calls = 0;
        while !job.is_complete() {
            job.advance(web_time::Duration::ZERO);
            calls += 1;
            assert!(calls < 1_000_000);
        }
        assert!(matches!(job.status(), JobStatus::Found(_)));
        let slices_per_run = 490 / STEPS_PER_CHECK;
        assert!(slices_per_run >= 2);
        let runs = job.search.runs();
        assert!(
            runs >= 5 && calls >= runs * slices_per_run,
            "{calls} calls, {runs} runs"
        );
    }
}
