//! Orbit camera (z up) with pan, zoom, reset, and ray-picking helpers.

use egui::{Pos2, Rect, Vec2};
use glam::{Mat4, Vec3, Vec4Swizzles as _};

/// Vertical field of view of a view at least [`MIN_ASPECT`] wide.
const FOV_Y_RAD: f32 = 0.7;
/// A narrower view (a tall cell beside two panels on a 1024 × 768 projector) widens its
/// vertical field so the horizontal one stays that of this aspect: the robot still fits.
const MIN_ASPECT: f32 = 1.0;
/// The widest vertical field that allows.
const MAX_FOV_Y_RAD: f32 = 1.4;
const NEAR_M: f32 = 0.01;
const FAR_M: f32 = 50.0;
const MIN_DISTANCE_M: f32 = 0.1;
const MAX_DISTANCE_M: f32 = 10.0;
/// Keep the camera just short of the poles so the view never flips.
const MAX_PITCH_RAD: f32 = 1.55;

/// A camera orbiting a focus point, looking at it from `distance_m` away.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// Point the camera looks at, base frame, metres.
    pub focus: Vec3,
    /// Azimuth of the eye around z, from +x towards +y.
    pub yaw_rad: f32,
    /// Elevation of the eye above the focus' horizontal plane.
    pub pitch_rad: f32,
    pub distance_m: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            focus: Vec3::new(0.0, 0.0, -0.30),
            yaw_rad: -1.05,
            pitch_rad: 0.30,
            distance_m: 1.55,
        }
    }
}

/// A ray in the base frame; `dir` is unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

impl Ray {
    /// Point where the ray meets the horizontal plane at height `z_m`, if in front of it.
    pub fn hit_horizontal_plane(&self, z_m: f32) -> Option<Vec3> {
        if self.dir.z.abs() < 1e-6 {
            return None;
        }
        let t = (z_m - self.origin.z) / self.dir.z;
        (t > 0.0).then(|| self.origin + t * self.dir)
    }

    /// Distance along the ray to the first hit of a sphere, if any.
    pub fn hit_sphere(&self, center: Vec3, radius: f32) -> Option<f32> {
        let oc = self.origin - center;
        let b = oc.dot(self.dir);
        let c = oc.length_squared() - radius * radius;
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let t = -b - disc.sqrt();
        (t > 0.0).then_some(t)
    }

    /// Parameter along a vertical line through `anchor` closest to this ray: the z of the point
    /// on that line nearest the ray. Used to drag a height handle.
    pub fn closest_z_on_vertical(&self, anchor: Vec3) -> Option<f32> {
        // Closest points between the ray and the line anchor + s·z.
        let w0 = self.origin - anchor;
        let b = self.dir.z;
        let d = self.dir.dot(w0);
        let e = w0.z;
        let denom = 1.0 - b * b;
        if denom < 1e-6 {
            return None;
        }
        let s = (e - b * d) / denom;
        Some(anchor.z + s)
    }
}

