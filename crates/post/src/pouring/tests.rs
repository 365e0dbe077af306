use super::*;
use crate::plot;
use std::path::Path;

const VP: f64 = std::f64::consts::PI / 6.0 * 0.005 * 0.005 * 0.005;

fn settings() -> Settings {
    Settings {
        initial_level: Some(0.4),
        area: 0.01,
        particle_volume: VP,
        pour_end: None,
        final_window: 0.5,
        delay: 0.0,
        nominal: Some(Nominal {
            rate: 3000.0,
            total: 3000.0,
            start: 0.0,
        }),
        settle_band: 2.5e-4,
        solid_volume_theory: false,
    }
}

/// A series of a perfect pouring: 30 grains every 0.01 s for 1 s, the level at the
/// theory plus `wave(t)`, the liquid volume `volume(t)`, run to 2 s.
fn synthetic(wave: impl Fn(f64) -> f64, volume: impl Fn(f64) -> f64) -> String {
    let mut s = String::from("# Time centre corner liquidVolume solidVolume nParticles\n");
    for i in 1..=2000 {
        let t = i as f64 * 1e-3;
        let n = (30 * (((i - 1) / 10) + 1)).min(3000) as f64;
        let z = 0.4 + n * VP / 0.01 + wave(t);
        s.push_str(&format!(
            "{t} {z:.12} nan {:.12e} {:.12e} {n}\n",
            volume(t),
            n * VP
        ));
    }
    s
}

#[test]
fn reader_by_header_names() {
    let text = "# Time a b liquidVolume solidVolume nParticles\n\
                0.001 0.4 0.3 0.004 0 0\n\
                0.002 nan 0.3 0.004 1e-7 1\n\
                0.002 0.41 0.3 0.004 1e-7 1\n";
    let e = parse_series(text, Path::new("s"), None).unwrap_err();
    assert!(e.to_string().contains("--probe"), "{e}");
    let s = parse_series(text, Path::new("s"), Some("a")).unwrap();
    assert_eq!(s.probes, ["a", "b"]);
    assert_eq!(s.samples.len(), 2, "the restarted time counts once");
    assert_eq!(s.samples[1].level, 0.41, "the last line of a time counts");
    assert_eq!(s.samples[1].n, 1.0);
    assert!(s.samples[1].alpha_max.is_nan(), "no alphaMax column");
    let with_alpha = "# Time a liquidVolume solidVolume nParticles alphaMin alphaMax\n\
                      0.001 0.4 0.004 0 0 -1e-9 1.000002\n\
                      0.002 0.4 0.004 0 0 0 1\n";
    let s = parse_series(with_alpha, Path::new("s"), None).unwrap();
    assert_eq!(
        (s.samples[0].alpha_min, s.samples[0].alpha_max),
        (-1e-9, 1.000002)
    );
    let e = parse_series(text, Path::new("s"), Some("c")).unwrap_err();
    assert!(e.to_string().contains("no probe `c`"), "{e}");
    let e = parse_series("0.1 0.2\n", Path::new("s"), None).unwrap_err();
    assert!(e.to_string().contains("header"), "{e}");
    let e = parse_series("# Time a nParticles\n", Path::new("s"), None).unwrap_err();
    assert!(e.to_string().contains("liquidVolume"), "{e}");
    let e = parse_series(
        "# Time a liquidVolume solidVolume nParticles\n0.1 0.2 x 0 0\n",
        Path::new("s"),
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("s:2"), "{e}");
}

#[test]
fn insertion_of_a_liggghts_script() {
    let p = parse_insertion(
        "timestep        2e-5\n\
         fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2600 radius constant 0.0025\n\
         # fix ins all insert/rate/region nparticles 9\n\
         fix ins all insert/rate/region seed 1 distributiontemplate pdd1 nparticles 3000 particlerate 3000 insert_every 500 overlapcheck yes region ins\n",
    );
    assert_eq!(p.timestep, Some(2e-5));
    assert_eq!(p.density, Some(2600.0));
    assert_eq!(p.diameter, Some(0.005));
    assert_eq!(
        (p.total, p.rate, p.every),
        (Some(3000.0), Some(3000.0), Some(500.0))
    );
    assert_eq!(
        parse_insertion("fix ins all insert/rate/region nparticles ${n}\n").total,
        None
    );
}

/// The commands as LIGGGHTS 3.8 reads them: `&` continuations joined (the lines read one by
/// one gave no `nparticles`, `density` or `radius`).
#[test]
fn insertion_over_continued_lines() {
    let p = parse_insertion(
        "fix pts1 all particletemplate/sphere 15485863 atom_type 1 &\n\
         \x20   density constant 2600 radius constant 0.0025\n\
         fix ins all insert/rate/region seed 1 distributiontemplate pdd1 &\n\
         \x20   nparticles 3000 particlerate 3000 &   \n\
         \x20   insert_every 500 overlapcheck yes region ins\n",
    );
    assert_eq!(
        (p.density, p.diameter, p.timestep),
        (Some(2600.0), Some(0.005), None)
    );
    assert_eq!(
        (p.total, p.rate, p.every),
        (Some(3000.0), Some(3000.0), Some(500.0))
    );
}

