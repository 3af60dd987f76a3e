//! Guided lessons on the H4's kinematics for the "Learn" panel: static texts, a scene per step
//! and tasks the app can check against the robot it draws.
//!
//! Everything here is static data and plain function pointers: a step's `setup` puts the
//! settings into the scene the text talks about, and a task's `check` looks at what is on the
//! screen now ([`LessonState`]) and says whether the student has done it. Equation numbers are
//! the paper's (Choi et al., ICRA 2003); every number in a text is computed from `h4-core` in
//! this module's tests.

use glam::{DVec3, Vec3};
use h4_core::{
    AssemblySide, Branch, Configuration, IkError, LimitViolation, PlatePose, ReferenceError, Robot,
    WorkingMode,
};

use crate::settings::{KinematicsViews, LessonProgress, Mode, Settings};
use crate::view3d::OrbitCamera;

/// One lesson: a title and its steps, in order.
#[derive(Clone, Copy, Debug)]
pub struct Lesson {
    pub title: &'static str,
    pub steps: &'static [LessonStep],
}

/// One step of a lesson.
#[derive(Clone, Copy, Debug)]
pub struct LessonStep {
    /// A few plain sentences (at most about 60 words), SI units, the paper's equation numbers,
    /// readable on a projector.
    pub text: &'static str,
    /// Sets up the scene for this step: kinematic mode, target pose, working mode, camera and
    /// which kinematics views are on.
    pub setup: fn(&mut Settings),
    /// Something for the student to do, if anything.
    pub task: Option<LessonTask>,
}

/// A task the app can check.
#[derive(Clone, Copy, Debug)]
pub struct LessonTask {
    /// What to do, in one sentence.
    pub prompt: &'static str,
    /// How to do it, for a student who is stuck.
    pub hint: &'static str,
    /// What the student has just seen, shown once the task is done.
    pub success: &'static str,
    /// Whether the task is done in the state shown now.
    pub check: fn(&LessonState<'_>) -> TaskStatus,
}

/// The outcome of a task's check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskStatus {
    /// Not done yet.
    NotYet,
    /// Not done yet, with a pointer to what is missing.
    Feedback(&'static str),
    /// Done.
    Correct,
}

/// What a check may look at: the robot, the configuration drawn now (in kinematic mode the last
/// pose that could be reached, which is not the target when the target cannot be reached), the
/// settings (target, working mode, views), and how many assembly modes the drawn motor angles
/// have (None if not computed).
#[derive(Clone, Copy, Debug)]
pub struct LessonState<'a> {
    pub robot: &'a Robot,
    pub configuration: &'a Configuration,
    pub settings: &'a Settings,
    pub assembly_mode_count: Option<usize>,
}

/// The lesson and step `progress` points at, if both exist.
pub fn lesson_step(progress: LessonProgress) -> Option<(&'static Lesson, &'static LessonStep)> {
    let lesson = LESSONS.get(progress.lesson)?;
    let step = lesson.steps.get(progress.step)?;
    Some((lesson, step))
}

/// Stored progress made valid: None when the lesson no longer exists, otherwise the step
/// pulled back to the lesson's last one.
pub fn clamp_progress(progress: LessonProgress) -> Option<LessonProgress> {
    let lesson = LESSONS.get(progress.lesson)?;
    let last = lesson.steps.len().checked_sub(1)?;
    Some(LessonProgress {
        lesson: progress.lesson,
        step: progress.step.min(last),
    })
}

/// The step after `progress` in the same lesson, or None at its last step (or when `progress`
/// points nowhere).
pub fn next_step(progress: LessonProgress) -> Option<LessonProgress> {
    let next = LessonProgress {
        lesson: progress.lesson,
        step: progress.step.checked_add(1)?,
    };
    lesson_step(next).map(|_| next)
}

/// The step before `progress` in the same lesson, or None at its first step (or when
/// `progress` points nowhere).
pub fn previous_step(progress: LessonProgress) -> Option<LessonProgress> {
    let previous = LessonProgress {
        lesson: progress.lesson,
        step: progress.step.checked_sub(1)?,
    };
    lesson_step(previous).map(|_| previous)
}

// --- Thresholds of the checks (the texts quote them; the tests tie both together). ---

/// Lesson 1: how far off centre the plate must go (m).
const OFF_CENTRE_M: f64 = 0.1;
/// Lesson 1: how far the plate must turn (°).
const TURN_DEG: f64 = 30.0;
/// Lesson 2: every arm at least this far down (°).
const LOW_ARM_DEG: f64 = 60.0;
/// Lesson 5: leg 2's serial margin below this...
const SERIAL_MARGIN_BELOW: f64 = 0.5;
/// ...and at least this much below every other leg's.
const SERIAL_MARGIN_GAP: f64 = 0.05;
/// Lesson 5: the scale-invariant cond(A) above this.
const COND_ABOVE: f64 = 5.0;
/// Lesson 6: the plate turned at least this far (°).
const SLICE_TURN_DEG: f64 = 60.0;

// --- Scenes. ---

/// The robot's home pose X = (0, 0, −0.52 m, 0) (the default geometry's `home`).
const HOME: PlatePose = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), 0.0);

/// The whole robot from the app's usual viewpoint.
const OVERVIEW: OrbitCamera = OrbitCamera {
    focus: Vec3::new(0.0, 0.0, -0.30),
    yaw_rad: -1.05,
    pitch_rad: 0.30,
    distance_m: 1.55,
};

/// Closer on the traveling plate, from above, to see it turn.
const PLATE: OrbitCamera = OrbitCamera {
    focus: Vec3::new(0.0, 0.0, -0.48),
    yaw_rad: -1.05,
    pitch_rad: 0.75,
    distance_m: 1.0,
};

/// Along motor 1's axis, so its arm's circle is seen face on.
const LEG_1: OrbitCamera = OrbitCamera {
    focus: Vec3::new(0.12, -0.12, -0.25),
    yaw_rad: core::f32::consts::FRAC_PI_4,
    pitch_rad: 0.12,
    distance_m: 1.3,
};

/// Far enough back to see the assembly modes above the motors too.
const WIDE: OrbitCamera = OrbitCamera {
    focus: Vec3::new(0.0, 0.0, -0.15),
    yaw_rad: -1.05,
    pitch_rad: 0.25,
    distance_m: 2.2,
};

/// Steeply from above and to the side, to read the workspace slice around the plate: from
/// straight above the base would hide it.
const SLICE: OrbitCamera = OrbitCamera {
    focus: Vec3::new(0.0, 0.0, -0.52),
    yaw_rad: -1.05,
    pitch_rad: 0.65,
    distance_m: 1.5,
};

/// No kinematics views.
const NO_VIEWS: KinematicsViews = KinematicsViews {
    workspace: false,
    ellipsoids: false,
    assembly_modes: false,
    jacobian: false,
};

