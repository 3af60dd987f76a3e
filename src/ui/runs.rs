//! The "Runs" window: this session's runs side by side (settings and the metrics of each one's
//! last complete cycle), to pin, delete, load back, or export.

use crate::command::Command;
use crate::run_library::RunLibrary;

/// The window, while `open`.
pub fn runs_ui(ctx: &egui::Context, library: &RunLibrary, open: &mut bool, out: &mut Vec<Command>) {
    egui::Window::new("Runs")
        .open(open)
        .collapsible(false)
        .resizable(true)
        .default_width(1040.0)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label("One row per setting tried, with its last complete cycle. Best in each column in green.");
                if ui
                    .button("Table CSV")
                    .on_hover_text("Download this table as CSV")
                    .clicked()
                {
                    out.push(Command::ExportRuns);
                }
            });
            if library.len() == 0 {
                ui.weak("No complete cycle yet: play the Adept cycle.");
                return;
            }
            egui::ScrollArea::both().show(ui, |ui| table_ui(ui, library, out));
        });
}

const GREEN: egui::Color32 = egui::Color32::from_rgb(110, 210, 120);

fn table_ui(ui: &mut egui::Ui, library: &RunLibrary, out: &mut Vec<Command>) {
    let figures: Vec<[f64; 5]> = library.entries().map(|e| figures(&e.metrics)).collect();
    let best: [f64; 5] =
        core::array::from_fn(|k| figures.iter().map(|f| f[k]).fold(f64::INFINITY, f64::min));
    egui::Grid::new("runs_table")
        .striped(true)
        .num_columns(14)
        .show(ui, |ui| {
            ui.label("");
            for head in [
                "run",
                "controller",
                "Kp (1/s)",
                "Kd",
                "ΔT (ms)",
                "Tc (s)",
                "law",
                "payload (kg)",
                "max |e| (mrad)",
                "RMS e (mrad)",
                "plate (mm)",
                "peak τ (N·m)",
                "saturated (%)",
            ] {
                let response = ui.strong(head);
                if let Some(meaning) = crate::help::meaning(head) {
                    response.on_hover_text(meaning);
                }
            }
            ui.end_row();
            for (e, f) in library.entries().zip(&figures) {
                let s = &e.settings;
                // The actions first, so they stay in view however wide the table is.
                actions_ui(ui, e, out);
                ui.monospace(format!(
                    "#{}{}",
                    e.id,
                    if e.pinned { " (pinned)" } else { "" }
                ));
                ui.label(s.controller.label());
                ui.monospace(format!("{}", s.gains.kp_per_s));
                ui.monospace(format!("{}", s.gains.kd));
                ui.monospace(format!("{:.2}", s.gains.sample_period_s * 1e3));
                ui.monospace(format!("{:.2}", s.cycle_time_s));
                ui.label(s.motion_law.name());
                ui.monospace(format!("{:.2}", s.payload_kg));
                for (k, value) in f.iter().enumerate() {
                    let text = egui::RichText::new(format!("{value:.2}")).monospace();
                    let text = if *value <= best[k] && library.len() > 1 {
                        text.color(GREEN)
                    } else {
                        text
                    };
                    ui.label(text);
                }
                ui.end_row();
            }
        });
}

/// Pin, Load and Delete for one run.
fn actions_ui(ui: &mut egui::Ui, e: &crate::run_library::RunEntry, out: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        let pin = if e.pinned { "Unpin" } else { "Pin" };
        if ui
            .small_button(pin)
            .on_hover_text("Pinned runs are kept")
            .clicked()
        {
            out.push(Command::PinRun(e.id));
        }
        if ui
            .small_button("Load")
            .on_hover_text("Set these gains and this scenario, and start it")
            .clicked()
        {
            out.push(Command::LoadRun(e.id));
        }
        if ui.small_button("Delete").clicked() {
            out.push(Command::DeleteRun(e.id));
        }
    });
}

/// max |e| (mrad), worst RMS e (mrad), max plate error (mm), peak torque (N·m), time saturated
/// (%): lower is better for each.
fn figures(m: &h4_core::Metrics) -> [f64; 5] {
    let finite = |v: f64| if v.is_finite() { v } else { f64::INFINITY };
    [
        finite(m.worst_joint_error_rad() * 1e3),
        finite(m.worst_rms_joint_error_rad() * 1e3),
        finite(m.worst_plate_error_m() * 1e3),
        finite(m.worst_torque_nm()),
        finite(m.saturated_fraction * 100.0),
    ]
}
