//! Settings that persist across reloads (eframe storage, `stored_settings.rs`) and travel in
//! links: one serde struct.

use core::ops::RangeInclusive;

use glam::DVec3;
use h4_core::{ControllerKind, Gains, PlatePose, WorkingMode};

use crate::view3d::OrbitCamera;

/// Allowed Adept cycle times (s).
pub const CYCLE_TIME_RANGE_S: core::ops::RangeInclusive<f64> = 0.3..=1.5;
/// Playback speed, from slow motion to real time.
pub const PLAYBACK_SPEED_RANGE: core::ops::RangeInclusive<f64> = 0.01..=1.0;
/// Turn of the plate during the Adept transfer (°); the singularity sits at ±90°.
pub const ROTATION_RANGE_DEG: RangeInclusive<f64> = -70.0..=70.0;
/// Payload added to the central bar (kg).
pub const PAYLOAD_RANGE_KG: core::ops::RangeInclusive<f64> = 0.0..=2.0;
/// The payload's own inertia about the vertical (kg·m²): a 2 kg cylinder 20 cm across is 0.01.
pub const PAYLOAD_INERTIA_RANGE_KGM2: RangeInclusive<f64> = 0.0..=0.01;
/// Size of text and widgets chosen by the user (egui zoom factor, on top of the browser's).
pub const TEXT_ZOOM_RANGE: RangeInclusive<f32> = 0.75..=2.0;
/// Simulated time between the rows of the run CSV (ms).
pub const CSV_INTERVAL_RANGE_MS: RangeInclusive<f64> = 1.0..=100.0;
/// Corner rounding of the Adept path: the share of a move by which the traverse overlaps the
/// rise and the descent (0 = the paper's sharp corners; h4-core accepts up to 0.2).
pub const CORNER_OVERLAP_RANGE: RangeInclusive<f64> = 0.0..=0.2;
/// The trapezoidal law's acceleration share of each segment (a third each way).
pub const TRAPEZOIDAL_ACCEL_FRACTION: f64 = 1.0 / 3.0;

/// How much the x–z path plot magnifies the tracking error (actual = desired − k·error).
pub const PATH_ERROR_SCALES: [u16; 4] = [1, 10, 100, 1000];
/// Playback speeds of the recording (simulated s per wall s).
pub const REPLAY_SPEEDS: [f64; 6] = [0.01, 0.05, 0.1, 0.25, 0.5, 1.0];

/// Where the target may be put (base frame Σb, m and rad), by typing, dragging, a link or a
/// stored setting alike. Wider than the workspace, so the robot can be asked for a pose it
/// cannot reach and say why.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetBounds {
    pub x_m: RangeInclusive<f64>,
    pub y_m: RangeInclusive<f64>,
    pub z_m: RangeInclusive<f64>,
    pub alpha_rad: RangeInclusive<f64>,
}

/// `v` pulled into `range`, or `fallback` when `v` is not finite.
fn clamp_or(v: f64, range: &RangeInclusive<f64>, fallback: f64) -> f64 {
    if v.is_finite() {
        v.clamp(*range.start(), *range.end())
    } else {
        fallback
    }
}

/// The one target range.
pub const TARGET_BOUNDS: TargetBounds = TargetBounds {
    x_m: -0.6..=0.6,
    y_m: -0.6..=0.6,
    z_m: -1.0..=0.0,
    alpha_rad: -core::f64::consts::PI..=core::f64::consts::PI,
};

impl TargetBounds {
    /// The pose pulled into the bounds (a non-finite coordinate takes the fallback's).
    pub fn clamp(&self, pose: PlatePose, fallback: PlatePose) -> PlatePose {
        let c = clamp_or;
        let (p, f) = (pose.position, fallback.position);
        PlatePose::new(
            DVec3::new(
                c(p.x, &self.x_m, f.x),
                c(p.y, &self.y_m, f.y),
                c(p.z, &self.z_m, f.z),
            ),
            c(pose.alpha_rad, &self.alpha_rad, fallback.alpha_rad),
        )
    }
}

/// What drives the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// The robot follows the target at once through inverse kinematics (no dynamics).
    Kinematic,
    /// Controller and plant follow the target through point-to-point moves.
    FollowTarget,
    /// Controller and plant follow the Adept cycle.
    #[default]
    Adept,
}

impl Mode {
    pub const ALL: [Self; 3] = [Self::Kinematic, Self::FollowTarget, Self::Adept];

    pub fn label(self) -> &'static str {
        match self {
            Self::Kinematic => "Kinematic (IK)",
            Self::FollowTarget => "Dynamic: follow target",
            Self::Adept => "Dynamic: Adept cycle",
        }
    }

    /// Short name used in links.
    pub fn name(self) -> &'static str {
        match self {
            Self::Kinematic => "kinematic",
            Self::FollowTarget => "follow",
            Self::Adept => "adept",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether a simulation (controller + plant) runs in this mode.
    pub fn is_dynamic(self) -> bool {
        !matches!(self, Self::Kinematic)
    }
}

