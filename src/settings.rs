//! Settings that persist across reloads (eframe storage) as one serde struct.

use crate::view3d::OrbitCamera;

/// Everything the user chose that should survive a reload.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    pub camera: OrbitCamera,
}
