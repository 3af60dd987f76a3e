//! The browser test's view of the app: with `?e2e=1` in the URL, the app logs its state and the
//! screen rectangles of the widgets the test clicks, as `H4_UI {json}` lines
//! (protocol described in `tests/e2e/app.spec.mjs`).

use egui::Rect;
use h4_core::PlatePose;

use crate::settings::PlotKind;

/// Seconds between state lines.
const PERIOD_S: f64 = 0.25;

/// Rectangles of the widgets a test needs this frame (egui points; reported in CSS px).
#[derive(Clone, Debug, Default)]
pub struct WidgetRects {
    pub play: Option<Rect>,
    pub pause: Option<Rect>,
    pub reset: Option<Rect>,
    pub target_handle: Option<Rect>,
    pub view3d: Option<Rect>,
    /// The kinematics panel's "Leg 3" working-mode button.
    pub leg3_mode: Option<Rect>,
    /// The kinematics panel's workspace checkbox.
    pub workspace_toggle: Option<Rect>,
    /// The left panel's target section (heading to its last line).
    pub target_panel: Option<Rect>,
    /// Each plot drawn, as `plot_<name>`.
    pub plots: Vec<(PlotKind, Rect)>,
    /// The timeline's slider under the plots, and its "Desired ghost" checkbox.
    pub timeline: Option<Rect>,
    pub ghost_toggle: Option<Rect>,
}

/// What the app reports each line.
#[derive(Clone, Debug)]
pub struct UiState {
    pub sim_time_s: f64,
    pub playing: bool,
    pub plot_points: usize,
    pub plate: PlatePose,
    pub target: PlatePose,
    /// Median CPU time of the app's recent frames (ms).
    pub frame_cpu_ms: Option<f64>,
    /// Link name of the mode (`kinematic`, `follow`, `adept`).
    pub mode: &'static str,
    /// Working mode 0..15.
    pub working_mode: u8,
    /// Motor angles drawn (rad).
    pub theta: [f64; 4],
    /// Whether the target is refused.
    pub target_error: bool,
    /// Segments of the workspace outline drawn in 3D (0 when not shown or not done).
    pub workspace_outline: usize,
    /// Presentation mode is on.
    pub presentation: bool,
    /// The recorded instant shown, while replaying (s).
    pub replay_t_s: Option<f64>,
    /// The desired ghost is drawn.
    pub desired_ghost: bool,
    /// Runs in the runs table.
    pub runs: usize,
    /// The gain map's cells done and in all, and its wall time to completion (s), if any.
    pub gain_map: Option<(usize, usize, Option<f64>)>,
    pub widgets: WidgetRects,
}

/// Emits the state lines when enabled.
#[derive(Debug, Default)]
pub struct Reporter {
    enabled: bool,
    frames: u64,
    last_report_s: f64,
}

/// `[x, y, w, h]` in CSS px: egui points times the zoom factor (text size, presentation).
fn rect_json(r: Rect, zoom: f32) -> serde_json::Value {
    serde_json::json!([
        r.min.x * zoom,
        r.min.y * zoom,
        r.width() * zoom,
        r.height() * zoom
    ])
}

/// `[x, y, z, alpha]`; a coordinate that is not finite is written as `null` (serde_json's way),
/// which the test rejects, rather than as a plausible-looking 0.
fn pose_json(p: &PlatePose) -> serde_json::Value {
    let v = [p.position.x, p.position.y, p.position.z, p.alpha_rad];
    serde_json::json!(v)
}

impl Reporter {
    /// Enabled by `e2e=1` in the page's query string (never natively).
    pub fn from_environment() -> Self {
        Self {
            enabled: query_has_e2e(),
            ..Self::default()
        }
    }

    /// Call once per painted frame.
    pub fn frame(&mut self, ctx: &egui::Context, state: &UiState) {
        if !self.enabled {
            return;
        }
        self.frames += 1;
        let now = ctx.input(|i| i.time);
        ctx.request_repaint_after(web_time::Duration::from_secs_f64(PERIOD_S));
        if self.frames > 1 && now - self.last_report_s < PERIOD_S {
            return;
        }
        self.last_report_s = now;
        let w = &state.widgets;
        let zoom = ctx.zoom_factor();
        let mut widgets = serde_json::Map::new();
        for (name, rect) in [
            ("play", w.play),
            ("pause", w.pause),
            ("reset", w.reset),
            ("target_handle", w.target_handle),
            ("view3d", w.view3d),
            ("leg3_mode", w.leg3_mode),
            ("workspace_toggle", w.workspace_toggle),
            ("target_panel", w.target_panel),
            ("timeline", w.timeline),
            ("ghost_toggle", w.ghost_toggle),
        ] {
            if let Some(r) = rect {
                widgets.insert(name.to_owned(), rect_json(r, zoom));
            }
        }
        for (kind, rect) in &w.plots {
            widgets.insert(format!("plot_{}", kind.name()), rect_json(*rect, zoom));
        }
        let mut json = serde_json::json!({
            "v": 1,
            "frame": self.frames,
            "ppp": ctx.pixels_per_point(),
            "sim_time_s": state.sim_time_s,
            "playing": state.playing,
            "plot_points": state.plot_points,
            "plate": pose_json(&state.plate),
            "target": pose_json(&state.target),
            "mode": state.mode,
            "working_mode": state.working_mode,
            "theta": state.theta,
            "target_error": state.target_error,
            "workspace_outline": state.workspace_outline,
            "presentation": state.presentation,
            "desired_ghost": state.desired_ghost,
            "runs": state.runs,
            "screen": [ctx.content_rect().width(), ctx.content_rect().height()],
            "zoom": ctx.zoom_factor(),
            "widgets": widgets,
        });
        // Absent until a frame has been timed (a null would read as a broken value).
        if let (Some(ms), Some(map)) = (state.frame_cpu_ms, json.as_object_mut()) {
            map.insert("frame_cpu_ms".to_owned(), serde_json::json!(ms));
        }
        if let (Some((done, total, wall_s)), Some(map)) = (state.gain_map, json.as_object_mut()) {
            let mut gm = serde_json::json!({ "done": done, "total": total });
            if let (Some(s), Some(o)) = (wall_s, gm.as_object_mut()) {
                o.insert("wall_s".to_owned(), serde_json::json!(s));
            }
            map.insert("gain_map".to_owned(), gm);
        }
        // Absent while the live run is shown.
        if let (Some(t), Some(map)) = (state.replay_t_s, json.as_object_mut()) {
            map.insert("replay_t_s".to_owned(), serde_json::json!(t));
        }
        log::info!("H4_UI {json}");
    }
}

#[cfg(target_arch = "wasm32")]
fn query_has_e2e() -> bool {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .is_some_and(|q| q.trim_start_matches('?').split('&').any(|kv| kv == "e2e=1"))
}

#[cfg(not(target_arch = "wasm32"))]
fn query_has_e2e() -> bool {
    false
}
