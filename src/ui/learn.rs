//! The "Learn" card: the current lesson step's text, its task and whether it is done, and
//! buttons to move through the lessons (content in [`crate::lessons`]).

use egui::{Color32, RichText};

use crate::command::Command;
use crate::lessons::{self, LessonState, TaskStatus, LESSONS};
use crate::settings::LessonProgress;

const GREEN: Color32 = Color32::from_rgb(110, 210, 120);
const AMBER: Color32 = Color32::from_rgb(235, 180, 70);

/// The card for `progress`; `state` is what the task checks (None when nothing is drawn).
pub fn learn_ui(
    ui: &mut egui::Ui,
    progress: LessonProgress,
    state: Option<&LessonState<'_>>,
    out: &mut Vec<Command>,
) {
    let Some((lesson, step)) = lessons::lesson_step(progress) else {
        return;
    };
    egui::Frame::group(ui.style())
        .fill(Color32::from_rgb(28, 40, 52))
        .show(ui, |ui| {
            ui.set_width(ui.available_width());
            ui.horizontal(|ui| {
                lesson_picker(ui, progress, out);
                if ui
                    .small_button("Close")
                    .on_hover_text("Leave the lesson: back to the scene from before it")
                    .clicked()
                {
                    out.push(Command::OpenLesson(None));
                }
            });
            ui.label(
                RichText::new(format!(
                    "{} · step {} of {}",
                    lesson.title,
                    progress.step + 1,
                    lesson.steps.len()
                ))
                .strong(),
            );
            ui.add(egui::Label::new(RichText::new(step.text).size(15.0)).wrap());
            if let Some(task) = &step.task {
                ui.add_space(4.0);
                ui.add(
                    egui::Label::new(RichText::new(format!("Task: {}", task.prompt)).strong())
                        .wrap(),
                );
                match state.map(|s| (task.check)(s)) {
                    Some(TaskStatus::Correct) => {
                        ui.colored_label(GREEN, format!("Correct! {}", task.success));
                    }
                    Some(TaskStatus::Feedback(text)) => {
                        ui.colored_label(AMBER, text);
                    }
                    _ => {
                        ui.collapsing("Hint", |ui| {
                            ui.add(egui::Label::new(task.hint).wrap());
                        });
                    }
                }
            }
            ui.horizontal(|ui| {
                let back = lessons::previous_step(progress);
                if ui
                    .add_enabled(back.is_some(), egui::Button::new("< Back"))
                    .clicked()
                {
                    out.push(Command::OpenLesson(back));
                }
                let next = lessons::next_step(progress).or_else(|| first_of(progress.lesson + 1));
                let label = if lessons::next_step(progress).is_some() {
                    "Next >"
                } else {
                    "Next lesson >"
                };
                if ui
                    .add_enabled(next.is_some(), egui::Button::new(label))
                    .clicked()
                {
                    out.push(Command::OpenLesson(next));
                }
                if ui
                    .button("Set the scene again")
                    .on_hover_text("Put the camera, target and views back as this step starts")
                    .clicked()
                {
                    out.push(Command::OpenLesson(Some(progress)));
                }
            });
        });
}

fn first_of(lesson: usize) -> Option<LessonProgress> {
    lessons::clamp_progress(LessonProgress { lesson, step: 0 })
}

fn lesson_picker(ui: &mut egui::Ui, progress: LessonProgress, out: &mut Vec<Command>) {
    // The number only: the title is on the line below, where it wraps. (A title in the box
    // widened the panel to fit it, by a different amount for each lesson.)
    let selected = format!("Lesson {} of {}", progress.lesson + 1, LESSONS.len());
    egui::ComboBox::from_id_salt("lesson_picker")
        .selected_text(&selected)
        .show_ui(ui, |ui| {
            for (i, lesson) in LESSONS.iter().enumerate() {
                let text = format!("{}. {}", i + 1, lesson.title);
                if ui.selectable_label(i == progress.lesson, text).clicked() {
                    out.push(Command::OpenLesson(first_of(i)));
                }
            }
        })
        .response
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::ComboBox, true, &selected));
}
