//! The subcommands.

mod kinematics;
mod min_cycle;
mod paper;
mod run;
mod sweep;
mod workspace;

use std::io::Read;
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
    let cannot_read = || format!("cannot read parameter file {}", path.display());
    let within = || format!("in {}", path.display());
    let bytes = read_at_most(path, Params::MAX_JSON_BYTES + 1).with_context(cannot_read)?;
    if bytes.len() > Params::MAX_JSON_BYTES {
        let max_bytes = Params::MAX_JSON_BYTES;
        return Err(h4_core::ParamsError::TooLong { max_bytes }).with_context(within);
    }
    let text = String::from_utf8(bytes)
        .map_err(|_| anyhow::anyhow!("the file is not UTF-8 text"))
        .with_context(cannot_read)?;
    Params::from_json(&text).with_context(within)
}

/// The file's first `max_bytes` bytes (all of it when shorter): an endless file such as
/// /dev/zero is not read to its end.
fn read_at_most(path: &Path, max_bytes: usize) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(u64::try_from(max_bytes).unwrap_or(u64::MAX))
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}
