//! The time loop of an open [`Case`]: the time state, runTime.run(), the time step,
//! ++runTime, the writes, pimple.loop(), the mixture update and the momentum and pressure
//! correctors (foam-lib/time.C, UEqn.C, pEqn.C).

use super::{check, cstr, ffi, flush, sh, Case, Result, TimeInfo};

impl Case {
    /// Time state.
    pub fn time(&self) -> Result<TimeInfo> {
        // SAFETY: plain data.
        let mut t: ffi::FoamTimeInfo = unsafe { std::mem::zeroed() };
        // SAFETY: valid case.
        check(unsafe { sh().foam_time(self.ptr(), &mut t) })?;
        Ok(TimeInfo {
            value: t.value,
            delta_t: t.delta_t,
            end_time: t.end_time,
            time_index: t.time_index,
            start_time_index: t.start_time_index,
            write_time: t.write_time != 0,
            elapsed_cpu: t.elapsed_cpu,
            elapsed_clock: t.elapsed_clock,
        })
    }

    /// Time::run(): false once endTime is reached.
    pub fn run(&mut self) -> Result<bool> {
        let mut r = 0;
        // SAFETY: valid case.
        check(unsafe { sh().foam_run(self.ptr(), &mut r) })?;
        Ok(r != 0)
    }

    /// Time::setDeltaT (adjusting to hit write times, as OpenFOAM does).
    pub fn set_delta_t(&mut self, dt: f64) -> Result<()> {
        // SAFETY: valid case.
        check(unsafe { sh().foam_set_delta_t(self.ptr(), dt) })
    }

    /// ++runTime.
    pub fn increment_time(&mut self) -> Result<()> {
        // SAFETY: valid case.
        check(unsafe { sh().foam_increment_time(self.ptr()) })
    }

    /// Name of the current time (directory name; the start time's before the first step).
    pub fn time_name(&self) -> String {
        // SAFETY: valid case.
        cstr(unsafe { sh().foam_time_name(self.ptr()) })
    }

    /// runTime.write(): writes the fields at write times.
    pub fn write(&mut self) -> Result<()> {
        // SAFETY: valid case.
        let rc = unsafe { sh().foam_write(self.ptr()) };
        flush();
        check(rc)
    }

    /// Whether the start time's uniform/cfdemSolverVOF was read: the exact time, time step
    /// and write schedule of the run that wrote it are restored, and phi is used as written.
    pub fn restored(&self) -> bool {
        // SAFETY: valid case.
        unsafe { sh().foam_restored(self.ptr()) != 0 }
    }

    /// Print OpenFOAM's ExecutionTime line.
    pub fn print_execution_time(&mut self) -> Result<()> {
        // SAFETY: valid case.
        let rc = unsafe { sh().foam_print_execution_time(self.ptr()) };
        flush();
        check(rc)
    }

    /// pimple.loop(): whether another outer corrector is due.
    pub fn pimple_loop(&mut self) -> Result<bool> {
        let mut r = 0;
        // SAFETY: valid case.
        let rc = unsafe { sh().foam_pimple_loop(self.ptr(), &mut r) };
        flush();
        check(rc)?;
        Ok(r != 0)
    }

    /// alpha2 = 1 - alpha1, mixture.correct(), rho and eps_f*rho.
    pub fn mixture_correct(&mut self) -> Result<()> {
        // SAFETY: valid case.
        check(unsafe { sh().foam_mixture_correct(self.ptr()) })
    }

    /// interFoam's UEqn and pEqn loop with porosity, then turbulence->correct().
    pub fn momentum_pressure(&mut self) -> Result<()> {
        // SAFETY: valid case.
        let rc = unsafe { sh().foam_momentum_pressure(self.ptr()) };
        flush();
        check(rc)
    }
}
