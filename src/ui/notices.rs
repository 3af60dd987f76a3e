//! Messages for the user (bad link, export result, halted run), shown once until dismissed.

use crate::command::Command;

#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    pub text: String,
    /// Something to copy by hand (e.g. a scenario link), shown selectable under the text.
    pub detail: Option<String>,
    pub is_error: bool,
    /// When it goes away by itself (egui time, s); `None` stays until dismissed.
    pub expires_s: Option<f64>,
}

/// How long a notice about a setting the app changed stays up (s).
pub const FADING_NOTICE_S: f64 = 6.0;

impl Notice {
    pub fn info(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            detail: None,
            is_error: false,
            expires_s: None,
        }
    }

    pub fn error(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            detail: None,
            is_error: true,
            expires_s: None,
        }
    }

    /// A note that the app changed some setting: it goes away by itself at `now_s` +
    /// [`FADING_NOTICE_S`], fading over its last second.
    pub fn fading(text: impl Into<String>, now_s: f64) -> Self {
        Self {
            expires_s: Some(now_s + FADING_NOTICE_S),
            ..Self::info(text)
        }
    }

    pub fn expired(&self, now_s: f64) -> bool {
        self.expires_s.is_some_and(|t| now_s >= t)
    }

    #[must_use]
    pub fn with_detail(mut self, detail: impl Into<String>) -> Self {
        self.detail = Some(detail.into());
        self
    }
}

/// The notices, each with a Dismiss button.
pub fn notices_ui(ui: &mut egui::Ui, notices: &[Notice], out: &mut Vec<Command>) {
    for (i, n) in notices.iter().enumerate() {
        // In its own scope, so one notice's fading does not dim the next.
        if ui.scope(|ui| notice_ui(ui, n, true)).inner {
            out.push(Command::DismissNotice(i));
        }
    }
}

/// One notice, wrapped to the available width. Returns whether Dismiss was clicked.
pub fn notice_ui(ui: &mut egui::Ui, n: &Notice, dismissable: bool) -> bool {
    if let Some(end) = n.expires_s {
        let left = end - ui.ctx().input(|i| i.time);
        ui.set_opacity(left.clamp(0.0, 1.0) as f32);
        ui.ctx()
            .request_repaint_after(web_time::Duration::from_secs_f64(left.clamp(0.02, 0.1)));
    }
    let (fill, stroke) = if n.is_error {
        (
            egui::Color32::from_rgb(90, 30, 30),
            egui::Color32::from_rgb(200, 80, 80),
        )
    } else {
        (
            egui::Color32::from_rgb(30, 55, 80),
            egui::Color32::from_rgb(80, 140, 200),
        )
    };
    let mut dismissed = false;
    egui::Frame::new()
        .fill(fill)
        .stroke(egui::Stroke::new(1.0, stroke))
        .corner_radius(4.0)
        .inner_margin(6.0)
        .show(ui, |ui| {
            ui.set_width(ui.available_width());
            // Button first (right-aligned) so long text wraps instead of pushing it away.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Min), |ui| {
                if dismissable && ui.small_button("Dismiss").clicked() {
                    dismissed = true;
                }
                ui.with_layout(egui::Layout::top_down(egui::Align::Min), |ui| {
                    ui.add(
                        egui::Label::new(egui::RichText::new(&n.text).color(egui::Color32::WHITE))
                            .wrap(),
                    );
                    if let Some(detail) = &n.detail {
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(detail)
                                    .monospace()
                                    .color(egui::Color32::WHITE),
                            )
                            .wrap()
                            .selectable(true),
                        );
                    }
                });
            });
        });
    dismissed
}
