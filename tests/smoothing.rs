//! smoothingModel constDiffSmoothing: the integrals of the smoothed fields (solid volume,
//! Ksl, Ksl*Us, explicit force) are kept to 1e-12 relative, on a hand-made graded mesh with
//! a cyclic link and in a coupled run (tests/cases/settlingSmall); bad settings of
//! smoothingModel, constDiffSmoothingProps and useDDTvoidfraction give one clear error.

mod common;

use cfdem_vof::coupling::smoothing::{
    new_model, smoothen_exchange, smoothen_void_fraction, ConstDiffSmoothingProps, DiffusionMesh,
};
use cfdem_vof::foam::CouplingFields;
use common::*;

/// A 7 x 6 x 5 box graded along x (cell widths growing by 1.3), periodic in y: cell volumes
/// and the faces with |S_f| / |d_f|.
fn graded_box() -> DiffusionMesh {
    let n = [7, 6, 5];
    let dx: Vec<f64> = (0..n[0]).map(|i| 1e-3 * 1.3f64.powi(i as i32)).collect();
    let (dy, dz) = (2e-3, 1.5e-3);
    let id = |i: usize, j: usize, k: usize| i + n[0] * (j + n[1] * k);
    let mut volumes = vec![0.0; n[0] * n[1] * n[2]];
    let mut faces = Vec::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                volumes[id(i, j, k)] = dx[i] * dy * dz;
                if i + 1 < n[0] {
                    faces.push((
                        id(i, j, k),
                        id(i + 1, j, k),
                        dy * dz / (0.5 * (dx[i] + dx[i + 1])),
                    ));
                }
                // y: periodic (the last row links to the first)
                faces.push((id(i, j, k), id(i, (j + 1) % n[1], k), dx[i] * dz / dy));
                if k + 1 < n[2] {
                    faces.push((id(i, j, k), id(i, j, k + 1), dx[i] * dy / dz));
                }
            }
        }
    }
    DiffusionMesh {
        volumes,
        faces,
        processor: None,
    }
}

