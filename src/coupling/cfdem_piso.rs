//! A CFDEMcoupling cfdemSolverPiso case (single-phase: transportProperties without
//! `phases`) checked as a whole before OpenFOAM reads it: everything that must change for
//! this solver is reported in one error, each with the replacement text computed from the
//! case's own files (docs/cfdem.md, "Single-phase cases"). cfdemSolverPiso solves for the
//! kinematic pressure `p` (p/rho, no gravity in the fluid) with a PISO dictionary; this
//! solver's fluid step is interFoam's PIMPLE loop for `p_rgh` in Pa. The files are not
//! rewritten here: the conversion changes what the case says (the pressure's units and
//! meaning), so the user makes it, with the text given.

use std::path::Path;

use crate::error::{Error, Issue, Result};
use crate::foam_text::access::key_matches;
use crate::foam_text::{Dict, Item, Value};

/// The first time folder of `case` by number (`0` for CFDEM's tutorials).
fn first_time(case: &Path) -> Option<String> {
    let mut dirs: Vec<(f64, String)> = std::fs::read_dir(case)
        .ok()?
        .filter_map(|e| {
            let e = e.ok()?;
            let name = e.file_name().into_string().ok()?;
            let t: f64 = name.parse().ok()?;
            (e.path().is_dir() && t.is_finite()).then_some((t, name))
        })
        .collect();
    dirs.sort_by(|a, b| a.0.total_cmp(&b.0));
    dirs.into_iter().next().map(|(_, n)| n)
}

/// `uniform X` of `items` as X.
fn uniform(items: &[Item]) -> Option<f64> {
    match items {
        [Item::Atom(u), Item::Atom(v)] if u.text == "uniform" => v.text.parse().ok(),
        _ => None,
    }
}

/// The value of an entry as written in `text`.
fn written<'t>(v: &Value, text: &'t str) -> &'t str {
    match v {
        Value::Items { span, .. } => text.get(span.clone()).unwrap_or("").trim(),
        _ => "",
    }
}

/// `uniform X` scaled by `rho`, or the text as written (with a note) if it is not uniform.
fn scaled(v: &Value, text: &str, rho: f64, notes: &mut Vec<String>, what: &str) -> String {
    match v {
        Value::Items { items, .. } => match uniform(items) {
            Some(x) => format!("uniform {}", crate::dict::fmt_g(x * rho)),
            None => {
                notes.push(format!(
                    "{what}: multiply by rho = {}",
                    crate::dict::fmt_g(rho)
                ));
                written(v, text).to_string()
            }
        },
        _ => written(v, text).to_string(),
    }
}

/// The text of `<time>/p_rgh` for the kinematic `<time>/p` (`p`, its text `text`): the
/// dimensions in Pa, the values times `rho`, zeroGradient walls as fixedFluxPressure
/// (interFoam's wall condition for p_rgh, which keeps the flux of the walls zero with the
/// buoyancy in the fluid equation). Returns the text and notes on what must be done by hand.
pub fn p_rgh_text(p: &Dict, text: &str, rho: f64) -> (String, Vec<String>) {
    let mut notes = Vec::new();
    let mut out = String::from(
        "FoamFile { version 2.0; format ascii; class volScalarField; object p_rgh; }\n\
         dimensions      [1 -1 -2 0 0 0 0];\n",
    );
    if let Some(e) = p.entry("internalField") {
        out += &format!(
            "internalField   {};\n",
            scaled(&e.value, text, rho, &mut notes, "internalField")
        );
    }
    out += "boundaryField\n{\n";
    for patch in p
        .dict("boundaryField")
        .map(|d| &d.entries[..])
        .unwrap_or(&[])
    {
        let Value::Dict(d) = &patch.value else {
            continue;
        };
        let quoted = if patch.key.contains(['*', '|', '(', '.']) {
            format!("\"{}\"", patch.key)
        } else {
            patch.key.clone()
        };
        out += &format!("    {quoted}\n    {{\n");
        let kind = d.word("type").unwrap_or("");
        for e in &d.entries {
            let v = match (e.key.as_str(), kind) {
                ("type", "zeroGradient") => "fixedFluxPressure".to_string(),
                ("value" | "p0" | "refValue", _) => {
                    let what = format!("boundaryField/{}/{}", patch.key, e.key);
                    scaled(&e.value, text, rho, &mut notes, &what)
                }
                _ => written(&e.value, text).to_string(),
            };
            out += &format!("        {:<15} {v};\n", e.key);
        }
        out += "    }\n";
    }
    out += "}\n";
    (out, notes)
}

