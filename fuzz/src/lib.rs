//! What the fuzz targets run: the app's link parser and settings, compiled from the app's own
//! files (`src/link.rs`, `src/settings.rs`) without the rest of the app (egui, wgpu), and the
//! invariants the tests check (`tests/link_input`, `crates/h4-core/tests/input`).
//!
//! `settings.rs` names the 3D view's camera; a stand-in takes its place here. If `link.rs` or
//! `settings.rs` start using more of the app, this crate stops building: see `fuzz/README.md`.

/// Stand-in for the app's `view3d` module: `Settings` only stores the camera.
pub mod view3d {
    #[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
    pub struct OrbitCamera {
        stand_in: (),
    }
}

#[path = "../../src/settings.rs"]
pub mod settings;

#[path = "../../src/link.rs"]
pub mod link;

/// The names `link_input` expects from its includer.
pub mod api {
    pub use crate::link::{decode, encode};
    pub use crate::settings::{Mode, Settings};
}

/// The link invariants of the root package's tests.
#[path = "../../tests/link_input/mod.rs"]
pub mod link_input;

/// The parameter invariants of h4-core's tests.
#[path = "../../crates/h4-core/tests/input/mod.rs"]
pub mod params_input;

/// Simulated time of the runs each accepted parameter file gets (s).
pub const RUN_S: f64 = 0.01;
