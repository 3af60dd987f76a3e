//! The app's help content as data: a tooltip for every control, a glossary of the read-outs,
//! and a short "About the H4" whose sections tie each control to the theory that governs it.
//! The UI renders it; nothing here knows egui.
//!
//! Equation numbers are the paper's (Choi et al., ICRA 2003); the model behind them is
//! `shared/design/h4-model.md`. Texts keep to the glyphs of the app's fonts, subsets of egui's
//! default fonts (`fonts.rs`; a test checks every character): so dX/dt and dθ/dt rather than
//! dotted letters, `A^-1` and `J^T` rather than superscripts, and ω = dθ/dt for a motor speed
//! (θ with a dot in the paper), as in the plots.

/// Every control a user can touch, one variant per control (a group of alike widgets, such as
/// the four legs' working-mode buttons or the plot checkboxes, shares one variant).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Control {
    /// The mode combo: kinematic (IK), dynamic follow-target, dynamic Adept cycle.
    Mode,
    Play,
    Pause,
    Step,
    /// Reset the run to t = 0.
    Reset,
    /// Playback speed slider ("speed ×").
    PlaybackSpeed,
    /// "Loop the cycle".
    Loop,
    /// Adept cycle time Tc.
    CycleTime,
    /// Turn of the plate during the Adept transfer.
    PlateTurn,
    /// The controller combo (PD, PD + FF, Dynamic).
    Controller,
    Kp,
    Kd,
    Kv,
    /// The controller's sample period ΔT.
    SamplePeriod,
    Payload,
    Saturation,
    /// "Runs…": the table of this session's runs.
    Runs,
    /// The Adept cycle's motion law.
    MotionLaw,
    /// Corner rounding of the Adept path.
    CornerRounding,
    /// "Command one sample late" (the controller's computation delay).
    ComputationDelay,
    /// "Model knows the payload" (the dynamic controller's model).
    ModelKnowsPayload,
    /// Any of the four paper-run buttons, Figs. 9–12.
    PaperRun,
    CopyLink,
    RunCsv,
    ParamsJson,
    TargetX,
    TargetY,
    TargetZ,
    TargetAlpha,
    /// "Overlay previous run".
    OverlayPrevious,
    /// The plots' time window.
    PlotWindow,
    /// Reset the 3D camera.
    ResetView,
    Learn,
    /// Any of the four "Leg i: out/in" buttons.
    LegWorkingMode,
    AllOut,
    AllIn,
    /// "Show the workspace slice through the target".
    ShowWorkspace,
    /// "Show velocity and force ellipsoids at the tool".
    ShowEllipsoids,
    /// "Show every assembly mode (forward kinematics)".
    ShowAssemblyModes,
    /// The "Velocity model: A, B and J" header.
    ShowJacobian,
    /// One entry of the assembly-mode list (drawn solid when picked).
    AssemblyModePick,
    /// Gains, controller and scenario back to the paper's defaults.
    RestoreDefaults,
    PresentationMode,
    /// The plot presentation mode enlarges.
    PresentedPlot,
    /// Open or close the help window.
    Help,
    /// Simulated time between the rows of the run CSV.
    CsvInterval,
    /// Text size "−".
    TextSmaller,
    /// Text size "+".
    TextLarger,
    /// Any of the checkboxes that choose which plots are shown.
    PlotSelection,
    /// The window comparing the motor torques of the paper's four runs.
    Fig13,
    /// The x–z path plot: desired and actual plate path (the paper's panels (d)).
    PathPlot,
    /// Error magnification of the x–z path plot.
    PathErrorScale,
    /// Show or hide the controls panel.
    ControlsPanel,
    /// Show or hide the side panel (metrics or kinematics, by mode).
    SidePanel,
    /// Play or pause the recording (the timeline).
    Replay,
    /// The timeline's slider: the recorded instant shown.
    Timeline,
    /// The recording's playback speed.
    ReplaySpeed,
    /// The desired robot as a ghost, the actual one with its error magnified.
    DesiredGhost,
    /// The gain map window.
    GainMap,
    /// "Shortest Tc": the shortest cycle within the drive's limits.
    ShortestCycle,
    /// The payload's own inertia about the vertical.
    PayloadInertia,
}

impl Control {
    /// Every control, in declaration order (`ALL[i] as usize == i`, checked by a test).
    #[cfg_attr(not(test), allow(dead_code))] // only the tests walk every control
    pub const ALL: [Self; 61] = [
        Self::Mode,
        Self::Play,
        Self::Pause,
        Self::Step,
        Self::Reset,
        Self::PlaybackSpeed,
        Self::Loop,
        Self::CycleTime,
        Self::PlateTurn,
        Self::Controller,
        Self::Kp,
        Self::Kd,
        Self::Kv,
        Self::SamplePeriod,
        Self::Payload,
        Self::Saturation,
        Self::Runs,
        Self::MotionLaw,
        Self::CornerRounding,
        Self::ComputationDelay,
        Self::ModelKnowsPayload,
        Self::PaperRun,
        Self::CopyLink,
        Self::RunCsv,
        Self::ParamsJson,
        Self::TargetX,
        Self::TargetY,
        Self::TargetZ,
        Self::TargetAlpha,
        Self::OverlayPrevious,
        Self::PlotWindow,
        Self::ResetView,
        Self::Learn,
        Self::LegWorkingMode,
        Self::AllOut,
        Self::AllIn,
        Self::ShowWorkspace,
        Self::ShowEllipsoids,
        Self::ShowAssemblyModes,
        Self::ShowJacobian,
        Self::AssemblyModePick,
        Self::RestoreDefaults,
        Self::PresentationMode,
        Self::PresentedPlot,
        Self::Help,
        Self::CsvInterval,
        Self::TextSmaller,
        Self::TextLarger,
        Self::PlotSelection,
        Self::Fig13,
        Self::PathPlot,
        Self::PathErrorScale,
        Self::ControlsPanel,
        Self::SidePanel,
        Self::Replay,
        Self::Timeline,
        Self::ReplaySpeed,
        Self::DesiredGhost,
        Self::GainMap,
        Self::ShortestCycle,
        Self::PayloadInertia,
    ];