/// A reproducible pseudo-random sequence in [0, 1).
fn rng(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn rel(after: f64, before: f64, scale: f64) -> f64 {
    (after - before).abs() / scale
}

#[test]
fn smoothing_keeps_the_integrals() {
    let mesh = graded_box();
    let n = mesh.n_cells();
    let props = ConstDiffSmoothingProps {
        lower_limit: 0.1,
        upper_limit: 1e10,
        smoothing_length: 4e-3,
    };
    let mut model = new_model("constDiffSmoothing", &props).unwrap();
    let mut r = rng(7);
    // a packed patch (eps 0.4) in a dilute region, as a bed edge
    let mut eps: Vec<f64> = (0..n)
        .map(|c| {
            if c % 7 < 3 && c > n / 2 {
                0.4
            } else {
                1.0 - 0.2 * r()
            }
        })
        .collect();
    let mut ksl: Vec<f64> = (0..n)
        .map(|c| if c % 5 == 0 { 1e4 * r() } else { 0.0 })
        .collect();
    let mut us: Vec<[f64; 3]> = (0..n).map(|_| [r() - 0.5, r() - 0.5, -r()]).collect();
    let mut f: Vec<[f64; 3]> = (0..n)
        .map(|_| [r() - 0.5, 10.0 * (r() - 0.5), -5.0 * r()])
        .collect();
    let integral = |x: &[f64]| mesh.integral(x);
    let abs_integral =
        |x: &[f64]| -> f64 { mesh.volumes.iter().zip(x).map(|(v, x)| v * x.abs()).sum() };

    let solid = |e: &[f64]| -> Vec<f64> { e.iter().map(|e| 1.0 - e).collect() };
    let solid0 = integral(&solid(&eps));
    let (min0, max0) = eps
        .iter()
        .fold((1.0f64, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    let mut work = Vec::new();
    let report = smoothen_void_fraction(model.as_mut(), &mesh, &mut eps, &mut work);
    let err = rel(integral(&solid(&eps)), solid0, solid0);
    println!(
        "solid volume: relative change {err:.3e}, {} CG iterations",
        report.iterations
    );
    assert!(err <= 1e-12 && report.integral_error <= 1e-12);
    assert_eq!(
        report.clipped, 0,
        "eps in [0.4, 1] is inside [lowerLimit, upperLimit]"
    );
    // maximum principle: the smoothed field stays within the original bounds, and spreads
    let (min1, max1) = eps
        .iter()
        .fold((1.0f64, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    assert!(min1 >= min0 - 1e-12 && max1 <= max0 + 1e-12);
    assert!(
        min1 > min0 + 0.05,
        "the packed patch is smoothed: min {min0} -> {min1}"
    );

    let mom = |k: &[f64], u: &[[f64; 3]], d: usize| -> Vec<f64> {
        k.iter().zip(u).map(|(k, u)| k * u[d]).collect()
    };
    let comp = |f: &[[f64; 3]], d: usize| -> Vec<f64> { f.iter().map(|f| f[d]).collect() };
    let before: Vec<(f64, f64)> = std::iter::once((integral(&ksl), abs_integral(&ksl)))
        .chain((0..3).map(|d| {
            (
                integral(&mom(&ksl, &us, d)),
                abs_integral(&mom(&ksl, &us, d)),
            )
        }))
        .chain((0..3).map(|d| (integral(&comp(&f, d)), abs_integral(&comp(&f, d)))))
        .collect();
    let ksl_max0 = ksl.iter().cloned().fold(0.0, f64::max);
    let report = smoothen_exchange(
        model.as_mut(),
        &mesh,
        CouplingFields {
            ksl: &mut ksl,
            us: &mut us,
            f_explicit: &mut f,
        },
        &mut work,
    );
    let after: Vec<f64> = std::iter::once(integral(&ksl))
        .chain((0..3).map(|d| integral(&mom(&ksl, &us, d))))
        .chain((0..3).map(|d| integral(&comp(&f, d))))
        .collect();
    for (name, ((b, scale), a)) in [
        "Ksl", "Ksl Us x", "Ksl Us y", "Ksl Us z", "f x", "f y", "f z",
    ]
    .iter()
    .zip(before.iter().zip(&after))
    {
        let e = rel(*a, *b, *scale);
        println!("{name}: relative change {e:.3e}");
        assert!(e <= 1e-12, "{name}: {e:e}");
    }
    assert!(report.integral_error <= 1e-12);
    assert!(
        ksl.iter().cloned().fold(0.0, f64::max) < 0.9 * ksl_max0,
        "Ksl is spread"
    );
}

#[test]
fn coupled_run_keeps_the_integrals() {
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(
        tmp.path(),
        &[
            (
                "CFD/constant/couplingProperties",
                "momCoupleModel      implicit;",
                "momCoupleModel      implicit;\nsmoothingModel constDiffSmoothing;\nconstDiffSmoothingProps { smoothingLength 0.004; }",
            ),
            ("CFD/system/controlDict", "endTime         0.05;", "endTime         0.01;"),
        ],
    );
    let out = run_in(&cfd, &solver(), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = String::from_utf8_lossy(&out.stdout);
    let errors: Vec<f64> = log
        .lines()
        .filter(|l| l.starts_with("smoothing "))
        .filter_map(|l| {
            let (_, rest) = l.split_once("kept to ")?;
            rest.split_whitespace().next()?.parse().ok()
        })
        .collect();
    let worst = errors.iter().cloned().fold(0.0, f64::max);
    println!(
        "{} smoothing reports, worst integral change {worst:.3e}",
        errors.len()
    );
    // one eps_f and one exchange report per step (50 steps) and the initial eps_f
    assert!(
        errors.len() >= 100,
        "smoothing reports in the log: {}",
        errors.len()
    );
    assert!(worst <= 1e-12);
}

const PROPS: &str = "CFD/constant/couplingProperties";

fn bad_smoothing(lines: &'static str, expect: &[&str]) {
    check_bad_coupled(
        |d| {
            let p = d.join(PROPS);
            let text = std::fs::read_to_string(&p).unwrap();
            std::fs::write(&p, format!("{text}\n{lines}\n")).unwrap();
        },
        expect,
    );
}

#[test]
fn unknown_smoothing_model() {
    bad_smoothing(
        "smoothingModel gaussSmoothing;",
        &[
            "couplingProperties",
            "smoothingModel",
            "gaussSmoothing",
            "constDiffSmoothing",
        ],
    );
}

#[test]
fn unknown_smoothing_key() {
    bad_smoothing(
        "smoothingModel constDiffSmoothing;\nconstDiffSmoothingProps { smoothingLength 0.004; length 0.1; }",
        &["couplingProperties", "constDiffSmoothingProps/length", "smoothingLength"],
    );
}

#[test]
fn negative_or_zero_smoothing_length() {
    for l in ["-0.004", "0"] {
        let lines: &'static str = Box::leak(
            format!("smoothingModel constDiffSmoothing;\nconstDiffSmoothingProps {{ smoothingLength {l}; }}")
                .into_boxed_str(),
        );
        bad_smoothing(
            lines,
            &[
                "couplingProperties",
                "constDiffSmoothingProps/smoothingLength",
                "positive",
            ],
        );
    }
}

#[test]
fn missing_smoothing_length() {
    bad_smoothing(
        "smoothingModel constDiffSmoothing;",
        &["couplingProperties", "smoothingLength", "0.006"],
    );
}

#[test]
fn lower_limit_not_below_upper_limit() {
    bad_smoothing(
        "smoothingModel constDiffSmoothing;\nconstDiffSmoothingProps { smoothingLength 0.004; lowerLimit 1; upperLimit 0.5; }",
        &["couplingProperties", "constDiffSmoothingProps/lowerLimit", "upperLimit"],
    );
}

#[test]
fn bad_use_ddt_voidfraction() {
    bad_smoothing(
        "useDDTvoidfraction maybe;",
        &["couplingProperties", "useDDTvoidfraction", "maybe", "off"],
    );
}
