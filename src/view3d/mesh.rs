//! Unit meshes the solids are instanced from: a sphere, a cylinder and a cube.

use bytemuck::{Pod, Zeroable};
use core::f32::consts::TAU;

/// One mesh vertex: position and outward normal in the mesh's own frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u16>,
}

impl Mesh {
    fn push(&mut self, position: [f32; 3], normal: [f32; 3]) -> u16 {
        let index = self.vertices.len() as u16;
        self.vertices.push(MeshVertex { position, normal });
        index
    }
}

/// Unit sphere centred at the origin.
pub fn unit_sphere(rings: u16, segments: u16) -> Mesh {
    let mut mesh = Mesh::default();
    for ring in 0..=rings {
        let polar = core::f32::consts::PI * f32::from(ring) / f32::from(rings);
        let (sp, cp) = polar.sin_cos();
        for seg in 0..=segments {
            let azimuth = TAU * f32::from(seg) / f32::from(segments);
            let (sa, ca) = azimuth.sin_cos();
            let n = [sp * ca, sp * sa, cp];
            mesh.push(n, n);
        }
    }
    let stride = segments + 1;
    for ring in 0..rings {
        for seg in 0..segments {
            let a = ring * stride + seg;
            let b = a + stride;
            mesh.indices
                .extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    mesh
}

/// Unit-radius cylinder along z from 0 to 1, with flat caps.
pub fn unit_cylinder(segments: u16) -> Mesh {
    let mut mesh = Mesh::default();
    // Side: separate vertices from the caps so the normals stay sharp at the rim.
    for seg in 0..=segments {
        let azimuth = TAU * f32::from(seg) / f32::from(segments);
        let (s, c) = azimuth.sin_cos();
        mesh.push([c, s, 0.0], [c, s, 0.0]);
        mesh.push([c, s, 1.0], [c, s, 0.0]);
    }
    for seg in 0..segments {
        let a = 2 * seg;
        mesh.indices
            .extend_from_slice(&[a, a + 2, a + 1, a + 1, a + 2, a + 3]);
    }
    for (z, nz) in [(0.0, -1.0), (1.0, 1.0)] {
        let center = mesh.push([0.0, 0.0, z], [0.0, 0.0, nz]);
        let first = center + 1;
        for seg in 0..segments {
            let azimuth = TAU * f32::from(seg) / f32::from(segments);
            let (s, c) = azimuth.sin_cos();
            mesh.push([c, s, z], [0.0, 0.0, nz]);
        }
        for seg in 0..segments {
            let a = first + seg;
            let b = first + (seg + 1) % segments;
            if nz > 0.0 {
                mesh.indices.extend_from_slice(&[center, a, b]);
            } else {
                mesh.indices.extend_from_slice(&[center, b, a]);
            }
        }
    }
    mesh
}

/// Cube from -1 to 1 on each axis (scale by half extents).
pub fn unit_cube() -> Mesh {
    let mut mesh = Mesh::default();
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let base = mesh.vertices.len() as u16;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = [
                n[0] + su * u[0] + sv * v[0],
                n[1] + su * u[1] + sv * v[1],
                n[2] + su * u[2] + sv * v[2],
            ];
            mesh.push(p, n);
        }
        mesh.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Every triangle must wind counter-clockwise seen from outside (its normal points outward).
    fn assert_outward(mesh: &Mesh, center_of: impl Fn(Vec3) -> Vec3) {
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]]
                .map(|i| Vec3::from(mesh.vertices[usize::from(i)].position));
            let face_n = (b - a).cross(c - a);
            if face_n.length() < 1e-6 {
                continue; // degenerate triangle at a sphere pole
            }
            let centroid = (a + b + c) / 3.0;
            assert!(
                face_n.dot(centroid - center_of(centroid)) > 0.0,
                "inward triangle {tri:?}"
            );
        }
    }

    #[test]
    fn meshes_face_outward() {
        assert_outward(&unit_sphere(8, 12), |_| Vec3::ZERO);
        assert_outward(&unit_cube(), |_| Vec3::ZERO);
        assert_outward(&unit_cylinder(12), |p| {
            Vec3::new(0.0, 0.0, if p.z < 0.01 || p.z > 0.99 { 0.5 } else { p.z })
        });
    }
}
