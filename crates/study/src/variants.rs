//! The variants of a study: parameter lists combined by Cartesian product of zip groups.

use super::spec::{Combine, Spec};
use cfdem_text::error::{Error, Result};
use cfdem_text::foam_text::editor::NewValue;

/// One variant: its number, folder name and one value per parameter (spec order).
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// 0-based number.
    pub index: usize,
    /// Zero-padded folder name.
    pub name: String,
    /// The value of each parameter.
    pub values: Vec<NewValue>,
}

/// All variants of `spec`, in order: the first group varies slowest.
pub fn expand(spec: &Spec) -> Result<Vec<Variant>> {
    // Groups of parameter indices: one per zip tag (in order of first use), one per untagged
    // parameter; a zipped study is one group.
    let mut groups: Vec<(Option<&str>, Vec<usize>)> = Vec::new();
    for (i, (p, _)) in spec.parameters.iter().enumerate() {
        let tag = match spec.study.combine {
            Combine::Zip => Some("all"),
            Combine::Product => p.zip.as_deref(),
        };
        match groups.iter_mut().find(|(t, _)| t.is_some() && *t == tag) {
            Some((_, members)) => members.push(i),
            None => groups.push((tag, vec![i])),
        }
    }
    let mut lengths = Vec::new();
    for (tag, members) in &groups {
        let n = spec.parameters[members[0]].1.len();
        for &m in members {
            let (p, v) = &spec.parameters[m];
            if v.len() != n {
                let first = &spec.parameters[members[0]].0.name;
                return Err(Error::input(
                    &spec.file(),
                    &format!("parameter ({}).values", p.name),
                    format!(
                        "{} values, but `{first}` zipped with it{} has {n}",
                        v.len(),
                        tag.map(|t| format!(" (zip = \"{t}\")")).unwrap_or_default()
                    ),
                    "give zipped parameters lists of the same length",
                ));
            }
        }
        lengths.push(n);
    }
    let total: usize = lengths.iter().product();
    let width = total.saturating_sub(1).to_string().len().max(3);
    let mut out = Vec::with_capacity(total);
    for index in 0..total {
        let mut values = vec![NewValue::Integer(0); spec.parameters.len()];
        let mut rest = index;
        for (g, (_, members)) in groups.iter().enumerate().rev() {
            let k = rest % lengths[g];
            rest /= lengths[g];
            for &m in members {
                values[m] = spec.parameters[m].1[k].clone();
            }
        }
        out.push(Variant {
            index,
            name: format!("{index:0width$}"),
            values,
        });
    }
    Ok(out)
}

/// Parses `--only 3,5-7` into variant numbers, checked against `n` variants.
pub fn parse_only(text: &str, n: usize) -> Result<Vec<usize>> {
    let bad = |part: &str| {
        Error::Usage(format!(
            "--only {text}: `{part}` is not a variant number or range of 0..{} (e.g. --only 0,3-5)",
            n.saturating_sub(1)
        ))
    };
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (a.trim(), b.trim()),
            None => (part, part),
        };
        let (a, b): (usize, usize) = (
            a.parse().map_err(|_| bad(part))?,
            b.parse().map_err(|_| bad(part))?,
        );
        if a > b || b >= n {
            return Err(bad(part));
        }
        out.extend(a..=b);
    }
    if out.is_empty() {
        return Err(bad(text));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_of_zip_groups() {
        let (_dir, s) = super::super::spec::test_spec(
            r#"[study]
template = "case"
[[parameter]]
name = "a"
values = [1, 2]
[[parameter]]
name = "SR"
values = [1.5, 2, 3]
zip = "m"
[[parameter]]
name = "n"
values = [40, 30, 20]
zip = "m"
"#,
        );
        let v = expand(&s.unwrap()).unwrap();
        assert_eq!(v.len(), 6);
        assert_eq!(v[0].name, "000");
        let labels: Vec<String> = v[4].values.iter().map(NewValue::label).collect();
        assert_eq!(labels, ["2", "2", "30"]);
        assert_eq!(parse_only("0,3-5", 6).unwrap(), [0, 3, 4, 5]);
        assert!(parse_only("6", 6).is_err());
    }

    #[test]
    fn zipped_lists_must_have_equal_lengths() {
        let (_dir, s) = super::super::spec::test_spec(
            "[study]\ntemplate = \"case\"\ncombine = \"zip\"\n[[parameter]]\nname = \"a\"\nvalues = [1, 2]\n\
             [[parameter]]\nname = \"b\"\nvalues = [1]\n",
        );
        let e = expand(&s.unwrap()).unwrap_err();
        assert!(e.to_string().contains("same length"), "{e}");
    }
}
