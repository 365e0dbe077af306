//! A small reader of OpenFOAM dictionaries (couplingProperties, transportProperties): the
//! tree of sub-dictionaries and value tokens the settling and pouring validations read.

use super::error::{Error, Result};
use std::path::Path;

/// One entry of a dictionary: a sub-dictionary or the tokens of a value (up to its `;`).
#[derive(Debug, Clone, PartialEq)]
pub enum DictEntry {
    /// `key { ... }`.
    Dict(Dict),
    /// `key tokens... ;`: words, numbers, strings (unquoted) and `( ) [ ] { }`.
    Tokens(Vec<String>),
}

/// An OpenFOAM dictionary: its entries in file order (a key given twice: the last counts).
///
/// Comments, `#include`-type directives (skipped) and `#{ #}` blocks (skipped) are handled;
/// `$macro` expansion is not.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dict {
    /// `(key, entry)` in file order.
    pub entries: Vec<(String, DictEntry)>,
}

impl Dict {
    /// The entry `key` (the last one if repeated).
    pub fn get(&self, key: &str) -> Option<&DictEntry> {
        self.entries
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, e)| e)
    }

    /// The sub-dictionary `key`.
    pub fn dict(&self, key: &str) -> Option<&Dict> {
        match self.get(key)? {
            DictEntry::Dict(d) => Some(d),
            DictEntry::Tokens(_) => None,
        }
    }

    /// The tokens of the value `key`.
    pub fn tokens(&self, key: &str) -> Option<&[String]> {
        match self.get(key)? {
            DictEntry::Tokens(t) => Some(t),
            DictEntry::Dict(_) => None,
        }
    }

    /// The value `key` when it is a single word or string.
    pub fn word(&self, key: &str) -> Option<&str> {
        match self.tokens(key)? {
            [w] => Some(w),
            _ => None,
        }
    }

    /// The number of the value `key`: the last number outside `[ ]`, so that
    /// `nu 1e-06;`, `nu [0 2 -1 0 0 0 0] 1e-06;` and `nu nu [0 2 -1 0 0 0 0] 1e-06;` all give
    /// 1e-06.
    pub fn scalar(&self, key: &str) -> Option<f64> {
        let mut depth = 0i32;
        let mut last = None;
        for t in self.tokens(key)? {
            match t.as_str() {
                "[" => depth += 1,
                "]" => depth -= 1,
                _ if depth == 0 => {
                    if let Ok(v) = t.parse::<f64>() {
                        last = Some(v);
                    }
                }
                _ => {}
            }
        }
        last.filter(|v| v.is_finite())
    }

    /// The words of a list value `key`: `(a b c)` (an optional size before the `(` is
    /// skipped).
    pub fn word_list(&self, key: &str) -> Option<Vec<String>> {
        let t = self.tokens(key)?;
        let start = t.iter().position(|w| w == "(")?;
        if t.last().map(String::as_str) != Some(")") {
            return None;
        }
        Some(
            t[start + 1..t.len() - 1]
                .iter()
                .filter(|w| !matches!(w.as_str(), "(" | ")"))
                .cloned()
                .collect(),
        )
    }
}

/// A token with its 1-based line.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Punct(char),
}

pub(crate) fn parse_error(path: &Path, line: usize, msg: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        msg: msg.into(),
    }
}

/// Skips a block opened by the two bytes at `*i` (`/*`, `#{`) up to and including `close`,
/// counting the lines it spans into `*line`; `None` (with `*i` and `*line` unchanged) when
/// the block is not closed.
fn skip_block(b: &[u8], i: &mut usize, line: &mut usize, close: &[u8; 2]) -> Option<()> {
    let mut j = *i + 2;
    let mut lines = 0;
    loop {
        if j + 1 >= b.len() {
            return None;
        }
        if b[j] == close[0] && b[j + 1] == close[1] {
            *i = j + 2;
            *line += lines;
            return Some(());
        }
        if b[j] == b'\n' {
            lines += 1;
        }
        j += 1;
    }
}

