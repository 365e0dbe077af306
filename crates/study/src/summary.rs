//! `summary.md` of a study: one Markdown table row per finished variant with its parameters
//! and scalar metrics, and the recommendations of the spec: the cheapest variant whose error
//! stays within each bound.

use super::metrics::Row;
use super::spec::{Recommend, Spec};
use super::variants::Variant;

/// A number for a table: 4 significant digits.
fn num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e6 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        let decimals = (3 - e).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// The scalar value of `metric` of variant `i`.
fn value(rows: &[Row], i: usize, metric: &str) -> Option<f64> {
    rows.iter()
        .find(|r| r.variant == i && r.metric == metric && r.x.is_none())
        .map(|r| r.value)
}

/// The Markdown summary.
pub fn markdown(spec: &Spec, variants: &[Variant], rows: &[Row]) -> String {
    let params: Vec<&str> = spec
        .parameters
        .iter()
        .map(|(p, _)| p.name.as_str())
        .collect();
    let mut scalars: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| r.x.is_none()) {
        if !scalars.contains(&r.metric.as_str()) {
            scalars.push(&r.metric);
        }
    }
    let mut out = format!(
        "<!-- written by `cfdemSolverVOF study {}` -->\n\n| variant | {} | {} |\n|{}\n",
        spec.path.display(),
        params.join(" | "),
        scalars.join(" | "),
        " --- |".repeat(1 + params.len() + scalars.len())
    );
    for v in variants {
        if !rows.iter().any(|r| r.variant == v.index) {
            continue;
        }
        let vals: Vec<String> = v.values.iter().map(|x| x.label()).collect();
        let ms: Vec<String> = scalars
            .iter()
            .map(|m| value(rows, v.index, m).map(num).unwrap_or_default())
            .collect();
        out.push_str(&format!(
            "| {} | {} | {} |\n",
            v.name,
            vals.join(" | "),
            ms.join(" | ")
        ));
    }
    for r in &spec.recommend {
        out.push('\n');
        out.push_str(&recommend(spec, r, variants, rows));
    }
    out
}

/// The recommendation lines of `r`: per group of the `by` parameters and per bound, the
/// variant of least cost such that it and every costlier variant have |error| within the
/// bound (convergence "from this setting on").
fn recommend(spec: &Spec, r: &Recommend, variants: &[Variant], rows: &[Row]) -> String {
    let index = |n: &str| spec.parameters.iter().position(|(p, _)| p.name == n);
    // the parameters that vary, but for the `by` ones
    let describe = |v: &Variant, skip: &[String]| {
        spec.parameters
            .iter()
            .zip(&v.values)
            .filter(|((p, values), _)| !skip.contains(&p.name) && values.len() > 1)
            .map(|((p, _), x)| format!("{} = {}", p.name, x.label()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut groups: Vec<String> = Vec::new();
    for v in variants {
        let g =
            r.by.iter()
                .filter_map(|n| index(n).map(|i| format!("{n} = {}", v.values[i].label())))
                .collect::<Vec<_>>()
                .join(", ");
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    let mut out = format!(
        "Recommended (least {}, with |{}| within the bound for it and every variant of larger {0}{}):\n\n",
        r.cost,
        r.error,
        if r.by.is_empty() {
            String::new()
        } else {
            format!(", per {}", r.by.join(", "))
        }
    );
    for g in &groups {
        for &b in &r.bounds {
            // the group's variants from the costliest down: the last one before the first
            // that leaves the bound (a lucky cheap variant past a failing one is not taken)
            let mut members: Vec<(&Variant, f64, f64)> = variants
                .iter()
                .filter(|v| {
                    let gv = r
                        .by
                        .iter()
                        .filter_map(|n| index(n).map(|i| format!("{n} = {}", v.values[i].label())))
                        .collect::<Vec<_>>()
                        .join(", ");
                    gv == *g
                        && r.only.as_ref().is_none_or(|sel| {
                            sel.iter().all(|(k, want)| {
                                index(k).is_some_and(|i| {
                                    v.values[i].label() == super::spec::value_label(want)
                                })
                            })
                        })
                })
                .filter_map(|v| {
                    // the cost: a metric, or a numeric parameter (e.g. SR, a)
                    let cost = match index(&r.cost) {
                        Some(i) => v.values[i].as_f64(),
                        None => value(rows, v.index, &r.cost),
                    };
                    Some((v, value(rows, v.index, &r.error)?, cost?))
                })
                .collect();
            members.sort_by(|a, b| b.2.total_cmp(&a.2));
            let best = members
                .iter()
                .take_while(|(_, e, _)| e.abs() <= b)
                .last()
                .copied();
            let head = if g.is_empty() {
                String::new()
            } else {
                format!("{g}: ")
            };
            out.push_str(&match best {
                Some((v, e, c)) => format!(
                    "- {head}|{}| <= {}: variant {} ({}), {} = {}{}\n",
                    r.error,
                    cfdem_text::foam_text::editor::fmt_number(b),
                    v.name,
                    describe(v, &r.by),
                    r.error,
                    num(e),
                    // a parameter cost is in the description already
                    if index(&r.cost).is_some() {
                        String::new()
                    } else {
                        format!(", {} = {}", r.cost, num(c))
                    }
                ),
                None => format!(
                    "- {head}|{}| <= {}: no variant reaches it\n",
                    r.error,
                    cfdem_text::foam_text::editor::fmt_number(b)
                ),
            });
        }
    }
    out
}
