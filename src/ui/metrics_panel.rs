//! Tracking and effort figures of the last complete cycle (and the one in progress).

use h4_core::Metrics;

use super::WARNING_RED as RED;
use crate::runner::CycleMetrics;

/// The rows' labels, each explained in the glossary ([`crate::help::meaning`]).
const LABELS: [&str; 7] = [
    "max |e| (mrad)",
    "RMS e, worst (mrad)",
    "max plate error (mm)",
    "peak torque (N·m)",
    "time saturated",
    "peak speed (rad/s)",
    "over rated speed",
];

fn label(ui: &mut egui::Ui, text: &str) {
    let response = ui.add(egui::Label::new(text).wrap());
    if let Some(meaning) = crate::help::meaning(text) {
        response.on_hover_text(meaning);
    }
}

fn row(ui: &mut egui::Ui, text: &str, value: String) {
    flagged_row(ui, text, value, None);
}

/// A row whose value is red, with `why` on hover, when it breaks a limit. Red rather than
/// extra text, so the panel keeps its width.
fn flagged_row(ui: &mut egui::Ui, text: &str, value: String, why: Option<String>) {
    label(ui, text);
    match why {
        Some(why) => {
            ui.label(egui::RichText::new(value).monospace().color(RED))
                .on_hover_text(why);
        }
        None => {
            ui.monospace(value);
        }
    }
    ui.end_row();
}

/// Row spacing of the grid in a plot cell (points), where every row must fit its height.
const COMPACT_ROW_SPACING: f32 = 0.0;

/// Room kept for a value ("14.72", "95.8 %") beside its name in a plot cell (points).
const COMPACT_VALUE_WIDTH: f32 = 64.0;

fn metrics_grid(ui: &mut egui::Ui, id: &str, m: &Metrics, max_torque_nm: f64, compact: bool) {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let [max_e, rms_e, plate, torque, saturated, speed, over] = LABELS;
    let mut grid = egui::Grid::new(id).num_columns(2).striped(true);
    if compact {
        // In a narrow cell the names wrap, so the values beside them stay in sight.
        let names_max = (ui.available_width() - COMPACT_VALUE_WIDTH).max(COMPACT_VALUE_WIDTH);
        grid = grid
            .spacing([ui.spacing().item_spacing.x, COMPACT_ROW_SPACING])
            .max_col_width(names_max);
    }
    grid.show(ui, |ui| {
        row(
            ui,
            max_e,
            format!("{:.2}", finite(m.worst_joint_error_rad() * 1e3)),
        );
        let rms = m.worst_rms_joint_error_rad();
        row(ui, rms_e, format!("{:.2}", finite(rms * 1e3)));
        let plate_max = m.worst_plate_error_m();
        row(ui, plate, format!("{:.2}", finite(plate_max * 1e3)));
        let peak = m.worst_torque_nm();
        let above =
            (peak > max_torque_nm).then(|| format!("Above the ±{max_torque_nm:.0} N·m limit"));
        flagged_row(ui, torque, format!("{:.2}", finite(peak)), above);
        let share = m.saturated_fraction;
        let limited = (share > 0.0)
            .then(|| "The motors were at their torque limit for this share of the time".to_owned());
        flagged_row(
            ui,
            saturated,
            format!("{:.1} %", finite(share * 100.0)),
            limited,
        );
        row(ui, speed, format!("{:.1}", finite(m.peak_speed_rad_s)));
        let share = m.over_speed_fraction;
        let fast = (share > 0.0).then(|| {
            "The motors ran above their rated speed for this share of the time".to_owned()
        });
        flagged_row(ui, over, format!("{:.1} %", finite(share * 100.0)), fast);
    });
}

