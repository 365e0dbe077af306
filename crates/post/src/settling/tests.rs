use super::*;
use crate::plot;
use cfdem_models::forces::settling::{settling_history, terminal_velocity, SettlingCase};
use cfdem_models::forces::DiFeliceDrag;
use cfdem_models::forces::ForceProps;
use std::path::Path;

fn phase(name: &str, rho: f64, mu: f64) -> Phase {
    Phase {
        name: name.into(),
        rho,
        nu: mu / rho,
    }
}

fn settings(d: f64, rho_p: f64, liquid: Phase) -> Settings {
    Settings {
        d,
        rho_p,
        g: 9.81,
        liquid,
        gas: None,
        surface: None,
        floor: 0.0,
        floor_clearance: 1.5 * d,
        window_tol: 0.01,
        min_window: 10,
        release_time: 0.0,
        release_height: None,
        drag: "DiFeliceDrag".into(),
        force_props: ForceProps::default(),
    }
}

/// A track file from (t, speed) with positions integrated from z0, eps and Uf = 0.
fn track_text(points: &[(f64, f64)], z0: f64, eps: f64) -> String {
    let mut s = String::from("# time id x y z vx vy vz Fx Fy Fz eps Ufx Ufy Ufz\n");
    let mut z = z0;
    let mut prev: Option<(f64, f64)> = None;
    for &(t, v) in points {
        if let Some((tp, vp)) = prev {
            z -= 0.5 * (v + vp) * (t - tp);
        }
        prev = Some((t, v));
        s.push_str(&format!(
            "{t} 1 0.1 0.1 {z:.12e} 0 0 {:.12e} 0 0 1e-3 {eps} 0 0 0\n",
            -v
        ));
    }
    s
}

#[test]
fn dem_script_reader() {
    let p = parse_dem_script(
        "create_atoms    1 single 0.1 0.1 0.54 units box\n\
         # set atom 1 diameter 9\n\
         set             atom 1 diameter 0.01 density 2500\n",
    );
    assert_eq!(p.diameter, Some(0.01));
    assert_eq!(p.density, Some(2500.0));
    assert_eq!(p.position, Some([0.1, 0.1, 0.54]));
    let p = parse_dem_script("set atom 1 diameter ${d} density 2500");
    assert_eq!((p.diameter, p.density), (None, Some(2500.0)));
}

#[test]
fn track_reader_by_header_names() {
    let text = "# particles\n# id time vz z y x vy vx eps\n\
                1 0.002 -0.2 0.5 0 0 0 0 0.99\n\
                2 0.001 -0.1 0.6 0 0 0 0 0.99\n\
                1 0.001 -0.1 0.6 0 0 0 0 0.98\n";
    let e = parse_track(text, Path::new("t"), None).unwrap_err();
    assert!(e.to_string().contains("--id"), "{e}");
    let t = parse_track(text, Path::new("t"), Some(1)).unwrap();
    assert_eq!(t.ids, [1, 2]);
    assert_eq!(t.samples.len(), 2);
    assert_eq!(t.samples[0].t, 0.001);
    assert_eq!(t.samples[0].v[2], -0.1);
    assert_eq!(t.samples[1].x[2], 0.5);
    assert_eq!(t.samples[0].eps, Some(0.98));
    assert_eq!(t.samples[0].uf, None);
    let e = parse_track("1 2 3\n", Path::new("t"), None).unwrap_err();
    assert!(e.to_string().contains("header"), "{e}");
    let e = parse_track("# time id z vz\n0 1 0 0\n", Path::new("t"), None).unwrap_err();
    assert!(e.to_string().contains("`x`"), "{e}");
}

/// A synthetic track made from the reference history itself must give back the
/// reference terminal velocity, at the eps of the track.
#[test]
fn synthetic_track_gives_the_reference_terminal_velocity() {
    for (liquid, d, rho_p, t_end) in [
        (phase("water", 1260.0, 1.5), 0.01, 2500.0, 3.0),
        (phase("water", 998.2, 9.98e-4), 0.0005, 1500.0, 1.0),
    ] {
        let eps = 0.992;
        let st = settings(d, rho_p, liquid.clone());
        let case = SettlingCase {
            rho_p,
            rho_f: liquid.rho,
            mu_f: liquid.mu(),
            d,
            g: 9.81,
            eps,
        };
        let drag = DiFeliceDrag::default();
        let v_t = terminal_velocity(&drag, &case);
        // Sampled like a CFD run: every 1e-3 s.
        let h = settling_history(&drag, &case, 0.0, t_end, 1e-4);
        let pts: Vec<(f64, f64)> = h.iter().step_by(10).copied().collect();
        let text = track_text(&pts, 0.5, eps);
        let track = parse_track(&text, Path::new("synthetic"), None).unwrap();
        let a = analyse(&track, &st).unwrap();
        assert!((a.eps_mean - eps).abs() < 1e-12);
        assert!((a.v_ref - v_t).abs() < 1e-12 * v_t);
        let rel = (a.v_measured - a.v_ref) / a.v_ref;
        println!(
            "d = {d}: v = {} vs {} ({rel:.2e}), window {:?}, SN {}",
            a.v_measured, a.v_ref, a.window, a.v_sn
        );
        assert!(rel.abs() < 2e-3, "rel {rel}");
        assert!(a.from_below && a.landing.is_none() && a.entry.is_none());
        // The weight m g of the total force column is 1e-3 N here.
        assert!(a.force_over_weight.is_some());
        assert_eq!(a.uf_z_mean, Some(0.0));
        // The reference history is the one the track was made from.
        for &(t, v) in pts.iter().skip(1) {
            let r = interpolate(&a.history, t).unwrap();
            assert!((r - v).abs() < 1e-5 * v_t, "t = {t}: {r} vs {v}");
        }
        // SN is faster than Di Felice at eps < 1.
        assert!(a.v_sn > a.v_ref);
    }
}

