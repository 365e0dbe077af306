//! The particle output of a coupled run: the particle track (every step) and the VTK
//! particle frames (write times).

use std::path::{Path, PathBuf};

use super::restart::to_err;
use super::Coupling;
use crate::coupling::track::TrackRows;
use crate::coupling::vtk::{write_vtp, ParticleFrame, PvdIndex};
use crate::error::Result;
use crate::foam::Case;

impl Coupling {
    /// Append this step's particles to postProcessing/particles/<start>/particleTrack.dat
    /// (all up to 1000 particles, or the `particleTrack` subset: [`crate::coupling::track`]);
    /// with several CFD steps per coupling, at the last of each (the fluid at the DEM's time).
    pub fn write_track(&mut self, case: &Case, start_time: &str) -> Result<()> {
        if !self.sub.at_dem_time() {
            // Inside a coupling interval: the particles are LIGGGHTS', at the interval's end.
            return Ok(());
        }
        let rows = TrackRows {
            id: &self.particles.id,
            x: &self.particles.x,
            v: &self.particles.v,
            force: &self.total_force,
            fluid: &self.particle_fluid,
            self_velocity: &self.self_velocity,
        };
        let t = case.time()?.value;
        self.track
            .write(Path::new(&case.path()), start_time, t, &rows)
    }

    /// Write this step's particles (those inside the mesh) as
    /// VTK/particles/particles_<timeIndex>.vtp and add them to the index VTK/particles.pvd
    /// (see [`crate::coupling::vtk`]); called at the write times. The first call of a run reads an
    /// existing index and keeps its entries up to the start time.
    pub fn write_vtk(&mut self, case: &Case) -> Result<()> {
        let t = case.time()?;
        if self.limited_total > 0 {
            println!(
                "fluidVelocityModel {}: {} particle steps with a limited correction so far",
                self.props.fluid_velocity.name(),
                self.limited_total
            );
        }
        let vtk_dir = PathBuf::from(case.path()).join("VTK");
        let dir = vtk_dir.join("particles");
        std::fs::create_dir_all(&dir).map_err(|e| to_err(&dir, e))?;
        let tol = 0.5 * t.delta_t;
        if self.vtk_index.is_none() {
            let path = vtk_dir.join("particles.pvd");
            let mut index = PvdIndex::open(&path).unwrap_or_else(|e| {
                println!("VTK: {e}; starting a new index");
                PvdIndex::new(&path)
            });
            index.keep_until(self.start_time, tol);
            self.vtk_index = Some(index);
        }
        let n = self.particle_fluid.len().min(self.particles.id.len());
        let keep: Vec<usize> = (0..n)
            .filter(|&i| self.located.get(i).is_some_and(|p| p.cell.is_some()))
            .collect();
        let p = &self.particles;
        let id: Vec<i32> = keep.iter().map(|&i| p.id[i]).collect();
        let x: Vec<[f64; 3]> = keep.iter().map(|&i| p.x[i]).collect();
        let r: Vec<f64> = keep.iter().map(|&i| p.radius[i]).collect();
        let v: Vec<[f64; 3]> = keep.iter().map(|&i| p.v[i]).collect();
        let f: Vec<[f64; 3]> = keep.iter().map(|&i| self.total_force[i]).collect();
        let eps: Vec<f64> = keep.iter().map(|&i| self.particle_fluid[i].eps).collect();
        let frame = ParticleFrame {
            id: &id,
            position: &x,
            radius: &r,
            velocity: &v,
            fluid_force: &f,
            voidfraction: &eps,
        };
        let name = format!("particles_{}.vtp", t.time_index);
        let file = dir.join(&name);
        write_vtp(&file, &frame).map_err(|e| to_err(&file, e))?;
        let index = self.vtk_index.as_mut().expect("index opened above");
        index.insert(
            t.value,
            &case.time_name(),
            &format!("particles/{name}"),
            tol,
        );
        index.write().map_err(|e| to_err(index.path(), e))?;
        Ok(())
    }
}
