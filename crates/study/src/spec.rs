//! The study specification (`SPEC.toml`): the template case, the parameters and where they
//! go, the metrics to collect and the plots to draw. See docs/studies.md for the format.

use cfdem_text::error::{Error, Result};
use cfdem_text::foam_text::editor::NewValue;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The `[study]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyTable {
    /// Folder copied for each variant, relative to the spec.
    pub template: PathBuf,
    /// The OpenFOAM case inside the template.
    #[serde(default = "dot")]
    pub case: PathBuf,
    /// The study folder, relative to the spec (default `<spec stem>.run`).
    pub output: Option<PathBuf>,
    /// `product` (default) or `zip`.
    #[serde(default)]
    pub combine: Combine,
    /// Variants run at once (default: the number of cores).
    pub jobs: Option<usize>,
    /// Shell commands run once in the study folder before the variants.
    #[serde(default)]
    pub setup: Vec<String>,
    /// Shell commands run in each variant's case folder.
    pub run: Option<Vec<String>>,
}

fn dot() -> PathBuf {
    PathBuf::from(".")
}

/// How parameter lists combine into variants.
#[derive(Debug, Default, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Every combination (zip groups advance together).
    #[default]
    Product,
    /// All lists advance together.
    Zip,
}

/// A `[[parameter]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Column name in the CSV.
    pub name: String,
    /// The values.
    pub values: Vec<toml::Value>,
    /// Where the value goes: key paths under the case or `liggghts:NAME`.
    #[serde(default)]
    pub set: Vec<String>,
    /// Parameters with the same tag are zipped.
    pub zip: Option<String>,
}

/// A `[[metric]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metric {
    /// Name in the CSV.
    pub name: String,
    /// series, wallTime or steps.
    #[serde(default)]
    pub kind: MetricKind,
    /// The file of a series, under the case; `*` matches folders.
    pub file: Option<String>,
    /// Column name (from the `#` header) or 1-based number.
    pub column: Option<toml::Value>,
    /// Combine rows with the same x.
    pub group: Option<Group>,
    /// The reduction over x.
    #[serde(default)]
    pub reduce: Reduce,
    /// x range of the reduction.
    pub window: Option<[f64; 2]>,
    /// Absolute values.
    #[serde(default)]
    pub abs: bool,
    /// Only the file under the highest-numbered `*` folder.
    #[serde(default)]
    pub latest: bool,
    /// The regular expression of a log metric (its first group is the value).
    pub pattern: Option<String>,
    /// The particle quantity of a particles metric: x, y, z, radius, voidfraction, count, or
    /// a vector's component or magnitude: velocity_z, fluidForce_x, velocity (magnitude).
    pub quantity: Option<String>,
}

/// What a metric measures.
#[derive(Debug, Default, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "camelCase")]
pub enum MetricKind {
    /// A column of a postProcessing table.
    #[default]
    Series,
    /// Wall time of the run commands, s.
    WallTime,
    /// CPU time (user + system) of the run commands, s: less sensitive than the wall time
    /// to other work on the machine.
    CpuTime,
    /// Time steps in the solver log.
    Steps,
    /// A number matched in the solver log (`pattern`, one capture group), one per time step.
    Log,
    /// A quantity of all particles (VTK/particles.pvd), combined over the particles by
    /// `group` at each write time.
    Particles,
}

/// Combining the rows of one x.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// Mean.
    Mean,
    /// Sum.
    Sum,
    /// Minimum.
    Min,
    /// Maximum.
    Max,
}

/// Reduction of a series to one number (or none: `all`).
#[derive(Debug, Default, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Reduce {
    /// The last row.
    #[default]
    Last,
    /// The first row.
    First,
    /// Mean of the rows.
    Mean,
    /// Minimum.
    Min,
    /// Maximum.
    Max,
    /// Standard deviation.
    Std,
    /// Maximum minus minimum.
    Range,
    /// Every row (a profile).
    All,
}

