//! `cfdemSolverVOF`: runs in an OpenFOAM case folder like any OpenFOAM solver
//! (`cfdemSolverVOF [-case DIR]`); `cfdemSolverVOF study SPEC.toml` runs a parameter study;
//! `cfdemSolverVOF check [-case DIR]` runs the preflight check of a coupled case alone.

use std::process::ExitCode;

mod study_cli;

/// A reader that closes our output early (`cfdemSolverVOF check 2>&1 | head`) makes the next
/// print fail, and Rust's print macros panic then. Such a run ends as a C++ OpenFOAM
/// application does on SIGPIPE, quietly with 128 + 13, instead of a panic backtrace.
fn quiet_on_closed_output() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to std") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_closed_output();
    let args: Vec<String> = std::env::args().collect();
    let flag = args.get(1).map(String::as_str);
    let (pre, init) = (
        cfdem_vof::coupling::dem::PREFLIGHT_FLAG,
        cfdem_vof::coupling::dem::INIT_FLAG,
    );
    if flag == Some(pre) || flag == Some(init) {
        // Child process of the LIGGGHTS script check or init run: run the script, exit.
        let script = args.get(2).cloned().unwrap_or_default();
        let code = cfdem_vof::coupling::dem::run_child_body(&script, flag == Some(init));
        std::process::exit(code);
    }
    if flag == Some("study") {
        // Parameter studies: `cfdemSolverVOF study SPEC.toml [options]`
        return ExitCode::from(study_cli::main(&args[1..]));
    }
    if flag == Some("check") {
        // The preflight check alone: `cfdemSolverVOF check [-case DIR]`
        let mut rest = vec![args[0].clone()];
        rest.extend(args[2..].iter().cloned());
        return match cfdem_vof::solver::check(&rest) {
            Ok(true) => ExitCode::SUCCESS,
            Ok(false) => ExitCode::from(2),
            Err(e) => {
                cfdem_vof::foam::flush();
                eprintln!(
                    "\n--> cfdemSolverVOF check: error:\n    {}\n",
                    e.to_string().replace('\n', "\n    ")
                );
                ExitCode::FAILURE
            }
        };
    }
    if args
        .iter()
        .skip(1)
        .any(|a| a == "-version" || a == "--version")
    {
        println!("{}", cfdem_vof::solver::banner());
        return ExitCode::SUCCESS;
    }
    let code = match cfdem_vof::solver::run(&args) {
        Ok(()) => 0,
        Err(e) => {
            cfdem_vof::foam::flush();
            // Every rank of a parallel run reports its error; the others say which they are.
            let rank = cfdem_vof::solver::rank_label(&args);
            eprintln!(
                "\n--> cfdemSolverVOF: error{rank}:\n    {}\n",
                e.to_string().replace('\n', "\n    ")
            );
            1
        }
    };
    // A parallel run ends through MPI (MPI_Finalize, or MPI_Abort after an error)
    cfdem_vof::foam::parallel::exit_if_parallel(code);
    ExitCode::from(code as u8)
}
