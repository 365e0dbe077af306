//! Dictionary files read with OpenFOAM's own parser, with or without a case.

use std::ffi::CString;
use std::os::raw::{c_char, c_int};

use super::{check, cstr, last_error, load, lookup, sh, Result};

/// A dictionary file read with OpenFOAM's own parser (`#include`, `$macro`, regular
/// expression keys), with or without a case: the solver checks the case's dictionaries
/// with it before OpenFOAM builds anything from them. Files are read once per process.
#[derive(Debug, Clone)]
pub struct DictFile {
    path: CString,
}

impl DictFile {
    /// Read the file; `Ok(None)` if there is no such file, an error for a syntax error.
    pub fn read(path: &std::path::Path) -> Result<Option<DictFile>> {
        load()?;
        let d = DictFile::at(path);
        // SAFETY: valid string.
        match unsafe { sh().foam_dict_read(d.path.as_ptr()) } {
            0 => Ok(Some(d)),
            1 => Ok(None),
            _ => Err(last_error()),
        }
    }

    /// A file already read by [`DictFile::read`].
    pub(super) fn at(path: &std::path::Path) -> DictFile {
        use std::os::unix::ffi::OsStrExt;
        DictFile {
            path: CString::new(path.as_os_str().as_bytes()).expect("path without NUL"),
        }
    }

    /// Whether the file starts with a `FoamFile` header dictionary.
    pub fn has_header(&self) -> bool {
        matches!(self.entry("FoamFile"), Ok(Some((t, _))) if t == "{dictionary}")
    }

    /// An entry (`a/b/key` path) as text, and its line in the file; a sub-dictionary reads
    /// `{dictionary}`.
    pub fn entry(&self, key_path: &str) -> Result<Option<(String, i32)>> {
        let k = CString::new(key_path).expect("key without NUL");
        let mut line: c_int = -1;
        let text = lookup(|b, n| {
            // SAFETY: valid strings and buffer.
            unsafe { sh().foam_dict_entry(self.path.as_ptr(), k.as_ptr(), b, n, &mut line) }
        })?;
        Ok(text.map(|t| (t, line)))
    }

    /// The keys of the dictionary at `dict_path` ("" = top level); sub-dictionaries end
    /// with '/'.
    pub fn keys(&self, dict_path: &str) -> Result<Vec<String>> {
        let d = CString::new(dict_path).expect("path without NUL");
        let mut buf = vec![0 as c_char; 16384];
        // SAFETY: valid strings and buffer.
        check(unsafe {
            sh().foam_dict_keys(
                self.path.as_ptr(),
                d.as_ptr(),
                buf.as_mut_ptr(),
                buf.len() as c_int,
            )
        })?;
        Ok(cstr(buf.as_ptr())
            .split_whitespace()
            .map(str::to_string)
            .collect())
    }
}
