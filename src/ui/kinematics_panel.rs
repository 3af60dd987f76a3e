//! The kinematics panel: working mode per leg, singularities, the velocity model A·Ẋ = B·θ̇
//! with J = A⁻¹B, the velocity and force ellipsoids, and the workspace map. (On screen the
//! notation keeps to the glyphs of egui's default font: dX/dt for Ẋ, A^-1 for A⁻¹.)

use egui::{Color32, RichText};
use glam::DMat4;
use h4_core::{
    AssemblyError, AssemblyModes, AssemblySide, Branch, Configuration, PlatePose, WorkingMode,
    WorkspaceCell,
};

use crate::command::Command;
use crate::help::Control;
use crate::robot_scene::margin_colour;
use crate::settings::Settings;
use crate::workspace_view::WorkspaceView;

/// What the panel shows.
#[derive(Debug)]
pub struct KinematicsView<'a> {
    /// The configuration drawn now.
    pub configuration: Option<&'a Configuration>,
    /// Every plate pose that closes the drawn motor angles, when asked for.
    pub assembly: Option<&'a Result<AssemblyModes, AssemblyError>>,
    /// Which of them is drawn solid.
    pub assembly_pick: usize,
    pub workspace: &'a WorkspaceView,
    pub target: PlatePose,
}

/// The workspace map's texture and the workspace revision it shows.
#[derive(Default)]
pub struct MapTexture(Option<(u64, egui::TextureHandle)>);

impl core::fmt::Debug for MapTexture {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_tuple("MapTexture")
            .field(&self.0.as_ref().map(|(revision, _)| revision))
            .finish()
    }
}

/// Map cells where a physical limit is broken.
const LIMIT_COLOUR: Color32 = Color32::from_rgb(150, 80, 200);

/// Below this margin a singularity is "near" (warning colour and text).
const NEAR: f64 = 0.15;

/// Screen rectangles of the panel's widgets the browser test clicks.
#[derive(Clone, Copy, Debug, Default)]
pub struct KinematicsRects {
    pub leg3_mode: Option<egui::Rect>,
    pub workspace_toggle: Option<egui::Rect>,
}

pub fn kinematics_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    view: &KinematicsView<'_>,
    map: &mut MapTexture,
    out: &mut Vec<Command>,
) -> KinematicsRects {
    let mut rects = KinematicsRects {
        leg3_mode: Some(working_mode_ui(ui, settings.working_mode, out)),
        workspace_toggle: None,
    };
    ui.separator();
    if let Some(cfg) = view.configuration {
        singularities_ui(ui, cfg);
        ui.separator();
        let jacobian = egui::CollapsingHeader::new("Velocity model: A, B and J")
            .open(Some(settings.views.jacobian))
            .show(ui, |ui| jacobian_ui(ui, cfg));
        if jacobian
            .header_response
            .on_hover_text(Control::ShowJacobian.tooltip())
            .clicked()
        {
            settings.views.jacobian = !settings.views.jacobian;
        }
        ui.separator();
        assembly_ui(ui, view, &mut settings.views.assembly_modes, out);
        ui.separator();
        transmission_ui(ui, cfg, &mut settings.views.ellipsoids);
        ui.separator();
    }
    let shown = &mut settings.views.workspace;
    let target = &mut settings.target;
    rects.workspace_toggle = Some(workspace_ui(ui, view, (shown, target), map, out));
    rects
}