/// Everything the user chose that should survive a reload.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    pub camera: OrbitCamera,
    pub mode: Mode,
    pub controller: ControllerKind,
    pub gains: Gains,
    /// Elbow-out or elbow-in per leg (eq. 2's two roots).
    pub working_mode: WorkingMode,
    /// Clip motor torques at the motor limit (`limits.max_torque_nm`).
    pub saturation: bool,
    /// The drivers get each command one controller sample late.
    pub computation_delay: bool,
    /// The dynamic controller's model knows the payload (else it assumes none).
    pub model_knows_payload: bool,
    pub payload_kg: f64,
    /// The payload's own inertia about the vertical (kg·m²), in [`PAYLOAD_INERTIA_RANGE_KGM2`].
    pub payload_inertia_kgm2: f64,
    pub cycle_time_s: f64,
    /// Turn of the plate from S to E in the Adept cycle (°; 0 in the paper).
    pub rotation_deg: f64,
    /// Shape of every segment of the Adept cycle.
    pub motion_law: LawChoice,
    /// Corner rounding of the Adept path, in [`CORNER_OVERLAP_RANGE`].
    pub corner_overlap: f64,
    /// Simulated seconds per wall-clock second.
    pub playback_speed: f64,
    /// Repeat the Adept cycle; when off, playback pauses at the end of a cycle.
    pub looping: bool,
    /// Target pose of the plate (kinematic and follow-target modes).
    pub target: PlatePose,
    /// Draw the previous run faded behind the current one in the plots.
    pub overlay_previous: bool,
    /// Width of the plots' time window (s).
    pub plot_window_s: f64,
    /// The kinematics overlays and panels.
    pub views: KinematicsViews,
    /// The lesson being followed, if any.
    pub lesson: Option<LessonProgress>,
    /// Projector layout: larger text, the 3D view and one plot enlarged, side panels away.
    pub presentation: bool,
    /// The plot shown in presentation mode.
    pub presented_plot: PlotKind,
    /// Which live plots are shown (indexed like [`PlotKind::ALL`]).
    pub shown_plots: [bool; PlotKind::ALL.len()],
    /// Text and widget size (1 = egui's default), kept within [`TEXT_ZOOM_RANGE`].
    pub text_zoom: f32,
    /// Simulated time between rows of the run CSV (ms).
    pub csv_interval_ms: f64,
    /// Error magnification of the x–z path plot and of the 3D robot against its desired
    /// ghost, one of [`PATH_ERROR_SCALES`].
    pub path_error_scale: u16,
    /// Draw a ghost of the desired robot (θd, Xd) and the actual one with its error magnified.
    pub desired_ghost: bool,
    /// Playback speed of the recording (simulated s per wall s), one of
    /// [`REPLAY_SPEEDS`].
    pub replay_speed: f64,
}

/// The Adept cycle's motion law, as the user picks it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LawChoice {
    /// s = 10τ³ − 15τ⁴ + 6τ⁵, the paper's.
    #[default]
    Quintic,
    /// s = τ − sin(2πτ)/2π.
    Cycloidal,
    /// Constant acceleration for a third of each segment, cruise, constant deceleration.
    Trapezoidal,
}

impl LawChoice {
    pub const ALL: [Self; 3] = [Self::Quintic, Self::Cycloidal, Self::Trapezoidal];

    /// Short name, as in links and `h4 min-cycle --law`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Quintic => "quintic",
            Self::Cycloidal => "cycloidal",
            Self::Trapezoidal => "trapezoidal",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }

    pub fn label(self) -> &'static str {
        match self {
            Self::Quintic => "Quintic (paper)",
            Self::Cycloidal => "Cycloidal",
            Self::Trapezoidal => "Trapezoidal velocity",
        }
    }

    /// The core's law.
    pub fn law(self) -> h4_core::MotionLaw {
        match self {
            Self::Quintic => h4_core::MotionLaw::Quintic,
            Self::Cycloidal => h4_core::MotionLaw::Cycloidal,
            Self::Trapezoidal => h4_core::MotionLaw::TrapezoidalVelocity {
                accel_fraction: TRAPEZOIDAL_ACCEL_FRACTION,
            },
        }
    }
}

/// The live plots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum PlotKind {
    /// Motor angle errors θd − θ (the paper's panels a–b).
    #[default]
    JointError,
    /// Plate position errors Xd − X (panel c).
    PlateError,
    /// Motor torques against the limit (Fig. 13).
    Torque,
    /// Motor speeds against the rated speed.
    Speed,
    /// Desired and actual plate path in the x–z plane (panel d).
    PathXz,
}

impl PlotKind {
    pub const ALL: [Self; 5] = [
        Self::JointError,
        Self::PlateError,
        Self::Torque,
        Self::Speed,
        Self::PathXz,
    ];

    /// Position in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Key in the browser test's report (`plot_<name>`).
    pub fn name(self) -> &'static str {
        match self {
            Self::JointError => "joint_error",
            Self::PlateError => "plate_error",
            Self::Torque => "torque",
            Self::Speed => "speed",
            Self::PathXz => "path_xz",
        }
    }

    /// Short label for menus.
    pub fn label(self) -> &'static str {
        match self {
            Self::JointError => "Motor angle error",
            Self::PlateError => "Plate error",
            Self::Torque => "Motor torque",
            Self::Speed => "Motor speed",
            Self::PathXz => "Path in x–z",
        }
    }
}

