//! The one tokenizer of LIGGGHTS 3.8 input scripts: logical lines and their words, each word
//! with its byte span in the original text and its physical line, read as LIGGGHTS 3.8's
//! src/input.cpp reads a script (`Input::file`, `Input::parse`, `Input::nextword`):
//!
//! - **Continuations.** A physical line whose last character other than whitespace is `&`
//!   continues on the next line. The `&` and what follows it on its line are dropped and the
//!   next line is appended directly: the whitespace before the `&` is kept, no space is added
//!   (`a&` then `b` reads `ab`). The test is made on the line as read, before comments are
//!   stripped, so a `&` at the end of a comment or inside quotes continues the line too. A
//!   `&` on the last line of the file, with nothing read after it, stays in the line (and a
//!   lone `&` at the start of the file followed by nothing ends the script, as in 3.8).
//!   Trailing whitespace of a logical line is dropped.
//! - **Comments.** `#` starts a comment to the end of the logical line unless it is inside
//!   quotes; the quote state is input.cpp's: a `"` or `'` opens, the same character closes,
//!   and the other quote character met while one is open switches to it.
//! - **Words.** Words are separated by ` \t\n\v\f\r`. A word starting with `"` or `'` runs to
//!   the next same quote and is given without its quotes (it may hold spaces and `#`); other
//!   quote characters inside a word are kept. LIGGGHTS 3.8 has no triple quotes (`"""` is an
//!   empty quoted word followed by a quote, which it refuses). Where 3.8 stops with an error
//!   (an unbalanced quote, a closing quote followed by something else than whitespace), the
//!   word is still given, and [`Word::problem`] says what LIGGGHTS would say.
//!
//! These rules were checked against /usr/bin/liggghts (Debian 3.8.0+repack1-9) with `echo
//! screen`: `print "ab&` + `cd"` prints `abcd`; `print "x  &  ` + `  y" # &` prints `x    y`
//! and swallows the next line into the comment; `print a &` as the last line (with its line
//! break) is "Illegal print command" (the `&` is a word); a lone `&` as the last line is
//! ignored; `print "a"b` is "Input line quote not followed by whitespace";
//! `variable s string "it's # x" # y` is "Illegal variable command" (no comment: 6 words).
//!
//! Variables (`$x`, `${name}`, `$(expr)`) are not substituted here: that needs the values,
//! and a caller that substitutes does so on [`Line::code`] and splits the result with
//! [`split`]. NUL bytes are read as ordinary characters (3.8's `strlen` would stop at one).

use std::ops::Range;

/// What LIGGGHTS 3.8 stops on in a word (`Input::nextword`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuoteProblem {
    /// "Unbalanced quotes in input line": no closing quote; the word runs to the end.
    Unbalanced,
    /// "Input line quote not followed by whitespace": the word ends at the closing quote.
    NotFollowedBySpace,
}

impl QuoteProblem {
    /// LIGGGHTS' message.
    pub fn message(self) -> &'static str {
        match self {
            QuoteProblem::Unbalanced => "Unbalanced quotes in input line",
            QuoteProblem::NotFollowedBySpace => "Input line quote not followed by whitespace",
        }
    }
}

/// A word of a string, as [`split`] finds it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    /// The word's bytes in the string, without its quotes.
    pub range: Range<usize>,
    /// Whether it was quoted.
    pub quoted: bool,
    /// What LIGGGHTS 3.8 stops on in it, if anything.
    pub problem: Option<QuoteProblem>,
}

/// `c` is whitespace for C's `isspace` in the C locale (and `nextword`'s separators).
pub fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// The words of `s` as `Input::nextword` splits a line (no comment stripping: see
/// [`comment_start`]).
pub fn split(s: &str) -> Vec<Piece> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    loop {
        while i < b.len() && is_space(b[i]) {
            i += 1;
        }
        if i >= b.len() {
            return out;
        }
        let q = b[i];
        if q == b'"' || q == b'\'' {
            let start = i + 1;
            match b[start..].iter().position(|&c| c == q) {
                None => {
                    out.push(Piece {
                        range: start..b.len(),
                        quoted: true,
                        problem: Some(QuoteProblem::Unbalanced),
                    });
                    return out;
                }
                Some(k) => {
                    let stop = start + k;
                    let problem = (stop + 1 < b.len() && !is_space(b[stop + 1]))
                        .then_some(QuoteProblem::NotFollowedBySpace);
                    out.push(Piece {
                        range: start..stop,
                        quoted: true,
                        problem,
                    });
                    i = stop + 1;
                }
            }
        } else {
            let start = i;
            while i < b.len() && !is_space(b[i]) {
                i += 1;
            }
            out.push(Piece {
                range: start..i,
                quoted: false,
                problem: None,
            });
        }
    }
}

/// Where the `#` comment of the (joined) line `s` starts, if it has one outside quotes
/// (`Input::parse`'s quote state).
pub fn comment_start(s: &str) -> Option<usize> {
    let mut quote = 0u8;
    for (i, &c) in s.as_bytes().iter().enumerate() {
        if c == b'#' && quote == 0 {
            return Some(i);
        }
        if c == quote {
            quote = 0;
        } else if c == b'"' || c == b'\'' {
            quote = c;
        }
    }
    None
}