    /// A short name, as on screen where the control has one ("Kp", "Cycle time").
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Mode => "Mode",
            Self::Play => "Play",
            Self::Pause => "Pause",
            Self::Step => "Step",
            Self::Reset => "Reset",
            Self::PlaybackSpeed => "Speed",
            Self::Loop => "Loop",
            Self::CycleTime => "Cycle time",
            Self::PlateTurn => "Plate turn",
            Self::Controller => "Controller",
            Self::Kp => "Kp",
            Self::Kd => "Kd",
            Self::Kv => "Kv",
            Self::SamplePeriod => "ΔT",
            Self::Payload => "Payload",
            Self::Saturation => "Torque saturation",
            Self::Runs => "Runs table",
            Self::MotionLaw => "Motion law",
            Self::CornerRounding => "Rounded corners",
            Self::ComputationDelay => "One sample late",
            Self::ModelKnowsPayload => "Model knows payload",
            Self::PaperRun => "Paper runs",
            Self::CopyLink => "Copy link",
            Self::RunCsv => "Run CSV",
            Self::ParamsJson => "Params JSON",
            Self::TargetX => "Target x",
            Self::TargetY => "Target y",
            Self::TargetZ => "Target z",
            Self::TargetAlpha => "Target α",
            Self::OverlayPrevious => "Overlay previous run",
            Self::PlotWindow => "Plot window",
            Self::ResetView => "Reset view",
            Self::Learn => "Learn",
            Self::LegWorkingMode => "Leg out/in",
            Self::AllOut => "All out",
            Self::AllIn => "All in",
            Self::ShowWorkspace => "Workspace",
            Self::ShowEllipsoids => "Ellipsoids",
            Self::ShowAssemblyModes => "Assembly modes",
            Self::ShowJacobian => "A, B and J",
            Self::AssemblyModePick => "Pick an assembly mode",
            Self::RestoreDefaults => "Restore defaults",
            Self::PresentationMode => "Presentation mode",
            Self::PresentedPlot => "Presented plot",
            Self::Help => "Help",
            Self::CsvInterval => "CSV interval",
            Self::TextSmaller => "Text −",
            Self::TextLarger => "Text +",
            Self::PlotSelection => "Plots shown",
            Self::Fig13 => "Fig. 13",
            Self::PathPlot => "x–z path",
            Self::PathErrorScale => "Error scale",
            Self::ControlsPanel => "Controls",
            Self::SidePanel => "Side panel",
            Self::Replay => "Replay",
            Self::Timeline => "Timeline",
            Self::ReplaySpeed => "Replay speed",
            Self::DesiredGhost => "Desired ghost",
            Self::GainMap => "Gain map",
            Self::ShortestCycle => "Shortest Tc",
            Self::PayloadInertia => "Payload inertia",
        }
    }

    /// The unit of the number this control sets, as written in its on-screen label ("1/s" for
    /// "Kp (1/s)"), `Some("no unit")` for a number without one, and `None` for a control that
    /// sets no number (a button, checkbox, combo or list entry).
    ///
    /// The rule the tests check: the tooltip of every control with `Some(unit)` contains
    /// `"(unit)"`, e.g. "(1/s)" or "(no unit)"; every tooltip is one or two sentences ending
    /// with a full stop.
    #[must_use]
    #[cfg_attr(not(test), allow(dead_code))] // the rule's data: only the tests read it
    pub fn unit(self) -> Option<&'static str> {
        match self {
            Self::PlaybackSpeed | Self::Kd | Self::PathErrorScale | Self::ReplaySpeed => {
                Some("no unit")
            }
            Self::CycleTime | Self::PlotWindow | Self::Timeline => Some("s"),
            Self::PlateTurn | Self::TargetAlpha => Some("°"),
            Self::Kp => Some("1/s"),
            Self::Kv => Some("N·m·s/rad"),
            Self::SamplePeriod | Self::CsvInterval => Some("ms"),
            Self::Payload => Some("kg"),
            Self::PayloadInertia => Some("kg·m²"),
            Self::TargetX | Self::TargetY | Self::TargetZ => Some("mm"),
            _ => None,
        }
    }

    /// What the control does, in one or two short sentences: its unit and range where it sets
    /// a number, and the paper's equation it enters.
    #[must_use]
    pub fn tooltip(self) -> &'static str {
        match self {
            Self::Mode => "What drives the robot. Kinematic (IK): the plate jumps to the target, no dynamics; Dynamic: controller and motors follow the target or the Adept cycle.",
            Self::Play => "Run the simulation (the Space key plays and pauses).",
            Self::Pause => "Stop the clock; the charts can then be panned and zoomed.",
            Self::Step => "Advance the simulation by 10 ms, then stop.",
            Self::Reset => "Start this run again from t = 0; the old run becomes the faded overlay in the charts.",
            Self::PlaybackSpeed => "Simulated seconds per real second (no unit), 0.01 to 1: 1 is real time. Changes what you see, not the results.",
            Self::Loop => "Repeat the Adept cycle; when off, playback stops after one cycle.",
            Self::CycleTime => "Time Tc of one Adept cycle, S to E and back (s), 0.3 to 1.5. The paper uses 0.84 s, and 0.49 s for its fast run (Fig. 12).",
            Self::PlateTurn => "How far the plate turns, by α, on the way from S to E and back (°), −70 to 70. The paper's cycle has no turn.",
            Self::Controller => "The control law that computes the motor speed command: PD (eq. 7), PD + FF with velocity feed-forward (eq. 8–9), or Dynamic, which adds the model's torques (eq. 10).",
            Self::Kp => "Position gain (1/s): an angle error θd − θ adds Kp·(θd − θ) to the speed command (eq. 7). Paper: 100.",
            Self::Kd => "Speed gain (no unit): a speed error ωd − ω adds Kd·(ωd − ω) to the speed command (eq. 7). Paper: 2.5.",
            Self::Kv => "Gain of the motor driver's speed loop (N·m·s/rad): the torque is τ = Kv·(ω_com − ω) (eq. 6). Paper: 11.",
            Self::SamplePeriod => "Controller sample period ΔT (ms), 0.1 to 20: the command is computed every ΔT and held in between; the feed-forward looks ΔT ahead (eq. 9). Paper: 1 ms.",
            Self::Payload => "Mass carried by the tool (kg), 0 to 2. It adds to the central bar's mass in eq. 4, and the dynamic controller knows it exactly.",
            Self::Runs => "This session's runs side by side: each setting tried with the metrics of its last complete cycle, to pin, load back or export.",
            Self::MotionLaw => "The shape s(τ) of every segment of the cycle: quintic (the paper's), cycloidal, or trapezoidal velocity (a third accelerating). It sets the peak speed and acceleration, hence the torque.",
            Self::CornerRounding => "Share of a move (0 to 20 %) by which the traverse overlaps the lift and the descent: a continuous path with rounded corners. 0 is the paper's sharp path.",
            Self::Saturation => "Clip every motor torque at the motor's maximum, 14 N·m, after eq. 6. The paper's runs were not clipped.",
            Self::ComputationDelay => "The drivers get each command ω_com one sample ΔT late, as if computing it took a whole sample. The paper's controller was on time.",
            Self::ModelKnowsPayload => "Off: the dynamic controller's model of eq. 10 assumes no payload while the plate carries one. The paper's model knew it exactly.",
            Self::PaperRun => "One of the paper's four runs (Figs. 9–12): its controller and Tc, with the paper's gains, no payload and no torque limit.",
            Self::CopyLink => "Copy a web address that opens this scenario as it is now.",
            Self::RunCsv => "Save the recorded run as a CSV table: time, motor angles, errors, speeds, torques and plate pose.",
            Self::ParamsJson => "Save the robot's parameters and this run's settings as a JSON file.",
            Self::TargetX => "Target x of the plate centre in the base frame (mm), −600 to 600.",
            Self::TargetY => "Target y of the plate centre in the base frame (mm), −600 to 600.",
            Self::TargetZ => "Target height z of the plate centre (mm), −1000 to 0: the motors are at 0, home is at −520.",
            Self::TargetAlpha => "Target turn α of the plate about the vertical (°), −180 to 180. Near ±90° lies the parallel singularity.",
            Self::OverlayPrevious => "Draw the previous run faded behind the current one, to compare.",
            Self::PlotWindow => "Width of the charts' time window (s), 0.2 to 20.",
            Self::ResetView => "Put the 3D camera back where it started.",
            Self::Learn => "Short guided lessons on the H4's kinematics, with tasks the app checks.",
            Self::LegWorkingMode => "Flip this leg's elbow between out (the −√ root of eq. 2) and in (the +√ root).",
            Self::AllOut => "Every elbow outward: the working mode the H4 is built in.",
            Self::AllIn => "Every elbow inward (most poses then break the arm stops).",
            Self::ShowWorkspace => "Show where the plate can be held at the target's height and α, in this working mode.",
            Self::ShowEllipsoids => "Show how motor speeds become tool speeds (blue) and motor torques become tool forces (orange), through J.",
            Self::ShowAssemblyModes => "Show every plate pose that closes eq. 1 for the motor angles shown: the assembly modes of the forward kinematics.",
            Self::AssemblyModePick => "Draw this assembly mode solid. Only the one reached from home is where the real robot is.",
            Self::ShowJacobian => "Show the matrices A, B and J of A·dX/dt = B·dθ/dt at the pose shown, live.",
            Self::RestoreDefaults => "Controller, gains, cycle, payload, mode and target as at first start: dynamic control, Kp 100, Kd 2.5, Kv 11, ΔT 1 ms, Tc 0.84 s, saturation on. Camera and layout stay.",
            Self::PresentationMode => "For a projector: larger text, the 3D view and one plot enlarged, the side panels put away.",
            Self::PresentedPlot => "The plot that presentation mode shows enlarged.",
            Self::Help => "Open or close the help: every control and read-out, and the theory behind them.",
            Self::CsvInterval => "Simulated time between the rows of the run CSV (ms), 1 to 100.",
            Self::TextSmaller => "Smaller text and widgets.",
            Self::TextLarger => "Larger text and widgets.",
            Self::PlotSelection => "Show or hide this plot.",
            Self::Fig13 => "Compare the motor torques of the paper's four runs, as in its Fig. 13. The ±5 N·m at 0.84 s holds because the central bar's mass is calibrated to it.",
            Self::PathPlot => "The plate's desired and actual path in the x–z plane, seen from the front, as in the paper's panels (d).",
            Self::ControlsPanel => "Show or hide the controls panel.",
            Self::SidePanel => "Show or hide the side panel: the metrics in the dynamic modes, the kinematics in the kinematic mode.",
            Self::PathErrorScale => "How much the x–z plot and the 3D view's desired ghost magnify the tracking error (no unit): 1, 10, 100 or 1000, so that a tiny error can be seen.",
            Self::Replay => "Play the recorded run back from the timeline's cursor, at the replay speed; Play goes back to the live run.",
            Self::Timeline => "The recorded instant shown (s): drag to move the 3D robot to what it did then; every chart marks it.",
            Self::ReplaySpeed => "Simulated seconds per real second when the recording plays back (no unit), 0.01 to 1.",
            Self::PayloadInertia => "The payload's own inertia about the vertical (kg·m²), 0 to 0.01, added to i_bc in eq. 4: it acts when the plate turns (plate turn α).",
            Self::ShortestCycle => "Find the shortest cycle within the motors' 14 N·m and rated speed, for these gains, law and payload, saturation off (bisection to 1 ms).",
            Self::GainMap => "Run the Adept cycle over a grid of two gains (Kp × Kd, or any two of Kp, Kd, Kv, ΔT) and map max motor error and peak torque; unstable cells are marked, a click runs a cell's gains.",
            Self::DesiredGhost => "Draw where the robot should be (θd, Xd) as a ghost, and the real robot with its error magnified by the error scale, so a lag of a few mrad shows.",
        }
    }
}

