//! Keyboard shortcuts: one table, read each frame and listed in the help.

use egui::{Key, Modifiers};

use crate::command::Command;
use crate::presets::Preset;

/// One key and what it does.
#[derive(Clone, Copy, Debug)]
pub struct Shortcut {
    pub key: Key,
    /// How the key is written in the help.
    pub keys: &'static str,
    pub what: &'static str,
    pub command: Command,
}

/// Every single-key shortcut. They act only when no text field has the keyboard.
pub const SHORTCUTS: [Shortcut; 11] = [
    Shortcut {
        key: Key::Space,
        keys: "Space",
        what: "Play or pause",
        command: Command::TogglePlay,
    },
    Shortcut {
        key: Key::R,
        keys: "R",
        what: "Reset the run to its start",
        command: Command::Reset,
    },
    Shortcut {
        key: Key::S,
        keys: "S",
        what: "Step 10 ms",
        command: Command::Step,
    },
    Shortcut {
        key: Key::F,
        keys: "F",
        what: "Presentation mode on or off",
        command: Command::TogglePresentation,
    },
    preset(Key::Num1, "1", 0),
    preset(Key::Num2, "2", 1),
    preset(Key::Num3, "3", 2),
    preset(Key::Num4, "4", 3),
    Shortcut {
        key: Key::Questionmark,
        keys: "?",
        what: "Help",
        command: Command::ToggleHelp,
    },
    Shortcut {
        key: Key::H,
        keys: "H",
        what: "Help",
        command: Command::ToggleHelp,
    },
    Shortcut {
        key: Key::T,
        keys: "T",
        what: "Fig. 13: the paper's four runs' torques",
        command: Command::ToggleFig13,
    },
];

/// Keys that change the text size: Ctrl and +, − or 0. In the browser these are the browser's
/// own zoom, which the app follows; natively the app handles them.
pub const ZOOM_KEYS: &str = "Ctrl + / Ctrl − / Ctrl 0";
/// Leaves presentation mode (it does nothing otherwise).
pub const LEAVE_PRESENTATION_KEY: &str = "Esc";

/// A paper run's key; its description comes from the core's scenario table.
const fn preset(key: Key, keys: &'static str, index: usize) -> Shortcut {
    Shortcut {
        key,
        keys,
        what: "",
        command: Command::Preset(Preset::ALL[index]),
    }
}

impl Shortcut {
    /// What the key does, for the help.
    pub fn description(&self) -> String {
        match self.command {
            Command::Preset(p) => format!("The paper's {} run: {}", p.label(), p.description()),
            _ => self.what.to_owned(),
        }
    }
}

/// The commands of the keys pressed this frame (none while a text field is being edited).
pub fn read(ctx: &egui::Context, presenting: bool) -> Vec<Command> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input_mut(|input| {
        let mut out: Vec<Command> = SHORTCUTS
            .iter()
            .filter(|s| input.consume_key(Modifiers::NONE, s.key))
            .map(|s| s.command)
            .collect();
        if presenting && input.consume_key(Modifiers::NONE, Key::Escape) {
            out.push(Command::TogglePresentation);
        }
        if cfg!(not(target_arch = "wasm32")) {
            for (key, step) in [
                (Key::Plus, 1),
                (Key::Equals, 1),
                (Key::Minus, -1),
                (Key::Num0, 0),
            ] {
                if input.consume_key(Modifiers::COMMAND, key) {
                    out.push(Command::Zoom(step));
                }
            }
        }
        out
    })
}
