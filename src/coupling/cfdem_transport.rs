//! CFDEMcoupling-PFM's multiphase transportProperties (cfdemSolverMultiphase's
//! multiphaseMixture: `phases ( water { ... } air { ... } ); sigmas ( (air water) 0.07 );`)
//! written as interFoam's (`phases (water air); water { ... } air { ... } sigma 0.07;`),
//! which is what this solver reads (OpenFOAM's immiscibleIncompressibleTwoPhaseMixture, as
//! interFoam). The file is not rewritten: the refusal of the PFM form shows this text as
//! its fix (docs/cfdem.md, "Public CFDEMcoupling tutorials").

use std::path::Path;

use crate::error::{Error, Result};
use crate::foam_text::{Dict, Item, Value};

/// Refuse CFDEM-PFM's multiphase form of the transportProperties at `path` (`rel` names it
/// in the error) with the interFoam form as the fix. Another file (or one OpenFOAM's parser
/// will report on) passes.
pub fn check(path: &Path, rel: &str) -> Result<()> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let Ok(dict) = crate::foam_text::parse(&text, path) else {
        return Ok(());
    };
    let what = "CFDEM-PFM's multiphase form (cfdemSolverMultiphase's multiphaseMixture: \
                `phases ( name { ... } ... ); sigmas ( (a b) value );`)";
    match interfoam_equivalent(&dict, &text) {
        None => Ok(()),
        Some(Equivalent::Text(equivalent)) => Err(Error::input(
            rel,
            "phases",
            format!(
                "{what}: this solver reads interFoam's form (immiscibleIncompressibleTwoPhaseMixture); \
                 the same phases, properties and surface tension in that form follow"
            ),
            format!(
                "replace `phases` and `sigmas` by (the first phase is alpha1, as in 0/alpha.<first>):\n{equivalent}"
            ),
        )),
        Some(Equivalent::NotTwoPhases(problem)) => Err(Error::input(
            rel,
            "phases",
            format!("{what} with {problem}"),
            "keep two phases, in interFoam's form: `phases (water air); water { ... } air { ... } sigma 0.07;`",
        )),
    }
}

/// The phases of a multiphaseMixture `phases` list: each name with its dictionary.
fn pfm_phases(items: &[Item]) -> Option<Vec<(String, &Dict)>> {
    let [Item::List {
        items, open: b'(', ..
    }] = items
    else {
        return None;
    };
    let mut out = Vec::new();
    let mut it = items.iter();
    while let Some(name) = it.next() {
        let (Item::Atom(a), Some(Item::Dict(d))) = (name, it.next()) else {
            return None;
        };
        out.push((a.value(), d));
    }
    (!out.is_empty()).then_some(out)
}

/// The entries of `d` as `key value;`, one per line, indented; `text` is the file's text
/// (the values are copied as written).
fn entries(d: &Dict, text: &str) -> String {
    let mut out = String::new();
    for e in &d.entries {
        let value = match &e.value {
            Value::Items { span, .. } => text.get(span.clone()).unwrap_or("").trim(),
            _ => "{ ... }",
        };
        out += &format!("    {} {value};\n", e.key);
    }
    out
}

/// The surface tension of the pair of `a` and `b` in `sigmas ( (a b) value ... )`.
fn pair_sigma(items: &[Item], a: &str, b: &str) -> Option<String> {
    let [Item::List { items, .. }] = items else {
        return None;
    };
    let mut it = items.iter();
    while let (Some(Item::List { items: pair, .. }), Some(Item::Atom(v))) = (it.next(), it.next()) {
        let names: Vec<String> = pair
            .iter()
            .filter_map(|i| match i {
                Item::Atom(x) => Some(x.value()),
                _ => None,
            })
            .collect();
        if names.len() == 2 && names.iter().any(|n| n == a) && names.iter().any(|n| n == b) {
            return Some(v.value());
        }
    }
    None
}

