//! Restarts and kill -9 safety (docs/reliability.md, "Restarts").
//!
//! A write time is written inside a window opened by [`begin_write`] (the time directory
//! and the in-progress marker [`WRITING_MARKER`] in it, before OpenFOAM writes a field) and
//! closed by [`end_write`] (the marker removed once every file of the time is complete:
//! OpenFOAM's fields and uniform/, the LIGGGHTS restart, the particle state). A run killed
//! inside the window leaves the marker; before OpenFOAM chooses the start time,
//! [`pass_over_incomplete`] moves such directories (and empty ones) aside to
//! `<time>.incomplete`, which OpenFOAM does not read as a time, so the run restarts from
//! the latest complete time. Time directories written by other programs (no marker) are
//! used as they are.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The in-progress marker of a time directory being written.
pub const WRITING_MARKER: &str = ".cfdemSolverVOF.writing";

/// The suffix given to an incomplete time directory that is passed over.
pub const INCOMPLETE_SUFFIX: &str = ".incomplete";

fn io_error(what: &str, path: &Path, e: std::io::Error) -> Error {
    Error::Usage(format!("cannot {what} {}: {e}", path.display()))
}

/// Open the write window of the time directory `dir`: create it and the marker.
pub fn begin_write(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io_error("create", dir, e))?;
    let marker = dir.join(WRITING_MARKER);
    std::fs::write(
        &marker,
        "written by cfdemSolverVOF; removed when the time is complete\n",
    )
    .map_err(|e| io_error("write", &marker, e))?;
    // on disk before any field is: a machine that goes down mid-write leaves the marker
    sync_path(&marker)?;
    sync_path(dir)?;
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        sync_path(parent)?;
    }
    Ok(())
}

/// `fsync` of a file or a folder.
fn sync_path(path: &Path) -> Result<()> {
    std::fs::File::open(path)
        .and_then(|f| f.sync_all())
        .map_err(|e| io_error("sync", path, e))
}

/// `fsync` of every file and folder under `dir`, `dir` itself last.
fn sync_tree(dir: &Path) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|e| io_error("read", dir, e))?;
    for entry in entries {
        let path = entry.map_err(|e| io_error("read", dir, e))?.path();
        if path.is_dir() {
            sync_tree(&path)?;
        } else {
            sync_path(&path)?;
        }
    }
    sync_path(dir)
}

/// Close the write window of `dir`: every file of the time is complete.
/// The time's files are synced to disk first (OpenFOAM's own writes are not), so that the
/// marker's removal is never on disk before the fields are: the machine going down (not
/// only the process being killed) leaves a time that is complete or marked.
pub fn end_write(dir: &Path) -> Result<()> {
    let marker = dir.join(WRITING_MARKER);
    sync_tree(dir)?;
    std::fs::remove_file(&marker).map_err(|e| io_error("remove", &marker, e))?;
    sync_path(dir)
}

/// Write `path` atomically ([`crate::atomic::write_with`]): `write` fills a temporary file,
/// which then replaces `path` (a reader sees the old file or the whole new one, never a part).
pub fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    crate::atomic::write_with(path, write, io_error)
}

/// Write a text file atomically (in cfdem-text, which the studies share).
pub use crate::atomic::write_text_atomically;

/// Whether the time directory `dir` is incomplete: it holds the in-progress marker, or
/// nothing at all (killed between its creation and the marker).
fn is_incomplete(dir: &Path) -> bool {
    dir.join(WRITING_MARKER).exists()
        || std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_none())
}

/// A free name `<dir>.incomplete`, `<dir>.incomplete.2`, ...
fn aside_name(dir: &Path) -> PathBuf {
    let base = format!("{}{INCOMPLETE_SUFFIX}", dir.display());
    std::iter::once(PathBuf::from(&base))
        .chain((2..).map(|i| PathBuf::from(format!("{base}.{i}"))))
        .find(|p| !p.exists())
        .expect("an unused name")
}