/// The warning when the last complete cycle spent more than
/// [`CHATTER_FRACTION`](crate::gain_map::CHATTER_FRACTION) of its time at the torque limit (a
/// gain map marks such a cell unstable).
pub fn saturation_warning(last: &Metrics) -> Option<String> {
    let share = last.saturated_fraction;
    (share > crate::gain_map::CHATTER_FRACTION).then(|| {
        format!(
            "At the torque limit {:.0} % of the cycle: the motors cannot follow. Try a longer Tc (Shortest Tc), less payload or stable gains.",
            share * 100.0
        )
    })
}

/// What the metrics cover, so the panel's titles say it.
#[derive(Clone, Debug)]
pub enum MetricsScope<'a> {
    /// The Adept cycle: cycles complete and the one in progress, of `cycle_s`.
    Cycle { cycle_s: f64 },
    /// Follow-target: the current move, which started at `since_s`.
    Move { since_s: f64 },
    /// The run stopped at `t_s`, for `why`.
    Halted { t_s: f64, why: &'a str },
}

/// The metrics; `compact` in a plot cell, whose height the rows must fit: no heading of its own
/// (the first line says what the figures are) and no space between the rows.
pub fn metrics_ui(
    ui: &mut egui::Ui,
    metrics: &CycleMetrics,
    scope: &MetricsScope<'_>,
    max_torque_nm: f64,
    compact: bool,
) {
    if !compact {
        ui.heading("Metrics");
    }
    if let MetricsScope::Halted { t_s, why } = scope {
        ui.colored_label(RED, format!("Run halted at t = {t_s:.3} s: {why}"));
    }
    if let Some(last) = &metrics.last {
        let title = format!("Last complete cycle (#{})", metrics.completed);
        if compact {
            ui.strong(format!("Metrics · {title}"));
        } else {
            ui.label(title);
        }
        metrics_grid(ui, "metrics_last", last, max_torque_nm, compact);
        // Below the rows, so they stay in sight in a short cell (the red row shows the share).
        if let Some(warning) = saturation_warning(last) {
            ui.colored_label(RED, warning);
        }
    }
    let done = metrics.current.simulated_s;
    let title = match scope {
        MetricsScope::Cycle { cycle_s } => {
            if metrics.last.is_none() && metrics.current.steps() == 0 {
                ui.weak("No cycle run yet: press Play.");
            }
            format!("Cycle in progress: {done:.2} of {cycle_s:.2} s")
        }
        MetricsScope::Move { since_s } => {
            if metrics.current.steps() == 0 {
                ui.weak("No move yet: drag the target or type a pose.");
            }
            format!("This move: {done:.2} s since t = {since_s:.2} s")
        }
        MetricsScope::Halted { .. } => format!("Before the halt: {done:.2} s"),
    };
    if metrics.current.steps() > 0 {
        // A fixed id: the title changes every frame, and the open state must survive that.
        egui::CollapsingHeader::new(title)
            .id_salt("metrics_in_progress")
            .default_open(metrics.last.is_none())
            .show(ui, |ui| {
                metrics_grid(
                    ui,
                    "metrics_current",
                    &metrics.current,
                    max_torque_nm,
                    compact,
                );
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_mostly_at_the_torque_limit_is_called_out() {
        let at = |saturated_fraction| {
            let mut m = Metrics::default();
            m.saturated_fraction = saturated_fraction;
            m
        };
        assert_eq!(saturation_warning(&at(0.0)), None);
        assert_eq!(
            saturation_warning(&at(0.25)),
            None,
            "a quarter is the gain map's limit"
        );
        assert!(saturation_warning(&at(0.26)).is_some());
        let words = saturation_warning(&at(1.0)).expect("a warning");
        assert!(
            words.starts_with("At the torque limit 100 % of the cycle"),
            "{words}"
        );
    }

    #[test]
    fn every_row_is_in_the_glossary() {
        for label in LABELS {
            assert!(crate::help::meaning(label).is_some(), "{label}");
        }
        assert!(crate::help::meaning("no such read-out").is_none());
    }
}
