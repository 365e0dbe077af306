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
//! C++ style comments (`//`, `/* */`), strings and `#{ ... #}` verbatim blocks are skipped.
//! The `boundaryField` is not read. Any other top-level entry can be read as a scalar or a
//! vector with [`read_entry`] (used for the `value` of `constant/g`).
//!
//! Binary and gzip-compressed files are refused with an error that names the file and the
//! `system/controlDict` setting that makes OpenFOAM write ascii.

use super::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
        return Err(p.err_at(p.lex.line, "no `internalField` entry"));
    }
    let internal = p.internal_field()?;
    Ok(FoamField {
        path: path.to_path_buf(),
        header,
        internal,
    })
}

/// Reads the top-level entry `key` of the OpenFOAM file `path` as a scalar or a vector,
/// e.g. `value (0 -9.81 0);` of `constant/g`. `Ok(None)` if there is no such entry.
pub fn read_entry(path: &Path, key: &str) -> Result<Option<Value>> {
    parse_entry(&read_text(path)?, path, key)
}

/// Parses the top-level entry `key` of the text of an OpenFOAM file (see [`read_entry`]);
/// `path` is used in error messages only.
pub fn parse_entry(text: &str, path: &Path, key: &str) -> Result<Option<Value>> {
    let mut p = Parser::new(text, path);
    p.header()?;
    if !p.seek_top_level(key)? {
        return Ok(None);
    }
    let v = p.value()?;
    p.expect_punct(b';')?;
    Ok(Some(v))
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

/// A lexical token.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    /// A word: keyword, number, `List<scalar>`, ...
    Word(&'a str),
    /// One of `( ) { } [ ] ;`.
    Punct(u8),
    /// A double-quoted string, without the quotes.
    Str(&'a str),
    /// A `#{ ... #}` verbatim block.
    Verbatim,
}

impl std::fmt::Display for Tok<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Word(w) => write!(f, "`{w}`"),
            Tok::Punct(c) => write!(f, "`{}`", *c as char),
            Tok::Str(s) => write!(f, "\"{s}\""),
            Tok::Verbatim => write!(f, "a #{{ #}} block"),
        }
    }
}

fn is_punct(c: u8) -> bool {
    matches!(c, b'(' | b')' | b'{' | b'}' | b'[' | b']' | b';')
}

/// Splits OpenFOAM dictionary text into tokens, skipping white space and comments.
struct Lexer<'a> {
    s: &'a str,
    pos: usize,
    /// 1-based line of `pos`.
    line: usize,
}

impl<'a> Lexer<'a> {
    fn new(s: &'a str) -> Self {
        Lexer { s, pos: 0, line: 1 }
    }

    fn bytes(&self) -> &'a [u8] {
        self.s.as_bytes()
    }

    /// Moves past `n` bytes, counting new lines.
    fn advance(&mut self, n: usize) {
        let end = (self.pos + n).min(self.s.len());
        self.line += self.bytes()[self.pos..end]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        self.pos = end;
    }

    /// Skips white space and comments; `Err(line)` for an unterminated `/*` comment.
    fn skip_blank(&mut self) -> std::result::Result<(), (usize, String)> {
        let b = self.bytes();
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                if b[self.pos] == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            }
            if b[self.pos..].starts_with(b"//") {
                let n = b[self.pos..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .unwrap_or(b.len() - self.pos);
                self.advance(n);
            } else if b[self.pos..].starts_with(b"/*") {
                let start = self.line;
                match self.s[self.pos + 2..].find("*/") {
                    Some(n) => self.advance(n + 4),
                    None => return Err((start, "unterminated /* comment".into())),
                }
            } else {
                return Ok(());
            }
        }
    }

    /// The next token and the line it starts on, `None` at the end of the text.
    fn next_token(&mut self) -> std::result::Result<Option<(Tok<'a>, usize)>, (usize, String)> {
        self.skip_blank()?;
        let b = self.bytes();
        if self.pos >= b.len() {
            return Ok(None);
        }
        let line = self.line;
        let c = b[self.pos];
        if is_punct(c) {
            self.pos += 1;
            return Ok(Some((Tok::Punct(c), line)));
        }
        if c == b'"' {
            let mut i = self.pos + 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            if i >= b.len() {
                return Err((line, "unterminated string".into()));
            }
            let s = &self.s[self.pos + 1..i];
            self.advance(i + 1 - self.pos);
            return Ok(Some((Tok::Str(s), line)));
        }
        if b[self.pos..].starts_with(b"#{") {
            match self.s[self.pos + 2..].find("#}") {
                Some(n) => self.advance(n + 4),
                None => return Err((line, "unterminated #{ block".into())),
            }
            return Ok(Some((Tok::Verbatim, line)));
        }
        let start = self.pos;
        let mut i = self.pos;
        while i < b.len()
            && !b[i].is_ascii_whitespace()
            && !is_punct(b[i])
            && b[i] != b'"'
            && !(b[i] == b'/' && matches!(b.get(i + 1), Some(b'/') | Some(b'*')))
        {
            i += 1;
        }
        self.pos = i;
        Ok(Some((Tok::Word(&self.s[start..i]), line)))
    }
}

