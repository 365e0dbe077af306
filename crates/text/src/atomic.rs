//! The one atomic file write of the workspace: the new content goes into a temporary file in the
//! target's folder (`tempfile`), which is then persisted (renamed) over the target, so a
//! reader, or a run killed half-way, sees the old file or the whole new one, never a part.
//! A failed write leaves the target as it was and removes the temporary file. The file and
//! then its folder are synced (`fsync`), so this also holds when the machine goes down.

use std::fs::Permissions;
use std::io;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;

use crate::error::Error;

/// Write `path` atomically: `write` fills the temporary file (by its path, so that an engine
/// such as LIGGGHTS can write it), then it replaces `path`. `io_err(what, path, e)` turns an
/// I/O failure of the temporary file or the rename into the caller's error. The file gets
/// mode 0644, as a file written directly would under the usual umask.
pub fn write_with<E>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
    io_err: impl Fn(&str, &Path, io::Error) -> E,
) -> Result<(), E> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".")
        .suffix(".tmp")
        .permissions(Permissions::from_mode(0o644))
        .tempfile_in(dir)
        .map_err(|e| io_err("create a temporary file in", dir, e))?;
    write(tmp.path())?;
    // the content on disk before the rename, the rename on disk before returning: after a
    // crash of the machine the target is the old file or the whole new one
    std::fs::File::open(tmp.path())
        .and_then(|f| f.sync_all())
        .map_err(|e| io_err("sync the temporary file in", dir, e))?;
    tmp.persist(path)
        .map_err(|e| io_err("rename the temporary file to", path, e.error))?;
    std::fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(|e| io_err("sync the folder", dir, e))?;
    Ok(())
}

/// Write the text `text` to `path` atomically.
pub fn write_text(path: &Path, text: &str) -> io::Result<()> {
    write_with(path, |tmp| std::fs::write(tmp, text), |_, _, e| e)
}

/// Write the text `text` to `path` atomically; a failure is an [`Error::Usage`] naming the
/// file.
pub fn write_text_atomically(path: &Path, text: &str) -> Result<(), Error> {
    write_text(path, text)
        .map_err(|e| Error::Usage(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text replaces the old file whole, with mode 0644 and no temporary file left; a
    /// failing writer leaves the old file and no temporary file.
    #[test]
    fn replaces_whole_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.txt");
        std::fs::write(&f, "old").unwrap();
        write_text(&f, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        let mode = std::fs::metadata(&f).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o644);
        let r: Result<(), String> = write_with(
            &f,
            |tmp| {
                std::fs::write(tmp, "half").unwrap();
                Err("the writer failed".into())
            },
            |w, p, e| format!("{w} {}: {e}", p.display()),
        );
        assert_eq!(r.unwrap_err(), "the writer failed");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