/// Controls that only run or show the app: no equation governs them, so no [`Section`] lists
/// them. Every other control is listed by at least one section of [`ABOUT_H4`].
#[cfg_attr(not(test), allow(dead_code))] // only the tests read it
pub const UI_ONLY: &[Control] = &[
    Control::Runs,
    Control::Replay,
    Control::Timeline,
    Control::ReplaySpeed,
    Control::DesiredGhost,
    Control::GainMap,
    Control::ShortestCycle,
    Control::Play,
    Control::Pause,
    Control::Step,
    Control::Reset,
    Control::PlaybackSpeed,
    Control::CopyLink,
    Control::RunCsv,
    Control::ParamsJson,
    Control::OverlayPrevious,
    Control::PlotWindow,
    Control::ResetView,
    Control::Learn,
    Control::PresentationMode,
    Control::PresentedPlot,
    Control::Help,
    Control::CsvInterval,
    Control::TextSmaller,
    Control::TextLarger,
    Control::PlotSelection,
    Control::PathErrorScale,
    Control::ControlsPanel,
    Control::SidePanel,
];

/// A read-out a student meets, and what it means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Term {
    /// As on screen, without its unit.
    pub name: &'static str,
    pub meaning: &'static str,
}

/// The read-outs of the metrics, singularity and kinematics panels, and the symbols of the
/// controls.
pub const GLOSSARY: &[Term] = &[
    Term {
        name: "max |e|",
        meaning: "The largest motor angle error |θd − θ| over the four motors and the cycle (mrad): desired angle minus actual angle.",
    },
    Term {
        name: "RMS e, worst",
        meaning: "The root mean square of the motor angle error over the cycle, for the motor where it is largest (mrad): the typical error, not the peak.",
    },
    Term {
        name: "max plate error",
        meaning: "The largest error of the plate's position, desired minus actual, along x, y or z over the cycle (mm).",
    },
    Term {
        name: "peak torque",
        meaning: "The largest motor torque |τ| over the motors and the cycle (N·m). Red above the motor's maximum, 14 N·m.",
    },
    Term {
        name: "time saturated",
        meaning: "The share of the cycle during which some motor was held at its torque limit (%). Only with torque saturation on.",
    },
    Term {
        name: "peak speed",
        meaning: "The largest motor speed |ω| over the motors and the cycle (rad/s).",
    },
    Term {
        name: "over rated speed",
        meaning: "The share of the cycle during which some motor turned faster than its rated 3.75 rev/s = 23.56 rad/s (%).",
    },
    Term {
        name: "serial margin",
        meaning: "Per leg, the sine of the angle between its rod and its elbow's motion: 1 when perpendicular (best), 0 when aligned. At 0 the leg is at a serial singularity (B_ii = 0): the edge of the workspace, where that motor cannot move the plate.",
    },
    Term {
        name: "parallel margin",
        meaning: "1/cond(A): 1 when the plate is held equally well in every direction, 0 at the parallel singularity (det A = 0). 0.60 at home.",
    },
    Term {
        name: "det A",
        meaning: "The determinant of A in A·dX/dt = B·dθ/dt (m⁵). Zero at the parallel singularity; its sign tells the two sides apart. Its size depends on the unit of length, so compare it only along a path.",
    },
    Term {
        name: "cond(A)",
        meaning: "The condition number of A, with A's rotation column divided by d = 0.07 m (half the central bar) so that it has no unit. 1.67 at home; it grows without bound towards the parallel singularity near α = ±90°.",
    },
    Term {
        name: "near plate roll",
        meaning: "A note shown on the plane y = 0 with α = 0: there a real plate on ball joints could roll about the D1–D2 line. This model cannot show that roll (see its limits).",
    },
    Term {
        name: "working mode",
        meaning: "Which root of eq. 2 each leg uses: elbow out or elbow in. 2 choices for 4 legs make 16 modes; the H4 is built and run with every elbow out.",
    },
    Term {
        name: "assembly mode",
        meaning: "One of the plate poses that close eq. 1 for the same four motor angles. Forward kinematics can find several; only the one reached from home is the real robot.",
    },
    Term {
        name: "velocity ellipsoid",
        meaning: "Every tool velocity that motor speeds of at most 1 rad/s each can give, through J (m/s per rad/s). Long axis: the tool moves fast that way.",
    },
    Term {
        name: "force ellipsoid",
        meaning: "Every force the motors can hold at the tool with torques of at most 1 N·m each (N per N·m). Roughly, it is long where the velocity ellipsoid is short.",
    },
    Term {
        name: "workspace",
        meaning: "Where the plate can be put: every leg has a real root of eq. 2 inside its arm stops, no ball joint or rod breaks a limit, and no singularity is near. The map shows one horizontal slice.",
    },
    Term {
        name: "ΔT",
        meaning: "The controller's sample period: it reads the motors and sends a new speed command every ΔT (1 ms in the paper).",
    },
    Term {
        name: "Tc",
        meaning: "The Adept cycle time: S to E and back, with a 0.02 s wait at each end (0.84 s in the paper, 0.49 s in its fast run).",
    },
    Term {
        name: "θd, ωd",
        meaning: "The desired motor angle and speed, from the planned plate path through the inverse kinematics. θ and ω = dθ/dt are the actual ones.",
    },
];