/// What a lesson's scene sets: mode, working mode, target, camera and views. Kept when a lesson
/// opens and given back when it closes, so the class returns to where it was.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneSettings {
    mode: Mode,
    working_mode: WorkingMode,
    target: PlatePose,
    camera: OrbitCamera,
    views: KinematicsViews,
}

impl SceneSettings {
    pub fn of(s: &Settings) -> Self {
        Self {
            mode: s.mode,
            working_mode: s.working_mode,
            target: s.target,
            camera: s.camera,
            views: s.views,
        }
    }

    pub fn restore(self, s: &mut Settings) {
        s.mode = self.mode;
        s.working_mode = self.working_mode;
        s.target = self.target;
        s.camera = self.camera;
        s.views = self.views;
    }
}

/// Kinematic mode, every leg elbow out, and the given target, camera and views.
fn scene(s: &mut Settings, target: PlatePose, camera: OrbitCamera, views: KinematicsViews) {
    SceneSettings {
        mode: Mode::Kinematic,
        working_mode: WorkingMode::ELBOW_OUT,
        target,
        camera,
        views,
    }
    .restore(s);
}

fn home_overview(s: &mut Settings) {
    scene(s, HOME, OVERVIEW, NO_VIEWS);
}

fn home_plate(s: &mut Settings) {
    scene(s, HOME, PLATE, NO_VIEWS);
}

fn home_leg_1(s: &mut Settings) {
    scene(s, HOME, LEG_1, NO_VIEWS);
}

fn home_wide(s: &mut Settings) {
    scene(s, HOME, WIDE, NO_VIEWS);
}

fn home_wide_ghosts(s: &mut Settings) {
    let views = KinematicsViews {
        assembly_modes: true,
        ..NO_VIEWS
    };
    scene(s, HOME, WIDE, views);
}

fn home_jacobian(s: &mut Settings) {
    let views = KinematicsViews {
        jacobian: true,
        ..NO_VIEWS
    };
    scene(s, HOME, OVERVIEW, views);
}

fn home_jacobian_ellipsoids(s: &mut Settings) {
    let views = KinematicsViews {
        jacobian: true,
        ellipsoids: true,
        ..NO_VIEWS
    };
    scene(s, HOME, OVERVIEW, views);
}

fn home_plate_jacobian_ellipsoids(s: &mut Settings) {
    let views = KinematicsViews {
        jacobian: true,
        ellipsoids: true,
        ..NO_VIEWS
    };
    scene(s, HOME, PLATE, views);
}

/// The Adept path's end point E, on the plane y = 0.
fn adept_end_overview(s: &mut Settings) {
    let end = PlatePose::new(DVec3::new(0.15, 0.0, -0.52), 0.0);
    scene(s, end, OVERVIEW, NO_VIEWS);
}

fn home_workspace_slice(s: &mut Settings) {
    let views = KinematicsViews {
        workspace: true,
        ..NO_VIEWS
    };
    scene(s, HOME, SLICE, views);
}

fn home_workspace_plate(s: &mut Settings) {
    let views = KinematicsViews {
        workspace: true,
        ..NO_VIEWS
    };
    scene(s, HOME, PLATE, views);
}

// --- Checks. ---

/// Lesson 1: the drawn plate off centre and turned.
fn check_moved_and_turned(state: &LessonState<'_>) -> TaskStatus {
    let pose = state.configuration.pose;
    let moved = pose.position.x.hypot(pose.position.y) >= OFF_CENTRE_M;
    let turned = pose.alpha_rad.abs() >= TURN_DEG.to_radians();
    match (moved, turned) {
        (true, true) => TaskStatus::Correct,
        (true, false) => {
            TaskStatus::Feedback("Moved: now turn the plate too (scroll on the target).")
        }
        (false, true) => TaskStatus::Feedback("Turned: now move the plate sideways too."),
        (false, false) => TaskStatus::NotYet,
    }
}

/// Lesson 2: every drawn arm far down.
fn check_arms_low(state: &LessonState<'_>) -> TaskStatus {
    let low = LOW_ARM_DEG.to_radians();
    if state
        .configuration
        .theta
        .to_array()
        .iter()
        .all(|&t| t >= low)
    {
        TaskStatus::Correct
    } else {
        TaskStatus::NotYet
    }
}

/// Lesson 2: eq. 2 has no real root for some leg at the target.
fn check_out_of_reach(state: &LessonState<'_>) -> TaskStatus {
    let target = &state.settings.target;
    let branches = state.settings.working_mode.0;
    let unreachable = (0..4).any(|leg| {
        matches!(
            state.robot.leg_angle(leg, target, branches[leg]),
            Err(IkError::Unreachable { .. })
        )
    });
    if unreachable {
        return TaskStatus::Correct;
    }
    match state
        .robot
        .inverse_kinematics(target, state.settings.working_mode)
    {
        Err(IkError::OutOfRange { .. }) => TaskStatus::Feedback(
            "An arm stop cuts this pose off, but eq. 2 still has roots: go further.",
        ),
        _ => TaskStatus::NotYet,
    }
}

/// Lesson 3: leg 3 set to elbow in.
fn check_leg_3_elbow_in(state: &LessonState<'_>) -> TaskStatus {
    let branches = state.settings.working_mode.0;
    if branches[2] == Branch::ElbowIn {
        TaskStatus::Correct
    } else if branches.contains(&Branch::ElbowIn) {
        TaskStatus::Feedback("That is another leg: switch leg 3.")
    } else {
        TaskStatus::NotYet
    }
}

/// Lesson 4: the assembly modes shown, and more than one of them.
fn check_assembly_modes_shown(state: &LessonState<'_>) -> TaskStatus {
    match (
        state.settings.views.assembly_modes,
        state.assembly_mode_count,
    ) {
        (true, Some(n)) if n >= 2 => TaskStatus::Correct,
        _ => TaskStatus::NotYet,
    }
}

/// Lesson 4: the target has motor angles, but its pose is across the parallel singularity.
fn check_across_parallel_singularity(state: &LessonState<'_>) -> TaskStatus {
    let target = &state.settings.target;
    match state
        .robot
        .inverse_kinematics(target, state.settings.working_mode)
    {
        Ok(theta)
            if state.robot.assembly_side(theta, target)
                == AssemblySide::AcrossParallelSingularity =>
        {
            TaskStatus::Correct
        }
        _ => TaskStatus::NotYet,
    }
}

/// Lesson 5: leg 2 clearly the leg nearest its serial singularity, in the drawn configuration.
fn check_leg_2_serial(state: &LessonState<'_>) -> TaskStatus {
    let margins = state.configuration.serial_margins();
    let leg_2 = margins[1];
    if leg_2 >= SERIAL_MARGIN_BELOW {
        return TaskStatus::NotYet;
    }
    let others_clear = [0, 2, 3]
        .iter()
        .all(|&i| margins[i] >= leg_2 + SERIAL_MARGIN_GAP);
    if others_clear {
        TaskStatus::Correct
    } else {
        TaskStatus::Feedback(
            "Leg 2 is low, but another leg is as low: move the plate towards motor 2.",
        )
    }
}

