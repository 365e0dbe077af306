//! The lexer of OpenFOAM text: words, strings, punctuation and `#{ #}` blocks, with the byte
//! range and the line of each token; blanks and comments (`//`, `/* */`) are skipped.
//!
//! A word is what OpenFOAM reads as a word or a number: it ends at a blank, a quote, one of
//! `; { } [ ]` or a comment, and holds parentheses as long as they balance (`div(phi,U)`,
//! `List<scalar>`); a `(` right after a run of digits starts a list (`3(0 1 2)`). `${...}` is
//! one word up to its matching `}` (`${..master.patchFields}`).

/// A token's kind and text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tok<'a> {
    /// A word: keyword, number, `List<scalar>`, `$macro`, `#directive`, ...
    Word(&'a str),
    /// One of `( ) { } [ ] ;`.
    Punct(u8),
    /// A double-quoted string: its text between the quotes, escapes as written.
    Str(&'a str),
    /// A `#{ ... #}` verbatim block: its whole text.
    Verbatim(&'a str),
}

impl std::fmt::Display for Tok<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Word(w) => write!(f, "`{w}`"),
            Tok::Punct(c) => write!(f, "`{}`", *c as char),
            Tok::Str(s) => write!(f, "\"{s}\""),
            Tok::Verbatim(_) => write!(f, "a #{{ #}} block"),
        }
    }
}

/// A token with the byte range it spans in the text and the 1-based line it starts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Token<'a> {
    /// The kind and text.
    pub tok: Tok<'a>,
    /// Byte offset of the first byte.
    pub start: usize,
    /// Byte offset past the last byte.
    pub end: usize,
    /// 1-based line of the first byte.
    pub line: usize,
}

/// A lexical error: the line and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct LexError {
    /// 1-based line where the bad token starts.
    pub line: usize,
    /// What is wrong.
    pub msg: String,
}

/// Whether `c` is one of the punctuation tokens `( ) { } [ ] ;`.
pub fn is_punct(c: u8) -> bool {
    matches!(c, b'(' | b')' | b'{' | b'}' | b'[' | b']' | b';')
}

/// The text of a string token with `\"` and `\\` unescaped.
pub fn unescape(s: &str) -> String {
    if !s.contains('\\') {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        match (c, chars.clone().next()) {
            ('\\', Some(n @ ('"' | '\\'))) => {
                out.push(n);
                chars.next();
            }
            _ => out.push(c),
        }
    }
    out
}

/// Splits OpenFOAM text into tokens.
#[derive(Debug, Clone)]
pub struct Lexer<'a> {
    s: &'a str,
    pos: usize,
    line: usize,
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `s`.
    pub fn new(s: &'a str) -> Self {
        Lexer { s, pos: 0, line: 1 }
    }

    /// The whole text.
    pub fn text(&self) -> &'a str {
        self.s
    }

    /// Byte offset of the next unread byte.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// 1-based line of [`Lexer::pos`].
    pub fn line(&self) -> usize {
        self.line
    }

    fn bytes(&self) -> &'a [u8] {
        self.s.as_bytes()
    }

    /// Moves to byte `end` (not before the current position), counting new lines.
    fn advance_to(&mut self, end: usize) {
        let end = end.min(self.s.len()).max(self.pos);
        self.line += self.bytes()[self.pos..end]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        self.pos = end;
    }

    /// Skips blanks and comments.
    pub fn skip_blank(&mut self) -> Result<(), LexError> {
        let b = self.bytes();
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                if b[self.pos] == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            }
            let rest = &b[self.pos..];
            if rest.starts_with(b"//") {
                let n = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
                self.advance_to(self.pos + n);
            } else if rest.starts_with(b"/*") {
                match self.s[self.pos + 2..].find("*/") {
                    Some(n) => self.advance_to(self.pos + 2 + n + 2),
                    None => {
                        return Err(LexError {
                            line: self.line,
                            msg: "unterminated /* comment".into(),
                        })
                    }
                }
            } else {
                return Ok(());
            }
        }
    }

    /// Whether only blanks (no new line) separate the position from the next token.
    pub fn next_on_same_line(&self) -> bool {
        let mut probe = self.clone();
        let line = probe.line;
        probe.skip_blank().is_ok() && probe.line == line && probe.pos < self.s.len()
    }

    /// The next token without consuming it.
    pub fn peek(&self) -> Result<Option<Token<'a>>, LexError> {
        self.clone().next_token()
    }

    /// The next token, `None` at the end of the text.
    pub fn next_token(&mut self) -> Result<Option<Token<'a>>, LexError> {
        self.skip_blank()?;
        let b = self.bytes();
        if self.pos >= b.len() {
            return Ok(None);
        }
        let (start, line) = (self.pos, self.line);
        let token = |tok, end| Token {
            tok,
            start,
            end,
            line,
        };
        let c = b[start];
        if is_punct(c) {
            self.pos += 1;
            return Ok(Some(token(Tok::Punct(c), start + 1)));
        }
        let err = |msg: &str| LexError {
            line,
            msg: msg.into(),
        };
        if c == b'"' {
            let mut i = start + 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            if i >= b.len() {
                return Err(err("unterminated string"));
            }
            self.advance_to(i + 1);
            return Ok(Some(token(Tok::Str(&self.s[start + 1..i]), i + 1)));
        }
        if b[start..].starts_with(b"#{") {
            let n = self.s[start + 2..]
                .find("#}")
                .ok_or_else(|| err("unterminated #{ block"))?;
            let end = start + 2 + n + 2;
            self.advance_to(end);
            return Ok(Some(token(Tok::Verbatim(&self.s[start..end]), end)));
        }
        let end = if b[start..].starts_with(b"${") {
            let mut depth = 0usize;
            let mut end = None;
            for (k, &ch) in b[start..].iter().enumerate() {
                match ch {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = Some(start + k + 1);
                            break;
                        }
                    }
                    _ => {}
                }
            }
            end.ok_or_else(|| err("`${` without `}`"))?
        } else {
            self.word_end(start)
        };
        self.advance_to(end);
        Ok(Some(token(Tok::Word(&self.s[start..end]), end)))
    }

    /// The end of the word starting at `start`.
    fn word_end(&self, start: usize) -> usize {
        let b = self.bytes();
        let mut i = start;
        let mut parens = 0usize;
        while i < b.len() {
            let c = b[i];
            let comment = c == b'/' && matches!(b.get(i + 1), Some(b'/' | b'*'));
            if comment || c == b'"' || matches!(c, b';' | b'{' | b'}' | b'[' | b']') {
                break;
            }
            if parens == 0 && c.is_ascii_whitespace() {
                break;
            }
            match c {
                // a size in front of a list: `3(0 1 2)`
                b'(' if b[start..i].iter().all(u8::is_ascii_digit) => break,
                b'(' => parens += 1,
                b')' if parens == 0 => break,
                b')' => parens -= 1,
                b'\n' => break,
                _ => {}
            }
            i += 1;
        }
        i
    }
}
