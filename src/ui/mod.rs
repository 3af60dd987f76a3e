//! The panels around the 3D view; each emits [`crate::command::Command`]s.

mod controls;
mod fig13;
mod gain_map;
mod help_window;
mod kinematics_panel;
mod learn;
mod metrics_panel;
mod notices;
mod plots;
mod runs;
mod target_panel;
mod timeline;

pub use controls::{
    control_ui, explained, mode_ui, playback_ui, presets_ui, section, share_ui, transport_ui,
    ControlsView, PlaybackRects, ShortestCycleView, StabilityEstimate,
};
pub use fig13::fig13_ui;
pub use gain_map::{gain_map_ui, short as short_number, GainMapView};
pub use help_window::{help_window_ui, HelpState};
pub use kinematics_panel::{kinematics_ui, KinematicsRects, KinematicsView, MapTexture};
pub use learn::learn_ui;
pub use metrics_panel::{metrics_ui, MetricsScope};
pub use notices::{notice_ui, notices_ui, Notice};
pub use plots::{
    overlay_legend_ui, plot_options_ui, plots_ui, PlotOverlay, PlotsView, DESIRED_PATH,
};
pub use runs::{overlay_colour, runs_ui};
pub use target_panel::{target_ui, TargetView};
pub use timeline::{timeline_ui, TimelineRects, TimelineView};

/// A margin bar's fill: the 3D view's margin colour darkened, so the bar's white words stay
/// readable on its amber.
fn bar_fill(margin: f64) -> egui::Color32 {
    let c = crate::robot_scene::margin_colour(margin);
    let dim = |v: u8| (f32::from(v) * 0.62) as u8;
    egui::Color32::from_rgb(dim(c.r()), dim(c.g()), dim(c.b()))
}

/// The velocity and force ellipsoids at the tool, in the 3D view and their captions.
pub const VELOCITY_ELLIPSOID: egui::Color32 = egui::Color32::from_rgb(90, 160, 255);
pub const FORCE_ELLIPSOID: egui::Color32 = egui::Color32::from_rgb(255, 150, 60);

/// What is wrong or over a limit: errors, a halted run, a figure beyond the robot's limits.
const WARNING_RED: egui::Color32 = egui::Color32::from_rgb(240, 90, 90);