/// Lesson 5: the drawn configuration close to the parallel singularity.
fn check_cond_high(state: &LessonState<'_>) -> TaskStatus {
    if state.configuration.singularity_measures().cond_a > COND_ABOVE {
        TaskStatus::Correct
    } else {
        TaskStatus::NotYet
    }
}

/// Lesson 6: the target outside the workspace the map shows.
fn check_outside_workspace(state: &LessonState<'_>) -> TaskStatus {
    let s = state.settings;
    match state
        .robot
        .trackable_configuration(&s.target, s.working_mode)
    {
        Ok(_) => TaskStatus::NotYet,
        Err(_) => TaskStatus::Correct,
    }
}

/// Lesson 6: the drawn plate turned far.
fn check_slice_turned(state: &LessonState<'_>) -> TaskStatus {
    if state.configuration.pose.alpha_rad.abs() >= SLICE_TURN_DEG.to_radians() {
        TaskStatus::Correct
    } else {
        TaskStatus::NotYet
    }
}

/// Lesson 6: the map's cell at the target is blocked by a rod meeting a lateral bar.
fn check_rod_hits_plate(state: &LessonState<'_>) -> TaskStatus {
    let s = state.settings;
    match state
        .robot
        .trackable_configuration(&s.target, s.working_mode)
    {
        Err(ReferenceError::Limit(LimitViolation::RodHitsLateralBar { .. })) => TaskStatus::Correct,
        Err(ReferenceError::Limit(_)) => TaskStatus::Feedback(
            "Another limit is broken here first: turn a little less, or move towards the centre.",
        ),
        _ => TaskStatus::NotYet,
    }
}

// --- The lessons. ---

