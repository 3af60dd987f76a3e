//! The controls: the transport (top bar), and the left panel's sections — mode, playback,
//! controller and gains, the paper's runs, link and export. Every control says what it does on
//! hover ([`crate::help::Control::tooltip`]).

use egui::Rect;
use h4_core::{ControllerKind, Gains, LoopVerdict};

use crate::command::Command;
use crate::help::Control;
use crate::presets::Preset;
use crate::settings::{
    LawChoice, Mode, Settings, CORNER_OVERLAP_RANGE, CSV_INTERVAL_RANGE_MS, CYCLE_TIME_RANGE_S,
    PAYLOAD_RANGE_KG, PLAYBACK_SPEED_RANGE, ROTATION_RANGE_DEG,
};

/// Read-only run state the controls show.
#[derive(Clone, Debug)]
pub struct ControlsView {
    pub playing: bool,
    pub time_s: f64,
    /// The recorded instant shown, while replaying (s).
    pub replay_t_s: Option<f64>,
    pub has_sim: bool,
    /// The motors' torque limit (N·m), from the parameters.
    pub max_torque_nm: f64,
    /// The sampled loop's stability for the gains set (None when it could not be estimated).
    pub stability: Option<StabilityEstimate>,
    /// The control to point at (from the help), if any.
    pub highlight: Option<Control>,
    /// The shortest-cycle search, if one was asked for.
    pub shortest: Option<ShortestCycleView>,
}

/// The shortest-cycle search as the playback section shows it.
#[derive(Clone, Debug, Default)]
pub struct ShortestCycleView {
    pub text: String,
    /// The answer (s), once found.
    pub answer_s: Option<f64>,
    pub running: bool,
}

/// Screen rectangles of the playback buttons (for the browser test).
#[derive(Clone, Copy, Debug, Default)]
pub struct PlaybackRects {
    pub play: Option<Rect>,
    pub pause: Option<Rect>,
    pub reset: Option<Rect>,
}

const AMBER: egui::Color32 = egui::Color32::from_rgb(235, 180, 70);
use super::WARNING_RED as RED;

/// The control's tooltip; and an outline when the help points at it.
pub fn explained(
    ui: &egui::Ui,
    response: egui::Response,
    control: Control,
    highlight: Option<Control>,
) -> egui::Response {
    if highlight == Some(control) {
        ui.painter().rect_stroke(
            response.rect.expand(3.0),
            4.0,
            egui::Stroke::new(2.0, AMBER),
            egui::StrokeKind::Outside,
        );
        response.scroll_to_me(Some(egui::Align::Center));
    }
    // A greyed-out control still says what it does.
    response
        .on_hover_text(control.tooltip())
        .on_disabled_hover_text(control.tooltip())
}

/// A label and a widget named by it (for screen readers and tests), with its tooltip.
fn labelled(
    ui: &mut egui::Ui,
    text: &str,
    widget: impl egui::Widget,
    control: Control,
    highlight: Option<Control>,
) -> egui::Response {
    let name = ui.label(text).on_hover_text(control.tooltip());
    let response = ui.add(widget).labelled_by(name.id);
    explained(ui, response, control, highlight)
}

/// A section of the left panel that folds away.
pub fn section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(egui::RichText::new(title).heading())
        .default_open(true)
        .show(ui, add);
}

/// Play, Pause, Step, Reset and the time (dynamic modes), for the top bar.
pub fn transport_ui(
    ui: &mut egui::Ui,
    view: &ControlsView,
    out: &mut Vec<Command>,
) -> PlaybackRects {
    let mut rects = PlaybackRects::default();
    let h = view.highlight;
    ui.add_enabled_ui(view.has_sim, |ui| {
        let play = ui.add_enabled(!view.playing, egui::Button::new("Play"));
        rects.play = Some(play.rect);
        if explained(ui, play, Control::Play, h).clicked() {
            out.push(Command::Play);
        }
        let pause = ui.add_enabled(view.playing, egui::Button::new("Pause"));
        rects.pause = Some(pause.rect);
        if explained(ui, pause, Control::Pause, h).clicked() {
            out.push(Command::Pause);
        }
        let step = ui.button("Step");
        if explained(ui, step, Control::Step, h).clicked() {
            out.push(Command::Step);
        }
    });
    let reset = ui.button("Reset");
    rects.reset = Some(reset.rect);
    if explained(ui, reset, Control::Reset, h).clicked() {
        out.push(Command::Reset);
    }
    match view.replay_t_s {
        // Padded, so the buttons after it stay put as t gains digits (up to 99.999 s).
        Some(t) => ui
            .monospace(format!("replay t {t:6.3} s (live {:6.3} s)", view.time_s))
            .on_hover_text("The robot and the charts show the recording at the timeline's cursor; Play or Live goes back to the live run"),
        None => ui.monospace(format!("t {:6.3} s", view.time_s)),
    };
    rects
}

