//! Running the variants: parallel jobs, each in its own clone, with a progress bar, a status
//! file per variant (resume skips finished ones) and Ctrl-C handling (running variants are
//! stopped and left to be re-run).

use super::case::{self, Target};
use super::spec::Spec;
use super::variants::Variant;
use cfdem_text::error::{Error, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The state of a variant, in `<variant>/study.status`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Status {
    /// done, failed or running.
    pub state: String,
    /// Wall time of the run commands, s.
    pub wall_time: f64,
    /// CPU time (user + system) of the run commands and their children, s.
    #[serde(default)]
    pub cpu_time: f64,
    /// The error of a failed variant.
    #[serde(default)]
    pub error: String,
    /// The parameter values the variant was made with.
    pub parameters: BTreeMap<String, String>,
}

/// The name of the status file in a variant folder.
pub const STATUS_FILE: &str = "study.status";

/// The status of the variant in `dir`, if it has one.
pub fn read_status(dir: &Path) -> Option<Status> {
    let text = std::fs::read_to_string(dir.join(STATUS_FILE)).ok()?;
    toml::from_str(&text).ok()
}

fn write_status(dir: &Path, s: &Status) -> Result<()> {
    let text = toml::to_string(s).map_err(|e| Error::Usage(e.to_string()))?;
    cfdem_text::atomic::write_text_atomically(&dir.join(STATUS_FILE), &text)
}

/// The parameter values of `v` by name, as in the status file.
pub fn parameter_map(spec: &Spec, v: &Variant) -> BTreeMap<String, String> {
    spec.parameters
        .iter()
        .zip(&v.values)
        .map(|((p, _), x)| (p.name.clone(), x.label()))
        .collect()
}

/// Set by Ctrl-C (SIGINT/SIGTERM).
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Process groups of the running commands.
static RUNNING: Mutex<Vec<i32>> = Mutex::new(Vec::new());

/// Installs the Ctrl-C handler: stop launching, terminate the running commands.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        let groups = RUNNING.lock().map(|g| g.clone()).unwrap_or_default();
        for pgid in groups {
            // SAFETY: kill(2) on a process group we started; no memory is touched.
            unsafe {
                libc::kill(-pgid, libc::SIGTERM);
            }
        }
    });
}

/// Whether the study was interrupted.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// The run commands: the spec's, or blockMesh / setFields (when the case has their
/// dictionaries) and cfdemSolverVOF.
pub fn run_commands(spec: &Spec) -> Vec<String> {
    if let Some(r) = &spec.study.run {
        return r.clone();
    }
    let case = spec.template.join(&spec.study.case);
    let mut v = Vec::new();
    if case.join("system/blockMeshDict").is_file() {
        v.push("blockMesh".to_string());
    }
    if case.join("system/setFieldsDict").is_file() {
        v.push("setFields".to_string());
    }
    v.push("cfdemSolverVOF".to_string());
    v
}

/// The log file of a command: log.<basename of its first word>.
pub fn log_name(cmd: &str) -> String {
    let first = cmd.split_whitespace().next().unwrap_or("command");
    format!("log.{}", first.rsplit('/').next().unwrap_or(first))
}

/// PATH with this executable's folder first (cfdemSolverVOF, foamCompare of this build).
fn path_env() -> String {
    let exe_dir = std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    let old = std::env::var("PATH").unwrap_or_else(|_| "/usr/bin:/bin".into());
    format!("{}:{old}", exe_dir.display())
}

