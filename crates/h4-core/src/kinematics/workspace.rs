//! Reachability on a horizontal slice of the workspace, for the app to draw.

use glam::DVec3;

use super::{Robot, WorkingMode};
use crate::pose::PlatePose;

/// One grid cell of a workspace slice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WorkspaceCell {
    /// Reachable within the arm stops; the smallest serial margin and cond(A) there.
    Reachable { min_serial_margin: f64, cond_a: f64 },
    /// No solution within the stops.
    Unreachable,
}

/// Reachability of poses (x, y, z, α) on an n×n grid over [x0, x1] × [y0, y1].
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceSlice {
    pub z_m: f64,
    pub alpha_rad: f64,
    pub x_range_m: (f64, f64),
    pub y_range_m: (f64, f64),
    pub resolution: usize,
    /// Row-major, y outer, x inner.
    pub cells: Vec<WorkspaceCell>,
}

impl WorkspaceSlice {
    /// Cell at grid indices, if in range.
    pub fn cell(&self, ix: usize, iy: usize) -> Option<&WorkspaceCell> {
        if ix < self.resolution && iy < self.resolution {
            self.cells.get(iy * self.resolution + ix)
        } else {
            None
        }
    }

    /// Centre of a grid cell.
    pub fn cell_centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        let n = self.resolution.max(1) as f64;
        let fx = (ix as f64 + 0.5) / n;
        let fy = (iy as f64 + 0.5) / n;
        (
            self.x_range_m.0 + fx * (self.x_range_m.1 - self.x_range_m.0),
            self.y_range_m.0 + fy * (self.y_range_m.1 - self.y_range_m.0),
        )
    }
}

impl Robot {
    /// Samples reachability on a grid at height z and rotation α (elbow-out mode).
    pub fn workspace_slice(
        &self,
        z_m: f64,
        alpha_rad: f64,
        x_range_m: (f64, f64),
        y_range_m: (f64, f64),
        resolution: usize,
    ) -> WorkspaceSlice {
        let mut slice = WorkspaceSlice {
            z_m,
            alpha_rad,
            x_range_m,
            y_range_m,
            resolution,
            cells: Vec::with_capacity(resolution * resolution),
        };
        for iy in 0..resolution {
            for ix in 0..resolution {
                let (x, y) = slice.cell_centre(ix, iy);
                let pose = PlatePose::new(DVec3::new(x, y, z_m), alpha_rad);
                let cell = match self.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) {
                    Ok(theta) => {
                        let m = self.configuration(theta, &pose).singularity_measures();
                        WorkspaceCell::Reachable {
                            min_serial_margin: m.min_serial_margin(),
                            cond_a: m.cond_a,
                        }
                    }
                    Err(_) => WorkspaceCell::Unreachable,
                };
                slice.cells.push(cell);
            }
        }
        slice
    }
}
