//! `h4 workspace`: a horizontal or vertical slice of the workspace as JSON, text or a PNG map.

use std::path::Path;

use anyhow::bail;
use h4_core::{Params, Robot, SlicePlane, WorkingMode, WorkspaceCell, WorkspaceSlice};
use serde::Serialize;

use crate::cli::WorkspaceArgs;
use crate::figures::{write_map_png, CellMap};
use crate::output::print_out;

/// Extent of every slice (m): x and y ±0.6 m, z from −1.0 to 0.
const XY_RANGE_M: (f64, f64) = (-0.6, 0.6);
const Z_RANGE_M: (f64, f64) = (-1.0, 0.0);

#[derive(Debug, Serialize)]
struct SliceAnswer {
    plane: &'static str,
    /// Height (horizontal) or depth y (vertical) of the plane (m).
    level_m: f64,
    alpha_deg: f64,
    mode: u8,
    step_m: f64,
    x_range_m: (f64, f64),
    /// y for a horizontal slice, z for a vertical one.
    v_range_m: (f64, f64),
    columns: usize,
    rows: usize,
    reachable_fraction: f64,
    cells: Vec<CellAnswer>,
}

#[derive(Debug, Serialize)]
struct CellAnswer {
    position_m: [f64; 3],
    /// `reachable`, `out_of_reach`, `near_singular`, or the broken limit: `arm_stop`,
    /// `ball_joint_tilt`, `rod_rod`, `rod_plate`.
    status: &'static str,
    serial_margin: Option<f64>,
    parallel_margin: Option<f64>,
}

pub fn workspace(params: Params, args: &WorkspaceArgs) -> anyhow::Result<()> {
    if args.mode > 15 {
        bail!("working mode must be 0..15, got {}", args.mode);
    }
    // The plane, the other axis's range, and the level's own flag and range.
    let (plane, v_range, (flag, level_m, (low, high))) = match (args.z, args.y) {
        (Some(z_m), None) => (
            SlicePlane::Horizontal { z_m },
            XY_RANGE_M,
            ("--z", z_m, Z_RANGE_M),
        ),
        (None, Some(y_m)) => (
            SlicePlane::Vertical { y_m },
            Z_RANGE_M,
            ("--y", y_m, XY_RANGE_M),
        ),
        _ => bail!("give exactly one of --z (a horizontal slice) or --y (a vertical one)"),
    };
    if !(low..=high).contains(&level_m) {
        bail!("{flag} must be in [{low}, {high}] m, the slices' extent, got {level_m:.3e}");
    }
    if !(-180.0..=180.0).contains(&args.alpha_deg) {
        bail!(
            "--alpha must be in [-180, 180]°, got {:.3e}",
            args.alpha_deg
        );
    }
    let robot = Robot::new(params)?;
    let slice = WorkspaceSlice::new(
        plane,
        args.alpha_deg.to_radians(),
        WorkingMode::from_index(args.mode),
        XY_RANGE_M,
        v_range,
        args.step,
    )?
    .filled(&robot);
    if let Some(path) = &args.png {
        write_png(&slice, path)?;
    }
    if args.json {
        return print_out(&serde_json::to_string(&answer(&slice))?);
    }
    print_out(&summary(&slice))
}

fn answer(slice: &WorkspaceSlice) -> SliceAnswer {
    let (plane, level_m) = match slice.plane {
        SlicePlane::Horizontal { z_m } => ("horizontal", z_m),
        SlicePlane::Vertical { y_m } => ("vertical", y_m),
    };
    let cells = slice
        .cells()
        .map(|(pose, cell)| {
            let (serial, parallel) = margins(cell).unzip();
            CellAnswer {
                position_m: pose.position.to_array(),
                status: cell.kind(),
                serial_margin: serial,
                parallel_margin: parallel,
            }
        })
        .collect();
    SliceAnswer {
        plane,
        level_m,
        alpha_deg: slice.alpha_rad.to_degrees(),
        mode: slice.mode.index(),
        step_m: slice.step_m(),
        x_range_m: slice.u_range_m,
        v_range_m: slice.v_range_m,
        columns: slice.columns,
        rows: slice.rows,
        reachable_fraction: slice.reachable_fraction(),
        cells,
    }
}

fn margins(cell: &WorkspaceCell) -> Option<(f64, f64)> {
    match *cell {
        WorkspaceCell::Reachable {
            min_serial_margin,
            parallel_margin,
        } => Some((min_serial_margin, parallel_margin)),
        _ => None,
    }
}

/// Counts of each kind of cell, one line each.
fn summary(slice: &WorkspaceSlice) -> String {
    let kinds = [
        "reachable",
        "out_of_reach",
        "near_singular",
        "arm_stop",
        "ball_joint_tilt",
        "rod_rod",
        "rod_plate",
    ];
    let total = slice.columns * slice.rows;
    let mut text = format!(
        "{}×{} cells of {:.3} m; reachable {:.1} %",
        slice.columns,
        slice.rows,
        slice.step_m(),
        100.0 * slice.reachable_fraction()
    );
    for kind in kinds {
        let n = slice.cells().filter(|(_, c)| c.kind() == kind).count();
        text.push_str(&format!("\n{kind}: {n} of {total}"));
    }
    text
}

fn write_png(slice: &WorkspaceSlice, path: &Path) -> anyhow::Result<()> {
    let values: Vec<Option<f64>> = slice
        .cells()
        .map(|(_, c)| margins(c).map(|(s, p)| s.min(p)))
        .collect();
    let title = match slice.plane {
        SlicePlane::Horizontal { z_m } => format!(
            "Workspace at z = {z_m:.3} m, α = {:.0}°",
            slice.alpha_rad.to_degrees()
        ),
        SlicePlane::Vertical { y_m } => format!(
            "Workspace at y = {y_m:.3} m, α = {:.0}°",
            slice.alpha_rad.to_degrees()
        ),
    };
    let y_label = match slice.plane {
        SlicePlane::Horizontal { .. } => "y [m]",
        SlicePlane::Vertical { .. } => "z [m]",
    };
    let map = CellMap {
        title: &title,
        x_label: "x [m]",
        y_label,
        x_range: slice.u_range_m,
        y_range: slice.v_range_m,
        columns: slice.columns,
        rows: slice.rows,
        values: &values,
        value_label: "margin",
    };
    Ok(write_map_png(&map, path, 900, 760)?)
}