/// What a read-out means: the glossary entry whose name is `label` up to its unit in
/// parentheses ("peak torque (N·m)" finds "peak torque").
pub fn meaning(label: &str) -> Option<&'static str> {
    let name = label.split(" (").next().unwrap_or(label).trim();
    GLOSSARY.iter().find(|t| t.name == name).map(|t| t.meaning)
}

/// One topic of the help: a few sentences, its equations, and the controls it governs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Section {
    pub title: &'static str,
    pub body: &'static str,
    /// One equation per string, in readable Unicode, with the paper's number where it has one.
    pub equations: &'static [&'static str],
    /// The controls this topic governs.
    pub controls: &'static [Control],
}

/// "About the H4": the robot, its parts, then kinematics, dynamics, drive and the three control
/// laws of the paper, and its benchmark path.
pub const ABOUT_H4: &[Section] = &[
    Section {
        title: "The H4 robot",
        body: "H4 is a parallel robot with four degrees of freedom: three translations and one turn about the vertical, made for fast pick-and-place. Its four motors stay on the fixed base and each drives the plate through its own arm and rods, so the moving parts are light. It comes from LIRMM (Montpellier), Tohoku University and Toyoda Machine Works: Choi et al., ICRA 2003.",
        equations: &["X = (x, y, z, α)"],
        controls: &[],
    },
    Section {
        title: "Its parts",
        body: "Base: four direct-drive motors (14 N·m, 3.75 rev/s), their axes horizontal, neighbouring ones at 90°. Arms: one 0.26 m aluminium tube per motor, with 130° between its stops. Rods: eight 0.48 m rods, two per arm forming a parallelogram, on ball joints. Traveling plate: two lateral bars, each carried by two legs, joined by two vertical hinges to a central bar that turns by α and carries the tool.",
        equations: &[],
        controls: &[Control::Payload, Control::PayloadInertia],
    },
    Section {
        title: "Inverse kinematics",
        body: "From the plate pose X to the motor angles θ, one leg at a time: the rod of length M must join the elbow B_i to its point C_i on the plate (eq. 1). λ, ρ, μ are C_i in motor i's frame, L is the arm length. The ± gives each leg two roots: elbow out (−, the H4's working mode; 36.3° at home) or elbow in (+). No real root: out of reach.",
        equations: &[
            "|B_i C_i|² = M²   (eq. 1)",
            "θ_i = 2·atan((−μ ± √(μ² + λ² − W²)) / (λ + W))   (eq. 2)",
            "W = (L² − M² + λ² + ρ² + μ²) / (2L)",
        ],
        controls: &[
            Control::Mode,
            Control::TargetX,
            Control::TargetY,
            Control::TargetZ,
            Control::TargetAlpha,
            Control::LegWorkingMode,
            Control::AllOut,
            Control::AllIn,
            Control::ShowWorkspace,
        ],
    },
    Section {
        title: "Forward kinematics",
        body: "From the motor angles to the plate pose: no formula is known, so eq. 1 is solved by Newton–Raphson from the last pose (paper §3.3). The same angles can close with several plates, the assembly modes; only the one reached from home is the real robot.",
        equations: &["|C_i(X) − B_i(θ)|² = M² for each leg i   (eq. 1)"],
        controls: &[Control::ShowAssemblyModes, Control::AssemblyModePick],
    },
    Section {
        title: "Velocity model",
        body: "Plate speeds dX/dt and motor speeds dθ/dt are tied by two matrices; J turns motor speeds into plate speeds. B is diagonal: B_ii = 0 when leg i's rod lines up with its elbow's motion, a serial singularity at the workspace edge. det A = 0 is a parallel singularity (here α ≈ ±90°): the plate could move with the motors locked.",
        equations: &["A·dX/dt = B·dθ/dt", "J = A^-1·B", "dX/dt = J·dθ/dt"],
        controls: &[
            Control::ShowJacobian,
            Control::ShowEllipsoids,
            Control::PlateTurn,
            Control::TargetAlpha,
        ],
    },
    Section {
        title: "Dynamic model",
        body: "The paper's simplified model (§4) gives the motor torques τ for a motion: half of each rod's mass goes to its elbow, half to the plate, and the rods are massless. M_bc is the central bar with the payload, M_bl a lateral bar, g gravity; eq. 5 is the same in short. The dynamic controller uses it along the planned path. The simulated robot keeps the rods' spread mass and the arms' weight, so the model is close, not exact.",
        equations: &[
            "τ = (I_va + I_m)·d²θ/dt² + J^T·M_bc·(d²X/dt² − g) + Σk (Tk·J)^T·M_bl·(d²pk/dt² − g)   (eq. 4)",
            "τ = I(θ)·d²θ/dt² + h(θ, dθ/dt)   (eq. 5)",
        ],
        controls: &[Control::Payload, Control::PayloadInertia],
    },
    Section {
        title: "Motor drive",
        body: "The motor drivers run their own speed loop, so the controller sends a speed command ω_com, not a torque. Kv sets how hard the driver pushes against a speed error. The controller runs every ΔT and holds ω_com in between. With saturation on, the torque is clipped at the motor's 14 N·m; the paper's runs were not.",
        equations: &["τ = Kv·(ω_com − ω)   (eq. 6)"],
        controls: &[
            Control::Kv,
            Control::SamplePeriod,
            Control::Saturation,
            Control::ComputationDelay,
        ],
    },
    Section {
        title: "PD control",
        body: "Feedback only: the command grows with the angle error and the speed error. The motors only move once an error has built up, so the robot lags behind the path (Fig. 9).",
        equations: &["ω_com = Kp·(θd − θ) + Kd·(ωd − ω)   (eq. 7)"],
        controls: &[
            Control::Controller,
            Control::Kp,
            Control::Kd,
            Control::PaperRun,
        ],
    },
    Section {
        title: "PD with velocity feed-forward",
        body: "Adds the planned motor speed, taken one sample ahead to make up for the sampling delay. The motors no longer wait for an error: tracking improves a lot (Fig. 10).",
        equations: &[
            "ω_com = ω_ff + Kp·(θd − θ) + Kd·(ωd − ω)   (eq. 8)",
            "ω_ff(t) = ωd(t + ΔT)   (eq. 9)",
        ],
        controls: &[
            Control::Controller,
            Control::SamplePeriod,
            Control::PaperRun,
        ],
    },
    Section {
        title: "Dynamic control",
        body: "Also adds the torque τd that the model (eq. 4) predicts for the planned motion, turned into a speed through Kv. No lag is left to see (Fig. 11). With the short cycle, Tc = 0.49 s, the torques pass the motors' 14 N·m (Figs. 12, 13): a real H4 would saturate.",
        equations: &["ω_com = τd/Kv + ω_ff + Kp·(θd − θ) + Kd·(ωd − ω)   (eq. 10)"],
        controls: &[
            Control::Controller,
            Control::Kv,
            Control::Payload,
            Control::PayloadInertia,
            Control::ModelKnowsPayload,
            Control::PaperRun,
            Control::Fig13,
        ],
    },
    Section {
        title: "The Adept motion",
        body: "The paper's benchmark (§5.1): from S = (−0.15, 0, −0.52) m up 25 mm, across 0.30 m, down to E = (0.15, 0, −0.52) m, and back, with a 0.02 s wait at each end. One cycle takes Tc. The paper's figures plot the motor angle errors, the plate's z error and, in panel (d), the desired and actual path.",
        equations: &["move time = (Tc − 0.04 s) / 2"],
        controls: &[
            Control::Mode,
            Control::CycleTime,
            Control::PlateTurn,
            Control::MotionLaw,
            Control::CornerRounding,
            Control::Loop,
            Control::PaperRun,
            Control::RestoreDefaults,
            Control::Fig13,
            Control::PathPlot,
        ],
    },
];

