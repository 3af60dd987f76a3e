//! What the 3D view draws (robot, ghosts, overlays, paths, target) and how drags on it move
//! the target.

use super::*;

/// Room the axis gizmo takes in the view's bottom-left corner (points).
const GIZMO_SIDE_PT: f32 = 76.0;

/// The base frame's x, y, z as seen from the camera, in the view's bottom-left corner, where no
/// camera pushes them out of sight: each arrow the screen image of a short step along its axis
/// at the focus, so one pointing at the camera is short.
fn axis_gizmo(painter: &egui::Painter, camera: &crate::view3d::OrbitCamera, rect: egui::Rect) {
    // An arrow and its letter (9 pt beyond, 15 pt type) stay inside the corner's square.
    const ARROW_PT: f32 = 21.0;
    let origin = rect.left_bottom() + egui::vec2(0.5 * GIZMO_SIDE_PT, -0.5 * GIZMO_SIDE_PT);
    let Some(at) = camera.project(rect, camera.focus) else {
        return;
    };
    let steps = robot_scene::axes().map(|(axis, letter, colour)| {
        let tip = camera.project(rect, camera.focus + 0.05 * axis);
        (tip.map_or(egui::Vec2::ZERO, |t| t - at), letter, colour)
    });
    let longest = steps.iter().map(|(d, _, _)| d.length()).fold(0.0, f32::max);
    if longest <= 0.0 || !longest.is_finite() {
        return;
    }
    for (d, letter, colour) in steps {
        let tip = origin + d * (ARROW_PT / longest);
        painter.arrow(origin, tip - origin, egui::Stroke::new(2.0, colour));
        let label = tip + d.normalized() * 9.0;
        painter.text(
            label,
            egui::Align2::CENTER_CENTER,
            letter,
            egui::FontId::proportional(15.0),
            colour,
        );
    }
}

impl H4App {
    /// Words over the 3D view: leg numbers by the motors, the axes, the grid's spacing.
    pub(super) fn label_view(&self, ui: &egui::Ui, response: &ViewResponse) {
        let painter = ui.painter_at(response.rect);
        let camera = &self.settings.camera;
        let text = |at: glam::Vec3, words: &str, size: f32, colour: egui::Color32| {
            if let Some(p) = camera.project(response.rect, at) {
                painter.text(
                    p,
                    egui::Align2::CENTER_CENTER,
                    words,
                    egui::FontId::proportional(size),
                    colour,
                );
            }
        };
        let white = egui::Color32::from_rgb(235, 235, 240);
        if let Some(robot) = self.robot.as_ref() {
            for (i, leg) in robot.legs().iter().enumerate() {
                let at = leg.motor_in_base * 1.35 + glam::DVec3::new(0.0, 0.0, 0.06);
                text(at.as_vec3(), &format!("{}", i + 1), 18.0, white);
            }
        }
        axis_gizmo(&painter, camera, response.rect);
        // In the view's corner, where no camera pushes it out of sight and the ghost's caption
        // (bottom left) does not cover it.
        let grid = format!("grid {:.0} mm", f64::from(robot_scene::GRID_STEP_M) * 1e3);
        painter.text(
            response.rect.right_bottom() + egui::vec2(-8.0, -8.0),
            egui::Align2::RIGHT_BOTTOM,
            grid,
            egui::FontId::proportional(13.0),
            egui::Color32::from_gray(170),
        );
        if let Some(drawn) = self.ghost() {
            let k = self.settings.path_error_scale;
            let words = if drawn.magnification_refused {
                format!(
                    "Yellow ghost: desired. Error ×{k} would leave the workspace: robot as it is"
                )
            } else {
                format!("Yellow ghost: desired. Robot: error ×{k}")
            };
            painter.text(
                response.rect.left_bottom() + egui::vec2(GIZMO_SIDE_PT + 8.0, -8.0),
                egui::Align2::LEFT_BOTTOM,
                words,
                egui::FontId::proportional(14.0),
                ui::DESIRED_PATH,
            );
        }
    }

    pub(super) fn build_scene(&self) -> (Scene, Vec<Handle>) {
        let mut scene = Scene::default();
        robot_scene::add_floor(&mut scene);
        if let (Some(robot), Some((theta, pose))) = (self.robot.as_ref(), self.displayed()) {
            let pose = self
                .add_assembly_ghosts(&mut scene, robot, theta)
                .unwrap_or(pose);
            let (theta, pose) = self
                .add_desired_ghost(&mut scene, robot)
                .unwrap_or((theta, pose));
            let rod_spacing_m = robot.params().geometry.rod_spacing_m;
            let kinematic = self.settings.mode == Mode::Kinematic;
            let configuration = robot.configuration(theta, &pose);
            let tint = kinematic
                .then(|| robot_scene::SingularityTint::of(&configuration.singularity_measures()));
            robot_scene::add_robot(
                &mut scene,
                &robot.points(theta, &pose),
                rod_spacing_m,
                tint.as_ref(),
            );
            if kinematic {
                self.add_kinematics_overlays(&mut scene, &configuration);
            }
        }
        let mut handles = Vec::new();
        if let Some(sim) = self.runner.sim() {
            if let PlateTrajectory::Adept(cycle) = sim.trajectory() {
                let tc = cycle.cycle_time_s();
                let path = (0..=200).map(|k| cycle.sample(tc * f64::from(k) / 200.0).pose.position);
                robot_scene::add_path(&mut scene, path, egui::Color32::from_rgb(230, 200, 70));
            }
            robot_scene::add_path(
                &mut scene,
                self.runner.trail.iter().copied(),
                egui::Color32::from_rgb(80, 220, 230),
            );
        }
        {
            // Shown in every mode; dragging it in the Adept mode switches to follow-target.
            let t = self.settings.target;
            robot_scene::add_target(
                &mut scene,
                t.position,
                t.alpha_rad,
                self.target_error.is_none(),
                false,
            );
            let c = t.position.as_vec3();
            handles.push(Handle {
                center: c,
                radius: TARGET_RADIUS_M,
            });
            handles.push(Handle {
                center: c + glam::Vec3::new(0.0, 0.0, HEIGHT_HANDLE_OFFSET_M),
                radius: HEIGHT_HANDLE_RADIUS_M,
            });
        }
        (scene, handles)
    }

