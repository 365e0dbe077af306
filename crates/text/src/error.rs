//! Errors of the solver: OpenFOAM's own, and input errors that name the file, the key and
//! the fix.

/// An OpenFOAM error (FatalError/FatalIOError caught in the shim), or a misuse of the shim.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct FoamError {
    /// OpenFOAM's message, with the file and line where OpenFOAM names them.
    pub message: String,
}

/// Everything that stops a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// OpenFOAM stopped with a FatalError/FatalIOError.
    #[error("{}", with_hint(&.0.message))]
    Foam(#[from] FoamError),
    /// A setting of the case that cannot be used.
    #[error("{file}: `{key}`: {problem}\n    fix: {fix}")]
    Input {
        /// The file (relative to the case) holding the setting.
        file: String,
        /// The dictionary key (path) of the setting.
        key: String,
        /// What is wrong.
        problem: String,
        /// How to fix it.
        fix: String,
    },
    /// Several settings of one file that cannot be used, reported together.
    #[error("{file}: {}", list_issues(.issues))]
    Inputs {
        /// The file (relative to the case) holding the settings.
        file: String,
        /// Each setting, what is wrong with it and the fix.
        issues: Vec<Issue>,
    },
    /// A file that cannot be read, written or edited (no dictionary key concerned, or the
    /// key is added by the caller, who knows which setting the file came from).
    #[error("{file}: {problem}")]
    File {
        /// The file (relative to the case, or as the user named it).
        file: String,
        /// What is wrong.
        problem: String,
    },
    /// The command line cannot be used.
    #[error("{0}")]
    Usage(String),
    /// OpenFOAM text that our reader (crates/text/src/foam_text) cannot read: the file, the line and
    /// what is wrong there.
    #[error("{}", syntax_message(.path, *.line, .msg))]
    Syntax {
        /// The file (empty for text given without a file).
        path: std::path::PathBuf,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        msg: String,
    },
}

/// `file:line: msg`, `line N: msg` for text without a file, `file: msg` for line 0 (the
/// file as a whole, e.g. missing).
fn syntax_message(path: &std::path::Path, line: usize, msg: &str) -> String {
    if path.as_os_str().is_empty() {
        format!("line {line}: {msg}")
    } else if line == 0 {
        format!("{}: {msg}", path.display())
    } else {
        format!("{}:{line}: {msg}", path.display())
    }
}

/// One setting of [`Error::Inputs`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// The dictionary key (path) of the setting.
    pub key: String,
    /// What is wrong.
    pub problem: String,
    /// How to fix it.
    pub fix: String,
}

/// "N settings cannot be used:" and one entry per issue, each with its fix.
fn list_issues(issues: &[Issue]) -> String {
    let head = match issues.len() {
        1 => "1 setting cannot be used:".to_string(),
        n => format!("{n} settings cannot be used:"),
    };
    let items: String = issues
        .iter()
        .map(|i| format!("\n    `{}`: {}\n        fix: {}", i.key, i.problem, i.fix))
        .collect();
    head + &items
}

impl Error {
    /// A file that cannot be used ([`Error::File`]).
    pub fn file(file: impl std::fmt::Display, problem: impl Into<String>) -> Self {
        Error::File {
            file: file.to_string(),
            problem: problem.into(),
        }
    }

    /// The file (if the error names one) and the problem, for a caller that puts the error
    /// into its own context (another file and key).
    pub fn into_file_and_problem(self) -> (Option<String>, String) {
        match self {
            Error::File { file, problem } => (Some(file), problem),
            e => (None, e.to_string()),
        }
    }

    /// An input error.
    pub fn input(
        file: &str,
        key: &str,
        problem: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Error::Input {
            file: file.to_string(),
            key: key.to_string(),
            problem: problem.into(),
            fix: fix.into(),
        }
    }
}