/// Returns the rectangle of leg 3's button.
fn working_mode_ui(ui: &mut egui::Ui, mode: WorkingMode, out: &mut Vec<Command>) -> egui::Rect {
    let mut leg3 = egui::Rect::NOTHING;
    ui.heading("Working mode");
    ui.label(format!(
        "Mode {} of 16: each leg's elbow out or in (the two roots of eq. 2).",
        mode.index()
    ));
    ui.horizontal_wrapped(|ui| {
        for leg in 0..4 {
            let inward = mode.0[leg] == Branch::ElbowIn;
            let text = format!("Leg {}: {}", leg + 1, if inward { "in" } else { "out" });
            let response = ui
                .selectable_label(inward, text)
                .on_hover_text(Control::LegWorkingMode.tooltip());
            if leg == 2 {
                leg3 = response.rect;
            }
            if response.clicked() {
                let mut next = mode;
                next.0[leg] = if inward {
                    Branch::ElbowOut
                } else {
                    Branch::ElbowIn
                };
                out.push(Command::SetWorkingMode(next));
            }
        }
    });
    ui.horizontal(|ui| {
        for (label, mode_all, control) in [
            ("All out", WorkingMode::ELBOW_OUT, Control::AllOut),
            ("All in", WorkingMode([Branch::ElbowIn; 4]), Control::AllIn),
        ] {
            let tip = control.tooltip();
            if ui.button(label).on_hover_text(tip).clicked() && mode != mode_all {
                out.push(Command::SetWorkingMode(mode_all));
            }
        }
    });
    leg3
}

fn singularities_ui(ui: &mut egui::Ui, cfg: &Configuration) {
    ui.heading("Singularities");
    let m = cfg.singularity_measures();
    ui.label("Serial margin per leg: |sin| of the angle between arm motion and rod (1 best, 0 at the workspace edge)")
        .on_hover_text("B_ii / (|∂B_i/∂θ_i|·|s_i|), from B = diag(s_i·∂B_i/∂θ_i)");
    for (leg, margin) in m.serial_margin.iter().enumerate() {
        ui.add(
            egui::ProgressBar::new(margin.clamp(0.0, 1.0) as f32)
                .fill(super::bar_fill(*margin))
                .text(format!("leg {}: {:.2}", leg + 1, margin)),
        );
    }
    let parallel = m.parallel_margin();
    ui.add(
        egui::ProgressBar::new(parallel.clamp(0.0, 1.0) as f32)
            .fill(super::bar_fill(parallel))
            .text(format!("parallel: 1/cond(A) = {:.2}", parallel)),
    )
    .on_hover_text("cond(A) with the rotation column divided by d, so it has no unit: 1.67 at home, ∞ where det A = 0");
    if let Some(leg) = (0..4).find(|&i| m.serial_margin[i] < NEAR) {
        warn(ui, &format!("Leg {} is near a serial singularity: its rod is almost in line with the arm's motion. The plate is at the edge of the workspace; that motor barely moves the plate.", leg + 1));
    }
    if parallel < NEAR {
        warn(ui, "Near the parallel singularity (det A near 0; with every leg elbow out it lies at α ≈ ±90°): the plate could move with the motors locked, and the torques to hold it grow without bound.");
    }
    if m.near_plate_roll {
        ui.label(RichText::new("On y = 0 with α = 0 a real plate could also roll about the D1–D2 line: a constraint singularity of the full plate that this model (translating lateral bars) cannot show.").small().weak());
    }
}

fn warn(ui: &mut egui::Ui, text: &str) {
    ui.label(RichText::new(text).color(Color32::from_rgb(240, 170, 70)));
}

/// A 4×4 matrix as a grid of numbers, three significant digits.
fn matrix_ui(ui: &mut egui::Ui, id: &str, m: &DMat4) {
    egui::Grid::new(id).striped(true).show(ui, |ui| {
        for r in 0..4 {
            for c in 0..4 {
                ui.monospace(format!("{:>8.3}", m.col(c)[r]));
            }
            ui.end_row();
        }
    });
}

