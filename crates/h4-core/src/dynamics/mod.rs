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

/// The plate-side mass matrix in X, P = Σ_k m_k·T_kᵀT_k + diag(m_bc, m_bc, m_bc, i_bc). T_k
/// moves D_k with the plate and turns it about z_b, so P has the mass on the diagonal of its
/// translation block, the inertia about z_b, and couplings of α̇ with ẋ and ẏ only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PlateMass {
    /// m_bc + Σ_k m_k.
    mass: f64,
    /// i_bc + Σ_k m_k(r_kx² + r_ky²).
    inertia: f64,
    /// P_xα = −Σ_k m_k r_ky and P_yα = Σ_k m_k r_kx.
    coupling: (f64, f64),
}

impl PlateMass {
    pub(crate) fn new(
        offsets: &[DVec3; 2],
        joint_masses: [f64; 2],
        plate_mass: f64,
        plate_inertia: f64,
    ) -> Self {
        let mut p = Self {
            mass: plate_mass,
            inertia: plate_inertia,
            coupling: (0.0, 0.0),
        };
        for (r, mk) in offsets.iter().zip(joint_masses) {
            p.mass += mk;
            p.inertia += mk * (r.x * r.x + r.y * r.y);
            p.coupling.0 -= mk * r.y;
            p.coupling.1 += mk * r.x;
        }
        p
    }

    /// P·x for a plate 4-vector x.
    pub(crate) fn times(&self, x: DVec4) -> DVec4 {
        let (cx, cy) = self.coupling;
        DVec4::new(
            self.mass * x.x + cx * x.w,
            self.mass * x.y + cy * x.w,
            self.mass * x.z,
            cx * x.x + cy * x.y + self.inertia * x.w,
        )
    }

    /// P as a matrix.
    pub(crate) fn matrix(&self) -> glam::DMat4 {
        glam::DMat4::from_cols(
            self.times(DVec4::X),
            self.times(DVec4::Y),
            self.times(DVec4::Z),
            self.times(DVec4::W),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P equals Σ_k m_k·T_kᵀT_k + diag(m, m, m, i) with T_k applied as the joints' velocity map.
    #[test]
    fn plate_mass_is_the_sum_over_the_joints() {
        let offsets = [DVec3::new(0.03, -0.05, 0.0), DVec3::new(-0.02, 0.04, 0.001)];
        let (masses, m, i) = ([0.3, 0.5], 0.7, 0.002);
        let p = PlateMass::new(&offsets, masses, m, i).matrix();
        for a in 0..4 {
            for b in 0..4 {
                let (ea, eb) = (DVec4::AXES[a], DVec4::AXES[b]);
                let plate = m * ea.truncate().dot(eb.truncate()) + i * ea.w * eb.w;
                let joints: f64 = offsets
                    .iter()
                    .zip(masses)
                    .map(|(r, mk)| mk * joint_map(*r, ea).dot(joint_map(*r, eb)))
                    .sum();
                let got = crate::linalg::at(&p, a, b);
                assert!((got - plate - joints).abs() < 1e-15, "P[{a}][{b}] = {got}");
            }
        }
    }
}
