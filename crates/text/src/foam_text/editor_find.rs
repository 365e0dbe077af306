//! Finding a key path in the tree as written ([`super::tree`]): the byte range of the value
//! to replace and its kind. Macros and `#eval` are not expanded (the editor changes the
//! text as written: a `$macro` or `#eval` value is an [`ValueKind::Expression`]).

use std::path::Path;

use super::access::key_matches;
use super::editor::{is_label, usage, Target, ValueKind};
use super::tree::{self, AtomKind, Entry, Item, Value};
use crate::error::Result;

/// The entries a key path can name: not the directives nor the `$name;` macros.
fn named(entries: &[Entry]) -> impl Iterator<Item = &Entry> {
    entries
        .iter()
        .filter(|e| matches!(e.value, Value::Dict(_) | Value::Items { .. }))
}

/// Finds `path` (segments) in the dictionary `text`; the error says which segment is missing
/// and which keys exist there.
pub fn find(text: &str, path: &[&str]) -> Result<Target> {
    let root = tree::parse(text, Path::new(""))?;
    let mut node: Option<&Value> = None;
    let mut dict: &[Entry] = &root.entries;
    let mut items: Option<&[Item]> = None;
    let mut item: Option<&Item> = None;
    // the words just before the list elements picked by index (e.g. `simpleGrading`)
    let mut before: Vec<String> = Vec::new();
    for (k, seg) in path.iter().enumerate() {
        let here = path[..k].join("/");
        let at = if here.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in `{here}`")
        };
        if let Some(list) = items {
            // Inside a value: an index, or the name of a `name { }` dictionary of a list.
            let list = match list {
                [Item::List { items: inner, .. }] => inner.as_slice(),
                l => l,
            };
            if let Ok(i) = seg.parse::<usize>() {
                let it = list.get(i).ok_or_else(|| {
                    usage(format!(
                        "{at}: no element {i}: the value has {} elements",
                        list.len()
                    ))
                })?;
                if let Some(Item::Atom(a)) = i.checked_sub(1).and_then(|j| list.get(j)) {
                    before.push(a.text.clone());
                }
                item = Some(it);
                items = match it {
                    Item::List { items: inner, .. } => Some(inner.as_slice()),
                    _ => None,
                };
                if let Item::Dict(d) = it {
                    dict = &d.entries;
                    items = None;
                    item = None;
                    node = None;
                }
                continue;
            }
            let pos = list
                .windows(2)
                .position(|w| matches!(w[1], Item::Dict(..)) && text[w[0].span()].trim() == *seg)
                .ok_or_else(|| {
                    usage(format!(
                        "{at}: no element `{seg}` (an index or a `{seg} {{ }}` dictionary of \
                         the list)"
                    ))
                })?;
            if let Item::Dict(d) = &list[pos + 1] {
                dict = &d.entries;
            }
            items = None;
            item = None;
            node = None;
            continue;
        }
        if node.is_some() && items.is_none() && item.is_some() {
            return Err(usage(format!("{at}: `{seg}` is below a single value")));
        }
        // an exact key, else the last regular-expression key (`"alpha.water.*"`) matching it
        let all: Vec<&Entry> = named(dict).collect();
        let found = all
            .iter()
            .rev()
            .find(|e| e.key == *seg)
            .or_else(|| all.iter().rev().find(|e| key_matches(&e.key, seg)))
            .map(|e| &e.value);
        let n = found.ok_or_else(|| {
            let keys: Vec<&str> = all
                .iter()
                .map(|e| e.key.as_str())
                .filter(|k| *k != "FoamFile")
                .collect();
            usage(format!(
                "{at}: no entry `{seg}`; the entries there are: {}",
                if keys.is_empty() {
                    "(none)".to_string()
                } else {
                    keys.join(", ")
                }
            ))
        })?;
        node = Some(n);
        item = None;
        match n {
            Value::Dict(d) => {
                dict = &d.entries;
                items = None;
            }
            Value::Items { items: its, .. } => items = Some(its),
            Value::Directive(_) | Value::Macro => items = None,
        }
    }
    let (span, kind) = match (item, node) {
        (Some(it), _) => (it.span(), kind_of(text, std::slice::from_ref(it))),
        (None, Some(Value::Items { span, items })) => (span.clone(), kind_of(text, items)),
        (None, Some(Value::Dict(d))) => (d.span.clone(), ValueKind::Other),
        (None, _) => return Err(usage("the key path is empty")),
    };
    let kind = match kind {
        ValueKind::Integer if !is_label(path, &before) => ValueKind::Number,
        k => k,
    };
    let old = text[span.clone()].to_string();
    Ok(Target { span, kind, old })
}

/// The keys of the dictionary at `path` (the top level when empty).
pub fn keys(text: &str, path: &[&str]) -> Result<Vec<String>> {
    let root = tree::parse(text, Path::new(""))?;
    let mut dict: &[Entry] = &root.entries;
    for seg in path {
        match named(dict).filter(|e| e.key == *seg).last() {
            Some(Entry {
                value: Value::Dict(d),
                ..
            }) => dict = &d.entries,
            _ => return Ok(Vec::new()),
        }
    }
    Ok(named(dict).map(|e| e.key.clone()).collect())
}

fn kind_of(text: &str, items: &[Item]) -> ValueKind {
    let number = |i: &Item| matches!(i, Item::Atom(a) if a.kind == AtomKind::Word && crate::dict::parse_scalar(&a.text).is_some());
    match items {
        [Item::Atom(a)] => {
            let t = &text[a.span.clone()];
            if t.starts_with('$') || t.starts_with('#') {
                ValueKind::Expression
            } else if t.starts_with('"') {
                ValueKind::Text
            } else if crate::dict::parse_label(t).is_some() && !t.contains(['.', 'e', 'E']) {
                ValueKind::Integer
            } else if crate::dict::parse_scalar(t).is_some() {
                ValueKind::Number
            } else if crate::dict::parse_switch(t).is_some() {
                ValueKind::Switch
            } else {
                ValueKind::Word
            }
        }
        [Item::List { items: inner, .. }] if !inner.is_empty() && inner.iter().all(number) => {
            ValueKind::Numbers(inner.len())
        }
        _ => ValueKind::Other,
    }
}

/// The function objects of a controlDict's text: the keys of `functions` and the names of
/// `#includeFunc name(...)` directives anywhere in the file (the text up to the first
/// character that is not a letter, digit or `_`). Empty if the text cannot be read.
pub fn function_names(text: &str) -> Vec<String> {
    let Ok(root) = tree::parse(text, Path::new("")) else {
        return Vec::new();
    };
    let mut out = keys(text, &["functions"]).unwrap_or_default();
    fn walk(entries: &[Entry], out: &mut Vec<String>) {
        for e in entries {
            match &e.value {
                Value::Directive(args) if e.key == "#includeFunc" => {
                    if let Some(Item::Atom(a)) = args.first() {
                        let v = a.value();
                        out.push(
                            v.chars()
                                .take_while(|c| c.is_alphanumeric() || *c == '_')
                                .collect(),
                        );
                    }
                }
                Value::Dict(d) => walk(&d.entries, out),
                _ => {}
            }
        }
    }
    walk(&root.entries, &mut out);
    out
}
