//! The command line of `cfdemSolverVOF study` (a module of the binary: the library's
//! [`cfdem_vof::study`] takes the parsed [`cfdem_vof::study::Options`]).

use clap::Parser;
use std::path::PathBuf;

/// Command line of `cfdemSolverVOF study`.
#[derive(Debug, Parser)]
#[command(
    name = "cfdemSolverVOF study",
    about = "Run a parameter study: variants of a template case, metrics into a CSV and plots"
)]
struct Args {
    /// The study spec (TOML; format in docs/studies.md).
    spec: PathBuf,
    /// List the variants and their status, run nothing.
    #[arg(long)]
    list: bool,
    /// Only these variants, e.g. `0,3-5`.
    #[arg(long)]
    only: Option<String>,
    /// Prepare the clones (mesh not made, nothing run).
    #[arg(long)]
    prepare_only: bool,
    /// Collect the metrics and plots of the finished variants, run nothing.
    #[arg(long)]
    report_only: bool,
    /// Variants run at once (default: the spec's `jobs`, else the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
}

/// Parses `args` (`args[0]` = `study`) and runs the study; the exit status: 0, 1 (a variant
/// failed or bad input), 2 (a command-line error) or 130 (interrupted).
pub fn main(args: &[String]) -> u8 {
    let a = match Args::try_parse_from(args) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    cfdem_vof::study::main(&cfdem_vof::study::Options {
        spec: a.spec,
        list: a.list,
        only: a.only,
        prepare_only: a.prepare_only,
        report_only: a.report_only,
        jobs: a.jobs,
    })
}
