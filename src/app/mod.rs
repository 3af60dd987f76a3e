//! The eframe application: layout, and applying the UI's commands to the simulation.

use glam::DVec4;
use h4_core::{Params, PlatePose, PlateTrajectory, Robot, SingularityMeasures};

use crate::clipboard::{self, CopyOutcome, PendingCopy};
use crate::command::Command;
use crate::e2e::{Reporter, UiState, WidgetRects};
use crate::error::{describe, ExportError, TargetError};
use crate::frame_clock::FrameClock;
use crate::robot_scene::{self, HEIGHT_HANDLE_OFFSET_M, HEIGHT_HANDLE_RADIUS_M, TARGET_RADIUS_M};
use crate::runner::Runner;
use crate::settings::{Mode, Settings, TARGET_BOUNDS};
use crate::target::{self, KinematicState};
use crate::ui::{self, Notice};
use crate::view3d::{self, Handle, Scene, ViewResponse};
use crate::workspace_view::WorkspaceView;
use crate::{export, link};

/// The H4 simulator app. Settings persist; everything else is runtime state.
#[derive(Debug)]
pub struct H4App {
    settings: Settings,
    /// The default-geometry robot, for kinematics and drawing.
    robot: Option<Robot>,
    kinematic: Option<KinematicState>,
    runner: Runner,
    /// Why the target cannot be reached, if it cannot.
    target_error: Option<TargetError>,
    notices: Vec<Notice>,
    commands: Vec<Command>,
    gpu: bool,
    /// Backend description shown in the status bar, e.g. "Gl · ANGLE (SwiftShader) · 4× MSAA".
    backend: String,
    reporter: Reporter,
    /// A scenario link being copied to the clipboard (the browser answers later).
    pending_copy: Option<(PendingCopy, String)>,
    /// The "About the model" window is open.
    show_about: bool,
    /// The app's own CPU time per frame.
    frame_clock: FrameClock,
    /// The workspace slice through the target (kinematic mode, when shown).
    workspace: WorkspaceView,
    map_texture: ui::MapTexture,
    /// Every assembly mode of the drawn motor angles (when shown), for those angles.
    assembly: Option<(
        DVec4,
        Result<h4_core::AssemblyModes, h4_core::AssemblyError>,
    )>,
    /// Which assembly mode is drawn solid (the robot's own when out of range).
    assembly_pick: usize,
}

/// Time a frame may spend on the workspace slice.
const WORKSPACE_BUDGET: web_time::Duration = web_time::Duration::from_micros(1500);
/// Drawn size of the ellipsoids: metres per (m/s per rad/s) and per (N per N·m).
const VELOCITY_ELLIPSOID_SCALE: f64 = 0.4;
const FORCE_ELLIPSOID_SCALE: f64 = 0.02;

