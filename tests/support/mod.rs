//! Shared harness for the app's interaction tests (no GPU: the 3D view shows a note).

use egui_kittest::Harness;
use h4_sim::H4App;

/// A harness running the app's logic and UI each frame, as eframe would.
pub fn harness(app: H4App) -> Harness<'static, H4App> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        // The app's fonts, as `H4App::new` installs them (egui bundles none: Cargo.toml).
        .with_context_setup(h4_sim::fonts::install)
        .build_ui_state(
            |ui, app: &mut H4App| {
                app.tick(ui.ctx());
                app.ui_contents(ui);
            },
            app,
        )
}

/// Runs frames until `t_s` has been simulated (the run must be playing).
#[allow(dead_code)] // not every test binary plays a run
pub fn run_until_simulated(h: &mut Harness<'static, H4App>, t_s: f64) {
    let mut frames = 0;
    while h.state().sim_time_s() < t_s {
        h.run_steps(1);
        frames += 1;
        assert!(frames < 10_000, "stuck at t = {}", h.state().sim_time_s());
    }
}