#[test]
fn perfect_pouring_meets_the_theory() {
    let s = parse_series(
        &synthetic(|_| 0.0, |_| 0.004),
        Path::new("s"),
        Some("centre"),
    )
    .unwrap();
    let a = analyse(&s, &settings()).unwrap();
    assert!(a.worst_during.unwrap().1.abs() < 1e-11);
    assert!((a.pour_end.0 - 0.991).abs() < 1e-9 && a.pour_end.1);
    assert_eq!(a.n_end, (3000.0, 3000.0));
    let (mean, lo, hi) = a.final_stats.unwrap();
    let z_final = 0.4 + 3000.0 * VP / 0.01;
    assert!((a.theory_final - z_final).abs() < 1e-12);
    assert!((z_final - 0.41963).abs() < 1e-5);
    assert!((mean - z_final).abs() < 1e-11 && hi - lo < 1e-11);
    assert_eq!(a.worst_volume.1, 0.0);
    assert!(a.solid_rel.unwrap().abs() < 1e-9);
    let (m, th) = a.rise_rate.unwrap();
    assert!((m - th).abs() < 1e-9 * th && (th - 0.0196).abs() < 1e-3);
    // The nominal line and the staircase differ by less than one insertion of 30 grains.
    let nom = a.nominal.as_ref().unwrap();
    for (n, t) in nom.iter().zip(&a.theory) {
        assert!((n.1 - t.1).abs() <= 30.0 * VP / 0.01 + 1e-12);
    }
    // Within 0.25 mm of the final level from the last-but-one insertion (30 grains: 0.196 mm).
    assert_eq!(a.settled_from, Some(0.981));
}

#[test]
fn waves_and_lag_are_measured() {
    // A lag of 0.5 mm during pouring, then a decaying wave of 2 mm.
    let wave = |t: f64| {
        if t <= 0.991 {
            -5e-4
        } else {
            2e-3 * (-(t - 0.991) / 0.1).exp() * (30.0 * (t - 0.991)).cos()
        }
    };
    let s = parse_series(&synthetic(wave, |_| 0.004), Path::new("s"), Some("centre")).unwrap();
    let a = analyse(&s, &settings()).unwrap();
    let (_, d) = a.worst_during.unwrap();
    assert!((d + 5e-4).abs() < 1e-9, "{d}");
    assert!((a.mean_during.unwrap() + 5e-4).abs() < 1e-9);
    let (_, w) = a.wave_after.unwrap();
    assert!(w > 1.9e-3 && w <= 2e-3, "{w}");
    let t = a.settled_from.unwrap();
    assert!(t > 1.0 && t < 1.5, "{t}");
    // A delay shifts the theory: the worst deviation becomes one insertion step.
    let mut st = settings();
    st.delay = 0.1;
    let a = analyse(&s, &st).unwrap();
    assert!((a.pour_window.1 - 1.091).abs() < 1e-9);
    assert!(a.worst_during.unwrap().1 > 0.0);
}

#[test]
fn volume_and_plot() {
    // The volume drifts by 2e-6 relative over the pouring, then stays.
    let text = synthetic(|_| 0.0, |t| 0.004 * (1.0 + 2e-6 * t.min(1.0)));
    let s = parse_series(&text, Path::new("s"), Some("centre")).unwrap();
    let a = analyse(&s, &settings()).unwrap();
    let (t, w) = a.worst_volume;
    assert!(
        (w - 2e-6 * (1.0 - 1e-3) / (1.0 + 2e-9)).abs() < 1e-12,
        "{w}"
    );
    assert!(t >= 1.0, "{t}");
    let dir = tempfile::tempdir().unwrap();
    write_csv(&dir.path().join("p.csv"), &s, &a).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2002);
    // The set-up installs the plot's font (fonts-dejavu-core): no font is a failure.
    plot::load_font(None).unwrap();
    let png = dir.path().join("p.png");
    let p = PouringPlot {
        title: "test".into(),
        label: "synthetic",
        tol_during: Some(1e-3),
        final_check: Some((1e-3, 0.41963)),
        tol_volume: 1e-6,
        nominal_label: Some("nominal".into()),
    };
    plot_pouring(&png, &a, &p).unwrap();
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

fn sample(t: f64, alpha_min: f64, alpha_max: f64) -> Sample {
    Sample {
        t,
        level: 0.1,
        liquid: 1.0,
        solid: 0.0,
        n: 0.0,
        alpha_min,
        alpha_max,
    }
}

#[test]
fn alpha_bound_check_takes_the_worst_excursion_and_fails_without_data() {
    let c = alpha_bound_check(
        &[sample(0.1, -2e-7, 1.0), sample(0.2, 0.0, 1.0 + 5e-7)],
        1e-6,
    );
    assert!((c.measured - 5e-7).abs() < 1e-15 && c.passed(), "{c:?}");
    let c = alpha_bound_check(
        &[sample(0.1, 0.0, 1.0), sample(0.2, f64::NAN, f64::NAN)],
        1e-6,
    );
    assert!(!c.passed() && c.note.is_some(), "{c:?}");
}
