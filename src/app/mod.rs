//! The eframe application: its state, and applying the UI's commands to the simulation. The
//! layout is in `panels.rs`, the 3D scene in `scene.rs`.

mod panels;
mod scene;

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

/// What the sampled loop's stability estimate depends on: it is redone when one changes.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StabilityInputs {
    gains: h4_core::Gains,
    payload_kg: f64,
    payload_inertia_kgm2: f64,
    timing: h4_core::CommandTiming,
}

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
    /// The help window.
    help: ui::HelpState,
    /// Side panels the user opened or closed (else the window size decides).
    panels: crate::layout::PanelChoice,
    /// The control the help pointed at, until this time (egui time, s).
    highlight: Option<(crate::help::Control, f64)>,
    /// The sampled loop's stability for these gains and this payload (dynamic modes).
    loop_stability: Option<(StabilityInputs, Option<crate::ui::StabilityEstimate>)>,
    /// This session's runs, to compare, and whether their table is open.
    runs: crate::run_library::RunLibrary,
    runs_open: bool,
    /// Complete cycles of the current run already in `runs`.
    cycles_recorded: u64,
    /// The Fig. 13 window's runs, while it is open.
    fig13: Option<crate::paper_torques::PaperTorques>,
    /// The scene before the open lesson set its own (none after a reload mid-lesson, or once a
    /// link has set another).
    before_lesson: Option<crate::lessons::SceneSettings>,
    /// The link opened from the URL fragment, while the fragment still holds it.
    opened_link: Option<String>,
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
    /// The cursor into the recorded run, while the user looks back at it.
    replay: Option<crate::replay::Replay>,
    /// When settings and runs were last written to the browser's storage.
    saved: crate::autosave::SaveTracker,
    /// The gain map computed or being computed, the spec of the next one, and whether its
    /// window is open.
    gain_map: Option<crate::gain_map::GainMap>,
    map_spec: crate::gain_map::MapSpec,
    gain_map_open: bool,
    /// The shortest-cycle search, or why it could not start.
    shortest: Option<Result<crate::min_cycle_job::MinCycleJob, String>>,
}

/// How long a control the help points at stays outlined (s).
const HIGHLIGHT_S: f64 = 4.0;
/// Text size step of Ctrl + / Ctrl − and the top bar's buttons.
const TEXT_ZOOM_STEP: f32 = 1.1;

/// Time a frame may spend on the gain map (the frame's own work comes on top): this share of
/// the time between frames, within these bounds (s). Where frames are slow to draw (a software
/// rasteriser: 8 a second), a fixed 8 ms would leave the CPU idle most of the time.
const GAIN_MAP_SHARE: f64 = 0.4;
const GAIN_MAP_BUDGET_S: core::ops::RangeInclusive<f64> = 0.008..=0.05;
/// Time a frame may spend on the workspace slice.
const WORKSPACE_BUDGET: web_time::Duration = web_time::Duration::from_micros(1500);
/// Drawn size of the ellipsoids: metres per (m/s per rad/s) and per (N per N·m).
const VELOCITY_ELLIPSOID_SCALE: f64 = 0.4;
const FORCE_ELLIPSOID_SCALE: f64 = 0.02;

