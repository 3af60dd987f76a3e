//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

#[derive(Debug, Parser)]
#[command(
    name = "h4",
    version,
    about = "Simulator of the H4 parallel robot (Choi et al., ICRA 2003)",
    after_long_help = format!("What the model leaves out:\n\n{}", h4_core::model_limits_text())
)]
pub struct Cli {
    /// Load robot parameters from this JSON file (see `h4 params`).
    #[arg(long, global = true, value_name = "FILE")]
    pub params: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the parameters (defaults, or --params) as JSON.
    Params,
    /// Inverse kinematics: motor angles for a plate pose (metres, degrees).
    Ik {
        #[arg(allow_negative_numbers = true)]
        x_m: f64,
        #[arg(allow_negative_numbers = true)]
        y_m: f64,
        #[arg(allow_negative_numbers = true)]
        z_m: f64,
        #[arg(allow_negative_numbers = true)]
        alpha_deg: f64,
        /// Working mode 0..15: bit i set means leg i+1 elbow-in.
        #[arg(long, default_value_t = 0)]
        mode: u8,
        /// Print the answer as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics: plate pose for four motor angles (degrees).
    Fk {
        #[arg(allow_negative_numbers = true)]
        t1_deg: f64,
        #[arg(allow_negative_numbers = true)]
        t2_deg: f64,
        #[arg(allow_negative_numbers = true)]
        t3_deg: f64,
        #[arg(allow_negative_numbers = true)]
        t4_deg: f64,
        /// List every assembly mode (all plate poses that close the legs), sorted by z, and mark
        /// the one the robot reaches from home.
        #[arg(long)]
        all: bool,
        /// Print the list as JSON (with --all).
        #[arg(long, requires = "all")]
        json: bool,
    },
    /// Run one Adept cycle and report tracking metrics.
    Run(RunArgs),
    /// Run the paper's four scenarios and write Figs. 9–13 as PNG and a metrics table.
    Paper {
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// A slice of the workspace: which plate positions can be held, and how well.
    Workspace(WorkspaceArgs),
    /// Run the Adept cycle over a grid of gains (Kp × Kd × Kv × ΔT) on every core
    ///
    /// Each LIST is comma-separated values (`50,100,200`) or `start:stop:count` (count values
    /// from start to stop inclusive). Rows come kp outermost, then kd, kv, and ΔT innermost;
    /// each has `kp`, `kd`, `kv`, `sample_period_s`, every key of `h4 run --summary-json`, and
    /// `halted`: null, or why the run stopped (its metrics then cover the steps before the halt).
    /// At most 10 000 runs; a gain out of range is refused before any run. The runs share the
    /// cores (rayon); a progress bar shows on stderr when it is a terminal.
    #[command(verbatim_doc_comment)]
    Sweep(SweepArgs),
    /// The shortest Adept cycle time within the motors' torque limit and rated speed
    ///
    /// Saturation off, the paper's gains: bisection to 1 ms over the accepted cycle times
    /// (above the two dwells, at most 10 s), bracketed by a coarse scan, then every cycle time
    /// within 10 ms of the answer is checked, so a limit that is not monotone in Tc there moves
    /// the answer above the last failing one (feasible cycle times below a failing one are
    /// listed in --json, not taken). Prints the answer, the binding constraint (the one the
    /// cycle 1 ms shorter breaks) and the peaks at the answer.
    #[command(name = "min-cycle", verbatim_doc_comment)]
    MinCycle(MinCycleArgs),
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[arg(long, value_enum)]
    pub controller: ControllerArg,
    /// Position gains Kp (1/s): LIST.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub kp: String,
    /// Velocity gains Kd: LIST.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub kd: String,
    /// Driver gains Kv (N·m per rad/s): LIST; default the paper's 11.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub kv: Option<String>,
    /// Controller sample periods ΔT (s): LIST; default 0.001.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub sample_period: Option<String>,
    /// Cycle time Tc (s; at most 10).
    #[arg(long, allow_negative_numbers = true)]
    pub cycle_time: f64,
    /// Clip the driver torque at the motor limit.
    #[arg(long, value_enum, default_value = "off")]
    pub saturation: OnOff,
    /// Print the rows as a JSON array (else a table).
    #[arg(long)]
    pub json: bool,
}

/// Motion law of the Adept cycle's segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LawArg {
    /// s = 10τ³ − 15τ⁴ + 6τ⁵ (the paper's).
    Quintic,
    /// s = τ − sin(2πτ)/2π.
    Cycloidal,
    /// Trapezoidal velocity: constant acceleration for --accel-fraction of each segment.
    Trapezoidal,
}

#[derive(Debug, Args)]
pub struct MinCycleArgs {
    #[arg(long, value_enum)]
    pub controller: ControllerArg,
    #[arg(long, value_enum, default_value = "quintic")]
    pub law: LawArg,
    /// Share of each segment spent accelerating (and as much decelerating) with
    /// `--law trapezoidal`: 0.001..0.5 (default 1/3).
    #[arg(long, allow_negative_numbers = true)]
    pub accel_fraction: Option<f64>,
    /// Torque limit (N·m); default the parameters' limits.max_torque_nm (14).
    #[arg(long, value_name = "NM", allow_negative_numbers = true)]
    pub torque_limit: Option<f64>,
    /// Print the answer as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// Height of a horizontal (x–y) slice (m).
    #[arg(long, allow_negative_numbers = true)]
    pub z: Option<f64>,
    /// Depth of a vertical (x–z) slice (m).
    #[arg(long, allow_negative_numbers = true)]
    pub y: Option<f64>,
    /// Plate rotation α (degrees).
    #[arg(long = "alpha", default_value_t = 0.0, allow_negative_numbers = true)]
    pub alpha_deg: f64,
    /// Grid step (m); the slice spans x, y ∈ [−0.6, 0.6] m and z ∈ [−1, 0] m.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub step: f64,
    /// Working mode 0..15: bit i set means leg i+1 elbow-in.
    #[arg(long, default_value_t = 0)]
    pub mode: u8,
    /// Print every cell as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also draw the slice as a PNG map.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ControllerArg {
    Pd,
    PdFf,
    Dynamic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    On,
    Off,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[arg(long, value_enum, default_value = "dynamic")]
    pub controller: ControllerArg,
    /// Cycle time Tc (s; at most 10).
    #[arg(long, default_value_t = 0.84, allow_negative_numbers = true)]
    pub cycle_time: f64,
    /// Turn of the plate during the transfer (degrees, |turn| < 90; 0 in the paper's cycle): α
    /// goes from 0 at S to this at E and back.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rotation_deg: f64,
    /// Clip the driver torque at the motor limit (limits.max_torque_nm: 14 N·m by default).
    #[arg(long, value_enum, default_value = "off")]
    pub saturation: OnOff,
    /// Position gain Kp (1/s); default from the parameters (paper: 100).
    #[arg(long, allow_negative_numbers = true)]
    pub kp: Option<f64>,
    /// Velocity gain Kd (paper: 2.5).
    #[arg(long, allow_negative_numbers = true)]
    pub kd: Option<f64>,
    /// Driver gain Kv (N·m per rad/s; paper: 11).
    #[arg(long, allow_negative_numbers = true)]
    pub kv: Option<f64>,
    /// Controller sample period ΔT (s; default 0.001).
    #[arg(long, allow_negative_numbers = true)]
    pub sample_period: Option<f64>,
    /// The drivers get each command one controller sample late (computing it takes ΔT).
    #[arg(long)]
    pub late: bool,
    /// The payload (kg) the dynamic controller's model assumes; default: the true one.
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    pub model_payload: Option<f64>,
    /// Fixed plant integration step (s; from 5e-6 up to ΔT, dividing it). Without it the step
    /// is chosen from the dynamics: ΔT when that is stable (1 ms with the paper's gains),
    /// shorter for a stiff servo or friction.
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Write the time series as CSV to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    pub csv: Option<PathBuf>,
    /// Keep every N-th plant step in the CSV (1 keeps all: the torque ripples at ΔT).
    #[arg(long, default_value = "1")]
    pub record_every: std::num::NonZeroUsize,
    /// Write the summary as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    pub summary_json: Option<String>,
}