/// Shown above the core's [`h4_core::MODEL_LIMITS`].
pub const MODEL_LIMITS_INTRO: &str = "Every model leaves things out. Here is what this simulation simplifies, and what that means for what you see:";

#[cfg(test)]
mod tests {
    use super::*;
    use h4_core::{Gains, PAPER_SCENARIOS};

    /// Every text of this module and the core's model limits (the help shows them), named for a
    /// failure message.
    fn all_texts() -> Vec<(String, &'static str)> {
        let mut texts = vec![("MODEL_LIMITS_INTRO".to_owned(), MODEL_LIMITS_INTRO)];
        for c in Control::ALL {
            texts.push((format!("{c:?}.label"), c.label()));
            texts.push((format!("{c:?}.tooltip"), c.tooltip()));
            if let Some(unit) = c.unit() {
                texts.push((format!("{c:?}.unit"), unit));
            }
        }
        for t in GLOSSARY {
            texts.push((format!("GLOSSARY {:?}.name", t.name), t.name));
            texts.push((format!("GLOSSARY {:?}.meaning", t.name), t.meaning));
        }
        for l in &h4_core::MODEL_LIMITS {
            texts.push((format!("MODEL_LIMITS {:?}.title", l.title), l.title));
            texts.push((
                format!("MODEL_LIMITS {:?}.explanation", l.title),
                l.explanation,
            ));
        }
        for s in ABOUT_H4 {
            texts.push((format!("section {:?}.title", s.title), s.title));
            texts.push((format!("section {:?}.body", s.title), s.body));
            for (i, e) in s.equations.iter().enumerate() {
                texts.push((format!("section {:?}.equations[{i}]", s.title), e));
            }
        }
        texts
    }

