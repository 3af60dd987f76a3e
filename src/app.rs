//! The eframe application: layout and wiring between panels, the robot and the 3D view.

use crate::robot_points::RobotPoints;
use crate::robot_scene;
use crate::settings::Settings;
use crate::view3d::{self, Scene};

/// The H4 simulator app. Settings persist; everything else is runtime state.
#[derive(Debug)]
pub struct H4App {
    settings: Settings,
    /// Whether a wgpu renderer (and so the 3D view) is available.
    gpu: bool,
    /// Backend description shown in the status bar, e.g. "Gl · ANGLE (SwiftShader) · 4× MSAA".
    backend: String,
    robot: RobotPoints,
}

impl H4App {
    /// Called once by eframe before the first frame.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let settings = cc
            .storage
            .and_then(|s| eframe::get_value::<Settings>(s, eframe::APP_KEY))
            .unwrap_or_default();
        // Dark panels frame the dark 3D view better than the light default.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let mut app = Self::headless(settings);
        if let Some(render_state) = cc.wgpu_render_state.as_ref() {
            let samples = view3d::install(render_state);
            let info = render_state.adapter.get_info();
            app.gpu = true;
            app.backend = if info.name.is_empty() {
                format!("{:?} · {samples}× MSAA", info.backend)
            } else {
                format!("{:?} · {} · {samples}× MSAA", info.backend, info.name)
            };
            log::info!("3D view on {}", app.backend);
        }
        app
    }

    /// An app without a GPU (the 3D view shows a note): for tests and headless use.
    pub fn headless(settings: Settings) -> Self {
        Self {
            settings,
            gpu: false,
            backend: "no GPU renderer".to_owned(),
            robot: RobotPoints::stand_in_home(),
        }
    }

    /// Current settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The whole UI; separate from [`eframe::App::ui`] so tests can drive it without a frame.
    pub fn ui_contents(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("top_bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.heading("H4 simulator");
                ui.separator();
                if ui.button("Reset view").clicked() {
                    self.settings.camera.reset();
                }
            });
        });
        egui::Panel::bottom("status_bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new(&self.backend).small().weak());
            });
        });
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(260.0)
            .show(ui, |ui| {
                ui.label("Stand-in home pose: x = 0, y = 0, z = −0.52 m, α = 0°.");
                ui.label("Left drag: orbit · right drag: pan · wheel: zoom · double click: reset.");
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let mut scene = Scene::default();
                robot_scene::add_floor(&mut scene);
                robot_scene::add_robot(&mut scene, &self.robot);
                view3d::view_ui(ui, &mut self.settings.camera, &scene, self.gpu);
            });
    }
}

impl eframe::App for H4App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui_contents(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.settings);
    }
}
