//! The parser of the field reader on the tokens of [`cfdem_text::foam_text::lexer`]: the header
//! and the internalField, read token by token (no tree is built for a field's values).

use super::*;
use cfdem_text::foam_text::lexer::{Lexer, Tok};

/// Recursive-descent reader of the few constructs needed.
pub(super) struct Parser<'a> {
    pub(super) lex: Lexer<'a>,
    pub(super) path: &'a Path,
    pub(super) peeked: Option<(Tok<'a>, usize)>,
}

impl<'a> Parser<'a> {
    pub(super) fn new(text: &'a str, path: &'a Path) -> Self {
        Parser {
            lex: Lexer::new(text),
            path,
            peeked: None,
        }
    }

    pub(super) fn err_at(&self, line: usize, msg: impl Into<String>) -> Error {
        Error::Parse {
            path: self.path.to_path_buf(),
            line,
            msg: msg.into(),
        }
    }

    /// The next token, `None` at the end of the file.
    pub(super) fn next_opt(&mut self) -> Result<Option<(Tok<'a>, usize)>> {
        if let Some(t) = self.peeked.take() {
            return Ok(Some(t));
        }
        self.lex
            .next_token()
            .map(|t| t.map(|t| (t.tok, t.line)))
            .map_err(|e| self.err_at(e.line, e.msg))
    }

    /// The next token; the end of the file is an error mentioning `what` was expected.
    pub(super) fn next(&mut self, what: &str) -> Result<(Tok<'a>, usize)> {
        match self.next_opt()? {
            Some(t) => Ok(t),
            None => Err(self.err_at(
                self.lex.line(),
                format!("unexpected end of file, expected {what}"),
            )),
        }
    }

    pub(super) fn peek(&mut self) -> Result<Option<Tok<'a>>> {
        if self.peeked.is_none() {
            self.peeked = self.next_opt()?;
        }
        Ok(self.peeked.map(|(t, _)| t))
    }

    pub(super) fn expect_punct(&mut self, c: u8) -> Result<()> {
        let what = format!("`{}`", c as char);
        match self.next(&what)? {
            (Tok::Punct(x), _) if x == c => Ok(()),
            (t, line) => Err(self.err_at(line, format!("expected {what}, found {t}"))),
        }
    }

    /// Reads the `FoamFile { ... }` header; refuses binary files.
    pub(super) fn header(&mut self) -> Result<BTreeMap<String, String>> {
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
    pub(super) fn seek_top_level(&mut self, key: &str) -> Result<bool> {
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
    pub(super) fn skip_entry_value(&mut self) -> Result<()> {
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
    pub(super) fn skip_balanced(&mut self, close: u8) -> Result<()> {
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

    pub(super) fn number(&mut self) -> Result<f64> {
        match self.next("a number")? {
            (Tok::Word(w), line) => w
                .parse::<f64>()
                .map_err(|_| self.err_at(line, format!("expected a number, found `{w}`"))),
            (t, line) => Err(self.err_at(line, format!("expected a number, found {t}"))),
        }
    }

    pub(super) fn vector(&mut self) -> Result<[f64; 3]> {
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
    pub(super) fn value(&mut self) -> Result<Value> {
        if self.peek()? == Some(Tok::Punct(b'(')) {
            Ok(Value::Vector(self.vector()?))
        } else {
            Ok(Value::Scalar(self.number()?))
        }
    }

    /// The value of `internalField`, up to and including its `;`.
    pub(super) fn internal_field(&mut self) -> Result<InternalField> {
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
    pub(super) fn nonuniform(&mut self) -> Result<InternalField> {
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
