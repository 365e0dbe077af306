//! `cfdemSolverVOF`: runs in an OpenFOAM case folder like any OpenFOAM solver
//! (`cfdemSolverVOF [-case DIR]`).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some(cfdem_vof::coupling::dem::PREFLIGHT_FLAG) {
        // Child process of the LIGGGHTS script check: run the script, exit.
        let (script, screen) = (
            args.get(2).cloned().unwrap_or_default(),
            args.get(3).cloned().unwrap_or_default(),
        );
        std::process::exit(cfdem_vof::coupling::dem::run_preflight(&script, &screen));
    }
    if args
        .iter()
        .skip(1)
        .any(|a| a == "-version" || a == "--version")
    {
        println!("{}", cfdem_vof::solver::banner());
        return ExitCode::SUCCESS;
    }
    match cfdem_vof::solver::run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            cfdem_vof::foam::flush();
            eprintln!(
                "\n--> cfdemSolverVOF: error:\n    {}\n",
                e.to_string().replace('\n', "\n    ")
            );
            ExitCode::FAILURE
        }
    }
}
