//! The tree of an OpenFOAM dictionary as written: entries, sub-dictionaries, value items,
//! directives and macros, each with its byte range in the text (for the editor) and its line
//! (for errors). [`super::expand`] resolves `#include`, `$macro` and `#eval` on it.

use std::ops::Range;
use std::path::{Path, PathBuf};

use super::lexer::{unescape, LexError, Lexer, Tok, Token};
use super::{syntax, MAX_NESTING};
use crate::error::{Error, Result};

/// A dictionary: its entries in file order (a key given twice: the last counts).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dict {
    /// The entries in file order.
    pub entries: Vec<Entry>,
    /// `{` to past `}` (the whole text for a file).
    pub span: Range<usize>,
    /// The line of the `{` (1 for a file).
    pub line: usize,
}

/// One entry of a dictionary.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The key, unquoted (`"alpha.water.*"` reads `alpha.water.*`); `#include`, `$name` for
    /// a directive or a dictionary macro.
    pub key: String,
    /// The line of the key.
    pub line: usize,
    /// The file the entry was read from (an `#include`d file, after expansion).
    pub file: Option<PathBuf>,
    /// The value.
    pub value: Value,
}

/// The value of an entry.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `key { ... }`.
    Dict(Dict),
    /// `key items... ;`: `span` covers the items (empty, after the key, for `key ;`).
    Items {
        /// The byte range of the value.
        span: Range<usize>,
        /// The value's items.
        items: Vec<Item>,
    },
    /// `#directive args` (to the end of its line): `#include "file"`, `#remove x`, ...
    Directive(Vec<Item>),
    /// `$name;` at the place of an entry: the entries of the dictionary `name`.
    Macro,
}

/// One item of a value.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A word, number, string, `$macro`, `#eval{...}` or `#{ #}` block.
    Atom(Atom),
    /// `( ... )` or `[ ... ]`.
    List {
        /// `(` or `[`.
        open: u8,
        /// From the opening to past the closing bracket.
        span: Range<usize>,
        /// The elements.
        items: Vec<Item>,
    },
    /// `{ ... }` inside a value (a dictionary of a list).
    Dict(Dict),
}

/// A single token of a value.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    /// The text as written (a string with its quotes).
    pub text: String,
    /// What it is.
    pub kind: AtomKind,
    /// The byte range in the text.
    pub span: Range<usize>,
    /// The line.
    pub line: usize,
}

/// The kind of an [`Atom`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtomKind {
    /// A word or a number.
    Word,
    /// A quoted string.
    Str,
    /// A `#{ #}` block.
    Verbatim,
    /// `#eval{...}`, `#eval "..."`, `#calc "..."`: an expression.
    Expr,
}

impl Atom {
    /// The text as a value: a string unquoted and unescaped, anything else as written.
    pub fn value(&self) -> String {
        match self.kind {
            AtomKind::Str => unescape(&self.text[1..self.text.len() - 1]),
            _ => self.text.clone(),
        }
    }

    /// Whether it is a `$macro`.
    pub fn is_macro(&self) -> bool {
        self.kind == AtomKind::Word && self.text.starts_with('$') && self.text.len() > 1
    }
}

impl Item {
    /// The byte range in the text.
    pub fn span(&self) -> Range<usize> {
        match self {
            Item::Atom(a) => a.span.clone(),
            Item::List { span, .. } => span.clone(),
            Item::Dict(d) => d.span.clone(),
        }
    }
}

/// Parses `text` (`path` names it in errors) into the tree as written.
pub fn parse(text: &str, path: &Path) -> Result<Dict> {
    let mut p = Parser {
        lex: Lexer::new(text),
        path,
        depth: 0,
    };
    let entries = p.entries(None)?;
    Ok(Dict {
        entries,
        span: 0..text.len(),
        line: 1,
    })
}

struct Parser<'a, 'p> {
    lex: Lexer<'a>,
    path: &'p Path,
    /// Dictionaries and lists open.
    depth: usize,
}

