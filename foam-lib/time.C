/*
 * time.C -- the time controls of interFoam's loop (runTime.run(), setDeltaT, ++runTime,
 * runTime.write(), pimple.loop()) and the restart state written beside each time (the
 * time, the write schedule and alpha1's valueFraction, read back by createFields.C).
 */

#include "foam_internal.H"

using namespace Foam;

// The valueFraction of alpha1's mixed patches (inletOutlet, ...): OpenFOAM does not write
// it, and a field read from a file starts with 0 until updateCoeffs. The VOF takes the
// patches' value coefficients as the last evaluation left them, so a restart needs them as
// the run that wrote the time had them.
std::string alpha1ValueFractions(const volScalarField& alpha1)
{
    OStringStream os;
    os.precision(17);
    os << "alpha1ValueFraction\n{\n";
    forAll(alpha1.boundaryField(), patchi)
    {
        const fvPatchScalarField& pf = alpha1.boundaryField()[patchi];
        if (isA<mixedFvPatchScalarField>(pf))
        {
            os << "    " << pf.patch().name() << " "
               << refCast<const mixedFvPatchScalarField>(pf).valueFraction() << ";\n";
        }
    }
    os << "}\n";
    return os.str();
}

void restoreAlpha1ValueFractions(const Time& runTime, volScalarField& alpha1)
{
    IOdictionary state
    (
        IOobject
        (
            "cfdemSolverVOF", runTime.timeName(), "uniform", runTime,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        )
    );
    const dictionary* vf = state.findDict("alpha1ValueFraction");
    if (!vf) return;
    forAll(alpha1.boundaryField(), patchi)
    {
        fvPatchScalarField& pf = alpha1.boundaryFieldRef()[patchi];
        if (isA<mixedFvPatchScalarField>(pf) && vf->found(pf.patch().name()))
        {
            scalarField f(vf->lookup(pf.patch().name()));
            if (f.size() == pf.size())
            {
                refCast<mixedFvPatchScalarField>(pf).valueFraction() = f;
            }
        }
    }
}


extern "C" {

int foam_time(const FoamCase* c, FoamTimeInfo* out)
{
    return guarded([&]()
    {
        const Time& t = *c->runTime;
        out->value = t.value();
        out->delta_t = t.deltaTValue();
        out->end_time = t.endTime().value();
        out->time_index = t.timeIndex();
        out->start_time_index = t.startTimeIndex();
        out->write_time = t.writeTime() ? 1 : 0;
        out->elapsed_cpu = t.elapsedCpuTime();
        out->elapsed_clock = t.elapsedClockTime();
    });
}

int foam_run(FoamCase* c, int* running)
{
    return guarded([&]() { *running = c->runTime->run() ? 1 : 0; });
}

int foam_set_delta_t(FoamCase* c, double delta_t)
{
    return guarded([&]() { c->runTime->setDeltaTOnSchedule(delta_t); });
}

int foam_increment_time(FoamCase* c)
{
    return guarded([&]()
    {
        ++(*c->runTime);
        c->timeName = c->runTime->timeName();
    });
}

const char* foam_time_name(const FoamCase* c)
{
    return c->timeName.c_str();
}

int foam_write(FoamCase* c)
{
    return guarded([&]()
    {
        c->runTime->write();
        if (c->runTime->writeTime())
        {
            c->runTime->writeState
            (
                c->mixture ? alpha1ValueFractions(c->mixture->alpha1()) : std::string()
            );
        }
    });
}

int foam_restored(const FoamCase* c)
{
    return c->runTime->restored() ? 1 : 0;
}

int foam_print_execution_time(FoamCase* c)
{
    return guarded([&]() { c->runTime->printExecutionTime(Info); });
}

int foam_pimple_loop(FoamCase* c, int* running)
{
    return guarded([&]() { *running = c->pimple->loop() ? 1 : 0; });
}

} // extern "C"
