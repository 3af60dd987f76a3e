//! Workspace slices: which plate positions the robot can hold, on a horizontal (x–y at a
//! height z) or vertical (x–z at a depth y) grid at a fixed rotation α, and the range of α at
//! one position. A position counts as reachable when the pose can be a target (eq. 2 has a
//! solution in the working mode inside the arm stops, the configuration keeps clear of both
//! singularities, and no physical limit is broken: [`Robot::trackable_configuration`]).
//!
//! The grid is filled incrementally ([`WorkspaceSlice::fill`]), so a caller with a frame
//! budget can spread the work over several frames.

use glam::DVec3;

use super::{LimitViolation, Robot, SingularityError, WorkingMode};
use crate::pose::PlatePose;
use crate::trajectory::ReferenceError;

/// Most grid cells a slice may have (so no input sizes an allocation beyond this).
pub const MAX_SLICE_CELLS: usize = 250_000;

/// The plane of a slice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SlicePlane {
    /// x–y at height z (m).
    Horizontal { z_m: f64 },
    /// x–z at depth y (m).
    Vertical { y_m: f64 },
}

/// One grid cell of a workspace slice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WorkspaceCell {
    /// Not computed yet.
    Pending,
    /// Reachable. Transmission there: the smallest serial margin and the parallel margin
    /// 1/cond(A) (both 0..1, 1 best).
    Reachable {
        min_serial_margin: f64,
        parallel_margin: f64,
    },
    /// Eq. (2) has no solution inside the arm stops.
    OutOfReach,
    /// Too close to a serial or parallel singularity to be a target.
    NearSingular(SingularityError),
    /// Reachable by eq. (2) but a physical limit is broken.
    Blocked(LimitViolation),
}

impl WorkspaceCell {
    pub fn is_reachable(&self) -> bool {
        matches!(self, Self::Reachable { .. })
    }

    /// Short name for tables and JSON: `reachable`, `out_of_reach`, `near_singular`, or the
    /// broken limit's kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Pending => "pending",
            Self::Reachable { .. } => "reachable",
            Self::OutOfReach => "out_of_reach",
            Self::NearSingular(_) => "near_singular",
            Self::Blocked(limit) => limit.kind(),
        }
    }
}

/// Why a slice cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum WorkspaceError {
    #[error("the slice's plane, ranges and α must be finite numbers")]
    NotFinite,
    #[error("the grid step must be positive and the ranges not empty")]
    EmptyGrid,
    #[error("a grid of {cells:.0} cells is too fine (at most {max}); use a larger step")]
    TooFine { cells: f64, max: usize },
    #[error(
        "a grid step of {step_m:.3e} m is longer than the slice ({span_m} m); use at most that"
    )]
    TooCoarse { step_m: f64, span_m: f64 },
}

/// A workspace slice: a grid of cells over two ranges of the slice's plane, at rotation α.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceSlice {
    pub plane: SlicePlane,
    pub alpha_rad: f64,
    pub mode: WorkingMode,
    /// The grid's first axis: always x (m), cell centres from `u_range_m.0`.
    pub u_range_m: (f64, f64),
    /// The second axis: y for a horizontal slice, z for a vertical one (m).
    pub v_range_m: (f64, f64),
    pub columns: usize,
    pub rows: usize,
    /// Row-major, v outer, u inner.
    cells: Vec<WorkspaceCell>,
    /// Cells computed so far (in row-major order).
    filled: usize,
}

impl WorkspaceSlice {
    /// An empty slice with cells of size `step_m` covering the two ranges.
    pub fn new(
        plane: SlicePlane,
        alpha_rad: f64,
        mode: WorkingMode,
        u_range_m: (f64, f64),
        v_range_m: (f64, f64),
        step_m: f64,
    ) -> Result<Self, WorkspaceError> {
        let level = match plane {
            SlicePlane::Horizontal { z_m } => z_m,
            SlicePlane::Vertical { y_m } => y_m,
        };
        let numbers = [
            level,
            alpha_rad,
            u_range_m.0,
            u_range_m.1,
            v_range_m.0,
            v_range_m.1,
            step_m,
        ];
        if !numbers.iter().all(|v| v.is_finite()) {
            return Err(WorkspaceError::NotFinite);
        }
        let (du, dv) = (u_range_m.1 - u_range_m.0, v_range_m.1 - v_range_m.0);
        if step_m <= 0.0 || du <= 0.0 || dv <= 0.0 {
            return Err(WorkspaceError::EmptyGrid);
        }
        let span_m = du.min(dv);
        if step_m > span_m {
            return Err(WorkspaceError::TooCoarse { step_m, span_m });
        }
        let (columns, rows) = ((du / step_m).ceil(), (dv / step_m).ceil());
        let cells = columns * rows;
        if cells > MAX_SLICE_CELLS as f64 {
            return Err(WorkspaceError::TooFine {
                cells,
                max: MAX_SLICE_CELLS,
            });
        }
        let (columns, rows) = (columns as usize, rows as usize);
        Ok(Self {
            plane,
            alpha_rad,
            mode,
            u_range_m: (u_range_m.0, u_range_m.0 + columns as f64 * step_m),
            v_range_m: (v_range_m.0, v_range_m.0 + rows as f64 * step_m),
            columns,
            rows,
            cells: vec![WorkspaceCell::Pending; columns * rows],
            filled: 0,
        })
    }

