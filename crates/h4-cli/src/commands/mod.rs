//! The subcommands.

mod kinematics;
mod min_cycle;
mod paper;
mod run;
mod sweep;
mod workspace;

use std::path::Path;

use anyhow::Context;
use h4_core::Params;

use crate::cli::{Cli, Command};
use crate::output::print_out;

pub fn run(cli: Cli) -> anyhow::Result<()> {
    let params = load_params(cli.params.as_deref())?;
    match cli.command {
        Command::Params => print_out(&params.to_json()),
        Command::Ik {
            x_m,
            y_m,
            z_m,
            alpha_deg,
            mode,
            json,
        } => kinematics::ik(params, [x_m, y_m, z_m, alpha_deg], mode, json),
        Command::Fk {
            t1_deg,
            t2_deg,
            t3_deg,
            t4_deg,
            all,
            json,
        } => {
            let theta_deg = [t1_deg, t2_deg, t3_deg, t4_deg];
            if all {
                kinematics::fk_all(params, theta_deg, json)
            } else {
                kinematics::fk(params, theta_deg)
            }
        }
        Command::Run(args) => run::run(params, &args),
        Command::Paper { out } => paper::paper(&params, &out),
        Command::Workspace(args) => workspace::workspace(params, &args),
        Command::Sweep(args) => sweep::sweep(&params, &args),
        Command::MinCycle(args) => min_cycle::min_cycle(params, &args),
    }
}

fn load_params(path: Option<&Path>) -> anyhow::Result<Params> {
    let Some(path) = path else {
        return Ok(Params::default());
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read parameter file {}", path.display()))?;
    Params::from_json(&text).with_context(|| format!("in {}", path.display()))
}
