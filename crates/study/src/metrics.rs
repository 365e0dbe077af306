//! Collecting the metrics of the finished variants: postProcessing tables reduced over a
//! window, wall time and time steps; derived quantities against a reference variant or
//! value; the long-format CSV.

use super::runner::{self, Status};
use super::spec::{Derived, DerivedOp, Group, Metric, MetricKind, Reduce, Spec};
use super::variants::Variant;
use cfdem_text::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One value of the CSV: a variant's metric (at `x` for profiles).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Variant number.
    pub variant: usize,
    /// Metric or derived name.
    pub metric: String,
    /// Abscissa of a profile row.
    pub x: Option<f64>,
    /// The value.
    pub value: f64,
}

/// Files matching `pattern` under `case` (`*` in a segment matches any part of a name),
/// ordered by the numeric value of the matched names (time folders), else by name.
pub fn glob(case: &Path, pattern: &str) -> Vec<PathBuf> {
    let mut found = vec![(case.to_path_buf(), Vec::<f64>::new())];
    for seg in pattern.split('/').filter(|s| !s.is_empty()) {
        let mut next = Vec::new();
        for (dir, keys) in &found {
            if !seg.contains('*') {
                let p = dir.join(seg);
                if p.exists() {
                    next.push((p, keys.clone()));
                }
                continue;
            }
            let (pre, post) = seg.split_once('*').unwrap_or((seg, ""));
            let Ok(rd) = std::fs::read_dir(dir) else {
                continue;
            };
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                if name.len() >= pre.len() + post.len()
                    && name.starts_with(pre)
                    && name.ends_with(post)
                {
                    let mid = &name[pre.len()..name.len() - post.len()];
                    let mut k = keys.clone();
                    k.push(mid.parse::<f64>().unwrap_or(f64::INFINITY));
                    next.push((e.path(), k));
                }
            }
        }
        found = next;
    }
    found.sort_by(|a, b| {
        a.1.partial_cmp(&b.1)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.0.cmp(&b.0))
    });
    found
        .into_iter()
        .filter(|(p, _)| p.is_file())
        .map(|(p, _)| p)
        .collect()
}

pub use cfdem_post::table::Table;

/// Reads a whitespace-separated table ([`Table::read`]).
pub fn read_table(path: &Path) -> Result<Table> {
    Table::read(path).map_err(|e| usage(e.to_string()))
}

/// A study error with message `msg`.
fn usage(msg: impl Into<String>) -> Error {
    Error::Usage(msg.into())
}

/// The values of metric `m` for the variant whose case is `case`.
pub fn collect(
    m: &Metric,
    case: &Path,
    status: &Status,
    last_log: &str,
) -> Result<Vec<(Option<f64>, f64)>> {
    match m.kind {
        MetricKind::WallTime => Ok(vec![(None, status.wall_time)]),
        MetricKind::CpuTime => Ok(vec![(None, status.cpu_time)]),
        MetricKind::Steps => {
            let log = case.join(last_log);
            let text = std::fs::read(&log).map_err(|e| usage(format!("{}: {e}", log.display())))?;
            let n = String::from_utf8_lossy(&text)
                .lines()
                .filter(|l| l.starts_with("Time = "))
                .count();
            Ok(vec![(None, n as f64)])
        }
        MetricKind::Series => series(m, case),
        MetricKind::Particles => particles(m, case),
        MetricKind::Log => {
            let log = case.join(m.file.as_deref().unwrap_or(last_log));
            let text = std::fs::read(&log).map_err(|e| usage(format!("{}: {e}", log.display())))?;
            let re = regex::Regex::new(m.pattern.as_deref().unwrap_or(""))
                .map_err(|e| usage(e.to_string()))?;
            // x: the time of the step ("Time = t" lines), else the match number
            let (mut t, mut k, mut pts) = (f64::NAN, 0.0, Vec::new());
            for line in String::from_utf8_lossy(&text).lines() {
                if let Some(rest) = line.strip_prefix("Time = ") {
                    t = rest.trim().parse().unwrap_or(f64::NAN);
                }
                if let Some(v) = re
                    .captures(line)
                    .and_then(|c| c.get(1))
                    .and_then(|g| g.as_str().parse::<f64>().ok())
                {
                    k += 1.0;
                    pts.push((if t.is_nan() { k } else { t }, v));
                }
            }
            if pts.is_empty() {
                return Err(usage(format!(
                    "{}: no line matches `{}`",
                    log.display(),
                    m.pattern.as_deref().unwrap_or("")
                )));
            }
            reduce(m, pts)
        }
    }
}

