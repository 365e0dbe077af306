//! Fixed bed against Ergun's equation (tutorials/ergun, reduced): the tutorial's column
//! (2 x 2 x 16 cells of 6 mm, periodic in x and y) with 1080 grains of 2 mm on a simple cubic
//! lattice of spacing d from z = 12 to 72 mm (10 cell layers), held in place (no integration
//! fix), water pushed up at U_s = 5 mm/s (Re_p = 10), GidaspowDrag, 20 steps of 5 ms.
//!
//! The lattice is aligned with the cells (27 grains in each bed cell, none across a face),
//! so eps_f is 1 - pi/6 = 0.476401 in every bed cell: the divided mapping must give it to
//! 1e-9, and the pressure drop between the taps at 33 and 51 mm (three layers from either
//! edge of the bed) must be Ergun's at that eps_f with no spread of eps_f to blur it.
//! Tolerance 3 %: the sharp edges of the bed start an odd-even oscillation of the cell
//! velocity and of the pressure gradient that decays into the bed (docs/coupling.md: the
//! gradient of the layer pairs from an edge is 1.38, 0.88, 1.035, 0.99, 1.006 x Ergun's), so
//! taps three layers in see about 1 % of it; dropping Ergun's inertial term is -18 % at this
//! Re, the viscous term -82 %, eps_f = 1 in the drag law (ignoring the packing) gives a
//! different branch (Wen & Yu) at -90 %. The write times 0.05 s and 0.1 s agree to 0.5 %.
//!
//! `overlap_model_cuts_grains_at_the_faces`: the same with the lattice moved up by half a
//! spacing, so that every third grain layer sits across a horizontal cell face, and
//! `voidFractionModel overlap`: the halves of the cut grains must add up to 27 grains' volume
//! in every bed cell between the taps (eps_f 1 - pi/6 to 1e-9), and the pressure drop must be
//! Ergun's within the same 3 %. (Any model that is a partition of unity passes the eps_f part
//! on this periodic lattice, divided too; the overlap weights themselves are checked by hand
//! in the unit tests of crates/models/src/void_fraction/overlap.rs.) Measured at 0.1 s: -0.015 %
//! from Ergun (the aligned lattice with divided: -0.000 %).

mod common;

use cfdem_vof::coupling::forces::{new_model, ForceProps};
use cfdem_vof::post::ergun::{bed_sample, ergun_gradient, BedLaws, Column, Liquid};
use common::*;

const LATTICE: &str = "\
atom_style      granular
atom_modify     map array sort 0 0.0
boundary        p p f
newton          off
communicate     single vel yes
units           si
region          domain block 0 0.012 0 0.012 0 0.096 units box
create_box      1 domain
neighbor        0.0004 bin
neigh_modify    delay 0
lattice         sc 0.002 origin 0.5 0.5 ORIGIN_Z
region          bed block 0 0.012 0 0.012 BED_LO BED_HI units box
create_atoms    1 region bed
set             group all diameter 0.002 density 2500
timestep        5e-3
fix             cfd all couple/cfd couple_every 1 mpi
fix             cfd2 all couple/cfd/force
thermo_style    custom step atoms
thermo          1000
";

#[test]
fn fixed_lattice_bed_gives_ergun_pressure_drop() {
    fixed_bed("divided", "0.5", "0.012", "0.072");
}

#[test]
fn overlap_model_cuts_grains_at_the_faces() {
    fixed_bed("overlap", "0.0", "0.0125", "0.0725");
}

/// The fixed lattice bed with `model`, the lattice's z origin (in spacings) and the bed
/// region's z range (m).
fn fixed_bed(model: &str, origin_z: &str, bed_lo: &str, bed_hi: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("CFD");
    // The case files only (the tutorial folder may hold the results of a run).
    for sub in ["0", "constant", "system"] {
        copy_dir(
            &repo(&format!("tutorials/ergun/CFD/{sub}")),
            &case.join(sub),
        );
    }
    std::fs::create_dir_all(tmp.path().join("DEM")).unwrap();
    let script = LATTICE
        .replace("ORIGIN_Z", origin_z)
        .replace("BED_LO", bed_lo)
        .replace("BED_HI", bed_hi);
    std::fs::write(tmp.path().join("DEM/in.lattice"), &script).unwrap();
    let cp = case.join("constant/couplingProperties");
    let text = std::fs::read_to_string(&cp).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("liggghtsInitScript"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&cp, text).unwrap();
    set_entry(&cp, "liggghtsScript", "\"../DEM/in.lattice\"");
    set_entry(&cp, "voidFractionModel", model);
    let u = case.join("0/U");
    let text = std::fs::read_to_string(&u).unwrap();
    let (head, rest) = text.split_once("uniformValue    table").unwrap();
    let (_, tail) = rest.split_once("        );").unwrap();
    std::fs::write(
        &u,
        format!("{head}uniformValue    constant (0 0 0.005);{tail}"),
    )
    .unwrap();
    set_entry(&case.join("system/controlDict"), "endTime", "0.1");
    run_ok(&case, "blockMesh", &[]);
    run_ok(&case, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&case);

    let col = Column::open(&case).unwrap();
    let taps = col.taps(0.033, 0.051, "taps").unwrap();
    let props = ForceProps::default();
    let law = new_model("GidaspowDrag", &props).unwrap();
    let di_felice = new_model("DiFeliceDrag", &props).unwrap();
    let laws = BedLaws {
        liquid: Liquid {
            rho: 1000.0,
            mu: 1e-3,
        },
        d: 0.002,
        law: law.as_ref(),
        di_felice: di_felice.as_ref(),
    };
    let times = col.times().unwrap();
    assert_eq!(times.len(), 2, "write times 0.05 and 0.1");
    let samples: Vec<_> = times
        .iter()
        .map(|t| bed_sample(&col.profile(t).unwrap(), &col.layers, taps, &laws))
        .collect();
    let eps = 1.0 - std::f64::consts::PI / 6.0;
    for s in &samples {
        println!(
            "t {} U_s {:.6e} Re {:.4} eps {:.9} dp {:.6e} Ergun {:.6e} ({:+.3} %)",
            s.t,
            s.us,
            s.re,
            s.eps,
            s.dp,
            s.ergun,
            100.0 * (s.dp / s.ergun - 1.0)
        );
        assert!((s.eps - eps).abs() < 1e-9, "eps_f {} != 1 - pi/6", s.eps);
        // The outlet layer's U_s, 4 layers above the bed: the edge oscillation of the cell
        // velocity is below 1 % there.
        assert!((s.re - 10.0).abs() < 0.1, "Re {}", s.re);
    }
    // Ergun at the inflow's U_s (the outlet layer's velocity is 0.7 % off it by 0.1 s).
    let len = col.layers.h[taps.1] - col.layers.h[taps.0];
    let last = samples[1];
    let ergun = ergun_gradient(last.eps, 0.005, 0.002, laws.liquid) * len;
    println!(
        "Ergun at U_s = 0.005 m/s: {ergun:.6e} Pa ({:+.3} %)",
        100.0 * (last.dp / ergun - 1.0)
    );
    assert!(
        (last.dp / ergun - 1.0).abs() <= 0.03,
        "dp {} vs Ergun {ergun}",
        last.dp
    );
    assert!(
        (samples[0].dp / last.dp - 1.0).abs() <= 0.005,
        "not steady: {} then {}",
        samples[0].dp,
        last.dp
    );
}
