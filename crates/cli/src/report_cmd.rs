//! `armgym report DIR… [--out DIR]`: the runs under the given folders grouped by experiment
//! and variant, per group and metric n, median, IQM, mean and a 95 % stratified-bootstrap
//! interval beside the thesis's Tables 5.4–5.9 with a verdict: report.md, report.csv,
//! runs.csv, curves/<group>.svg, table_<N>.svg (library: `armgym_sweep::report`).

use crate::error::InputError;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym report`.
#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// Run directories, or folders holding run directories (searched recursively).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder (default: `report/` inside the first DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: &ReportArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let to_err = |e: armgym_sweep::SweepError| -> anyhow::Error {
        if e.is_input() {
            InputError(e.to_string()).into()
        } else {
            e.into()
        }
    };
    let report = armgym_sweep::report::build(&args.dirs).map_err(to_err)?;
    let dest = args
        .out
        .clone()
        .unwrap_or_else(|| args.dirs[0].join("report"));
    let mut command = String::from("armgym report");
    for d in &args.dirs {
        command.push(' ');
        command.push_str(&d.display().to_string());
    }
    if let Some(o) = &args.out {
        command.push_str(&format!(" --out {}", o.display()));
    }
    let files = armgym_sweep::report::write(&report, &dest, &command).map_err(to_err)?;
    for (d, why) in &report.skipped {
        eprintln!("armgym report: left out {}: {why}", d.display());
    }
    let runs: usize = report.groups.iter().map(|g| g.group.runs.len()).sum();
    writeln!(
        out,
        "{} groups, {runs} runs, {} left out; wrote {} files into {}",
        report.groups.len(),
        report.skipped.len(),
        files.len(),
        dest.display()
    )?;
    Ok(())
}