/// Move the incomplete time directories of `case` aside (see the module) and say so;
/// returns their names. A run that names an incomplete time as its `startTime` (with
/// `startFrom startTime`) is refused with the latest complete time as the fix.
pub fn pass_over_incomplete(case: &Path) -> Result<Vec<String>> {
    let mut moved = Vec::new();
    for t in crate::input::time_dirs(case) {
        let Some(name) = time_dir_name(case, t) else {
            continue;
        };
        let dir = case.join(&name);
        if !is_incomplete(&dir) {
            continue;
        }
        let to = aside_name(&dir);
        std::fs::rename(&dir, &to).map_err(|e| io_error("move aside", &dir, e))?;
        println!(
            "Restart: time directory {name} is incomplete (the run was stopped while writing it): \
             moved to {}; the run starts from the latest complete time",
            to.file_name().unwrap_or_default().to_string_lossy()
        );
        moved.push(name);
    }
    if moved.is_empty() {
        return Ok(moved);
    }
    if let Some(start) = named_start_time(case)? {
        if let Some(name) = moved.iter().find(|n| n.parse::<f64>().ok() == Some(start)) {
            let latest = crate::input::time_dirs(case)
                .last()
                .map_or("0".to_string(), |t| t.to_string());
            return Err(Error::input(
                "system/controlDict",
                "startTime",
                format!(
                    "the start time {name} was incomplete (the run was stopped while writing it) \
                     and is passed over"
                ),
                format!("set `startTime {latest};` (the latest complete time) or `startFrom latestTime;`"),
            ));
        }
    }
    Ok(moved)
}

/// The folder name of the time directory of value `t` (as listed by `time_dirs`).
fn time_dir_name(case: &Path, t: f64) -> Option<String> {
    std::fs::read_dir(case)
        .ok()?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .filter_map(|e| e.file_name().into_string().ok())
        .find(|n| n.parse::<f64>().ok() == Some(t))
}

/// controlDict's `startTime` when it starts from it (`startFrom startTime`).
fn named_start_time(case: &Path) -> Result<Option<f64>> {
    let path = case.join("system/controlDict");
    if !path.is_file() {
        return Ok(None);
    }
    let Some(d) = crate::foam::DictFile::read(&path)? else {
        return Ok(None);
    };
    let word = |k: &str| -> Result<Option<String>> { Ok(d.entry(k)?.map(|(v, _)| v)) };
    if word("startFrom")?.as_deref() != Some("startTime") {
        return Ok(None);
    }
    Ok(word("startTime")?.and_then(|v| v.parse().ok()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn incomplete_and_empty_time_directories_are_moved_aside() {
        let tmp = tempfile::tempdir().unwrap();
        let case = tmp.path();
        for t in ["0", "0.1", "0.2", "0.3"] {
            std::fs::create_dir(case.join(t)).unwrap();
        }
        std::fs::write(case.join("0/U"), "").unwrap();
        std::fs::write(case.join("0.1/U"), "").unwrap();
        std::fs::write(case.join("0.2/U"), "").unwrap();
        std::fs::write(case.join("0.2").join(WRITING_MARKER), "").unwrap();
        std::fs::create_dir(case.join("0.2.incomplete")).unwrap();
        let moved = pass_over_incomplete(case).unwrap();
        assert_eq!(moved, ["0.2", "0.3"]);
        assert!(case.join("0.2.incomplete.2/U").exists());
        assert!(case.join("0.3.incomplete").is_dir());
        assert!(case.join("0.1/U").exists());
        assert_eq!(crate::input::time_dirs(case), [0.0, 0.1]);
    }

    #[test]
    fn write_window_and_atomic_files() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("0.5");
        begin_write(&dir).unwrap();
        assert!(is_incomplete(&dir));
        let f = dir.join("state");
        write_text_atomically(&f, "a\n").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "a\n");
        assert!(!dir.join("state.tmp").exists());
        end_write(&dir).unwrap();
        assert!(!is_incomplete(&dir));
    }
}
