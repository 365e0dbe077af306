//! Checks of a coupled run's particles at every coupling step, so that an unstable run
//! stops with the reason instead of ending "done": a particle whose speed exceeds a physical
//! bound, a non-finite particle velocity or position, and particles that LIGGGHTS dropped
//! (it deletes atoms that leave its box when `thermo_modify lost ignore` is set, and keeps
//! going).
//!
//! The speed bound: no grain can move faster than it entered, plus its free fall over the
//! whole height of the mesh, plus the fastest fluid:
//! `v_max = v_entry + sqrt(2 |g| H) + max |U|`, H the mesh's extent along g, v_entry the
//! largest speed of any particle in the step it first appeared. Drag brings a grain towards
//! the fluid's velocity, contacts exchange kinetic energy without creating it, so a speed
//! above this is energy the numerics made.

use std::collections::HashMap;

use super::properties::FILE;
use crate::error::{Error, Result};

/// The state the checks carry from step to step.
#[derive(Debug, Clone, Default)]
pub struct ParticleHealth {
    /// sqrt(2 |g| H).
    free_fall: f64,
    /// The largest speed of a particle in the step it first appeared.
    entry: f64,
    /// The ids of the last step's particles and whether this step has seen them.
    known: HashMap<i32, bool>,
    /// Particles LIGGGHTS dropped so far.
    pub dropped_total: usize,
    /// The largest speed over the bound so far (for the final summary), and the bound then.
    pub worst: (f64, f64),
}

/// The hint for an unstable drag, shared by the messages; and for the other cause measured
/// (docs/stability.md, "Falls short": the Couette study's centre model at SR 1, implicit drag).
const UNSTABLE_FIX: &str = "the coupling is unstable for this particle: run `cfdemSolverVOF \
     check` on the case to see its response time tau_p against deltaT; use `fix ... \
     couple/cfd/force/implicit` in the DEM script (implicit drag in every DEM step) or a \
     smaller deltaT (with couplingInterval); if the drag is implicit already and the grain \
     fills much of its cell (centre or divided near SR 1), the source d(eps_f)/dt where it \
     crosses a face drives the fluid: `useDDTvoidfraction off;` in couplingProperties, or a \
     void fraction model that spreads the grain (porousSphere, kernel)";

impl ParticleHealth {
    /// The checks for a mesh of height `height` along the gravity `g`.
    pub fn new(g: [f64; 3], height: f64) -> Self {
        let g = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        ParticleHealth {
            free_fall: (2.0 * g * height.max(0.0)).sqrt(),
            ..Self::default()
        }
    }

    /// The bound on a particle's speed with the fastest fluid at `u_max`.
    pub fn bound(&self, u_max: f64) -> f64 {
        self.entry + self.free_fall + u_max
    }

    /// Checks this step's particles (`ids`, positions `x`, velocities `v`) with the fastest
    /// fluid at `u_max`: finite, below the bound, and none dropped by LIGGGHTS since the last
    /// step except the `removed` ones (which the coupling deleted itself). `stop`: dropped
    /// particles are an error (lostParticles stop); otherwise they are counted and returned.
    pub fn check(
        &mut self,
        ids: &[i32],
        x: &[[f64; 3]],
        v: &[[f64; 3]],
        u_max: f64,
        stop: bool,
    ) -> Result<Vec<i32>> {
        for seen in self.known.values_mut() {
            *seen = false;
        }
        let mut fresh = Vec::new();
        for (i, id) in ids.iter().enumerate() {
            let finite = x[i].iter().chain(&v[i]).all(|c| c.is_finite());
            if !finite {
                return Err(Error::input(
                    FILE,
                    "forceModels",
                    format!(
                        "particle {id} has a non-finite position ({:?}) or velocity ({:?})",
                        x[i], v[i]
                    ),
                    UNSTABLE_FIX,
                ));
            }
            match self.known.get_mut(id) {
                Some(seen) => *seen = true,
                None => fresh.push(i),
            }
        }
        for &i in &fresh {
            self.entry = self.entry.max(speed(v[i]));
        }
        let bound = self.bound(u_max);
        for (i, id) in ids.iter().enumerate() {
            let s = speed(v[i]);
            if s > bound {
                return Err(Error::input(
                    FILE,
                    "forceModels",
                    format!(
                        "particle {id} moves at {s:.4e} m/s at ({:.4e}, {:.4e}, {:.4e}), above \
                         the physical bound {bound:.4e} m/s (entry speed {:.4e} + free fall \
                         over the mesh {:.4e} + fastest fluid {u_max:.4e})",
                        x[i][0], x[i][1], x[i][2], self.entry, self.free_fall
                    ),
                    UNSTABLE_FIX,
                ));
            }
            // bound = 0 (no gravity, fluid and particles at rest) leaves s = 0: 0/0 would trap
            if bound > 0.0 && s / bound > self.worst.0 / self.worst.1.max(f64::MIN_POSITIVE) {
                self.worst = (s, bound);
            }
        }
        let mut dropped: Vec<i32> = self
            .known
            .iter()
            .filter(|(_, seen)| !**seen)
            .map(|(id, _)| *id)
            .collect();
        dropped.sort_unstable();
        self.known.retain(|_, seen| *seen);
        for &i in &fresh {
            self.known.insert(ids[i], true);
        }
        if !dropped.is_empty() {
            self.dropped_total += dropped.len();
            if stop {
                return Err(Error::input(
                    FILE,
                    "lostParticles",
                    format!(
                        "LIGGGHTS dropped {} particles (ids {:?}): they left its simulation box \
                         (its `thermo_modify lost ignore` deletes them)",
                        dropped.len(),
                        dropped
                    ),
                    format!(
                        "make the DEM box (create_box region) cover the CFD mesh, or set \
                         `lostParticles remove;` to go on without them; if they flew off, {UNSTABLE_FIX}"
                    ),
                ));
            }
        }
        Ok(dropped)
    }

