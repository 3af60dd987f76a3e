//! The window's layout: top bar, status bar, side panels, plots and the 3D view around them,
//! shared out by [`crate::layout`] from the window's size.

use super::*;
use crate::help::Control;
use crate::settings::PlotKind;

impl H4App {
    /// The whole UI; separate from [`eframe::App::ui`] so tests can drive it without a frame.
    pub fn ui_contents(&mut self, ui: &mut egui::Ui) {
        self.poll_copy();
        self.apply_zoom(ui.ctx());
        self.notices
            .retain(|n| !n.expired(ui.ctx().input(|i| i.time)));
        let mut widgets = WidgetRects::default();
        let mut out = core::mem::take(&mut self.commands);
        out.extend(crate::shortcuts::read(ui.ctx(), self.settings.presentation));
        // The panels are not filled: the frame is cleared to their colour instead (see
        // `clear_color`). A software rasteriser (SwiftShader) spends about as long on each pixel
        // egui fills as on a whole clear, and the panels cover most of the window.
        ui.visuals_mut().panel_fill = egui::Color32::TRANSPARENT;
        let screen = ui.ctx().content_rect().size();
        let kinematic = !self.settings.mode.is_dynamic();
        let (controls, side) =
            crate::layout::open_panels(screen, self.panels, self.settings.presentation, kinematic);
        let rects = self.top_bar_ui(ui, (controls, side), &mut out);
        widgets.play = rects.play;
        widgets.pause = rects.pause;
        widgets.reset = rects.reset;
        let timeline = self.status_bar_ui(ui);
        // Windows open between the top bar and the status bar, never over them.
        let window_bounds = ui.available_rect_before_wrap();
        widgets.timeline = timeline.slider;
        widgets.ghost_toggle = timeline.ghost;
        if controls {
            widgets.target_panel = self.controls_panel_ui(ui, &mut out);
        }
        if self.settings.mode.is_dynamic() {
            if side {
                egui::Panel::right("metrics")
                    .resizable(true)
                    .default_size(230.0)
                    .min_size(230.0)
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical().show(ui, |ui| self.metrics_ui(ui, false));
                    });
            }
            // Without the side panel the metrics take a cell beside the plots.
            let metrics_beside = !side && !self.settings.presentation;
            widgets.plots = self.plots_panel_ui(ui, metrics_beside);
        } else if side {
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
                self.label_view(ui, &response);
                self.handle_view(&response, &mut out);
                self.notices_over_view(ui, response.rect, &mut out);
                self.reset_view_button(ui, response.rect);
            });
        self.windows_ui(ui.ctx(), window_bounds, &mut out);
        for command in out {
            self.apply(command, ui.ctx());
        }
        self.close_lesson_out_of_sight();
        self.report(ui.ctx(), widgets);
        self.frame_clock.stop();
    }

    /// The help, runs, gain map and Fig. 13 windows, when open, kept within `bounds`.
    fn windows_ui(&mut self, ctx: &egui::Context, bounds: egui::Rect, out: &mut Vec<Command>) {
        ui::help_window_ui(ctx, bounds, &mut self.help, out);
        ui::runs_ui(ctx, bounds, &mut self.runs, &mut self.runs_open, out);
        if self.gain_map_open {
            let mut view = ui::GainMapView {
                map: self.gain_map.as_ref(),
                spec: &mut self.map_spec,
                current: self.settings.gains,
            };
            ui::gain_map_ui(ctx, bounds, &mut view, &mut self.gain_map_open, out);
        }
        if let Some(fig13) = self.fig13.as_mut() {
            fig13.advance();
            let mut open = true;
            ui::fig13_ui(ctx, bounds, fig13, &mut open, self.settings.presentation);
            if !open {
                self.fig13 = None;
            } else if !fig13.is_complete() {
                ctx.request_repaint();
            }
        }
    }

    /// One `H4_UI` line for the browser test (when enabled).
    fn report(&mut self, ctx: &egui::Context, widgets: WidgetRects) {
        let plate = self.displayed().map_or(PlatePose::default(), |d| d.1);
        self.reporter.frame(
            ctx,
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
                presentation: self.settings.presentation,
                replay_t_s: self.replay_t_s(),
                desired_ghost: self.ghost().is_some(),
                runs: self.runs.len(),
                gain_map: self.gain_map.as_ref().map(|m| {
                    let (done, total) = m.progress();
                    (done, total, m.elapsed_s)
                }),
                widgets,
            },
        );
    }

    /// egui's zoom: the user's text size, larger while presenting. (In the browser the page's
    /// own zoom, Ctrl + and Ctrl −, comes on top through the device pixel ratio.)
    fn apply_zoom(&self, ctx: &egui::Context) {
        apply_house_style(ctx);
        let presenting = if self.settings.presentation {
            PRESENTATION_ZOOM
        } else {
            1.0
        };
        let css_width = ctx.content_rect().width() * ctx.zoom_factor();
        let screen = crate::layout::screen_zoom(css_width);
        let zoom = self.settings.text_zoom * presenting * screen;
        if (ctx.zoom_factor() - zoom).abs() > 1e-4 {
            ctx.set_zoom_factor(zoom);
        }
    }

    /// What the controls show of the run, read once per use.
    fn controls_view(&self, ctx: &egui::Context) -> ui::ControlsView {
        ui::ControlsView {
            playing: self.runner.playing,
            time_s: self.runner.time_s(),
            replay_t_s: self.replay_t_s(),
            has_sim: self.runner.sim().is_some(),
            max_torque_nm: self.limits().max_torque_nm,
            stability: self.stability(),
            highlight: self.highlighted(ctx),
            shortest: self.shortest_view(),
        }
    }

    /// The left panel: mode, target, playback, control, the paper's runs, share and export.
    /// Returns the target section's rectangle (for the browser test).
    fn controls_panel_ui(
        &mut self,
        ui: &mut egui::Ui,
        out: &mut Vec<Command>,
    ) -> Option<egui::Rect> {
        let view = self.controls_view(ui.ctx());
        let mut target_rect = None;
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(270.0)
            .min_size(220.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui::mode_ui(ui, &self.settings, &view, out);
                    let top = ui.cursor().min.y;
                    ui::section(ui, "Target", |ui| {
                        let displayed = self.displayed();
                        let target_view = ui::TargetView {
                            target_error: self.target_error.as_ref(),
                            beyond_stops: self.beyond_stops(),
                            theta: displayed.map(|d| d.0),
                            pose: displayed.map(|d| d.1),
                            measures: self.measures(displayed),
                            highlight: view.highlight,
                            kinematic: !self.settings.mode.is_dynamic(),
                            adept: self.settings.mode == Mode::Adept,
                        };
                        ui::target_ui(ui, &mut self.settings.target, target_view, out);
                    });
                    target_rect = Some(egui::Rect::from_x_y_ranges(
                        ui.min_rect().x_range(),
                        top..=ui.cursor().min.y,
                    ));
                    if self.settings.mode.is_dynamic() {
                        ui::section(ui, "Playback", |ui| {
                            ui::playback_ui(ui, &mut self.settings, &view, out);
                        });
                        ui::section(ui, "Control", |ui| {
                            ui::control_ui(ui, &mut self.settings, &view, out);
                        });
                        ui::section(ui, "Paper runs", |ui| ui::presets_ui(ui, &view, out));
                    }
                    ui::section(ui, "Share and export", |ui| {
                        ui::share_ui(ui, &mut self.settings, &view, out);
                    });
                });
            });
        target_rect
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
                // The lesson stays at the top while the views below it scroll (the workspace
                // map a step talks about may be below the fold).
                if let Some(progress) = self.settings.lesson {
                    let state = configuration.as_ref().map(|c| crate::lessons::LessonState {
                        robot,
                        configuration: c,
                        settings: &self.settings,
                        assembly_mode_count,
                    });
                    ui::learn_ui(ui, progress, state.as_ref(), out);
                    ui.separator();
                }
                egui::ScrollArea::vertical()
                    .show(ui, |ui| {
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
            // Left of the "Reset view" button.
            egui::vec2(
                (view.width() - 116.0).clamp(80.0, 560.0),
                view.height() - 16.0,
            ),
        );
        let mut overlay = ui.new_child(
            egui::UiBuilder::new()
                .max_rect(area)
                .layout(egui::Layout::top_down(egui::Align::Min)),
        );
        if let Some(err) = &self.runner.error {
            let notice = Notice::error(self.halt_message(err));
            ui::notice_ui(&mut overlay, &notice, false);
        }
        ui::notices_ui(&mut overlay, &self.notices, out);
    }

    /// Title, the transport (dynamic modes), panel toggles, presentation, text size, Learn,
    /// Help. Wraps onto a second line in a narrow window.
    fn top_bar_ui(
        &mut self,
        ui: &mut egui::Ui,
        (controls, side): (bool, bool),
        out: &mut Vec<Command>,
    ) -> ui::PlaybackRects {
        let mut rects = ui::PlaybackRects::default();
        let highlight = self.highlighted(ui.ctx());
        egui::Panel::top("top_bar").show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.label(egui::RichText::new("H4 simulator").strong().size(16.0));
                ui.separator();
                if self.settings.mode.is_dynamic() {
                    rects = ui::transport_ui(ui, &self.controls_view(ui.ctx()), out);
                } else {
                    ui.label(self.settings.mode.label());
                }
                ui.separator();
                self.panel_toggles_ui(ui, controls, side, highlight, out);
                ui.separator();
                let learning = self.settings.lesson.is_some();
                if ui
                    .selectable_label(learning, "Learn")
                    .on_hover_text(Control::Learn.tooltip())
                    .clicked()
                {
                    let open = if learning {
                        None
                    } else {
                        Some(h4_sim_first_lesson())
                    };
                    out.push(Command::OpenLesson(open));
                }
                if ui
                    .selectable_label(self.help.open, "Help")
                    .on_hover_text(Control::Help.tooltip())
                    .clicked()
                {
                    out.push(Command::ToggleHelp);
                }
                Self::text_size_ui(ui, out);
            });
        });
        rects
    }

    /// Side panels and presentation mode.
    fn panel_toggles_ui(
        &mut self,
        ui: &mut egui::Ui,
        controls: bool,
        side: bool,
        highlight: Option<Control>,
        out: &mut Vec<Command>,
    ) {
        if ui
            .selectable_label(controls, "Controls")
            .on_hover_text(Control::ControlsPanel.tooltip())
            .clicked()
        {
            self.panels.controls = Some(!controls);
        }
        let side_name = if self.settings.mode.is_dynamic() {
            "Metrics"
        } else {
            "Kinematics"
        };
        if ui
            .selectable_label(side, side_name)
            .on_hover_text(Control::SidePanel.tooltip())
            .clicked()
        {
            self.panels.side = Some(!side);
        }
        let present = ui.selectable_label(self.settings.presentation, "Present");
        if ui::explained(ui, present, Control::PresentationMode, highlight).clicked() {
            out.push(Command::TogglePresentation);
        }
    }

    /// A− and A+ at the bar's right end: the text they grow or shrink sits to their left, so
    /// they stay under the pointer for the next click.
    /// Where the row has no room left for them, they wrap onto the next like any other item.
    fn text_size_ui(ui: &mut egui::Ui, out: &mut Vec<Command>) {
        let buttons = [
            ("A+", 1, Control::TextLarger),
            ("A−", -1, Control::TextSmaller),
        ];
        let mut add = |ui: &mut egui::Ui, (label, step, control): (&str, i8, Control)| {
            if ui
                .small_button(label)
                .on_hover_text(control.tooltip())
                .clicked()
            {
                out.push(Command::Zoom(step));
            }
        };
        let width = |text: &str| {
            egui::WidgetText::from(text)
                .into_galley(
                    ui,
                    Some(egui::TextWrapMode::Extend),
                    f32::INFINITY,
                    egui::TextStyle::Button,
                )
                .size()
                .x
        };
        let spacing = ui.spacing();
        let needed = width("A+")
            + width("A−")
            + 4.0 * spacing.button_padding.x
            + 2.0 * spacing.item_spacing.x;
        if ui.available_size_before_wrap().x < needed {
            buttons.into_iter().rev().for_each(|b| add(ui, b));
            return;
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            buttons.into_iter().for_each(|b| add(ui, b));
        });
    }

    /// "Reset view" in the 3D view's top-right corner: the camera belongs to the view.
    fn reset_view_button(&mut self, ui: &mut egui::Ui, view: egui::Rect) {
        let size = egui::vec2(84.0, 22.0);
        let rect = egui::Rect::from_min_size(
            egui::pos2(view.max.x - size.x - 8.0, view.min.y + 8.0),
            size,
        );
        let response = ui
            .put(rect, egui::Button::new("Reset view"))
            .on_hover_text(Control::ResetView.tooltip());
        if response.clicked() {
            self.settings.camera.reset();
        }
    }

    /// The bottom row: in the dynamic modes the timeline (under the plots), then the app's own
    /// figures at the right; the renderer's name on hover.
    fn status_bar_ui(&mut self, ui: &mut egui::Ui) -> ui::TimelineRects {
        egui::Panel::bottom("status_bar")
            .show(ui, |ui| {
                let status = self.status_text();
                let about = format!(
                    "{}. Frame: the app's own time per frame (logic, UI, plots, scene), median of the last 60 frames; drawing on the GPU is not in it. Simulation: wall time per simulated second.",
                    self.backend
                );
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    ui.label(egui::RichText::new(status).small().weak())
                        .on_hover_text(about);
                    ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
                        if !self.settings.mode.is_dynamic() {
                            return ui::TimelineRects::default();
                        }
                        let view = ui::TimelineView {
                            span: crate::replay::span(self.runner.records()),
                            replay: self.replay,
                            live_t_s: self.runner.time_s(),
                        };
                        ui::timeline_ui(ui, view, &mut self.settings, &mut self.commands)
                    })
                    .inner
                })
                .inner
            })
            .inner
    }

    /// "frame 2.9 ms · simulation 3.6 ms per simulated s", and whether playback keeps up.
    fn status_text(&self) -> String {
        let mut parts = Vec::new();
        if let Some(ms) = self.frame_clock.median_ms() {
            parts.push(format!("frame {ms:.1} ms"));
        }
        if self.settings.mode.is_dynamic() {
            let cost_ms = self.runner.cost_per_sim_s * 1e3;
            parts.push(if cost_ms > 0.0 {
                format!("simulation {cost_ms:.1} ms per simulated s")
            } else {
                "simulation not run yet".to_owned()
            });
            if let Some(ratio) = self.runner.speed_ratio().filter(|r| *r < 0.95) {
                parts.push(format!("at {:.0} % of the asked speed", ratio * 100.0));
            }
        }
        if parts.is_empty() {
            parts.push(self.backend.clone());
        }
        parts.join(" · ")
    }

    /// The metrics of the run, titled by what they cover in this mode: in the side panel, or
    /// `compact` in a plot cell.
    fn metrics_ui(&self, ui: &mut egui::Ui, compact: bool) {
        let max_torque = self.limits().max_torque_nm;
        let why = self.runner.error.as_ref().map(|e| self.halt_message(e));
        let scope = match (&self.runner.error, why.as_deref()) {
            (Some(h4_core::SimError::Halted { t_s, .. }), Some(why)) => {
                ui::MetricsScope::Halted { t_s: *t_s, why }
            }
            _ if self.settings.mode == Mode::FollowTarget => ui::MetricsScope::Move {
                since_s: self.runner.move_started_s,
            },
            _ => ui::MetricsScope::Cycle {
                cycle_s: self.settings.cycle_time_s,
            },
        };
        ui::metrics_ui(ui, &self.runner.metrics, &scope, max_torque, compact);
    }

    /// The plots, sharing out the height left below the 3D view. Returns each plot's rectangle.
    fn plots_panel_ui(
        &mut self,
        ui: &mut egui::Ui,
        metrics_beside: bool,
    ) -> Vec<(PlotKind, egui::Rect)> {
        let limits = self.limits();
        let presenting = self.settings.presentation;
        let height = crate::layout::plots_height(ui.available_height(), presenting);
        let shown: Vec<PlotKind> = if presenting {
            vec![self.settings.presented_plot]
        } else {
            PlotKind::ALL
                .into_iter()
                .filter(|k| self.settings.shown_plots[k.index()])
                .collect()
        };
        egui::Panel::bottom("plots")
            .resizable(false)
            .exact_size(height)
            .show(ui, |ui| {
                if presenting {
                    // Plot titles, legends and tick labels at body size, for the back row.
                    let style = ui.style_mut();
                    if let Some(body) = style.text_styles.get(&egui::TextStyle::Body).cloned() {
                        style.text_styles.insert(egui::TextStyle::Small, body);
                    }
                }
                let overlays: Vec<ui::PlotOverlay<'_>> = self
                    .runs
                    .overlaid()
                    .map(|(_, signals, c)| ui::PlotOverlay {
                        signals,
                        colour: ui::overlay_colour(c),
                    })
                    .collect();
                let titles: Vec<(String, egui::Color32)> = self
                    .runs
                    .overlaid()
                    .map(|(e, _, c)| (e.title(), ui::overlay_colour(c)))
                    .collect();
                let settings = &mut self.settings;
                let runs = ui
                    .horizontal_wrapped(|ui| {
                        let clicks = ui::plot_options_ui(ui, settings);
                        ui::overlay_legend_ui(ui, &titles);
                        clicks
                    })
                    .inner;
                if runs.runs {
                    self.commands.push(Command::ToggleRuns);
                }
                if runs.gain_map {
                    self.commands.push(Command::ToggleGainMap);
                }
                let view = ui::PlotsView {
                    history: &self.runner.history,
                    previous: self
                        .settings
                        .overlay_previous
                        .then_some(self.runner.previous.as_ref())
                        .flatten(),
                    window_s: self.settings.plot_window_s,
                    follow: self.runner.playing || self.replay.is_some(),
                    max_torque_nm: limits.max_torque_nm,
                    rated_speed_rad_s: limits.rated_speed_rad_s,
                    shown: &shown,
                    line_scale: if presenting { 2.0 } else { 1.0 },
                    path_error_scale: self.settings.path_error_scale,
                    cursor_s: self.replay.map(|r| r.t_s),
                    overlays: &overlays,
                };
                let extra = metrics_beside.then_some(|ui: &mut egui::Ui| {
                    ui.spacing_mut().item_spacing.y = 1.0;
                    egui::ScrollArea::vertical()
                        .id_salt("metrics_beside")
                        .show(ui, |ui| self.metrics_ui(ui, true));
                });
                let (rects, path_scale) = ui::plots_ui(ui, view, extra);
                if let Some(k) = path_scale {
                    self.settings.path_error_scale = k;
                }
                rects
            })
            .inner
    }
}

/// The app's changes to egui's style, set once in every theme's style (checked each frame:
/// tests run the app without eframe's creation context): small text at [`SMALL_PT`] (egui's 9 pt
/// is too small for captions read off a projector), and solid scroll bars.
fn apply_house_style(ctx: &egui::Context) {
    let style = ctx.global_style();
    let small = style
        .text_styles
        .get(&egui::TextStyle::Small)
        .map(|f| f.size);
    if small != Some(SMALL_PT) || style.spacing.scroll.floating {
        ctx.all_styles_mut(|style| {
            style
                .text_styles
                .insert(egui::TextStyle::Small, egui::FontId::proportional(SMALL_PT));
            // Scroll bars beside the content, not over it: floating ones covered the ends of
            // the controls' labels and a table's only row.
            style.spacing.scroll = egui::style::ScrollStyle::solid();
        });
    }
}

/// Size of egui's small text (captions, tick labels, footnotes), in points; egui's own is 9.
const SMALL_PT: f32 = 10.0;

/// Extra zoom while presenting, on top of the user's text size.
const PRESENTATION_ZOOM: f32 = 1.3;
