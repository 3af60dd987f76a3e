//! What the UI asks for during a frame; applied after the frame by the app.

use crate::presets::Preset;
use crate::settings::Mode;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    Play,
    Pause,
    Step,
    Reset,
    SetMode(Mode),
    /// Controller, gains, saturation or payload changed: applied to the running simulation.
    ApplySettings,
    /// The cycle time changed: the Adept run restarts.
    CycleTimeChanged,
    /// The target moved (typed or dragged); `settled` when the user let go.
    TargetChanged {
        settled: bool,
    },
    Preset(Preset),
    CopyLink,
    ExportCsv,
    ExportJson,
    DismissNotice(usize),
    /// Elbow-in or -out per leg changed.
    SetWorkingMode(h4_core::WorkingMode),
    /// Go to this lesson step (setting its scene up), or close the lesson.
    OpenLesson(Option<crate::settings::LessonProgress>),
    /// Draw this assembly mode (index into the list for the current motor angles) solid.
    PickAssemblyMode(usize),
    /// Play when paused, pause when playing (the Space key).
    TogglePlay,
    /// Enter or leave presentation mode.
    TogglePresentation,
    /// Open or close the help window.
    ToggleHelp,
    /// Open the help window on this control's entry and point at the control.
    ShowControl(crate::help::Control),
    /// Gains, controller and scenario back to the paper's defaults.
    RestoreDefaults,
    /// Make text and widgets bigger (+1), smaller (−1), or back to normal (0).
    Zoom(i8),
    /// Open or close the window comparing the paper's four runs' torques (Fig. 13).
    ToggleFig13,
    /// Open or close the table of this session's runs.
    ToggleRuns,
    /// Pin or unpin a run of the table (by id).
    PinRun(u64),
    /// Remove a run from the table.
    DeleteRun(u64),
    /// Put a run's settings back and start it.
    LoadRun(u64),
    /// Download the runs table as CSV.
    ExportRuns,
    /// Download every run (settings, metrics, signals) as JSON.
    ExportRunsJson,
    /// Overlay a run on the plots, or take it off.
    ToggleOverlay(u64),
    /// Show the recorded run at this instant (s): the live run pauses.
    Scrub(f64),
    /// Play or pause the recording from the timeline's cursor.
    ToggleReplay,
    /// Back from the recording to the live run.
    LeaveReplay,
    /// Open or close the gain map window.
    ToggleGainMap,
    /// Compute a gain map of the spec set in its window (the current scenario).
    StartGainMap,
    /// Stop computing the gain map (the cells done stay).
    CancelGainMap,
    /// Set these gains (a gain map's cell) and run the Adept cycle with them from its start.
    LoadGains(h4_core::Gains),
    /// Search the shortest cycle within the torque limit and the rated speed.
    FindShortestCycle,
    /// Set the cycle time (s) and restart the Adept cycle.
    SetCycleTime(f64),
}
