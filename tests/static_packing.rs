//! Static porosity of a dense random packing (paper Fig. 11, model.md "Porosity of a dense
//! static packing"), reduced: ~1060 grains of d_p = 2.5 mm settled by LIGGGHTS in a cube of
//! 10 d_p, meshed at SR = 1, porosity sampled by OpenFOAM's `sets` function object on 6 cells
//! of the centreline of the horizontal mid-plane, for the centre, divided and porous-sphere
//! (a = 5) models, run through `cfdemSolverVOF study` (tests/cases/staticPackingSmall).
//!
//! The paper's finding: at SR = 1 the centre and divided models fluctuate strongly from cell
//! to cell, the porous sphere stays close to the mean. A sphere of 5 d_p spreads each grain
//! over ~65 cells, so its cell-to-cell fluctuation should be several times smaller than that
//! of a mapping that keeps each grain within its own one to eight cells: the test asks for at
//! most half the standard deviation along the line of either of the other two (measured here:
//! 0.017 against 0.049 and 0.059 with the clip that passes the solid on; 0.066 and 0.062
//! when it dropped it). Every value must lie in [alphaMin, 1] = [0.3, 1].

mod common;

use common::*;
use std::process::Command;

const SPEC: &str = r#"[study]
template = "TEMPLATE"
case = "CFD"

[[parameter]]
name = "model"
values = ["centre", "divided", "porousSphere"]
set = ["constant/couplingProperties/voidFractionModel"]

[[metric]]
name = "eps"
file = "postProcessing/porosityLine/*/centreline_voidfraction.xy"
column = 2
reduce = "all"
latest = true

[[metric]]
name = "eps_std"
file = "postProcessing/porosityLine/*/centreline_voidfraction.xy"
column = 2
reduce = "std"
latest = true

[[plot]]
file = "porosity.png"
x = "x"
y = ["eps"]
lines = ["model"]
"#;

#[test]
fn porous_sphere_smooths_the_porosity_of_a_packing_at_sr_1() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("staticPackingSmall.toml");
    let template = repo("tests/cases/staticPackingSmall");
    std::fs::write(
        &spec,
        SPEC.replace("TEMPLATE", &template.display().to_string()),
    )
    .unwrap();
    let out = Command::new(solver())
        .arg("study")
        .arg(&spec)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    let csv = std::fs::read_to_string(tmp.path().join("staticPackingSmall.run/study.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let of = |model: &str, metric: &str| -> Vec<f64> {
        rows.iter()
            .filter(|r| r[1] == model && r[2] == metric)
            .map(|r| r[4].parse().unwrap())
            .collect()
    };
    for model in ["centre", "divided", "porousSphere"] {
        let eps = of(model, "eps");
        assert_eq!(eps.len(), 6, "{model}: {csv}");
        assert!(
            eps.iter().all(|e| (0.3 - 1e-12..=1.0 + 1e-12).contains(e)),
            "{model}: {eps:?}"
        );
    }
    let std = |m: &str| of(m, "eps_std")[0];
    let (c, d, p) = (std("centre"), std("divided"), std("porousSphere"));
    eprintln!("std along the line: centre {c:.4}, divided {d:.4}, porousSphere {p:.4}");
    assert!(
        p < 0.5 * c && p < 0.5 * d,
        "centre {c}, divided {d}, porousSphere {p}"
    );
    assert!(tmp
        .path()
        .join("staticPackingSmall.run/porosity.png")
        .is_file());
}
