//! `cfdemSolverVOF study SPEC.toml`: parameter studies. A template case is cloned once per
//! variant (zero-padded folders in the study folder), each clone gets its parameter values
//! (dictionary entries by key path, LIGGGHTS variables), the variants run in parallel jobs,
//! and the declared metrics are collected into one long-format CSV with plots.
//!
//! Everything that can be checked on the template (key paths, value types, empty lists,
//! metrics that read outputs the case does not write) is checked before any variant runs.
//! Re-running a study skips its finished variants; a failed variant is recorded and the
//! others go on; Ctrl-C stops the running variants, which the next run starts again.
//! The format is documented in docs/studies.md.

pub mod case;
pub mod class;
pub mod metrics;
pub mod plot;
pub mod runner;
pub mod spec;
pub mod summary;
pub mod variants;

use cfdem_text::error::{Error, Result};
use std::path::PathBuf;

/// What `cfdemSolverVOF study` is asked to do (the binary parses its command line into it).
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The study spec (TOML; format in docs/studies.md).
    pub spec: PathBuf,
    /// List the variants and their status, run nothing.
    pub list: bool,
    /// Only these variants, e.g. `0,3-5`.
    pub only: Option<String>,
    /// Prepare the clones (mesh not made, nothing run).
    pub prepare_only: bool,
    /// Collect the metrics and plots of the finished variants, run nothing.
    pub report_only: bool,
    /// Variants run at once (default: the spec's `jobs`, else the number of cores).
    pub jobs: Option<usize>,
}

/// Exit status of an interrupted study (as a shell gives for SIGINT).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Runs the study; the exit status: 0, 1 (a variant failed or bad input, reported on
/// stderr) or 130 (interrupted).
pub fn main(a: &Options) -> u8 {
    match run(a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!(
                "\n--> cfdemSolverVOF study: error:\n    {}\n",
                e.to_string().replace('\n', "\n    ")
            );
            1
        }
    }
}

fn run(a: &Options) -> Result<u8> {
    let spec = spec::load(&a.spec)?;
    let all = variants::expand(&spec)?;
    let targets = case::check(&spec)?;
    let selected: Vec<usize> = match &a.only {
        Some(o) => variants::parse_only(o, all.len())?,
        None => (0..all.len()).collect(),
    };
    // A study folder made from another spec would mix variants: refuse.
    for v in &all {
        if let Some(st) = runner::read_status(&spec.output.join(&v.name)) {
            if st.parameters != runner::parameter_map(&spec, v) {
                return Err(Error::input(
                    &spec.file(),
                    "parameter",
                    format!(
                        "the study folder {} holds variant {} made with other parameter values ({:?})",
                        spec.output.display(),
                        v.name,
                        st.parameters
                    ),
                    "remove the study folder, or set another `output` in [study]",
                ));
            }
        }
    }
    let done = |v: &variants::Variant| {
        runner::read_status(&spec.output.join(&v.name)).is_some_and(|s| s.state == "done")
    };
    if a.list {
        print_list(&spec, &all);
        return Ok(0);
    }
    std::fs::create_dir_all(&spec.output).map_err(|e| {
        Error::Usage(format!(
            "cannot create the study folder {}: {e}",
            spec.output.display()
        ))
    })?;
    let todo: Vec<variants::Variant> = selected
        .iter()
        .map(|&i| all[i].clone())
        .filter(|v| !done(v))
        .collect();
    if a.prepare_only {
        for v in &todo {
            let dir = spec.output.join(&v.name);
            case::prepare_variant(&spec, &targets, v, &dir)?;
            println!("prepared {}", dir.display());
        }
        return Ok(0);
    }
    let mut code = 0;
    if !a.report_only && !todo.is_empty() {
        let jobs = a
            .jobs
            .or(spec.study.jobs)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        eprintln!(
            "study {}: {} variants, {} finished, running {} with {jobs} jobs in {}",
            spec.file(),
            all.len(),
            all.iter().filter(|v| done(v)).count(),
            todo.len(),
            spec.output.display()
        );
        runner::install_interrupt_handler();
        runner::run_setup(&spec)?;
        let outcomes = runner::run_all(&spec, &targets, &todo, jobs);
        let failed: Vec<String> = outcomes
            .iter()
            .filter_map(|(i, o)| match o {
                runner::Outcome::Failed(e) => Some(format!(
                    "{}: {}",
                    all[*i].name,
                    e.lines().next().unwrap_or("")
                )),
                _ => None,
            })
            .collect();
        if !failed.is_empty() {
            eprintln!(
                "study: {} variant(s) failed (errors in variants.csv):\n  {}",
                failed.len(),
                failed.join("\n  ")
            );
            code = 1;
        }
        if runner::interrupted() {
            eprintln!(
                "study: interrupted; run the same command again to finish the missing variants"
            );
            code = EXIT_INTERRUPTED;
        }
    }
    report(&spec, &all)?;
    Ok(code)
}

/// Writes study.csv, variants.csv and the plots of the finished variants.
fn report(spec: &spec::Spec, all: &[variants::Variant]) -> Result<()> {
    let (rows, warnings) = metrics::gather(spec, all);
    for w in &warnings {
        eprintln!("study: warning: {w}");
    }
    let write = |name: &str, text: String| {
        let p = spec.output.join(name);
        cfdem_text::atomic::write_text_atomically(&p, &text)?;
        Ok::<_, Error>(p)
    };
    std::fs::create_dir_all(&spec.output)
        .map_err(|e| Error::Usage(format!("cannot create {}: {e}", spec.output.display())))?;
    let csv = write("study.csv", metrics::csv(spec, all, &rows))?;
    write("variants.csv", metrics::variants_csv(spec, all))?;
    let md = write("summary.md", summary::markdown(spec, all, &rows))?;
    let finished = all
        .iter()
        .filter(|v| {
            runner::read_status(&spec.output.join(&v.name)).is_some_and(|s| s.state == "done")
        })
        .count();
    println!(
        "study: {finished}/{} variants finished; metrics in {}, table in {}",
        all.len(),
        csv.display(),
        md.display()
    );
    for p in &spec.plots {
        match plot::draw(spec, p, all, &rows) {
            Ok(()) => println!("study: plot {}", spec.output.join(&p.file).display()),
            Err(e) => eprintln!("study: warning: plot {}: {e}", p.file),
        }
    }
    Ok(())
}

fn print_list(spec: &spec::Spec, all: &[variants::Variant]) {
    use std::io::Write;
    let names: Vec<&str> = spec
        .parameters
        .iter()
        .map(|(p, _)| p.name.as_str())
        .collect();
    // written, not println!: a reader that stops early (`--list | head`) closes the pipe,
    // and the list then ends quietly instead of panicking
    let mut out = std::io::stdout().lock();
    let mut lines = vec![format!(
        "{:<8} {:<10} {}",
        "variant",
        "status",
        names.join("  ")
    )];
    for v in all {
        let state = runner::read_status(&spec.output.join(&v.name))
            .map(|s| {
                if s.state == "running" {
                    "pending".to_string()
                } else {
                    s.state
                }
            })
            .unwrap_or_else(|| "pending".into());
        let vals: Vec<String> = v.values.iter().map(|x| x.label()).collect();
        lines.push(format!("{:<8} {:<10} {}", v.name, state, vals.join("  ")));
    }
    for line in lines {
        if writeln!(out, "{line}").is_err() {
            return;
        }
    }
}
