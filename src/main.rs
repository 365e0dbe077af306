//! `cfdemSolverVOF`: runs in an OpenFOAM case folder like any OpenFOAM solver
//! (`cfdemSolverVOF [-case DIR]`).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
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
