//! How motor motion and torque reach the tool: velocity and force ellipsoids from J = A⁻¹B
//! (h4-model.md, Velocity model: A·Ẋ = B·θ̇).

use glam::{DVec3, DVec4};

use super::{Configuration, SingularityError};
use crate::linalg;

/// One semi-axis of an ellipsoid: its length and unit direction in Σb.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Semiaxis {
    pub length: f64,
    pub direction: DVec3,
}

/// Velocity and force transmission at one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// The tool's translational velocities for motor speeds |θ̇| ≤ 1 rad/s fill an ellipsoid
    /// {J_t·θ̇} (J_t: the first three rows of J); its semi-axes in m/s, longest first.
    pub velocity: [Semiaxis; 3],
    /// Largest plate rotation speed for |θ̇| ≤ 1 rad/s: ‖row 4 of J‖ (rad/s per rad/s).
    pub rotation_gain: f64,
    /// Forces the plate can hold for motor torques |τ| ≤ 1 N·m, from τ = Jᵀ(f, m_z): the
    /// ellipsoid {f} of the first three components of J⁻ᵀτ; semi-axes in N, longest first.
    pub force: [Semiaxis; 3],
}

impl Configuration {
    /// Velocity and force ellipsoids at this configuration.
    pub fn transmission(&self) -> Result<Transmission, SingularityError> {
        let j = self.jacobian()?;
        self.check_serial()?;
        // Rows of J_t and of F = first three rows of J⁻ᵀ = AᵀB⁻¹: F[r][i] = s_i[r] / B_ii.
        let jt = j.transpose();
        let velocity_rows = [jt.x_axis, jt.y_axis, jt.z_axis];
        let force_rows: [DVec4; 3] = std::array::from_fn(|r| {
            DVec4::from_array(std::array::from_fn(|i| self.rods[i][r] / self.b[i]))
        });
        Ok(Transmission {
            velocity: principal_axes(&velocity_rows),
            rotation_gain: jt.w_axis.length(),
            force: principal_axes(&force_rows),
        })
    }
}

/// Semi-axes of the image of the unit ball under the 3×4 map with these rows: square roots
/// of the eigenvalues of M·Mᵀ and their eigenvectors, longest first.
fn principal_axes(rows: &[DVec4; 3]) -> [Semiaxis; 3] {
    let gram: [[f64; 3]; 3] =
        std::array::from_fn(|r| std::array::from_fn(|c| rows[r].dot(rows[c])));
    let (values, vectors) = linalg::symmetric_eigen(gram);
    std::array::from_fn(|k| Semiaxis {
        length: values[2 - k].max(0.0).sqrt(),
        direction: DVec3::from_array(vectors[2 - k]),
    })
}