/// What a multiphaseMixture file is in interFoam's form.
#[derive(Debug, PartialEq)]
pub enum Equivalent {
    /// Two phases: interFoam's text.
    Text(String),
    /// Another number of phases (interFoam's mixture has two): what is wrong.
    NotTwoPhases(String),
}

/// What the PFM form of `dict` (read from `text`) is in interFoam's form, if `phases` is
/// multiphaseMixture's list of dictionaries.
pub fn interfoam_equivalent(dict: &Dict, text: &str) -> Option<Equivalent> {
    let phases = pfm_phases(dict.items("phases")?)?;
    if phases.len() != 2 {
        let names: Vec<&str> = phases.iter().map(|(n, _)| n.as_str()).collect();
        return Some(Equivalent::NotTwoPhases(format!(
            "{} phases ({}): this solver's mixture (interFoam's) has two",
            phases.len(),
            names.join(" ")
        )));
    }
    let (a, b) = (&phases[0].0, &phases[1].0);
    let mut out = format!("phases ({a} {b});\n\n");
    for (name, d) in &phases {
        out += &format!("{name}\n{{\n{}}}\n\n", entries(d, text));
    }
    let sigma = dict
        .items("sigmas")
        .and_then(|s| pair_sigma(s, a, b))
        .unwrap_or_else(|| "0 /* no sigmas entry for this pair */".into());
    out += &format!("sigma {sigma};\n");
    Some(Equivalent::Text(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CFDEM-PFM 71aceddc tutorials/cfdemSolverMultiphase/damBreak's file, retyped with
    /// its layout (the commented-out oil phase, the comment after rho).
    const PFM: &str = "FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; }\n\
        phases\n(\n     water\n     {\n         transportModel Newtonian;\n         nu nu [ 0 2 -1 0 0 0 0 ] 1e-06;\n         rho rho [ 1 -3 0 0 0 0 0 ] 1000;\n     }\n\
        /*\n     oil { transportModel Newtonian; rho 500; }\n*/\n\
             air\n     {\n         transportModel Newtonian;\n         nu nu [ 0 2 -1 0 0 0 0 ] 1e-05;\n         rho rho [ 1 -3 0 0 0 0 0 ] 1; //100;\n     }\n);\n\n\
        sigmas\n(\n//    (water oil) 0.07\n    (air water) 0.07\n);\n";

    #[test]
    fn pfm_multiphase_to_interfoam() {
        let d = crate::foam_text::parse(PFM, Path::new("transportProperties")).unwrap();
        let Some(Equivalent::Text(out)) = interfoam_equivalent(&d, PFM) else {
            panic!("not recognised")
        };
        assert_eq!(
            out,
            "phases (water air);\n\n\
             water\n{\n    transportModel Newtonian;\n    nu nu [ 0 2 -1 0 0 0 0 ] 1e-06;\n    rho rho [ 1 -3 0 0 0 0 0 ] 1000;\n}\n\n\
             air\n{\n    transportModel Newtonian;\n    nu nu [ 0 2 -1 0 0 0 0 ] 1e-05;\n    rho rho [ 1 -3 0 0 0 0 0 ] 1;\n}\n\n\
             sigma 0.07;\n"
        );
        // the output is interFoam's form, which is not PFM's
        let back = crate::foam_text::parse(&out, Path::new("t")).unwrap();
        assert!(interfoam_equivalent(&back, &out).is_none());
        assert_eq!(back.word_list("phases").unwrap(), ["water", "air"]);
    }

    #[test]
    fn three_phases_are_named() {
        let text = "phases ( water { rho 1000; } oil { rho 500; } air { rho 1; } );\n";
        let d = crate::foam_text::parse(text, Path::new("t")).unwrap();
        let Some(Equivalent::NotTwoPhases(e)) = interfoam_equivalent(&d, text) else {
            panic!("not refused")
        };
        assert!(e.contains("3 phases (water oil air)"), "{e}");
    }
}
