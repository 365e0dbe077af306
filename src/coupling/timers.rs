//! Per-phase timers of a coupled run (CFDEM's clockModel): LIGGGHTS, coupling (locate +
//! porosity + forces), VOF, PISO, output. Each phase gets its wall time and the CPU time of
//! the solver's thread (`CLOCK_THREAD_CPUTIME_ID`): the CPU time does not grow with the
//! machine's load, so two runs on a shared machine compare by it.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// The phases timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// DEM steps in LIGGGHTS.
    Liggghts,
    /// Locating particles, porosity, forces and momentum exchange.
    Coupling,
    /// The alpha equation.
    Vof,
    /// Mixture update, momentum and pressure.
    Piso,
    /// Smoothing of the exchange fields (smoothingModel), part of the coupling.
    Smoothing,
    /// Writing fields and particle data.
    Output,
}

const PHASES: [(Phase, &str); 6] = [
    (Phase::Liggghts, "LIGGGHTS"),
    (Phase::Coupling, "coupling (locate, porosity, forces)"),
    (Phase::Smoothing, "smoothing (smoothingModel)"),
    (Phase::Vof, "VOF"),
    (Phase::Piso, "PISO (mixture, momentum, pressure)"),
    (Phase::Output, "output"),
];

/// CPU time consumed by the calling thread so far (zero where the clock is unavailable).
fn thread_cpu() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through the valid pointer it is given.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return Duration::ZERO;
    }
    Duration::new(
        ts.tv_sec.max(0) as u64,
        ts.tv_nsec.clamp(0, 999_999_999) as u32,
    )
}

/// Wall and thread-CPU time of a span.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Spent {
    /// Wall-clock time.
    pub wall: Duration,
    /// CPU time of the solver's thread.
    pub cpu: Duration,
}

impl std::ops::AddAssign for Spent {
    fn add_assign(&mut self, o: Spent) {
        self.wall += o.wall;
        self.cpu += o.cpu;
    }
}

/// The start of a span: wall clock and thread CPU clock.
#[derive(Debug, Clone, Copy)]
pub struct Stamp {
    wall: Instant,
    cpu: Duration,
}

impl Stamp {
    /// Now.
    pub fn now() -> Stamp {
        Stamp {
            wall: Instant::now(),
            cpu: thread_cpu(),
        }
    }

    /// The time spent since this stamp.
    pub fn elapsed(&self) -> Spent {
        Spent {
            wall: self.wall.elapsed(),
            cpu: thread_cpu().saturating_sub(self.cpu),
        }
    }
}

/// Accumulated times per phase.
#[derive(Debug)]
pub struct Timers {
    start: Stamp,
    spent: [Spent; 6],
}

impl Default for Timers {
    fn default() -> Self {
        Timers {
            start: Stamp::now(),
            spent: [Spent::default(); 6],
        }
    }
}

impl Timers {
    /// Run `f`, adding its wall and CPU time to `phase`.
    pub fn time<T>(&mut self, phase: Phase, f: impl FnOnce() -> T) -> T {
        let t = Stamp::now();
        let r = f();
        let i = PHASES.iter().position(|(p, _)| *p == phase).unwrap_or(0);
        self.spent[i] += t.elapsed();
        r
    }

    /// Move `d` of the time booked to `from` to `to` (a sub-phase timed inside another).
    pub fn rebook(&mut self, from: Phase, to: Phase, d: Spent) {
        let index = |phase| PHASES.iter().position(|(p, _)| *p == phase).unwrap_or(0);
        let (f, t) = (index(from), index(to));
        let wall = d.wall.min(self.spent[f].wall);
        let cpu = d.cpu.min(self.spent[f].cpu);
        self.spent[f].wall -= wall;
        self.spent[f].cpu -= cpu;
        self.spent[t] += Spent { wall, cpu };
    }

    /// The table: wall seconds, their share of the total, and thread-CPU seconds per phase.
    pub fn report(&self) -> String {
        let total = self.start.elapsed();
        let (tw, tc) = (total.wall.as_secs_f64(), total.cpu.as_secs_f64());
        let mut s = format!(
            "Time per phase (wall clock, share of the wall total, CPU of the solver's thread):\n  {:<38} {:>12} {:>8} {:>12}\n",
            "phase", "wall", "share", "CPU"
        );
        let (mut sw, mut sc) = (0.0, 0.0);
        let row = |s: &mut String, name: &str, w: f64, c: f64| {
            let _ = writeln!(
                s,
                "  {name:<38} {w:>10.3} s {:>6.1} % {c:>10.3} s",
                100.0 * w / tw.max(1e-12)
            );
        };
        for ((_, name), d) in PHASES.iter().zip(&self.spent) {
            let (w, c) = (d.wall.as_secs_f64(), d.cpu.as_secs_f64());
            sw += w;
            sc += c;
            row(&mut s, name, w, c);
        }
        row(&mut s, "other", tw - sw, tc - sc);
        let _ = writeln!(s, "  {:<38} {tw:>10.3} s {:>8} {tc:>10.3} s", "total", "");
        s
    }

    /// Write the report to `dir/timers.dat`.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        std::fs::write(dir.join("timers.dat"), self.report())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A busy loop is booked as CPU time, a sleep as wall time only, and the report carries
    /// both columns.
    #[test]
    fn cpu_time_counts_work_not_waiting() {
        let mut t = Timers::default();
        // Work until the thread's CPU clock has advanced 20 ms (however loaded the machine),
        // or 20 s of wall time have passed (a clock that does not advance).
        let x = t.time(Phase::Coupling, || {
            let (start, cpu0) = (Instant::now(), thread_cpu());
            let mut x = 0u64;
            while thread_cpu().saturating_sub(cpu0) < Duration::from_millis(20)
                && start.elapsed() < Duration::from_secs(20)
            {
                for _ in 0..1000 {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                }
            }
            x
        });
        assert!(x != 42);
        t.time(Phase::Output, || {
            std::thread::sleep(Duration::from_millis(50))
        });
        let (busy, idle) = (t.spent[1], t.spent[5]);
        assert!(busy.cpu >= Duration::from_millis(20), "busy loop: {busy:?}");
        assert!(busy.cpu <= busy.wall + Duration::from_millis(5), "{busy:?}");
        assert!(idle.wall >= Duration::from_millis(50), "{idle:?}");
        assert!(
            idle.cpu < Duration::from_millis(10),
            "sleep booked as CPU: {idle:?}"
        );
        t.rebook(Phase::Coupling, Phase::Smoothing, busy);
        assert_eq!(t.spent[1], Spent::default());
        assert_eq!(t.spent[2], busy);
        let r = t.report();
        let row = r
            .lines()
            .find(|l| l.trim_start().starts_with("smoothing"))
            .unwrap();
        assert_eq!(
            row.split_whitespace().filter(|w| *w == "s").count(),
            2,
            "wall and CPU columns: {row}"
        );
    }
}
