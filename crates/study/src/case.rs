//! The template case of a study: where each parameter goes (dictionary key paths and
//! LIGGGHTS variables), the checks made before any variant runs, and the clone of a variant.

use super::spec::{MetricKind, Spec};
use super::variants::Variant;
use cfdem_text::error::{Error, Result};
use cfdem_text::foam_text::editor::{self, NewValue};
use cfdem_text::liggghts_script;
use std::path::{Path, PathBuf};

/// Where a parameter's value goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// An entry of a dictionary file of the case.
    Dict {
        /// The file, relative to the case.
        file: PathBuf,
        /// The key path inside it.
        path: Vec<String>,
    },
    /// `variable NAME equal|index VALUE` in the DEM scripts.
    Liggghts(String),
}

/// The solver's own outputs under postProcessing/ (besides function objects).
const SOLVER_OUTPUTS: &[(&str, &str)] = &[
    (
        "particles",
        "coupled cases (constant/couplingProperties), at most 1000 particles",
    ),
    ("surfaceElevation", "cases with system/surfaceElevation"),
];

/// The columns of the particle track.
pub use cfdem_text::particle_track::TRACK_COLUMNS;

/// Resolves `target` (a key path under `case` or `liggghts:NAME`).
pub fn resolve(case: &Path, target: &str) -> Result<Target> {
    if let Some(name) = target.strip_prefix("liggghts:") {
        return Ok(Target::Liggghts(name.trim().to_string()));
    }
    let segs: Vec<&str> = target.split('/').filter(|s| !s.is_empty()).collect();
    for k in (1..segs.len()).rev() {
        let file: PathBuf = segs[..k].iter().collect();
        if case.join(&file).is_file() {
            return Ok(Target::Dict {
                file,
                path: segs[k..].iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    Err(Error::Usage(format!(
        "no file of the case holds `{target}` (the key path starts with a file under the case, e.g. \
         `constant/couplingProperties/porousSphereProps/a`, or is `liggghts:NAME`)"
    )))
}

/// The DEM scripts of the coupled case `case` (liggghtsScript, liggghtsInitScript).
fn dem_scripts(case: &Path) -> Result<Vec<PathBuf>> {
    let props = case.join("constant/couplingProperties");
    let text = std::fs::read_to_string(&props).map_err(|_| {
        Error::file(
            "constant/couplingProperties",
            "the case is not coupled (no constant/couplingProperties)",
        )
    })?;
    // as OpenFOAM reads it (macros, includes); text it cannot read names no script here
    let Ok(d) = cfdem_text::foam_text::parse(&text, &props) else {
        return Ok(Vec::new());
    };
    Ok(["liggghtsScript", "liggghtsInitScript"]
        .iter()
        .filter_map(|key| d.word(key).map(|w| case.join(w)))
        .collect())
}

/// The byte ranges of the value `NAME` stands for in the LIGGGHTS script `text`: the value of
/// `variable NAME equal|index|string VALUE` lines; without such a line, the argument after
/// the word NAME in commands (`timestep 1e-6`, `couple_every 100` of `fix ... couple/cfd`).
/// Commands are LIGGGHTS' logical lines ([`liggghts_script`]: `&` continuations, comments
/// outside quotes); a quoted value's range leaves its quotes out.
fn liggghts_values(text: &str, name: &str) -> Vec<std::ops::Range<usize>> {
    let mut vars = Vec::new();
    let mut args = Vec::new();
    for (_, words) in liggghts_script::commands(text) {
        let w = |i: usize| words.get(i).map_or("", |w| w.text.as_str());
        if words.len() == 4
            && w(0) == "variable"
            && w(1) == name
            && ["equal", "index", "string"].contains(&w(2))
        {
            vars.push(words[3].span.clone());
        } else if w(0) != "variable" {
            if let Some(i) = words.iter().position(|x| x.text == name) {
                if let Some(next) = words.get(i + 1) {
                    args.push(next.span.clone());
                }
            }
        }
    }
    if vars.is_empty() {
        args
    } else {
        vars
    }
}

/// The names of the single-valued variables of `text`.
fn liggghts_names(text: &str) -> Vec<String> {
    liggghts_script::commands(text)
        .into_iter()
        .filter(|(_, w)| w.len() == 4 && w[0].text == "variable")
        .map(|(_, w)| w[1].text.clone())
        .collect()
}

/// Sets `value` at `target` in the case `case` (in place); the error ([`Error::File`]) names
/// the file, relative to the case.
pub fn apply(case: &Path, target: &Target, value: &NewValue) -> Result<()> {
    match target {
        Target::Dict { file, path } => {
            let p = case.join(file);
            let in_file = |e: &dyn std::fmt::Display| Error::file(file.display(), e.to_string());
            let text = std::fs::read_to_string(&p).map_err(|e| in_file(&e))?;
            let segs: Vec<&str> = path.iter().map(String::as_str).collect();
            let new = editor::set(&text, &segs, value).map_err(|e| in_file(&e))?;
            cfdem_text::atomic::write_text(&p, &new).map_err(|e| in_file(&e))
        }
        Target::Liggghts(name) => {
            let scripts = dem_scripts(case)?;
            let mut found = Vec::new();
            let mut names = Vec::new();
            for s in &scripts {
                let shown = s.strip_prefix(case).unwrap_or(s).display().to_string();
                let text =
                    std::fs::read_to_string(s).map_err(|e| Error::file(&shown, e.to_string()))?;
                let ranges = liggghts_values(&text, name);
                names.extend(liggghts_names(&text));
                if ranges.is_empty() {
                    continue;
                }
                let mut new = text.clone();
                for r in ranges.iter().rev() {
                    let old = &text[r.clone()];
                    if old.contains('\n') {
                        let line = text[..r.start].matches('\n').count() + 1;
                        return Err(Error::file(
                            shown,
                            format!(
                                "line {line}: the value `{old}` of {name} runs over an `&` continuation; \
                                 write it on one line"
                            ),
                        ));
                    }
                    let numeric = old.parse::<f64>().is_ok();
                    let v = match value {
                        NewValue::Integer(_) | NewValue::Number(_) => value.label(),
                        NewValue::Text(t) if !numeric && !t.contains(char::is_whitespace) => {
                            t.clone()
                        }
                        _ => {
                            return Err(Error::file(
                                shown,
                                format!(
                                    "variable {name}: the value `{}` does not fit `{old}` (a {})",
                                    value.label(),
                                    if numeric { "number" } else { "word" }
                                ),
                            ))
                        }
                    };
                    new.replace_range(r.clone(), &v);
                }
                cfdem_text::atomic::write_text(s, &new)
                    .map_err(|e| Error::file(&shown, e.to_string()))?;
                found.push(shown);
            }
            if found.is_empty() {
                let shown: Vec<String> = scripts
                    .iter()
                    .map(|s| s.strip_prefix(case).unwrap_or(s).display().to_string())
                    .collect();
                return Err(Error::file(
                    shown.join(", "),
                    format!(
                        "no `variable {name} equal <value>` line and no command with `{name} <value>` in the DEM \
                         script(s); variables there: {}",
                        if names.is_empty() { "(none)".into() } else { names.join(", ") }
                    ),
                ));
            }
            Ok(())
        }
    }
}

/// Checks everything that can be checked on the template before a variant runs: each
/// target exists and takes each value, and each metric reads an output the case writes.
/// Returns the resolved targets of each parameter.
pub fn check(spec: &Spec) -> Result<Vec<Vec<Target>>> {
    let file = spec.file();
    let case = spec.template.join(&spec.study.case);
    let scratch = tempfile::tempdir()
        .map_err(|e| Error::Usage(format!("cannot make a temporary folder: {e}")))?;
    let mut all = Vec::new();
    for (k, (p, values)) in spec.parameters.iter().enumerate() {
        let mut targets = Vec::new();
        for t in &p.set {
            let key = format!("parameter[{k}] ({}).set", p.name);
            let target = resolve(&case, t).map_err(|e| {
                Error::input(
                    &file,
                    &key,
                    e.to_string(),
                    "name an existing entry of the template case",
                )
            })?;
            // Try every value on a copy of the file(s) concerned.
            for v in values {
                // nested, so that DEM scripts in ../DEM (or ../../) stay inside the scratch folder
                let copy = scratch.path().join("a/b/c/case");
                let _ = std::fs::remove_dir_all(scratch.path().join("a"));
                copy_files_for(&case, &copy, &target)?;
                apply(&copy, &target, v).map_err(|e| {
                    let (f, e) = e.into_file_and_problem();
                    Error::input(
                        &format!("{} (template {})", file, f.unwrap_or_default()),
                        &format!("{key} `{t}`"),
                        e,
                        "fix the key path or the value in the spec (the template's entry must exist and the \
                         value must have its type)",
                    )
                })?;
            }
            targets.push(target);
        }
        all.push(targets);
    }
    check_metrics(spec, &case)?;
    Ok(all)
}

/// Copies what applying `target` reads and writes: the dictionary file, or couplingProperties
/// and the DEM scripts (keeping their relative places).
fn copy_files_for(case: &Path, copy: &Path, target: &Target) -> Result<()> {
    let files: Vec<PathBuf> = match target {
        Target::Dict { file, .. } => vec![case.join(file)],
        Target::Liggghts(_) => {
            let mut v = vec![case.join("constant/couplingProperties")];
            if let Ok(s) = dem_scripts(case) {
                v.extend(s);
            }
            v
        }
    };
    for f in files {
        if !f.is_file() {
            continue;
        }
        let rel = pathdiff(&f, case);
        let dst = copy.join(rel);
        std::fs::create_dir_all(dst.parent().unwrap_or(copy))
            .map_err(|e| Error::Usage(e.to_string()))?;
        std::fs::copy(&f, &dst).map_err(|e| Error::file(f.display(), e.to_string()))?;
    }
    Ok(())
}

/// `f` relative to `base`, with `..` components where `f` is outside it (DEM scripts in
/// ../DEM): the copy then nests the case one level down per `..`.
fn pathdiff(f: &Path, base: &Path) -> PathBuf {
    if let Ok(r) = f.strip_prefix(base) {
        return r.to_path_buf();
    }
    let f = std::fs::canonicalize(f).unwrap_or_else(|_| f.to_path_buf());
    let b = std::fs::canonicalize(base).unwrap_or_else(|_| base.to_path_buf());
    let common = f
        .components()
        .zip(b.components())
        .take_while(|(x, y)| x == y)
        .count();
    let mut out = PathBuf::new();
    for _ in b.components().skip(common) {
        out.push("..");
    }
    out.extend(f.components().skip(common));
    out
}

/// Checks that each series metric reads a file the case writes: postProcessing/<name>/...
/// with <name> a function object of system/controlDict or one of the solver's outputs.
fn check_metrics(spec: &Spec, case: &Path) -> Result<()> {
    let file = spec.file();
    let control = std::fs::read_to_string(case.join("system/controlDict")).unwrap_or_default();
    let functions = editor::function_names(&control);
    // run commands besides the solver (and the scripts they name) may write tables too
    let mut commands = String::new();
    for cmd in super::runner::run_commands(spec) {
        for w in cmd.split_whitespace() {
            if let Ok(t) = std::fs::read_to_string(case.join(w)) {
                commands.push_str(&t);
            }
        }
        commands.push_str(&cmd);
    }
    let coupled = case.join("constant/couplingProperties").is_file();
    let elevation = case.join("system/surfaceElevation").is_file();
    for (k, m) in spec.metrics.iter().enumerate() {
        if m.kind != MetricKind::Series {
            continue;
        }
        let key = format!("metric[{k}] ({}).file", m.name);
        let f = m.file.as_deref().unwrap_or("");
        let mut parts = f.split('/');
        let (root, name) = (parts.next(), parts.next());
        let Some(name) = name.filter(|_| root == Some("postProcessing")) else {
            return Err(Error::input(
                &file,
                &key,
                format!("`{f}` is not under postProcessing/<name>/"),
                "read a table the case writes under postProcessing/ (a function object's or the solver's)",
            ));
        };
        let writes = functions.iter().any(|fo| fo == name)
            || commands.contains(name)
            || (name == "particles" && coupled)
            || (name == "surfaceElevation" && elevation);
        if !writes {
            let solver: Vec<String> = SOLVER_OUTPUTS
                .iter()
                .map(|(n, w)| format!("{n} ({w})"))
                .collect();
            return Err(Error::input(
                &file,
                &key,
                format!(
                    "the template case does not write postProcessing/{name}: system/controlDict has no function \
                     object `{name}` (it has: {}), no run command names it, and it is not one of the solver's \
                     outputs written by this case (the solver writes {})",
                    if functions.is_empty() { "none".to_string() } else { functions.join(", ") },
                    solver.join(", ")
                ),
                "name a function object of the case, or add it to the case's system/controlDict",
            ));
        }
        if name == "particles" {
            if let Some(toml::Value::String(c)) = &m.column {
                if !TRACK_COLUMNS.contains(&c.as_str()) {
                    return Err(Error::input(
                        &file,
                        &format!("metric[{k}] ({}).column", m.name),
                        format!("the particle track has no column `{c}`"),
                        format!("use one of: {}", TRACK_COLUMNS.join(" ")),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Copies the template to `dst` for a variant: everything but the results of earlier runs in
/// the case folder (time folders but 0, postProcessing, VTK, processor*, log.*, and the mesh
/// when blockMeshDict makes it) and the study folder itself.
pub fn clone_template(spec: &Spec, dst: &Path) -> Result<()> {
    let case = spec.template.join(&spec.study.case);
    let skip_mesh = case.join("system/blockMeshDict").is_file();
    let output = std::fs::canonicalize(&spec.output).ok();
    copy_tree(&spec.template, dst, &|src: &Path| {
        if output.as_deref() == std::fs::canonicalize(src).ok().as_deref() {
            return true;
        }
        let Some(parent) = src.parent() else {
            return false;
        };
        let name = src
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        if parent == case {
            let time = name.parse::<f64>().map(|t| t != 0.0).unwrap_or(false);
            return time
                || name == "postProcessing"
                || name == "VTK"
                || name.starts_with("processor")
                || name.starts_with("log.")
                || (name.starts_with('.') && name.ends_with(".tmp"));
        }
        skip_mesh && src == case.join("constant/polyMesh")
    })
}

fn copy_tree(src: &Path, dst: &Path, skip: &dyn Fn(&Path) -> bool) -> Result<()> {
    std::fs::create_dir_all(dst).map_err(|e| Error::file(dst.display(), e.to_string()))?;
    let entries = std::fs::read_dir(src).map_err(|e| Error::file(src.display(), e.to_string()))?;
    for e in entries {
        let e = e.map_err(|e| Error::Usage(e.to_string()))?;
        let p = e.path();
        if skip(&p) {
            continue;
        }
        let to = dst.join(e.file_name());
        if p.is_dir() {
            copy_tree(&p, &to, skip)?;
        } else {
            std::fs::copy(&p, &to).map_err(|err| Error::file(p.display(), err.to_string()))?;
        }
    }
    Ok(())
}

/// Clones the template into `dir` and sets the variant's values.
pub fn prepare_variant(
    spec: &Spec,
    targets: &[Vec<Target>],
    v: &Variant,
    dir: &Path,
) -> Result<()> {
    if dir.exists() {
        std::fs::remove_dir_all(dir)
            .map_err(|e| Error::Usage(format!("cannot remove {}: {e}", dir.display())))?;
    }
    clone_template(spec, dir)?;
    let case = dir.join(&spec.study.case);
    for (ts, value) in targets.iter().zip(&v.values) {
        for t in ts {
            apply(&case, t, value)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCRIPT: &str =
        "# settling\nvariable dp equal 0.001   # diameter\nvariable r equal ${dp}/2\n\
                          timestep        1e-6\nfix cfd all couple/cfd couple_every 100 mpi\n\
                          # timestep 5 in a comment\n";

    #[test]
    fn liggghts_variables_and_command_arguments() {
        let at = |name: &str| -> Vec<&str> {
            liggghts_values(SCRIPT, name)
                .into_iter()
                .map(|r| &SCRIPT[r])
                .collect()
        };
        assert_eq!(at("dp"), ["0.001"]);
        assert_eq!(at("timestep"), ["1e-6"]);
        assert_eq!(at("couple_every"), ["100"]);
        assert!(at("rho").is_empty());
        // `r` is a variable with a formula: its value is the formula's text
        assert_eq!(at("r"), ["${dp}/2"]);
        assert_eq!(liggghts_names(SCRIPT), ["dp", "r"]);
    }

    /// A coupled case CFD/ in a temporary folder, its LIGGGHTS script DEM/in.run holding
    /// `script`: the folder, the case and the script.
    fn coupled_case(script: &str) -> (tempfile::TempDir, PathBuf, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let case = dir.path().join("CFD");
        std::fs::create_dir_all(case.join("constant")).unwrap();
        std::fs::create_dir_all(dir.path().join("DEM")).unwrap();
        std::fs::write(
            case.join("constant/couplingProperties"),
            "FoamFile { object couplingProperties; }\nliggghtsScript \"../DEM/in.run\";\n",
        )
        .unwrap();
        let path = dir.path().join("DEM/in.run");
        std::fs::write(&path, script).unwrap();
        (dir, case, path)
    }

    #[test]
    fn sets_liggghts_targets_in_the_scripts_of_the_case() {
        let (_dir, case, path) = coupled_case(SCRIPT);
        apply(
            &case,
            &Target::Liggghts("timestep".into()),
            &NewValue::Number(2e-6),
        )
        .unwrap();
        apply(
            &case,
            &Target::Liggghts("couple_every".into()),
            &NewValue::Integer(50),
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("timestep        2e-6\n") && text.contains("couple_every 50 mpi"),
            "{text}"
        );
        assert!(text.contains("# timestep 5 in a comment"));
        let e = apply(
            &case,
            &Target::Liggghts("dp".into()),
            &NewValue::Text("big".into()),
        )
        .unwrap_err();
        assert!(e.to_string().contains("does not fit"), "{e:?}");
        let e = apply(
            &case,
            &Target::Liggghts("nope".into()),
            &NewValue::Integer(1),
        )
        .unwrap_err();
        assert!(e.to_string().contains("variables there: dp, r"), "{e:?}");
    }

    /// A value on a continued line (`&`) is edited in place: the rest of the file stays
    /// byte for byte; a value split by the continuation itself is refused with its line.
    #[test]
    fn edits_a_value_on_a_continued_line_and_nothing_else() {
        let script = "variable rhop equal 2500 # \"kg/m3 & more\"\n\
                      fix cfd all couple/cfd &  \n\
                      \x20   couple_every 100 mpi   # every 'n' steps\n\
                      print \"couple_every # 7\" &\n\
                      \x20 couple_every 9\n\
                      timestep 1e-&\n6\n";
        // an `&` that is not last continues nothing; the `couple_every` in the quoted word of
        // `print` is not the word `couple_every`
        assert_eq!(
            liggghts_values(script, "couple_every")
                .into_iter()
                .map(|r| &script[r])
                .collect::<Vec<_>>(),
            ["100", "9"]
        );
        let (_dir, case, path) = coupled_case(script);
        let target = Target::Liggghts("couple_every".into());
        apply(&case, &target, &NewValue::Integer(50)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = script
            .replacen("couple_every 100 mpi", "couple_every 50 mpi", 1)
            .replacen("couple_every 9", "couple_every 50", 1);
        assert_eq!(text, expected);
        let e = apply(
            &case,
            &Target::Liggghts("timestep".into()),
            &NewValue::Number(2e-6),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 6") && e.contains("one line"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);
    }
}
