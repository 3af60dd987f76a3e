//! Messages for the user (bad link, export result, halted run), shown once until dismissed.

use crate::command::Command;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Notice {
    pub text: String,
    pub is_error: bool,
}

impl Notice {
    pub fn info(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            is_error: false,
        }
    }

    pub fn error(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            is_error: true,
        }
    }
}

pub fn notices_ui(ui: &mut egui::Ui, notices: &[Notice], out: &mut Vec<Command>) {
    for (i, n) in notices.iter().enumerate() {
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
        egui::Frame::new()
            .fill(fill)
            .stroke(egui::Stroke::new(1.0, stroke))
            .corner_radius(4.0)
            .inner_margin(6.0)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.label(egui::RichText::new(&n.text).color(egui::Color32::WHITE));
                    if ui.small_button("Dismiss").clicked() {
                        out.push(Command::DismissNotice(i));
                    }
                });
            });
    }
}