fn tokenize(text: &str, path: &Path) -> Result<Vec<(Tok, usize)>> {
    let b = text.as_bytes();
    let (mut i, mut line) = (0usize, 1usize);
    let mut out = Vec::new();
    let is_punct = |c: u8| matches!(c, b'(' | b')' | b'{' | b'}' | b'[' | b']' | b';');
    while i < b.len() {
        let c = b[i];
        match c {
            b'\n' => {
                line += 1;
                i += 1;
            }
            _ if c.is_ascii_whitespace() => i += 1,
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                skip_block(b, &mut i, &mut line, b"*/")
                    .ok_or_else(|| parse_error(path, line, "unterminated /* comment"))?;
            }
            b'#' if b.get(i + 1) == Some(&b'{') => {
                skip_block(b, &mut i, &mut line, b"#}")
                    .ok_or_else(|| parse_error(path, line, "unterminated #{ block"))?;
            }
            // #include, #sinclude, #inputMode ...: a directive to the end of the line.
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                let start = line;
                let mut s: Vec<u8> = Vec::new();
                i += 1;
                loop {
                    match b.get(i) {
                        None => return Err(parse_error(path, start, "unterminated string")),
                        Some(b'"') => {
                            i += 1;
                            break;
                        }
                        Some(b'\\') if b.get(i + 1) == Some(&b'"') => {
                            s.push(b'"');
                            i += 2;
                        }
                        Some(&ch) => {
                            if ch == b'\n' {
                                line += 1;
                            }
                            s.push(ch);
                            i += 1;
                        }
                    }
                }
                out.push((Tok::Word(String::from_utf8_lossy(&s).into_owned()), start));
            }
            _ if is_punct(c) => {
                out.push((Tok::Punct(c as char), line));
                i += 1;
            }
            _ => {
                let start = i;
                while i < b.len() && !b[i].is_ascii_whitespace() && !is_punct(b[i]) && b[i] != b'"'
                {
                    i += 1;
                }
                out.push((Tok::Word(text[start..i].to_string()), line));
            }
        }
    }
    Ok(out)
}

/// Parses the text of an OpenFOAM dictionary file (`path` names it in errors).
pub fn parse_dict(text: &str, path: &Path) -> Result<Dict> {
    let toks = tokenize(text, path)?;
    let mut pos = 0;
    let d = parse_entries(&toks, &mut pos, None, 0, path)?;
    Ok(d)
}

/// Reads the OpenFOAM dictionary file `path`.
pub fn read_dict(path: &Path) -> Result<Dict> {
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::Missing {
            path: path.to_path_buf(),
            msg: "no such file".into(),
        },
        _ => Error::io(path, e),
    })?;
    parse_dict(&text, path)
}

/// Entries up to the `}` closing the dictionary opened at line `open` (or the end of file),
/// `depth` dictionaries deep.
fn parse_entries(
    toks: &[(Tok, usize)],
    pos: &mut usize,
    open: Option<usize>,
    depth: usize,
    path: &Path,
) -> Result<Dict> {
    if depth > crate::dict::MAX_NESTING {
        return Err(parse_error(
            path,
            open.unwrap_or(1),
            format!(
                "dictionaries nested deeper than {} levels",
                crate::dict::MAX_NESTING
            ),
        ));
    }
    let mut d = Dict::default();
    loop {
        let Some((tok, line)) = toks.get(*pos) else {
            return match open {
                Some(l) => Err(parse_error(path, l, "`{` not closed")),
                None => Ok(d),
            };
        };
        *pos += 1;
        let key = match tok {
            Tok::Punct('}') if open.is_some() => return Ok(d),
            Tok::Punct(';') => continue,
            Tok::Word(w) => w.clone(),
            Tok::Punct(c) => {
                return Err(parse_error(path, *line, format!("unexpected `{c}`")));
            }
        };
        if let Some((Tok::Punct('{'), l)) = toks.get(*pos) {
            *pos += 1;
            let sub = parse_entries(toks, pos, Some(*l), depth + 1, path)?;
            d.entries.push((key, DictEntry::Dict(sub)));
            continue;
        }
        let mut value = Vec::new();
        let mut depth = 0i32;
        loop {
            let Some((tok, l)) = toks.get(*pos) else {
                return Err(parse_error(
                    path,
                    *line,
                    format!("entry `{key}` not ended by `;`"),
                ));
            };
            *pos += 1;
            match tok {
                Tok::Punct(';') if depth == 0 => break,
                Tok::Punct('}') if depth == 0 => {
                    return Err(parse_error(
                        path,
                        *l,
                        format!("entry `{key}` not ended by `;`"),
                    ));
                }
                Tok::Punct(c) => {
                    match c {
                        '(' | '[' | '{' => depth += 1,
                        ')' | ']' | '}' => depth -= 1,
                        _ => {}
                    }
                    value.push(c.to_string());
                }
                Tok::Word(w) => value.push(w.clone()),
            }
        }
        d.entries.push((key, DictEntry::Tokens(value)));
    }
}