    /// Characters of `text` that the app's fonts of `family` cannot draw.
    fn missing_glyphs(ctx: &egui::Context, family: &egui::FontFamily, text: &str) -> Vec<char> {
        let font = egui::FontId::new(14.0, family.clone());
        ctx.fonts_mut(|fonts| {
            text.chars()
                .filter(|c| *c != '\n' && !fonts.has_glyph(&font, *c))
                .collect()
        })
    }

    /// A context with the app's fonts loaded, installed as the app installs them (they load in
    /// the first pass). egui itself bundles none here (no `default_fonts`, Cargo.toml).
    fn context_with_fonts() -> egui::Context {
        let ctx = egui::Context::default();
        crate::fonts::install(&ctx);
        ctx.run_ui(egui::RawInput::default(), |_| {})
            .drop_without_applying_deltas();
        ctx
    }

    /// Every text in the proportional font; the equations also in the monospace one (the help
    /// window may draw them in either).
    #[test]
    fn every_character_has_a_glyph_in_the_app_fonts() {
        let ctx = context_with_fonts();
        let proportional = egui::FontFamily::Proportional;
        let monospace = egui::FontFamily::Monospace;
        // Known gaps: the check must see them, or it checks nothing. Egui's full fonts lack
        // these too (Hack, the monospace font, has ⁻, → and the triangles; Ubuntu-Light has
        // none of them).
        for c in ['\u{307}', 'ᵀ', '⁻', '→', '✓', '◀', '▶', 'Ẋ'] {
            let missing = missing_glyphs(&ctx, &proportional, &c.to_string());
            assert_eq!(missing, [c], "{c:?} drawn in the proportional font?");
        }
        for c in ['\u{307}', 'ᵀ', '✓', 'Ẋ'] {
            let missing = missing_glyphs(&ctx, &monospace, &c.to_string());
            assert_eq!(missing, [c], "{c:?} drawn in the monospace font?");
        }
        // What the subsets dropped (both full fonts have Cyrillic and Latin Extended-B): the
        // app's fonts are installed here, not egui's. Cyrillic Zhe and s with comma below, as
        // escapes: scripts/subset-fonts.py keeps every character written in the sources.
        for c in ['\u{416}', '\u{219}'] {
            for family in [&proportional, &monospace] {
                let missing = missing_glyphs(&ctx, family, &c.to_string());
                assert_eq!(missing, [c], "{c:?} drawn in {family:?}: the full fonts?");
            }
        }
        let mut texts: Vec<_> = all_texts()
            .into_iter()
            .map(|(name, text)| (name, text, &proportional))
            .collect();
        for s in ABOUT_H4 {
            for (i, e) in s.equations.iter().enumerate() {
                let name = format!("section {:?}.equations[{i}] (monospace)", s.title);
                texts.push((name, e, &monospace));
            }
        }
        let failures: Vec<String> = texts
            .into_iter()
            .filter_map(|(name, text, family)| {
                let missing = missing_glyphs(&ctx, family, text);
                (!missing.is_empty()).then(|| {
                    let chars: Vec<String> = missing
                        .iter()
                        .map(|c| format!("{c:?} U+{:04X}", u32::from(*c)))
                        .collect();
                    format!("{name}: {}", chars.join(", "))
                })
            })
            .collect();
        assert!(failures.is_empty(), "no glyph:\n{}", failures.join("\n"));
    }

