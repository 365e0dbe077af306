//! The dictionaries of an open [`Case`]: dictionary files read with OpenFOAM's parser, the
//! solver dictionaries of fvSolution, controlDict and the schemes of fvSchemes.

use std::ffi::CString;
use std::os::raw::{c_char, c_int};

use super::{check, cstr, lookup, sh, Case, DictFile, Result};

impl Case {
    /// Read a dictionary file of the case (e.g. `constant/couplingProperties`) with
    /// OpenFOAM's parser; `Ok(false)` if the file does not exist or has no FoamFile header
    /// (OpenFOAM treats such a file as absent).
    pub fn read_dict(&mut self, rel_path: &str) -> Result<bool> {
        Ok(DictFile::read(&self.file(rel_path))?.is_some_and(|d| d.has_header()))
    }

    /// An entry (`a/b/key` path) of a dictionary read by [`Case::read_dict`], as text, and
    /// its line in the file; a sub-dictionary reads `{dictionary}`.
    pub fn dict_entry(&self, rel_path: &str, key_path: &str) -> Result<Option<(String, i32)>> {
        DictFile::at(&self.file(rel_path)).entry(key_path)
    }

    /// The keys of the dictionary at `dict_path` ("" = top level) of a read dictionary;
    /// sub-dictionaries end with '/'.
    pub fn dict_keys(&self, rel_path: &str, dict_path: &str) -> Result<Vec<String>> {
        DictFile::at(&self.file(rel_path)).keys(dict_path)
    }

    /// The path of a case file; in a parallel run, the undecomposed case's file (processorN
    /// folders hold no constant/ or system/ dictionaries).
    pub fn file(&self, rel_path: &str) -> std::path::PathBuf {
        super::parallel::case_file(&self.path(), rel_path)
    }

    /// An entry of the solver dictionary of `field` in system/fvSolution, as text.
    pub fn solver_dict_entry(&self, field: &str, key: &str) -> Result<Option<String>> {
        let f = CString::new(field).expect("field name without NUL");
        let k = CString::new(key).expect("key without NUL");
        // SAFETY: valid strings and buffer.
        lookup(|b, n| unsafe {
            sh().foam_solver_dict_entry(self.ptr(), f.as_ptr(), k.as_ptr(), b, n)
        })
    }

    /// An entry of system/controlDict, as text.
    pub fn control_dict_entry(&self, key: &str) -> Result<Option<String>> {
        let k = CString::new(key).expect("key without NUL");
        // SAFETY: valid strings and buffer.
        lookup(|b, n| unsafe { sh().foam_control_dict_entry(self.ptr(), k.as_ptr(), b, n) })
    }

    /// The scheme of `kind` (div, ddt, grad, interpolation, laplacian, snGrad) for `name`.
    pub fn scheme(&self, kind: &str, name: &str) -> Result<String> {
        let k = CString::new(kind).expect("kind without NUL");
        let n = CString::new(name).expect("name without NUL");
        let mut buf = vec![0 as c_char; 1024];
        // SAFETY: valid strings and buffer.
        check(unsafe {
            sh().foam_scheme(
                self.ptr(),
                k.as_ptr(),
                n.as_ptr(),
                buf.as_mut_ptr(),
                buf.len() as c_int,
            )
        })?;
        Ok(cstr(buf.as_ptr()))
    }
}