/// Recursive-descent reader of the few constructs needed.
struct Parser<'a> {
    lex: Lexer<'a>,
    path: &'a Path,
    peeked: Option<(Tok<'a>, usize)>,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str, path: &'a Path) -> Self {
        Parser {
            lex: Lexer::new(text),
            path,
            peeked: None,
        }
    }

    fn err_at(&self, line: usize, msg: impl Into<String>) -> Error {
        Error::Parse {
            path: self.path.to_path_buf(),
            line,
            msg: msg.into(),
        }
    }

    /// The next token, `None` at the end of the file.
    fn next_opt(&mut self) -> Result<Option<(Tok<'a>, usize)>> {
        if let Some(t) = self.peeked.take() {
            return Ok(Some(t));
        }
        self.lex
            .next_token()
            .map_err(|(line, msg)| self.err_at(line, msg))
    }

    /// The next token; the end of the file is an error mentioning `what` was expected.
    fn next(&mut self, what: &str) -> Result<(Tok<'a>, usize)> {
        match self.next_opt()? {
            Some(t) => Ok(t),
            None => Err(self.err_at(
                self.lex.line,
                format!("unexpected end of file, expected {what}"),
            )),
        }
    }

    fn peek(&mut self) -> Result<Option<Tok<'a>>> {
        if self.peeked.is_none() {
            self.peeked = self.next_opt()?;
        }
        Ok(self.peeked.map(|(t, _)| t))
    }

    fn expect_punct(&mut self, c: u8) -> Result<()> {
        let what = format!("`{}`", c as char);
        match self.next(&what)? {
            (Tok::Punct(x), _) if x == c => Ok(()),
            (t, line) => Err(self.err_at(line, format!("expected {what}, found {t}"))),
        }
    }

    /// Reads the `FoamFile { ... }` header; refuses binary files.
    fn header(&mut self) -> Result<BTreeMap<String, String>> {
        match self.next("the FoamFile header")? {
            (Tok::Word("FoamFile"), _) => {}
            (t, line) => {
                return Err(self.err_at(
                    line,
                    format!("expected the `FoamFile` header, found {t}: not an OpenFOAM file?"),
                ))
            }
        }
        self.expect_punct(b'{')?;
        let mut map = BTreeMap::new();
        loop {
            let key = match self.next("a header entry or `}`")? {
                (Tok::Punct(b'}'), _) => break,
                (Tok::Word(w), _) => w.to_string(),
                (t, line) => {
                    return Err(self.err_at(line, format!("unexpected {t} in the FoamFile header")))
                }
            };
            let mut value = String::new();
            loop {
                match self.next("`;`")? {
                    (Tok::Punct(b';'), _) => break,
                    (Tok::Word(w), _) | (Tok::Str(w), _) => {
                        if !value.is_empty() {
                            value.push(' ');
                        }
                        value.push_str(w);
                    }
                    (t, line) => {
                        return Err(
                            self.err_at(line, format!("unexpected {t} in header entry `{key}`"))
                        )
                    }
                }
            }
            map.insert(key, value);
        }
        if map.get("format").is_some_and(|f| f == "binary") {
            return Err(Error::Binary {
                path: self.path.to_path_buf(),
            });
        }
        Ok(map)
    }

    /// Skips top-level entries until the keyword `key`; `false` if the file ends first.
    fn seek_top_level(&mut self, key: &str) -> Result<bool> {
        loop {
            let (tok, line) = match self.next_opt()? {
                None => return Ok(false),
                Some(t) => t,
            };
            match tok {
                Tok::Word(w) if w == key => return Ok(true),
                Tok::Word(w) if w.starts_with('#') => {
                    // Directive such as `#include "file"`: one argument, no `;`.
                    if !matches!(self.peek()?, Some(Tok::Punct(_)) | None) {
                        self.next("a directive argument")?;
                    }
                }
                Tok::Word(_) | Tok::Str(_) => self.skip_entry_value()?,
                Tok::Punct(b';') => {}
                t => return Err(self.err_at(line, format!("unexpected {t} at top level"))),
            }
        }
    }

    /// Skips the value of an entry: a `{ ... }` dictionary, or tokens up to `;`.
    fn skip_entry_value(&mut self) -> Result<()> {
        if self.peek()? == Some(Tok::Punct(b'{')) {
            self.next("`{`")?;
            return self.skip_balanced(b'}');
        }
        let mut depth = 0usize;
        loop {
            match self.next("`;`")? {
                (Tok::Punct(b';'), _) if depth == 0 => return Ok(()),
                (Tok::Punct(b'(' | b'[' | b'{'), _) => depth += 1,
                (Tok::Punct(c @ (b')' | b']' | b'}')), line) => {
                    if depth == 0 {
                        return Err(self.err_at(line, format!("unbalanced `{}`", c as char)));
                    }
                    depth -= 1;
                }
                _ => {}
            }
        }
    }

    /// Skips tokens up to the bracket `close` matching one already read.
    fn skip_balanced(&mut self, close: u8) -> Result<()> {
        let mut depth = 1usize;
        let what = format!("`{}`", close as char);
        loop {
            match self.next(&what)? {
                (Tok::Punct(b'(' | b'[' | b'{'), _) => depth += 1,
                (Tok::Punct(b')' | b']' | b'}'), _) => {
                    depth -= 1;
                    if depth == 0 {
                        return Ok(());
                    }
                }
                _ => {}
            }
        }
    }

    fn number(&mut self) -> Result<f64> {
        match self.next("a number")? {
            (Tok::Word(w), line) => w
                .parse::<f64>()
                .map_err(|_| self.err_at(line, format!("expected a number, found `{w}`"))),
            (t, line) => Err(self.err_at(line, format!("expected a number, found {t}"))),
        }
    }

    fn vector(&mut self) -> Result<[f64; 3]> {
        self.expect_punct(b'(')?;
        let v = [self.number()?, self.number()?, self.number()?];
        match self.next("`)` closing a vector")? {
            (Tok::Punct(b')'), _) => Ok(v),
            (t, line) => Err(self.err_at(
                line,
                format!("expected `)` after 3 vector components, found {t}"),
            )),
        }
    }

    /// A scalar or a vector.
    fn value(&mut self) -> Result<Value> {
        if self.peek()? == Some(Tok::Punct(b'(')) {
            Ok(Value::Vector(self.vector()?))
        } else {
            Ok(Value::Scalar(self.number()?))
        }
    }

    /// The value of `internalField`, up to and including its `;`.
    fn internal_field(&mut self) -> Result<InternalField> {
        let field = match self.next("`uniform` or `nonuniform`")? {
            (Tok::Word("uniform"), _) => InternalField::Uniform(self.value()?),
            (Tok::Word("nonuniform"), _) => self.nonuniform()?,
            (t, line) => {
                return Err(self.err_at(
                    line,
                    format!("expected `uniform` or `nonuniform` after internalField, found {t}"),
                ))
            }
        };
        self.expect_punct(b';')?;
        Ok(field)
    }

    /// `List<scalar> N ( ... )`, `List<vector> N{(x y z)}`, ... after `nonuniform`.
    fn nonuniform(&mut self) -> Result<InternalField> {
        let vector = match self.next("List<scalar> or List<vector>")? {
            (Tok::Word("List<scalar>"), _) => false,
            (Tok::Word("List<vector>"), _) => true,
            (t, line) => {
                return Err(self.err_at(
                    line,
                    format!(
                        "unsupported list type {t}: only List<scalar> and List<vector> are read"
                    ),
                ))
            }
        };
        let mut count = None;
        if let Some(Tok::Word(w)) = self.peek()? {
            let (_, line) = self.next("the list size")?;
            count =
                Some(w.parse::<usize>().map_err(|_| {
                    self.err_at(line, format!("expected the list size, found `{w}`"))
                })?);
        }
        let (open, line) = self.next("`(` or `{`")?;
        match open {
            Tok::Punct(b'(') => {
                let cap = count.unwrap_or(0).min(1 << 24);
                let field = if vector {
                    let mut v = Vec::with_capacity(cap);
                    while self.peek()? != Some(Tok::Punct(b')')) {
                        v.push(self.vector()?);
                    }
                    InternalField::Vectors(v)
                } else {
                    let mut v = Vec::with_capacity(cap);
                    while self.peek()? != Some(Tok::Punct(b')')) {
                        v.push(self.number()?);
                    }
                    InternalField::Scalars(v)
                };
                let (_, close_line) = self.next("`)`")?;
                let n = match &field {
                    InternalField::Scalars(v) => v.len(),
                    InternalField::Vectors(v) => v.len(),
                    InternalField::Uniform(_) | InternalField::Repeated(..) => 0,
                };
                if let Some(c) = count {
                    if c != n {
                        return Err(self.err_at(
                            close_line,
                            format!("the list announces {c} values but holds {n}"),
                        ));
                    }
                }
                Ok(field)
            }
            Tok::Punct(b'{') => {
                let n = count.ok_or_else(|| {
                    self.err_at(line, "a `{value}` list needs its size in front: `N{value}`")
                })?;
                let value = if vector {
                    Value::Vector(self.vector()?)
                } else {
                    Value::Scalar(self.number()?)
                };
                let field = InternalField::Repeated(value, n);
                self.expect_punct(b'}')?;
                Ok(field)
            }
            t => Err(self.err_at(
                line,
                format!("expected `(` or `{{` opening the list, found {t}"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = r#"/*--------------------------------*- C++ -*----------------------------------*\
| =========                 |                                                 |
\*---------------------------------------------------------------------------*/
FoamFile
{
    version     2.0;
    format      ascii;
    class       volScalarField;
    location    "0.05";
    object      alpha.water;
}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

dimensions      [0 0 0 0 0 0 0];
"#;

    fn parse(body: &str) -> Result<FoamField> {
        parse_field(
            &format!("{HEADER}{body}"),
            Path::new("case/0.05/alpha.water"),
        )
    }

    #[test]
    fn uniform_scalar() {
        let f = parse("internalField   uniform 0.25;\nboundaryField { }\n").unwrap();
        assert_eq!(f.internal, InternalField::Uniform(Value::Scalar(0.25)));
        assert_eq!(f.scalars(3).unwrap(), vec![0.25; 3]);
        assert_eq!(f.class(), "volScalarField");
        assert_eq!(f.header["location"], "0.05");
        assert_eq!(f.len(), None);
    }

    #[test]
    fn uniform_vector() {
        let f = parse("internalField uniform (1 -2 3e-1);").unwrap();
        assert_eq!(f.vectors(2).unwrap(), vec![[1.0, -2.0, 0.3]; 2]);
        assert!(f.scalars(2).is_err());
    }

    #[test]
    fn nonuniform_scalar_with_comments_and_boundary() {
        let body = "internalField   nonuniform List<scalar> // a comment (with brackets\n\
                    4\n(\n1\n/* 5 ( */ 0.5\n1e-05\n-0\n)\n;\n\
                    boundaryField\n{\n    wall { type fixedValue; value nonuniform List<scalar> 2(1 2); }\n}\n";
        let f = parse(body).unwrap();
        assert_eq!(
            f.internal,
            InternalField::Scalars(vec![1.0, 0.5, 1e-5, 0.0])
        );
        assert!(f.scalars(3).is_err());
    }

    #[test]
    fn entries_before_internal_field_are_skipped() {
        let body = "#include \"initialConditions\"\nfoo { bar (1 2 3); }\nbaz $foo;\n\
                    code #{ internalField uniform 7; #};\ninternalField uniform 2;";
        let f = parse(body).unwrap();
        assert_eq!(f.scalars(1).unwrap(), vec![2.0]);
    }

    #[test]
    fn nonuniform_vector() {
        let body = "internalField nonuniform List<vector> 2((0.1 0.2 0.3)\n(4 5 6));";
        let f = parse(body).unwrap();
        assert_eq!(
            f.vectors(2).unwrap(),
            vec![[0.1, 0.2, 0.3], [4.0, 5.0, 6.0]]
        );
        assert_eq!(f.len(), Some(2));
    }

    #[test]
    fn compact_form() {
        let f = parse("internalField nonuniform List<scalar> 3{0.5};").unwrap();
        assert_eq!(f.scalars(3).unwrap(), vec![0.5; 3]);
        let f = parse("internalField nonuniform List<vector> 2{(1 2 3)};").unwrap();
        assert_eq!(f.vectors(2).unwrap(), vec![[1.0, 2.0, 3.0]; 2]);
        let f = parse("internalField nonuniform List<scalar> 0();").unwrap();
        assert!(f.is_empty());
    }

    /// fuzz/regressions/foamfile/huge-compact-list: the size of `N{x}` was allocated as
    /// read, and a corrupt size aborted the process (out of memory).
    #[test]
    fn compact_form_of_a_huge_size_is_checked_before_it_is_allocated() {
        let f = parse("internalField nonuniform List<scalar> 99999999999{0};").unwrap();
        assert_eq!(f.len(), Some(99_999_999_999));
        let e = f.scalars(3).unwrap_err().to_string();
        assert!(
            e.contains("99999999999 cell values, the mesh has 3 cells"),
            "{e}"
        );
        let f = parse("internalField nonuniform List<vector> 99999999999{(0 0 0)};").unwrap();
        assert!(f.vectors(3).is_err() && f.scalars(3).is_err());
    }

    #[test]
    fn wrong_count_is_an_error_with_line() {
        let e = parse("internalField nonuniform List<scalar> 3\n(\n1\n2\n);").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("announces 3 values but holds 2"), "{msg}");
        assert!(msg.starts_with("case/0.05/alpha.water:"), "{msg}");
    }

    #[test]
    fn bad_values_are_errors() {
        for body in [
            "internalField nonuniform List<scalar> 2(1 x);",
            "internalField nonuniform List<tensor> 1((1 2 3 4 5 6 7 8 9));",
            "internalField nonuniform List<vector> 1((1 2));",
            "internalField nonuniform List<scalar> 2(1 2",
            "internalField nonuniform List<scalar> {1};",
            "internalField uniform 1",
            "internalField something 1;",
            "boundaryField { }",
            "/* unterminated\ninternalField uniform 1;",
        ] {
            let e = parse(body).unwrap_err();
            assert!(matches!(e, Error::Parse { .. }), "{body}: {e}");
        }
        let e = parse_field("internalField uniform 1;", Path::new("x")).unwrap_err();
        assert!(e.to_string().contains("FoamFile"), "{e}");
    }

    #[test]
    fn binary_is_refused() {
        let text = HEADER.replace("format      ascii;", "format      binary;")
            + "internalField nonuniform List<scalar> 2(\u{1}\u{2});";
        let e = parse_field(&text, Path::new("c/1/alpha.water")).unwrap_err();
        assert!(matches!(e, Error::Binary { .. }));
        let msg = e.to_string();
        assert!(
            msg.contains("c/1/alpha.water") && msg.contains("writeFormat ascii"),
            "{msg}"
        );
    }

    #[test]
    fn compressed_and_missing_files() {
        let dir = tempfile::tempdir().unwrap();
        let gz = dir.path().join("alpha.water.gz");
        std::fs::write(&gz, [0x1f, 0x8b, 8, 0]).unwrap();
        let e = read_field(&dir.path().join("alpha.water")).unwrap_err();
        assert!(matches!(e, Error::Compressed { .. }), "{e}");
        assert!(e.to_string().contains("writeCompression off"));
        let e = read_field(&gz).unwrap_err();
        assert!(matches!(e, Error::Compressed { .. }));
        let e = read_field(&dir.path().join("U")).unwrap_err();
        assert!(matches!(e, Error::Missing { .. }), "{e}");
    }

    #[test]
    fn read_entry_of_g() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("g");
        let text = HEADER.replace("volScalarField", "uniformDimensionedVectorField")
            + "value           (0 -9.81 0);\n";
        std::fs::write(&g, text).unwrap();
        assert_eq!(
            read_entry(&g, "value").unwrap(),
            Some(Value::Vector([0.0, -9.81, 0.0]))
        );
        assert_eq!(read_entry(&g, "nothing").unwrap(), None);
    }
}