fn jacobian_ui(ui: &mut egui::Ui, cfg: &Configuration) {
    ui.label("A·dX/dt = B·dθ/dt, so dX/dt = J·dθ/dt with J = A^-1·B; X = (x, y, z, α), θ the motor angles.");
    ui.label(RichText::new("A: row i = [s_i, s_i·(z × r_k)] (m; last column m²)").small());
    matrix_ui(ui, "matrix_a", &cfg.a);
    ui.label(
        RichText::new(format!(
            "B = diag({:.3}, {:.3}, {:.3}, {:.3}) m², B_ii = s_i·∂B_i/∂θ_i",
            cfg.b.x, cfg.b.y, cfg.b.z, cfg.b.w
        ))
        .small(),
    );
    match cfg.jacobian() {
        Ok(j) => {
            ui.label(RichText::new("J = A^-1·B (rows x, y, z in m/rad; α in rad/rad)").small());
            matrix_ui(ui, "matrix_j", &j);
        }
        Err(e) => warn(ui, &format!("J does not exist here: {e}.")),
    }
    let m = cfg.singularity_measures();
    ui.label(format!(
        "det A = {:.3e} m⁵   cond(A) = {:.2}",
        m.det_a, m.cond_a
    ));
}

fn assembly_ui(
    ui: &mut egui::Ui,
    view: &KinematicsView<'_>,
    show: &mut bool,
    out: &mut Vec<Command>,
) {
    ui.checkbox(show, "Show every assembly mode (forward kinematics)")
        .on_hover_text(Control::ShowAssemblyModes.tooltip());
    if !*show {
        return;
    }
    match view.assembly {
        Some(Ok(modes)) => {
            ui.label(format!(
                "{} plate poses close these motor angles (sorted by height):",
                modes.len()
            ));
            for (i, m) in modes.iter().enumerate() {
                let p = m.pose.position;
                let what = match m.side {
                    AssemblySide::Home => "the robot's: reached from home",
                    AssemblySide::AcrossParallelSingularity => "across the parallel singularity",
                    AssemblySide::OtherAssemblyMode => "another assembly mode",
                };
                let text = format!(
                    "{}: z {:.0} mm, α {:.0}° — {what}",
                    i + 1,
                    p.z * 1e3,
                    m.pose.alpha_rad.to_degrees()
                );
                if ui
                    .selectable_label(i == view.assembly_pick, text)
                    .on_hover_text(Control::AssemblyModePick.tooltip())
                    .clicked()
                {
                    out.push(Command::PickAssemblyMode(i));
                }
            }
            ui.label(RichText::new("Only the one reached from home is where the real robot is; getting to another needs passing a singularity or taking the robot apart.").small().weak());
        }
        Some(Err(e)) => warn(ui, &format!("No closure found: {e}.")),
        None => {}
    }
}

fn transmission_ui(ui: &mut egui::Ui, cfg: &Configuration, show: &mut bool) {
    ui.checkbox(show, "Show velocity and force ellipsoids at the tool")
        .on_hover_text(Control::ShowEllipsoids.tooltip());
    let Ok(t) = cfg.transmission() else {
        warn(ui, "No ellipsoids at a singularity.");
        return;
    };
    let axes = |a: [h4_core::Semiaxis; 3]| {
        format!("{:.3}, {:.3}, {:.3}", a[0].length, a[1].length, a[2].length)
    };
    ui.label(
        RichText::new(format!(
            "Velocity (blue) semi-axes: {} m/s per rad/s",
            axes(t.velocity)
        ))
        .small()
        .color(super::VELOCITY_ELLIPSOID),
    );
    ui.label(
        RichText::new(format!(
            "Rotation: up to {:.2} rad/s per rad/s",
            t.rotation_gain
        ))
        .small(),
    );
    ui.label(
        RichText::new(format!(
            "Force (orange) semi-axes: {} N per N·m",
            axes(t.force)
        ))
        .small()
        .color(super::FORCE_ELLIPSOID),
    );
}

fn workspace_ui(
    ui: &mut egui::Ui,
    view: &KinematicsView<'_>,
    (show, target): (&mut bool, &mut PlatePose),
    map: &mut MapTexture,
    out: &mut Vec<Command>,
) -> egui::Rect {
    let toggle = ui
        .checkbox(show, "Show the workspace slice through the target")
        .on_hover_text(Control::ShowWorkspace.tooltip())
        .rect;
    if *show {
        if let Some(slice) = view.workspace.slice() {
            let picked = workspace_map_ui(ui, view, slice, map);
            move_target_on_map(&picked, slice, target, out);
        }
    }
    toggle
}

