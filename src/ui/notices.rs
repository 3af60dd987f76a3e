//! Messages for the user (bad link, export result, halted run), shown once until dismissed.

use crate::command::Command;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Notice {
    pub text: String,
    /// Something to copy by hand (e.g. a scenario link), shown selectable under the text.
    pub detail: Option<String>,
    pub is_error: bool,
}

impl Notice {
    pub fn info(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            detail: None,
            is_error: false,
        }
    }

    pub fn error(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            detail: None,
            is_error: true,
        }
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
        if notice_ui(ui, n, true) {
            out.push(Command::DismissNotice(i));
        }
    }
}

/// One notice, wrapped to the available width. Returns whether Dismiss was clicked.
pub fn notice_ui(ui: &mut egui::Ui, n: &Notice, dismissable: bool) -> bool {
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
