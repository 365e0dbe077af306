//! Helpers shared by the integration tests (each test file is its own
//! process; every test opens its own LIGGGHTS instance).

#![allow(dead_code)]

use std::path::PathBuf;

use liggghts_bridge::Liggghts;

/// Gravitational acceleration used by the test scripts (m/s^2).
pub const G: f64 = 9.81;
/// DEM time step of the test scripts (s).
pub const DT: f64 = 1e-5;
/// Particle diameter (m) and density (kg/m^3) of the test scripts.
pub const DIAMETER: f64 = 0.01;
pub const DENSITY: f64 = 2500.0;

/// An instance whose screen output goes to `screen.txt` in a temporary
/// directory (kept alive by the returned guard) and that writes no log file.
pub struct Sim {
    pub lmp: Liggghts,
    pub dir: tempfile::TempDir,
}

impl Sim {
    pub fn open() -> Sim {
        let dir = tempfile::tempdir().expect("temp dir");
        let screen = dir.path().join("screen.txt");
        let screen = screen.to_str().expect("UTF-8 temp path").to_owned();
        let lmp = Liggghts::open(&["-screen", &screen, "-log", "none"])
            .unwrap_or_else(|e| panic!("cannot open LIGGGHTS: {e}"));
        Sim { lmp, dir }
    }

    pub fn screen_path(&self) -> PathBuf {
        self.dir.path().join("screen.txt")
    }

    /// The last lines LIGGGHTS printed, for assertion messages.
    pub fn screen_tail(&self) -> String {
        let text = std::fs::read(self.screen_path())
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        let from = lines.len().saturating_sub(15);
        format!(
            "LIGGGHTS screen output (tail):\n{}",
            lines[from..].join("\n")
        )
    }

    /// Writes `text` to `name` in the temporary directory.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.dir.path().join(name);
        std::fs::write(&path, text).expect("write input file");
        path
    }
}

/// Corners of the simulation box of [`box_script`].
pub const BOX_LO: [f64; 3] = [-0.1, -0.1, -0.1];
pub const BOX_HI: [f64; 3] = [0.1, 0.1, 0.6];

/// Box, granular settings, material properties and contact model: no
/// particles yet. The box is [`BOX_LO`, `BOX_HI`] with non-periodic fixed
/// boundaries (small: LIGGGHTS' neighbour bins scale with its volume).
pub fn box_script() -> String {
    format!(
        "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.1 0.1 -0.1 0.1 -0.1 0.6 units box
create_box 1 domain
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.95
fix m4 all property/global coefficientFriction peratomtypepair 1 0.05
pair_style gran model hertz tangential history
pair_coeff * *
timestep {DT}
"
    )
}

/// `create_atoms` lines for `n <= 9` particles on a line at height `z0`,
/// apart (no contacts), plus their size and density.
pub fn particles_script(n: usize, z0: f64) -> String {
    let mut s = String::new();
    for i in 0..n {
        assert!(n <= 9, "at most 9 particles fit");
        let x = -0.08 + 0.02 * i as f64;
        s.push_str(&format!("create_atoms 1 single {x} 0 {z0} units box\n"));
    }
    s.push_str(&format!(
        "set group all diameter {DIAMETER} density {DENSITY}\n"
    ));
    s
}

/// Gravity along -z and velocity-Verlet integration of the spheres.
pub fn motion_script() -> String {
    format!(
        "fix gravi all gravity {G} vector 0.0 0.0 -1.0
fix integr all nve/sphere
"
    )
}

/// The CFD coupling fixes that create the per-atom `dragforce`.
pub const COUPLING: &str = "fix cfd all couple/cfd couple_every 1 mpi
fix cfd2 all couple/cfd/force
";

/// Mass of one test particle.
pub fn particle_mass() -> f64 {
    DENSITY * std::f64::consts::PI / 6.0 * DIAMETER.powi(3)
}

/// Relative difference |a - b| / |b| (b != 0).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
