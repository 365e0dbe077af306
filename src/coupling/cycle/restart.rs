//! The coupled state of a write time: LIGGGHTS' restart file and the forces of the
//! coupling, written at each write time and read back at a restart (docs/reliability.md).

use std::path::Path;

use super::sub_steps::HELD_FILE;
use super::Coupling;
use crate::coupling::dem::RESTART_FILE;
use crate::coupling::forces::FluidAtParticle;
use crate::error::{Error, Result};

/// What a restart cannot take over from the run that wrote the time (printed at a restart;
/// docs/reliability.md).
pub(super) const RESTART_LOSSES: &str =
    "LIGGGHTS restart: not restored: the random generator of the insertion \
region (LIGGGHTS re-seeds it: grains inserted after the restart are placed elsewhere than in \
the uninterrupted run; their number and times are kept), the fluidVelocityModel's history of \
each particle (rebuilt from zero), and the counts of the log (lost, dropped, limited particles)";

pub(super) fn to_err(file: &Path, e: std::io::Error) -> Error {
    Error::Usage(format!("cannot write {}: {e}", file.display()))
}

impl Coupling {
    /// The forces of the restart time on the restored particles (set for the next DEM
    /// steps, as the run that wrote the time had set them) and their slip history.
    pub(super) fn restore_particle_state(&mut self, dir: &Path) -> Result<()> {
        let saved = crate::coupling::particle_state::read(dir)?;
        self.forces.clear();
        self.particle_fluid.clear();
        for id in &self.particles.id {
            let s = saved.get(id).ok_or_else(|| {
                Error::input(
                    &dir.join("uniform")
                        .join(crate::coupling::particle_state::FILE)
                        .display()
                        .to_string(),
                    "id",
                    format!("particle {id} of {RESTART_FILE} has no coupling state"),
                    "restart from a time written completely by cfdemSolverVOF",
                )
            })?;
            self.forces.push(s.force);
            self.particle_fluid.push(FluidAtParticle {
                u: s.uf,
                eps: 1.0,
                ..FluidAtParticle::default()
            });
            if let Some(slip) = s.slip {
                self.slip_history.insert(*id, slip);
            }
        }
        println!(
            "LIGGGHTS restart: {} particles, their fluid forces of the restart time set for the next DEM steps",
            self.particles.id.len()
        );
        self.dem.set_forces(&self.forces, &self.particle_fluid)
    }

    /// With CFD sub-steps: the exchange fields of the coupling at the restart time, which
    /// the fluid blends with those of the next coupling (absent: zero, with a log line).
    pub(super) fn restore_held_fields(&mut self, dir: &Path) -> Result<()> {
        if self.sub.n() <= 1 {
            return Ok(());
        }
        let file = dir.join("uniform").join(HELD_FILE);
        match std::fs::read_to_string(&file) {
            Ok(text) => {
                self.sub
                    .restore_held(&text, &file.display().to_string())?;
                println!("Coupling restart: Ksl, Us and f of the restart time from {}", file.display());
            }
            Err(_) => println!(
                "Coupling restart: no {}: the first coupling interval blends from zero momentum exchange",
                file.display()
            ),
        }
        Ok(())
    }

    /// Write the coupled state of this write time into its directory `dir`: LIGGGHTS'
    /// `write_restart` ([`RESTART_FILE`]) and the forces of the coupling
    /// ([`crate::coupling::particle_state`]), both atomically.
    pub fn write_restart(&mut self, dir: &Path, time: &str) -> Result<()> {
        if !self.sub.at_dem_time() {
            println!(
                "LIGGGHTS: no {RESTART_FILE} at {time}: the time is inside a coupling interval \
                 (LIGGGHTS is at its end); a restart from here creates the particles again"
            );
            return Ok(());
        }
        self.dem.write_restart(&dir.join(RESTART_FILE))?;
        let uniform = dir.join("uniform");
        std::fs::create_dir_all(&uniform).map_err(|e| to_err(&uniform, e))?;
        if let Some(text) = self.sub.held_text(time) {
            crate::restart::write_text_atomically(&uniform.join(HELD_FILE), &text)?;
        }
        let saved = self
            .forces
            .iter()
            .zip(&self.particle_fluid)
            .zip(&self.particles.id)
            .map(|((f, pf), id)| crate::coupling::particle_state::Saved {
                force: *f,
                uf: pf.u,
                slip: self.slip_history.get(id).copied(),
            });
        let text = crate::coupling::particle_state::text(time, &self.particles.id, saved);
        crate::restart::write_text_atomically(
            &uniform.join(crate::coupling::particle_state::FILE),
            &text,
        )
    }
}