/// A `[[derived]]` quantity.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// Name in the CSV.
    pub name: String,
    /// The metric it is computed from.
    pub metric: String,
    /// ratio, relativeError or difference.
    pub op: DerivedOp,
    /// The reference variant: these parameter values, the others equal.
    pub reference: Option<toml::Table>,
    /// An analytic reference.
    pub value: Option<f64>,
}

/// The operation of a derived quantity.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "camelCase")]
pub enum DerivedOp {
    /// m / ref.
    Ratio,
    /// m / ref - 1.
    RelativeError,
    /// m - ref.
    Difference,
}

/// A `[[plot]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plot {
    /// PNG file name in the study folder.
    pub file: String,
    /// A parameter, or `x` for profiles.
    pub x: String,
    /// Metric or derived names.
    pub y: Vec<String>,
    /// Parameters whose combinations make separate lines.
    #[serde(default)]
    pub lines: Vec<String>,
    /// Title.
    pub title: Option<String>,
    /// Logarithmic x axis.
    #[serde(default)]
    pub logx: bool,
    /// Logarithmic y axis.
    #[serde(default)]
    pub logy: bool,
    /// Only variants with these parameter values.
    pub only: Option<toml::Table>,
    /// Horizontal reference lines (e.g. an analytic value), drawn dashed.
    #[serde(default)]
    pub hline: Vec<f64>,
}

/// A `[[recommend]]`: the cheapest variant within each error bound.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recommend {
    /// The error metric or derived quantity (its absolute value is bounded).
    pub error: String,
    /// The bounds.
    pub bounds: Vec<f64>,
    /// What is minimised: a metric (e.g. cpuTime) or a numeric parameter (e.g. a).
    pub cost: String,
    /// Parameters giving one recommendation per combination.
    #[serde(default)]
    pub by: Vec<String>,
    /// Only variants with these parameter values.
    pub only: Option<toml::Table>,
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    study: StudyTable,
    #[serde(default)]
    parameter: Vec<Parameter>,
    #[serde(default)]
    metric: Vec<Metric>,
    #[serde(default)]
    derived: Vec<Derived>,
    #[serde(default)]
    plot: Vec<Plot>,
    #[serde(default)]
    recommend: Vec<Recommend>,
}

/// A loaded spec with its paths resolved.
#[derive(Debug)]
pub struct Spec {
    /// The spec file as given.
    pub path: PathBuf,
    /// `[study]`.
    pub study: StudyTable,
    /// The template folder (absolute).
    pub template: PathBuf,
    /// The study folder (absolute).
    pub output: PathBuf,
    /// Parameters with their values converted.
    pub parameters: Vec<(Parameter, Vec<NewValue>)>,
    /// Metrics.
    pub metrics: Vec<Metric>,
    /// Derived quantities.
    pub derived: Vec<Derived>,
    /// Plots.
    pub plots: Vec<Plot>,
    /// Recommendations.
    pub recommend: Vec<Recommend>,
}

impl Spec {
    /// The spec file's name for messages.
    pub fn file(&self) -> String {
        self.path.display().to_string()
    }
}

/// Reads and checks the structure of `path` (the case-dependent checks are in
/// [`super::prepare`]).
pub fn load(path: &Path) -> Result<Spec> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::input(
            &file,
            "",
            format!("cannot read the study spec: {e}"),
            "give the path of a TOML study spec (see docs/studies.md)",
        )
    })?;
    parse(&text, path)
}

