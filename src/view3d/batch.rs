//! Turns a [`Scene`] into the GPU-ready instance and vertex arrays uploaded each frame.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Quat, Vec3};

use super::scene::{Scene, Shape};

/// Per-instance data of a shaded solid (vertex buffer 1 of the solid pipeline).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SolidInstance {
    /// Base-from-mesh transform, column major.
    pub model: [[f32; 4]; 4],
    /// Inverse transpose of the model's linear part, columns padded to vec4.
    pub normal: [[f32; 4]; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// One end of a line segment.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    /// Linear premultiplied RGBA.
    pub color: [f32; 4],
}

/// Instances grouped by the unit mesh they are drawn with, plus line segments.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    pub spheres: Vec<SolidInstance>,
    pub cylinders: Vec<SolidInstance>,
    pub cubes: Vec<SolidInstance>,
    /// Pairs of vertices (a line list).
    pub lines: Vec<LineVertex>,
}

fn instance(model: Mat4, color: [f32; 4]) -> Option<SolidInstance> {
    let linear = Mat3::from_mat4(model);
    if !model.is_finite() || linear.determinant().abs() < 1e-18 {
        return None; // degenerate or NaN: draw nothing rather than garbage
    }
    let n = linear.inverse().transpose();
    Some(SolidInstance {
        model: model.to_cols_array_2d(),
        normal: [
            n.x_axis.extend(0.0).to_array(),
            n.y_axis.extend(0.0).to_array(),
            n.z_axis.extend(0.0).to_array(),
        ],
        color,
    })
}

/// Transform taking the unit cylinder (radius 1, z from 0 to 1) onto the segment a→b.
fn cylinder_model(a: Vec3, b: Vec3, radius: f32) -> Option<Mat4> {
    let axis = b - a;
    let dir = axis.try_normalize()?;
    let (x, y) = dir.any_orthonormal_pair();
    Some(Mat4::from_cols(
        (x * radius).extend(0.0),
        (y * radius).extend(0.0),
        axis.extend(0.0),
        a.extend(1.0),
    ))
}

impl Batch {
    /// Converts every solid and line of the scene; NaN or degenerate items are skipped.
    pub fn from_scene(scene: &Scene) -> Self {
        let mut batch = Self::default();
        for solid in &scene.solids {
            let color = egui::Rgba::from(solid.color).to_array();
            match solid.shape {
                Shape::Sphere { center, radius } => batch.push_sphere(center, radius, color),
                Shape::Cylinder { a, b, radius } => {
                    if let Some(m) = cylinder_model(a, b, radius).and_then(|m| instance(m, color)) {
                        batch.cylinders.push(m);
                    }
                }
                Shape::Capsule { a, b, radius } => {
                    if let Some(m) = cylinder_model(a, b, radius).and_then(|m| instance(m, color)) {
                        batch.cylinders.push(m);
                    }
                    batch.push_sphere(a, radius, color);
                    batch.push_sphere(b, radius, color);
                }
                Shape::Cuboid {
                    center,
                    half_extents,
                    rotation,
                } => {
                    let rotation = if rotation.is_finite() {
                        rotation.normalize()
                    } else {
                        Quat::IDENTITY
                    };
                    let m = Mat4::from_scale_rotation_translation(half_extents, rotation, center);
                    if let Some(m) = instance(m, color) {
                        batch.cubes.push(m);
                    }
                }
            }
        }
        for strip in &scene.lines {
            let color = egui::Rgba::from(strip.color).to_array();
            for pair in strip.points.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                if a.is_finite() && b.is_finite() {
                    batch.lines.push(LineVertex {
                        position: a.to_array(),
                        color,
                    });
                    batch.lines.push(LineVertex {
                        position: b.to_array(),
                        color,
                    });
                }
            }
        }
        batch
    }

    fn push_sphere(&mut self, center: Vec3, radius: f32, color: [f32; 4]) {
        let m = Mat4::from_scale_rotation_translation(Vec3::splat(radius), Quat::IDENTITY, center);
        if let Some(m) = instance(m, color) {
            self.spheres.push(m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::Color32;

    #[test]
    fn capsule_is_a_cylinder_and_two_spheres() {
        let mut scene = Scene::default();
        scene.capsule(Vec3::ZERO, Vec3::Z, 0.1, Color32::RED);
        let batch = Batch::from_scene(&scene);
        assert_eq!((batch.cylinders.len(), batch.spheres.len()), (1, 2));
    }

    #[test]
    fn nan_and_degenerate_solids_are_dropped() {
        let mut scene = Scene::default();
        scene.sphere(Vec3::NAN, 0.1, Color32::RED);
        scene.cylinder(Vec3::ONE, Vec3::ONE, 0.1, Color32::RED);
        scene.segment(Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Color32::RED);
        let batch = Batch::from_scene(&scene);
        assert!(batch.spheres.is_empty() && batch.cylinders.is_empty() && batch.lines.is_empty());
    }

    #[test]
    fn cylinder_maps_unit_axis_onto_segment() {
        let (a, b) = (Vec3::new(0.1, 0.2, 0.3), Vec3::new(-0.2, 0.4, -0.1));
        let Some(m) = cylinder_model(a, b, 0.05) else {
            panic!("non-degenerate segment");
        };
        assert!(m.transform_point3(Vec3::ZERO).distance(a) < 1e-6);
        assert!(m.transform_point3(Vec3::Z).distance(b) < 1e-6);
        let rim = m.transform_point3(Vec3::X) - a;
        assert!((rim.length() - 0.05).abs() < 1e-6);
    }
}
