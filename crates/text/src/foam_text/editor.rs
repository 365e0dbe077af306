//! The editor: setting one entry of an OpenFOAM dictionary file by key path, as text, keeping the rest of
//! the file (comments, layout, `#include`s, macros) as it is.
//!
//! A key path is `dict/subDict/key`; an integer segment picks an element of a list value, e.g.
//! `blocks/2/0` is the first cell count of the first block of a blockMeshDict
//! (`blocks ( hex (0 1 2 3 4 5 6 7) (20 20 1) simpleGrading (1 1 1) );`), and a word segment
//! inside a list picks a `name { ... }` dictionary of the list (`boundary/top/type`).
//!
//! The new value must have the type of the value it replaces ([`ValueKind`]), so that a
//! cell count cannot become `2.5` nor a model name a number.

use crate::error::{Error, Result};
use std::ops::Range;

pub use super::editor_find::{find, function_names, keys};

/// The kind of an existing value, which a new value must match.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueKind {
    /// An integer (OpenFOAM label), e.g. a cell count.
    Integer,
    /// A floating-point number.
    Number,
    /// A switch (`yes`/`no`/`on`/`off`/`true`/`false`).
    Switch,
    /// A word, e.g. a model name.
    Word,
    /// A quoted string.
    Text,
    /// A list of `n` numbers, e.g. a vector.
    Numbers(usize),
    /// A `$macro`, `#eval` or other expression: any number or word.
    Expression,
    /// Anything else (a dictionary, a list of mixed items, several tokens): raw text.
    Other,
}

impl ValueKind {
    /// The name used in error messages.
    pub fn describe(&self) -> String {
        match self {
            ValueKind::Integer => "an integer".into(),
            ValueKind::Number => "a number".into(),
            ValueKind::Switch => "a switch (true/false)".into(),
            ValueKind::Word => "a word".into(),
            ValueKind::Text => "a string".into(),
            ValueKind::Numbers(n) => format!("a list of {n} numbers"),
            ValueKind::Expression => "an expression".into(),
            ValueKind::Other => "the text of an entry".into(),
        }
    }
}

/// A value given by the study for an entry.
#[derive(Debug, Clone, PartialEq)]
pub enum NewValue {
    /// An integer.
    Integer(i64),
    /// A floating-point number.
    Number(f64),
    /// A boolean.
    Bool(bool),
    /// A string (a word, or raw text).
    Text(String),
    /// A list of numbers.
    Numbers(Vec<f64>),
}