/// Every lesson, in the order the panel lists them.
pub const LESSONS: &[Lesson] = &[
    Lesson {
        title: "The H4 and its parts",
        steps: &[
            LessonStep {
                text: "Four motors sit on a circle of radius 0.20 m with horizontal axes; each turns an arm 0.26 m long. From each arm's tip a parallelogram of two rods 0.48 m long hangs down to the traveling plate: two lateral bars, joined to a central bar by two vertical revolute joints 0.07 m from its centre.",
                setup: home_overview,
                task: None,
            },
            LessonStep {
                text: "The parallelograms keep the lateral bars from turning: they only translate, while the central bar turns between them about z by the angle α. So the plate has four degrees of freedom, x, y, z and α, one per motor. At home, X = (0, 0, −0.52 m, 0), every arm points 36.3° below horizontal.",
                setup: home_plate,
                task: Some(LessonTask {
                    prompt: "Move the plate at least 0.1 m off centre and turn it by at least 30°.",
                    hint: "Drag the target sphere sideways; scroll on it to turn the plate.",
                    success: "Four motor angles set four coordinates: where the plate's centre is, and its turn α.",
                    check: check_moved_and_turned,
                }),
            },
        ],
    },
    Lesson {
        title: "Inverse kinematics of one leg",
        steps: &[
            LessonStep {
                text: "Inverse kinematics finds the motor angles θ_i for a plate pose X, leg by leg. In the motor frame the rod end C_i is (λ, ρ, μ). The elbow B_i moves on a circle of radius L = 0.26 m about the motor axis and must lie on the sphere of radius M = 0.48 m about C_i (eq. 1).",
                setup: home_leg_1,
                task: None,
            },
            LessonStep {
                text: "The sphere cuts the circle in two points, the roots of eq. 2: θ_i = 2 atan((−μ ± √(μ² + λ² − W²)) / (λ + W)), W = (L² − M² + λ² + ρ² + μ²) / (2L). The “−” root, elbow out, is the robot's working mode: 36.3° on every leg at home.",
                setup: home_leg_1,
                task: Some(LessonTask {
                    prompt: "Lower the plate until every arm is at 60° or more.",
                    hint: "Drag the target's yellow knob down to about z = −650 mm (the arm angles are under “Robot now”, in the Target panel).",
                    success: "The lower the rod ends C_i, the further each arm swings down to keep its elbow on the sphere.",
                    check: check_arms_low,
                }),
            },
            LessonStep {
                text: "If C_i is too far from the motor, or too close to it, the sphere misses the circle: μ² + λ² − W² is negative, eq. 2 has no real root, and the leg cannot reach the pose, whatever its motor does.",
                setup: home_overview,
                task: Some(LessonTask {
                    prompt: "Move the target out of reach of at least one leg.",
                    hint: "Drag the target far to one side, or all the way down.",
                    success: "No real root: this leg's sphere misses its arm's circle, and the robot stays at the last pose it could reach.",
                    check: check_out_of_reach,
                }),
            },
        ],
    },
    Lesson {
        title: "Working modes",
        steps: &[
            LessonStep {
                text: "Eq. 2 has two roots for each leg: elbow out (“−”) and elbow in (“+”). Choosing one root per leg gives 2⁴ = 16 working modes, sixteen ways for the arms to hold the same plate pose. At home, elbow out is 36.3° and elbow in folds the arm to 165.7°.",
                setup: home_overview,
                task: None,
            },
            LessonStep {
                text: "The arm stops allow 130°, from −40° to 90°, and the elbow-in angle at home, 165.7°, lies beyond them. What happens if you ask for it?",
                setup: home_overview,
                task: Some(LessonTask {
                    prompt: "Switch leg 3 to elbow in.",
                    hint: "Use the working-mode buttons: leg 3, elbow in.",
                    success: "Leg 3 swings to the other root of eq. 2, beyond its stops: the app draws it and says so. Everywhere the robot can reach, elbow-in breaks a stop: this H4 works elbow out.",
                    check: check_leg_3_elbow_in,
                }),
            },
            LessonStep {
                text: "To change roots, a leg would pass through the pose where both roots meet: the square root in eq. 2 is zero and arm and rod are in line, a serial singularity (lesson 5). The stops end the workspace before any leg gets there, so the robot keeps the working mode it was assembled in.",
                setup: home_overview,
                task: None,
            },
        ],
    },
    Lesson {
        title: "Forward kinematics and assembly modes",
        steps: &[
            LessonStep {
                text: "Forward kinematics asks the reverse: given the four motor angles, where is the plate? Now the legs are coupled through the plate, and no closed form is known. The app solves the four closure equations |B_iC_i|² − M² = 0 (eq. 1) by Newton–Raphson, starting from the last pose: a few iterations suffice.",
                setup: home_overview,
                task: None,
            },
            LessonStep {
                text: "Eq. 1 can close in several ways for the same motor angles: these are the assembly modes. For the home angles there are four: the working pose, its twin turned by 180° at z = −0.38 m, and two poses above the motors, at z = 0.08 m and z = 0.21 m.",
                setup: home_wide,
                task: Some(LessonTask {
                    prompt: "Show the assembly modes: how many plate poses close for these motor angles?",
                    hint: "Tick “Show every assembly mode” in the kinematics panel; each ghost is one solution of eq. 1.",
                    success: "Every ghost has the same four motor angles; only how the robot was assembled tells which one it is in.",
                    check: check_assembly_modes_shown,
                }),
            },
            LessonStep {
                text: "The robot stays in the assembly mode it reaches continuously from home. Inverse kinematics can return motor angles whose pose lies in another one: past α ≈ ±90°, the pose is the twin across the parallel singularity, and the robot would have to pass through the singularity to get there.",
                setup: home_wide_ghosts,
                task: Some(LessonTask {
                    prompt: "Turn the target past 90°: the app refuses it.",
                    hint: "Scroll on the target, or type α in the Target panel, beyond 90°.",
                    success: "The message names a limit it breaks (a rod collision). Even without it the robot could not get there: eq. 2 gives motor angles, but forward kinematics from home lands elsewhere, across the parallel singularity.",
                    check: check_across_parallel_singularity,
                }),
            },
        ],
    },
    Lesson {
        title: "Velocity, Jacobian and singularities",
        steps: &[
            LessonStep {
                text: "Differentiating eq. 1 gives A·dX/dt = B·dθ/dt. Row i of A holds the rod s_i = C_i − B_i; B is diagonal, B_ii = s_i·∂B_i/∂θ_i. So dX/dt = J·dθ/dt, J = A^-1·B, the J of eq. 3. At home J's first row is 0.142 m·(−1, −1, 1, 1): dx/dt = 0.57 m/s for dθ/dt = (−1, −1, 1, 1) rad/s.",
                setup: home_jacobian,
                task: None,
            },
            LessonStep {
                text: "A serial singularity is where B_ii = 0: arm i and its rod are in line, the leg is at the edge of its reach and the two roots of eq. 2 meet. The serial margin |B_ii|/(L·M) is 1 when the rod pulls along the elbow's path and 0 when they are in line; at home 0.998 (bars: 1.00).",
                setup: home_jacobian_ellipsoids,
                task: Some(LessonTask {
                    prompt: "Make leg 2's serial margin the smallest of the four, below 0.5.",
                    hint: "Raise the plate to about z = −270 mm, then move it 60 mm towards motor 2 (x, y > 0).",
                    success: "Leg 2's arm and rod come into line: B_22 shrinks, so turning motor 2 pushes its rod less. The arm stops end the workspace before the margin reaches 0.",
                    check: check_leg_2_serial,
                }),
            },
            LessonStep {
                text: "A parallel singularity is where det A = 0: the rods no longer fix the plate, which could move with the motors locked. For this plate it lies at α ≈ ±90°, 90.5° at the centre. cond(A), with its turn column divided by d = 0.07 m, tells how close: 1.67 at home, 4.76 at 60°, 14.5 at 80°.",
                setup: home_plate_jacobian_ellipsoids,
                task: Some(LessonTask {
                    prompt: "Turn the plate until cond(A) exceeds 5.",
                    hint: "Scroll on the target; at the centre cond(A) passes 5 near 61.3°, before the rods meet the plate.",
                    success: "Close to α = 90° a small motor motion can move the plate a lot, and holding the plate against some loads takes large motor torques.",
                    check: check_cond_high,
                }),
            },
            LessonStep {
                text: "Limits of the reduced model: every parallelogram is ideal, so the lateral bars only translate. A full multibody model has one more singularity: on the plane y = 0 at α = 0, where the Adept path runs, the central bar can roll about the D1–D2 line while the lateral bars yaw in opposite directions. This model cannot show it.",
                setup: adept_end_overview,
                task: None,
            },
        ],
    },
    Lesson {
        title: "Workspace",
        steps: &[
            LessonStep {
                text: "The workspace is where the plate can be held. The map is a horizontal slice through the target, at its z and α: a cell counts when eq. 2 has a root inside the arm stops, both singularities are kept clear and no physical limit is broken. At z = −0.52 m and α = 0 it covers 0.30 m².",
                setup: home_workspace_slice,
                task: Some(LessonTask {
                    prompt: "Put the target where the map shows no workspace.",
                    hint: "Drag the green sphere about 400 mm sideways, past the slice's outline, or click the map's grey area.",
                    success: "This pose cannot be a target: it is out of reach, too near a singularity, or it breaks a limit.",
                    check: check_outside_workspace,
                }),
            },
            LessonStep {
                text: "Turning the plate shrinks the slice: at z = −0.52 m it covers 0.30 m² at α = 0, 0.26 m² at 45° and 0.22 m² at 70°. As the central bar turns, the joints D1 and D2 swing about its centre and carry the rod ends C_i with them.",
                setup: home_workspace_slice,
                task: Some(LessonTask {
                    prompt: "Turn the plate to 60° or more and watch the slice shrink.",
                    hint: "Scroll on the green sphere, or type α in the Target panel; the slice follows α.",
                    success: "At 60° the slice covers 0.23 m², against 0.30 m² at α = 0.",
                    check: check_slice_turned,
                }),
            },
            LessonStep {
                text: "More limits cut the workspace: a ball joint tilts at most 45°, rods of different legs must not touch, and a rod must keep clear of the lateral bar it does not hang on. That last limit bounds the turn: at the centre of the workspace, |α| ≤ 74.4°.",
                setup: home_workspace_plate,
                task: Some(LessonTask {
                    prompt: "Find a pose where the map shows a rod hitting the plate.",
                    hint: "At the centre, turn the plate beyond 74.4°.",
                    success: "A rod meets the lateral bar it does not hang on: the workspace ends here although eq. 2 still has roots.",
                    check: check_rod_hits_plate,
                }),
            },
        ],
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::TARGET_BOUNDS;
    use crate::target;
    use glam::DVec4;
    use h4_core::{FkSettings, Params, SlicePlane, WorkspaceSlice};

    fn robot() -> Robot {
        Robot::new(Params::default()).unwrap()
    }

    fn pose(x: f64, y: f64, z: f64, alpha_deg: f64) -> PlatePose {
        PlatePose::new(DVec3::new(x, y, z), alpha_deg.to_radians())
    }

    fn step(lesson: usize, step: usize) -> &'static LessonStep {
        &LESSONS[lesson].steps[step]
    }

    /// The app's default settings after a step's setup.
    fn set_up(lesson: usize, index: usize) -> Settings {
        let mut s = Settings::default();
        (step(lesson, index).setup)(&mut s);
        s
    }

    /// What the app draws in kinematic mode: the target's configuration when the target can
    /// be reached (`target::solve`, as the app does), otherwise `previous`.
    fn drawn(robot: &Robot, settings: &Settings, previous: &Configuration) -> Configuration {
        match target::solve(robot, settings.target, settings.working_mode) {
            Ok(s) => robot.configuration(s.theta, &s.pose),
            Err(_) => *previous,
        }
    }

    /// The configuration drawn right after a step's setup; its target must be reachable.
    fn drawn_after_setup(robot: &Robot, settings: &Settings) -> Configuration {
        let solved = target::solve(robot, settings.target, settings.working_mode);
        let solved = solved.unwrap_or_else(|e| panic!("setup target unreachable: {e}"));
        robot.configuration(solved.theta, &solved.pose)
    }

    fn check(
        task: &LessonTask,
        robot: &Robot,
        configuration: &Configuration,
        settings: &Settings,
        assembly_mode_count: Option<usize>,
    ) -> TaskStatus {
        (task.check)(&LessonState {
            robot,
            configuration,
            settings,
            assembly_mode_count,
        })
    }

    /// Every distinct plate pose that closes eq. 1 for θ: Newton–Raphson from a grid of
    /// starting poses, α compared modulo 360°.
    fn assembly_poses(robot: &Robot, theta: DVec4) -> Vec<PlatePose> {
        let settings = FkSettings {
            max_iterations: 60,
            ..FkSettings::default()
        };
        let tau = std::f64::consts::TAU;
        let mut found: Vec<PlatePose> = Vec::new();
        for ix in -2..=2 {
            for iy in -2..=2 {
                for iz in -6..=6 {
                    for ia in -4..=4 {
                        let guess = pose(
                            0.15 * f64::from(ix),
                            0.15 * f64::from(iy),
                            0.15 * f64::from(iz),
                            40.0 * f64::from(ia),
                        );
                        let Ok(p) = robot.forward_kinematics(theta, &guess, &settings) else {
                            continue;
                        };
                        let p = PlatePose::new(p.position, p.alpha_rad.rem_euclid(tau));
                        let same = |q: &PlatePose| {
                            let da = (q.alpha_rad - p.alpha_rad).rem_euclid(tau);
                            (q.position - p.position).length() < 1e-6 && da.min(tau - da) < 1e-6
                        };
                        if !found.iter().any(same) {
                            found.push(p);
                        }
                    }
                }
            }
        }
        found
    }

    /// How to do a task: what the student changes, and the assembly-mode count the app would
    /// then report (computed here from the drawn motor angles when the view is on).
    struct Witness {
        lesson: usize,
        step: usize,
        apply: fn(&mut Settings),
        /// Whether the task depends on the target pose (then its neighbourhood is tried too).
        by_pose: bool,
    }

    fn set_target(s: &mut Settings, p: PlatePose) {
        s.target = p;
    }

    /// One witness per task, found by the searches noted with each (each a pose inside the
    /// target bounds that a student can drag to).
    const WITNESSES: &[Witness] = &[
        // Off centre by 0.12 m, turned 35°.
        Witness {
            lesson: 0,
            step: 1,
            apply: |s| set_target(s, pose(0.12, 0.0, -0.52, 35.0)),
            by_pose: true,
        },
        // Straight down at the centre: 68.5° on every arm at z = −0.68 m.
        Witness {
            lesson: 1,
            step: 1,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.68, 0.0)),
            by_pose: true,
        },
        // Far down at the centre: C_i is more than L + M from every motor.
        Witness {
            lesson: 1,
            step: 2,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.95, 0.0)),
            by_pose: true,
        },
        Witness {
            lesson: 2,
            step: 1,
            apply: |s| s.working_mode = WorkingMode::from_index(0b0100),
            by_pose: false,
        },
        Witness {
            lesson: 3,
            step: 1,
            apply: |s| s.views.assembly_modes = true,
            by_pose: false,
        },
        Witness {
            lesson: 3,
            step: 2,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.52, 95.0)),
            by_pose: true,
        },
        // From a scan at α = 0 (5 mm steps): leg 2 alone folds up near the top, in a band
        // about 0.06 m high and wide; this is near its middle.
        Witness {
            lesson: 4,
            step: 1,
            apply: |s| set_target(s, pose(0.045, 0.045, -0.27, 0.0)),
            by_pose: true,
        },
        Witness {
            lesson: 4,
            step: 2,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.52, 68.0)),
            by_pose: true,
        },
        Witness {
            lesson: 5,
            step: 0,
            apply: |s| set_target(s, pose(0.4, 0.0, -0.52, 0.0)),
            by_pose: true,
        },
        Witness {
            lesson: 5,
            step: 1,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.52, 65.0)),
            by_pose: true,
        },
        Witness {
            lesson: 5,
            step: 2,
            apply: |s| set_target(s, pose(0.0, 0.0, -0.52, 78.0)),
            by_pose: true,
        },
    ];

    /// The state a student reaches from a step's setup by `change`: status of the task.
    fn status_after(
        robot: &Robot,
        lesson: usize,
        index: usize,
        change: impl Fn(&mut Settings),
    ) -> TaskStatus {
        let task = step(lesson, index).task.unwrap();
        let mut settings = set_up(lesson, index);
        let before = drawn_after_setup(robot, &settings);
        change(&mut settings);
        let now = drawn(robot, &settings, &before);
        let count = settings
            .views
            .assembly_modes
            .then(|| assembly_poses(robot, now.theta).len());
        check(&task, robot, &now, &settings, count)
    }

    #[test]
    fn every_lesson_has_two_to_four_steps_and_a_task() {
        assert_eq!(LESSONS.len(), 6);
        for lesson in LESSONS {
            assert!((2..=4).contains(&lesson.steps.len()), "{}", lesson.title);
            assert!(
                lesson.steps.iter().any(|s| s.task.is_some()),
                "{}",
                lesson.title
            );
        }
    }

    #[test]
    fn every_task_has_a_witness_and_every_witness_a_task() {
        for (l, lesson) in LESSONS.iter().enumerate() {
            for (s, st) in lesson.steps.iter().enumerate() {
                let witnessed = WITNESSES.iter().any(|w| w.lesson == l && w.step == s);
                assert_eq!(st.task.is_some(), witnessed, "lesson {l} step {s}");
            }
        }
    }

    #[test]
    fn texts_are_short_enough_for_a_projector() {
        for lesson in LESSONS {
            assert!(!lesson.title.is_empty());
            for st in lesson.steps {
                let words = st.text.split_whitespace().count();
                assert!((10..=60).contains(&words), "{words} words: {}", st.text);
                if let Some(t) = st.task {
                    for line in [t.prompt, t.hint, t.success] {
                        let words = line.split_whitespace().count();
                        assert!((3..=40).contains(&words), "{words} words: {line}");
                    }
                }
            }
        }
    }

    /// Every text of the lessons, with its place.
    fn all_texts() -> Vec<(usize, usize, &'static str)> {
        let mut out = Vec::new();
        for (l, lesson) in LESSONS.iter().enumerate() {
            out.push((l, 0, lesson.title));
            for (s, st) in lesson.steps.iter().enumerate() {
                out.push((l, s, st.text));
                if let Some(t) = st.task {
                    out.extend([(l, s, t.prompt), (l, s, t.hint), (l, s, t.success)]);
                }
            }
        }
        out
    }

    /// The paper's kinematics equations are (1) closure, (2) IK and (3) the joints' velocity
    /// through J; no text may cite another.
    #[test]
    fn equation_numbers_are_the_papers_kinematics_ones() {
        for (l, s, text) in all_texts() {
            let lower = text.to_lowercase();
            for (i, _) in lower.match_indices("eq. ") {
                let n: String = lower[i + 4..]
                    .chars()
                    .take_while(char::is_ascii_digit)
                    .collect();
                assert!(
                    ["1", "2", "3"].contains(&n.as_str()),
                    "lesson {l} step {s}: eq. {n}"
                );
            }
        }
    }

    #[test]
    fn lesson_step_finds_steps_and_nothing_else() {
        let p = |lesson, step| LessonProgress { lesson, step };
        let (lesson, first) = lesson_step(p(0, 0)).unwrap();
        assert_eq!(lesson.title, LESSONS[0].title);
        assert_eq!(first.text, LESSONS[0].steps[0].text);
        let last = LESSONS.len() - 1;
        let steps = LESSONS[last].steps.len();
        assert!(lesson_step(p(last, steps - 1)).is_some());
        assert!(lesson_step(p(last, steps)).is_none());
        assert!(lesson_step(p(LESSONS.len(), 0)).is_none());
        assert!(lesson_step(p(usize::MAX, usize::MAX)).is_none());
    }

    #[test]
    fn stale_progress_is_clamped_to_a_step_that_exists() {
        let p = |lesson, step| LessonProgress { lesson, step };
        assert_eq!(clamp_progress(p(1, 1)), Some(p(1, 1)));
        let steps = LESSONS[1].steps.len();
        assert_eq!(clamp_progress(p(1, 99)), Some(p(1, steps - 1)));
        assert_eq!(clamp_progress(p(1, usize::MAX)), Some(p(1, steps - 1)));
        assert_eq!(clamp_progress(p(LESSONS.len(), 0)), None);
        assert_eq!(clamp_progress(p(usize::MAX, 0)), None);
        for l in 0..LESSONS.len() {
            for s in [0, 1, 7, usize::MAX] {
                if let Some(c) = clamp_progress(p(l, s)) {
                    assert!(lesson_step(c).is_some());
                }
            }
        }
    }

    #[test]
    fn next_and_previous_stay_inside_a_lesson() {
        let p = |lesson, step| LessonProgress { lesson, step };
        assert_eq!(next_step(p(0, 0)), Some(p(0, 1)));
        assert_eq!(previous_step(p(0, 1)), Some(p(0, 0)));
        assert_eq!(previous_step(p(0, 0)), None);
        let steps = LESSONS[0].steps.len();
        assert_eq!(next_step(p(0, steps - 1)), None);
        assert_eq!(next_step(p(0, usize::MAX)), None);
        assert_eq!(next_step(p(LESSONS.len(), 0)), None);
        assert_eq!(previous_step(p(LESSONS.len(), 1)), None);
    }

    #[test]
    fn every_setup_is_a_reachable_kinematic_scene() {
        let robot = robot();
        assert_eq!(HOME, robot.params().geometry.home);
        for (l, lesson) in LESSONS.iter().enumerate() {
            for s in 0..lesson.steps.len() {
                let settings = set_up(l, s);
                assert_eq!(settings.mode, Mode::Kinematic, "lesson {l} step {s}");
                assert_eq!(settings.working_mode, WorkingMode::ELBOW_OUT);
                assert_eq!(
                    settings.clone().sanitized(),
                    settings,
                    "lesson {l} step {s}"
                );
                let c = drawn_after_setup(&robot, &settings);
                assert_eq!(c.pose, settings.target);
            }
        }
    }

    /// Right after its setup no task is done, even if the app has counted the assembly modes.
    #[test]
    fn no_task_is_done_right_after_its_setup() {
        let robot = robot();
        for (l, lesson) in LESSONS.iter().enumerate() {
            for (s, st) in lesson.steps.iter().enumerate() {
                let Some(task) = st.task else { continue };
                let settings = set_up(l, s);
                let c = drawn_after_setup(&robot, &settings);
                for count in [None, Some(assembly_poses(&robot, c.theta).len())] {
                    let status = check(&task, &robot, &c, &settings, count);
                    assert_ne!(status, TaskStatus::Correct, "lesson {l} step {s}");
                }
            }
        }
    }

    /// Each task can be done from its setup, and (for pose tasks) on a region a student can
    /// find by dragging: the whole ±5 mm, ±0.5° neighbourhood of the witness passes too.
    #[test]
    fn every_task_can_be_done_from_its_setup() {
        let robot = robot();
        for w in WITNESSES {
            let mut s = set_up(w.lesson, w.step);
            (w.apply)(&mut s);
            assert_eq!(
                TARGET_BOUNDS.clamp(s.target, HOME),
                s.target,
                "out of bounds"
            );
            let status = status_after(&robot, w.lesson, w.step, w.apply);
            assert_eq!(
                status,
                TaskStatus::Correct,
                "lesson {} step {}",
                w.lesson,
                w.step
            );
            if !w.by_pose {
                continue;
            }
            let centre = s.target;
            for i in 0..81 {
                let d = |k: u32| f64::from((i / 3_u32.pow(k)) % 3) - 1.0;
                let near = PlatePose::new(
                    centre.position + 0.005 * DVec3::new(d(0), d(1), d(2)),
                    centre.alpha_rad + 0.5_f64.to_radians() * d(3),
                );
                let status = status_after(&robot, w.lesson, w.step, |s| s.target = near);
                assert_eq!(
                    status,
                    TaskStatus::Correct,
                    "lesson {} step {} at {near:?}",
                    w.lesson,
                    w.step
                );
            }
        }
    }

    #[test]
    fn the_out_of_reach_task_needs_eq_2_to_fail_not_a_stop() {
        let robot = robot();
        // Straight down at the centre the 90° stop comes a few millimetres before eq. 2 fails.
        let stop = pose(0.0, 0.0, -0.731, 0.0);
        let r = robot.inverse_kinematics(&stop, WorkingMode::ELBOW_OUT);
        assert!(matches!(r, Err(IkError::OutOfRange { .. })), "{r:?}");
        for leg in 0..4 {
            assert!(robot.leg_angle(leg, &stop, Branch::ElbowOut).is_ok());
        }
        let status = status_after(&robot, 1, 2, |s| s.target = stop);
        assert!(matches!(status, TaskStatus::Feedback(_)), "{status:?}");
    }

    #[test]
    fn the_serial_task_wants_leg_2_alone() {
        let robot = robot();
        // At the top of the centre line all four margins are equal (0.216 at z = −0.21 m).
        let status = status_after(&robot, 4, 1, |s| s.target = pose(0.0, 0.0, -0.21, 0.0));
        assert!(matches!(status, TaskStatus::Feedback(_)), "{status:?}");
    }

    #[test]
    fn the_assembly_task_needs_the_view_and_a_count() {
        let robot = robot();
        let task = step(3, 1).task.unwrap();
        let mut s = set_up(3, 1);
        let c = drawn_after_setup(&robot, &s);
        s.views.assembly_modes = true;
        assert_eq!(check(&task, &robot, &c, &s, None), TaskStatus::NotYet);
        assert_eq!(check(&task, &robot, &c, &s, Some(1)), TaskStatus::NotYet);
        assert_eq!(check(&task, &robot, &c, &s, Some(4)), TaskStatus::Correct);
    }

    /// "Wherever the robot can go from home, a mode with any leg elbow in breaks a stop": a
    /// scan of the target bounds (0.05 m, 15°) finds no pose reachable from home in any of
    /// the 15 other working modes. (A finer scan, 0.02 m and 10°, found none either.)
    #[test]
    fn only_elbow_out_fits_inside_the_stops() {
        let robot = robot();
        let limits = &robot.params().limits;
        let inside = |a: f64| (limits.arm_min_rad..=limits.arm_max_rad).contains(&a);
        for ix in 0..=24 {
            for iy in 0..=24 {
                for iz in 0..=20 {
                    for ia in -12..12 {
                        let p = pose(
                            -0.6 + 0.05 * f64::from(ix),
                            -0.6 + 0.05 * f64::from(iy),
                            -1.0 + 0.05 * f64::from(iz),
                            15.0 * f64::from(ia),
                        );
                        let fits = |leg: usize, b: Branch| {
                            robot.leg_angle(leg, &p, b).map(inside).unwrap_or(false)
                        };
                        let inn: [bool; 4] = std::array::from_fn(|i| fits(i, Branch::ElbowIn));
                        let out: [bool; 4] = std::array::from_fn(|i| fits(i, Branch::ElbowOut));
                        for m in 1..16_u8 {
                            let ok = (0..4).all(|i| if m >> i & 1 == 1 { inn[i] } else { out[i] });
                            if !ok {
                                continue;
                            }
                            let mode = WorkingMode::from_index(m);
                            let theta = robot.inverse_kinematics(&p, mode).unwrap();
                            assert_ne!(
                                robot.assembly_side(theta, &p),
                                AssemblySide::Home,
                                "mode {m} at {p:?}"
                            );
                        }
                    }
                }
            }
        }
        // Other modes do fit the stops with the plate flipped over near the motors, a pose the
        // robot cannot get to from home: the scan above must tell these apart.
        let flipped = pose(0.0, 0.0, -0.08, 180.0);
        let theta = robot
            .inverse_kinematics(&flipped, WorkingMode::from_index(0b0001))
            .unwrap();
        assert_ne!(robot.assembly_side(theta, &flipped), AssemblySide::Home);
    }

    /// "The stops end the workspace before any leg gets there": over the poses reachable from
    /// home inside the stops, the smallest serial margin stays well above 0 (scan of 0.025 m
    /// and 10°; a finer one gave 0.16).
    #[test]
    fn the_stops_keep_every_leg_off_its_serial_singularity() {
        let robot = robot();
        let mut smallest = f64::INFINITY;
        for ix in 0..=48 {
            for iy in 0..=48 {
                for iz in 0..=40 {
                    for ia in -18..18 {
                        let p = pose(
                            -0.6 + 0.025 * f64::from(ix),
                            -0.6 + 0.025 * f64::from(iy),
                            -1.0 + 0.025 * f64::from(iz),
                            10.0 * f64::from(ia),
                        );
                        let Ok(theta) = robot.inverse_kinematics(&p, WorkingMode::ELBOW_OUT) else {
                            continue;
                        };
                        let m = robot
                            .configuration(theta, &p)
                            .singularity_measures()
                            .min_serial_margin();
                        if m < smallest && robot.assembly_side(theta, &p) == AssemblySide::Home {
                            smallest = m;
                        }
                    }
                }
            }
        }
        assert!(smallest > 0.1 && smallest < 0.3, "{smallest}");
    }

    fn fmt(value: f64, decimals: usize) -> String {
        format!("{value:.decimals$}").replace('-', "−")
    }

    /// Numbers written in the texts (with a leading "−" when negative), each with the same
    /// number computed from the core or from a check's threshold.
    fn verified_numbers() -> Vec<(&'static str, String)> {
        let robot = robot();
        let g = &robot.params().geometry;
        let l = &robot.params().limits;
        let mode = WorkingMode::ELBOW_OUT;
        let at = |p: &PlatePose| {
            let theta = robot.inverse_kinematics(p, mode).unwrap();
            robot.configuration(theta, p)
        };
        let home = at(&HOME);
        let centre = |alpha_deg: f64| pose(0.0, 0.0, -0.52, alpha_deg);
        let cond = |alpha_deg: f64| at(&centre(alpha_deg)).singularity_measures().cond_a;
        let bisect = |mut lo: f64, mut hi: f64, below: &dyn Fn(f64) -> bool| {
            assert!(below(lo) && !below(hi));
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if below(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };

        // Jacobian at home: first row 0.142·(−1, −1, 1, 1), and those speeds give pure x.
        let j = home.jacobian().unwrap();
        let row = DVec4::new(j.x_axis.x, j.y_axis.x, j.z_axis.x, j.w_axis.x);
        let k = row.w;
        assert!((row - k * DVec4::new(-1.0, -1.0, 1.0, 1.0)).length() < 1e-9);
        let twist = j * DVec4::new(-1.0, -1.0, 1.0, 1.0);
        assert!(twist.y.abs() < 1e-9 && twist.z.abs() < 1e-9 && twist.w.abs() < 1e-9);

        // The parallel singularity at the centre: where det A changes sign.
        let det = |a: f64| at(&centre(a)).a.determinant();
        let det_home_sign = det(0.0).signum();
        let parallel = bisect(80.0, 100.0, &|a| det(a).signum() == det_home_sign);

        // θ = 60° on every arm along the centre line.
        let arm = |z: f64| {
            let c = at(&pose(0.0, 0.0, z, 0.0));
            c.theta.min_element()
        };
        let z_60 = -bisect(0.6, 0.7, &|d| arm(-d) < LOW_ARM_DEG.to_radians());

        // The assembly modes of the home angles.
        let mut modes = assembly_poses(&robot, home.theta);
        modes.sort_by(|a, b| a.position.z.total_cmp(&b.position.z));
        assert_eq!(modes.len(), 4, "{modes:?}");
        for m in &modes {
            assert!(m.position.truncate().length() < 1e-9);
        }
        assert!((modes[0].position.z - HOME.position.z).abs() < 1e-9);
        assert!(modes[0].alpha_rad.abs() < 1e-9);
        let twin = modes[1];
        let side = robot.assembly_side(home.theta, &twin);
        assert_eq!(side, AssemblySide::AcrossParallelSingularity);

        // Workspace slices at the home height.
        let area = |alpha_deg: f64| {
            let slice = WorkspaceSlice::new(
                SlicePlane::Horizontal { z_m: -0.52 },
                alpha_deg.to_radians(),
                mode,
                (-0.6, 0.6),
                (-0.6, 0.6),
                0.005,
            )
            .unwrap()
            .filled(&robot);
            slice.reachable_fraction() * 1.2 * 1.2
        };

        // The turn at the centre is bounded by a rod meeting the other lateral bar.
        let alpha_range = robot.alpha_range(HOME.position, 0.0, mode).unwrap();
        assert!((alpha_range.0 + alpha_range.1).abs() < 1e-3);
        let beyond = centre(alpha_range.1.to_degrees() + 0.2);
        let r = robot.trackable_configuration(&beyond, mode);
        assert!(
            matches!(
                r,
                Err(ReferenceError::Limit(
                    LimitViolation::RodHitsLateralBar { .. }
                ))
            ),
            "{r:?}"
        );

        let witness_target = |lesson: usize, index: usize| {
            let w = WITNESSES
                .iter()
                .find(|w| w.lesson == lesson && w.step == index)
                .unwrap();
            let mut s = set_up(lesson, index);
            (w.apply)(&mut s);
            s.target
        };

        vec![
            ("0.20", fmt(g.motor_radius_m, 2)),
            ("0.26", fmt(g.arm_length_m, 2)),
            ("0.48", fmt(g.rod_length_m, 2)),
            ("0.07", fmt(g.joint_offset_m, 2)),
            ("−0.52", fmt(g.home.position.z, 2)),
            ("36.3", fmt(home.theta.x.to_degrees(), 1)),
            (
                "165.7",
                fmt(
                    robot
                        .leg_angle(2, &HOME, Branch::ElbowIn)
                        .unwrap()
                        .to_degrees(),
                    1,
                ),
            ),
            ("−40", fmt(l.arm_min_rad.to_degrees(), 0)),
            ("90", fmt(l.arm_max_rad.to_degrees(), 0)),
            ("130", fmt((l.arm_max_rad - l.arm_min_rad).to_degrees(), 0)),
            ("45", fmt(l.ball_joint_max_tilt_rad.to_degrees(), 0)),
            ("0.142", fmt(k, 3)),
            ("−1", fmt(row.x / k, 0)),
            ("0.57", fmt(twist.x, 2)),
            ("0.998", fmt(home.serial_margins()[1], 3)),
            ("1.00", fmt(home.serial_margins()[1], 2)),
            ("1.67", fmt(cond(0.0), 2)),
            ("4.76", fmt(cond(60.0), 2)),
            ("14.5", fmt(cond(80.0), 1)),
            ("90.5", fmt(parallel, 1)),
            (
                "61.3",
                fmt(bisect(55.0, 74.0, &|a| cond(a) < COND_ABOVE), 1),
            ),
            ("74.4", fmt(alpha_range.1.to_degrees(), 1)),
            ("180", fmt(twin.alpha_rad.to_degrees(), 0)),
            ("−0.38", fmt(twin.position.z, 2)),
            ("0.08", fmt(modes[2].position.z, 2)),
            ("0.21", fmt(modes[3].position.z, 2)),
            ("0.30", fmt(area(0.0), 2)),
            ("0.26", fmt(area(45.0), 2)),
            ("0.22", fmt(area(70.0), 2)),
            ("0.23", fmt(area(SLICE_TURN_DEG), 2)),
            // Hints in mm, as the Target panel's fields, to the 10 mm (100 mm) they say.
            ("−650", fmt(mm_to(z_60, 10.0), 0)),
            ("−270", fmt(mm_to(witness_target(4, 1).position.z, 10.0), 0)),
            (
                "60",
                fmt(
                    mm_to(witness_target(4, 1).position.truncate().length(), 10.0),
                    0,
                ),
            ),
            ("400", fmt(mm_to(witness_target(5, 0).position.x, 100.0), 0)),
            ("0.1", fmt(OFF_CENTRE_M, 1)),
            ("30", fmt(TURN_DEG, 0)),
            ("60", fmt(LOW_ARM_DEG, 0)),
            ("60", fmt(SLICE_TURN_DEG, 0)),
            ("0.5", fmt(SERIAL_MARGIN_BELOW, 1)),
            ("5", fmt(COND_ABOVE, 0)),
            ("80", fmt(80.0, 0)),
            ("70", fmt(70.0, 0)),
        ]
    }

    /// Decimal numbers in a text, with a "−" directly in front kept; digits that end a name
    /// (D1, B_22, θ̇1) are indices, not numbers.
    fn numbers_in(text: &str) -> Vec<String> {
        let chars: Vec<char> = text.chars().collect();
        let mut out = Vec::new();
        let mut i = 0;
        while i < chars.len() {
            let in_name = i > 0 && {
                let c = chars[i - 1];
                c.is_alphanumeric() || c == '_' || ('\u{300}'..='\u{36f}').contains(&c)
            };
            if in_name && chars[i].is_ascii_digit() {
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            } else if chars[i].is_ascii_digit() {
                let start = i;
                while i < chars.len()
                    && (chars[i].is_ascii_digit()
                        || (chars[i] == '.' && chars.get(i + 1).is_some_and(char::is_ascii_digit)))
                {
                    i += 1;
                }
                let mut n: String = chars[start..i].iter().collect();
                if start > 0 && chars[start - 1] == '−' {
                    n.insert(0, '−');
                }
                out.push(n);
            } else {
                i += 1;
            }
        }
        out
    }

    /// Metres in millimetres, rounded to a multiple of `step_mm`.
    fn mm_to(m: f64, step_mm: f64) -> f64 {
        (m * 1e3 / step_mm).round() * step_mm
    }

    /// Every number in the texts is computed from the core (or is a check's threshold), except
    /// small counts and indices (legs, equations, lessons, 2⁴ = 16).
    #[test]
    fn every_number_in_the_texts_is_verified() {
        let verified = verified_numbers();
        for (token, computed) in &verified {
            assert_eq!(token, computed);
        }
        for (l, s, text) in all_texts() {
            for n in numbers_in(text) {
                let small_index = n.parse::<u32>().is_ok_and(|v| v <= 16);
                let known = verified.iter().any(|(t, _)| *t == n);
                assert!(small_index || known, "lesson {l} step {s}: {n} in {text}");
            }
        }
    }

    #[test]
    fn the_number_scanner_reads_signs_and_decimals() {
        assert_eq!(
            numbers_in("X = (0, 0, −0.52 m, 0), 36.3°; eq. 2. D1–D2, B_22, θ̇1 2⁴"),
            ["0", "0", "−0.52", "0", "36.3", "2", "2"]
        );
    }
}
