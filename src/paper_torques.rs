//! The paper's Fig. 13: the motor torques of its four runs (Figs. 9–12), each computed by the
//! core from the scenario table, one run per frame so the window opens at once.

use h4_core::{Params, SimError, PAPER_SCENARIOS};

use crate::history::History;

/// Samples kept per run (s): fine enough for the torque's shape at any window size.
const SAMPLE_S: f64 = 0.002;

/// One paper run's torques, or why it could not run.
#[derive(Debug)]
pub struct PaperRun {
    /// "Fig. 9: PD control, Tc = 0.84 s".
    pub title: String,
    pub torques: Result<History, SimError>,
}

/// The runs computed so far, in the table's order.
#[derive(Debug, Default)]
pub struct PaperTorques {
    runs: Vec<PaperRun>,
}

impl PaperTorques {
    /// Computes the next run, if any is left.
    pub fn advance(&mut self) {
        let Some(scenario) = PAPER_SCENARIOS.get(self.runs.len()) else {
            return;
        };
        let torques = scenario.cycle().map_err(SimError::from).and_then(|cycle| {
            let mut history = History::new(SAMPLE_S, cycle.cycle_time_s() + 0.1);
            h4_core::run_cycle(Params::default(), scenario.config(), cycle, |r| {
                history.record(r);
            })
            .map(|_| history)
        });
        let mut title = format!("{}: {}", scenario.label(), scenario.title);
        if !scenario.title.contains("Tc") {
            title.push_str(&format!(", Tc = {} s", scenario.cycle_time_s));
        }
        self.runs.push(PaperRun { title, torques });
    }

    pub fn is_complete(&self) -> bool {
        self.runs.len() == PAPER_SCENARIOS.len()
    }

    pub fn runs(&self) -> &[PaperRun] {
        &self.runs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's claim behind Fig. 13: within ±5 N·m at 0.84 s, beyond the 14 N·m rating at
    /// 0.49 s.
    #[test]
    fn the_four_runs_show_the_papers_torque_claim() {
        let mut fig = PaperTorques::default();
        while !fig.is_complete() {
            fig.advance();
        }
        let peaks: Vec<f64> = fig
            .runs()
            .iter()
            .map(|run| {
                let Ok(h) = &run.torques else {
                    panic!("{} did not run: {:?}", run.title, run.torques);
                };
                h.torque_nm
                    .iter()
                    .flat_map(|s| s.since(0.0))
                    .map(|p| p.y.abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        assert!(peaks[..3].iter().all(|p| *p < 5.5), "{peaks:?}");
        assert!(peaks[3] > 14.0, "{peaks:?}");
    }
}