impl H4App {
    /// Called once by eframe before the first frame.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        // egui's default fonts are not built in (Cargo.toml): the app's subsets of them.
        crate::fonts::install(&cc.egui_ctx);
        // Dark panels frame the dark 3D view better than the light default.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        // The app owns the zoom (text size, presentation, screen size; see `apply_zoom`) and
        // reads Ctrl + / Ctrl − / Ctrl 0 itself (`shortcuts.rs`).
        cc.egui_ctx.options_mut(|o| o.zoom_with_keyboard = false);
        let link = page_link();
        let mut app = Self::from_storage(cc.storage, link.as_deref());
        if link.as_deref().is_some_and(is_link) {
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

    /// The app as stored (settings and runs), overridden by a scenario link if any; without a
    /// GPU until [`Self::new`] installs one.
    pub fn from_storage(storage: Option<&dyn eframe::Storage>, link: Option<&str>) -> Self {
        let stored = storage.and_then(Settings::load).unwrap_or_default();
        let mut app = Self::from_link(stored, link);
        if let Some(runs) = storage.and_then(crate::run_library::RunLibrary::load) {
            app.runs = runs;
        }
        app
    }

    /// An app without a GPU (the 3D view shows a note): for tests and headless use.
    pub fn headless(settings: Settings) -> Self {
        let settings = usable(settings);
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
            help: ui::HelpState::default(),
            panels: crate::layout::PanelChoice::default(),
            highlight: None,
            fig13: None,
            before_lesson: None,
            opened_link: None,
            runs: crate::run_library::RunLibrary::default(),
            runs_open: false,
            cycles_recorded: 0,
            loop_stability: None,
            frame_clock: FrameClock::default(),
            workspace: WorkspaceView::default(),
            map_texture: ui::MapTexture::default(),
            assembly: None,
            assembly_pick: 0,
            replay: None,
            saved: crate::autosave::SaveTracker::default(),
            gain_map: None,
            map_spec: crate::gain_map::MapSpec::default(),
            gain_map_open: false,
            shortest: None,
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
    /// A link that cannot be read loads the paper's scenario (the stored layout and preferences
    /// stay, as with Reset) and says so.
    pub fn from_link(stored: Settings, link: Option<&str>) -> Self {
        let Some(link) = link.map(str::trim).filter(|l| is_link(l)) else {
            return Self::headless(stored);
        };
        match settings_from_link(link, &stored) {
            Ok((settings, after_lesson)) => {
                let mut app = Self::headless(settings);
                app.before_lesson = after_lesson.filter(|_| app.settings.lesson.is_some());
                app
            }
            Err(e) => {
                let mut app = Self::headless(stored.with_scenario_defaults());
                app.notices.push(Notice::error(format!(
                    "This link could not be used ({e}); the paper's scenario is loaded instead, \
                     your layout and preferences kept."
                )));
                app
            }
        }
    }

    /// A scenario link opened in the running app (pasted into the address bar of an open tab):
    /// its scenario, checked as at start-up, restarted; it is now what an open lesson gives
    /// back when it closes. A link that cannot be read changes nothing and says so.
    pub fn open_link(&mut self, ctx: &egui::Context, link: &str) {
        match settings_from_link(link, &self.settings) {
            Ok((settings, after_lesson)) => {
                self.settings = usable(settings);
                self.before_lesson = after_lesson.filter(|_| self.settings.lesson.is_some());
                self.restart_from_settings();
                self.tell(ctx, "Link opened: its scenario is loaded.");
            }
            Err(e) => self.notices.push(Notice::error(format!(
                "This link could not be used ({e}); nothing was changed."
            ))),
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

    /// The runs table's runs, oldest first, by their shown titles ("#id name").
    pub fn run_titles(&self) -> Vec<String> {
        self.runs
            .entries()
            .map(crate::run_library::RunEntry::title)
            .collect()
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

    /// The recorded instant shown, while looking back at the recording.
    pub fn replay_t_s(&self) -> Option<f64> {
        self.replay.map(|r| r.t_s)
    }

    /// The record drawn (dynamic modes): the replay cursor's, else the live run's latest.
    fn shown_record(&self) -> Option<h4_core::StepRecord> {
        if let Some(replay) = self.replay {
            return crate::replay::record_at(self.runner.records(), replay.t_s).copied();
        }
        self.runner.sim().map(|sim| *sim.last_record())
    }

    /// Motor angles and plate pose of the configuration drawn now.
    fn displayed(&self) -> Option<(DVec4, PlatePose)> {
        if self.settings.mode.is_dynamic() {
            if let Some(r) = self.replay.and_then(|_| self.shown_record()) {
                return Some((r.theta, r.pose));
            }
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
        self.advance_replay(ctx, dt);
        self.record_run();
        if self.runner.playing {
            ctx.request_repaint();
        }
        let (lo, hi) = (*GAIN_MAP_BUDGET_S.start(), *GAIN_MAP_BUDGET_S.end());
        let budget = if dt.is_finite() {
            web_time::Duration::from_secs_f64((GAIN_MAP_SHARE * dt).clamp(lo, hi))
        } else {
            web_time::Duration::from_secs_f64(lo)
        };
        if let Some(map) = self.gain_map.as_mut().filter(|m| !m.is_complete()) {
            map.advance(budget);
            ctx.request_repaint();
        }
        if let Some(Ok(job)) = self
            .shortest
            .as_mut()
            .filter(|j| j.as_ref().is_ok_and(|j| !j.is_complete()))
        {
            job.advance(budget);
            ctx.request_repaint();
        }
        self.update_assembly_modes();
        if self.settings.mode.is_dynamic() {
            self.update_loop_stability();
        }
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

    /// Moves the replay cursor (while the recording plays); live play or an empty recording
    /// ends the replay.
    fn advance_replay(&mut self, ctx: &egui::Context, wall_dt_s: f64) {
        let span = crate::replay::span(self.runner.records());
        let (Some(replay), Some(span), false) = (self.replay.as_mut(), span, self.runner.playing)
        else {
            self.replay = None;
            return;
        };
        replay.advance(wall_dt_s, self.settings.replay_speed, span);
        if replay.playing {
            ctx.request_repaint();
        }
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

    /// The robot's limits (the defaults when there is no robot).
    fn limits(&self) -> h4_core::Limits {
        self.robot
            .as_ref()
            .map(|r| r.params().limits.clone())
            .unwrap_or_default()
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
            // Back to the start, paused, as when the page opened.
            Command::Reset => {
                self.runner.reset(&self.settings);
                self.runner.playing = false;
            }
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
                    self.tell(
                        ctx,
                        "Moving the target switched to \"Dynamic: follow target\": the robot now moves to the target. Pick \"Dynamic: Adept cycle\" under Mode to go back.",
                    );
                } else if settled {
                    self.issue_move();
                } else {
                    // While dragging: kinematic mode follows at once; follow-target mode
                    // waits for the release (one clean point-to-point move) but shows reach.
                    self.refresh_target();
                }
            }
            Command::Preset(preset) => {
                let saturation_before = self.settings.saturation;
                preset.apply(&mut self.settings);
                self.runner.rebuild(&self.settings, None);
                self.runner.playing = self.runner.sim().is_some();
                self.refresh_target();
                let mut text = format!(
                    "{}: {}, paper gains, no payload.",
                    preset.label(),
                    preset.description()
                );
                if saturation_before && !self.settings.saturation {
                    text.push_str(" Torque saturation turned off, as in the paper.");
                }
                self.tell(ctx, text);
            }
            Command::CopyLink => {
                let url = format!("{}#{}", page_base_url(), link::encode(&self.settings));
                self.pending_copy = Some((clipboard::copy(ctx, &url), url));
                self.poll_copy();
            }
            Command::ExportCsv => {
                let csv =
                    export::run_csv(self.runner.records(), self.settings.csv_interval_ms * 1e-3);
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
            Command::TogglePlay => {
                let next = if self.runner.playing {
                    Command::Pause
                } else {
                    Command::Play
                };
                self.apply(next, ctx);
            }
            Command::TogglePresentation => {
                self.settings.presentation = !self.settings.presentation;
                // Leaving gives the panels back to the window size.
                self.panels = crate::layout::PanelChoice::default();
            }
            Command::ToggleHelp => self.help.open = !self.help.open,
            Command::ShowControl(control) => {
                self.panels.controls = Some(true);
                self.highlight = Some((control, ctx.input(|i| i.time) + HIGHLIGHT_S));
            }
            Command::RestoreDefaults => self.restore_defaults(ctx),
            Command::Zoom(step) => {
                let zoom = match step {
                    0 => 1.0,
                    s if s > 0 => self.settings.text_zoom * TEXT_ZOOM_STEP,
                    _ => self.settings.text_zoom / TEXT_ZOOM_STEP,
                };
                let range = crate::settings::TEXT_ZOOM_RANGE;
                self.settings.text_zoom = zoom.clamp(*range.start(), *range.end());
            }
            Command::ToggleRuns => self.runs_open = !self.runs_open,
            Command::PinRun(id) => {
                if !self.runs.toggle_pin(id) {
                    self.tell(
                        ctx,
                        format!(
                            "At most {} runs can be pinned: unpin one first.",
                            crate::run_library::MAX_PINNED
                        ),
                    );
                }
            }
            Command::DeleteRun(id) => self.runs.remove(id),
            Command::LoadRun(id) => self.load_run(id, ctx),
            Command::ExportRuns => {
                let result = export::save("h4-runs.csv", "text/csv", &self.runs.csv());
                self.push_result(result);
            }
            Command::ExportRunsJson => {
                let result = self
                    .runs
                    .json()
                    .map_err(ExportError::from)
                    .and_then(|json| export::save("h4-runs.json", "application/json", &json));
                self.push_result(result);
            }
            Command::ToggleOverlay(id) => {
                if !self.runs.toggle_overlay(id) {
                    self.tell(
                        ctx,
                        format!(
                            "At most {} runs can be overlaid: take one off first.",
                            crate::run_library::MAX_OVERLAID
                        ),
                    );
                }
            }
            Command::Scrub(t_s) => {
                self.runner.playing = false;
                let playing = self.replay.is_some_and(|r| r.playing);
                self.replay = Some(crate::replay::Replay { t_s, playing });
            }
            Command::ToggleReplay => {
                self.runner.playing = false;
                let span = crate::replay::span(self.runner.records());
                let window_start =
                    |(first, last): (f64, f64)| (last - self.settings.plot_window_s).max(first);
                self.replay = match (self.replay, span) {
                    // At the end: again from the start of what the charts show.
                    (Some(r), Some(span)) if !r.playing && r.t_s >= span.1 => {
                        Some(crate::replay::Replay {
                            t_s: window_start(span),
                            playing: true,
                        })
                    }
                    (Some(r), _) => Some(crate::replay::Replay {
                        playing: !r.playing,
                        ..r
                    }),
                    // From the start of what the charts show.
                    (None, Some(span)) => Some(crate::replay::Replay {
                        t_s: window_start(span),
                        playing: true,
                    }),
                    (None, None) => None,
                };
            }
            Command::LeaveReplay => self.replay = None,
            Command::ToggleGainMap => self.gain_map_open = !self.gain_map_open,
            Command::StartGainMap => {
                self.gain_map = Some(crate::gain_map::GainMap::new(self.map_spec, &self.settings));
            }
            Command::CancelGainMap => {
                if let Some(map) = self.gain_map.as_mut() {
                    map.cancel();
                }
            }
            Command::LoadGains(gains) => self.load_gains(gains, ctx),
            Command::FindShortestCycle => {
                self.shortest = Some(crate::min_cycle_job::MinCycleJob::new(&self.settings));
            }
            Command::SetCycleTime(t) => {
                let range = crate::settings::CYCLE_TIME_RANGE_S;
                if range.contains(&t) {
                    self.settings.cycle_time_s = t;
                    self.apply(Command::CycleTimeChanged, ctx);
                }
            }
            Command::ToggleFig13 => {
                self.fig13 = match self.fig13 {
                    Some(_) => None,
                    None => Some(crate::paper_torques::PaperTorques::default()),
                };
            }
        }
    }

    /// The robot drawn and the run started afresh from the settings (after they changed as a
    /// whole: defaults restored, a lesson step set up).
    fn restart_from_settings(&mut self) {
        self.kinematic = self
            .robot
            .as_ref()
            .and_then(|r| KinematicState::new(r, self.settings.target, self.settings.working_mode));
        self.runner.rebuild(&self.settings, None);
        self.refresh_target();
    }

    /// Gains, controller and scenario back to the paper's; a fresh run from the cycle's start.
    fn restore_defaults(&mut self, ctx: &egui::Context) {
        self.settings = self.settings.with_scenario_defaults();
        self.restart_from_settings();
        self.tell(
            ctx,
            "Defaults restored: the paper's dynamic controller and gains, Tc = 0.84 s, no payload, torque saturation on.",
        );
    }

    /// Puts the latest complete cycle of the run into the runs table (once per cycle).
    fn record_run(&mut self) {
        let completed = self.runner.metrics.completed;
        if completed < self.cycles_recorded {
            // A new run started (its count began again).
            self.cycles_recorded = 0;
        }
        if completed == self.cycles_recorded || self.settings.mode != Mode::Adept {
            return;
        }
        if let Some(last) = self.runner.metrics.last.as_ref() {
            let settings = crate::run_library::RunSettings::of(&self.settings);
            let tc = self.settings.cycle_time_s;
            let cycle = ((completed - 1) as f64 * tc, completed as f64 * tc);
            let signals = self
                .runner
                .history
                .resampled(cycle, crate::run_library::SIGNAL_SAMPLES);
            self.runs.record(settings, last, completed, signals);
        }
        self.cycles_recorded = completed;
    }

    /// Puts a run's settings back and starts it from the cycle's start.
    fn load_run(&mut self, id: u64, ctx: &egui::Context) {
        let Some(entry) = self.runs.get(id) else {
            return;
        };
        entry.settings.apply(&mut self.settings);
        self.settings.mode = Mode::Adept;
        self.restart_from_settings();
        self.runner.playing = self.runner.sim().is_some();
        self.tell(
            ctx,
            format!("Run #{id} loaded: its gains and scenario, from the start."),
        );
    }

    /// Sets a gain map cell's gains and runs the Adept cycle with them from its start.
    fn load_gains(&mut self, gains: h4_core::Gains, ctx: &egui::Context) {
        if gains.validate().is_err() {
            return;
        }
        self.settings.gains = gains;
        self.settings.mode = Mode::Adept;
        self.restart_from_settings();
        self.runner.playing = self.runner.sim().is_some();
        self.tell(
            ctx,
            format!(
                "Gains from the map: Kp = {} 1/s, Kd = {}, Kv = {} N·m·s/rad, ΔT = {} ms; the cycle runs from its start.",
                ui::short_number(gains.kp_per_s),
                ui::short_number(gains.kd),
                ui::short_number(gains.kv_nm_per_rad_s),
                ui::short_number(gains.sample_period_s * 1e3)
            ),
        );
    }

    /// The shortest-cycle search's answer (s), once found.
    pub fn shortest_cycle_s(&self) -> Option<f64> {
        self.shortest.as_ref()?.as_ref().ok()?.answer_s()
    }

    /// The shortest-cycle search as the playback section shows it.
    fn shortest_view(&self) -> Option<ui::ShortestCycleView> {
        Some(match self.shortest.as_ref()? {
            Ok(job) => ui::ShortestCycleView {
                text: job.summary(),
                answer_s: job.answer_s(),
                running: !job.is_complete(),
            },
            Err(why) => ui::ShortestCycleView {
                text: format!("No search: {why}."),
                ..ui::ShortestCycleView::default()
            },
        })
    }

    /// Cells of the gain map computed, of all (none when there is no map).
    pub fn gain_map_progress(&self) -> Option<(usize, usize)> {
        self.gain_map
            .as_ref()
            .map(crate::gain_map::GainMap::progress)
    }

    /// A notice about a setting the app changed; it fades by itself.
    fn tell(&mut self, ctx: &egui::Context, text: impl Into<String>) {
        let now = ctx.input(|i| i.time);
        self.notices.push(Notice::fading(text, now));
    }

    /// The control the help points at, while it is outlined.
    fn highlighted(&self, ctx: &egui::Context) -> Option<crate::help::Control> {
        let (control, until) = self.highlight?;
        let now = ctx.input(|i| i.time);
        if now < until {
            ctx.request_repaint_after(web_time::Duration::from_secs_f64(until - now));
            Some(control)
        } else {
            None
        }
    }

    /// The sampled loop's stability for the gains set (dynamic modes).
    fn stability(&self) -> Option<crate::ui::StabilityEstimate> {
        self.loop_stability.as_ref().and_then(|(_, s)| *s)
    }

    /// Re-estimates the loop's stability when what it depends on changed.
    fn update_loop_stability(&mut self) {
        let s = &self.settings;
        let inputs = StabilityInputs {
            gains: s.gains,
            payload_kg: s.payload_kg,
            payload_inertia_kgm2: s.payload_inertia_kgm2,
            timing: h4_core::CommandTiming::of_delay(s.computation_delay),
        };
        if self
            .loop_stability
            .as_ref()
            .is_some_and(|(done, _)| *done == inputs)
        {
            return;
        }
        let (params, _) = crate::runner::params_and_config(s);
        let analyse = |timing| h4_core::sampled_loop_stability(&s.gains, &params, timing).ok();
        let estimate = analyse(inputs.timing).map(|analysis| crate::ui::StabilityEstimate {
            analysis,
            stable_on_time: inputs.timing == h4_core::CommandTiming::OnTime
                || analyse(h4_core::CommandTiming::OnTime)
                    .is_some_and(|on_time| on_time.verdict == h4_core::LoopVerdict::Stable),
        });
        self.loop_stability = Some((inputs, estimate));
    }

    /// What to tell the user about a run that stopped: the core's reason, the likely cause
    /// from the loop analysis when it went unstable, and what to do.
    fn halt_message(&self, error: &h4_core::SimError) -> String {
        let mut text = sentence(&describe(error));
        let unstable = error
            .halt_reason()
            .is_some_and(h4_core::HaltReason::is_instability);
        if unstable {
            if let Some(cause) = self.stability().and_then(|s| s.analysis.cause) {
                text.push_str(&format!(". Likely cause: {cause}"));
            }
            text.push_str(
                ". Reset runs again with these gains; Restore defaults goes back to the paper's.",
            );
        } else {
            text.push_str(". Press Reset.");
        }
        text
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
        // A lesson lives beside the kinematic view: it closes, giving back the scene from
        // before it, and the mode chosen applies.
        if mode.is_dynamic() && self.leave_lesson(true) {
            self.settings.mode = mode;
            self.restart_from_settings();
            return;
        }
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

    /// Drops the notices about a scene (a working-mode switch explained, a confirmation), not
    /// errors or notices carrying something to copy by hand.
    fn drop_scene_notices(&mut self) {
        self.notices.retain(|n| n.is_error || n.detail.is_some());
    }

    /// Closes an open lesson for a dynamic mode and says so; `give_back` restores the scene
    /// from before it. Whether one was open.
    fn leave_lesson(&mut self, give_back: bool) -> bool {
        if self.settings.lesson.take().is_none() {
            return false;
        }
        if let Some(scene) = self.before_lesson.take().filter(|_| give_back) {
            scene.restore(&mut self.settings);
        }
        self.drop_scene_notices();
        self.notices.push(Notice::info(
            "Lesson closed: lessons run in the kinematic mode. Learn opens them again.",
        ));
        true
    }

    /// A lesson shows beside the kinematic view only: a scenario loaded in a dynamic mode (a
    /// preset, a run or a gain map cell) closes it, keeping what was loaded.
    fn close_lesson_out_of_sight(&mut self) {
        if self.settings.mode.is_dynamic() {
            self.leave_lesson(false);
        }
    }

    /// Opens a lesson's step (setting its scene), or closes the lesson (giving back the scene
    /// from before it opened).
    fn open_lesson(&mut self, progress: Option<crate::settings::LessonProgress>) {
        let was_open = self.settings.lesson.is_some();
        self.settings.lesson = progress.and_then(crate::lessons::clamp_progress);
        let Some((_, step)) = self.settings.lesson.and_then(crate::lessons::lesson_step) else {
            if let Some(scene) = self.before_lesson.take() {
                scene.restore(&mut self.settings);
                self.restart_from_settings();
            }
            return;
        };
        if was_open {
            // What was said about the last step's scene no longer holds, nor the ghost picked.
            self.drop_scene_notices();
            self.assembly = None;
        } else {
            self.before_lesson = Some(crate::lessons::SceneSettings::of(&self.settings));
        }
        (step.setup)(&mut self.settings);
        self.restart_from_settings();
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
    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        // A link pasted into the open tab (eframe repaints on `hashchange`).
        let fragment = page_link().filter(|l| is_link(l));
        if fragment.is_some() {
            clear_page_link();
        }
        if let Some(link) = link_to_open(fragment, &mut self.opened_link) {
            self.open_link(ctx, &link);
        }
        self.tick(ctx);
        // Stored a little after a change (`autosave.rs`), not only every 30 s.
        let now = ctx.input(|i| i.time);
        if self.saved.due(now, &self.settings, &self.runs) {
            if let Some(storage) = frame.storage_mut() {
                eframe::App::save(self, storage);
            }
        }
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
        self.runs.store(storage);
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

/// A link's settings over `base`, and the scene its lesson gives back when it closes. A
/// lesson is open only if the link names one; a lesson it names first sets that step's scene
/// (links do not hold the camera), then the link's own fields apply; closing it gives back
/// the link's own scene (its mode, which the open lesson overrides, for one).
fn settings_from_link(
    link: &str,
    base: &Settings,
) -> Result<(Settings, Option<crate::lessons::SceneSettings>), link::LinkError> {
    let base = Settings {
        lesson: None,
        ..base.clone()
    };
    let decoded = link::decode(link, &base)?;
    let Some(progress) = decoded.lesson else {
        return Ok((decoded, None));
    };
    let (_, step) =
        crate::lessons::lesson_step(progress).ok_or_else(|| link::LinkError::Field {
            key: "lesson".to_owned(),
            reason: format!(
                "must name one of the {} lessons (from 0) and one of its steps, got {}.{}",
                crate::lessons::LESSONS.len(),
                progress.lesson,
                progress.step
            ),
        })?;
    let own_scene = crate::lessons::SceneSettings::of(&decoded);
    let mut scene = base;
    (step.setup)(&mut scene);
    Ok((link::decode(link, &scene)?, Some(own_scene)))
}

/// Settings as the app can use them: sanitized, and a lesson that no longer exists dropped, a
/// stale step pulled back (stored settings and links alike).
fn usable(settings: Settings) -> Settings {
    let mut settings = settings.sanitized();
    settings.lesson = settings.lesson.and_then(crate::lessons::clamp_progress);
    if settings.lesson.is_some() {
        // A lesson shows beside the kinematic view only (a link may name both).
        settings.mode = Mode::Kinematic;
    }
    settings
}

/// The link to open from the URL fragment this frame. The fragment is cleared once read, so one
/// that is still there the next frame (a browser that would not clear it) is not opened again;
/// once it is gone, the same link pasted later opens again.
fn link_to_open(fragment: Option<String>, opened: &mut Option<String>) -> Option<String> {
    if fragment == *opened {
        return None;
    }
    opened.clone_from(&fragment);
    fragment
}

/// Whether a URL fragment holds a link (more than the `#`).
fn is_link(fragment: &str) -> bool {
    !fragment.trim().trim_start_matches('#').is_empty()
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

#[cfg(test)]
mod tests {
    use super::link_to_open;

    /// A link in the fragment opens once while it stays there, and again when pasted anew after
    /// the fragment was cleared.
    #[test]
    fn a_fragment_opens_its_link_once_and_again_when_pasted_anew() {
        let mut opened = None;
        let link = || Some("#v=1&tc_s=0.6".to_owned());
        assert_eq!(link_to_open(link(), &mut opened), link());
        assert_eq!(
            link_to_open(link(), &mut opened),
            None,
            "not cleared: not again"
        );
        assert_eq!(link_to_open(None, &mut opened), None, "cleared");
        assert_eq!(link_to_open(link(), &mut opened), link(), "pasted anew");
    }
}
