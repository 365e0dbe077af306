//! Reference solutions of a single sphere settling in a quiescent fluid (model.md, "Single
//! particle sedimentation"): the terminal velocity and the velocity history.
//!
//! Sign convention: velocities are scalars along gravity, positive downward (sinking). The
//! fluid is at rest (`u_f = 0`) with uniform void fraction `eps`. The particle obeys
//! `m dv/dt = (rho_p - rho_f) Vp g - D(v)` with `m = rho_p Vp`, `Vp = pi d^3 / 6` and `D(v)`
//! the drag model's force opposing the motion. Buoyancy enters only through `rho_f` in the
//! net weight (the hydrostatic pressure-gradient force); there is no added mass, no Basset
//! history force and no lift, so the transient is that of CFDEM's drag + buoyancy coupling.

use super::{FluidAtParticle, ForceModel, ParticleForce, ParticleState};

/// A sphere settling under gravity in a fluid at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettlingCase {
    /// Particle density, kg/m3.
    pub rho_p: f64,
    /// Fluid density, kg/m3.
    pub rho_f: f64,
    /// Fluid dynamic viscosity, Pa s.
    pub mu_f: f64,
    /// Particle diameter, m.
    pub d: f64,
    /// Gravitational acceleration (magnitude), m/s2.
    pub g: f64,
    /// Void fraction seen by the drag model (1 for a single particle).
    pub eps: f64,
}

impl SettlingCase {
    /// The particle volume `pi d^3 / 6`, m3.
    pub fn volume(&self) -> f64 {
        std::f64::consts::PI * self.d.powi(3) / 6.0
    }

    /// The net weight `(rho_p - rho_f) Vp g`, N, positive downward.
    pub fn net_weight(&self) -> f64 {
        (self.rho_p - self.rho_f) * self.volume() * self.g
    }

    /// The particle Reynolds number `rho_f d |v| / mu_f` at settling velocity `v`.
    pub fn reynolds(&self, v: f64) -> f64 {
        self.rho_f * self.d * v.abs() / self.mu_f
    }

    /// The drag force of `drag`, N, positive upward, on the particle settling at `v` (positive
    /// downward): it opposes the motion, so it has the sign of `v`.
    pub fn drag_force(&self, drag: &dyn ForceModel, v: f64) -> f64 {
        let fluid = FluidAtParticle {
            u: [0.0; 3],
            eps: self.eps,
            rho: self.rho_f,
            mu: self.mu_f,
            ..FluidAtParticle::default()
        };
        // z points up: sinking at v is a velocity of -v along z.
        let p = ParticleState {
            v: [0.0, 0.0, -v],
            diameter: self.d,
        };
        let mut out = ParticleForce::default();
        drag.add(&fluid, &p, &mut out);
        out.drag[2]
    }

    /// The acceleration dv/dt, m/s2, positive downward, at settling velocity `v`.
    fn acceleration(&self, drag: &dyn ForceModel, v: f64) -> f64 {
        (self.net_weight() - self.drag_force(drag, v)) / (self.rho_p * self.volume())
    }
}