    #[test]
    fn all_lists_every_control_once_in_order() {
        for (i, c) in Control::ALL.into_iter().enumerate() {
            assert_eq!(c as usize, i, "{c:?}");
        }
    }

    #[test]
    fn labels_are_short_and_distinct() {
        for (i, c) in Control::ALL.into_iter().enumerate() {
            let label = c.label();
            assert!(
                !label.is_empty() && label.chars().count() <= 24,
                "{c:?}: {label:?}"
            );
            let earlier = Control::ALL[..i].iter().find(|d| d.label() == label);
            assert!(earlier.is_none(), "{c:?} and {earlier:?} share {label:?}");
        }
    }

    /// The rule of [`Control::unit`]: a control that sets a number names its unit (or "no
    /// unit") in parentheses; every tooltip is one or two short sentences.
    #[test]
    fn every_tooltip_is_short_and_names_its_unit() {
        for c in Control::ALL {
            let tip = c.tooltip();
            assert!(!tip.trim().is_empty(), "{c:?}: empty tooltip");
            assert!(tip.ends_with('.'), "{c:?}: not a sentence: {tip}");
            // A sentence ends with ". " before a capital ("eq. 7", "Fig. 12" do not end one).
            let chars: Vec<char> = tip.chars().collect();
            let sentences = 1 + chars
                .windows(3)
                .filter(|w| w[0] == '.' && w[1] == ' ' && w[2].is_uppercase())
                .count();
            assert!(sentences <= 2, "{c:?}: {sentences} sentences: {tip}");
            assert!(tip.chars().count() <= 200, "{c:?}: too long: {tip}");
            if let Some(unit) = c.unit() {
                assert!(
                    tip.contains(&format!("({unit})")),
                    "{c:?}: tooltip does not name its unit ({unit}): {tip}"
                );
            }
        }
    }

