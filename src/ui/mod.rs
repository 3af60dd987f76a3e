//! The panels around the 3D view; each emits [`crate::command::Command`]s.

mod about;
mod controls;
mod kinematics_panel;
mod learn;
mod metrics_panel;
mod notices;
mod plots;
mod target_panel;

pub use about::about_model_ui;
pub use controls::controls_ui;
pub use controls::ControlsView;
pub use kinematics_panel::{kinematics_ui, KinematicsRects, KinematicsView, MapTexture};
pub use learn::learn_ui;
pub use metrics_panel::metrics_ui;
pub use notices::notice_ui;
pub use notices::notices_ui;
pub use notices::Notice;
pub use plots::plots_ui;
pub use plots::PlotsView;
pub use target_panel::target_ui;
pub use target_panel::TargetView;
