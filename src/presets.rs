//! One-click scenarios: the paper's four simulation runs (Figs. 9–12).

use h4_core::{ControllerKind, Gains};

use crate::settings::{Mode, Settings};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    Fig9,
    Fig10,
    Fig11,
    Fig12,
}

impl Preset {
    pub const ALL: [Self; 4] = [Self::Fig9, Self::Fig10, Self::Fig11, Self::Fig12];

    pub fn label(self) -> &'static str {
        match self {
            Self::Fig9 => "Fig. 9",
            Self::Fig10 => "Fig. 10",
            Self::Fig11 => "Fig. 11",
            Self::Fig12 => "Fig. 12",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Self::Fig9 => "PD control, Tc = 0.84 s",
            Self::Fig10 => "PD + velocity feed-forward, Tc = 0.84 s",
            Self::Fig11 => "Dynamic control, Tc = 0.84 s",
            Self::Fig12 => "Dynamic control, Tc = 0.49 s",
        }
    }

    /// The paper's runs: its gains, no payload, and no torque limit (its ADAMS runs had none).
    pub fn apply(self, s: &mut Settings) {
        let (controller, cycle_time_s) = match self {
            Self::Fig9 => (ControllerKind::Pd, 0.84),
            Self::Fig10 => (ControllerKind::PdFeedForward, 0.84),
            Self::Fig11 => (ControllerKind::Dynamic, 0.84),
            Self::Fig12 => (ControllerKind::Dynamic, 0.49),
        };
        s.mode = Mode::Adept;
        s.controller = controller;
        s.cycle_time_s = cycle_time_s;
        s.gains = Gains::PAPER;
        s.saturation = false;
        s.payload_kg = 0.0;
    }
}