/// "Shortest Tc": the search's button and, once found, a button to use the answer (the
/// search's words go under the row).
fn shortest_cycle_ui(ui: &mut egui::Ui, view: &ControlsView, out: &mut Vec<Command>) {
    let running = view.shortest.as_ref().is_some_and(|v| v.running);
    let button = ui.add_enabled(!running, egui::Button::new("Shortest Tc"));
    if explained(ui, button, Control::ShortestCycle, view.highlight).clicked() {
        out.push(Command::FindShortestCycle);
    }
    if running {
        ui.spinner();
    }
    if let Some(t) = view.shortest.as_ref().and_then(|v| v.answer_s) {
        let in_range = CYCLE_TIME_RANGE_S.contains(&t);
        let set = ui
            .add_enabled(in_range, egui::Button::new(format!("Set Tc = {t:.3} s")))
            .on_disabled_hover_text("Outside the cycle times the slider accepts");
        if set.clicked() {
            out.push(Command::SetCycleTime(t));
        }
    }
}

/// A share typed as a percentage ("12", "12 %", "12%") as a fraction (0.12).
fn share_from_percent(typed: &str) -> Option<f64> {
    let number = typed.trim().trim_end_matches('%').trim();
    number.parse::<f64>().ok().map(|percent| percent / 100.0)
}

/// What drives the robot.
pub fn mode_ui(ui: &mut egui::Ui, s: &Settings, view: &ControlsView, out: &mut Vec<Command>) {
    let mut mode = s.mode;
    let combo = egui::ComboBox::from_label("Mode")
        .selected_text(mode.label())
        .show_ui(ui, |ui| {
            for m in Mode::ALL {
                ui.selectable_value(&mut mode, m, m.label());
            }
        })
        .response;
    explained(ui, combo, Control::Mode, view.highlight);
    if mode != s.mode {
        out.push(Command::SetMode(mode));
    }
}

/// Playback speed, looping, and the Adept cycle's time and plate turn.
pub fn playback_ui(
    ui: &mut egui::Ui,
    s: &mut Settings,
    view: &ControlsView,
    out: &mut Vec<Command>,
) {
    let h = view.highlight;
    let speed = ui.add(
        egui::Slider::new(&mut s.playback_speed, PLAYBACK_SPEED_RANGE)
            .logarithmic(true)
            .text("speed ×"),
    );
    explained(ui, speed, Control::PlaybackSpeed, h);
    if s.mode != Mode::Adept {
        return;
    }
    // Wrapped: the answer's "Set Tc" button goes under the row rather than widen the panel.
    ui.horizontal_wrapped(|ui| {
        let looping = ui.checkbox(&mut s.looping, "Loop the cycle");
        explained(ui, looping, Control::Loop, h);
        shortest_cycle_ui(ui, view, out);
    });
    if let Some(v) = &view.shortest {
        ui.label(egui::RichText::new(&v.text).small());
    }
    let tc = ui.add(
        egui::Slider::new(&mut s.cycle_time_s, CYCLE_TIME_RANGE_S)
            .text("cycle time Tc (s)")
            // Whole milliseconds, as the shortest-cycle search finds them.
            .fixed_decimals(3),
    );
    let tc = explained(ui, tc, Control::CycleTime, h);
    if tc.drag_stopped() || (tc.changed() && !tc.dragged()) {
        out.push(Command::CycleTimeChanged);
    }
    let turn = ui.add(
        egui::Slider::new(&mut s.rotation_deg, ROTATION_RANGE_DEG)
            .text("plate turn α (°)")
            .fixed_decimals(0),
    );
    let turn = explained(ui, turn, Control::PlateTurn, h);
    if turn.drag_stopped() || (turn.changed() && !turn.dragged()) {
        out.push(Command::CycleTimeChanged);
    }
    let mut law = s.motion_law;
    let combo = egui::ComboBox::from_label("motion law")
        .selected_text(law.label())
        .show_ui(ui, |ui| {
            for l in LawChoice::ALL {
                ui.selectable_value(&mut law, l, l.label());
            }
        })
        .response;
    explained(ui, combo, Control::MotionLaw, h);
    if law != s.motion_law {
        s.motion_law = law;
        out.push(Command::CycleTimeChanged);
    }
    let corners = ui.add(
        egui::Slider::new(&mut s.corner_overlap, CORNER_OVERLAP_RANGE)
            .text("rounded corners")
            // A share of the move, shown as a percentage of it, in whole percent.
            .max_decimals(2)
            .custom_formatter(|share, _| format!("{:.0} %", share * 100.0))
            .custom_parser(share_from_percent),
    );
    let corners = explained(ui, corners, Control::CornerRounding, h);
    if corners.drag_stopped() || (corners.changed() && !corners.dragged()) {
        out.push(Command::CycleTimeChanged);
    }
    egui::CollapsingHeader::new("Law profile s(τ)")
        .id_salt("law_profile")
        .show(ui, |ui| {
            super::plots::law_profile_ui(ui, s.motion_law.law())
        });
}