impl OrbitCamera {
    /// Eye position in the base frame.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        self.focus + self.distance_m * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// View matrix: view-from-base.
    pub fn view_from_base(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.focus, Vec3::Z)
    }

    /// Vertical field of view for a viewport of this aspect ratio.
    fn fov_y_rad(aspect: f32) -> f32 {
        if aspect >= MIN_ASPECT || !aspect.is_finite() {
            return FOV_Y_RAD;
        }
        let half = (FOV_Y_RAD * 0.5).tan() * MIN_ASPECT / aspect.max(1e-3);
        (2.0 * half.atan()).min(MAX_FOV_Y_RAD)
    }

    /// Projection with a [0, 1] depth range (WebGPU convention).
    pub fn clip_from_view(aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(
            Self::fov_y_rad(aspect),
            aspect.max(1e-3),
            NEAR_M,
            FAR_M,
        )
    }

    /// Full transform from base frame to clip space for a viewport of this aspect ratio.
    pub fn clip_from_base(&self, aspect: f32) -> Mat4 {
        Self::clip_from_view(aspect) * self.view_from_base()
    }

    /// Rotates the view by a screen drag (points).
    pub fn orbit(&mut self, drag: Vec2) {
        self.yaw_rad -= drag.x * 0.008;
        self.pitch_rad = (self.pitch_rad + drag.y * 0.008).clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
    }

    /// Moves the focus in the view plane so the scene follows the pointer.
    pub fn pan(&mut self, drag: Vec2, rect: Rect) {
        let view = self.view_from_base();
        let right = view.row(0).xyz();
        let up = view.row(1).xyz();
        let fov_y = Self::fov_y_rad(rect.aspect_ratio());
        let m_per_point = 2.0 * self.distance_m * (fov_y * 0.5).tan() / rect.height().max(1.0);
        self.focus += (-drag.x * right + drag.y * up) * m_per_point;
    }

    /// Zooms by a factor (> 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m / factor).clamp(MIN_DISTANCE_M, MAX_DISTANCE_M);
        }
    }

    /// Back to the default view.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Ray through a screen position inside `rect`.
    pub fn ray(&self, rect: Rect, pos: Pos2) -> Option<Ray> {
        let ndc_x = 2.0 * (pos.x - rect.left()) / rect.width() - 1.0;
        let ndc_y = 1.0 - 2.0 * (pos.y - rect.top()) / rect.height();
        let base_from_clip = self.clip_from_base(rect.aspect_ratio()).inverse();
        let near = base_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = base_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        let dir = (far - near).try_normalize()?;
        Some(Ray { origin: near, dir })
    }

    /// Screen position of a base-frame point, if it is in front of the camera.
    pub fn project(&self, rect: Rect, point: Vec3) -> Option<Pos2> {
        let clip = self.clip_from_base(rect.aspect_ratio()) * point.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        Some(Pos2::new(
            rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
            rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn project_then_ray_passes_through_point() {
        let cam = OrbitCamera::default();
        let rect = Rect::from_min_size(Pos2::new(10.0, 20.0), Vec2::new(800.0, 600.0));
        let p = Vec3::new(0.1, -0.05, -0.5);
        let Some(screen) = cam.project(rect, p) else {
            panic!("point should be visible");
        };
        let Some(ray) = cam.ray(rect, screen) else {
            panic!("ray should exist");
        };
        let to_p = p - ray.origin;
        let off_axis = (to_p - to_p.dot(ray.dir) * ray.dir).length();
        assert!(off_axis < 1e-4, "ray misses the point by {off_axis} m");
    }

    /// The default view's robot, 0.45 m either side of the focus across the view, fits a view
    /// 0.6 as wide as it is tall (it would reach 1.33 of the half-width with the fixed field).
    #[test]
    fn a_narrow_view_widens_its_field_so_the_robot_fits() {
        let cam = OrbitCamera::default();
        let right = cam.view_from_base().row(0).xyz();
        for aspect in [0.6_f32, 1.0, 2.4] {
            let rect = Rect::from_min_size(Pos2::ZERO, Vec2::new(600.0 * aspect, 600.0));
            for side in [-1.0, 1.0] {
                let edge = cam.project(rect, cam.focus + side * 0.45 * right).unwrap();
                assert!(
                    (0.0..=rect.width()).contains(&edge.x),
                    "aspect {aspect}: the robot's side at x = {} of {}",
                    edge.x,
                    rect.width()
                );
            }
        }
    }

    #[test]
    fn depth_range_is_zero_to_one() {
        let proj = OrbitCamera::clip_from_view(1.0);
        let near = proj.project_point3(Vec3::new(0.0, 0.0, -NEAR_M));
        let far = proj.project_point3(Vec3::new(0.0, 0.0, -FAR_M));
        assert!(near.z.abs() < 1e-5, "near maps to {}", near.z);
        assert!((far.z - 1.0).abs() < 1e-5, "far maps to {}", far.z);
    }
}