    /// The assembly modes not picked, as ghosts; returns the picked pose (drawn solid).
    fn add_assembly_ghosts(
        &self,
        scene: &mut Scene,
        robot: &Robot,
        theta: DVec4,
    ) -> Option<PlatePose> {
        let (_, Ok(modes)) = self.assembly.as_ref()? else {
            return None;
        };
        let ghost = egui::Color32::from_rgb(190, 150, 255);
        for (i, m) in modes.iter().enumerate() {
            if i != self.assembly_pick {
                robot_scene::add_ghost(scene, &robot.points(theta, &m.pose), ghost);
            }
        }
        modes.as_slice().get(self.assembly_pick).map(|m| m.pose)
    }

    /// With "Desired ghost" on (dynamic modes): the record shown, with its error magnified
    /// by the error scale.
    pub(super) fn ghost(&self) -> Option<crate::replay::Drawn> {
        if !(self.settings.desired_ghost && self.settings.mode.is_dynamic()) {
            return None;
        }
        let robot = self.robot.as_ref()?;
        let record = self.shown_record()?;
        let scale = f64::from(self.settings.path_error_scale);
        Some(crate::replay::drawn(
            robot,
            &record,
            scale,
            self.settings.working_mode,
        ))
    }

    /// The desired robot as a ghost (in the desired path's colour); returns the actual robot
    /// to draw solid, its error magnified.
    fn add_desired_ghost(&self, scene: &mut Scene, robot: &Robot) -> Option<(DVec4, PlatePose)> {
        let drawn = self.ghost()?;
        let (theta_d, pose_d) = drawn.desired;
        robot_scene::add_ghost(scene, &robot.points(theta_d, &pose_d), ui::DESIRED_PATH);
        Some((drawn.theta, drawn.pose))
    }

    /// Ellipsoids at the tool and the workspace outline, when shown.
    fn add_kinematics_overlays(&self, scene: &mut Scene, configuration: &h4_core::Configuration) {
        let views = self.settings.views;
        if views.ellipsoids {
            if let Ok(t) = configuration.transmission() {
                let tool = configuration.pose.position - glam::DVec3::new(0.0, 0.0, 0.085);
                robot_scene::add_ellipsoid(
                    scene,
                    tool,
                    &t.velocity,
                    VELOCITY_ELLIPSOID_SCALE,
                    ui::VELOCITY_ELLIPSOID,
                );
                robot_scene::add_ellipsoid(
                    scene,
                    tool,
                    &t.force,
                    FORCE_ELLIPSOID_SCALE,
                    ui::FORCE_ELLIPSOID,
                );
            }
        }
        if views.workspace {
            let colour = egui::Color32::from_rgb(120, 230, 140);
            robot_scene::add_segments(scene, self.workspace.outline(), colour);
        }
    }

    /// Screen rectangle of the target sphere (for the browser test), when it is shown.
    pub(super) fn target_rect(&self, response: &ViewResponse) -> Option<egui::Rect> {
        let p = self.settings.target.position.as_vec3();
        let camera = &self.settings.camera;
        let center = camera.project(response.rect, p)?;
        let edge = camera.project(
            response.rect,
            p + glam::Vec3::new(0.0, 0.0, TARGET_RADIUS_M),
        )?;
        let r = (edge - center).length().max(4.0);
        let rect = egui::Rect::from_center_size(center, egui::vec2(2.0 * r, 2.0 * r));
        response.rect.intersects(rect).then_some(rect)
    }

    /// Turns drags and wheel turns on the target's handles into target changes.
    pub(super) fn handle_view(&mut self, response: &ViewResponse, out: &mut Vec<Command>) {
        let target = &mut self.settings.target;
        if let Some(drag) = response.drag {
            let before = *target;
            match drag.index {
                0 => {
                    if let Some(hit) = drag.ray.hit_horizontal_plane(target.position.z as f32) {
                        target.position.x = f64::from(hit.x);
                        target.position.y = f64::from(hit.y);
                    }
                }
                _ => {
                    if let Some(z) = drag.ray.closest_z_on_vertical(target.position.as_vec3()) {
                        let z = f64::from(z) - f64::from(HEIGHT_HANDLE_OFFSET_M);
                        target.position.z = z;
                    }
                }
            }
            *target = TARGET_BOUNDS.clamp(*target, before);
            if *target != before || drag.stopped {
                out.push(Command::TargetChanged {
                    settled: drag.stopped,
                });
            }
        }
        if let Some((_, scroll)) = response.handle_scroll {
            let before = *target;
            target.alpha_rad += f64::from(scroll) * 0.0015;
            *target = TARGET_BOUNDS.clamp(*target, before);
            out.push(Command::TargetChanged { settled: true });
        }
    }
}
