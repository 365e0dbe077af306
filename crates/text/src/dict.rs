//! Typed reading of OpenFOAM dictionary entries (looked up by OpenFOAM's own parser through
//! the shim), with errors that name the file, the key and the fix.

use crate::error::{Error, Result};

/// Parse an OpenFOAM Switch (`yes`/`no`, `on`/`off`, `true`/`false`, `y`/`n`, `t`/`f`).
pub fn parse_switch(text: &str) -> Option<bool> {
    match text.trim() {
        "yes" | "on" | "true" | "y" | "t" | "any" => Some(true),
        "no" | "off" | "false" | "n" | "f" | "none" => Some(false),
        _ => None,
    }
}

/// Parse a scalar entry (a single number).
pub fn parse_scalar(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.split_whitespace().count() != 1 {
        return None;
    }
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parse a label entry (a single integer).
pub fn parse_label(text: &str) -> Option<i64> {
    text.trim().parse::<i64>().ok()
}

/// A typed value read from a dictionary.
pub trait EntryType: Sized {
    /// What OpenFOAM calls the type, for messages.
    const WHAT: &'static str;
    /// Parse the entry's text.
    fn parse(text: &str) -> Option<Self>;
}

impl EntryType for f64 {
    const WHAT: &'static str = "a number";
    fn parse(text: &str) -> Option<Self> {
        parse_scalar(text)
    }
}

impl EntryType for i64 {
    const WHAT: &'static str = "an integer";
    fn parse(text: &str) -> Option<Self> {
        parse_label(text)
    }
}

impl EntryType for bool {
    const WHAT: &'static str = "a switch (yes/no, on/off, true/false)";
    fn parse(text: &str) -> Option<Self> {
        parse_switch(text)
    }
}

/// Split a key path `a/b/key` into the dictionary (`a/b`, empty at top level) and the key.
fn split_key(key: &str) -> (&str, &str) {
    match key.rsplit_once('/') {
        Some((dict, leaf)) => (dict, leaf),
        None => ("", key),
    }
}

fn location(file: &str, dict: &str) -> String {
    if dict.is_empty() {
        file.to_string()
    } else {
        format!("the `{dict}` dictionary of {file}")
    }
}

/// Convert an optional entry text to a value, erroring on malformed text. `key` is the
/// entry's path in the file, e.g. `solvers/"alpha.water.*"/nAlphaCorr`.
pub fn typed<T: EntryType>(file: &str, key: &str, text: Option<String>) -> Result<Option<T>> {
    match text {
        None => Ok(None),
        Some(t) => T::parse(&t).map(Some).ok_or_else(|| {
            let (dict, leaf) = split_key(key);
            Error::input(
                file,
                key,
                format!("expected {}, found `{}`", T::WHAT, t.trim()),
                format!("write `{leaf} <{}>;` in {}", T::WHAT, location(file, dict)),
            )
        }),
    }
}

/// A required entry; `example` is a sensible value for the fix message.
pub fn required<T: EntryType>(
    file: &str,
    key: &str,
    text: Option<String>,
    example: &str,
) -> Result<T> {
    typed(file, key, text)?.ok_or_else(|| {
        let (dict, leaf) = split_key(key);
        Error::input(
            file,
            key,
            "required entry is missing",
            format!("add `{leaf} {example};` to {}", location(file, dict)),
        )
    })
}

/// Format a number as C++ iostreams do by default (precision 6, like `%g`), so log lines
/// read like OpenFOAM's.
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let sci = format!("{x:.5e}");
    let (mant, exp) = sci.split_once('e').expect("exponent");
    let e: i32 = exp.parse().expect("integer exponent");
    if !(-4..6).contains(&e) {
        let mant = trim_zeros(mant);
        let sign = if e < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", e.abs())
    } else {
        let decimals = (5 - e).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}")).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmt_g_matches_cpp_defaults() {
        assert_eq!(fmt_g(0.0), "0");
        assert_eq!(fmt_g(1.0), "1");
        assert_eq!(fmt_g(0.001), "0.001");
        assert_eq!(fmt_g(0.00012345678), "0.000123457");
        assert_eq!(fmt_g(1.2345e-5), "1.2345e-05");
        assert_eq!(fmt_g(123456.0), "123456");
        assert_eq!(fmt_g(1234567.0), "1.23457e+06");
        assert_eq!(fmt_g(0.130273), "0.130273");
        assert_eq!(fmt_g(-2.5), "-2.5");
        assert_eq!(fmt_g(0.9999999), "1");
    }

    #[test]
    fn switches_and_numbers() {
        assert_eq!(parse_switch("yes"), Some(true));
        assert_eq!(parse_switch("off"), Some(false));
        assert_eq!(parse_switch("maybe"), None);
        assert_eq!(parse_scalar("1e-8"), Some(1e-8));
        assert_eq!(parse_scalar("1 2"), None);
        assert_eq!(parse_label("3"), Some(3));
        assert_eq!(parse_label("3.5"), None);
    }

    #[test]
    fn malformed_entry_names_key_and_fix() {
        let e = typed::<i64>("system/fvSolution", "nAlphaCorr", Some("two".into())).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("system/fvSolution") && m.contains("nAlphaCorr") && m.contains("fix"));
        let e = required::<f64>("system/controlDict", "maxAlphaCo", None, "1").unwrap_err();
        assert!(e
            .to_string()
            .contains("add `maxAlphaCo 1;` to system/controlDict"));
        let e = required::<i64>(
            "system/fvSolution",
            "solvers/\"alpha.water.*\"/nLimiterIter",
            None,
            "3",
        )
        .unwrap_err();
        assert!(e
            .to_string()
            .contains("add `nLimiterIter 3;` to the `solvers/\"alpha.water.*\"` dictionary of system/fvSolution"));
    }
}
