//! The recursive-descent reader behind [`super::find`] and [`super::keys`]: the tree of
//! entries with the text range of each value.

use super::*;

/// A small recursive-descent reader of OpenFOAM dictionary syntax.
pub(super) struct Parser<'a> {
    pub(super) text: &'a str,
    pub(super) bytes: &'a [u8],
    pub(super) pos: usize,
    /// Dictionaries and lists open at `pos`.
    pub(super) depth: usize,
}

impl<'a> Parser<'a> {
    pub(super) fn new(text: &'a str) -> Self {
        Parser {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            depth: 0,
        }
    }

    /// `read` one level deeper, refused past [`crate::dict::MAX_NESTING`] levels.
    pub(super) fn nested<T>(&mut self, read: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        if self.depth >= crate::dict::MAX_NESTING {
            return Err(usage(format!(
                "line {}: dictionaries and lists nested deeper than {} levels",
                self.line(),
                crate::dict::MAX_NESTING
            )));
        }
        self.depth += 1;
        let r = read(self);
        self.depth -= 1;
        r
    }

    pub(super) fn line(&self) -> usize {
        self.text[..self.pos.min(self.text.len())]
            .matches('\n')
            .count()
            + 1
    }

    /// Skips blanks and comments.
    pub(super) fn skip(&mut self) {
        loop {
            while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            if self.text[self.pos..].starts_with("//") {
                while self.pos < self.bytes.len() && self.bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else if self.text[self.pos..].starts_with("/*") {
                self.pos = self.text[self.pos + 2..]
                    .find("*/")
                    .map_or(self.bytes.len(), |k| self.pos + 2 + k + 2);
            } else {
                return;
            }
        }
    }

    pub(super) fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    /// Entries until `}` (when `inner`) or the end of the text.
    pub(super) fn entries(&mut self, inner: bool) -> Result<Vec<(String, Node)>> {
        self.nested(|p| p.entries_here(inner))
    }

    /// [`Parser::entries`] at the current depth.
    pub(super) fn entries_here(&mut self, inner: bool) -> Result<Vec<(String, Node)>> {
        let mut out = Vec::new();
        loop {
            self.skip();
            match self.peek() {
                None if inner => return Err(usage(format!("line {}: missing `}}`", self.line()))),
                None => return Ok(out),
                Some(b'}') if inner => {
                    self.pos += 1;
                    return Ok(out);
                }
                Some(b';') => {
                    self.pos += 1;
                    continue;
                }
                // a file whose body is a list (particle positions: `N ( ... )`): no entries
                Some(b'(') if !inner => {
                    self.item()?;
                    continue;
                }
                _ => {}
            }
            let start = self.pos;
            let key = self.atom()?;
            let key_text = self.text[key.clone()].trim_matches('"').to_string();
            if key_text.starts_with('#') {
                // #include "file", #inputMode merge, #remove x: directive and its argument
                let end = self.text[self.pos..]
                    .find('\n')
                    .map_or(self.bytes.len(), |k| self.pos + k);
                self.pos = end;
                continue;
            }
            self.skip();
            if self.peek() == Some(b'{') {
                self.pos += 1;
                let body_start = self.pos;
                let entries = self.entries(true)?;
                out.push((
                    key_text,
                    Node::Dict {
                        span: body_start - 1..self.pos,
                        entries,
                    },
                ));
                continue;
            }
            if !inner && crate::dict::parse_label(&key_text).is_some() && self.peek() == Some(b'(')
            {
                // the count of a top-level list
                continue;
            }
            if key_text.starts_with('$') {
                // macro expansion of a dictionary: `$name;` or `$name`
                if self.peek() == Some(b';') {
                    self.pos += 1;
                }
                continue;
            }
            let (span, items) = self.value_until_semicolon(start)?;
            out.push((key_text, Node::Value { span, items }));
        }
    }

    /// Value tokens up to the `;` ending the entry that began at `start`.
    pub(super) fn value_until_semicolon(
        &mut self,
        start: usize,
    ) -> Result<(Range<usize>, Vec<Item>)> {
        let mut items = Vec::new();
        let mut first: Option<usize> = None;
        let mut last = self.pos;
        loop {
            self.skip();
            match self.peek() {
                None => {
                    self.pos = start;
                    return Err(usage(format!("line {}: entry without `;`", self.line())));
                }
                Some(b';') => {
                    self.pos += 1;
                    let s = first.unwrap_or(last);
                    return Ok((s..last, items));
                }
                Some(b'}') => {
                    self.pos = start;
                    return Err(usage(format!(
                        "line {}: entry without `;` before `}}`",
                        self.line()
                    )));
                }
                _ => {
                    let it = self.item()?;
                    first.get_or_insert(it.span().start);
                    last = it.span().end;
                    items.push(it);
                }
            }
        }
    }

    /// One value item: a list, a dictionary (in a list) or an atom.
    pub(super) fn item(&mut self) -> Result<Item> {
        self.nested(Self::item_here)
    }

    /// [`Parser::item`] at the current depth.
    pub(super) fn item_here(&mut self) -> Result<Item> {
        self.skip();
        let start = self.pos;
        match self.peek() {
            Some(b'(') | Some(b'[') => {
                let close = if self.peek() == Some(b'(') {
                    b')'
                } else {
                    b']'
                };
                self.pos += 1;
                let mut inner = Vec::new();
                loop {
                    self.skip();
                    match self.peek() {
                        None => return Err(usage(format!("line {}: missing `)`", self.line()))),
                        Some(c) if c == close => {
                            self.pos += 1;
                            return Ok(Item::List(start..self.pos, inner));
                        }
                        Some(b';') => {
                            // entries inside a list of dictionaries' bodies are read by Dict
                            self.pos += 1;
                        }
                        _ => inner.push(self.item()?),
                    }
                }
            }
            Some(b'{') => {
                self.pos += 1;
                let entries = self.entries(true)?;
                Ok(Item::Dict(start..self.pos, entries))
            }
            _ => Ok(Item::Atom(self.atom()?)),
        }
    }

    /// A word, number, quoted string, `$macro` or `#directive` (with its `{...}` body).
    pub(super) fn atom(&mut self) -> Result<Range<usize>> {
        let start = self.pos;
        match self.peek() {
            Some(b'"') => {
                self.pos += 1;
                while let Some(c) = self.peek() {
                    self.pos += 1;
                    if c == b'\\' {
                        self.pos += 1;
                    } else if c == b'"' {
                        return Ok(start..self.pos);
                    }
                }
                Err(usage(format!("line {}: unterminated string", self.line())))
            }
            Some(b'$') if self.text[self.pos..].starts_with("${") => {
                // scoped macro `${..master.patchFields}`, nested `${_${FOAM_EXECUTABLE}}`
                let mut depth = 0;
                for (k, c) in self.text[self.pos..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                self.pos += k + 1;
                                return Ok(start..self.pos);
                            }
                        }
                        _ => {}
                    }
                }
                Err(usage(format!("line {}: `${{` without `}}`", self.line())))
            }
            Some(b'#') if self.text[self.pos..].starts_with("#{") => {
                let end = self.text[self.pos..]
                    .find("#}")
                    .ok_or_else(|| usage(format!("line {}: `#{{` without `#}}`", self.line())))?;
                self.pos += end + 2;
                Ok(start..self.pos)
            }
            Some(c) if b"(){}[];".contains(&c) => Err(usage(format!(
                "line {}: unexpected `{}`",
                self.line(),
                c as char
            ))),
            None => Err(usage(format!(
                "line {}: unexpected end of file",
                self.line()
            ))),
            _ => {
                let directive = self.peek() == Some(b'#');
                // braces of a `#eval{...}` body; parentheses of a word like `div(phi,U)`
                let (mut depth, mut parens) = (0i32, 0i32);
                while let Some(c) = self.peek() {
                    if depth == 0 && parens == 0 && (c.is_ascii_whitespace() || b";}]".contains(&c))
                    {
                        break;
                    }
                    match c {
                        b'(' if !directive || depth > 0 => parens += 1,
                        b')' if parens == 0 && depth == 0 => break,
                        b')' => parens -= 1,
                        b'{' if directive => depth += 1,
                        b'{' => break,
                        b'}' => depth -= 1,
                        _ => {}
                    }
                    self.pos += 1;
                    if directive && depth == 0 && c == b'}' {
                        break;
                    }
                }
                if directive && self.pos < self.bytes.len() && depth == 0 {
                    // `#eval {` with a blank before the body
                    let save = self.pos;
                    self.skip();
                    if self.peek() == Some(b'{') && self.text[start..save].starts_with("#eval") {
                        let body = self.item()?;
                        return Ok(start..body.span().end);
                    }
                    self.pos = save;
                }
                if self.pos == start {
                    return Err(usage(format!("line {}: unexpected character", self.line())));
                }
                Ok(start..self.pos)
            }
        }
    }
}
