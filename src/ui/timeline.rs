//! The timeline under the plots: scrub the recorded run, play it back at its own speed, and
//! draw the desired robot as a ghost with the error magnified.

use crate::command::Command;
use crate::help::Control;
use crate::replay::Replay;
use crate::settings::{Settings, PATH_ERROR_SCALES, REPLAY_SPEEDS};

/// What the timeline shows.
#[derive(Clone, Copy, Debug)]
pub struct TimelineView {
    /// First and last recorded instants (s), when anything is recorded.
    pub span: Option<(f64, f64)>,
    /// The replay cursor, when looking back.
    pub replay: Option<Replay>,
    /// The live run's time (s).
    pub live_t_s: f64,
}

/// Where the timeline's widgets were drawn (for the browser test).
#[derive(Clone, Copy, Debug, Default)]
pub struct TimelineRects {
    pub slider: Option<egui::Rect>,
    pub ghost: Option<egui::Rect>,
}

/// One row.
pub fn timeline_ui(
    ui: &mut egui::Ui,
    view: TimelineView,
    s: &mut Settings,
    out: &mut Vec<Command>,
) -> TimelineRects {
    ui.horizontal(|ui| {
        // As low as the status text beside it: the row is the window's bottom line, and on a
        // short screen every point of height goes to the plots.
        let spacing = ui.spacing_mut();
        spacing.interact_size.y = 16.0;
        spacing.button_padding.y = 0.0;
        let Some((first, last)) = view.span else {
            ui.weak("Timeline: play to record a run, then drag here to look back at it.");
            return TimelineRects {
                slider: None,
                ghost: Some(ghost_ui(ui, s)),
            };
        };
        let replaying = view.replay.is_some_and(|r| r.playing);
        let label = if replaying { "Pause replay" } else { "Replay" };
        if ui
            .button(label)
            .on_hover_text(Control::Replay.tooltip())
            .clicked()
        {
            out.push(Command::ToggleReplay);
        }
        // Live, the cursor rests at the newest record (the live clock may be a step ahead).
        let mut t = view
            .replay
            .map_or(view.live_t_s, |r| r.t_s)
            .clamp(first, last.max(first));
        // Room for the speed, ghost and scale controls after the slider.
        let rest = 430.0;
        ui.spacing_mut().slider_width = (ui.available_width() - rest).max(80.0);
        let slider = ui
            .add(
                egui::Slider::new(&mut t, first..=last.max(first))
                    .text("t (s)")
                    .fixed_decimals(3),
            )
            .on_hover_text(Control::Timeline.tooltip());
        // Only the user moves the cursor (not egui rounding a value it shows).
        let touched = slider.dragged() || slider.clicked() || slider.has_focus();
        if slider.changed() && touched {
            out.push(Command::Scrub(t));
        }
        speed_ui(ui, s);
        let ghost = ghost_ui(ui, s);
        if view.replay.is_some()
            && ui
                .button("Live")
                .on_hover_text("Leave the recording and show the live run")
                .clicked()
        {
            out.push(Command::LeaveReplay);
        }
        TimelineRects {
            slider: Some(slider.rect),
            ghost: Some(ghost),
        }
    })
    .inner
}

fn speed_ui(ui: &mut egui::Ui, s: &mut Settings) {
    egui::ComboBox::from_id_salt("replay_speed")
        .selected_text(format!("×{}", s.replay_speed))
        .width(56.0)
        .show_ui(ui, |ui| {
            for v in REPLAY_SPEEDS {
                ui.selectable_value(&mut s.replay_speed, v, format!("×{v}"));
            }
        })
        .response
        .on_hover_text(Control::ReplaySpeed.tooltip());
}

/// "Desired ghost" and the error scale it shares with the x–z plot; returns the checkbox's
/// rectangle.
fn ghost_ui(ui: &mut egui::Ui, s: &mut Settings) -> egui::Rect {
    let checkbox = ui
        .checkbox(&mut s.desired_ghost, "Desired ghost, error ×")
        .on_hover_text(Control::DesiredGhost.tooltip());
    egui::ComboBox::from_id_salt("ghost_error_scale")
        .selected_text(s.path_error_scale.to_string())
        .width(48.0)
        .show_ui(ui, |ui| {
            for k in PATH_ERROR_SCALES {
                ui.selectable_value(&mut s.path_error_scale, k, k.to_string());
            }
        })
        .response
        .on_hover_text(Control::PathErrorScale.tooltip());
    checkbox.rect
}