impl H4App {
    /// Called once by eframe before the first frame.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        // Dark panels frame the dark 3D view better than the light default.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let stored = cc.storage.and_then(Settings::load).unwrap_or_default();
        let link = page_link();
        let mut app = Self::from_link(stored, link.as_deref());
        if link.is_some_and(|l| !l.trim_start_matches('#').is_empty()) {
            // Read once: from now on the settings persist as usual, so a reload keeps the
            // user's changes instead of reapplying the link (or its error notice).
            clear_page_link();
        }
        app.reporter = Reporter::from_environment();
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
        let mut settings = settings.sanitized();
        // A stored lesson that no longer exists is dropped, a stale step pulled back.
        settings.lesson = settings.lesson.and_then(crate::lessons::clamp_progress);
        let robot = Robot::new(Params::default()).ok();
        let kinematic = robot
            .as_ref()
            .and_then(|r| KinematicState::new(r, settings.target, settings.working_mode));
        let mut app = Self {
            settings,
            robot,
            kinematic,
            runner: Runner::default(),
            target_error: None,
            notices: Vec::new(),
            commands: Vec::new(),
            gpu: false,
            backend: "no GPU renderer".to_owned(),
            reporter: Reporter::default(),
            pending_copy: None,
            show_about: false,
            frame_clock: FrameClock::default(),
            workspace: WorkspaceView::default(),
            map_texture: ui::MapTexture::default(),
            assembly: None,
            assembly_pick: 0,
        };
        if app.robot.is_none() {
            app.notices
                .push(Notice::error("The default robot parameters are invalid."));
        }
        app.runner.rebuild(&app.settings, None);
        app.refresh_target();
        app
    }

    /// Starts from stored settings, overridden by a scenario link (the URL fragment) if any.
    /// A link that cannot be read loads the defaults and says so.
    pub fn from_link(stored: Settings, link: Option<&str>) -> Self {
        let link = link
            .map(str::trim)
            .filter(|l| !l.trim_start_matches('#').is_empty());
        let Some(link) = link else {
            return Self::headless(stored);
        };
        match link::decode(link, &stored) {
            Ok(settings) => Self::headless(settings),
            Err(e) => {
                let defaults = Settings {
                    camera: stored.camera,
                    ..Settings::default()
                };
                let mut app = Self::headless(defaults);
                app.notices.push(Notice::error(format!(
                    "This link could not be used ({e}); the default scenario is loaded instead."
                )));
                app
            }
        }
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn notices(&self) -> &[Notice] {
        &self.notices
    }

    pub fn target_error(&self) -> Option<&TargetError> {
        self.target_error.as_ref()
    }

    pub fn sim_time_s(&self) -> f64 {
        self.runner.time_s()
    }

    pub fn is_playing(&self) -> bool {
        self.runner.playing
    }

    /// Samples held by the live plots.
    pub fn plot_points(&self) -> usize {
        self.runner.history.len()
    }

    /// Why the simulation stopped or could not start, if it did.
    pub fn sim_error(&self) -> Option<&h4_core::SimError> {
        self.runner.error.as_ref()
    }

    /// Motor angles drawn now.
    pub fn drawn_theta(&self) -> Option<DVec4> {
        self.displayed().map(|d| d.0)
    }

    /// In kinematic mode, the arm stop the drawn pose breaks (other working modes only).
    pub fn beyond_stops(&self) -> Option<h4_core::IkError> {
        if self.settings.mode.is_dynamic() {
            return None;
        }
        self.kinematic.as_ref()?.last_good.beyond_stops
    }

    /// Motor angles and plate pose of the configuration drawn now.
    fn displayed(&self) -> Option<(DVec4, PlatePose)> {
        if self.settings.mode.is_dynamic() {
            let s = self.runner.sim()?.state();
            Some((s.theta, s.pose))
        } else {
            let k = self.kinematic.as_ref()?;
            Some((k.last_good.theta, k.last_good.pose))
        }
    }

    /// Advances the simulation by this frame's wall time. Called before the UI is built, never
    /// while painting.
    pub fn tick(&mut self, ctx: &egui::Context) {
        self.frame_clock.start();
        let dt = ctx.input(|i| f64::from(i.stable_dt));
        self.runner.frame(dt, &self.settings);
        if self.runner.playing {
            ctx.request_repaint();
        }
        self.update_assembly_modes();
        if self.settings.mode == Mode::Kinematic && self.settings.views.workspace {
            if let Some(robot) = self.robot.as_ref() {
                self.workspace.update(
                    robot,
                    &self.settings.target,
                    self.settings.working_mode,
                    WORKSPACE_BUDGET,
                );
                if self.workspace.slice().is_some_and(|s| !s.is_complete()) {
                    ctx.request_repaint();
                }
            }
        }
    }

    /// The whole UI; separate from [`eframe::App::ui`] so tests can drive it without a frame.
    pub fn ui_contents(&mut self, ui: &mut egui::Ui) {
        self.poll_copy();
        let mut widgets = WidgetRects::default();
        let mut out = core::mem::take(&mut self.commands);
        // The panels are not filled: the frame is cleared to their colour instead (see
        // `clear_color`). A software rasteriser (SwiftShader) spends about as long on each pixel
        // egui fills as on a whole clear, and the panels cover most of the window.
        ui.visuals_mut().panel_fill = egui::Color32::TRANSPARENT;
        self.top_bar_ui(ui);
        self.status_bar_ui(ui);
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let view = ui::ControlsView {
                        playing: self.runner.playing,
                        time_s: self.runner.time_s(),
                        has_sim: self.runner.sim().is_some(),
                        max_torque_nm: self.limits().max_torque_nm,
                    };
                    let rects = ui::controls_ui(ui, &mut self.settings, view, &mut out);
                    widgets.play = rects.play;
                    widgets.pause = rects.pause;
                    widgets.reset = rects.reset;
                    ui.separator();
                    let displayed = self.displayed();
                    let measures = self.measures(displayed);
                    let view = ui::TargetView {
                        target_error: self.target_error.as_ref(),
                        beyond_stops: self.beyond_stops(),
                        theta: displayed.map(|d| d.0),
                        pose: displayed.map(|d| d.1),
                        measures,
                    };
                    ui::target_ui(ui, &mut self.settings.target, view, &mut out);
                });
            });
        if self.settings.mode.is_dynamic() {
            self.metrics_panel_ui(ui);
            self.plots_panel_ui(ui);
        } else {
            let rects = self.kinematics_panel_ui(ui, &mut out);
            widgets.leg3_mode = rects.leg3_mode;
            widgets.workspace_toggle = rects.workspace_toggle;
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let (scene, handles) = self.build_scene();
                let response =
                    view3d::view_ui(ui, &mut self.settings.camera, &scene, &handles, self.gpu);
                widgets.view3d = Some(response.rect);
                widgets.target_handle = self.target_rect(&response);
                self.label_legs(ui, &response);
                self.handle_view(&response, &mut out);
                self.notices_over_view(ui, response.rect, &mut out);
            });
        ui::about_model_ui(ui.ctx(), &mut self.show_about);
        for command in out {
            self.apply(command, ui.ctx());
        }
        let (plate, _) = self
            .displayed()
            .map_or((PlatePose::default(), ()), |d| (d.1, ()));
        self.reporter.frame(
            ui.ctx(),
            &UiState {
                sim_time_s: self.runner.time_s(),
                playing: self.runner.playing,
                plot_points: self.runner.history.len(),
                plate,
                target: self.settings.target,
                frame_cpu_ms: self.frame_clock.median_ms(),
                mode: self.settings.mode.name(),
                working_mode: self.settings.working_mode.index(),
                theta: self.displayed().map_or([f64::NAN; 4], |d| d.0.to_array()),
                target_error: self.target_error.is_some(),
                workspace_outline: if self.settings.views.workspace {
                    self.workspace.outline().len()
                } else {
                    0
                },
                widgets,
            },
        );
        self.frame_clock.stop();
    }

    fn measures(&self, displayed: Option<(DVec4, PlatePose)>) -> Option<SingularityMeasures> {
        let (theta, pose) = displayed?;
        let robot = self.robot.as_ref()?;
        Some(robot.configuration(theta, &pose).singularity_measures())
    }

    /// Solves for every assembly mode when the drawn motor angles changed (kinematic mode, when
    /// shown); the pick goes back to the robot's own pose.
    fn update_assembly_modes(&mut self) {
        let wanted = self.settings.mode == Mode::Kinematic && self.settings.views.assembly_modes;
        let theta = self.displayed().map(|d| d.0);
        let (Some(robot), Some(theta), true) = (self.robot.as_ref(), theta, wanted) else {
            self.assembly = None;
            return;
        };
        if self.assembly.as_ref().is_some_and(|(t, _)| *t == theta) {
            return;
        }
        let modes = robot.assembly_modes(theta);
        self.assembly_pick = modes
            .as_ref()
            .ok()
            .and_then(h4_core::AssemblyModes::working_index)
            .unwrap_or(0);
        self.assembly = Some((theta, modes));
    }

    /// Index of the assembly mode drawn solid.
    pub fn assembly_pick(&self) -> usize {
        self.assembly_pick
    }

    /// How many assembly modes the drawn motor angles have, when they are shown.
    pub fn assembly_mode_count(&self) -> Option<usize> {
        self.assembly
            .as_ref()?
            .1
            .as_ref()
            .ok()
            .map(h4_core::AssemblyModes::len)
    }

    /// The kinematics panel on the right (kinematic mode).
    fn kinematics_panel_ui(
        &mut self,
        ui: &mut egui::Ui,
        out: &mut Vec<Command>,
    ) -> ui::KinematicsRects {
        let Some(robot) = self.robot.as_ref() else {
            return ui::KinematicsRects::default();
        };
        let configuration = self
            .displayed()
            .map(|(theta, pose)| robot.configuration(theta, &pose));
        let assembly_mode_count = self.assembly_mode_count();
        egui::Panel::right("kinematics")
            .resizable(true)
            .default_size(300.0)
            .min_size(260.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .show(ui, |ui| {
                        if let Some(progress) = self.settings.lesson {
                            let state =
                                configuration.as_ref().map(|c| crate::lessons::LessonState {
                                    robot,
                                    configuration: c,
                                    settings: &self.settings,
                                    assembly_mode_count,
                                });
                            ui::learn_ui(ui, progress, state.as_ref(), out);
                            ui.separator();
                        }
                        let view = ui::KinematicsView {
                            assembly: self.assembly.as_ref().map(|(_, m)| m),
                            assembly_pick: self.assembly_pick,
                            configuration: configuration.as_ref(),
                            workspace: &self.workspace,
                            target: self.settings.target,
                        };
                        ui::kinematics_ui(ui, &mut self.settings, &view, &mut self.map_texture, out)
                    })
                    .inner
            })
            .inner
    }

    /// Notices float over the top of the 3D view, so they never shrink it.
    fn notices_over_view(&self, ui: &mut egui::Ui, view: egui::Rect, out: &mut Vec<Command>) {
        let area = egui::Rect::from_min_size(
            view.min + egui::vec2(8.0, 8.0),
            egui::vec2((view.width() - 16.0).min(560.0), view.height() - 16.0),
        );
        let mut overlay = ui.new_child(
            egui::UiBuilder::new()
                .max_rect(area)
                .layout(egui::Layout::top_down(egui::Align::Min)),
        );
        if let Some(err) = &self.runner.error {
            let notice = Notice::error(format!("{}. Press Reset.", sentence(&describe(err))));
            ui::notice_ui(&mut overlay, &notice, false);
        }
        ui::notices_ui(&mut overlay, &self.notices, out);
    }

    /// Leg numbers beside the motors, over the 3D view.
    fn label_legs(&self, ui: &egui::Ui, response: &ViewResponse) {
        let Some(robot) = self.robot.as_ref() else {
            return;
        };
        let painter = ui.painter_at(response.rect);
        for (i, leg) in robot.legs().iter().enumerate() {
            let at = (leg.motor_in_base * 1.35 + glam::DVec3::new(0.0, 0.0, 0.06)).as_vec3();
            if let Some(p) = self.settings.camera.project(response.rect, at) {
                painter.text(
                    p,
                    egui::Align2::CENTER_CENTER,
                    format!("{}", i + 1),
                    egui::FontId::proportional(18.0),
                    egui::Color32::from_rgb(235, 235, 240),
                );
            }
        }
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("top_bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.heading("H4 simulator");
                ui.separator();
                ui.label(self.settings.mode.label());
                ui.separator();
                if ui.button("Reset view").clicked() {
                    self.settings.camera.reset();
                }
                let learning = self.settings.lesson.is_some();
                if ui
                    .selectable_label(learning, "Learn")
                    .on_hover_text(
                        "Short guided lessons on the H4's kinematics, with tasks the app checks",
                    )
                    .clicked()
                {
                    let open = if learning {
                        None
                    } else {
                        Some(h4_sim_first_lesson())
                    };
                    self.commands.push(Command::OpenLesson(open));
                }
                if ui
                    .button("About the model")
                    .on_hover_text("What the simulation simplifies or leaves out")
                    .clicked()
                {
                    self.show_about = !self.show_about;
                }
            });
        });
    }

    fn status_bar_ui(&self, ui: &mut egui::Ui) {
        egui::Panel::bottom("status_bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new(&self.backend).small().weak());
                if let Some(ms) = self.frame_clock.median_ms() {
                    ui.separator();
                    ui.label(egui::RichText::new(format!("frame CPU: {ms:.1} ms")).small().weak())
                        .on_hover_text("The app's own time per frame (logic, UI, plots, scene), median of the last 60 frames; drawing on the GPU is not in it");
                }
                if self.settings.mode.is_dynamic() {
                    ui.separator();
                    let cost_ms = self.runner.cost_per_sim_s * 1e3;
                    let mut text = if cost_ms > 0.0 {
                        format!("simulation: {cost_ms:.1} ms per simulated s")
                    } else {
                        "simulation: not run yet".to_owned()
                    };
                    if let Some(ratio) = self.runner.speed_ratio().filter(|r| *r < 0.95) {
                        text.push_str(&format!(
                            " · running at {:.0} % of the requested speed",
                            ratio * 100.0
                        ));
                    }
                    ui.label(egui::RichText::new(text).small().weak());
                }
            });
        });
    }

    /// The robot's limits (the defaults when there is no robot).
    fn limits(&self) -> h4_core::Limits {
        self.robot
            .as_ref()
            .map(|r| r.params().limits.clone())
            .unwrap_or_default()
    }

    fn metrics_panel_ui(&self, ui: &mut egui::Ui) {
        let max_torque = self.limits().max_torque_nm;
        // A minimum width that fits the figures, so the panel does not widen (and squeeze the
        // plots) when the first cycle completes.
        egui::Panel::right("metrics")
            .resizable(true)
            .default_size(240.0)
            .min_size(240.0)
            .show(ui, |ui| {
                ui::metrics_ui(ui, &self.runner.metrics, max_torque);
            });
    }

    fn plots_panel_ui(&mut self, ui: &mut egui::Ui) {
        let limits = self.limits();
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(250.0)
            .min_size(170.0)
            .show(ui, |ui| {
                // Fill the panel: it stores the size of its contents, so contents a few points
                // short of it would shrink it a little every frame.
                ui.set_min_height(ui.available_height());
                ui.horizontal(|ui| {
                    ui.checkbox(&mut self.settings.overlay_previous, "Overlay previous run");
                    ui.add(
                        egui::Slider::new(&mut self.settings.plot_window_s, 0.2..=20.0)
                            .logarithmic(true)
                            .text("window (s)"),
                    );
                });
                let view = ui::PlotsView {
                    history: &self.runner.history,
                    previous: self
                        .settings
                        .overlay_previous
                        .then_some(self.runner.previous.as_ref())
                        .flatten(),
                    window_s: self.settings.plot_window_s,
                    follow: self.runner.playing,
                    max_torque_nm: limits.max_torque_nm,
                    rated_speed_rad_s: limits.rated_speed_rad_s,
                };
                ui::plots_ui(ui, view);
            });
    }

    fn build_scene(&self) -> (Scene, Vec<Handle>) {
        let mut scene = Scene::default();
        robot_scene::add_floor(&mut scene);
        if let (Some(robot), Some((theta, pose))) = (self.robot.as_ref(), self.displayed()) {
            let pose = self
                .add_assembly_ghosts(&mut scene, robot, theta)
                .unwrap_or(pose);
            let rod_spacing_m = robot.params().geometry.rod_spacing_m;
            let kinematic = self.settings.mode == Mode::Kinematic;
            let configuration = robot.configuration(theta, &pose);
            let tint = kinematic
                .then(|| robot_scene::SingularityTint::of(&configuration.singularity_measures()));
            robot_scene::add_robot(
                &mut scene,
                &robot.points(theta, &pose),
                rod_spacing_m,
                tint.as_ref(),
            );
            if kinematic {
                self.add_kinematics_overlays(&mut scene, &configuration);
            }
        }
        let mut handles = Vec::new();
        if let Some(sim) = self.runner.sim() {
            if let PlateTrajectory::Adept(cycle) = sim.trajectory() {
                let tc = cycle.cycle_time_s();
                let path = (0..=200).map(|k| cycle.sample(tc * f64::from(k) / 200.0).pose.position);
                robot_scene::add_path(&mut scene, path, egui::Color32::from_rgb(230, 200, 70));
            }
            robot_scene::add_path(
                &mut scene,
                self.runner.trail.iter().copied(),
                egui::Color32::from_rgb(80, 220, 230),
            );
        }
        {
            // Shown in every mode; dragging it in the Adept mode switches to follow-target.
            let t = self.settings.target;
            robot_scene::add_target(
                &mut scene,
                t.position,
                t.alpha_rad,
                self.target_error.is_none(),
                false,
            );
            let c = t.position.as_vec3();
            handles.push(Handle {
                center: c,
                radius: TARGET_RADIUS_M,
            });
            handles.push(Handle {
                center: c + glam::Vec3::new(0.0, 0.0, HEIGHT_HANDLE_OFFSET_M),
                radius: HEIGHT_HANDLE_RADIUS_M,
            });
        }
        (scene, handles)
    }

    /// The assembly modes not picked, as ghosts; returns the picked pose (drawn solid).
    fn add_assembly_ghosts(
        &self,
        scene: &mut Scene,
        robot: &Robot,
        theta: DVec4,
    ) -> Option<PlatePose> {
        let (_, Ok(modes)) = self.assembly.as_ref()? else {
            return None;
        };
        let ghost = egui::Color32::from_rgb(190, 150, 255);
        for (i, m) in modes.iter().enumerate() {
            if i != self.assembly_pick {
                robot_scene::add_ghost(scene, &robot.points(theta, &m.pose), ghost);
            }
        }
        modes.as_slice().get(self.assembly_pick).map(|m| m.pose)
    }

    /// Ellipsoids at the tool and the workspace outline, when shown.
    fn add_kinematics_overlays(&self, scene: &mut Scene, configuration: &h4_core::Configuration) {
        let views = self.settings.views;
        if views.ellipsoids {
            if let Ok(t) = configuration.transmission() {
                let tool = configuration.pose.position - glam::DVec3::new(0.0, 0.0, 0.085);
                let blue = egui::Color32::from_rgb(90, 160, 255);
                let orange = egui::Color32::from_rgb(255, 150, 60);
                robot_scene::add_ellipsoid(
                    scene,
                    tool,
                    &t.velocity,
                    VELOCITY_ELLIPSOID_SCALE,
                    blue,
                );
                robot_scene::add_ellipsoid(scene, tool, &t.force, FORCE_ELLIPSOID_SCALE, orange);
            }
        }
        if views.workspace {
            let colour = egui::Color32::from_rgb(120, 230, 140);
            robot_scene::add_segments(scene, self.workspace.outline(), colour);
        }
    }

    /// Screen rectangle of the target sphere (for the browser test), when it is shown.
    fn target_rect(&self, response: &ViewResponse) -> Option<egui::Rect> {
        let p = self.settings.target.position.as_vec3();
        let camera = &self.settings.camera;
        let center = camera.project(response.rect, p)?;
        let edge = camera.project(
            response.rect,
            p + glam::Vec3::new(0.0, 0.0, TARGET_RADIUS_M),
        )?;
        let r = (edge - center).length().max(4.0);
        let rect = egui::Rect::from_center_size(center, egui::vec2(2.0 * r, 2.0 * r));
        response.rect.intersects(rect).then_some(rect)
    }

    /// Turns drags and wheel turns on the target's handles into target changes.
    fn handle_view(&mut self, response: &ViewResponse, out: &mut Vec<Command>) {
        let target = &mut self.settings.target;
        if let Some(drag) = response.drag {
            let before = *target;
            match drag.index {
                0 => {
                    if let Some(hit) = drag.ray.hit_horizontal_plane(target.position.z as f32) {
                        target.position.x = f64::from(hit.x);
                        target.position.y = f64::from(hit.y);
                    }
                }
                _ => {
                    if let Some(z) = drag.ray.closest_z_on_vertical(target.position.as_vec3()) {
                        let z = f64::from(z) - f64::from(HEIGHT_HANDLE_OFFSET_M);
                        target.position.z = z;
                    }
                }
            }
            *target = TARGET_BOUNDS.clamp(*target, before);
            if *target != before || drag.stopped {
                out.push(Command::TargetChanged {
                    settled: drag.stopped,
                });
            }
        }
        if let Some((_, scroll)) = response.handle_scroll {
            let before = *target;
            target.alpha_rad += f64::from(scroll) * 0.0015;
            *target = TARGET_BOUNDS.clamp(*target, before);
            out.push(Command::TargetChanged { settled: true });
        }
    }

    /// Applies one command from the UI.
    fn apply(&mut self, command: Command, ctx: &egui::Context) {
        match command {
            Command::Play => {
                if self.runner.sim().is_some_and(|s| s.halted().is_some()) {
                    self.runner.reset(&self.settings);
                }
                self.runner.playing = self.runner.sim().is_some();
            }
            Command::Pause => self.runner.playing = false,
            Command::Step => self.runner.single_step(&self.settings),
            Command::Reset => self.runner.reset(&self.settings),
            Command::SetMode(mode) => self.set_mode(mode, true),
            Command::ApplySettings => self.runner.apply_settings(&self.settings),
            Command::CycleTimeChanged => {
                let playing = self.runner.playing;
                self.runner.rebuild(&self.settings, None);
                self.runner.playing = playing && self.runner.sim().is_some();
            }
            Command::TargetChanged { settled } => {
                if self.settings.mode == Mode::Adept {
                    // Moving the target takes over from the Adept cycle.
                    self.set_mode(Mode::FollowTarget, settled);
                } else if settled {
                    self.issue_move();
                } else {
                    // While dragging: kinematic mode follows at once; follow-target mode
                    // waits for the release (one clean point-to-point move) but shows reach.
                    self.refresh_target();
                }
            }
            Command::Preset(preset) => {
                preset.apply(&mut self.settings);
                self.runner.rebuild(&self.settings, None);
                self.runner.playing = self.runner.sim().is_some();
                self.refresh_target();
            }
            Command::CopyLink => {
                let url = format!("{}#{}", page_base_url(), link::encode(&self.settings));
                self.pending_copy = Some((clipboard::copy(ctx, &url), url));
                self.poll_copy();
            }
            Command::ExportCsv => {
                let csv = export::run_csv(self.runner.records());
                let result = export::save("h4-run.csv", "text/csv", &csv);
                self.push_result(result);
            }
            Command::ExportJson => {
                let result = export::params_json(&self.settings)
                    .and_then(|json| export::save("h4-params.json", "application/json", &json));
                self.push_result(result);
            }
            Command::DismissNotice(i) => {
                if i < self.notices.len() {
                    self.notices.remove(i);
                }
            }
            Command::SetWorkingMode(mode) => self.set_working_mode(mode),
            Command::PickAssemblyMode(i) => self.assembly_pick = i,
            Command::OpenLesson(progress) => self.open_lesson(progress),
        }
    }

    /// Tells the user how a "Copy link" ended, once the clipboard has answered. The link is
    /// always shown, selectable, so it can be copied by hand when the clipboard refused.
    fn poll_copy(&mut self) {
        let Some(outcome) = self.pending_copy.as_ref().and_then(|(p, _)| p.take()) else {
            return;
        };
        let Some((_, url)) = self.pending_copy.take() else {
            return;
        };
        // One link notice at a time: a new copy replaces the previous one.
        self.notices.retain(|n| n.detail.is_none());
        let text = match outcome {
            CopyOutcome::Copied => "Scenario link copied to the clipboard:".to_owned(),
            CopyOutcome::Failed(why) => format!(
                "Could not copy to the clipboard ({}). Select the link below and copy it:",
                why.trim_end_matches('.')
            ),
        };
        self.notices.push(Notice::info(text).with_detail(url));
    }

    fn push_result(&mut self, result: Result<String, ExportError>) {
        self.notices.push(match result {
            Ok(msg) => Notice::info(msg),
            Err(e) => Notice::error(format!("Export failed: {}", describe(&e))),
        });
    }

    /// Switches mode, starting the new run where the robot is; `send` moves it to the target.
    fn set_mode(&mut self, mode: Mode, send: bool) {
        let from = self.displayed().map(|d| d.1);
        self.settings.mode = mode;
        self.runner.rebuild(&self.settings, from);
        if mode == Mode::Kinematic {
            if let (Some(k), Some(robot), Some(pose)) =
                (self.kinematic.as_mut(), self.robot.as_ref(), from)
            {
                // Start from where the dynamic run left the plate, then go to the target.
                k.set_target(robot, pose);
            }
        }
        self.refresh_target();
        if send && mode == Mode::FollowTarget && self.target_error.is_none() {
            self.issue_move();
        }
    }

    /// Goes to a lesson step and sets its scene up (mode, target, working mode, camera, views),
    /// or closes the lesson and leaves the scene as it is.
    fn open_lesson(&mut self, progress: Option<crate::settings::LessonProgress>) {
        self.settings.lesson = progress.and_then(crate::lessons::clamp_progress);
        let Some((_, step)) = self.settings.lesson.and_then(crate::lessons::lesson_step) else {
            return;
        };
        (step.setup)(&mut self.settings);
        self.kinematic = self
            .robot
            .as_ref()
            .and_then(|r| KinematicState::new(r, self.settings.target, self.settings.working_mode));
        self.runner.rebuild(&self.settings, None);
        self.refresh_target();
    }

    /// Switches elbow-in/out per leg, and says what a real robot would have to do.
    fn set_working_mode(&mut self, mode: h4_core::WorkingMode) {
        let before = self.settings.working_mode;
        self.settings.working_mode = mode;
        if let (Some(k), Some(robot)) = (self.kinematic.as_mut(), self.robot.as_ref()) {
            k.set_working_mode(robot, mode, self.settings.target);
        }
        if self.settings.mode.is_dynamic() {
            self.runner.rebuild(&self.settings, None);
        }
        self.refresh_target();
        let flipped: Vec<String> = (0..4)
            .filter(|&i| before.0[i] != mode.0[i])
            .map(|i| (i + 1).to_string())
            .collect();
        if !flipped.is_empty() {
            self.notices.push(Notice::info(format!(
                "Working mode {}: leg {} switched. A real H4 cannot do this in place: each arm would swing through its serial singularity (arm and rod in line).",
                mode.index(),
                flipped.join(", ")
            )));
        }
    }

    /// Sends the robot towards the current target in the current mode.
    fn issue_move(&mut self) {
        match self.settings.mode {
            Mode::Kinematic => self.refresh_target(),
            Mode::FollowTarget => {
                self.refresh_target();
                if self.target_error.is_none() {
                    self.target_error = self.runner.move_to(self.settings.target).err();
                }
            }
            Mode::Adept => {}
        }
    }

    /// Re-evaluates the target's reachability (and, in kinematic mode, moves the robot to it).
    fn refresh_target(&mut self) {
        let Some(robot) = self.robot.as_ref() else {
            return;
        };
        let t = self.settings.target;
        self.target_error = match (self.settings.mode, self.kinematic.as_mut()) {
            (Mode::Kinematic, Some(k)) => {
                k.set_target(robot, t);
                k.error.clone()
            }
            _ => target::solve(robot, t, self.settings.working_mode).err(),
        };
    }
}