/// The issues of fvSolution (`d`, text `text`) for a cfdemSolverPiso case.
fn fv_solution_issues(d: &Dict, text: &str, issues: &mut Vec<Issue>) {
    let solvers: &[crate::foam_text::Entry] =
        d.dict("solvers").map(|s| &s.entries[..]).unwrap_or(&[]);
    let matches = |name: &str| solvers.iter().any(|e| key_matches(&e.key, name));
    const F: &str = "system/fvSolution";
    let piso_dict = d.entry("PISO").is_some() && d.entry("PIMPLE").is_none();
    let piso_solvers = matches("p") && !matches("p_rgh");
    if !piso_dict && !piso_solvers {
        // this solver's own layout: OpenFOAM reports what else is missing
        return;
    }
    if piso_solvers {
        let p = solvers.iter().find(|e| key_matches(&e.key, "p"));
        let p_final = solvers.iter().find(|e| key_matches(&e.key, "pFinal"));
        let body = |e: Option<&crate::foam_text::Entry>| match e.map(|e| &e.value) {
            Some(Value::Dict(x)) => {
                let t = text.get(x.span.clone()).unwrap_or("{ }");
                t.split_whitespace().collect::<Vec<_>>().join(" ")
            }
            _ => "{ solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0; }".to_string(),
        };
        issues.push(Issue {
            key: format!("{F}: solvers/p_rgh"),
            problem: "no solver for p_rgh, p_rghFinal and pcorrFinal (cfdemSolverPiso solves `p`): \
                      this solver's pressure is p_rgh, with interFoam's pcorr at the start"
                .into(),
            fix: format!(
                "name the pressure solvers `\"(p_rgh|pcorr)\" {}` and `\"(p_rgh|pcorr)Final\" {}` in place of {}",
                body(p),
                body(p_final.or(p)),
                [p, p_final]
                    .iter()
                    .flatten()
                    .map(|e| format!("`{}`", e.key))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        });
    }
    if let Some(u) = solvers.iter().find(|e| key_matches(&e.key, "U")) {
        if !matches("UFinal") {
            issues.push(Issue {
                key: format!("{F}: solvers/{}", u.key),
                problem: "no solver for UFinal (the last PIMPLE corrector solves U as UFinal)"
                    .into(),
                fix: format!("name it `\"({})(Final)?\"`", u.key.trim_matches(['(', ')'])),
            });
        }
    }
    if let (Some(piso), None) = (d.entry("PISO"), d.entry("PIMPLE")) {
        let inner = match &piso.value {
            Value::Dict(x) => x
                .entries
                .iter()
                .map(|e| format!(" {} {};", e.key, written(&e.value, text)))
                .collect::<String>(),
            _ => String::new(),
        };
        issues.push(Issue {
            key: format!("{F}: PISO"),
            problem: "the fluid step is interFoam's PIMPLE loop, which reads PIMPLE (cfdemSolverPiso's PISO is PIMPLE with one outer corrector)".into(),
            fix: format!("rename it: `PIMPLE {{ nOuterCorrectors 1;{inner} }}`"),
        });
    }
}

/// Check the case folder `case` if it is a cfdemSolverPiso case; all conversions it needs
/// in one error.
pub fn check(case: &Path) -> Result<()> {
    let read = |rel: &str| {
        let path = case.join(rel);
        let text = std::fs::read_to_string(&path).ok()?;
        let dict = crate::foam_text::parse(&text, &path).ok()?;
        Some((dict, text))
    };
    let Some((tp, _)) = read("constant/transportProperties") else {
        return Ok(());
    };
    if tp.entry("phases").is_some() || tp.entry("transportModel").is_none() {
        return Ok(());
    }
    let Some(time) = first_time(case) else {
        return Ok(());
    };
    let mut issues = Vec::new();
    let has = |f: &str| case.join(&time).join(f).is_file();
    let pa = |rel: &str| {
        read(rel)
            .and_then(|(d, _)| d.tokens("dimensions"))
            .map(|t| t.join(" "))
            == Some("[ 1 -1 -2 0 0 0 0 ]".to_string())
    };
    if has("p") && !has("p_rgh") && !pa(&format!("{time}/p")) {
        let rho = read(&format!("{time}/rho"))
            .and_then(|(d, _)| d.items("internalField").and_then(uniform))
            .unwrap_or(1.0);
        let (p, text) = read(&format!("{time}/p")).unwrap_or_default();
        let (p_rgh, notes) = p_rgh_text(&p, &text, rho);
        let notes = if notes.is_empty() {
            String::new()
        } else {
            format!(" (by hand: {})", notes.join("; "))
        };
        issues.push(Issue {
            key: format!("{time}/p"),
            problem: format!(
                "cfdemSolverPiso's kinematic pressure p (p/rho, no gravity in its fluid); this solver's is {time}/p_rgh = p - rho g.h in Pa, with gravity (constant/g) in the fluid"
            ),
            fix: format!(
                "write {time}/p_rgh (values times rho = {}{notes}):\n{p_rgh}",
                crate::dict::fmt_g(rho)
            ),
        });
    }
    if has("p") && !has("p_rgh") && pa(&format!("{time}/p")) {
        issues.push(Issue {
            key: format!("{time}/p"),
            problem: format!(
                "a pressure p in Pa without {time}/p_rgh: this solver's pressure field is {time}/p_rgh = p - rho g.h (cfdemSolverPiso's p is the kinematic pressure p/rho, without gravity)"
            ),
            fix: format!(
                "rename {time}/p to p_rgh (and `object p_rgh;` in its header) if it holds p - rho g.h"
            ),
        });
    }
    if let Some((fv, text)) = read("system/fvSolution") {
        fv_solution_issues(&fv, &text, &mut issues);
    }
    if let Some((cp, _)) = read("constant/couplingProperties") {
        if let Some(m) = cp.word("modelType").filter(|m| *m == "B" || *m == "Bfull") {
            issues.push(Issue {
                key: "constant/couplingProperties: modelType".into(),
                problem: format!(
                    "model type {m} (cfdemSolverPiso: `-grad p` in the fluid, eps_f rUA in the pressure equation, the buoyancy by Archimedes) is not implemented"
                ),
                fix: "`modelType A;` with gradPForce in place of Archimedes (docs/cfdem.md, Buoyancy)".into(),
            });
        }
    }
    if issues.is_empty() {
        return Ok(());
    }
    Err(Error::Inputs {
        file: "a CFDEMcoupling cfdemSolverPiso case (single-phase)".into(),
        issues,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: &str = "FoamFile { version 2.0; format ascii; class volScalarField; object p; }\n\
        dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0.5;\n\
        boundaryField\n{\n    walls { type zeroGradient; value uniform 0; }\n\
        outlet { type totalPressure; p0 uniform 1; rho rho; value uniform 1; }\n\
        \"(in|side)\" { type fixedValue; value uniform 0.2; }\n}\n";

    #[test]
    fn kinematic_p_becomes_p_rgh_in_pa() {
        let d = crate::foam_text::parse(P, Path::new("0/p")).unwrap();
        let (text, notes) = p_rgh_text(&d, P, 10.0);
        assert!(notes.is_empty(), "{notes:?}");
        let q = crate::foam_text::parse(&text, Path::new("0/p_rgh")).unwrap();
        assert_eq!(
            q.tokens("dimensions").unwrap().join(" "),
            "[ 1 -1 -2 0 0 0 0 ]"
        );
        assert_eq!(q.tokens("internalField").unwrap(), ["uniform", "5"]);
        let b = q.dict("boundaryField").unwrap();
        let patch = |n: &str| b.dict(n).unwrap().clone();
        assert_eq!(patch("walls").word("type"), Some("fixedFluxPressure"));
        assert_eq!(patch("walls").tokens("value").unwrap(), ["uniform", "0"]);
        assert_eq!(patch("outlet").word("type"), Some("totalPressure"));
        assert_eq!(patch("outlet").tokens("p0").unwrap(), ["uniform", "10"]);
        assert_eq!(patch("outlet").word("rho"), Some("rho"));
        assert_eq!(patch("in").tokens("value").unwrap(), ["uniform", "2"]);
        // a non-uniform value is copied, with a note
        let nonuniform = P.replace(
            "internalField uniform 0.5",
            "internalField nonuniform List<scalar> 2(1 2)",
        );
        let d = crate::foam_text::parse(&nonuniform, Path::new("0/p")).unwrap();
        let (_, notes) = p_rgh_text(&d, &nonuniform, 10.0);
        assert_eq!(notes, ["internalField: multiply by rho = 10"]);
    }

    fn write(root: &Path, rel: &str, text: &str) {
        let p = root.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }

    /// A cfdemSolverPiso case gets every conversion in one error; a case in this solver's
    /// layout (p_rgh, PIMPLE) none.
    #[test]
    fn every_conversion_in_one_error() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path();
        write(
            root,
            "constant/transportProperties",
            "transportModel Newtonian;\nnu 1e-05;\n",
        );
        write(root, "0/p", P);
        write(
            root,
            "0/rho",
            "dimensions [1 -3 0 0 0 0 0];\ninternalField uniform 10;\n",
        );
        write(
            root,
            "system/fvSolution",
            "solvers\n{\n    p { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0.1; }\n\
             pFinal { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0; }\n\
             \"(U|k)\" { solver PBiCG; preconditioner DILU; tolerance 1e-05; relTol 0; }\n}\n\
             PISO { nCorrectors 4; nNonOrthogonalCorrectors 0; }\n",
        );
        write(root, "constant/couplingProperties", "modelType B;\n");
        let e = check(root).unwrap_err().to_string();
        for part in [
            "5 settings cannot be used",
            "`0/p`",
            "write 0/p_rgh (values times rho = 10)",
            "internalField   uniform 5;",
            "`system/fvSolution: solvers/p_rgh`",
            "`\"(p_rgh|pcorr)\" { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0.1; }`",
            "`\"(p_rgh|pcorr)Final\" { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0; }`",
            "in place of `p` and `pFinal`",
            "`\"(U|k)(Final)?\"`",
            "`PIMPLE { nOuterCorrectors 1; nCorrectors 4; nNonOrthogonalCorrectors 0; }`",
            "model type B",
            "`modelType A;`",
        ] {
            assert!(e.contains(part), "{part}:\n{e}");
        }
        // converted as the error says: nothing left
        std::fs::remove_file(root.join("0/p")).unwrap();
        write(root, "0/p_rgh", "internalField uniform 0;\n");
        write(
            root,
            "system/fvSolution",
            "solvers\n{\n\"(p_rgh|pcorr)\" { }\n\"(p_rgh|pcorr)Final\" { }\n\"(U|k)(Final)?\" { }\n}\nPIMPLE { nOuterCorrectors 1; }\n",
        );
        write(root, "constant/couplingProperties", "modelType A;\n");
        assert!(check(root).is_ok());
        // a two-phase case is not looked at
        write(root, "0/p", P);
        std::fs::remove_file(root.join("0/p_rgh")).unwrap();
        write(
            root,
            "constant/transportProperties",
            "phases (water air);\n",
        );
        assert!(check(root).is_ok());
    }
}