/// Room beside and below the map for its axes' numbers (points).
const MAP_AXIS_PT: f32 = 40.0;

/// The map with its axes, the target on it and its caption; returns the map's response (a
/// click or drag on it moves the target, [`move_target_on_map`]).
fn workspace_map_ui(
    ui: &mut egui::Ui,
    view: &KinematicsView<'_>,
    slice: &h4_core::WorkspaceSlice,
    map: &mut MapTexture,
) -> egui::Response {
    let size = (ui.available_width() - MAP_AXIS_PT).clamp(80.0, 240.0);
    let texture = map_texture(ui.ctx(), view.workspace.revision, slice, map);
    let (rect, picked) =
        ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::click_and_drag());
    let picked = if moves_target(slice) {
        let picked = picked
            .on_hover_text("Click or drag on the map to put the target there (its z and α stay)");
        picked.widget_info(|| {
            egui::WidgetInfo::labeled(
                egui::Role::Image,
                true,
                "Workspace map: click to move the target",
            )
        });
        picked
    } else {
        picked
    };
    let uv = egui::Rect::from_min_max(egui::pos2(0.0, 1.0), egui::pos2(1.0, 0.0));
    ui.painter().image(texture.id(), rect, uv, Color32::WHITE);
    map_axes(ui, rect, slice);
    // The target on the map.
    let t = view.target.position;
    let at = map_frame(rect, slice).transform_pos(egui::pos2(t.x as f32, t.y as f32));
    if rect.contains(at) {
        ui.painter()
            .circle_stroke(at, 5.0, egui::Stroke::new(2.0, Color32::WHITE));
    }
    let status = if slice.is_complete() {
        format!(
            "{:.0} % of this ±{:.1} m square is reachable",
            100.0 * slice.reachable_fraction(),
            slice.u_range_m.1
        )
    } else {
        format!("computing… {:.0} %", 100.0 * slice.progress())
    };
    ui.label(RichText::new(format!(
        "z = {:.0} mm, α = {:.0}°: {status}. Green: far from singularities; amber, red: near one; grey: out of reach; purple: a physical limit (ball joints, rods).",
        slice_z_mm(slice),
        slice.alpha_rad.to_degrees()
    )).small());
    match view.workspace.alpha_range() {
        Some(Some((lo, hi))) => {
            ui.label(format!(
                "At the target's x, y, z the plate can turn from α = {:.1}° to {:.1}°.",
                lo.to_degrees(),
                hi.to_degrees()
            ));
        }
        Some(None) => {
            ui.label("The plate cannot be held at the target's position with this α.");
        }
        None => {}
    }
    picked
}

/// Only a horizontal slice's x and y are the target's to set.
fn moves_target(slice: &h4_core::WorkspaceSlice) -> bool {
    matches!(slice.plane, h4_core::SlicePlane::Horizontal { .. })
}

/// Metres on the slice (x, and y or z) to points on its map (x right, the other axis up); its
/// inverse takes a point back.
fn map_frame(rect: egui::Rect, slice: &h4_core::WorkspaceSlice) -> egui::emath::RectTransform {
    let (u0, u1) = slice.u_range_m;
    let (v0, v1) = slice.v_range_m;
    let metres = egui::Rect::from_x_y_ranges(u0 as f32..=u1 as f32, v1 as f32..=v0 as f32);
    egui::emath::RectTransform::from_to(metres, rect)
}

/// A click or drag on a horizontal slice's map moves the target's x and y there.
fn move_target_on_map(
    picked: &egui::Response,
    slice: &h4_core::WorkspaceSlice,
    target: &mut PlatePose,
    out: &mut Vec<Command>,
) {
    let moved = picked.clicked() || picked.dragged() || picked.drag_stopped();
    let Some(at) = picked
        .interact_pointer_pos()
        .filter(|_| moved && moves_target(slice))
    else {
        return;
    };
    let on_slice = map_frame(picked.rect, slice)
        .inverse()
        .transform_pos(picked.rect.clamp(at));
    let mut moved_to = *target;
    moved_to.position.x = f64::from(on_slice.x);
    moved_to.position.y = f64::from(on_slice.y);
    *target = crate::settings::TARGET_BOUNDS.clamp(moved_to, *target);
    // Settled on a click and when a drag ends.
    out.push(Command::TargetChanged {
        settled: !picked.dragged(),
    });
}

