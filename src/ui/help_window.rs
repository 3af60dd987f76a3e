//! The help window: about the H4 (its parts, the paper's equations, each with the controls it
//! governs), the keyboard shortcuts, a glossary of the read-outs, and what the model leaves out.

use crate::command::Command;
use crate::help::{ABOUT_H4, GLOSSARY, MODEL_LIMITS_INTRO};
use crate::shortcuts::{LEAVE_PRESENTATION_KEY, SHORTCUTS, ZOOM_KEYS};

/// The window's tabs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HelpTab {
    #[default]
    AboutH4,
    Keys,
    Glossary,
    ModelLimits,
}

impl HelpTab {
    const ALL: [Self; 4] = [Self::AboutH4, Self::Keys, Self::Glossary, Self::ModelLimits];

    fn label(self) -> &'static str {
        match self {
            Self::AboutH4 => "About the H4",
            Self::Keys => "Keys",
            Self::Glossary => "Glossary",
            Self::ModelLimits => "Model limits",
        }
    }
}

/// Whether the window is open and on which tab.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HelpState {
    pub open: bool,
    pub tab: HelpTab,
}

/// The help window's width (points), narrower only on a screen narrower than that.
const HELP_WIDTH: f32 = 560.0;

pub fn help_window_ui(
    ctx: &egui::Context,
    bounds: egui::Rect,
    state: &mut HelpState,
    out: &mut Vec<Command>,
) {
    let mut open = state.open;
    // One width for every tab (each wraps its text to it), so the window does not jump when
    // the tab changes; its height is the user's.
    let width = HELP_WIDTH.min(bounds.width() - 24.0);
    egui::Window::new("Help")
        .open(&mut open)
        .collapsible(false)
        .resizable([false, true])
        .min_width(width)
        .max_width(width)
        .default_height(560.0)
        .default_pos(bounds.center_top() + egui::vec2(-width / 2.0, 16.0))
        .constrain_to(bounds)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                for tab in HelpTab::ALL {
                    ui.selectable_value(&mut state.tab, tab, tab.label());
                }
            });
            ui.separator();
            egui::ScrollArea::vertical().show(ui, |ui| match state.tab {
                HelpTab::AboutH4 => about_ui(ui, out),
                HelpTab::Keys => keys_ui(ui),
                HelpTab::Glossary => glossary_ui(ui),
                HelpTab::ModelLimits => limits_ui(ui),
            });
        });
    state.open = open;
}

/// Each topic: its text, its equations, and buttons pointing at the controls it governs.
fn about_ui(ui: &mut egui::Ui, out: &mut Vec<Command>) {
    for section in ABOUT_H4 {
        ui.add_space(6.0);
        ui.strong(section.title);
        ui.label(section.body);
        for equation in section.equations {
            ui.label(egui::RichText::new(*equation).size(16.0).monospace());
        }
        if !section.controls.is_empty() {
            ui.horizontal_wrapped(|ui| {
                ui.weak("Set with:");
                for &control in section.controls {
                    if ui
                        .small_button(control.label())
                        .on_hover_text(control.tooltip())
                        .clicked()
                    {
                        out.push(Command::ShowControl(control));
                    }
                }
            });
        }
    }
}

fn keys_ui(ui: &mut egui::Ui) {
    ui.label("Keys act when no text field is being edited.");
    egui::Grid::new("help_keys").striped(true).show(ui, |ui| {
        for s in &SHORTCUTS {
            ui.monospace(s.keys);
            ui.add(egui::Label::new(s.description()).wrap());
            ui.end_row();
        }
        ui.monospace(LEAVE_PRESENTATION_KEY);
        ui.label("Leave presentation mode");
        ui.end_row();
        ui.monospace(ZOOM_KEYS);
        ui.label("Text size (in the browser, its own zoom, which the app follows)");
        ui.end_row();
    });
    ui.add_space(6.0);
    ui.label("Mouse: drag the view to orbit, wheel to zoom, drag the green sphere to move the target (the yellow knob for height, the wheel over it for α).");
}

fn glossary_ui(ui: &mut egui::Ui) {
    egui::Grid::new("help_glossary")
        .striped(true)
        .num_columns(2)
        .show(ui, |ui| {
            for term in GLOSSARY {
                ui.strong(term.name);
                ui.add(egui::Label::new(term.meaning).wrap());
                ui.end_row();
            }
        });
}

fn limits_ui(ui: &mut egui::Ui) {
    ui.label(MODEL_LIMITS_INTRO);
    for limit in &h4_core::MODEL_LIMITS {
        ui.add_space(6.0);
        ui.strong(limit.title);
        ui.label(limit.explanation);
    }
}