impl NewValue {
    /// The value as written in a CSV cell or a folder listing.
    pub fn label(&self) -> String {
        match self {
            NewValue::Integer(i) => i.to_string(),
            NewValue::Number(x) => fmt_number(*x),
            NewValue::Bool(b) => b.to_string(),
            NewValue::Text(s) => s.clone(),
            NewValue::Numbers(v) => format!(
                "({})",
                v.iter()
                    .map(|x| fmt_number(*x))
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        }
    }

    /// The value as a number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            NewValue::Integer(i) => Some(*i as f64),
            NewValue::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// The text replacing a value of kind `kind`, or why the value does not fit it.
    pub fn text_for(&self, kind: &ValueKind) -> Result<String> {
        let wrong = || {
            Err(usage(format!(
                "the value `{}` is {}, but the entry holds {}",
                self.label(),
                self.describe(),
                kind.describe()
            )))
        };
        match (kind, self) {
            (ValueKind::Integer, NewValue::Integer(i)) => Ok(i.to_string()),
            (ValueKind::Integer, NewValue::Number(x)) if x.fract() == 0.0 && x.abs() < 9e15 => {
                Ok(format!("{}", *x as i64))
            }
            (ValueKind::Number | ValueKind::Expression, NewValue::Integer(i)) => Ok(i.to_string()),
            (ValueKind::Number | ValueKind::Expression, NewValue::Number(x)) => Ok(fmt_number(*x)),
            (ValueKind::Switch, NewValue::Bool(b)) => Ok(b.to_string()),
            (ValueKind::Switch, NewValue::Text(s)) if crate::dict::parse_switch(s).is_some() => {
                Ok(s.clone())
            }
            (ValueKind::Word | ValueKind::Expression, NewValue::Text(s)) if is_word(s) => {
                Ok(s.clone())
            }
            (ValueKind::Text, NewValue::Text(s)) => Ok(format!("\"{s}\"")),
            (ValueKind::Numbers(n), NewValue::Numbers(v)) if v.len() == *n => Ok(self.label()),
            // a list written as text, "(0.1 0.2 0.3)"
            (ValueKind::Numbers(n), NewValue::Text(s))
                if s.trim().starts_with('(')
                    && s.trim().ends_with(')')
                    && s.trim()[1..s.trim().len() - 1]
                        .split_whitespace()
                        .map(|w| w.parse::<f64>().ok())
                        .collect::<Option<Vec<_>>>()
                        .is_some_and(|v| v.len() == *n) =>
            {
                Ok(s.trim().to_string())
            }
            (ValueKind::Other, NewValue::Text(s)) => Ok(s.clone()),
            (ValueKind::Other, v) => Ok(v.label()),
            _ => wrong(),
        }
    }

    fn describe(&self) -> String {
        match self {
            NewValue::Integer(_) => "an integer".into(),
            NewValue::Number(_) => "a number".into(),
            NewValue::Bool(_) => "a boolean".into(),
            NewValue::Text(s) if is_word(s) => "a word".into(),
            NewValue::Text(_) => "a text with blanks or punctuation".into(),
            NewValue::Numbers(v) => format!("a list of {} numbers", v.len()),
        }
    }
}

/// A number as OpenFOAM reads it back exactly (shortest round-trip form).
pub fn fmt_number(x: f64) -> String {
    let (s, e) = (format!("{x}"), format!("{x:e}"));
    if e.len() < s.len() {
        e
    } else {
        s
    }
}

/// A word of an OpenFOAM dictionary: no blanks, quotes or punctuation.
fn is_word(s: &str) -> bool {
    !s.is_empty()
        && !s
            .chars()
            .any(|c| c.is_whitespace() || "\"(){}[];".contains(c))
}

/// What a key path leads to: the byte range to replace and the kind of the value there.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Byte range of the old value in the file's text.
    pub span: Range<usize>,
    /// The kind of the old value.
    pub kind: ValueKind,
    /// The old value's text.
    pub old: String,
}

/// Label (integer) entries of OpenFOAM and cfdemSolverVOF dictionaries besides the
/// `nSomething` counts; other integer-looking values (`cAlpha 1;`) are scalars.
const LABEL_KEYS: &[&str] = &[
    "couplingInterval",
    "maxCellsPerParticle",
    "subSamples",
    "writePrecision",
    "timePrecision",
    "purgeWrite",
    "maxIter",
    "minIter",
];

/// Whether the integer at `path` is an OpenFOAM label: an `nName` count, one of
/// [`LABEL_KEYS`], or a vertex number / cell count of a blockMeshDict block (not a grading).
pub(super) fn is_label(path: &[&str], before: &[String]) -> bool {
    let name = path
        .iter()
        .rev()
        .find(|s| s.parse::<usize>().is_err())
        .copied()
        .unwrap_or("");
    let count = name.len() > 1
        && name.starts_with('n')
        && name[1..].starts_with(|c: char| c.is_ascii_uppercase());
    let block = path.first() == Some(&"blocks")
        && path.len() > 1
        && !before.iter().any(|w| w.ends_with("Grading"));
    count || LABEL_KEYS.contains(&name) || block
}

/// Replaces the value at `path` of `text` by `value`, checking its kind.
pub fn set(text: &str, path: &[&str], value: &NewValue) -> Result<String> {
    let t = find(text, path)?;
    let new = value.text_for(&t.kind)?;
    Ok(format!(
        "{}{}{}",
        &text[..t.span.start],
        new,
        &text[t.span.end..]
    ))
}

/// A key-path error with message `msg`.
pub(crate) fn usage(msg: impl Into<String>) -> Error {
    Error::Usage(msg.into())
}