    /// The numbers the tooltips state, against the constants the UI uses.
    #[test]
    fn tooltip_numbers_match_the_app() {
        use crate::settings::REPLAY_SPEEDS;
        use crate::settings::{
            CSV_INTERVAL_RANGE_MS, CYCLE_TIME_RANGE_S, PAYLOAD_RANGE_KG, PLAYBACK_SPEED_RANGE,
            ROTATION_RANGE_DEG, TARGET_BOUNDS,
        };
        let range = |r: &core::ops::RangeInclusive<f64>, unit: fn(f64) -> f64| {
            let f = |v: f64| format!("{}", unit(v)).replace('-', "−");
            format!("{} to {}", f(*r.start()), f(*r.end()))
        };
        let same: fn(f64) -> f64 = |v| v;
        let milli: fn(f64) -> f64 = |v| v * 1e3;
        let g = Gains::PAPER;
        let b = &TARGET_BOUNDS;
        let cases = [
            (
                Control::Step,
                format!("{} ms", crate::runner::STEP_DURATION_S * 1e3),
            ),
            (Control::PlaybackSpeed, range(&PLAYBACK_SPEED_RANGE, same)),
            (
                Control::ReplaySpeed,
                range(
                    &(REPLAY_SPEEDS[0]..=REPLAY_SPEEDS[REPLAY_SPEEDS.len() - 1]),
                    same,
                ),
            ),
            (Control::CycleTime, range(&CYCLE_TIME_RANGE_S, same)),
            (Control::PlateTurn, range(&ROTATION_RANGE_DEG, same)),
            (Control::Payload, range(&PAYLOAD_RANGE_KG, same)),
            (
                Control::PayloadInertia,
                range(&crate::settings::PAYLOAD_INERTIA_RANGE_KGM2, same),
            ),
            (Control::CsvInterval, range(&CSV_INTERVAL_RANGE_MS, same)),
            (Control::TargetX, range(&b.x_m, milli)),
            (Control::TargetY, range(&b.y_m, milli)),
            (Control::TargetZ, range(&b.z_m, milli)),
            (Control::TargetAlpha, range(&b.alpha_rad, f64::to_degrees)),
            (
                Control::SamplePeriod,
                range(&Gains::SAMPLE_PERIOD_RANGE_S, milli),
            ),
            (
                Control::SamplePeriod,
                format!("{} ms", g.sample_period_s * 1e3),
            ),
            (Control::Kp, format!("Paper: {}", g.kp_per_s)),
            (Control::Kd, format!("Paper: {}", g.kd)),
            (Control::Kv, format!("Paper: {}", g.kv_nm_per_rad_s)),
            (Control::RestoreDefaults, format!("Kp {}", g.kp_per_s)),
            (Control::RestoreDefaults, format!("Kd {}", g.kd)),
            (
                Control::RestoreDefaults,
                format!("Kv {}", g.kv_nm_per_rad_s),
            ),
            (
                Control::RestoreDefaults,
                format!("Tc {} s", crate::settings::Settings::default().cycle_time_s),
            ),
            (
                Control::Saturation,
                format!("{} N·m", h4_core::Limits::default().max_torque_nm),
            ),
        ];
        for (c, expected) in cases {
            assert!(
                c.tooltip().contains(&expected),
                "{c:?} should say {expected:?}: {}",
                c.tooltip()
            );
        }
        let defaults = crate::settings::Settings::default();
        assert!(defaults.saturation);
        assert!(Control::RestoreDefaults.tooltip().contains("saturation on"));
        let scales: Vec<String> = crate::settings::PATH_ERROR_SCALES
            .iter()
            .map(ToString::to_string)
            .collect();
        let (last, rest) = scales.split_last().expect("scales");
        let listed = format!("{} or {last}", rest.join(", "));
        let tip = Control::PathErrorScale.tooltip();
        assert!(tip.contains(&listed), "{tip} should list {listed}");
        let tip = Control::PaperRun.tooltip();
        let figures: Vec<u8> = PAPER_SCENARIOS.iter().map(|s| s.figure).collect();
        assert_eq!(figures, [9, 10, 11, 12]);
        assert!(tip.contains("four runs (Figs. 9–12)"), "{tip}");
    }

    /// Each control is tied to the theory that governs it, or declared UI-only: not both.
    #[test]
    fn every_control_is_explained_by_a_section_or_ui_only() {
        for c in Control::ALL {
            let in_sections = ABOUT_H4.iter().any(|s| s.controls.contains(&c));
            let ui_only = UI_ONLY.contains(&c);
            assert!(
                in_sections || ui_only,
                "{c:?} is in no section and not UI-only"
            );
            assert!(
                !(in_sections && ui_only),
                "{c:?} is UI-only yet listed by a section"
            );
        }
    }

    #[test]
    fn sections_and_glossary_are_well_formed() {
        for s in ABOUT_H4 {
            assert!(!s.title.is_empty() && !s.body.is_empty(), "{s:?}");
            for e in s.equations {
                assert_eq!(e.matches('=').count(), 1, "one equation per string: {e}");
                assert_eq!(e.matches('(').count(), e.matches(')').count(), "{e}");
            }
        }
        for t in GLOSSARY {
            assert!(!t.name.is_empty() && t.meaning.ends_with('.'), "{t:?}");
        }
        let names: Vec<&str> = GLOSSARY.iter().map(|t| t.name).collect();
        for (i, n) in names.iter().enumerate() {
            assert!(!names[..i].contains(n), "{n} twice in the glossary");
        }
    }
}