/// The terminal velocity, m/s (positive downward; negative for a particle lighter than the
/// fluid), where the drag of `drag` balances the net weight: `D(v_t) = (rho_p - rho_f) Vp g`.
///
/// The root is bracketed by doubling from 1 mm/s and refined by bisection to machine
/// precision, which needs only that the drag grows from zero with the speed somewhere.
/// Returns NaN when no bracket is found (e.g. `drag` is not a drag model, or the inputs make
/// the drag NaN).
pub fn terminal_velocity(drag: &dyn ForceModel, case: &SettlingCase) -> f64 {
    let w = case.net_weight();
    if w == 0.0 {
        return 0.0;
    }
    let dir = w.signum();
    // Net force along the direction of motion at speed s; positive at s = 0.
    let excess = |s: f64| w.abs() - dir * case.drag_force(drag, dir * s);
    let (mut lo, mut hi) = (0.0, 1e-3);
    for doublings in 0.. {
        let r = excess(hi);
        if r.is_nan() || !hi.is_finite() || doublings > 400 {
            return f64::NAN;
        }
        if r <= 0.0 {
            break;
        }
        (lo, hi) = (hi, 2.0 * hi);
    }
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if excess(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    dir * 0.5 * (lo + hi)
}

/// The settling velocity history `(t, v)` from `v(0) = v0` to `t_end`, integrating
/// `m dv/dt = (rho_p - rho_f) Vp g - D(v)` with classical RK4 at step `dt` (the last step is
/// shortened to end at `t_end`). The first entry is `(0, v0)`. Velocities positive downward.
///
/// # Panics
/// If `dt <= 0` or `t_end` is not finite.
pub fn settling_history(
    drag: &dyn ForceModel,
    case: &SettlingCase,
    v0: f64,
    t_end: f64,
    dt: f64,
) -> Vec<(f64, f64)> {
    assert!(
        dt > 0.0 && t_end.is_finite(),
        "need dt > 0 and a finite t_end"
    );
    let steps = (t_end / dt).ceil().max(0.0) as usize;
    let a = |v: f64| case.acceleration(drag, v);
    let mut out = Vec::with_capacity(steps + 1);
    let (mut t, mut v) = (0.0, v0);
    out.push((t, v));
    for i in 1..=steps {
        let t_next = (i as f64 * dt).min(t_end);
        let h = t_next - t;
        let k1 = a(v);
        let k2 = a(v + 0.5 * h * k1);
        let k3 = a(v + 0.5 * h * k2);
        let k4 = a(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t = t_next;
        out.push((t, v));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::{
        new_model, DiFeliceDrag, DiFeliceModel, DragLaw, ForceProps, SchillerNaumannDrag,
    };
    use super::*;

    const G: f64 = 9.81;

    fn case(rho_f: f64, mu_f: f64, d: f64, rho_p: f64) -> SettlingCase {
        SettlingCase {
            rho_p,
            rho_f,
            mu_f,
            d,
            g: G,
            eps: 1.0,
        }
    }

    /// model.md Table I cases with the terminal velocities and Re of its table:
    /// (name, case, SN v_t, SN Re, Di Felice v_t, Di Felice Re).
    fn table() -> [(&'static str, SettlingCase, f64, f64, f64, f64); 3] {
        [
            (
                "1 glycerol",
                case(1260.0, 1.5, 0.01, 2500.0),
                0.041977,
                0.353,
                0.040494,
                0.340,
            ),
            (
                "2 water",
                case(998.2, 9.98e-4, 0.0005, 1500.0),
                0.033560,
                16.78,
                0.031014,
                15.51,
            ),
            (
                "3 water",
                case(998.2, 9.98e-4, 0.001, 3000.0),
                0.17559,
                175.6,
                0.16055,
                160.6,
            ),
        ]
    }

    fn assert_rel(what: &str, measured: f64, expected: f64, rel: f64) {
        let err = (measured - expected).abs() / expected.abs();
        assert!(
            err <= rel,
            "{what}: measured {measured}, expected {expected} (rel {err:.2e} > {rel:.0e})"
        );
    }

    /// Checks the terminal velocity of `drag` in `c` against the table's `v_t` and `re`.
    fn check_row(label: &str, drag: &dyn ForceModel, c: &SettlingCase, v_t: f64, re: f64) {
        let v = terminal_velocity(drag, c);
        println!(
            "{label}: v_t = {v:.7} m/s (table {v_t}), Re = {:.4} (table {re})",
            c.reynolds(v)
        );
        assert_rel(label, v, v_t, 1e-4);
        assert_rel(label, c.reynolds(v), re, 2e-3);
        assert_rel(label, c.drag_force(drag, v), c.net_weight(), 1e-12);
    }

    #[test]
    fn terminal_velocity_schiller_naumann_table() {
        for (name, c, v_t, re, _, _) in table() {
            check_row(
                &format!("SN case {name}"),
                &SchillerNaumannDrag,
                &c,
                v_t,
                re,
            );
        }
    }

    #[test]
    fn terminal_velocity_di_felice_table() {
        for (name, c, _, _, v_t, re) in table() {
            // eps = 1: both variants are the same.
            for model in [DiFeliceModel::A, DiFeliceModel::B] {
                let label = format!("DF {model:?} case {name}");
                check_row(&label, &DiFeliceDrag { model }, &c, v_t, re);
            }
        }
    }

    #[test]
    fn terminal_velocity_in_air_schiller_naumann() {
        let c = case(1.2, 1.78e-5, 0.001, 3000.0);
        let v = terminal_velocity(&SchillerNaumannDrag, &c);
        println!(
            "SN in air: v_t = {v:.5} m/s (model.md 7.67), Re = {:.1}",
            c.reynolds(v)
        );
        assert_rel("air", v, 7.67, 6.5e-4);
    }

    #[test]
    fn terminal_velocity_signs_and_non_drag() {
        let props = ForceProps::default();
        let sn = new_model("SchillerNaumannDrag", &props).unwrap();
        let mut c = case(998.2, 9.98e-4, 0.001, 3000.0);
        let down = terminal_velocity(sn.as_ref(), &c);
        // A light particle rises: negative velocity, same drag balance.
        c.rho_p = 500.0;
        let up = terminal_velocity(sn.as_ref(), &c);
        assert!(up < 0.0 && down > 0.0);
        assert_rel(
            "rising",
            -c.drag_force(sn.as_ref(), up),
            -c.net_weight(),
            1e-12,
        );
        c.rho_p = c.rho_f;
        assert_eq!(terminal_velocity(sn.as_ref(), &c), 0.0);
        c.rho_p = 3000.0;
        let grad_p = new_model("gradPForce", &props).unwrap();
        assert!(terminal_velocity(grad_p.as_ref(), &c).is_nan());
        // Hindered settling: Di Felice at eps < 1 sinks slower.
        let df = new_model("DiFeliceDrag", &props).unwrap();
        let free = terminal_velocity(df.as_ref(), &c);
        c.eps = 0.8;
        assert!(terminal_velocity(df.as_ref(), &c) < free);
    }

    /// Relaxation time scale m v_t / W of a case.
    fn time_scale(c: &SettlingCase, v_t: f64) -> f64 {
        c.rho_p * c.volume() * v_t / c.net_weight()
    }

    #[test]
    fn settling_history_converges_to_terminal_velocity() {
        let df = DiFeliceDrag::default();
        let models: [&dyn ForceModel; 2] = [&SchillerNaumannDrag, &df];
        let mut cases: Vec<_> = table().iter().map(|row| row.1).collect();
        cases.push(case(1.2, 1.78e-5, 0.001, 3000.0));
        for drag in models {
            for c in &cases {
                let v_t = terminal_velocity(drag, c);
                let tau = time_scale(c, v_t);
                // From rest, and from twice v_t (entering water from air): monotone approach.
                for v0 in [0.0, 2.0 * v_t] {
                    let h = settling_history(drag, c, v0, 40.0 * tau, tau / 50.0);
                    assert_eq!(h[0], (0.0, v0));
                    let (t, v) = *h.last().unwrap();
                    assert_rel("t_end", t, 40.0 * tau, 1e-12);
                    assert_rel(drag.name(), v, v_t, 1e-9);
                    let dir = (v_t - v0).signum();
                    let monotone = h
                        .windows(2)
                        .all(|w| (w[1].1 - w[0].1) * dir >= -1e-12 * v_t);
                    assert!(monotone, "{} {c:?} from {v0}", drag.name());
                }
            }
        }
    }

    /// A drag with constant K (Stokes): v(t) = v_t (1 - exp(-t / tau)), tau = m / K.
    #[derive(Debug)]
    struct LinearDrag(f64);

    impl DragLaw for LinearDrag {
        const NAME: &'static str = "linear";
        fn k(&self, _: &FluidAtParticle, _: f64, _: f64) -> f64 {
            self.0
        }
    }

    #[test]
    fn settling_history_matches_exact_linear_solution() {
        let c = case(998.2, 9.98e-4, 0.001, 3000.0);
        let k = 3.0 * std::f64::consts::PI * c.mu_f * c.d;
        let tau = c.rho_p * c.volume() / k;
        let v_t = c.net_weight() / k;
        assert_rel(
            "Stokes v_t",
            terminal_velocity(&LinearDrag(k), &c),
            v_t,
            1e-14,
        );
        // 3.03 tau is not a multiple of dt: the last step is shortened.
        let h = settling_history(&LinearDrag(k), &c, 0.0, 3.03 * tau, tau / 20.0);
        assert_eq!(h.len(), 62);
        for (t, v) in h.into_iter().skip(1) {
            assert_rel("RK4", v, v_t * (1.0 - (-t / tau).exp()), 1e-6);
        }
    }
}