/// OpenFOAM's message, led by the file and the key it is about when OpenFOAM names them,
/// with a fix unless the message already gives one.
fn with_hint(message: &str) -> String {
    let (text, place) = split_place(message);
    let text = &collapse_lists(text);
    let (file, key, line) = match &place {
        Some((scoped, line)) => {
            let (file, key) = resolve_scoped(scoped);
            let key = key
                .or_else(|| missing_key(text))
                .or_else(|| list_of_size(&file, text))
                .or_else(|| line.and_then(|l| field_part(&file, l)));
            (Some(file), key, *line)
        }
        None => (None, missing_key(text), None),
    };
    let fix = if message.contains("fix:") {
        String::new()
    } else {
        format!(
            "\n    fix: {}",
            foam_hint(text, key.as_deref(), file.is_some())
        )
    };
    let head = match (&file, &key) {
        (Some(f), Some(k)) => format!("{f}: `{k}`"),
        (Some(f), None) => f.clone(),
        (None, Some(k)) => format!("`{k}`"),
        (None, None) => return format!("OpenFOAM: {text}{fix}"),
    };
    let line = line.map(|l| format!(" (line {l})")).unwrap_or_default();
    format!("{head}{line}: OpenFOAM: {text}{fix}")
}

/// Split the shim's `file: <name> at line <n>` line off OpenFOAM's message.
fn split_place(message: &str) -> (&str, Option<(String, Option<u32>)>) {
    let Some(i) = message.rfind("\n    file: ") else {
        return (message, None);
    };
    let place = message[i..].trim().trim_start_matches("file: ");
    let (name, line) = match place.rsplit_once(" at line ") {
        Some((n, l)) => (n, l.trim().parse().ok()),
        None => (place, None),
    };
    (message[..i].trim_end(), Some((name.to_string(), line)))
}

/// OpenFOAM names an entry by the file and the dictionary path joined with dots
/// (`0/U.boundaryField.leftWall`): split it into the file that exists and the key path
/// (`boundaryField/leftWall`).
fn resolve_scoped(scoped: &str) -> (String, Option<String>) {
    let mut file = scoped;
    let mut key: Vec<&str> = Vec::new();
    while !std::path::Path::new(file).is_file() {
        match file.rsplit_once('.') {
            Some((f, k)) if !k.contains('/') => {
                key.push(k);
                file = f;
            }
            _ => return (scoped.to_string(), None),
        }
    }
    key.reverse();
    (file.to_string(), (!key.is_empty()).then(|| key.join("/")))
}

/// The part of a field file (`internalField` or `boundaryField`) holding `line`, for
/// OpenFOAM's messages about the values of a list, which name only the file.
fn field_part(file: &str, line: u32) -> Option<String> {
    let text = std::fs::read_to_string(file).ok()?;
    let starts = |key: &str| {
        text.lines()
            .position(|l| l.trim_start().starts_with(key))
            .map(|i| i as u32 + 1)
    };
    let internal = starts("internalField")?;
    let boundary = starts("boundaryField").unwrap_or(u32::MAX);
    if line >= boundary {
        Some("boundaryField".into())
    } else {
        (line >= internal).then(|| "internalField".into())
    }
}

/// The field entry whose list has the size of OpenFOAM's "size N is not equal to the
/// given value of M" (a list's size, not the line, tells which entry it is).
fn list_of_size(file: &str, text: &str) -> Option<String> {
    let size = text.split("size ").nth(1)?.split_whitespace().next()?;
    let content = std::fs::read_to_string(file).ok()?;
    let internal = content.split("internalField").nth(1)?;
    let head = internal.split('(').next()?;
    Some(
        if head
            .split_whitespace()
            .any(|t| t == size || t.ends_with(&format!(">{size}")))
        {
            "internalField".into()
        } else {
            "boundaryField".into()
        },
    )
}

/// OpenFOAM writes lists as a count, then one item per line in parentheses: put them on
/// one line, `(a b c)`.
fn collapse_lists(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let counted = lines[i].trim().parse::<usize>().is_ok()
            && lines.get(i + 1).map(|l| l.trim()) == Some("(");
        let end = lines[i..].iter().position(|l| l.trim() == ")");
        match (counted, end) {
            (true, Some(end)) => {
                let items: Vec<&str> = lines[i + 2..i + end].iter().map(|l| l.trim()).collect();
                let joined = format!("({})", items.join(" "));
                match out.last_mut() {
                    Some(prev) if prev.trim().is_empty() => *prev = joined,
                    _ => out.push(joined),
                }
                i += end + 1;
            }
            _ => {
                out.push(lines[i].to_string());
                i += 1;
            }
        }
    }
    out.join("\n")
}

