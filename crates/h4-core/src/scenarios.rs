//! The paper's four simulation runs (§5.3, Figs. 9–12), written once for the CLI and the app.

use crate::control::{ControllerKind, Gains};
use crate::simulation::SimConfig;
use crate::trajectory::{AdeptCycle, TrajectoryError};

/// One of the paper's runs: its controller and cycle time, with the paper's gains (Kp = 100 s⁻¹,
/// Kd = 2.5, Kv = 11 N·m/(rad/s), ΔT = 1 ms), no payload and no torque limit (the paper's ADAMS
/// runs had none; Fig. 12 passes 14 N·m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperScenario {
    /// Figure number in the paper (9–12).
    pub figure: u8,
    /// What the run shows, e.g. "PD + velocity feed-forward".
    pub title: &'static str,
    /// File-name stem for outputs, e.g. "fig10_pd_ff".
    pub file_stem: &'static str,
    pub controller: ControllerKind,
    /// Adept cycle time Tc (s).
    pub cycle_time_s: f64,
}

/// Figs. 9–12 in order.
pub const PAPER_SCENARIOS: [PaperScenario; 4] = [
    PaperScenario {
        figure: 9,
        title: "PD control",
        file_stem: "fig09_pd",
        controller: ControllerKind::Pd,
        cycle_time_s: 0.84,
    },
    PaperScenario {
        figure: 10,
        title: "PD + velocity feed-forward",
        file_stem: "fig10_pd_ff",
        controller: ControllerKind::PdFeedForward,
        cycle_time_s: 0.84,
    },
    PaperScenario {
        figure: 11,
        title: "dynamic control",
        file_stem: "fig11_dynamic",
        controller: ControllerKind::Dynamic,
        cycle_time_s: 0.84,
    },
    PaperScenario {
        figure: 12,
        title: "dynamic control, Tc = 0.49 s",
        file_stem: "fig12_dynamic_049",
        controller: ControllerKind::Dynamic,
        cycle_time_s: 0.49,
    },
];

impl PaperScenario {
    /// Torque saturation in the paper's runs: off.
    pub const SATURATION: bool = false;

    /// The simulation settings of the run (default plant and step).
    pub fn config(&self) -> SimConfig {
        SimConfig {
            controller: self.controller,
            gains: Gains::PAPER,
            saturation: Self::SATURATION,
            ..SimConfig::default()
        }
    }

    /// The run's Adept cycle.
    pub fn cycle(&self) -> Result<AdeptCycle, TrajectoryError> {
        AdeptCycle::new(self.cycle_time_s)
    }

    /// "Fig. 10".
    pub fn label(&self) -> String {
        format!("Fig. {}", self.figure)
    }
}