impl<'a> Parser<'a, '_> {
    fn err(&self, line: usize, msg: impl Into<String>) -> Error {
        syntax(self.path, line, msg)
    }

    fn lex_err(&self, e: LexError) -> Error {
        self.err(e.line, e.msg)
    }

    fn next(&mut self) -> Result<Option<Token<'a>>> {
        self.lex.next_token().map_err(|e| self.lex_err(e))
    }

    fn peek(&self) -> Result<Option<Token<'a>>> {
        self.lex.peek().map_err(|e| self.lex_err(e))
    }

    /// `read` one level deeper, refused past [`MAX_NESTING`] levels.
    fn nested<T>(&mut self, line: usize, read: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        if self.depth >= MAX_NESTING {
            return Err(self.err(
                line,
                format!("dictionaries and lists nested deeper than {MAX_NESTING} levels"),
            ));
        }
        self.depth += 1;
        let r = read(self);
        self.depth -= 1;
        r
    }

    /// Entries up to the `}` closing the dictionary opened at line `open`, or to the end of
    /// the text at the top level (`open` is `None`).
    fn entries(&mut self, open: Option<usize>) -> Result<Vec<Entry>> {
        let mut out = Vec::new();
        loop {
            let Some(t) = self.next()? else {
                return match open {
                    Some(l) => Err(self.err(l, "`{` not closed by `}`")),
                    None => Ok(out),
                };
            };
            let key = match t.tok {
                Tok::Punct(b'}') if open.is_some() => return Ok(out),
                Tok::Punct(b';') => continue,
                // a file whose body is a list (particle positions: `N ( ... )`): no entries
                Tok::Punct(b'(') if open.is_none() => {
                    self.list_rest(b'(', t)?;
                    continue;
                }
                Tok::Word(w) if open.is_none() && is_size(w) => {
                    if matches!(
                        self.peek()?,
                        Some(Token {
                            tok: Tok::Punct(b'('),
                            ..
                        })
                    ) {
                        continue;
                    }
                    w.to_string()
                }
                Tok::Word(w) => w.to_string(),
                Tok::Str(s) => unescape(s),
                Tok::Punct(c) => {
                    return Err(self.err(t.line, format!("unexpected `{}`", c as char)))
                }
                Tok::Verbatim(_) => {
                    return Err(self.err(t.line, "unexpected #{ #} block in place of a key"))
                }
            };
            let entry = |value| Entry {
                key: key.clone(),
                line: t.line,
                file: None,
                value,
            };
            if key.starts_with('#') && matches!(t.tok, Tok::Word(_)) {
                let mut args = Vec::new();
                while self.lex.next_on_same_line() {
                    match self.peek()? {
                        Some(Token {
                            tok: Tok::Punct(b';' | b'}' | b')' | b']'),
                            ..
                        })
                        | None => break,
                        _ => args.push(self.item()?),
                    }
                }
                out.push(entry(Value::Directive(args)));
                continue;
            }
            match self.peek()? {
                Some(Token {
                    tok: Tok::Punct(b'{'),
                    start,
                    line,
                    ..
                }) => {
                    self.next()?;
                    let entries = self.nested(line, |p| p.entries(Some(line)))?;
                    let span = start..self.lex.pos();
                    out.push(entry(Value::Dict(Dict {
                        entries,
                        span,
                        line,
                    })));
                    continue;
                }
                _ if key.starts_with('$') && matches!(t.tok, Tok::Word(_)) => {
                    if matches!(
                        self.peek()?,
                        Some(Token {
                            tok: Tok::Punct(b';'),
                            ..
                        })
                    ) {
                        self.next()?;
                    }
                    out.push(entry(Value::Macro));
                    continue;
                }
                _ => {}
            }
            let (span, items) = self.value(&key, t)?;
            out.push(entry(Value::Items { span, items }));
        }
    }

    /// The items of the entry `key` (read at `k`) up to its `;`.
    fn value(&mut self, key: &str, k: Token<'a>) -> Result<(Range<usize>, Vec<Item>)> {
        let mut items: Vec<Item> = Vec::new();
        loop {
            match self.peek()? {
                None => {
                    return Err(self.err(k.line, format!("entry `{key}` not ended by `;`")));
                }
                Some(Token {
                    tok: Tok::Punct(b';'),
                    ..
                }) => {
                    self.next()?;
                    let span = match (items.first(), items.last()) {
                        (Some(a), Some(b)) => a.span().start..b.span().end,
                        _ => k.end..k.end,
                    };
                    return Ok((span, items));
                }
                Some(Token {
                    tok: Tok::Punct(c @ (b'}' | b')' | b']')),
                    line,
                    ..
                }) => {
                    return Err(self.err(
                        line,
                        format!(
                            "entry `{key}` (line {}) not ended by `;` before `{}`",
                            k.line, c as char
                        ),
                    ));
                }
                _ => items.push(self.item()?),
            }
        }
    }

    /// One item: a list, a dictionary or an atom.
    fn item(&mut self) -> Result<Item> {
        let Some(t) = self.next()? else {
            return Err(self.err(self.lex.line(), "unexpected end of file"));
        };
        let atom = |text: &str, kind| {
            Item::Atom(Atom {
                text: text.to_string(),
                kind,
                span: t.start..t.end,
                line: t.line,
            })
        };
        match t.tok {
            Tok::Punct(c @ (b'(' | b'[')) => self.list_rest(c, t),
            Tok::Punct(b'{') => {
                let entries = self.nested(t.line, |p| p.entries(Some(t.line)))?;
                Ok(Item::Dict(Dict {
                    entries,
                    span: t.start..self.lex.pos(),
                    line: t.line,
                }))
            }
            Tok::Punct(c) => Err(self.err(t.line, format!("unexpected `{}`", c as char))),
            Tok::Str(_) => Ok(atom(&self.lex.text()[t.start..t.end], AtomKind::Str)),
            Tok::Verbatim(v) => Ok(atom(v, AtomKind::Verbatim)),
            Tok::Word(w) if w == "#eval" || w == "#calc" => self.expression(t),
            Tok::Word(w) => Ok(atom(w, AtomKind::Word)),
        }
    }

    /// `#eval{ ... }`, `#eval #{ ... #}`, `#eval "..."`, `#calc "..."` as one expression
    /// atom.
    fn expression(&mut self, t: Token<'a>) -> Result<Item> {
        let end =
            match self.peek()? {
                Some(Token {
                    tok: Tok::Punct(b'{'),
                    line,
                    ..
                }) => {
                    self.next()?;
                    let mut depth = 1usize;
                    loop {
                        match self.next()? {
                            None => return Err(self.err(line, "`{` of the expression not closed")),
                            Some(Token {
                                tok: Tok::Punct(b'{'),
                                ..
                            }) => depth += 1,
                            Some(Token {
                                tok: Tok::Punct(b'}'),
                                end,
                                ..
                            }) => {
                                depth -= 1;
                                if depth == 0 {
                                    break end;
                                }
                            }
                            Some(_) => {}
                        }
                    }
                }
                Some(Token {
                    tok: Tok::Str(_) | Tok::Verbatim(_),
                    end,
                    ..
                }) => {
                    self.next()?;
                    end
                }
                _ => return Err(self.err(
                    t.line,
                    "expected `{ expression }`, `#{ expression #}` or a quoted expression after \
                     the directive",
                )),
            };
        Ok(Item::Atom(Atom {
            text: self.lex.text()[t.start..end].to_string(),
            kind: AtomKind::Expr,
            span: t.start..end,
            line: t.line,
        }))
    }

    /// The rest of a list opened by `open` (the token `t`).
    fn list_rest(&mut self, open: u8, t: Token<'a>) -> Result<Item> {
        self.nested(t.line, |p| {
            let close = if open == b'(' { b')' } else { b']' };
            let mut items = Vec::new();
            loop {
                match p.peek()? {
                    None => {
                        return Err(p.err(
                            t.line,
                            format!("`{}` not closed by `{}`", open as char, close as char),
                        ))
                    }
                    Some(Token {
                        tok: Tok::Punct(c),
                        end,
                        ..
                    }) if c == close => {
                        p.next()?;
                        return Ok(Item::List {
                            open,
                            span: t.start..end,
                            items,
                        });
                    }
                    // entries of dictionaries in a list: `(a { b 1; } c 2;)`
                    Some(Token {
                        tok: Tok::Punct(b';'),
                        ..
                    }) => {
                        p.next()?;
                    }
                    _ => items.push(p.item()?),
                }
            }
        })
    }
}

/// Whether `w` is a list size (an unsigned integer).
fn is_size(w: &str) -> bool {
    !w.is_empty() && w.bytes().all(|c| c.is_ascii_digit())
}
