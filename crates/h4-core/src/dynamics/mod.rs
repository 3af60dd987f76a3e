//! Dynamics: the paper's simplified model (eq. 4) for control and a higher-fidelity plant.

mod motion;
mod plant;
mod simplified;

pub use motion::MotionKinematics;
pub use plant::{Energy, Plant, PlantError, PlantOptions, RodMassModel};
pub use simplified::SimplifiedModel;

use glam::{DVec3, DVec4};

/// T_kᵀ·v for the 3×4 map T_k of eq. (3) (corrected: ṗ_Dk = T_k·Ẋ, no stray α̇), with
/// r_k = D_k − O_t: T_k = [[1, 0, 0, −r_y], [0, 1, 0, r_x], [0, 0, 1, 0]].
pub(crate) fn joint_map_transpose(r: DVec3, v: DVec3) -> DVec4 {
    DVec4::new(v.x, v.y, v.z, -r.y * v.x + r.x * v.y)
}

/// T_k·Ẋ: the velocity (or acceleration part) of D_k from a plate 4-vector.
pub(crate) fn joint_map(r: DVec3, x: DVec4) -> DVec3 {
    DVec3::new(x.x - r.y * x.w, x.y + r.x * x.w, x.z)
}

/// Σ_k m_k·T_kᵀT_k + diag(m_bc, m_bc, m_bc, i_bc): the plate-side mass matrix in X.
pub(crate) fn plate_mass_matrix(
    offsets: &[DVec3; 2],
    joint_masses: [f64; 2],
    plate_mass: f64,
    plate_inertia: f64,
) -> glam::DMat4 {
    let mut m = crate::linalg::diag(DVec4::new(
        plate_mass,
        plate_mass,
        plate_mass,
        plate_inertia,
    ));
    for (r, mk) in offsets.iter().zip(joint_masses) {
        let c0 = DVec4::new(1.0, 0.0, 0.0, -r.y);
        let c1 = DVec4::new(0.0, 1.0, 0.0, r.x);
        let c2 = DVec4::new(0.0, 0.0, 1.0, 0.0);
        let c3 = DVec4::new(-r.y, r.x, 0.0, r.x * r.x + r.y * r.y);
        m += glam::DMat4::from_cols(c0, c1, c2, c3) * mk;
    }
    m
}
