//! One-click scenarios: the paper's four simulation runs (Figs. 9–12), from the core's table.

use h4_core::{Gains, PaperScenario, PAPER_SCENARIOS};

use crate::settings::{Mode, Settings};

/// One of [`PAPER_SCENARIOS`], by its index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset(usize);

impl Preset {
    pub const ALL: [Self; PAPER_SCENARIOS.len()] = [Self(0), Self(1), Self(2), Self(3)];

    pub fn scenario(self) -> &'static PaperScenario {
        &PAPER_SCENARIOS[self.0 % PAPER_SCENARIOS.len()]
    }

    /// "Fig. 9".
    pub fn label(self) -> String {
        self.scenario().label()
    }

    /// "PD control, Tc = 0.84 s, paper gains, …" (Tc once: Fig. 12's title already names it).
    pub fn description(self) -> String {
        let s = self.scenario();
        let cycle = format!("Tc = {} s", s.cycle_time_s);
        let run = if s.title.contains(&cycle) {
            s.title.to_owned()
        } else {
            format!("{}, {cycle}", s.title)
        };
        format!("{run}, paper gains, no payload, no torque limit (as in the paper)")
    }

    /// Sets the paper's run: its controller and cycle time, its gains, no payload, and the
    /// paper's saturation (off).
    pub fn apply(self, s: &mut Settings) {
        let p = self.scenario();
        s.mode = Mode::Adept;
        s.controller = p.controller;
        s.cycle_time_s = p.cycle_time_s;
        s.gains = Gains::PAPER;
        s.saturation = PaperScenario::SATURATION;
        s.payload_kg = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::Preset;

    #[test]
    fn each_description_names_its_cycle_time_once() {
        for p in Preset::ALL {
            let text = p.description();
            assert_eq!(text.matches("Tc = ").count(), 1, "{text}");
            let tc = format!("Tc = {} s", p.scenario().cycle_time_s);
            assert!(text.contains(&tc), "{text}");
        }
    }
}
