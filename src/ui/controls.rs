//! Mode, playback, controller and gains, presets, link and export.

use egui::Rect;
use h4_core::{ControllerKind, Gains};

use crate::command::Command;
use crate::presets::Preset;
use crate::runner::STEP_DURATION_S;
use crate::settings::{
    Mode, Settings, CYCLE_TIME_RANGE_S, PAYLOAD_RANGE_KG, PLAYBACK_SPEED_RANGE, ROTATION_RANGE_DEG,
};

/// Read-only run state the controls show.
#[derive(Clone, Copy, Debug)]
pub struct ControlsView {
    pub playing: bool,
    pub time_s: f64,
    pub has_sim: bool,
    /// The motors' torque limit (N·m), from the parameters.
    pub max_torque_nm: f64,
}

/// Screen rectangles of the playback buttons (for the browser test).
#[derive(Clone, Copy, Debug, Default)]
pub struct PlaybackRects {
    pub play: Option<Rect>,
    pub pause: Option<Rect>,
    pub reset: Option<Rect>,
}

/// A label and a widget named by it (for screen readers and tests).
fn labelled(ui: &mut egui::Ui, text: &str, widget: impl egui::Widget) -> egui::Response {
    let name = ui.label(text);
    ui.add(widget).labelled_by(name.id)
}

/// The left panel's controls. Returns the playback buttons' rectangles.
pub fn controls_ui(
    ui: &mut egui::Ui,
    s: &mut Settings,
    view: ControlsView,
    out: &mut Vec<Command>,
) -> PlaybackRects {
    let mut rects = PlaybackRects::default();
    ui.heading("Drive");
    let mut mode = s.mode;
    egui::ComboBox::from_label("Mode")
        .selected_text(mode.label())
        .show_ui(ui, |ui| {
            for m in Mode::ALL {
                ui.selectable_value(&mut mode, m, m.label());
            }
        });
    if mode != s.mode {
        out.push(Command::SetMode(mode));
    }

    if s.mode.is_dynamic() {
        ui.separator();
        ui.heading("Playback");
        ui.horizontal(|ui| {
            ui.add_enabled_ui(view.has_sim, |ui| {
                let play = ui.add_enabled(!view.playing, egui::Button::new("Play"));
                rects.play = Some(play.rect);
                if play.clicked() {
                    out.push(Command::Play);
                }
                let pause = ui.add_enabled(view.playing, egui::Button::new("Pause"));
                rects.pause = Some(pause.rect);
                if pause.clicked() {
                    out.push(Command::Pause);
                }
                if ui
                    .button("Step")
                    .on_hover_text(format!("Advance {:.0} ms", STEP_DURATION_S * 1e3))
                    .clicked()
                {
                    out.push(Command::Step);
                }
            });
            let reset = ui.button("Reset");
            rects.reset = Some(reset.rect);
            if reset.clicked() {
                out.push(Command::Reset);
            }
        });
        ui.label(format!("t = {:.3} s", view.time_s));
        ui.add(
            egui::Slider::new(&mut s.playback_speed, PLAYBACK_SPEED_RANGE)
                .logarithmic(true)
                .text("speed ×"),
        );
        if s.mode == Mode::Adept {
            ui.checkbox(&mut s.looping, "Loop the cycle");
            let tc = ui.add(
                egui::Slider::new(&mut s.cycle_time_s, CYCLE_TIME_RANGE_S)
                    .text("cycle time (s)")
                    .fixed_decimals(2),
            );
            if tc.drag_stopped() || (tc.changed() && !tc.dragged()) {
                out.push(Command::CycleTimeChanged);
            }
            let turn = ui
                .add(
                    egui::Slider::new(&mut s.rotation_deg, ROTATION_RANGE_DEG)
                        .text("plate turn (°)")
                        .fixed_decimals(0),
                )
                .on_hover_text(
                    "The plate turns by this angle α on the way from S to E and back (0 in the paper's cycle)",
                );
            if turn.drag_stopped() || (turn.changed() && !turn.dragged()) {
                out.push(Command::CycleTimeChanged);
            }
        }

        ui.separator();
        ui.heading("Control");
        let mut changed = false;
        egui::ComboBox::from_label("Controller")
            .selected_text(s.controller.label())
            .show_ui(ui, |ui| {
                for k in ControllerKind::ALL {
                    changed |= ui
                        .selectable_value(&mut s.controller, k, k.label())
                        .changed();
                }
            });
        egui::Grid::new("gains").num_columns(2).show(ui, |ui| {
            let g = &mut s.gains;
            changed |= labelled(
                ui,
                "Kp (1/s)",
                egui::DragValue::new(&mut g.kp_per_s)
                    .update_while_editing(false)
                    .range(Gains::KP_RANGE_PER_S)
                    .speed(1.0),
            )
            .changed();
            ui.end_row();
            changed |= labelled(
                ui,
                "Kd",
                egui::DragValue::new(&mut g.kd)
                    .update_while_editing(false)
                    .range(Gains::KD_RANGE)
                    .speed(0.05),
            )
            .changed();
            ui.end_row();
            changed |= labelled(
                ui,
                "Kv (N·m·s/rad)",
                egui::DragValue::new(&mut g.kv_nm_per_rad_s)
                    .update_while_editing(false)
                    .range(Gains::KV_RANGE_NM_PER_RAD_S)
                    .speed(0.1),
            )
            .changed();
            ui.end_row();
            let mut dt_ms = g.sample_period_s * 1e3;
            let dt_range_ms = Gains::SAMPLE_PERIOD_RANGE_S;
            if labelled(
                ui,
                "ΔT (ms)",
                egui::DragValue::new(&mut dt_ms)
                    .update_while_editing(false)
                    .range(dt_range_ms.start() * 1e3..=dt_range_ms.end() * 1e3)
                    .speed(0.05)
                    .fixed_decimals(2),
            )
            .changed()
            {
                g.sample_period_s = dt_ms * 1e-3;
                changed = true;
            }
            ui.end_row();
            changed |= labelled(
                ui,
                "payload (kg)",
                egui::DragValue::new(&mut s.payload_kg)
                    .update_while_editing(false)
                    .range(PAYLOAD_RANGE_KG)
                    .speed(0.01),
            )
            .changed();
            ui.end_row();
        });
        changed |= ui
            .checkbox(
                &mut s.saturation,
                format!("Torque saturation ±{} N·m", view.max_torque_nm),
            )
            .changed();
        if changed {
            out.push(Command::ApplySettings);
        }

        ui.separator();
        ui.heading("Paper runs");
        ui.horizontal_wrapped(|ui| {
            for p in Preset::ALL {
                if ui
                    .button(p.label())
                    .on_hover_text(p.description())
                    .clicked()
                {
                    out.push(Command::Preset(p));
                }
            }
        });
    }

    ui.separator();
    ui.heading("Share and export");
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Copy link")
            .on_hover_text("A URL with this scenario")
            .clicked()
        {
            out.push(Command::CopyLink);
        }
        if ui
            .add_enabled(view.has_sim, egui::Button::new("Run CSV"))
            .clicked()
        {
            out.push(Command::ExportCsv);
        }
        if ui.button("Params JSON").clicked() {
            out.push(Command::ExportJson);
        }
    });
    rects
}