/// Checks the structure of the spec text `text` read from `path` (the template and the
/// outputs are resolved relative to `path`; see [`load`]).
pub fn parse(text: &str, path: &Path) -> Result<Spec> {
    let file = path.display().to_string();
    let raw: SpecFile = toml::from_str(text).map_err(|e| {
        let key = e
            .span()
            .map(|s| {
                let line = text[..s.start].matches('\n').count() + 1;
                format!("line {line}")
            })
            .unwrap_or_default();
        Error::input(
            &file,
            &key,
            e.message().to_string(),
            "correct the spec (the keys and types are listed in docs/studies.md)",
        )
    })?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let template = dir.join(&raw.study.template);
    if !template
        .join(&raw.study.case)
        .join("system/controlDict")
        .is_file()
    {
        return Err(Error::input(
            &file,
            "study.template",
            format!(
                "{} is not a case template: no {}",
                template.display(),
                template.join(&raw.study.case).join("system/controlDict").display()
            ),
            "set `template` (relative to the spec) to a folder holding an OpenFOAM case, and `case` \
             to the case folder inside it if it is not the template itself",
        ));
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "study".into());
    let output = dir.join(
        raw.study
            .output
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{stem}.run"))),
    );
    if raw.study.jobs == Some(0) {
        return Err(Error::input(
            &file,
            "study.jobs",
            "0 jobs",
            "give at least 1, or leave it out (the number of cores)",
        ));
    }
    if raw.parameter.is_empty() {
        return Err(Error::input(
            &file,
            "parameter",
            "the study has no [[parameter]]",
            "add at least one [[parameter]] with a name, values and set",
        ));
    }
    let mut parameters = Vec::new();
    let mut names: Vec<&str> = Vec::new();
    for (k, p) in raw.parameter.iter().enumerate() {
        let key = format!("parameter[{k}] ({})", p.name);
        check_name(&file, &key, &p.name, &mut names)?;
        if p.values.is_empty() {
            return Err(Error::input(
                &file,
                &format!("{key}.values"),
                "the list of values is empty",
                "give at least one value, e.g. `values = [1, 2, 4]`",
            ));
        }
        let vals = p
            .values
            .iter()
            .map(|v| {
                to_value(v).ok_or_else(|| {
                    Error::input(
                        &file,
                        &format!("{key}.values"),
                        format!("`{v}` is not a number, string, boolean or list of numbers"),
                        "give numbers, strings, booleans or lists of numbers",
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        parameters.push(vals);
    }
    let reserved = ["variant", "metric", "x", "value"];
    for n in &names {
        if reserved.contains(n) {
            return Err(Error::input(
                &file,
                &format!("parameter ({n})"),
                "the name is one of the CSV's own columns",
                format!("rename it: {} are taken", reserved.join(", ")),
            ));
        }
    }
    let spec = Spec {
        path: path.to_path_buf(),
        template,
        output,
        parameters: raw.parameter.into_iter().zip(parameters).collect(),
        metrics: raw.metric,
        derived: raw.derived,
        plots: raw.plot,
        recommend: raw.recommend,
        study: raw.study,
    };
    check_outputs(&spec)?;
    Ok(spec)
}

/// Checks that `name` (a CSV column or metric name) is plain and not in `names`, and adds it.
fn check_name<'a>(file: &str, key: &str, name: &'a str, names: &mut Vec<&'a str>) -> Result<()> {
    if name.is_empty() || name.contains([',', '"', '\n']) || names.contains(&name) {
        return Err(Error::input(
            file,
            key,
            "the name is empty, repeated or holds a comma or quote",
            "give each parameter, metric and derived quantity a distinct plain name",
        ));
    }
    names.push(name);
    Ok(())
}

/// A spec written from `text` next to a template holding only system/controlDict (tests).
#[cfg(test)]
pub(crate) fn test_spec(text: &str) -> (tempfile::TempDir, Result<Spec>) {
    let dir = tempfile::tempdir().expect("temporary folder");
    std::fs::create_dir_all(dir.path().join("case/system")).expect("case folder");
    std::fs::write(dir.path().join("case/system/controlDict"), "x 1;").expect("controlDict");
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).expect("spec");
    let spec = load(&path);
    (dir, spec)
}

/// A TOML value as written in the CSV (as a parameter value would be).
pub fn value_label(v: &toml::Value) -> String {
    to_value(v)
        .map(|x| x.label())
        .unwrap_or_else(|| v.to_string())
}

/// A TOML value as a parameter value.
fn to_value(v: &toml::Value) -> Option<NewValue> {
    Some(match v {
        toml::Value::Integer(i) => NewValue::Integer(*i),
        toml::Value::Float(x) => NewValue::Number(*x),
        toml::Value::Boolean(b) => NewValue::Bool(*b),
        toml::Value::String(s) => NewValue::Text(s.clone()),
        toml::Value::Array(a) => NewValue::Numbers(
            a.iter()
                .map(|x| match x {
                    toml::Value::Integer(i) => Some(*i as f64),
                    toml::Value::Float(f) => Some(*f),
                    _ => None,
                })
                .collect::<Option<Vec<_>>>()?,
        ),
        _ => return None,
    })
}

/// The checks among metrics, derived quantities and plots (names, references).
fn check_outputs(spec: &Spec) -> Result<()> {
    let file = spec.file();
    let params: Vec<&str> = spec
        .parameters
        .iter()
        .map(|(p, _)| p.name.as_str())
        .collect();
    let mut names: Vec<&str> = Vec::new();
    for (k, m) in spec.metrics.iter().enumerate() {
        let key = format!("metric[{k}] ({})", m.name);
        check_name(&file, &key, &m.name, &mut names)?;
        let series = m.kind == MetricKind::Series;
        if series && (m.file.is_none() || m.column.is_none()) {
            return Err(Error::input(
                &file,
                &key,
                "a series metric needs `file` and `column`",
                "add `file = \"postProcessing/<name>/*/<file>\"` and `column = \"<name>\"` (or a number), \
                 or set `kind = \"wallTime\"` / `\"steps\"`",
            ));
        }
        if m.kind == MetricKind::Log {
            let ok = m
                .pattern
                .as_deref()
                .and_then(|p| regex::Regex::new(p).ok())
                .is_some_and(|r| r.captures_len() >= 2);
            if !ok || m.column.is_some() {
                return Err(Error::input(
                    &file,
                    &key,
                    "a log metric needs a `pattern`: a regular expression with one group for the number",
                    "e.g. `pattern = 'Courant Number mean: \\S+ max: (\\S+)'` (`file` may name the log, \
                     default: the log of the last run command)",
                ));
            }
            continue;
        }
        if m.kind == MetricKind::Particles {
            let q = m.quantity.as_deref().unwrap_or("");
            let (base, comp) = q.split_once('_').unwrap_or((q, ""));
            let ok = ["x", "y", "z", "radius", "voidfraction", "count", "id"].contains(&q)
                || (["velocity", "fluidForce"].contains(&base)
                    && ["", "x", "y", "z"].contains(&comp));
            if !ok || m.file.is_some() || m.column.is_some() {
                return Err(Error::input(
                    &file,
                    &key,
                    format!("`quantity = \"{q}\"` is not a particle quantity"),
                    "give one of x y z radius voidfraction count velocity velocity_x|y|z fluidForce \
                     fluidForce_x|y|z (read from VTK/particles.pvd), and `group` = mean|sum|min|max",
                ));
            }
            if !spec
                .template
                .join(&spec.study.case)
                .join("constant/couplingProperties")
                .is_file()
            {
                return Err(Error::input(
                    &file,
                    &key,
                    "a particles metric needs a coupled case (the template has no constant/couplingProperties)",
                    "use a series metric of the case's outputs",
                ));
            }
            continue;
        }
        if m.quantity.is_some() {
            return Err(Error::input(
                &file,
                &key,
                "`quantity` is for particles metrics",
                "remove it, or set `kind = \"particles\"`",
            ));
        }
        if m.pattern.is_some() {
            return Err(Error::input(
                &file,
                &key,
                "`pattern` is for log metrics",
                "remove it, or set `kind = \"log\"`",
            ));
        }
        if !series && (m.file.is_some() || m.column.is_some()) {
            return Err(Error::input(
                &file,
                &key,
                "`file` and `column` are for series metrics only",
                "remove them, or set `kind = \"series\"`",
            ));
        }
    }
    for (k, d) in spec.derived.iter().enumerate() {
        let key = format!("derived[{k}] ({})", d.name);
        if names.contains(&d.name.as_str()) || d.name.is_empty() {
            return Err(Error::input(
                &file,
                &key,
                "the name is empty or taken",
                "give a distinct name",
            ));
        }
        if !spec.metrics.iter().any(|m| m.name == d.metric) {
            return Err(Error::input(
                &file,
                &format!("{key}.metric"),
                format!("no metric `{}`", d.metric),
                format!("name one of the metrics: {}", names.join(", ")),
            ));
        }
        match (&d.reference, d.value) {
            (Some(r), None) => {
                for (p, _) in r {
                    if !params.contains(&p.as_str()) {
                        return Err(Error::input(
                            &file,
                            &format!("{key}.reference"),
                            format!("no parameter `{p}`"),
                            format!("name parameters of the study: {}", params.join(", ")),
                        ));
                    }
                }
            }
            (None, Some(_)) => {}
            _ => {
                return Err(Error::input(
                    &file,
                    &key,
                    "needs exactly one of `reference` (a variant) and `value` (a number)",
                    "add `reference = { <parameter> = <value> }` or `value = <number>`",
                ))
            }
        }
        names.push(&d.name);
    }
    for (k, p) in spec.plots.iter().enumerate() {
        let key = format!("plot[{k}] ({})", p.file);
        if !p.file.ends_with(".png") || p.file.contains('/') {
            return Err(Error::input(
                &file,
                &key,
                "not a PNG file name",
                "give a name like `vt.png`",
            ));
        }
        if p.x != "x" && !params.contains(&p.x.as_str()) {
            return Err(Error::input(
                &file,
                &format!("{key}.x"),
                format!("`{}` is not a parameter", p.x),
                format!(
                    "use a parameter ({}) or `x` for profiles",
                    params.join(", ")
                ),
            ));
        }
        for y in &p.y {
            // `class`: the stability map (ran / refused / failed of every variant)
            let class_map = y == "class" && p.y.len() == 1;
            if !names.contains(&y.as_str()) && !class_map {
                return Err(Error::input(
                    &file,
                    &format!("{key}.y"),
                    format!("no metric or derived quantity `{y}`"),
                    format!(
                        "name one of: {} (or `class` alone, the map of the variants' classes)",
                        names.join(", ")
                    ),
                ));
            }
        }
        if p.y.is_empty() {
            return Err(Error::input(
                &file,
                &format!("{key}.y"),
                "empty",
                "name at least one metric",
            ));
        }
        for l in p.lines.iter().chain(p.only.iter().flat_map(|t| t.keys())) {
            if !params.contains(&l.as_str()) {
                return Err(Error::input(
                    &file,
                    &format!("{key}.lines"),
                    format!("`{l}` is not a parameter"),
                    format!("name parameters: {}", params.join(", ")),
                ));
            }
        }
    }
    for (k, r) in spec.recommend.iter().enumerate() {
        let key = format!("recommend[{k}]");
        for m in [&r.error, &r.cost] {
            let known =
                names.contains(&m.as_str()) || (m == &r.cost && params.contains(&m.as_str()));
            if !known {
                return Err(Error::input(
                    &file,
                    &key,
                    format!("no metric or derived quantity `{m}`"),
                    format!("name one of: {}", names.join(", ")),
                ));
            }
        }
        if r.bounds.is_empty() || r.by.iter().any(|b| !params.contains(&b.as_str())) {
            return Err(Error::input(
                &file,
                &key,
                "needs error bounds, and `by` must name parameters",
                format!(
                    "e.g. `bounds = [0.01, 0.05]`, `by = [\"{}\"]`",
                    params.first().unwrap_or(&"")
                ),
            ));
        }
    }
    Ok(())
}
