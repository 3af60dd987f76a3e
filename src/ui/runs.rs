//! The "Runs" window: the kept runs side by side (settings and the metrics of each one's last
//! complete cycle), to name, overlay on the plots, pin, delete, load back, or export.

use crate::command::Command;
use crate::run_library::{RunEntry, RunLibrary};

/// Colours of the runs overlaid on the plots (by [`RunEntry::overlay`]): apart from the motor
/// and axis colours of the live run.
pub const OVERLAY_COLOURS: [egui::Color32; crate::run_library::MAX_OVERLAID] = [
    egui::Color32::from_rgb(255, 120, 220),
    egui::Color32::from_rgb(240, 240, 240),
    egui::Color32::from_rgb(255, 160, 40),
    egui::Color32::from_rgb(40, 220, 200),
    egui::Color32::from_rgb(180, 130, 255),
    egui::Color32::from_rgb(200, 240, 90),
    egui::Color32::from_rgb(255, 90, 90),
    egui::Color32::from_rgb(120, 170, 255),
];

/// The colour of overlay `index`.
pub fn overlay_colour(index: u8) -> egui::Color32 {
    OVERLAY_COLOURS[usize::from(index) % OVERLAY_COLOURS.len()]
}

/// The window, while `open`. Names are edited in place.
pub fn runs_ui(
    ctx: &egui::Context,
    bounds: egui::Rect,
    library: &mut RunLibrary,
    open: &mut bool,
    out: &mut Vec<Command>,
) {
    // As wide as the screen allows: the table has many columns.
    let width = (bounds.width() - 16.0).clamp(320.0, 1400.0);
    egui::Window::new("Runs")
        .open(open)
        .collapsible(false)
        .resizable(true)
        .default_width(width)
        .default_pos(bounds.left_top() + egui::vec2(8.0, 8.0))
        .constrain_to(bounds)
        .show(ctx, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.label("One row per setting tried, with its last complete cycle; kept across reloads. Best in each column in green.");
                if ui
                    .button("Table CSV")
                    .on_hover_text("Download this table as CSV")
                    .clicked()
                {
                    out.push(Command::ExportRuns);
                }
                if ui
                    .button("Runs JSON")
                    .on_hover_text("Download every run as JSON: settings, metrics and its cycle's signals")
                    .clicked()
                {
                    out.push(Command::ExportRunsJson);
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

fn table_ui(ui: &mut egui::Ui, library: &mut RunLibrary, out: &mut Vec<Command>) {
    let figures: Vec<[f64; 6]> = library.entries().map(shown_figures).collect();
    let best: [f64; 6] =
        core::array::from_fn(|k| figures.iter().map(|f| f[k]).fold(f64::INFINITY, f64::min));
    let mut renamed = None;
    let count = library.len();
    egui::Grid::new("runs_table")
        .striped(true)
        .num_columns(16)
        .show(ui, |ui| {
            ui.label("");
            for head in [
                "run",
                "name",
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
                "peak speed (rad/s)",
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
                let id = egui::RichText::new(format!(
                    "#{}{}",
                    e.id,
                    if e.pinned { " (pinned)" } else { "" }
                ))
                .monospace();
                ui.label(match e.overlay {
                    Some(c) => id.color(overlay_colour(c)),
                    None => id,
                });
                let mut name = e.name.clone();
                let edit = egui::TextEdit::singleline(&mut name)
                    .hint_text("name it")
                    .desired_width(84.0)
                    .char_limit(crate::run_library::MAX_NAME_CHARS);
                if ui
                    .add_sized([84.0, ui.spacing().interact_size.y], edit)
                    .on_hover_text("A name for this run, shown in the plots' legend")
                    .changed()
                {
                    renamed = Some((e.id, name));
                }
                ui.label(s.controller.label());
                // A gain map's cell can be 1.1111111111111112.
                ui.monospace(super::gain_map::short(s.gains.kp_per_s));
                ui.monospace(super::gain_map::short(s.gains.kd));
                ui.monospace(format!("{:.2}", s.gains.sample_period_s * 1e3));
                ui.monospace(format!("{:.2}", s.cycle_time_s));
                ui.label(s.motion_law.name());
                ui.monospace(format!("{:.2}", s.payload_kg));
                for (k, value) in f.iter().enumerate() {
                    let shown = as_shown(*value);
                    // Ties as shown: 4.7312 and 4.7305 both read 4.73, and both are best.
                    let best_here = shown == as_shown(best[k]) && count > 1;
                    let text = egui::RichText::new(shown).monospace();
                    let text = if best_here { text.color(GREEN) } else { text };
                    ui.label(text);
                }
                ui.end_row();
            }
        });
    if let Some((id, name)) = renamed {
        library.rename(id, &name);
    }
}

/// A figure as the table shows it (two decimals).
fn as_shown(value: f64) -> String {
    format!("{value:.2}")
}

/// Overlay, Pin, Load and Delete for one run.
fn actions_ui(ui: &mut egui::Ui, e: &RunEntry, out: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        let mut overlaid = e.overlay.is_some();
        let hint = if e.signals.is_some() {
            "Draw this run's cycle on every plot, in its own colour"
        } else {
            "This run kept no signals to draw"
        };
        let checkbox = ui.add_enabled(
            e.signals.is_some(),
            egui::Checkbox::new(&mut overlaid, "Overlay"),
        );
        if checkbox.on_hover_text(hint).changed() {
            out.push(Command::ToggleOverlay(e.id));
        }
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
        if ui
            .small_button("×")
            .on_hover_text("Delete this run from the table")
            .clicked()
        {
            out.push(Command::DeleteRun(e.id));
        }
    });
}

/// [`RunEntry::figures`] in the table's units: mrad, mrad, mm, N·m, %, rad/s (a figure that is
/// not finite shows as the worst).
fn shown_figures(e: &RunEntry) -> [f64; 6] {
    const SCALE: [f64; 6] = [1e3, 1e3, 1e3, 1.0, 100.0, 1.0];
    let mut f = e.figures();
    for (v, k) in f.iter_mut().zip(SCALE) {
        *v = if v.is_finite() { *v * k } else { f64::INFINITY };
    }
    f
}

#[cfg(test)]
mod tests {
    use super::as_shown;

    /// Two runs whose peak speeds differ past the second decimal read the same, so both are
    /// marked best.
    #[test]
    fn figures_tie_as_they_are_shown() {
        assert_eq!(as_shown(4.7312), as_shown(4.7305));
        assert_ne!(as_shown(4.7312), as_shown(4.7249));
    }
}
