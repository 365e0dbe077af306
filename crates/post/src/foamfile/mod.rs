//! Reader for OpenFOAM ascii field files.
//!
//! Reads the `FoamFile` header and the `internalField` entry of a volume field
//! (`volScalarField`, `volVectorField`) as written by OpenFOAM with `writeFormat ascii;`:
//!
//! ```text
//! internalField   uniform 0;
//! internalField   uniform (0 0 0);
//! internalField   nonuniform List<scalar> 3 ( 0 0.5 1 );
//! internalField   nonuniform List<vector> 2 ( (0 0 0) (1 0 0) );
//! internalField   nonuniform List<scalar> 2268{0};
//! ```
//!
//! The tokens are those of [`cfdem_text::foam_text::lexer`] (comments, strings and `#{ ... #}`
//! verbatim blocks skipped).
//! The `boundaryField` is not read. Any other top-level entry can be read as a scalar or a
//! vector with [`read_entry`] (used for the `value` of `constant/g`).
//!
//! Binary and gzip-compressed files are refused with an error that names the file and the
//! `system/controlDict` setting that makes OpenFOAM write ascii.

use super::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod parser;
#[cfg(test)]
mod tests;

use cfdem_text::foam_text::access::NumberOrVector;
use parser::Parser;

/// A single scalar or vector value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A scalar.
    Scalar(f64),
    /// A 3-vector.
    Vector([f64; 3]),
}

/// The `internalField` of a field file.
#[derive(Debug, Clone, PartialEq)]
pub enum InternalField {
    /// `uniform X;`: the same value in every cell.
    Uniform(Value),
    /// `nonuniform List<scalar> ...`.
    Scalars(Vec<f64>),
    /// `nonuniform List<vector> ...`.
    Vectors(Vec<[f64; 3]>),
    /// `nonuniform List<scalar> N{x}`, `List<vector> N{(x y z)}`: N equal values, kept as
    /// the value and N (a size read from the file is not allocated before it is checked
    /// against the mesh).
    Repeated(Value, usize),
}

/// A field file: its header and its internal field.
#[derive(Debug, Clone)]
pub struct FoamField {
    /// The file it was read from.
    pub path: PathBuf,
    /// The `FoamFile` header entries (`format`, `class`, `object`, ...), values unquoted.
    pub header: BTreeMap<String, String>,
    /// The cell values.
    pub internal: InternalField,
}

impl FoamField {
    /// The `class` of the header (`volScalarField`, ...), or `""`.
    pub fn class(&self) -> &str {
        self.header.get("class").map(String::as_str).unwrap_or("")
    }

    /// Number of cell values stored, `None` for a uniform field.
    pub fn len(&self) -> Option<usize> {
        match &self.internal {
            InternalField::Uniform(_) => None,
            InternalField::Scalars(v) => Some(v.len()),
            InternalField::Vectors(v) => Some(v.len()),
            InternalField::Repeated(_, n) => Some(*n),
        }
    }

    /// Whether the field stores an empty list.
    pub fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }

    /// The cell values of a scalar field, a uniform value expanded to `n_cells`.
    ///
    /// Fails if the field holds vectors or if its length is not `n_cells`.
    pub fn scalars(&self, n_cells: usize) -> Result<Vec<f64>> {
        match &self.internal {
            InternalField::Uniform(Value::Scalar(x)) => Ok(vec![*x; n_cells]),
            InternalField::Repeated(Value::Scalar(x), n) => {
                self.check_len(*n, n_cells)?;
                Ok(vec![*x; n_cells])
            }
            InternalField::Scalars(v) => {
                self.check_len(v.len(), n_cells)?;
                Ok(v.clone())
            }
            _ => Err(Error::Invalid(format!(
                "{}: expected a scalar field, found vector values",
                self.path.display()
            ))),
        }
    }

    /// Consumes the field and returns its scalar cell values (see [`FoamField::scalars`]).
    pub fn into_scalars(self, n_cells: usize) -> Result<Vec<f64>> {
        match self.internal {
            InternalField::Scalars(v) => {
                check_len(&self.path, v.len(), n_cells)?;
                Ok(v)
            }
            internal => FoamField { internal, ..self }.scalars(n_cells),
        }
    }

    /// The cell values of a vector field, a uniform value expanded to `n_cells`.
    ///
    /// Fails if the field holds scalars or if its length is not `n_cells`.
    pub fn vectors(&self, n_cells: usize) -> Result<Vec<[f64; 3]>> {
        match &self.internal {
            InternalField::Uniform(Value::Vector(x)) => Ok(vec![*x; n_cells]),
            InternalField::Repeated(Value::Vector(x), n) => {
                self.check_len(*n, n_cells)?;
                Ok(vec![*x; n_cells])
            }
            InternalField::Vectors(v) => {
                self.check_len(v.len(), n_cells)?;
                Ok(v.clone())
            }
            _ => Err(Error::Invalid(format!(
                "{}: expected a vector field, found scalar values",
                self.path.display()
            ))),
        }
    }

    fn check_len(&self, len: usize, n_cells: usize) -> Result<()> {
        check_len(&self.path, len, n_cells)
    }
}