/// A quantity of the particles at each write time (VTK/particles.pvd), combined over the
/// particles by `group` (default mean).
fn particles(m: &Metric, case: &Path) -> Result<Vec<(Option<f64>, f64)>> {
    use cfdem_text::vtk;
    let index = case.join("VTK/particles.pvd");
    let pvd =
        vtk::PvdIndex::open(&index).map_err(|e| usage(format!("{}: {e}", index.display())))?;
    if pvd.entries().is_empty() {
        return Err(usage(format!("{}: no particle files", index.display())));
    }
    let q = m.quantity.as_deref().unwrap_or("");
    let (base, comp) = q.split_once('_').unwrap_or((q, ""));
    let mut pts = Vec::new();
    for e in pvd.entries() {
        let f = case.join("VTK").join(&e.file);
        let d = vtk::read_vtp(&f).map_err(|err| usage(format!("{}: {err}", f.display())))?;
        let axis = |c: &str| ["x", "y", "z"].iter().position(|a| *a == c);
        let values: Vec<f64> = match (base, comp) {
            ("count", _) => vec![d.number_of_points as f64],
            ("x" | "y" | "z", "") => {
                let k = axis(base).unwrap_or(0);
                d.points.values.chunks(3).map(|p| p[k]).collect()
            }
            _ => {
                let a = d
                    .point_data
                    .get(base)
                    .ok_or_else(|| usage(format!("{}: no array {base}", f.display())))?;
                let n = a.components.max(1);
                match axis(comp) {
                    Some(k) if n == 3 => a.values.chunks(3).map(|v| v[k]).collect(),
                    None if n == 3 => a
                        .values
                        .chunks(3)
                        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                        .collect(),
                    _ => a.values.clone(),
                }
            }
        };
        if values.is_empty() {
            continue;
        }
        let n = values.len() as f64;
        let v = match m.group.unwrap_or(Group::Mean) {
            _ if base == "count" => values[0],
            Group::Mean => values.iter().sum::<f64>() / n,
            Group::Sum => values.iter().sum(),
            Group::Min => values.iter().cloned().fold(f64::INFINITY, f64::min),
            Group::Max => values.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        };
        pts.push((e.time, v));
    }
    reduce(m, pts)
}

fn series(m: &Metric, case: &Path) -> Result<Vec<(Option<f64>, f64)>> {
    let pattern = m.file.as_deref().unwrap_or("");
    let mut files = glob(case, pattern);
    if files.is_empty() {
        return Err(usage(format!("no file {pattern} in {}", case.display())));
    }
    if m.latest {
        files = files.split_off(files.len() - 1);
    }
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for f in &files {
        let t = read_table(f)?;
        let col = match &m.column {
            Some(toml::Value::Integer(i)) if *i >= 1 => (*i - 1) as usize,
            Some(toml::Value::String(s)) => {
                t.names.iter().position(|n| n == s).ok_or_else(|| {
                    usage(format!(
                        "{}: no column `{s}` (header: {})",
                        f.display(),
                        if t.names.is_empty() {
                            "none".to_string()
                        } else {
                            t.names.join(" ")
                        }
                    ))
                })?
            }
            _ => return Err(usage("`column` must be a name or a number >= 1")),
        };
        // a restarted run's file replaces the rows from its first x on
        let first = t.rows.first().and_then(|r| r.first()).copied();
        if let Some(x0) = first {
            pts.retain(|(x, _)| *x < x0);
        }
        for r in &t.rows {
            let v = *r.get(col).ok_or_else(|| {
                usage(format!("{}: a row has no column {}", f.display(), col + 1))
            })?;
            pts.push((r[0], v));
        }
    }
    if let Some(g) = m.group {
        let mut grouped: Vec<(f64, Vec<f64>)> = Vec::new();
        for (x, v) in pts {
            match grouped.last_mut() {
                Some((gx, vs)) if *gx == x => vs.push(v),
                _ => grouped.push((x, vec![v])),
            }
        }
        pts = grouped
            .into_iter()
            .map(|(x, vs)| {
                let n = vs.len() as f64;
                let v = match g {
                    Group::Mean => vs.iter().sum::<f64>() / n,
                    Group::Sum => vs.iter().sum(),
                    Group::Min => vs.iter().cloned().fold(f64::INFINITY, f64::min),
                    Group::Max => vs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                };
                (x, v)
            })
            .collect();
    }
    reduce(m, pts)
}