/// Air then water then the floor: the window is in the water, the entry is found,
/// and the landing is measured.
#[test]
fn synthetic_drop_through_a_surface() {
    let water = phase("water", 998.2, 9.98e-4);
    let air = phase("air", 1.2, 1.78e-5);
    let (d, rho_p) = (0.001, 3000.0);
    let mut st = settings(d, rho_p, water.clone());
    st.gas = Some(air.clone());
    st.surface = Some(0.08);
    st.release_height = Some(0.125);
    let drag = DiFeliceDrag::default();
    let mk = |p: &Phase| SettlingCase {
        rho_p,
        rho_f: p.rho,
        mu_f: p.mu(),
        d,
        g: 9.81,
        eps: 1.0,
    };
    let dt = 1e-4;
    // In air: from rest to the surface.
    let air_h = settling_history(&drag, &mk(&air), 0.0, 0.2, dt);
    let mut pts = Vec::new();
    let mut z = 0.125;
    let mut k = 0;
    while z > 0.08 {
        pts.push((air_h[k].0, air_h[k].1, z));
        z -= 0.5 * (air_h[k].1 + air_h[k + 1].1) * dt;
        k += 1;
    }
    let (t_e, v_e) = air_h[k];
    // In water: from the entry speed to the floor, then at rest on it.
    let water_h = settling_history(&drag, &mk(&water), v_e, 1.0, dt);
    let mut j = 0;
    while z > 0.0005 {
        pts.push((t_e + water_h[j].0, water_h[j].1, z));
        z -= 0.5 * (water_h[j].1 + water_h[j + 1].1) * dt;
        j += 1;
    }
    let t_land = t_e + water_h[j].0;
    for i in 0..200 {
        pts.push((t_land + i as f64 * dt, 0.0, 0.0005));
    }
    let mut text = String::from("# time id x y z vx vy vz eps\n");
    for (t, v, z) in &pts {
        text.push_str(&format!("{t:.12e} 7 0 0 {z:.12e} 0 0 {:.12e} 1\n", -v));
    }
    let track = parse_track(&text, Path::new("drop"), None).unwrap();
    assert_eq!(track.id, 7);
    let a = analyse(&track, &st).unwrap();
    let e = a.entry.as_ref().unwrap();
    let v_t = terminal_velocity(&drag, &mk(&water));
    println!(
        "entry t = {} v = {} (ref {:?}), v = {} vs {v_t}, window {:?}, landing {:?}",
        e.t, e.speed, e.reference, a.v_measured, a.window, a.landing
    );
    assert!(!a.from_below);
    assert!((e.t - t_e).abs() < 2.0 * dt);
    let (rt, rv) = e.reference.unwrap();
    assert!((rt - t_e).abs() < 2.0 * dt && (rv - v_e).abs() < 1e-2 * v_e);
    assert!(((a.v_measured - v_t) / v_t).abs() < 2e-3);
    assert!(a.window.t0 > e.t);
    let l = a.landing.unwrap();
    assert!(l.z_end == 0.0005 && l.speed_end == 0.0 && l.min_abs_vz == 0.0);
    assert_eq!(l.rebounds, 0);
    assert!((l.impact_speed - v_t).abs() < 1e-2 * v_t);
    assert!(a.window.t1 < l.t);
    // A plot and a CSV can be written.
    let dir = tempfile::tempdir().unwrap();
    write_csv(&dir.path().join("s.csv"), &track, &a).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).unwrap();
    assert_eq!(csv.lines().count(), pts.len() + 2);
    // The set-up installs the plot's font (fonts-dejavu-core): no font is a failure.
    plot::load_font(None).unwrap();
    let png = dir.path().join("s.png");
    let p = SettlingPlot {
        title: "test".into(),
        label: "synthetic",
        tol: 0.05,
        surface: st.surface,
        floor: 0.0,
        floor_clearance: st.floor_clearance,
    };
    plot_settling(&png, &a, &p).unwrap();
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn too_short_a_window_is_an_error() {
    let st = settings(0.01, 2500.0, phase("water", 1260.0, 1.5));
    let pts: Vec<(f64, f64)> = (0..5).map(|i| (i as f64 * 1e-3, 0.0)).collect();
    let track = parse_track(&track_text(&pts, 0.5, 1.0), Path::new("s"), None).unwrap();
    let e = analyse(&track, &st).unwrap_err();
    assert!(e.to_string().contains("run the case longer"), "{e}");
}
