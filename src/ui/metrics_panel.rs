//! Tracking and effort figures of the last complete cycle (and the one in progress).

use h4_core::Metrics;

use crate::runner::CycleMetrics;

fn row(ui: &mut egui::Ui, label: &str, value: String) {
    ui.label(label);
    ui.monospace(value);
    ui.end_row();
}

fn metrics_grid(ui: &mut egui::Ui, id: &str, m: &Metrics, max_torque_nm: f64) {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    egui::Grid::new(id)
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            row(
                ui,
                "max |e| (mrad)",
                format!("{:.2}", finite(m.worst_joint_error_rad() * 1e3)),
            );
            let rms = m.rms_joint_error_rad.iter().fold(0.0_f64, |a, b| a.max(*b));
            row(
                ui,
                "RMS e, worst (mrad)",
                format!("{:.2}", finite(rms * 1e3)),
            );
            let plate = m.max_plate_error_m.iter().fold(0.0_f64, |a, b| a.max(*b));
            row(
                ui,
                "max plate error (mm)",
                format!("{:.2}", finite(plate * 1e3)),
            );
            let peak = m.worst_torque_nm();
            ui.label("peak torque (N·m)");
            if peak > max_torque_nm {
                // Red rather than extra text, so the panel keeps its width.
                ui.label(
                    egui::RichText::new(format!("{:.2}", finite(peak)))
                        .monospace()
                        .color(egui::Color32::from_rgb(240, 90, 90)),
                )
                .on_hover_text(format!("Above the ±{max_torque_nm:.0} N·m limit"));
            } else {
                ui.monospace(format!("{:.2}", finite(peak)));
            }
            ui.end_row();
            row(
                ui,
                "time saturated",
                format!("{:.1} %", finite(m.saturated_fraction * 100.0)),
            );
            row(
                ui,
                "peak speed (rad/s)",
                format!("{:.1}", finite(m.peak_speed_rad_s)),
            );
            row(
                ui,
                "over rated speed",
                format!("{:.1} %", finite(m.over_speed_fraction * 100.0)),
            );
        });
}

pub fn metrics_ui(ui: &mut egui::Ui, metrics: &CycleMetrics, max_torque_nm: f64) {
    ui.heading("Metrics");
    match &metrics.last {
        Some(last) => {
            ui.label(format!("Last complete cycle (#{})", metrics.completed));
            metrics_grid(ui, "metrics_last", last, max_torque_nm);
        }
        None => {
            ui.weak("No complete cycle yet.");
        }
    }
    if metrics.current.steps() > 0 {
        // A fixed id: the title changes every frame, and the open state must survive that.
        egui::CollapsingHeader::new(format!(
            "In progress ({:.2} s)",
            metrics.current.simulated_s
        ))
        .id_salt("metrics_in_progress")
        .default_open(metrics.last.is_none())
        .show(ui, |ui| {
            metrics_grid(ui, "metrics_current", &metrics.current, max_torque_nm);
        });
    }
}