/// Waits for the child `pid`: its exit status and its CPU time (user + system, with its
/// waited-for descendants), s.
fn wait_with_cpu(pid: i32) -> std::io::Result<(std::process::ExitStatus, f64)> {
    use std::os::unix::process::ExitStatusExt;
    let mut raw = 0;
    // SAFETY: rusage is plain data; all-zero is a valid value.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    loop {
        // SAFETY: wait4 writes the status and the rusage we own; pid is our own child.
        let r = unsafe { libc::wait4(pid, &mut raw, 0, &mut usage) };
        if r == pid {
            break;
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    Ok((
        std::process::ExitStatus::from_raw(raw),
        secs(usage.ru_utime) + secs(usage.ru_stime),
    ))
}

/// Runs `cmd` with bash in `dir`, output to `log`; its CPU time, or the error
/// ([`Error::Usage`], the message recorded in the status file) on failure or interruption.
fn run_command(cmd: &str, dir: &Path, log: &Path) -> Result<f64> {
    use std::os::unix::process::CommandExt;
    let out = std::fs::File::create(log)
        .map_err(|e| Error::Usage(format!("cannot create {}: {e}", log.display())))?;
    let err = out.try_clone().map_err(|e| Error::Usage(e.to_string()))?;
    let mut command = Command::new("bash");
    command
        .arg("-c")
        .arg(cmd)
        .current_dir(dir)
        .env("PATH", path_env())
        .env(
            "WM_PROJECT_DIR",
            std::env::var("WM_PROJECT_DIR").unwrap_or_else(|_| "/usr/share/openfoam".into()),
        )
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .process_group(0);
    // If the study itself is killed (SIGKILL, a lost terminal), its commands must not go on
    // writing into variant folders that the next run re-creates: they get SIGTERM when the
    // study's thread that started them exits.
    // SAFETY: prctl(2) is async-signal-safe and touches no memory of the parent; this runs in
    // the forked child before exec.
    unsafe {
        command.pre_exec(|| {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut guard = RUNNING
        .lock()
        .map_err(|_| Error::Usage("internal: lock poisoned".into()))?;
    if interrupted() {
        return Err(Error::Usage("interrupted".into()));
    }
    let child = command
        .spawn()
        .map_err(|e| Error::Usage(format!("cannot start bash for `{cmd}`: {e}")))?;
    let pid = child.id() as i32;
    guard.push(pid);
    drop(guard);
    // std's Child is not waited for (wait4 reaps it, with its resource usage)
    let status = wait_with_cpu(pid);
    if let Ok(mut g) = RUNNING.lock() {
        g.retain(|p| *p != pid);
    }
    let (status, cpu) = status.map_err(|e| Error::Usage(e.to_string()))?;
    if interrupted() {
        return Err(Error::Usage("interrupted".into()));
    }
    if status.success() {
        return Ok(cpu);
    }
    let text = std::fs::read(log).unwrap_or_default();
    let text = String::from_utf8_lossy(&text);
    let tail: Vec<&str> = text
        .lines()
        .rev()
        .filter(|l| !l.trim().is_empty())
        .take(8)
        .collect();
    let tail: Vec<&str> = tail.into_iter().rev().collect();
    Err(Error::Usage(format!(
        "`{cmd}` failed ({status}); last lines of {}:\n{}",
        log.file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default(),
        tail.join("\n")
    )))
}

/// Runs the study's setup commands once in the study folder (a marker file records it).
pub fn run_setup(spec: &Spec) -> Result<()> {
    if spec.study.setup.is_empty() {
        return Ok(());
    }
    let marker = spec.output.join("setup.done");
    if marker.is_file() {
        return Ok(());
    }
    eprintln!("study: setup in {}", spec.output.display());
    for (k, cmd) in spec.study.setup.iter().enumerate() {
        let log = spec.output.join(format!("log.setup{k}"));
        run_command(cmd, &spec.output, &log).map_err(|e| {
            Error::input(
                &spec.file(),
                &format!("study.setup[{k}]"),
                e.to_string(),
                "fix the setup command (see its log)",
            )
        })?;
    }
    std::fs::write(&marker, "").map_err(|e| Error::Usage(format!("{}: {e}", marker.display())))
}

/// The outcome of one variant.
#[derive(Debug)]
pub enum Outcome {
    /// Ran to its end.
    Done,
    /// A command failed (recorded).
    Failed(String),
    /// Stopped by Ctrl-C (left to be re-run).
    Interrupted,
}

/// Clones, sets up and runs variant `v` in `dir`, writing its status.
fn run_variant(spec: &Spec, targets: &[Vec<Target>], v: &Variant, dir: &Path) -> Outcome {
    let parameters = parameter_map(spec, v);
    let mut status = Status {
        state: "running".into(),
        wall_time: 0.0,
        cpu_time: 0.0,
        error: String::new(),
        parameters,
    };
    let fail = |mut status: Status, e: String| {
        if interrupted() {
            return Outcome::Interrupted;
        }
        status.state = "failed".into();
        status.error = e.clone();
        let _ = write_status(dir, &status);
        Outcome::Failed(e)
    };
    if let Err(e) = case::prepare_variant(spec, targets, v, dir) {
        return fail(status, format!("preparing the clone: {e}"));
    }
    if let Err(e) = write_status(dir, &status) {
        return fail(status, e.to_string());
    }
    let case = dir.join(&spec.study.case);
    let start = Instant::now();
    for cmd in run_commands(spec) {
        match run_command(&cmd, &case, &case.join(log_name(&cmd))) {
            Ok(cpu) => status.cpu_time += cpu,
            Err(e) => {
                status.wall_time = start.elapsed().as_secs_f64();
                return fail(status, e.to_string());
            }
        }
    }
    status.wall_time = start.elapsed().as_secs_f64();
    status.state = "done".into();
    match write_status(dir, &status) {
        Ok(()) => Outcome::Done,
        Err(e) => fail(status, e.to_string()),
    }
}

/// Runs `todo` with `jobs` parallel workers and a progress bar; returns the outcomes.
pub fn run_all(
    spec: &Spec,
    targets: &[Vec<Target>],
    todo: &[Variant],
    jobs: usize,
) -> Vec<(usize, Outcome)> {
    let bar = ProgressBar::new(todo.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} variants (eta {eta})  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let queue: Mutex<std::collections::VecDeque<&Variant>> = Mutex::new(todo.iter().collect());
    let running: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let results: Mutex<Vec<(usize, Outcome)>> = Mutex::new(Vec::new());
    let show = |running: &Vec<String>| {
        if running.is_empty() {
            String::new()
        } else {
            format!("running {}", running.join(" "))
        }
    };
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            s.spawn(|| loop {
                if interrupted() {
                    return;
                }
                let Some(v) = queue.lock().ok().and_then(|mut q| q.pop_front()) else {
                    return;
                };
                if let Ok(mut r) = running.lock() {
                    r.push(v.name.clone());
                    bar.set_message(show(&r));
                }
                let dir: PathBuf = spec.output.join(&v.name);
                let outcome = run_variant(spec, targets, v, &dir);
                if let Ok(mut r) = running.lock() {
                    r.retain(|n| *n != v.name);
                    bar.set_message(show(&r));
                }
                let wall = read_status(&dir).map_or(0.0, |s| s.wall_time);
                let line = match &outcome {
                    Outcome::Done => format!("  {} done ({wall:.1} s)", v.name),
                    Outcome::Failed(e) => {
                        format!("  {} FAILED: {}", v.name, e.lines().next().unwrap_or(""))
                    }
                    Outcome::Interrupted => format!("  {} interrupted", v.name),
                };
                // the bar prints above itself; without a terminal it is hidden: print plainly
                if bar.is_hidden() {
                    eprintln!("{line}");
                } else {
                    bar.println(line);
                }
                bar.inc(1);
                if let Ok(mut r) = results.lock() {
                    r.push((v.index, outcome));
                }
            });
        }
    });
    bar.finish_and_clear();
    let mut r = results.into_inner().unwrap_or_default();
    r.sort_by_key(|(i, _)| *i);
    r
}