/// Which kinematics overlays and panels are shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct KinematicsViews {
    /// The horizontal workspace slice through the target, in 3D and as a map.
    pub workspace: bool,
    /// The tool's velocity and force ellipsoids.
    pub ellipsoids: bool,
    /// Ghosts of every assembly mode for the current motor angles.
    pub assembly_modes: bool,
    /// A, B and J at the current pose.
    pub jacobian: bool,
}

/// Where a student is in a lesson.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LessonProgress {
    /// Index into the lesson list.
    pub lesson: usize,
    /// Step within the lesson.
    pub step: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            camera: OrbitCamera::default(),
            mode: Mode::default(),
            controller: ControllerKind::Dynamic,
            gains: Gains::PAPER,
            working_mode: WorkingMode::ELBOW_OUT,
            saturation: true,
            computation_delay: false,
            model_knows_payload: true,
            payload_kg: 0.0,
            payload_inertia_kgm2: 0.0,
            cycle_time_s: 0.84,
            rotation_deg: 0.0,
            motion_law: LawChoice::Quintic,
            corner_overlap: 0.0,
            playback_speed: 0.25,
            looping: true,
            target: PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 0.0),
            overlay_previous: true,
            plot_window_s: 2.0,
            views: KinematicsViews::default(),
            lesson: None,
            presentation: false,
            presented_plot: PlotKind::default(),
            shown_plots: [true; PlotKind::ALL.len()],
            text_zoom: 1.0,
            csv_interval_ms: 1.0,
            path_error_scale: 100,
            desired_ghost: false,
            replay_speed: 0.1,
        }
    }
}

impl Settings {
    /// Pulls out-of-range or non-finite values back to something usable (old storage, edits).
    pub fn sanitized(mut self) -> Self {
        let d = Self::default();
        let clamp = clamp_or;
        self.cycle_time_s = clamp(self.cycle_time_s, &CYCLE_TIME_RANGE_S, d.cycle_time_s);
        self.rotation_deg = clamp(self.rotation_deg, &ROTATION_RANGE_DEG, d.rotation_deg);
        self.corner_overlap = clamp(self.corner_overlap, &CORNER_OVERLAP_RANGE, d.corner_overlap);
        self.playback_speed = clamp(self.playback_speed, &PLAYBACK_SPEED_RANGE, d.playback_speed);
        self.payload_kg = clamp(self.payload_kg, &PAYLOAD_RANGE_KG, d.payload_kg);
        self.payload_inertia_kgm2 = clamp(
            self.payload_inertia_kgm2,
            &PAYLOAD_INERTIA_RANGE_KGM2,
            d.payload_inertia_kgm2,
        );
        self.plot_window_s = clamp(self.plot_window_s, &(0.2..=20.0), d.plot_window_s);
        if self.gains.validate().is_err() {
            self.gains = d.gains;
        }
        self.target = TARGET_BOUNDS.clamp(self.target, d.target);
        self.text_zoom = if self.text_zoom.is_finite() {
            self.text_zoom
                .clamp(*TEXT_ZOOM_RANGE.start(), *TEXT_ZOOM_RANGE.end())
        } else {
            d.text_zoom
        };
        self.csv_interval_ms = clamp(
            self.csv_interval_ms,
            &CSV_INTERVAL_RANGE_MS,
            d.csv_interval_ms,
        );
        if !PATH_ERROR_SCALES.contains(&self.path_error_scale) {
            self.path_error_scale = d.path_error_scale;
        }
        if !REPLAY_SPEEDS.contains(&self.replay_speed) {
            self.replay_speed = d.replay_speed;
        }
        self
    }

    /// The Adept cycle these settings ask for.
    pub fn adept_cycle(&self) -> Result<h4_core::AdeptCycle, h4_core::TrajectoryError> {
        let mut cycle =
            h4_core::AdeptCycle::with_rotation(self.cycle_time_s, self.rotation_deg.to_radians())?;
        cycle.law = self.motion_law.law();
        cycle.corner_overlap = self.corner_overlap;
        cycle.validate()?;
        Ok(cycle)
    }

    /// Back to the paper's scenario: gains, controller, cycle, payload, saturation, mode and
    /// target as on first start. The camera, the layout (presentation, plots, text size), the
    /// export interval and the open lesson stay as the user set them.
    #[must_use]
    pub fn with_scenario_defaults(&self) -> Self {
        let d = Self::default();
        Self {
            camera: self.camera,
            presentation: self.presentation,
            presented_plot: self.presented_plot,
            shown_plots: self.shown_plots,
            text_zoom: self.text_zoom,
            csv_interval_ms: self.csv_interval_ms,
            path_error_scale: self.path_error_scale,
            desired_ghost: self.desired_ghost,
            replay_speed: self.replay_speed,
            plot_window_s: self.plot_window_s,
            overlay_previous: self.overlay_previous,
            lesson: self.lesson,
            views: self.views,
            ..d
        }
    }
}