/// A word of a script: its text and where it is in the original.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Word {
    /// The word as LIGGGHTS reads it (quotes stripped).
    pub text: String,
    /// Its bytes in the original text, quotes excluded: from its first byte to just after
    /// its last (over the joint when [`Word::joined`]; empty for `""`, at the closing quote).
    pub span: Range<usize>,
    /// The physical line (1-based) where it starts.
    pub line: usize,
    /// Whether it runs over a continuation (`ab&` + `cd` = `abcd`): its span then holds the
    /// `&` and the line break, which are not part of the word.
    pub joined: bool,
    /// Whether it was quoted.
    pub quoted: bool,
    /// What LIGGGHTS 3.8 stops on in it, if anything.
    pub problem: Option<QuoteProblem>,
}

/// A logical line: physical lines joined at their `&` continuations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Line {
    /// The physical line (1-based) where it starts.
    pub line: usize,
    /// The physical line where it ends (`line` but for continuations).
    pub last_line: usize,
    /// The joined text as LIGGGHTS hands it to `Input::parse` (comment included).
    pub text: String,
    /// The byte of the original of each byte of `text`.
    offsets: Vec<usize>,
    /// (byte of `text`, physical line) where each joined physical line starts.
    starts: Vec<(usize, usize)>,
}

impl Line {
    /// The text without its comment.
    pub fn code(&self) -> &str {
        &self.text[..comment_start(&self.text).unwrap_or(self.text.len())]
    }

    /// The byte of the original at byte `i` of [`Line::text`] (`i` may be its length: just
    /// after its last byte).
    pub fn offset(&self, i: usize) -> usize {
        match self.offsets.get(i) {
            Some(&o) => o,
            None => self.offsets.last().map_or(0, |&o| o + 1),
        }
    }

    /// The physical line of byte `i` of [`Line::text`].
    pub fn line_at(&self, i: usize) -> usize {
        let k = self.starts.partition_point(|&(at, _)| at <= i);
        self.starts
            .get(k.saturating_sub(1))
            .map_or(self.line, |s| s.1)
    }

    /// The words of the line (its comment left out).
    pub fn words(&self) -> Vec<Word> {
        split(self.code())
            .into_iter()
            .map(|p| {
                let r = p.range;
                let (start, end) = if r.is_empty() {
                    let o = self.offset(r.start);
                    (o, o)
                } else {
                    (self.offset(r.start), self.offset(r.end - 1) + 1)
                };
                Word {
                    text: self.text[r.clone()].to_string(),
                    span: start..end,
                    line: self.line_at(r.start),
                    joined: end - start != r.len(),
                    quoted: p.quoted,
                    problem: p.problem,
                }
            })
            .collect()
    }
}

/// The logical lines of `text` (`Input::file`), empty ones included.
pub fn lines(text: &str) -> Vec<Line> {
    let mut out = Vec::new();
    let mut cur: Option<Line> = None;
    // the `&` of the pending continuation: the next physical line is written over it
    let mut cut = 0;
    let mut offset = 0;
    // whether the file ends without a line break (its last line is then kept as read)
    let mut unterminated = false;
    for (i, phys) in text.split_inclusive('\n').enumerate() {
        let n = i + 1;
        let l = cur.get_or_insert_with(|| Line {
            line: n,
            last_line: n,
            text: String::new(),
            offsets: Vec::new(),
            starts: Vec::new(),
        });
        l.text.truncate(cut);
        l.offsets.truncate(cut);
        l.starts.push((l.text.len(), n));
        l.last_line = n;
        l.text.push_str(phys);
        l.offsets.extend(offset..offset + phys.len());
        offset += phys.len();
        if !phys.ends_with('\n') {
            unterminated = true;
            break;
        }
        let b = l.text.as_bytes();
        let end = b.iter().rposition(|&c| !is_space(c));
        match end {
            Some(m) if b[m] == b'&' => cut = m,
            _ => {
                let keep = end.map_or(0, |m| m + 1);
                l.text.truncate(keep);
                l.offsets.truncate(keep);
                out.extend(cur.take());
                cut = 0;
            }
        }
    }
    // a continuation pending at the end of the file is read as it stands, `&` and line break
    // included, unless its `&` is its first byte (3.8 then takes it for the end of the file)
    if let Some(l) = cur.filter(|_| unterminated || cut > 0) {
        out.push(l);
    }
    out
}

/// The logical lines of `text` that hold a command (at least one word), with their words.
pub fn commands(text: &str) -> Vec<(Line, Vec<Word>)> {
    lines(text)
        .into_iter()
        .filter_map(|l| {
            let w = l.words();
            (!w.is_empty()).then_some((l, w))
        })
        .collect()
}

#[cfg(test)]
#[path = "liggghts_script_tests.rs"]
mod tests;
