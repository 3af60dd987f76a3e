//! h4-sim: an interactive simulator of the H4 four-DOF parallel robot (Choi et al., ICRA 2003).
//!
//! The app crate: UI, 3D view and wiring to `h4-core`. The binaries in `main.rs` stay thin.

mod app;
mod autosave;
mod clipboard;
mod command;
mod e2e;
mod error;
mod export;
pub mod fonts;
mod frame_clock;
mod gain_map;
mod help;
mod history;
mod layout;
mod lessons;
mod link;
mod memory_storage;
mod min_cycle_job;
mod paper_torques;
mod presets;
mod replay;
mod robot_scene;
mod run_library;
mod runner;
mod settings;
mod shortcuts;
mod stored_settings;
mod target;
mod ui;
pub mod view3d;
mod workspace_view;

pub use app::H4App;
pub use error::{ExportError, TargetError};
pub use lessons::{
    clamp_progress, lesson_step, next_step, previous_step, Lesson, LessonState, LessonStep,
    LessonTask, TaskStatus, LESSONS,
};
pub use link::decode as decode_link;
pub use link::encode as encode_link;
pub use memory_storage::MemoryStorage;
pub use settings::Mode;
pub use settings::Settings;
pub use settings::{KinematicsViews, LawChoice, LessonProgress, PlotKind};
pub use settings::{
    TargetBounds, CORNER_OVERLAP_RANGE, CSV_INTERVAL_RANGE_MS, CYCLE_TIME_RANGE_S,
    PATH_ERROR_SCALES, PAYLOAD_INERTIA_RANGE_KGM2, PAYLOAD_RANGE_KG, PLAYBACK_SPEED_RANGE,
    REPLAY_SPEEDS, ROTATION_RANGE_DEG, TARGET_BOUNDS, TEXT_ZOOM_RANGE,
};
