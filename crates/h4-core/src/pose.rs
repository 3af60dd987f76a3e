//! The traveling plate's pose X = (x, y, z, α) and its 4-vector form.

use glam::{DVec3, DVec4};

/// Output pose of the H4: position of O_t (centre of the central bar) in Σb and rotation α
/// of the central bar about z_b.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlatePose {
    /// O_t in the base frame (m).
    pub position: DVec3,
    /// Rotation of the central bar about z_b (rad).
    pub alpha_rad: f64,
}

impl PlatePose {
    pub const fn new(position: DVec3, alpha_rad: f64) -> Self {
        Self {
            position,
            alpha_rad,
        }
    }

    /// X as the 4-vector (x, y, z, α) used by the velocity model.
    pub fn to_vec4(self) -> DVec4 {
        self.position.extend(self.alpha_rad)
    }

    pub fn from_vec4(x: DVec4) -> Self {
        Self::new(x.truncate(), x.w)
    }

    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.alpha_rad.is_finite()
    }

    /// u(α) = (cos α, sin α, 0): the direction of the central bar.
    pub fn bar_direction(&self) -> DVec3 {
        let (s, c) = self.alpha_rad.sin_cos();
        DVec3::new(c, s, 0.0)
    }
}

impl Default for PlatePose {
    fn default() -> Self {
        Self::new(DVec3::new(0.0, 0.0, -0.52), 0.0)
    }
}
