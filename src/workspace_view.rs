//! The workspace slice through the target: computed a little each frame (so dragging never
//! stalls a frame), drawn as a map in the kinematics panel and as its outline in the 3D view.

use glam::DVec3;
use h4_core::{PlatePose, Robot, SlicePlane, WorkingMode, WorkspaceCell, WorkspaceSlice};
use web_time::{Duration, Instant};

/// Side of a map cell (m) and the half-width of the square the map covers (m).
const STEP_M: f64 = 0.02;
const HALF_EXTENT_M: f64 = 0.5;
/// The slice follows the target's height in steps of this (m) and its α in steps of 1°, so a
/// drag does not restart it for every pixel.
const HEIGHT_QUANTUM_M: f64 = 0.005;
/// Cells computed between two looks at the clock.
const CHUNK_CELLS: usize = 48;

/// Which slice is wanted: the target's height and α, rounded, and the working mode.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SliceKey {
    z_m: f64,
    alpha_rad: f64,
    mode: WorkingMode,
}

impl SliceKey {
    fn of(target: &PlatePose, mode: WorkingMode) -> Self {
        let quantize = |v: f64, q: f64| (v / q).round() * q;
        Self {
            z_m: quantize(target.position.z, HEIGHT_QUANTUM_M),
            alpha_rad: quantize(target.alpha_rad, 1f64.to_radians()),
            mode,
        }
    }
}

/// The slice being computed or done, and what is drawn from it.
#[derive(Debug, Default)]
pub struct WorkspaceView {
    key: Option<SliceKey>,
    slice: Option<WorkspaceSlice>,
    /// Edges between reachable and other cells (or the map's edge), at the slice's height.
    outline: Vec<(DVec3, DVec3)>,
    /// Bumped whenever the slice's cells change, so a texture of it knows to refresh.
    pub revision: u64,
    /// The α range at the target's position (rounded to 1 mm), once the slice is done.
    alpha_range: Option<(DVec3, Option<(f64, f64)>)>,
}

impl WorkspaceView {
    /// Works on the slice through `target` for at most `budget`; restarts it when the target's
    /// height, α or the working mode changed.
    pub fn update(
        &mut self,
        robot: &Robot,
        target: &PlatePose,
        mode: WorkingMode,
        budget: Duration,
    ) {
        let key = SliceKey::of(target, mode);
        if self.key != Some(key) {
            self.key = Some(key);
            self.outline.clear();
            self.slice = WorkspaceSlice::new(
                SlicePlane::Horizontal { z_m: key.z_m },
                key.alpha_rad,
                mode,
                (-HALF_EXTENT_M, HALF_EXTENT_M),
                (-HALF_EXTENT_M, HALF_EXTENT_M),
                STEP_M,
            )
            .ok();
            self.revision += 1;
        }
        let Some(slice) = self.slice.as_mut() else {
            return;
        };
        if slice.is_complete() {
            // Then, in a frame of its own, the α range at the target (a scan of up to 720 poses).
            let at = (target.position * 1e3).round() * 1e-3;
            if self.alpha_range.is_none_or(|(p, _)| p != at) {
                self.alpha_range = Some((at, robot.alpha_range(at, target.alpha_rad, mode)));
            }
            return;
        }
        let start = Instant::now();
        while !slice.fill(robot, CHUNK_CELLS) && start.elapsed() < budget {}
        self.revision += 1;
        if slice.is_complete() {
            self.outline = outline(slice);
        }
    }

    /// The α range (rad) over which the plate can be held at the target's position, if known
    /// (None inside when the target's own α cannot).
    pub fn alpha_range(&self) -> Option<Option<(f64, f64)>> {
        self.alpha_range.map(|(_, r)| r)
    }

    pub fn slice(&self) -> Option<&WorkspaceSlice> {
        self.slice.as_ref()
    }

    /// The outline of the reachable cells (empty until the slice is complete).
    pub fn outline(&self) -> &[(DVec3, DVec3)] {
        &self.outline
    }
}

/// The edges of reachable cells that border a cell that is not (or the map's edge).
fn outline(slice: &WorkspaceSlice) -> Vec<(DVec3, DVec3)> {
    let reachable = |c: isize, r: isize| {
        c >= 0
            && r >= 0
            && slice
                .cell(c as usize, r as usize)
                .is_some_and(WorkspaceCell::is_reachable)
    };
    let half = 0.5 * slice.step_m();
    let mut edges = Vec::new();
    for r in 0..slice.rows {
        for c in 0..slice.columns {
            let (ci, ri) = (c as isize, r as isize);
            if !reachable(ci, ri) {
                continue;
            }
            let centre = slice.pose_at(c, r).position;
            let corner = |dx: f64, dy: f64| centre + DVec3::new(dx * half, dy * half, 0.0);
            for (dc, dr, a, b) in [
                (1, 0, corner(1.0, -1.0), corner(1.0, 1.0)),
                (-1, 0, corner(-1.0, -1.0), corner(-1.0, 1.0)),
                (0, 1, corner(-1.0, 1.0), corner(1.0, 1.0)),
                (0, -1, corner(-1.0, -1.0), corner(1.0, -1.0)),
            ] {
                if !reachable(ci + dc, ri + dr) {
                    edges.push((a, b));
                }
            }
        }
    }
    edges
}

#[cfg(test)]
mod tests {
    use super::*;
    use h4_core::Params;

    /// With no time to spare each update computes one chunk: the slice fills over many frames,
    /// its outline appears only at the end, and moving the target vertically restarts it.
    #[test]
    fn the_slice_fills_a_chunk_at_a_time_and_restarts_on_a_new_height() {
        let robot = Robot::new(Params::default()).unwrap();
        let mut view = WorkspaceView::default();
        let mut target = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 0.0);
        view.update(&robot, &target, WorkingMode::ELBOW_OUT, Duration::ZERO);
        let cells: usize = 50 * 50;
        let progress = view.slice().unwrap().progress();
        assert!(
            (progress - CHUNK_CELLS as f64 / cells as f64).abs() < 1e-12,
            "{progress}"
        );
        assert!(view.outline().is_empty());
        let mut updates = 1;
        while !view.slice().unwrap().is_complete() {
            view.update(&robot, &target, WorkingMode::ELBOW_OUT, Duration::ZERO);
            updates += 1;
        }
        assert_eq!(updates, cells.div_ceil(CHUNK_CELLS));
        assert!(!view.outline().is_empty());
        // A move within the height quantum keeps the slice; a larger one restarts it.
        target.position.z += 0.4 * HEIGHT_QUANTUM_M;
        view.update(&robot, &target, WorkingMode::ELBOW_OUT, Duration::ZERO);
        assert!(view.slice().unwrap().is_complete());
        target.position.z += 2.0 * HEIGHT_QUANTUM_M;
        view.update(&robot, &target, WorkingMode::ELBOW_OUT, Duration::ZERO);
        assert!(!view.slice().unwrap().is_complete());
    }
}