impl eframe::App for H4App {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.tick(ctx);
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui_contents(ui);
    }

    /// The panels' colour, which they do not paint themselves (see [`H4App::ui_contents`]).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.settings.store(storage);
    }
}

/// Where "Learn" starts: the first step of the first lesson.
fn h4_sim_first_lesson() -> crate::settings::LessonProgress {
    crate::settings::LessonProgress { lesson: 0, step: 0 }
}

/// `text` with its first letter capitalised, as the start of a sentence.
pub(crate) fn sentence(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// The scenario link in the page URL (its fragment), if any.
#[cfg(target_arch = "wasm32")]
fn page_link() -> Option<String> {
    web_sys::window()?.location().hash().ok()
}

#[cfg(not(target_arch = "wasm32"))]
fn page_link() -> Option<String> {
    None
}

/// Removes the fragment from the address bar (without reloading or adding a history entry).
#[cfg(target_arch = "wasm32")]
fn clear_page_link() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let location = window.location();
    let url = format!(
        "{}{}",
        location.pathname().unwrap_or_default(),
        location.search().unwrap_or_default()
    );
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url));
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn clear_page_link() {}

/// The page's address without fragment (links are built on it).
#[cfg(target_arch = "wasm32")]
fn page_base_url() -> String {
    web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?))
        })
        .unwrap_or_default()
}

#[cfg(not(target_arch = "wasm32"))]
fn page_base_url() -> String {
    String::new()
}