    /// Computes up to `budget` more cells; true when the slice is complete.
    pub fn fill(&mut self, robot: &Robot, budget: usize) -> bool {
        let end = (self.filled + budget).min(self.cells.len());
        for index in self.filled..end {
            let pose = self.pose_at(index % self.columns, index / self.columns);
            self.cells[index] = classify(robot, &pose, self.mode);
        }
        self.filled = end;
        self.is_complete()
    }

    /// Fills every cell at once.
    pub fn filled(mut self, robot: &Robot) -> Self {
        self.fill(robot, usize::MAX);
        self
    }

    pub fn is_complete(&self) -> bool {
        self.filled == self.cells.len()
    }

    /// Fraction of the cells computed (0..1).
    pub fn progress(&self) -> f64 {
        self.filled as f64 / self.cells.len().max(1) as f64
    }

    /// Cell at grid indices (column along u, row along v), if in range.
    pub fn cell(&self, column: usize, row: usize) -> Option<&WorkspaceCell> {
        (column < self.columns && row < self.rows).then(|| &self.cells[row * self.columns + column])
    }

    /// Cells in row-major order with their centres' pose.
    pub fn cells(&self) -> impl Iterator<Item = (PlatePose, &WorkspaceCell)> + '_ {
        self.cells
            .iter()
            .enumerate()
            .map(|(i, c)| (self.pose_at(i % self.columns, i / self.columns), c))
    }

    /// Side of a cell (m).
    pub fn step_m(&self) -> f64 {
        (self.u_range_m.1 - self.u_range_m.0) / self.columns as f64
    }

    /// Fraction of the computed cells that are reachable.
    pub fn reachable_fraction(&self) -> f64 {
        let reachable = self.cells[..self.filled]
            .iter()
            .filter(|c| c.is_reachable())
            .count();
        reachable as f64 / self.filled.max(1) as f64
    }

    /// The pose at a cell's centre.
    pub fn pose_at(&self, column: usize, row: usize) -> PlatePose {
        let step = self.step_m();
        let u = self.u_range_m.0 + (column as f64 + 0.5) * step;
        let v = self.v_range_m.0 + (row as f64 + 0.5) * step;
        let position = match self.plane {
            SlicePlane::Horizontal { z_m } => DVec3::new(u, v, z_m),
            SlicePlane::Vertical { y_m } => DVec3::new(u, y_m, v),
        };
        PlatePose::new(position, self.alpha_rad)
    }
}

fn classify(robot: &Robot, pose: &PlatePose, mode: WorkingMode) -> WorkspaceCell {
    match robot.trackable_configuration(pose, mode) {
        Ok(configuration) => {
            let m = configuration.singularity_measures();
            WorkspaceCell::Reachable {
                min_serial_margin: m.min_serial_margin(),
                parallel_margin: m.parallel_margin(),
            }
        }
        Err(ReferenceError::Ik(_)) => WorkspaceCell::OutOfReach,
        Err(ReferenceError::Singular(e)) => WorkspaceCell::NearSingular(e),
        Err(ReferenceError::Limit(limit)) => WorkspaceCell::Blocked(limit),
    }
}

/// Resolution of the scan for [`Robot::alpha_range`] (rad); the ends are then bisected.
const ALPHA_SCAN_STEP_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

impl Robot {
    /// The interval of plate rotations α, containing `alpha_rad`, over which the plate can be
    /// held at `position` (every α in it passes [`Robot::trackable_configuration`] at the scan's
    /// 0.5° resolution; the ends are found to 1e-4 rad). None when `alpha_rad` itself cannot.
    pub fn alpha_range(
        &self,
        position: DVec3,
        alpha_rad: f64,
        mode: WorkingMode,
    ) -> Option<(f64, f64)> {
        let ok = |a: f64| {
            self.trackable_configuration(&PlatePose::new(position, a), mode)
                .is_ok()
        };
        if !position.is_finite() || !alpha_rad.is_finite() || !ok(alpha_rad) {
            return None;
        }
        let end = |direction: f64| {
            let limit = alpha_rad + direction * std::f64::consts::PI;
            let mut inside = alpha_rad;
            loop {
                let next = inside + direction * ALPHA_SCAN_STEP_RAD;
                if (next - limit) * direction >= 0.0 {
                    return limit;
                }
                if !ok(next) {
                    return bisect(inside, next, ok);
                }
                inside = next;
            }
        };
        Some((end(-1.0), end(1.0)))
    }
}

/// The boundary between `inside` (passes) and `outside` (fails), to 1e-4 rad.
fn bisect(mut inside: f64, mut outside: f64, ok: impl Fn(f64) -> bool) -> f64 {
    while (outside - inside).abs() > 1e-4 {
        let mid = 0.5 * (inside + outside);
        if ok(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}