/// The map's x and y (mm) at its ends, below and beside it.
fn map_axes(ui: &mut egui::Ui, rect: egui::Rect, slice: &h4_core::WorkspaceSlice) {
    let font = egui::FontId::proportional(11.0);
    let colour = ui.visuals().weak_text_color();
    let mm = |m: f64| format!("{:.0}", m * 1e3);
    let (u0, u1) = slice.u_range_m;
    let (v0, v1) = slice.v_range_m;
    let v_name = match slice.plane {
        h4_core::SlicePlane::Horizontal { .. } => "y",
        h4_core::SlicePlane::Vertical { .. } => "z",
    };
    let beside = rect.right() + 4.0;
    for (at, align, text) in [
        (rect.left_bottom(), egui::Align2::LEFT_TOP, mm(u0)),
        (rect.right_bottom(), egui::Align2::RIGHT_TOP, mm(u1)),
        (
            rect.center_bottom(),
            egui::Align2::CENTER_TOP,
            "x (mm)".to_owned(),
        ),
        (
            egui::pos2(beside, rect.top()),
            egui::Align2::LEFT_TOP,
            mm(v1),
        ),
        (
            egui::pos2(beside, rect.bottom()),
            egui::Align2::LEFT_BOTTOM,
            mm(v0),
        ),
        (
            egui::pos2(beside, rect.center().y),
            egui::Align2::LEFT_CENTER,
            format!("{v_name} (mm)"),
        ),
    ] {
        ui.painter().text(at, align, text, font.clone(), colour);
    }
    // The numbers below the map take a line of the layout.
    ui.add_space(font.size + 2.0);
}

fn slice_z_mm(slice: &h4_core::WorkspaceSlice) -> f64 {
    match slice.plane {
        h4_core::SlicePlane::Horizontal { z_m } => z_m * 1e3,
        h4_core::SlicePlane::Vertical { y_m } => y_m * 1e3,
    }
}

/// The slice as a texture, rebuilt only when the slice changed.
fn map_texture(
    ctx: &egui::Context,
    revision: u64,
    slice: &h4_core::WorkspaceSlice,
    map: &mut MapTexture,
) -> egui::TextureHandle {
    if let Some((rev, texture)) = map.0.as_ref() {
        if *rev == revision {
            return texture.clone();
        }
    }
    let pixels: Vec<Color32> = (0..slice.rows)
        .flat_map(|r| (0..slice.columns).map(move |c| (c, r)))
        .map(|(c, r)| cell_colour(slice.cell(c, r)))
        .collect();
    let image = egui::ColorImage::new([slice.columns, slice.rows], pixels);
    let texture = match map.0.take() {
        Some((_, mut texture)) => {
            texture.set(image, egui::TextureOptions::NEAREST);
            texture
        }
        None => ctx.load_texture("workspace_map", image, egui::TextureOptions::NEAREST),
    };
    map.0 = Some((revision, texture.clone()));
    texture
}

fn cell_colour(cell: Option<&WorkspaceCell>) -> Color32 {
    match cell {
        Some(WorkspaceCell::Reachable {
            min_serial_margin,
            parallel_margin,
        }) => margin_colour(min_serial_margin.min(*parallel_margin)),
        Some(WorkspaceCell::Blocked(_)) => LIMIT_COLOUR,
        Some(WorkspaceCell::NearSingular(_)) => Color32::from_rgb(150, 40, 40),
        Some(WorkspaceCell::Pending) => Color32::from_gray(30),
        _ => Color32::from_gray(70),
    }
}
