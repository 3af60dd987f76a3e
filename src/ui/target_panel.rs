//! Typed target pose, its reachability, and the robot's joint angles and singularity closeness.

use glam::DVec4;
use h4_core::{PlatePose, SingularityMeasures};

use crate::command::Command;
use crate::error::{describe, TargetError};
use crate::help::Control;
use crate::settings::TARGET_BOUNDS;

/// What the panel shows about the robot now.
#[derive(Clone, Copy, Debug)]
pub struct TargetView<'a> {
    /// Why the target cannot be reached, if it cannot.
    pub target_error: Option<&'a TargetError>,
    /// The arm stop the drawn pose breaks (another working mode, drawn anyway).
    pub beyond_stops: Option<h4_core::IkError>,
    /// Motor angles of the drawn configuration.
    pub theta: Option<DVec4>,
    pub pose: Option<PlatePose>,
    pub measures: Option<SingularityMeasures>,
    /// The control the help points at, if any.
    pub highlight: Option<Control>,
    /// Kinematic mode (the robot's read-out opens by default).
    pub kinematic: bool,
    /// The Adept cycle drives the plate: the target waits until it is moved.
    pub adept: bool,
}

use super::WARNING_RED as RED;

/// Number in a widget, or a dash when not finite (nothing shows NaN); never "-0.0".
fn fmt(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "—".to_owned();
    }
    let text = format!("{v:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}

pub fn target_ui(
    ui: &mut egui::Ui,
    target: &mut PlatePose,
    view: TargetView<'_>,
    out: &mut Vec<Command>,
) {
    let mut changed = false;
    let mut settled = true;
    egui::Grid::new("target_grid")
        .num_columns(2)
        .show(ui, |ui| {
            let mut mm = [target.position.x, target.position.y, target.position.z].map(|v| v * 1e3);
            let b = &TARGET_BOUNDS;
            let ranges = [&b.x_m, &b.y_m, &b.z_m].map(|r| r.start() * 1e3..=r.end() * 1e3);
            let controls = [Control::TargetX, Control::TargetY, Control::TargetZ];
            for (((label, v), range), control) in ["x (mm)", "y (mm)", "z (mm)"]
                .into_iter()
                .zip(mm.iter_mut())
                .zip(ranges)
                .zip(controls)
            {
                let name = ui.label(label).on_hover_text(control.tooltip());
                let r = ui
                    .add(
                        egui::DragValue::new(v)
                            .update_while_editing(false)
                            .speed(1.0)
                            .custom_formatter(|v, _| fmt(v, 1))
                            .range(range),
                    )
                    .labelled_by(name.id);
                let r = super::explained(ui, r, control, view.highlight);
                changed |= r.changed();
                settled &= !r.dragged();
                ui.end_row();
            }
            let name = ui
                .label("α (°)")
                .on_hover_text(Control::TargetAlpha.tooltip());
            let mut deg = target.alpha_rad.to_degrees();
            let r = ui
                .add(
                    egui::DragValue::new(&mut deg)
                        .update_while_editing(false)
                        .speed(0.5)
                        .custom_formatter(|v, _| fmt(v, 1))
                        .range(b.alpha_rad.start().to_degrees()..=b.alpha_rad.end().to_degrees()),
                )
                .labelled_by(name.id);
            let r = super::explained(ui, r, Control::TargetAlpha, view.highlight);
            changed |= r.changed();
            settled &= !r.dragged();
            ui.end_row();
            if changed {
                target.position = glam::DVec3::new(mm[0], mm[1], mm[2]) * 1e-3;
                target.alpha_rad = deg.to_radians();
            }
        });
    if changed {
        out.push(Command::TargetChanged { settled });
    }
    match view.target_error {
        Some(reason) => {
            ui.colored_label(RED, crate::app::sentence(&describe(reason)));
        }
        None => match view.beyond_stops {
            Some(stop) => {
                ui.colored_label(
                    egui::Color32::from_rgb(230, 180, 60),
                    format!(
                        "Drawn anyway, to show the mode: {stop}. This H4's stops allow only the all-out mode."
                    ),
                );
            }
            None => {
                ui.weak("Reachable.");
            }
        },
    }
    if view.adept {
        ui.small(
            "The Adept cycle drives the plate now: moving the target switches to \"Dynamic: follow target\".",
        );
    } else {
        ui.small("Drag the green sphere in the view (height: the yellow knob; α: wheel over it).");
    }

    // Open by default where the kinematics are the lesson; in the dynamic modes the metrics
    // take the room (the state stays the user's once toggled).
    egui::CollapsingHeader::new(egui::RichText::new("Robot now").strong())
        .id_salt("robot_now")
        .default_open(view.kinematic)
        .show(ui, |ui| robot_now_ui(ui, &view));
}

/// Motor angles, plate pose and the distance from the singularities, of the pose drawn.
fn robot_now_ui(ui: &mut egui::Ui, view: &TargetView<'_>) {
    if let Some(theta) = view.theta {
        ui.label(format!(
            "θ (°): {}  {}  {}  {}",
            fmt(theta.x.to_degrees(), 1),
            fmt(theta.y.to_degrees(), 1),
            fmt(theta.z.to_degrees(), 1),
            fmt(theta.w.to_degrees(), 1)
        ));
    }
    if let Some(p) = view.pose {
        ui.label(format!(
            "plate: x {} y {} z {} mm, α {}°",
            fmt(p.position.x * 1e3, 1),
            fmt(p.position.y * 1e3, 1),
            fmt(p.position.z * 1e3, 1),
            fmt(p.alpha_rad.to_degrees(), 1)
        ));
    }
    if let Some(m) = view.measures {
        let serial = m.min_serial_margin();
        let parallel = m.parallel_margin();
        let closeness = serial.min(parallel);
        let color = super::bar_fill(closeness);
        ui.label(format!(
            "Serial margin {}   cond(A) {}",
            fmt(serial, 2),
            fmt(m.cond_a, 2)
        ))
        .on_hover_text("Serial margin: 1 = arm and rod perpendicular, 0 = aligned (workspace edge). cond(A), with A's rotation column divided by d so it has no unit, is 1.67 at home and grows without bound toward the parallel singularity near α = ±90°.");
        ui.add(
            egui::ProgressBar::new(closeness.clamp(0.0, 1.0) as f32)
                .fill(color)
                .text("distance from singularity"),
        );
    }
}