/// Fails unless a field read from `path` with `len` values fits a mesh of `n_cells` cells.
fn check_len(path: &Path, len: usize, n_cells: usize) -> Result<()> {
    if len == n_cells {
        Ok(())
    } else {
        Err(Error::Invalid(format!(
            "{}: the field has {len} cell values, the mesh has {n_cells} cells",
            path.display()
        )))
    }
}

/// Reads the header and `internalField` of the field file `path`.
pub fn read_field(path: &Path) -> Result<FoamField> {
    let text = read_text(path)?;
    parse_field(&text, path)
}

/// Parses the text of a field file; `path` is used in error messages only.
pub fn parse_field(text: &str, path: &Path) -> Result<FoamField> {
    let mut p = Parser::new(text, path);
    let header = p.header()?;
    if !p.seek_top_level("internalField")? {
        return Err(p.err_at(p.lex.line(), "no `internalField` entry"));
    }
    let internal = match p.internal_field() {
        Ok(f) => f,
        // `uniform $value;` (often of an `#include`d file), `uniform #eval{...};`: the file
        // as OpenFOAM reads it
        Err(e) if text.contains('$') || text.contains("#eval") => {
            expanded_internal(text, path).ok_or(e)?
        }
        Err(e) => return Err(e),
    };
    Ok(FoamField {
        path: path.to_path_buf(),
        header,
        internal,
    })
}

/// A uniform `internalField` given by macros or `#eval`, read from the expanded file
/// ([`cfdem_text::foam_text::parse`]); `None` if it is not one.
fn expanded_internal(text: &str, path: &Path) -> Option<InternalField> {
    let d = cfdem_text::foam_text::parse(text, path).ok()?;
    let t = d.tokens("internalField")?;
    let num = |w: &String| w.parse::<f64>().ok().filter(|x| x.is_finite());
    let value = match t.as_slice() {
        [u, x] if u == "uniform" => Value::Scalar(num(x)?),
        [u, o, x, y, z, c] if u == "uniform" && o == "(" && c == ")" => {
            Value::Vector([num(x)?, num(y)?, num(z)?])
        }
        _ => return None,
    };
    Some(InternalField::Uniform(value))
}

/// Reads the top-level entry `key` of the OpenFOAM file `path` as a scalar or a vector,
/// e.g. `value (0 -9.81 0);` of `constant/g`. `Ok(None)` if there is no such entry.
pub fn read_entry(path: &Path, key: &str) -> Result<Option<Value>> {
    parse_entry(&read_text(path)?, path, key)
}

/// Parses the top-level entry `key` of the text of an OpenFOAM file (see [`read_entry`]),
/// read as OpenFOAM reads it ([`cfdem_text::foam_text::parse`]: `#include`, `$macro`, `#eval`);
/// `path` names the file in errors and anchors relative `#include`s.
pub fn parse_entry(text: &str, path: &Path, key: &str) -> Result<Option<Value>> {
    Parser::new(text, path).header()?;
    let d = cfdem_text::foam_text::parse(text, path)?;
    let line = d.entry(key).map_or(0, |e| e.line);
    match d.number_or_vector(key) {
        _ if d.get(key).is_none() => Ok(None),
        Some(NumberOrVector::Number(x)) => Ok(Some(Value::Scalar(x))),
        Some(NumberOrVector::Vector(v)) => Ok(Some(Value::Vector(v))),
        None => Err(Error::Parse {
            path: path.to_path_buf(),
            line,
            msg: format!(
                "expected a number or a vector `(x y z)` for `{key}`, found `{}`",
                d.tokens(key).unwrap_or_default().join(" ")
            ),
        }),
    }
}

/// Reads a file as text, refusing gzip-compressed files.
fn read_text(path: &Path) -> Result<String> {
    if path.extension().is_some_and(|e| e == "gz") {
        return Err(Error::Compressed {
            path: path.to_path_buf(),
        });
    }
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let mut gz = path.as_os_str().to_owned();
            gz.push(".gz");
            let gz = PathBuf::from(gz);
            if gz.is_file() {
                return Err(Error::Compressed { path: gz });
            }
            return Err(Error::Missing {
                path: path.to_path_buf(),
                msg: "no such file".into(),
            });
        }
        Err(e) => return Err(Error::io(path, e)),
    };
    if bytes.starts_with(&[0x1f, 0x8b]) {
        return Err(Error::Compressed {
            path: path.to_path_buf(),
        });
    }
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
