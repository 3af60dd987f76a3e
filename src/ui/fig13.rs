//! The Fig. 13 window: the motor torques of the paper's four runs side by side, against the
//! motors' limit.

use crate::paper_torques::PaperTorques;

/// Panel ids (egui_plot keeps each plot's state under its id).
const IDS: [&str; 4] = ["fig13_a", "fig13_b", "fig13_c", "fig13_d"];

/// The window, while `open`; the runs not computed yet say so.
pub fn fig13_ui(
    ctx: &egui::Context,
    bounds: egui::Rect,
    fig: &PaperTorques,
    open: &mut bool,
    presenting: bool,
) {
    let limit = h4_core::Limits::default().max_torque_nm;
    egui::Window::new("Fig. 13: motor torques of the paper's four runs")
        .open(open)
        .collapsible(false)
        .resizable(true)
        .default_size([720.0, 520.0])
        .default_pos(bounds.left_top() + egui::vec2(8.0, 8.0))
        .constrain_to(bounds)
        .show(ctx, |ui| {
            ui.label(format!(
                "Paper gains, no payload, no torque limit, as in the paper; dashed: the motors' ±{limit} N·m. At Tc = 0.84 s the torques stay within ±5 N·m; at 0.49 s they pass the limit, so a real H4 would saturate."
            ));
            let spacing = ui.spacing().item_spacing;
            let size = egui::vec2(
                ((ui.available_width() - spacing.x) / 2.0).max(120.0),
                ((ui.available_height() - 2.0 * spacing.y) / 2.0 - 40.0).max(100.0),
            );
            let line_scale = if presenting { 2.0 } else { 1.0 };
            for row in IDS.chunks(2).enumerate() {
                ui.horizontal_top(|ui| {
                    for (column, id) in row.1.iter().enumerate() {
                        let run = fig.runs().get(2 * row.0 + column);
                        ui.vertical(|ui| {
                            ui.set_width(size.x);
                            run_ui(ui, run, id, limit, line_scale, size);
                        });
                    }
                });
            }
        });
}

/// One panel: the run's torques, why it could not run, or a spinner while it is computed.
fn run_ui(
    ui: &mut egui::Ui,
    run: Option<&crate::paper_torques::PaperRun>,
    id: &'static str,
    limit: f64,
    line_scale: f32,
    size: egui::Vec2,
) {
    let Some(run) = run else {
        ui.spinner();
        return;
    };
    match &run.torques {
        Ok(history) => {
            super::plots::torque_run_ui(ui, id, &run.title, history, limit, line_scale, size);
        }
        Err(e) => {
            ui.label(format!("{}: could not run ({e}).", run.title));
        }
    }
}
