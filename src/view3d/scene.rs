//! Plain data description of what the 3D view draws this frame.
//!
//! The caller builds a [`Scene`] every frame (in metres, base frame, z up); the renderer turns it
//! into instance and vertex data. Nothing here touches the GPU.

use egui::Color32;
use glam::{Quat, Vec3};

/// A shaded solid primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere { center: Vec3, radius: f32 },
    /// A cylinder with flat caps between two points.
    Cylinder { a: Vec3, b: Vec3, radius: f32 },
    /// A cylinder with spherical ends between two points.
    Capsule { a: Vec3, b: Vec3, radius: f32 },
    /// A box with the given half extents, rotated about its centre.
    Cuboid {
        center: Vec3,
        half_extents: Vec3,
        rotation: Quat,
    },
}

/// A solid with its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    pub shape: Shape,
    pub color: Color32,
}

/// A polyline drawn one pixel wide, depth-tested.
#[derive(Clone, Debug, PartialEq)]
pub struct LineStrip {
    pub points: Vec<Vec3>,
    pub color: Color32,
}

/// Everything the 3D view draws in one frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub solids: Vec<Solid>,
    pub lines: Vec<LineStrip>,
}

impl Scene {
    /// Adds a solid.
    pub fn solid(&mut self, shape: Shape, color: Color32) {
        self.solids.push(Solid { shape, color });
    }

    /// Adds a sphere.
    pub fn sphere(&mut self, center: Vec3, radius: f32, color: Color32) {
        self.solid(Shape::Sphere { center, radius }, color);
    }

    /// Adds a flat-capped cylinder from `a` to `b`.
    pub fn cylinder(&mut self, a: Vec3, b: Vec3, radius: f32, color: Color32) {
        self.solid(Shape::Cylinder { a, b, radius }, color);
    }

    /// Adds a capsule from `a` to `b`.
    pub fn capsule(&mut self, a: Vec3, b: Vec3, radius: f32, color: Color32) {
        self.solid(Shape::Capsule { a, b, radius }, color);
    }

    /// Adds a box.
    pub fn cuboid(&mut self, center: Vec3, half_extents: Vec3, rotation: Quat, color: Color32) {
        self.solid(
            Shape::Cuboid {
                center,
                half_extents,
                rotation,
            },
            color,
        );
    }

    /// Adds a polyline (ignored if it has fewer than two points).
    pub fn line_strip(&mut self, points: Vec<Vec3>, color: Color32) {
        if points.len() >= 2 {
            self.lines.push(LineStrip { points, color });
        }
    }

    /// Adds a single segment.
    pub fn segment(&mut self, a: Vec3, b: Vec3, color: Color32) {
        self.line_strip(vec![a, b], color);
    }
}