    /// Forget particles the coupling removed itself.
    pub fn forget(&mut self, ids: &[i32]) {
        for id in ids {
            self.known.remove(id);
        }
    }
}

fn speed(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::ParticleHealth;

    /// |g| = 9.81 over 0.2 m: free fall 1.98091 m/s; a particle that appears at 0.5 m/s makes
    /// the bound 2.48091 + u_max; 2.4 m/s passes with a still fluid, 2.5 m/s does not, with
    /// the particle named and the fix in the message. NaN is refused.
    #[test]
    fn speed_bound_and_non_finite() {
        let mut h = ParticleHealth::new([0.0, 0.0, -9.81], 0.2);
        assert!((h.bound(0.0) - 1.980_908_9).abs() < 1e-6);
        let x = [[0.0; 3]];
        h.check(&[7], &x, &[[0.0, 0.0, -0.5]], 0.0, true).unwrap();
        assert!((h.bound(0.0) - 2.480_908_9).abs() < 1e-6);
        h.check(&[7], &x, &[[0.0, 0.0, -2.4]], 0.0, true).unwrap();
        let e = h
            .check(&[7], &x, &[[0.0, 0.0, -2.5]], 0.0, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("particle 7 moves at 2.5000e0 m/s"), "{e}");
        assert!(e.contains("couple/cfd/force/implicit"), "{e}");
        // the fluid's speed raises the bound
        h.check(&[7], &x, &[[0.0, 0.0, -2.5]], 0.1, true).unwrap();
        let e = h
            .check(&[7], &x, &[[f64::NAN, 0.0, 0.0]], 0.0, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("non-finite"), "{e}");
    }

    /// A particle that vanishes from one step to the next without being removed by the
    /// coupling is dropped: an error under lostParticles stop, counted otherwise; one the
    /// coupling removed itself (forget) is not.
    #[test]
    fn dropped_particles() {
        let x = [[0.0; 3]; 3];
        let v = [[0.0; 3]; 3];
        let mut h = ParticleHealth::new([0.0, 0.0, -9.81], 1.0);
        h.check(&[1, 2, 3], &x, &v, 0.0, false).unwrap();
        h.forget(&[3]);
        assert_eq!(h.check(&[1, 2], &x, &v, 0.0, false).unwrap(), vec![]);
        assert_eq!(h.check(&[2], &x, &v, 0.0, false).unwrap(), vec![1]);
        assert_eq!(h.dropped_total, 1);
        let mut h = ParticleHealth::new([0.0, 0.0, -9.81], 1.0);
        h.check(&[1, 2], &x, &v, 0.0, true).unwrap();
        let e = h.check(&[2], &x, &v, 0.0, true).unwrap_err().to_string();
        assert!(e.contains("LIGGGHTS dropped 1 particles (ids [1])"), "{e}");
        assert!(e.contains("lostParticles"), "{e}");
    }
}
