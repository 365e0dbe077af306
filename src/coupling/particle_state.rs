//! What the coupling keeps between steps per particle, written at every write time as
//! `<time>/uniform/couplingParticles` beside LIGGGHTS' own restart file, and read back on a
//! restart: the fluid force the coupling set for the next DEM steps (`dragforce`, and for
//! `couple/cfd/force/implicit` the drag coefficient and the fluid velocity) and, with
//! virtualMassForce, the slip of the last coupling step. Numbers are written in Rust's
//! shortest round-trip form, so they are read back bit for bit.

use std::collections::HashMap;
use std::path::Path;

use super::forces::ParticleForce;
use crate::error::{Error, Result};

/// The file name under `<time>/uniform/`.
pub const FILE: &str = "couplingParticles";

const HEADER: &str = "# id dragx dragy dragz k otherx othery otherz ufx ufy ufz slipx slipy slipz";

/// The saved state of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saved {
    /// The fluid force set on the particle for the next DEM steps.
    pub force: ParticleForce,
    /// The fluid velocity at the particle (implicit drag: `uf`).
    pub uf: [f64; 3],
    /// The slip u_f - u_p of the last coupling step (virtualMassForce), if kept.
    pub slip: Option<[f64; 3]>,
}

/// The file's text for the particles `ids` (one row each, in this order).
pub fn text(time: &str, ids: &[i32], saved: impl Iterator<Item = Saved>) -> String {
    let mut s =
        format!("# cfdemSolverVOF: the coupling state of each particle at time {time}\n{HEADER}\n");
    for (id, p) in ids.iter().zip(saved) {
        let f = p.force;
        let slip = p.slip.unwrap_or([f64::NAN; 3]);
        let values = f
            .drag
            .iter()
            .chain([f.k].iter())
            .chain(f.other.iter())
            .chain(p.uf.iter())
            .chain(slip.iter())
            .map(|v| format!("{v:e}"))
            .collect::<Vec<_>>()
            .join(" ");
        s += &format!("{id} {values}\n");
    }
    s
}

/// Parse the file's text (`file` names it in errors).
pub fn parse(file: &str, text: &str) -> Result<HashMap<i32, Saved>> {
    let mut out = HashMap::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |problem: String| {
            Error::input(
                file,
                &format!("line {}", i + 1),
                problem,
                "restart from a time written completely by cfdemSolverVOF (or delete the time directory)",
            )
        };
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() != 14 {
            return Err(bad(format!("expected 14 numbers, found {}", words.len())));
        }
        let id: i32 = words[0]
            .parse()
            .map_err(|_| bad(format!("expected a particle id, found `{}`", words[0])))?;
        let mut v = [0.0; 13];
        for (x, w) in v.iter_mut().zip(&words[1..]) {
            *x = w
                .parse()
                .map_err(|_| bad(format!("expected a number, found `{w}`")))?;
        }
        let slip = [v[10], v[11], v[12]];
        out.insert(
            id,
            Saved {
                force: ParticleForce {
                    drag: [v[0], v[1], v[2]],
                    k: v[3],
                    other: [v[4], v[5], v[6]],
                },
                uf: [v[7], v[8], v[9]],
                slip: (!slip.iter().any(|s| s.is_nan())).then_some(slip),
            },
        );
    }
    Ok(out)
}

/// Read `<dir>/uniform/couplingParticles`.
pub fn read(dir: &Path) -> Result<HashMap<i32, Saved>> {
    let path = dir.join("uniform").join(FILE);
    let name = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Error::input(
            &name,
            "couplingParticles",
            format!("cannot read the coupling state that goes with the LIGGGHTS restart file: {e}"),
            "restart from a time written completely by cfdemSolverVOF",
        )
    })?;
    parse(&name, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trips_bit_for_bit() {
        let a = Saved {
            force: ParticleForce {
                drag: [0.1 + 0.2, -1e-300, 3.0],
                k: 1.0 / 3.0,
                other: [f64::MIN_POSITIVE, 0.0, -0.0],
            },
            uf: [1e10, 2.5e-7, std::f64::consts::PI],
            slip: Some([1.0, 2.0, 3.0]),
        };
        let b = Saved { slip: None, ..a };
        let t = text("0.1", &[7, 9], [a, b].into_iter());
        let back = parse("f", &t).unwrap();
        assert_eq!(back[&7], a);
        assert_eq!(back[&9], b);
        assert_eq!(back[&7].force.drag[0].to_bits(), (0.1f64 + 0.2).to_bits());
    }

    #[test]
    fn malformed_rows_name_the_file_and_line() {
        let e = parse("0.1/uniform/couplingParticles", "# h\n1 2 3\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("0.1/uniform/couplingParticles") && e.contains("line 2"),
            "{e}"
        );
        let e = parse("f", &format!("1{}\n", " x".repeat(13)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("`x`"), "{e}");
    }
}
