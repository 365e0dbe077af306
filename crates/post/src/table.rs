//! The one reader of the whitespace tables that the solver and OpenFOAM's function objects
//! write (`particleTrack.dat`, `surfaceElevation.dat`, `postProcessing/<fo>/<t>/*.dat`):
//! `#` lines (comments; the header names the columns) and rows of numbers.
//!
//! [`lines`] is the lexical layer every reader uses: trimmed non-empty lines, each a header
//! (the words after `#`) or data (the words), with its 1-based line number; [`number`]
//! reads a word with an error naming the file and the line. [`Table`] reads a whole file
//! the lenient way the study metrics need; the settling track and the pouring series take
//! their columns by name from the same lines, with the errors of their formats.

use super::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One line of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Line<'a> {
    /// `# a b c`: the words after the `#` (split at whitespace).
    Header(&'a str),
    /// The words of a data line.
    Data(Vec<&'a str>),
}

/// The trimmed, non-empty lines of `text` with their 1-based numbers.
pub fn lines(text: &str) -> impl Iterator<Item = (usize, Line<'_>)> {
    text.lines().enumerate().filter_map(|(k, line)| {
        let s = line.trim();
        if s.is_empty() {
            None
        } else if let Some(h) = s.strip_prefix('#') {
            Some((k + 1, Line::Header(h)))
        } else {
            Some((k + 1, Line::Data(s.split_whitespace().collect())))
        }
    })
}

/// `word` as a number, or an [`Error::Parse`] at `path`:`line`.
pub fn number(word: &str, path: &Path, line: usize) -> Result<f64> {
    word.parse::<f64>().map_err(|_| Error::Parse {
        path: path.to_path_buf(),
        line,
        msg: format!("`{word}` is not a number"),
    })
}

/// A whole table: the column names and the numeric rows.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Table {
    /// The file read.
    pub path: PathBuf,
    /// Column names: the last `#` line with as many words as the first row has values
    /// (empty if there is none).
    pub names: Vec<String>,
    /// The rows that are all numbers. Parentheses are ignored, so OpenFOAM's probe vectors
    /// `(1 2 3)` are three columns.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads the table file `path`.
    pub fn read(path: &Path) -> Result<Table> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Ok(Table::parse(&String::from_utf8_lossy(&bytes), path))
    }

    /// Parses the text of a table file (`path` names it).
    pub fn parse(text: &str, path: &Path) -> Table {
        let mut headers: Vec<Vec<String>> = Vec::new();
        let mut rows = Vec::new();
        for (_, line) in lines(text) {
            match line {
                Line::Header(h) => headers.push(h.split_whitespace().map(String::from).collect()),
                Line::Data(words) => {
                    let row: Option<Vec<f64>> = words
                        .iter()
                        .flat_map(|w| w.split(['(', ')']))
                        .filter(|w| !w.is_empty())
                        .map(|w| w.parse().ok())
                        .collect();
                    if let Some(r) = row.filter(|r| !r.is_empty()) {
                        rows.push(r);
                    }
                }
            }
        }
        let ncol = rows.first().map_or(0, Vec::len);
        let names = headers
            .into_iter()
            .rev()
            .find(|h| h.len() == ncol)
            .unwrap_or_default();
        Table {
            path: path.to_path_buf(),
            names,
            rows,
        }
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_rows_vectors_and_numbers() {
        let text = "# a comment\n# Time p (U)\n0 1 (2 3 4)\n\n  1 2 (3 4 5)  \nnot numbers\n";
        let t = Table::parse(text, Path::new("f"));
        assert!(t.names.is_empty(), "no header with 5 names");
        assert_eq!(
            t.rows,
            [[0.0, 1.0, 2.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0, 5.0]]
        );
        let t = Table::parse("# Time a\n# t x\n0 1\n", Path::new("f"));
        assert_eq!(t.names, ["t", "x"]);
        assert_eq!(t.column("x"), Some(1));
        let l: Vec<_> = lines("\n# h\n 1 2 \n").collect();
        assert_eq!(
            l,
            [(2, Line::Header(" h")), (3, Line::Data(vec!["1", "2"]))]
        );
        let e = number("x1", Path::new("f"), 3).unwrap_err().to_string();
        assert_eq!(e, "f:3: `x1` is not a number");
        assert!(Table::read(Path::new("/no/such/table")).is_err());
    }
}