/// The entry of an OpenFOAM "Entry 'x' not found" or "keyword x is undefined" message.
fn missing_key(text: &str) -> Option<String> {
    if let Some(rest) = text.split("Entry '").nth(1) {
        return rest.split('\'').next().map(str::to_string);
    }
    let rest = text.split("keyword ").nth(1)?;
    let (key, tail) = rest.split_once(' ')?;
    tail.starts_with("is undefined").then(|| key.to_string())
}

/// A fix for the common OpenFOAM start-up errors (`key`: the entry concerned, if known;
/// `has_file`: OpenFOAM named the file).
fn foam_hint(message: &str, key: Option<&str>, has_file: bool) -> String {
    let entry = key.map_or_else(|| "the entry".to_string(), |k| format!("`{k}`"));
    if message.contains("cannot open case directory") {
        "run cfdemSolverVOF inside an OpenFOAM case folder, or pass `-case <folder>`".into()
    } else if let Some(rest) = message.split("cannot find file \"").nth(1) {
        let path = rest.split('"').next().unwrap_or(rest);
        format!(
            "create {path}: an interFoam-type case needs 0/U, 0/p_rgh, 0/alpha.<phase> (setFields), \
             constant/transportProperties, constant/g and system/controlDict, fvSchemes, fvSolution"
        )
    } else if message.contains("directory \"polyMesh\"") {
        "create the mesh first (blockMesh, or the steps of the case's Allrun)".into()
    } else if message.contains("from objectRegistry") && message.contains("failed") {
        "a boundary condition or function object of the case needs this field, which \
         cfdemSolverVOF does not provide: replace that condition (see the OpenFOAM message)"
            .into()
    } else if message.contains("is not equal to the given value of") {
        "the field must have one value per cell (face) of the mesh: write it for this mesh \
         (setFields, mapFields), or use `uniform <value>`"
            .into()
    } else if message.contains("Cannot find patchField entry for") {
        "give every patch of constant/polyMesh/boundary an entry in boundaryField".into()
    } else if message.contains("Unknown patchField type") {
        "use one of the boundary condition types OpenFOAM lists above".into()
    } else if message.contains("is not in enumeration") {
        format!("set {entry} to one of the words OpenFOAM lists above")
    } else if message.contains("reading header") {
        "start the file with a `FoamFile { version 2.0; format ascii; class <class>; object <name>; }` header"
            .into()
    } else if message.contains("expected scalar") || message.contains("read beyond EOF") {
        format!("give {entry} a value of the right type: a finite number (OpenFOAM reads no nan or inf)")
    } else if message.contains("Entry '") || message.contains("is undefined") {
        // The missing entry itself, not the dictionary that lacks it (`key` may be that).
        let entry = missing_key(message).map_or(entry, |k| format!("`{k}`"));
        format!("add {entry} to the dictionary named above (a syntax error before it, such as a missing `;`, can hide it)")
    } else if has_file {
        "correct the entry at the file and line named above".into()
    } else {
        "see OpenFOAM's message above".into()
    }
}

/// Result of the solver's functions.
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    /// A cfdemSolverPiso fvSolution without pcorrFinal: OpenFOAM names the dictionary
    /// (`solvers`) as the place; the fix names the missing entry.
    #[test]
    fn missing_entry_fix_names_the_entry() {
        let text = "Entry 'pcorrFinal' not found in dictionary \"case/system/fvSolution.solvers\"";
        let fix = foam_hint(text, Some("solvers"), true);
        assert!(
            fix.starts_with("add `pcorrFinal` to the dictionary"),
            "{fix}"
        );
        let fix = foam_hint("keyword nAlphaCorr is undefined", None, false);
        assert!(fix.starts_with("add `nAlphaCorr` to"), "{fix}");
    }
}