/// Controller, gains, payload, saturation, the loop's stability, and Restore defaults.
pub fn control_ui(
    ui: &mut egui::Ui,
    s: &mut Settings,
    view: &ControlsView,
    out: &mut Vec<Command>,
) {
    let h = view.highlight;
    let mut changed = false;
    let combo = egui::ComboBox::from_label("Controller")
        .selected_text(s.controller.label())
        .show_ui(ui, |ui| {
            for k in ControllerKind::ALL {
                changed |= ui
                    .selectable_value(&mut s.controller, k, k.label())
                    .changed();
            }
        })
        .response;
    explained(ui, combo, Control::Controller, h);
    egui::Grid::new("gains").num_columns(2).show(ui, |ui| {
        changed |= gains_rows(ui, s, h);
    });
    let saturation = ui.checkbox(
        &mut s.saturation,
        format!("Torque saturation ±{} N·m", view.max_torque_nm),
    );
    changed |= explained(ui, saturation, Control::Saturation, h).changed();
    let late = ui.checkbox(&mut s.computation_delay, "Command one sample late");
    changed |= explained(ui, late, Control::ComputationDelay, h).changed();
    if s.controller == ControllerKind::Dynamic {
        let knows = ui.checkbox(&mut s.model_knows_payload, "Model knows the payload");
        changed |= explained(ui, knows, Control::ModelKnowsPayload, h).changed();
    }
    if changed {
        out.push(Command::ApplySettings);
    }
    stability_ui(ui, view.stability.as_ref());
    let restore = ui.button("Restore defaults");
    if explained(ui, restore, Control::RestoreDefaults, h).clicked() {
        out.push(Command::RestoreDefaults);
    }
}

/// Kp, Kd, Kv, ΔT and the payload, one grid row each. Returns whether one changed.
fn gains_rows(ui: &mut egui::Ui, s: &mut Settings, h: Option<Control>) -> bool {
    let g = &mut s.gains;
    let mut changed = false;
    let mut row = |ui: &mut egui::Ui, label: &str, widget: egui::DragValue<'_>, c: Control| {
        changed |= labelled(ui, label, widget.update_while_editing(false), c, h).changed();
        ui.end_row();
    };
    row(
        ui,
        "Kp (1/s)",
        egui::DragValue::new(&mut g.kp_per_s)
            .range(Gains::KP_RANGE_PER_S)
            .speed(1.0),
        Control::Kp,
    );
    row(
        ui,
        "Kd (no unit)",
        egui::DragValue::new(&mut g.kd)
            .range(Gains::KD_RANGE)
            .speed(0.05),
        Control::Kd,
    );
    row(
        ui,
        "Kv (N·m·s/rad)",
        egui::DragValue::new(&mut g.kv_nm_per_rad_s)
            .range(Gains::KV_RANGE_NM_PER_RAD_S)
            .speed(0.1),
        Control::Kv,
    );
    let mut dt_ms = g.sample_period_s * 1e3;
    let dt_range_ms = Gains::SAMPLE_PERIOD_RANGE_S;
    let dt_changed = labelled(
        ui,
        "ΔT (ms)",
        egui::DragValue::new(&mut dt_ms)
            .update_while_editing(false)
            .range(dt_range_ms.start() * 1e3..=dt_range_ms.end() * 1e3)
            .speed(0.05)
            .fixed_decimals(2),
        Control::SamplePeriod,
        h,
    )
    .changed();
    ui.end_row();
    if dt_changed {
        g.sample_period_s = dt_ms * 1e-3;
        changed = true;
    }
    changed |= labelled(
        ui,
        "payload (kg)",
        egui::DragValue::new(&mut s.payload_kg)
            .update_while_editing(false)
            .range(PAYLOAD_RANGE_KG)
            .speed(0.01),
        Control::Payload,
        h,
    )
    .changed();
    ui.end_row();
    // A payload's inertia only once there is a payload (the row would crowd the panel).
    if s.payload_kg <= 0.0 && s.payload_inertia_kgm2 <= 0.0 {
        return changed;
    }
    changed |= labelled(
        ui,
        "payload inertia (kg·m²)",
        egui::DragValue::new(&mut s.payload_inertia_kgm2)
            .update_while_editing(false)
            .range(crate::settings::PAYLOAD_INERTIA_RANGE_KGM2)
            .speed(1e-4)
            .fixed_decimals(4),
        Control::PayloadInertia,
        h,
    )
    .changed();
    ui.end_row();
    changed
}