/// Applies the metric's abs, window and reduction to the points (x, value).
fn reduce(m: &Metric, mut pts: Vec<(f64, f64)>) -> Result<Vec<(Option<f64>, f64)>> {
    let pattern = m.file.as_deref().or(m.pattern.as_deref()).unwrap_or("");
    if m.abs {
        for p in &mut pts {
            p.1 = p.1.abs();
        }
    }
    if let Some([a, b]) = m.window {
        pts.retain(|(x, _)| *x >= a && *x <= b);
    }
    if pts.is_empty() {
        return Err(usage(format!(
            "{pattern}: no rows{}",
            m.window
                .map(|w| format!(" in the window {w:?}"))
                .unwrap_or_default()
        )));
    }
    let vals: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let n = vals.len() as f64;
    let mean = vals.iter().sum::<f64>() / n;
    let one = |v: f64| Ok(vec![(None, v)]);
    match m.reduce {
        Reduce::All => Ok(pts.into_iter().map(|(x, v)| (Some(x), v)).collect()),
        Reduce::Last => one(vals[vals.len() - 1]),
        Reduce::First => one(vals[0]),
        Reduce::Mean => one(mean),
        Reduce::Min => one(vals.iter().cloned().fold(f64::INFINITY, f64::min)),
        Reduce::Max => one(vals.iter().cloned().fold(f64::NEG_INFINITY, f64::max)),
        Reduce::Std => one((vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()),
        Reduce::Range => one(vals.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - vals.iter().cloned().fold(f64::INFINITY, f64::min)),
    }
}

/// The values of `d` for variant `v` from the rows of the metrics: one, or one per x of a
/// profile (matched by x in the reference variant's profile).
fn derive(
    spec: &Spec,
    d: &Derived,
    v: &Variant,
    variants: &[Variant],
    rows: &[Row],
) -> Vec<(Option<f64>, f64)> {
    let values_of = |i: usize| -> Vec<(Option<f64>, f64)> {
        rows.iter()
            .filter(|r| r.variant == i && r.metric == d.metric)
            .map(|r| (r.x, r.value))
            .collect()
    };
    let mine = values_of(v.index);
    let reference: Vec<(Option<f64>, f64)> = match (&d.reference, d.value) {
        (_, Some(x)) => mine.iter().map(|(at, _)| (*at, x)).collect(),
        (Some(sel), None) => {
            // the reference: the selected values, the others as in `v`, except parameters
            // zipped with a selected one, which follow it
            let tag = |name: &str| {
                let p = spec
                    .parameters
                    .iter()
                    .find(|(p, _)| p.name == name)
                    .map(|(p, _)| p);
                match spec.study.combine {
                    super::spec::Combine::Zip => Some("all".to_string()),
                    super::spec::Combine::Product => p.and_then(|p| p.zip.clone()),
                }
            };
            let followers: Vec<Option<String>> =
                sel.keys().map(|k| tag(k)).filter(Option::is_some).collect();
            let want: Vec<Option<String>> = spec
                .parameters
                .iter()
                .zip(&v.values)
                .map(|((p, _), x)| match sel.get(&p.name) {
                    Some(t) => Some(super::spec::value_label(t)),
                    None if followers.contains(&tag(&p.name)) => None,
                    None => Some(x.label()),
                })
                .collect();
            match variants.iter().find(|w| {
                w.values
                    .iter()
                    .zip(&want)
                    .all(|(x, want)| want.as_ref().is_none_or(|want| x.label() == *want))
            }) {
                Some(r) => values_of(r.index),
                None => return Vec::new(),
            }
        }
        (None, None) => return Vec::new(),
    };
    mine.iter()
        .filter_map(|(at, m)| {
            let r = reference.iter().find(|(x, _)| x == at)?.1;
            let value = match d.op {
                DerivedOp::Ratio => m / r,
                DerivedOp::RelativeError => m / r - 1.0,
                DerivedOp::Difference => m - r,
            };
            Some((*at, value))
        })
        .collect()
}

/// The rows of every finished variant, and the warnings for metrics that could not be read.
pub fn gather(spec: &Spec, variants: &[Variant]) -> (Vec<Row>, Vec<String>) {
    let mut rows = Vec::new();
    let mut warnings = Vec::new();
    let last_log = runner::run_commands(spec)
        .last()
        .map(|c| runner::log_name(c))
        .unwrap_or_default();
    for v in variants {
        let dir = spec.output.join(&v.name);
        let Some(status) = runner::read_status(&dir).filter(|s| s.state == "done") else {
            continue;
        };
        let case = dir.join(&spec.study.case);
        for m in &spec.metrics {
            match collect(m, &case, &status, &last_log) {
                Ok(vals) => rows.extend(vals.into_iter().map(|(x, value)| Row {
                    variant: v.index,
                    metric: m.name.clone(),
                    x,
                    value,
                })),
                Err(e) => warnings.push(format!("variant {}: metric {}: {e}", v.name, m.name)),
            }
        }
    }
    let mut derived = Vec::new();
    for d in &spec.derived {
        for v in variants {
            for (x, value) in derive(spec, d, v, variants, &rows) {
                derived.push(Row {
                    variant: v.index,
                    metric: d.name.clone(),
                    x,
                    value,
                });
            }
        }
    }
    rows.extend(derived);
    rows.sort_by_key(|r| r.variant);
    (rows, warnings)
}

/// A CSV cell, quoted when needed.
pub fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " | "))
    } else {
        s.to_string()
    }
}

