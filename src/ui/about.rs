//! "About the model": what the simulated H4 leaves out, from the core's list.

use h4_core::MODEL_LIMITS;

/// The window, while `open` is true (its close button clears it).
pub fn about_model_ui(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("About the model")
        .open(open)
        .collapsible(false)
        .resizable(true)
        .default_width(480.0)
        .default_height(560.0)
        .default_pos(ctx.content_rect().center_top() + egui::vec2(-240.0, 48.0))
        .show(ctx, |ui| {
            ui.label(
                "The robot, its dynamics and its three controllers follow Choi et al., \
                 ICRA 2003. What the simulation simplifies:",
            );
            egui::ScrollArea::vertical().show(ui, |ui| {
                for limit in &MODEL_LIMITS {
                    ui.add_space(6.0);
                    ui.strong(limit.title);
                    ui.label(limit.explanation);
                }
            });
        });
}
