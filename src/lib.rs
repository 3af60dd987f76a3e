//! h4-sim: an interactive simulator of the H4 four-DOF parallel robot (Choi et al., ICRA 2003).
//!
//! The app crate: UI, 3D view and wiring to `h4-core`. The binaries in `main.rs` stay thin.

mod app;
mod robot_points;
mod robot_scene;
mod settings;
pub mod view3d;

pub use app::H4App;
pub use robot_points::RobotPoints;
pub use settings::Settings;