/// The long-format CSV: variant, the parameters, metric, x, value.
pub fn csv(spec: &Spec, variants: &[Variant], rows: &[Row]) -> String {
    let mut out = String::from("variant");
    for (p, _) in &spec.parameters {
        out.push(',');
        out.push_str(&cell(&p.name));
    }
    out.push_str(",metric,x,value,class,reason\n");
    let mut classes = std::collections::HashMap::new();
    let mut class_of = |v: &Variant| -> String {
        classes
            .entry(v.index)
            .or_insert_with(|| {
                let (c, why) = variant_class(spec, v);
                format!("{},{}", c.name(), cell(&why))
            })
            .clone()
    };
    let mut line = |out: &mut String, v: &Variant, rest: &str| {
        out.push_str(&v.name);
        for x in &v.values {
            out.push(',');
            out.push_str(&cell(&x.label()));
        }
        out.push_str(&format!(",{rest},{}\n", class_of(v)));
    };
    for r in rows {
        let x = r.x.map(|x| format!("{x}")).unwrap_or_default();
        line(
            &mut out,
            &variants[r.variant],
            &format!("{},{x},{}", cell(&r.metric), r.value),
        );
    }
    // variants without a value still get their class
    for v in variants {
        if !rows.iter().any(|r| r.variant == v.index) {
            line(&mut out, v, ",,");
        }
    }
    out
}

/// The class of variant `v` ([`super::class`]) and its reason.
pub fn variant_class(spec: &Spec, v: &Variant) -> (super::class::Class, String) {
    let dir = spec.output.join(&v.name);
    super::class::classify(
        runner::read_status(&dir).as_ref(),
        &dir.join(&spec.study.case),
    )
}

/// The table of variants: parameters, status, wall time, error.
pub fn variants_csv(spec: &Spec, variants: &[Variant]) -> String {
    let mut out = String::from("variant");
    for (p, _) in &spec.parameters {
        out.push(',');
        out.push_str(&cell(&p.name));
    }
    out.push_str(",status,wall_time,error,class,reason\n");
    for v in variants {
        let st = runner::read_status(&spec.output.join(&v.name));
        let (state, wall, err) = match &st {
            Some(s) if s.state == "running" => {
                ("pending".to_string(), String::new(), String::new())
            }
            Some(s) => (
                s.state.clone(),
                format!("{:.2}", s.wall_time),
                s.error.clone(),
            ),
            None => ("pending".into(), String::new(), String::new()),
        };
        out.push_str(&v.name);
        for x in &v.values {
            out.push(',');
            out.push_str(&cell(&x.label()));
        }
        let (class, why) = variant_class(spec, v);
        out.push_str(&format!(
            ",{state},{wall},{},{},{}\n",
            cell(&err),
            class.name(),
            cell(&why)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_follow_zipped_parameters_and_profiles_match_by_x() {
        let (_dir, spec) = super::super::spec::test_spec(
            r#"[study]
template = "case"
[[parameter]]
name = "fluid"
values = ["water", "oil"]
[[parameter]]
name = "SR"
values = [2, 4]
zip = "mesh"
[[parameter]]
name = "n"
values = [20, 10]
zip = "mesh"
[[metric]]
name = "vt"
kind = "wallTime"
[[metric]]
name = "u"
kind = "steps"
[[derived]]
name = "norm"
metric = "vt"
op = "ratio"
reference = { SR = 4 }
[[derived]]
name = "du"
metric = "u"
op = "difference"
reference = { SR = 4 }
"#,
        );
        let spec = spec.unwrap();
        let variants = super::super::variants::expand(&spec).unwrap();
        // variants: water SR 2, water SR 4, oil SR 2, oil SR 4
        let mut rows: Vec<Row> = [1.0, 2.0, 3.0, 6.0]
            .iter()
            .enumerate()
            .map(|(i, v)| Row {
                variant: i,
                metric: "vt".into(),
                x: None,
                value: *v,
            })
            .collect();
        for i in 0..4 {
            for x in [0.5, 1.5] {
                rows.push(Row {
                    variant: i,
                    metric: "u".into(),
                    x: Some(x),
                    value: x * i as f64,
                });
            }
        }
        let d =
            |k: usize, i: usize| derive(&spec, &spec.derived[k], &variants[i], &variants, &rows);
        assert_eq!(d(0, 0), vec![(None, 0.5)]);
        assert_eq!(d(0, 2), vec![(None, 0.5)]);
        assert_eq!(d(0, 3), vec![(None, 1.0)]);
        assert_eq!(d(1, 2), vec![(Some(0.5), -0.5), (Some(1.5), -1.5)]);
    }
}
