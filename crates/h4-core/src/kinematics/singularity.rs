//! How close a configuration is to a serial or parallel singularity.

use super::Configuration;
use crate::linalg;

/// Singularity measures at one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityMeasures {
    /// |B_ii| / (L·M) per leg: the sine of the angle between rod and arm motion, 1 when
    /// perpendicular, 0 at a serial singularity (arm and rod aligned: workspace boundary).
    pub serial_margin: [f64; 4],
    /// det A (m⁴·rad units mixed; compare only along a path).
    pub det_a: f64,
    /// 2-norm condition number of A (∞ at a parallel singularity, about 24 at home).
    pub cond_a: f64,
}

impl SingularityMeasures {
    /// Smallest serial margin over the legs.
    pub fn min_serial_margin(&self) -> f64 {
        self.serial_margin.into_iter().fold(f64::INFINITY, f64::min)
    }
}

impl Configuration {
    /// |B_ii| / (|∂B_i/∂θ_i|·|s_i|) per leg.
    pub fn serial_margins(&self) -> [f64; 4] {
        std::array::from_fn(|i| {
            let s = self.elbow_tangents[i].length() * self.rods[i].length();
            if s > 0.0 {
                self.b[i].abs() / s
            } else {
                0.0
            }
        })
    }

    /// Serial margins, det A and cond(A).
    pub fn singularity_measures(&self) -> SingularityMeasures {
        SingularityMeasures {
            serial_margin: self.serial_margins(),
            det_a: self.a.determinant(),
            cond_a: linalg::condition_number(&self.a),
        }
    }
}