/// The sampled loop's analysis for the settings, and whether the same gains would be stable
/// with the command on time (asked only when it is one sample late).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityEstimate {
    pub analysis: h4_core::LoopStability,
    pub stable_on_time: bool,
}

/// A warning before Play when the sampled loop will ring, chatter or diverge.
fn stability_ui(ui: &mut egui::Ui, stability: Option<&StabilityEstimate>) {
    let Some(estimate) = stability else {
        return;
    };
    let st = &estimate.analysis;
    let (colour, verdict) = match st.verdict {
        LoopVerdict::Stable => return,
        LoopVerdict::Marginal => (
            AMBER,
            "Barely stable: expect ringing, and chatter at the torque limit",
        ),
        LoopVerdict::Unstable => (
            RED,
            "Unstable: the run will chatter at the torque limit or diverge",
        ),
    };
    let late = match st.timing {
        h4_core::CommandTiming::OnTime => "",
        h4_core::CommandTiming::OneSampleLate => ", with the command one sample late",
    };
    let mut text = format!(
        "{verdict} (|λ| = {:.2} per sample{late}).",
        st.spectral_radius
    );
    // The remedy in view, why on hover: the whole sentence would push the panel's last rows
    // below the fold on a laptop screen.
    if let Some(cause) = &st.cause {
        text.push(' ');
        text.push_str(&crate::app::sentence(&cause.remedy()));
        text.push('.');
    }
    if st.timing == h4_core::CommandTiming::OneSampleLate && estimate.stable_on_time {
        text.push_str(" With the command on time, these gains are stable.");
    }
    let label = ui.add(egui::Label::new(egui::RichText::new(text).color(colour)).wrap());
    if let Some(cause) = &st.cause {
        label.on_hover_text(format!("{}.", crate::app::sentence(&cause.explanation())));
    }
}

/// The paper's four runs, and the window comparing their torques.
pub fn presets_ui(ui: &mut egui::Ui, view: &ControlsView, out: &mut Vec<Command>) {
    ui.horizontal_wrapped(|ui| {
        for (k, p) in Preset::ALL.into_iter().enumerate() {
            let b = ui.button(p.label()).on_hover_text(format!(
                "{} (key {}). Sets controller, Tc and gains; turns torque saturation off, as in the paper.",
                p.description(),
                k + 1
            ));
            if explained(ui, b, Control::PaperRun, view.highlight).clicked() {
                out.push(Command::Preset(p));
            }
        }
        let fig13 = ui.button("Fig. 13");
        if explained(ui, fig13, Control::Fig13, view.highlight).clicked() {
            out.push(Command::ToggleFig13);
        }
    });
}

/// Copy link, the run CSV (at a chosen interval) and the parameters JSON.
pub fn share_ui(ui: &mut egui::Ui, s: &mut Settings, view: &ControlsView, out: &mut Vec<Command>) {
    let h = view.highlight;
    ui.horizontal_wrapped(|ui| {
        let link = ui.button("Copy link");
        if explained(ui, link, Control::CopyLink, h).clicked() {
            out.push(Command::CopyLink);
        }
        let json = ui.button("Params JSON");
        if explained(ui, json, Control::ParamsJson, h).clicked() {
            out.push(Command::ExportJson);
        }
    });
    ui.horizontal(|ui| {
        let csv = ui
            .add_enabled(view.has_sim, egui::Button::new("Run CSV"))
            .on_disabled_hover_text("Needs a run: pick a Dynamic mode under Mode and play.");
        if explained(ui, csv, Control::RunCsv, h).clicked() {
            out.push(Command::ExportCsv);
        }
        let interval = ui.add(
            egui::DragValue::new(&mut s.csv_interval_ms)
                .range(CSV_INTERVAL_RANGE_MS)
                .speed(0.2)
                .fixed_decimals(0)
                .suffix(" ms"),
        );
        explained(ui, interval, Control::CsvInterval, h);
        ui.label("per row");
    });
}

#[cfg(test)]
mod tests {
    use super::share_from_percent;

    #[test]
    fn a_share_is_typed_in_percent() {
        assert_eq!(share_from_percent("12"), Some(0.12));
        assert_eq!(share_from_percent(" 12 % "), Some(0.12));
        assert_eq!(share_from_percent("12%"), Some(0.12));
        assert_eq!(share_from_percent("twelve"), None);
    }
}
