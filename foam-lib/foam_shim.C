/*
 * foam_shim.C -- thin C interface over OpenFOAM v1912 for cfdemSolverVOF.
 *
 * Mirrors interFoam (applications/solvers/multiphase/interFoam): createFields, UEqn and
 * pEqn, with the locally averaged (porosity) terms of the CFD-DEM model. With a uniform
 * voidfraction of 1 every porosity factor is an exact multiplication by 1.0 and the
 * discretisation is interFoam's, operation for operation. The alpha (VOF) equation is not
 * here: Rust computes it on the arrays this shim hands out.
 *
 * A single-phase case (constant/transportProperties without `phases`: CFDEM's
 * cfdemSolverPiso convention, `transportModel Newtonian; nu ...;` and the density in the
 * field <time>/rho) has no mixture and no alpha field: its transport model is OpenFOAM's
 * singlePhaseTransportModel, rho is the uniform density read from <time>/rho, and the
 * equations are the same with no interface force (the alpha functions must not be called).
 */

#include "fvCFD.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "CorrectPhi.H"
#include "mixedFvPatchFields.H"
#include "foamVersion.H"
#include "gravityMeshObject.H"
#include "alphaContactAngleTwoPhaseFvPatchScalarField.H"
#include "cyclicFvPatch.H"
#include "processorFvPatch.H"
#include "IFstream.H"

#include <map>
#include <memory>
#include <string>
#include <cstring>
#include <iostream>
#include <fstream>
#include <sstream>

#include "foam_shim.h"
#include "foam_internal.H"

using namespace Foam;

namespace
{
int copyOut(const std::string& s, char* buf, int len)
{
    if (!buf || len <= 0) return -1;
    std::strncpy(buf, s.c_str(), size_t(len - 1));
    buf[len - 1] = '\0';
    return 0;
}

std::string tokensToString(const ITstream& is)
{
    OStringStream os;
    forAll(is, i)
    {
        if (i) os << ' ';
        os << is[i];
    }
    return os.str();
}

template<class Type>
void fillPatch(GeometricField<Type, fvPatchField, volMesh>& f, int patchi, FoamFieldPatch* out)
{
    fvPatchField<Type>& pf = f.boundaryFieldRef()[patchi];
    out->type = pf.type().c_str();
    out->size = pf.size();
    out->values = pf.size() ? reinterpret_cast<double*>(pf.begin()) : nullptr;
    out->ref_value = nullptr;
    out->value_fraction = nullptr;
    out->fixes_value = pf.fixesValue() ? 1 : 0;
    out->coupled = pf.coupled() ? 1 : 0;
    out->contact_angle = isA<alphaContactAngleTwoPhaseFvPatchScalarField>(pf) ? 1 : 0;
    if (isA<mixedFvPatchField<Type>>(pf))
    {
        const mixedFvPatchField<Type>& m = refCast<const mixedFvPatchField<Type>>(pf);
        out->ref_value = m.refValue().size()
            ? reinterpret_cast<const double*>(m.refValue().cdata()) : nullptr;
        out->value_fraction = m.valueFraction().size() ? m.valueFraction().cdata() : nullptr;
    }
}

void fillSurfacePatch(surfaceScalarField& f, int patchi, FoamFieldPatch* out)
{
    fvsPatchScalarField& pf = f.boundaryFieldRef()[patchi];
    out->type = pf.type().c_str();
    out->size = pf.size();
    out->values = pf.size() ? pf.begin() : nullptr;
    out->ref_value = nullptr;
    out->value_fraction = nullptr;
    out->fixes_value = 0;
    out->coupled = pf.coupled() ? 1 : 0;
    out->contact_angle = 0;
}

// A field read from the case must have the dimensions the equations are written for (a
// wrong set surfaces later as an unreadable dimension check deep inside an operator).
template<class FieldType>
void requireDimensions(const FieldType& f, const dimensionSet& dims)
{
    if (f.dimensions() != dims)
    {
        FatalErrorInFunction
            << f.objectPath().c_str() << ": `dimensions`: " << f.dimensions()
            << " are not the dimensions of " << f.name() << nl
            << "    fix: write `dimensions " << dims << ";` in " << f.objectPath().c_str()
            << exit(FatalError);
    }
}

} // namespace


// OpenFOAM's Time with the write schedule of the uninterrupted run. A restart starts the
// schedule again from the restart time (startTime_, writeTimeIndex_ 0) and reads the time
// from the directory name (6 digits) and deltaT at writePrecision, so adjustDeltaT's
// "time to the next write" is computed from other round-off than in the run that wrote the
// time directory. uniform/cfdemSolverVOF (written at every write time) keeps the exact time,
// deltaT, deltaT0 and the schedule (its origin and write index); restored, adjustDeltaT sees
// the numbers of the uninterrupted run. startTime_ itself is left alone (function objects
// name their output folders after it).
class ShimTime
:
    public Time
{
    scalar origin_;
    label writeIndexOffset_ = 0;
    bool restored_ = false;

public:

    explicit ShimTime(const argList& args)
    :
        Time(Time::controlDictName, args),
        origin_(startTime_)
    {}

    bool restored() const { return restored_; }

    // Read uniform/cfdemSolverVOF of the start time, if present, and restore the time and
    // the schedule; the time step only with adjustTimeStep (as Time::setControls does).
    void restore()
    {
        IOdictionary state
        (
            IOobject
            (
                "cfdemSolverVOF", timeName(), "uniform", *this,
                IOobject::READ_IF_PRESENT, IOobject::NO_WRITE, false
            )
        );
        if (!state.found("value")) return;
        const scalar interval = state.get<scalar>("writeInterval");
        setTime(state.get<scalar>("value"), timeIndex());
        if (interval == writeInterval_ && writeControl_ == wcAdjustableRunTime)
        {
            origin_ = state.get<scalar>("writeOrigin");
            writeIndexOffset_ = state.get<label>("writeIndex") - writeTimeIndex_;
        }
        if (controlDict().lookupOrDefault("adjustTimeStep", false))
        {
            deltaT_ = state.get<scalar>("deltaT");
            deltaTSave_ = deltaT_;
            deltaT0_ = state.get<scalar>("deltaT0");
        }
        restored_ = true;
        Info<< "Restart: time " << timeName(value(), 17) << ", deltaT "
            << timeName(deltaT_, 17) << " and the write schedule from "
            << timePath()/"uniform"/"cfdemSolverVOF" << endl;
    }

    // Time::setDeltaT with adjustDeltaT computed on the schedule of the uninterrupted run.
    void setDeltaTOnSchedule(const scalar dt)
    {
        setDeltaT(dt, false);
        const scalar start = startTime_;
        const label index = writeTimeIndex_;
        startTime_ = origin_;
        writeTimeIndex_ += writeIndexOffset_;
        adjustDeltaT();
        startTime_ = start;
        writeTimeIndex_ = index;
    }

    // uniform/cfdemSolverVOF of the current (write) time, all numbers to 17 digits, with
    // `extra` entries of the caller.
    void writeState(const std::string& extra) const
    {
        const fileName dir(timePath()/"uniform");
        mkDir(dir);
        std::ostringstream os;
        os.precision(17);
        os  << "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n"
            << "    location \"" << timeName() << "/uniform\";\n"
            << "    object cfdemSolverVOF;\n}\n"
            << "// The time state of the run that wrote this time, read back on a restart.\n"
            << "value " << value() << ";\n"
            << "deltaT " << deltaT_ << ";\n"
            << "deltaT0 " << deltaT0_ << ";\n"
            << "writeOrigin " << origin_ << ";\n"
            << "writeIndex " << writeTimeIndex_ + writeIndexOffset_ << ";\n"
            << "writeInterval " << writeInterval_ << ";\n"
            << extra;
        std::ofstream f(dir/"cfdemSolverVOF");
        f << os.str();
        if (!f.good())
        {
            FatalErrorInFunction << "cannot write " << dir/"cfdemSolverVOF" << exit(FatalError);
        }
    }
};


struct FoamCase
{
    argList* args = nullptr;
    ShimTime* runTime = nullptr;
    fvMesh* mesh = nullptr;
    pimpleControl* pimple = nullptr;

    volScalarField* p_rgh = nullptr;
    volVectorField* U = nullptr;
    surfaceScalarField* phi = nullptr;
    // Two-phase: the mixture. Single-phase: the transport model and the density rho0
    // (exactly one of mixture and laminarTransport is set).
    immiscibleIncompressibleTwoPhaseMixture* mixture = nullptr;
    singlePhaseTransportModel* laminarTransport = nullptr;
    dimensionedScalar rho0{"rho", dimDensity, 0};
    volScalarField* rho = nullptr;
    surfaceScalarField* rhoPhi = nullptr;
    autoPtr<incompressible::turbulenceModel> turbulence;

    uniformDimensionedScalarField* hRef = nullptr;
    volScalarField* gh = nullptr;
    surfaceScalarField* ghf = nullptr;
    volScalarField* p = nullptr;
    label pRefCell = 0;
    scalar pRefValue = 0;

    // Porosity: eps_f (CFDEM's name), and eps_f*rho for the momentum time derivative.
    volScalarField* voidfraction = nullptr;
    bool voidfractionFromFile = false;
    volScalarField* rhoEps = nullptr;

    fv::options* fvOptions = nullptr;
    uniformDimensionedScalarField* cumulativeContErrIO = nullptr;

    // CFD-DEM momentum exchange (null until coupling is enabled)
    volScalarField* Ksl = nullptr;
    volVectorField* Us = nullptr;
    volVectorField* fExplicit = nullptr;
    bool couplingActive = true;
    bool useDDTvoidfraction = true;

    // fvPatch::delta() of the coupled patches (empty for the others)
    List<vectorField> patchDelta;

    surfaceScalarField* alphaPhi10 = nullptr;
    bool alphaRestart = false;
    volScalarField* alpha1Copy = nullptr;
    scalarField magSf;

    std::string casePath;
    std::string alpha1Name;
    std::string alpha2Name;
    std::string timeName;
};


namespace
{
// continuityErrs.H: the volume-weighted continuity error of the step, accumulated.
void printContinuityErrors(FoamCase& c, const volScalarField& contErr)
{
    const scalar dt = c.runTime->deltaTValue();
    const scalar sumLocalContErr = dt*mag(contErr)().weightedAverage(c.mesh->V()).value();
    const scalar globalContErr = dt*contErr.weightedAverage(c.mesh->V()).value();
    c.cumulativeContErrIO->value() += globalContErr;
    Info<< "time step continuity errors : sum local = " << sumLocalContErr
        << ", global = " << globalContErr
        << ", cumulative = " << c.cumulativeContErrIO->value() << endl;
}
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


// createFields.H of interFoam: the two-phase mixture, rho = alpha1 rho1 + alpha2 rho2 and
// the turbulence model of the mixture.
void openTwoPhase(FoamCase& c)
{
    const Time& runTime = *c.runTime;
    c.mixture = new immiscibleIncompressibleTwoPhaseMixture(*c.U, *c.phi);
    immiscibleIncompressibleTwoPhaseMixture& mixture = *c.mixture;
    volScalarField& alpha1 = mixture.alpha1();
    volScalarField& alpha2 = mixture.alpha2();
    if (c.runTime->restored())
    {
        restoreAlpha1ValueFractions(runTime, alpha1);
    }
    c.alpha1Name = alpha1.name();
    c.alpha2Name = alpha2.name();
    c.rho = new volScalarField
    (
        IOobject("rho", runTime.timeName(), *c.mesh, IOobject::READ_IF_PRESENT),
        alpha1*mixture.rho1() + alpha2*mixture.rho2()
    );
    c.turbulence = incompressible::turbulenceModel::New(*c.U, *c.phi, mixture);
}

// A single-phase case as CFDEM's cfdemSolverPiso reads it: singlePhaseTransportModel
// (transportModel, nu) and the density from the field <time>/rho (CFDEM's densityFieldName
// `rho`), which must be uniform: the fluid is incompressible with one density.
void openSinglePhase(FoamCase& c)
{
    const Time& runTime = *c.runTime;
    const fileName tp(runTime.constant()/"transportProperties");
    // Written at the write times: a restart reads it from its start time
    IOobject rhoHeader
    (
        "rho", runTime.timeName(), *c.mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE
    );
    if (!rhoHeader.typeHeaderOk<volScalarField>(true))
    {
        FatalErrorInFunction
            << runTime.timeName().c_str() << "/rho: `internalField`: missing: a single-phase"
            << " case (" << tp.c_str() << " without `phases`) gives the fluid density in the"
            << " field rho, as CFDEM's cfdemSolverPiso does" << nl
            << "    fix: add " << runTime.timeName().c_str() << "/rho (class volScalarField,"
            << " `dimensions [1 -3 0 0 0 0 0]; internalField uniform 1000;`, zeroGradient"
            << " boundaries), or give " << tp.c_str() << " `phases (water air);` for a"
            << " two-phase case"
            << exit(FatalError);
    }
    c.rho = new volScalarField(rhoHeader, *c.mesh);
    requireDimensions(*c.rho, dimDensity);
    const scalar rhoMin = gMin(c.rho->primitiveField());
    const scalar rhoMax = gMax(c.rho->primitiveField());
    if (rhoMin != rhoMax || !(rhoMin > 0))
    {
        FatalErrorInFunction
            << runTime.timeName().c_str() << "/rho: `internalField`: rho ranges from " << rhoMin
            << " to " << rhoMax << ": a single-phase fluid has one positive density" << nl
            << "    fix: write `internalField uniform 1000;` (the fluid's density)"
            << exit(FatalError);
    }
    c.rho0.value() = rhoMin;
    // The boundary values are the density too (whatever the conditions say)
    *c.rho == c.rho0;
    c.laminarTransport = new singlePhaseTransportModel(*c.U, *c.phi);
    c.turbulence = incompressible::turbulenceModel::New(*c.U, *c.phi, *c.laminarTransport);
    Info<< "Single-phase fluid: rho " << c.rho0.value() << " (" << runTime.timeName().c_str()
        << "/rho), nu from " << tp.c_str() << "; no VOF" << endl;
}

} // namespace


std::string foamShimLastError;

const Foam::fvMesh& foamCaseMesh(const FoamCase* c)
{
    return *c->mesh;
}

extern "C" {

const char* foam_last_error(void)
{
    return foamShimLastError.c_str();
}

const char* foam_shim_abi(void)
{
    return CFDEM_SHIM_ABI;
}

const char* foam_version(void)
{
    // Debian's build leaves the version string empty: fall back to the API level.
    static std::string v = std::string("OpenFOAM ")
        + (foamVersion::version.empty() ? "v" + std::to_string(foamVersion::api) : foamVersion::version)
        + " (api " + std::to_string(foamVersion::api)
        + (foamVersion::build.empty() ? std::string() : ", build " + foamVersion::build) + ")";
    return v.c_str();
}

const char* foam_build(void)
{
    return foamVersion::build.c_str();
}

void foam_flush(void)
{
    Info<< flush;
    std::cout.flush();
}

int foam_open(int argc, char** argv, FoamCase** out)
{
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();

    FoamCase* c = new FoamCase();
    *out = nullptr;
    int rc = guarded([&]()
    {
        argList::addNote("cfdemSolverVOF: free-surface CFD-DEM solver (Rust VOF on OpenFOAM)");
        c->args = new argList(argc, argv);
        if (!c->args->checkRootCase())
        {
            FatalErrorInFunction << "case folder check failed" << exit(FatalError);
        }
        Info<< "Create time\n" << endl;
        c->runTime = new ShimTime(*c->args);
        c->runTime->restore();
        Time& runTime = *c->runTime;

        Info<< "Create mesh for time = " << runTime.timeName() << nl << endl;
        c->mesh = new fvMesh
        (
            IOobject(fvMesh::defaultRegion, runTime.timeName(), runTime, IOobject::MUST_READ)
        );
        fvMesh& mesh = *c->mesh;

        c->cumulativeContErrIO = new uniformDimensionedScalarField
        (
            IOobject
            (
                "cumulativeContErr", runTime.timeName(), "uniform", mesh,
                IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE
            ),
            dimensionedScalar(dimless, Zero)
        );

        // The mesh is static: a dynamic mesh or MRF zones would be silently ignored, so
        // refuse them (interFoam would move/refine the mesh or add the MRF terms).
        {
            IOobject dynHeader
            (
                "dynamicMeshDict", runTime.constant(), mesh,
                IOobject::MUST_READ, IOobject::NO_WRITE, false
            );
            if (dynHeader.typeHeaderOk<IOdictionary>(true))
            {
                IOdictionary dynDict(dynHeader);
                const word type(dynDict.getOrDefault<word>("dynamicFvMesh", "staticFvMesh"));
                if (type != "staticFvMesh")
                {
                    FatalIOErrorInFunction(dynDict)
                        << "dynamicFvMesh " << type << ": moving or refining meshes are not"
                        << " supported by cfdemSolverVOF (static meshes only)." << nl
                        << "    fix: remove constant/dynamicMeshDict or set"
                        << " `dynamicFvMesh staticFvMesh;`"
                        << exit(FatalIOError);
                }
            }
            IOobject mrfHeader
            (
                "MRFProperties", runTime.constant(), mesh,
                IOobject::MUST_READ, IOobject::NO_WRITE, false
            );
            if (mrfHeader.typeHeaderOk<IOdictionary>(true))
            {
                IOdictionary mrfDict(mrfHeader);
                FatalIOErrorInFunction(mrfDict)
                    << "MRF zones are not supported by cfdemSolverVOF." << nl
                    << "    fix: remove constant/MRFProperties"
                    << exit(FatalIOError);
            }
        }

        c->pimple = new pimpleControl(mesh);

        // A CFDEM cfdemSolverPiso case has the kinematic pressure p (p/rho, without
        // gravity) where this solver has p_rgh in Pa (p - rho g.h): name the change.
        {
            IOobject pRghHeader("p_rgh", runTime.timeName(), mesh, IOobject::MUST_READ);
            IOobject pHeader("p", runTime.timeName(), mesh, IOobject::MUST_READ);
            if
            (
                !pRghHeader.typeHeaderOk<volScalarField>(true)
             && pHeader.typeHeaderOk<volScalarField>(true)
            )
            {
                FatalErrorInFunction
                    << runTime.timeName().c_str() << "/p_rgh: missing (there is "
                    << runTime.timeName().c_str() << "/p, the kinematic pressure p/rho of CFDEM's"
                    << " cfdemSolverPiso): this solver's pressure is p_rgh = p - rho g.h in Pa"
                    << nl << "    fix: rename " << runTime.timeName().c_str() << "/p to p_rgh"
                    << " with `dimensions [1 -1 -2 0 0 0 0];` and its values times rho (0"
                    << " stays 0; a fixedValue outlet keeps 0, zeroGradient walls become"
                    << " fixedFluxPressure)"
                    << exit(FatalError);
            }
        }
        Info<< "Reading field p_rgh\n" << endl;
        c->p_rgh = new volScalarField
        (
            IOobject("p_rgh", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
            mesh
        );
        Info<< "Reading field U\n" << endl;
        c->U = new volVectorField
        (
            IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
            mesh
        );
        volVectorField& U = *c->U;
        requireDimensions(*c->p_rgh, dimPressure);
        requireDimensions(U, dimVelocity);

        Info<< "Reading/calculating face flux field phi\n" << endl;
        c->phi = new surfaceScalarField
        (
            IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
            fvc::flux(U)
        );
        surfaceScalarField& phi = *c->phi;

        Info<< "Reading transportProperties\n" << endl;
        const bool singlePhase = !IOdictionary
        (
            IOobject
            (
                "transportProperties", runTime.constant(), mesh,
                IOobject::MUST_READ, IOobject::NO_WRITE, false
            )
        ).found("phases");
        if (singlePhase)
        {
            openSinglePhase(*c);
        }
        else
        {
            openTwoPhase(*c);
        }
        volScalarField& rho = *c->rho;
        rho.oldTime();

        c->rhoPhi = new surfaceScalarField
        (
            IOobject("rhoPhi", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
            fvc::interpolate(rho)*phi
        );

        // Porosity (void fraction) of the fluid, 1 where there is no file.
        IOobject vfHeader
        (
            "voidfraction", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE
        );
        c->voidfractionFromFile = vfHeader.typeHeaderOk<volScalarField>(true);
        if (c->voidfractionFromFile)
        {
            Info<< "Reading field voidfraction\n" << endl;
            c->voidfraction = new volScalarField(vfHeader, mesh);
        }
        else
        {
            c->voidfraction = new volScalarField
            (
                IOobject("voidfraction", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
                mesh,
                dimensionedScalar("one", dimless, 1.0),
                zeroGradientFvPatchScalarField::typeName
            );
        }
        c->voidfraction->oldTime();

        // eps_f*rho, named "rho" (unregistered) so that the momentum equation's scheme
        // names are interFoam's: ddt(rho,U), laplacian((rho*nuEff),U), ...
        c->rhoEps = new volScalarField
        (
            IOobject("rho", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE, false),
            (*c->voidfraction)*rho
        );
        c->rhoEps->oldTime();

        Info<< "\nReading g" << endl;
        const meshObjects::gravity& g = meshObjects::gravity::New(runTime);
        Info<< "\nReading hRef" << endl;
        c->hRef = new uniformDimensionedScalarField
        (
            IOobject("hRef", runTime.constant(), mesh, IOobject::READ_IF_PRESENT, IOobject::NO_WRITE),
            dimensionedScalar(dimLength, Zero)
        );
        Info<< "Calculating field g.h\n" << endl;
        dimensionedScalar ghRef
        (
            mag(g.value()) > SMALL
          ? g & (cmptMag(g.value())/mag(g.value()))*(*c->hRef)
          : dimensionedScalar("ghRef", g.dimensions()*dimLength, 0)
        );
        c->gh = new volScalarField("gh", (g & mesh.C()) - ghRef);
        c->ghf = new surfaceScalarField("ghf", (g & mesh.Cf()) - ghRef);

        c->p = new volScalarField
        (
            IOobject("p", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
            (*c->p_rgh) + rho*(*c->gh)
        );
        volScalarField& p = *c->p;
        volScalarField& p_rgh = *c->p_rgh;
        setRefCell(p, p_rgh, c->pimple->dict(), c->pRefCell, c->pRefValue);
        if (p_rgh.needReference())
        {
            p += dimensionedScalar
            (
                "p", p.dimensions(), c->pRefValue - getRefCellValue(p, c->pRefCell)
            );
            p_rgh = p - rho*(*c->gh);
        }
        if (c->mixture)
        {
            // createAlphaFluxes.H: the MULES flux of the previous step
            const volScalarField& alpha1 = c->mixture->alpha1();
            IOobject alphaPhi10Header
            (
                IOobject::groupName("alphaPhi0", alpha1.group()), runTime.timeName(), mesh,
                IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE
            );
            c->alphaRestart = alphaPhi10Header.typeHeaderOk<surfaceScalarField>(true);
            if (c->alphaRestart)
            {
                Info<< "Restarting alpha" << endl;
            }
            c->alphaPhi10 = new surfaceScalarField(alphaPhi10Header, phi*fvc::interpolate(alpha1));
            mesh.setFluxRequired(alpha1.name());
        }

        // |Sf| of all faces in one array (internal, then the patches in order)
        c->magSf.setSize(mesh.nFaces(), 0.0);
        SubList<scalar>(c->magSf, mesh.nInternalFaces()) = mesh.magSf().primitiveField();
        forAll(mesh.boundary(), patchi)
        {
            const fvPatch& fp = mesh.boundary()[patchi];
            if (fp.size())
            {
                SubList<scalar>(c->magSf, fp.size(), fp.start()) = mesh.magSf().boundaryField()[patchi];
            }
        }

        c->patchDelta.setSize(mesh.boundary().size());
        forAll(mesh.boundary(), patchi)
        {
            const fvPatch& fp = mesh.boundary()[patchi];
            if (fp.coupled())
            {
                c->patchDelta[patchi] = fp.delta();
            }
        }

        mesh.setFluxRequired(p_rgh.name());

        c->fvOptions = &fv::options::New(mesh);

        // interFoam's initCorrectPhi.H for a static mesh. A time written by this solver
        // holds the flux of its last pressure solve: projected again, it would change by the
        // pcorr solver's tolerance and the restart would leave the uninterrupted run.
        if (c->runTime->restored() && phi.headerOk())
        {
            Info<< "Restart: phi read as written (no initial CorrectPhi)" << endl;
        }
        else
        {
            CorrectPhi
            (
                U, phi, p_rgh,
                dimensionedScalar("rAUf", dimTime/rho.dimensions(), 1),
                geometricZeroField(),
                *c->pimple
            );
            printContinuityErrors(*c, fvc::div(phi));
        }

        c->turbulence->validate();
        c->casePath = runTime.path();
        c->timeName = runTime.timeName();
    });
    if (rc != 0)
    {
        // The partly built case is leaked on purpose: argList's destructor ends the process.
        return rc;
    }
    *out = c;
    return 0;
}

int foam_mesh(const FoamCase* c, FoamMesh* out)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        out->n_cells = mesh.nCells();
        out->n_internal_faces = mesh.nInternalFaces();
        out->n_faces = mesh.nFaces();
        out->n_patches = mesh.boundary().size();
        out->cell_centres = reinterpret_cast<const double*>(mesh.cellCentres().cdata());
        out->cell_volumes = mesh.cellVolumes().cdata();
        out->owner = mesh.owner().cdata();
        out->neighbour = mesh.neighbour().cdata();
        out->face_areas = reinterpret_cast<const double*>(mesh.faceAreas().cdata());
        out->face_centres = reinterpret_cast<const double*>(mesh.faceCentres().cdata());
        out->mag_face_areas = c->magSf.cdata();
        out->weights = mesh.weights().primitiveField().cdata();
    });
}

int foam_patch(const FoamCase* c, int patchi, FoamPatch* out)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        if (patchi < 0 || patchi >= mesh.boundary().size())
        {
            FatalErrorInFunction << "patch index " << patchi << " out of range" << exit(FatalError);
        }
        const fvPatch& fp = mesh.boundary()[patchi];
        out->name = fp.name().c_str();
        out->type = fp.type().c_str();
        out->start = fp.start();
        out->size = fp.size();
        out->coupled = fp.coupled() ? 1 : 0;
        out->face_cells = fp.size() ? fp.faceCells().cdata() : nullptr;
        out->weights = fp.size() ? mesh.weights().boundaryField()[patchi].cdata() : nullptr;
        out->processor = isA<processorFvPatch>(fp) ? 1 : 0;
        out->neighb_patch = -1;
        out->parallel = out->processor
            && refCast<const processorFvPatch>(fp).parallel() ? 1 : 0;
        out->nbr_face_cells = nullptr;
        out->delta = fp.coupled() && fp.size()
            ? reinterpret_cast<const double*>(c->patchDelta[patchi].cdata()) : nullptr;
        if (isType<cyclicFvPatch>(fp))
        {
            const cyclicFvPatch& cp = refCast<const cyclicFvPatch>(fp);
            out->neighb_patch = cp.neighbPatchID();
            out->parallel = cp.parallel() ? 1 : 0;
            out->nbr_face_cells = fp.size() ? cp.neighbPatch().faceCells().cdata() : nullptr;
        }
    });
}

const char* foam_case_path(const FoamCase* c)
{
    return c->casePath.c_str();
}

int foam_single_phase(const FoamCase* c)
{
    return c->mixture ? 0 : 1;
}

const char* foam_alpha1_name(const FoamCase* c)
{
    return c->alpha1Name.c_str();
}

const char* foam_alpha2_name(const FoamCase* c)
{
    return c->alpha2Name.c_str();
}

double* foam_alpha1(FoamCase* c)
{
    // primitiveFieldRef() stores the old-time level once per time step, as OpenFOAM expects.
    return c->mixture->alpha1().primitiveFieldRef().data();
}

int foam_alpha1_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillPatch(c->mixture->alpha1(), patchi, out); });
}

double* foam_voidfraction(FoamCase* c)
{
    return c->voidfraction->primitiveFieldRef().data();
}

int foam_voidfraction_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillPatch(*c->voidfraction, patchi, out); });
}

int foam_p_rgh_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillPatch(*c->p_rgh, patchi, out); });
}

int foam_has_voidfraction_file(const FoamCase* c)
{
    return c->voidfractionFromFile ? 1 : 0;
}

const double* foam_phi(const FoamCase* c)
{
    return c->phi->primitiveField().cdata();
}

int foam_phi_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillSurfacePatch(*c->phi, patchi, out); });
}

const double* foam_U(const FoamCase* c)
{
    return reinterpret_cast<const double*>(c->U->primitiveField().cdata());
}

double* foam_rhoPhi(FoamCase* c)
{
    return c->rhoPhi->primitiveFieldRef().data();
}

int foam_rhoPhi_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillSurfacePatch(*c->rhoPhi, patchi, out); });
}

int foam_phase_densities(const FoamCase* c, double* rho1, double* rho2)
{
    return guarded([&]()
    {
        if (!c->mixture)
        {
            FatalErrorInFunction << "a single-phase case has no phase densities" << exit(FatalError);
        }
        *rho1 = c->mixture->rho1().value();
        *rho2 = c->mixture->rho2().value();
    });
}

int foam_solver_dict_entry(const FoamCase* c, const char* field, const char* key,
                           char* buf, int buf_len)
{
    int found = 1;
    int rc = guarded([&]()
    {
        const dictionary& d = c->mesh->solverDict(word(field));
        const entry* e = d.findEntry(word(key), keyType::REGEX);
        if (e)
        {
            found = 0;
            copyOut(tokensToString(e->stream()), buf, buf_len);
        }
    });
    return rc ? -1 : found;
}

int foam_control_dict_entry(const FoamCase* c, const char* key, char* buf, int buf_len)
{
    int found = 1;
    int rc = guarded([&]()
    {
        const entry* e = c->runTime->controlDict().findEntry(word(key), keyType::LITERAL);
        if (e)
        {
            found = 0;
            copyOut(tokensToString(e->stream()), buf, buf_len);
        }
    });
    return rc ? -1 : found;
}

int foam_scheme(const FoamCase* c, const char* kind, const char* name, char* buf, int buf_len)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        const std::string k(kind);
        const word n(name);
        std::string s;
        if (k == "div") s = tokensToString(mesh.divScheme(n));
        else if (k == "ddt") s = tokensToString(mesh.ddtScheme(n));
        else if (k == "grad") s = tokensToString(mesh.gradScheme(n));
        else if (k == "interpolation") s = tokensToString(mesh.interpolationScheme(n));
        else if (k == "laplacian") s = tokensToString(mesh.laplacianScheme(n));
        else if (k == "snGrad") s = tokensToString(mesh.snGradScheme(n));
        else
        {
            FatalErrorInFunction << "unknown scheme kind " << k << exit(FatalError);
        }
        copyOut(s, buf, buf_len);
    });
}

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

int foam_solve_alpha1(FoamCase* c, const double* diag, const double* upper,
                      const double* lower, const double* source,
                      const double* internal_coeffs, const double* boundary_coeffs,
                      FoamSolverPerf* perf)
{
    return guarded([&]()
    {
        volScalarField& alpha1 = c->mixture->alpha1();
        const label nCells = c->mesh->nCells();
        const label nFaces = c->mesh->nInternalFaces();
        fvScalarMatrix eqn(alpha1, dimVol/dimTime);
        eqn.diag() = scalarField(UList<scalar>(const_cast<double*>(diag), nCells));
        eqn.upper() = scalarField(UList<scalar>(const_cast<double*>(upper), nFaces));
        eqn.lower() = scalarField(UList<scalar>(const_cast<double*>(lower), nFaces));
        eqn.source() = scalarField(UList<scalar>(const_cast<double*>(source), nCells));
        forAll(c->mesh->boundary(), patchi)
        {
            const fvPatch& fp = c->mesh->boundary()[patchi];
            if (!fp.size()) continue;
            eqn.internalCoeffs()[patchi] =
                scalarField(UList<scalar>(const_cast<double*>(internal_coeffs) + fp.start(), fp.size()));
            eqn.boundaryCoeffs()[patchi] =
                scalarField(UList<scalar>(const_cast<double*>(boundary_coeffs) + fp.start(), fp.size()));
        }
        solverPerformance sp = eqn.solve();
        perf->initial_residual = sp.initialResidual();
        perf->final_residual = sp.finalResidual();
        perf->n_iterations = sp.nIterations();
        perf->converged = sp.converged() ? 1 : 0;
    });
}

int foam_alpha1_correct_bcs(FoamCase* c)
{
    return guarded([&]() { c->mixture->alpha1().correctBoundaryConditions(); });
}

int foam_alpha1_value_coeffs(FoamCase* c, int patchi, double* vic, double* vbc)
{
    return guarded([&]()
    {
        // As the fvMatrix constructor does before fvm::div assembles the patch
        // coefficients: the condition updated for the current flux (inletOutlet's
        // valueFraction follows phi; a no-op once updated since the last evaluation).
        c->mixture->alpha1().boundaryFieldRef()[patchi].updateCoeffs();
        const fvPatchScalarField& psf = c->mixture->alpha1().boundaryField()[patchi];
        const scalarField w(pos0(c->phi->boundaryField()[patchi]));
        const scalarField ic(psf.valueInternalCoeffs(w));
        const scalarField bc(psf.valueBoundaryCoeffs(w));
        forAll(ic, i)
        {
            vic[i] = ic[i];
            vbc[i] = bc[i];
        }
    });
}

int foam_alpha1_store_copy(FoamCase* c)
{
    return guarded([&]()
    {
        const volScalarField& alpha1 = c->mixture->alpha1();
        if (!c->alpha1Copy)
        {
            c->alpha1Copy = new volScalarField("alpha10", alpha1);
        }
        else
        {
            *c->alpha1Copy = alpha1;
        }
    });
}

int foam_alpha1_blend_with_copy(FoamCase* c, double f)
{
    return guarded([&]()
    {
        if (!c->alpha1Copy)
        {
            FatalErrorInFunction << "no stored copy of alpha1" << exit(FatalError);
        }
        volScalarField& alpha1 = c->mixture->alpha1();
        alpha1 = f*alpha1 + (1.0 - f)*(*c->alpha1Copy);
    });
}

double* foam_alphaPhi10(FoamCase* c)
{
    return c->alphaPhi10->primitiveFieldRef().data();
}

int foam_alphaPhi10_patch(FoamCase* c, int patchi, FoamFieldPatch* out)
{
    return guarded([&]() { fillSurfacePatch(*c->alphaPhi10, patchi, out); });
}

int foam_alphaPhi10_restarted(const FoamCase* c)
{
    return c->alphaRestart ? 1 : 0;
}

int foam_enable_coupling(FoamCase* c)
{
    return guarded([&]()
    {
        if (c->Ksl) return;
        const fvMesh& mesh = *c->mesh;
        const Time& runTime = *c->runTime;
        c->Ksl = new volScalarField
        (
            IOobject("Ksl", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
            mesh,
            dimensionedScalar("0", dimDensity/dimTime, 0),
            zeroGradientFvPatchScalarField::typeName
        );
        c->Us = new volVectorField
        (
            IOobject("Us", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
            mesh,
            dimensionedVector("0", dimVelocity, Zero),
            zeroGradientFvPatchVectorField::typeName
        );
        c->fExplicit = new volVectorField
        (
            IOobject("fParticles", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
            mesh,
            dimensionedVector("0", dimForce/dimVolume, Zero),
            zeroGradientFvPatchVectorField::typeName
        );
        // eps_f is part of the solution now: written at the write times
        c->voidfraction->writeOpt() = IOobject::AUTO_WRITE;
    });
}

void foam_set_coupling_active(FoamCase* c, int active)
{
    c->couplingActive = active != 0;
}

void foam_set_use_ddt_voidfraction(FoamCase* c, int use)
{
    c->useDDTvoidfraction = use != 0;
}

double* foam_ksl(FoamCase* c)
{
    return c->Ksl ? c->Ksl->primitiveFieldRef().data() : nullptr;
}

double* foam_us(FoamCase* c)
{
    return c->Us ? reinterpret_cast<double*>(c->Us->primitiveFieldRef().data()) : nullptr;
}

double* foam_f_explicit(FoamCase* c)
{
    return c->fExplicit
        ? reinterpret_cast<double*>(c->fExplicit->primitiveFieldRef().data()) : nullptr;
}

const double* foam_rho(const FoamCase* c)
{
    return c->rho->primitiveField().cdata();
}

int foam_fluid_properties(FoamCase* c, double* mu, double* grad_p)
{
    return guarded([&]()
    {
        const volScalarField muf
        (
            c->mixture
          ? c->mixture->mu()
          : c->rho0*c->laminarTransport->nu()
        );
        const volVectorField gradp(fvc::grad(*c->p));
        forAll(muf, i)
        {
            mu[i] = muf[i];
            grad_p[3*i] = gradp[i].x();
            grad_p[3*i + 1] = gradp[i].y();
            grad_p[3*i + 2] = gradp[i].z();
        }
    });
}

int foam_find_cell(const FoamCase* c, const double* x, int hint, int* cell)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        const point p(x[0], x[1], x[2]);
        if (hint >= 0 && hint < mesh.nCells() && mesh.pointInCell(p, hint))
        {
            *cell = hint;
            return;
        }
        *cell = mesh.findCell(p);
    });
}

const int* foam_face_owner_all(const FoamCase* c)
{
    return c->mesh->faceOwner().cdata();
}

int foam_face_planes(const FoamCase* c, double* warp, double* own_out, double* nei_out)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        const pointField& pts = mesh.points();
        const faceList& faces = mesh.faces();
        const vectorField& cf = mesh.faceCentres();
        const vectorField& sf = mesh.faceAreas();
        const labelList& own = mesh.faceOwner();
        const labelListList& cellPts = mesh.cellPoints();
        forAll(faces, facei)
        {
            own_out[facei] = -GREAT;
            nei_out[facei] = -GREAT;
            const scalar a = mag(sf[facei]);
            if (a < VSMALL)
            {
                warp[facei] = GREAT;
                continue;
            }
            const vector n = sf[facei]/a;
            scalar w = 0;
            for (const label pointi : faces[facei])
            {
                w = max(w, mag((pts[pointi] - cf[facei]) & n));
            }
            warp[facei] = w;
        }
        forAll(mesh.cells(), celli)
        {
            for (const label facei : mesh.cells()[celli])
            {
                const scalar a = mag(sf[facei]);
                const bool isOwn = own[facei] == celli;
                double& out = isOwn ? own_out[facei] : nei_out[facei];
                if (a < VSMALL)
                {
                    out = GREAT;
                    continue;
                }
                const vector n = (isOwn ? 1 : -1)*sf[facei]/a;
                for (const label pointi : cellPts[celli])
                {
                    out = max(out, (pts[pointi] - cf[facei]) & n);
                }
            }
        }
    });
}

namespace
{
// Dictionary files read by foam_dict_read, by path, for the life of the process.
std::map<std::string, std::unique_ptr<dictionary>> dictFiles;

const dictionary& dictFile(const char* path)
{
    auto it = dictFiles.find(path);
    if (it == dictFiles.end())
    {
        FatalErrorInFunction << path << " has not been read" << exit(FatalError);
    }
    return *it->second;
}

// The dictionary at a '/'-separated path inside d (nullptr if absent or not a dictionary).
const dictionary* subDictAt(const dictionary& d, const std::string& path)
{
    const dictionary* cur = &d;
    std::string rest = path;
    while (!rest.empty())
    {
        const std::string::size_type slash = rest.find('/');
        const std::string key = rest.substr(0, slash);
        rest = slash == std::string::npos ? "" : rest.substr(slash + 1);
        if (key.empty()) continue;
        const entry* e = cur->findEntry(word(key), keyType::LITERAL);
        if (!e || !e->isDict()) return nullptr;
        cur = &e->dict();
    }
    return cur;
}
} // namespace

int foam_dict_read(const char* path)
{
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();
    int missing = 0;
    int rc = guarded([&]()
    {
        if (dictFiles.count(path)) return;
        const fileName name(path);
        if (!isFile(name))
        {
            missing = 1;
            return;
        }
        IFstream is(name);
        if (!is.good())
        {
            FatalIOErrorInFunction(is) << "cannot open " << name << exit(FatalIOError);
        }
        dictFiles[path].reset(new dictionary(is, true));
    });
    return rc ? -1 : missing;
}

int foam_dict_entry(const char* path, const char* key_path, char* buf, int buf_len, int* line)
{
    int found = 1;
    *line = -1;
    int rc = guarded([&]()
    {
        const dictionary& d = dictFile(path);
        const std::string keyPath(key_path);
        const std::string::size_type slash = keyPath.rfind('/');
        const dictionary* parent =
            slash == std::string::npos ? &d : subDictAt(d, keyPath.substr(0, slash));
        const std::string key = slash == std::string::npos ? keyPath : keyPath.substr(slash + 1);
        if (!parent) return;
        const entry* e = parent->findEntry(word(key), keyType::REGEX);
        if (!e) return;
        found = 0;
        *line = e->startLineNumber();
        copyOut(e->isDict() ? std::string("{dictionary}") : tokensToString(e->stream()), buf, buf_len);
    });
    return rc ? -1 : found;
}

int foam_dict_keys(const char* path, const char* dict_path, char* buf, int buf_len)
{
    return guarded([&]()
    {
        const dictionary* sub = subDictAt(dictFile(path), dict_path);
        std::string keys;
        if (sub)
        {
            for (const entry& e : *sub)
            {
                if (!keys.empty()) keys += ' ';
                keys += e.keyword();
                if (e.isDict()) keys += '/';
            }
        }
        copyOut(keys, buf, buf_len);
    });
}

int foam_pimple_loop(FoamCase* c, int* running)
{
    return guarded([&]() { *running = c->pimple->loop() ? 1 : 0; });
}

int foam_mixture_correct(FoamCase* c)
{
    return guarded([&]()
    {
        if (c->mixture)
        {
            immiscibleIncompressibleTwoPhaseMixture& mixture = *c->mixture;
            volScalarField& alpha1 = mixture.alpha1();
            volScalarField& alpha2 = mixture.alpha2();
            alpha2 = 1.0 - alpha1;
            mixture.correct();
            *c->rho == alpha1*mixture.rho1() + alpha2*mixture.rho2();
        }
        else
        {
            // No VOF set the mass flux: rho is uniform, rhoPhi = rho phi
            c->laminarTransport->correct();
            *c->rhoPhi == c->rho0*(*c->phi);
        }
        *c->rhoEps == (*c->voidfraction)*(*c->rho);
    });
}

namespace
{
// The face forces of interFoam's UEqn and pEqn besides the pressure: the surface tension
// and -ghf snGrad(rho). Single-phase: -ghf snGrad(rho) alone (zero, rho is uniform).
tmp<surfaceScalarField> interfaceAndBuoyancy(const FoamCase& c)
{
    if (c.mixture)
    {
        return c.mixture->surfaceTensionForce() - (*c.ghf)*fvc::snGrad(*c.rho);
    }
    return -(*c.ghf)*fvc::snGrad(*c.rho);
}
} // namespace

int foam_momentum_pressure(FoamCase* c)
{
    return guarded([&]()
    {
        Time& runTime = *c->runTime;
        fvMesh& mesh = *c->mesh;
        pimpleControl& pimple = *c->pimple;
        volVectorField& U = *c->U;
        volScalarField& p_rgh = *c->p_rgh;
        volScalarField& p = *c->p;
        surfaceScalarField& phi = *c->phi;
        const volScalarField& rho = *c->rho;
        const volScalarField& rhoEps = *c->rhoEps;
        const volScalarField& eps = *c->voidfraction;
        const surfaceScalarField& rhoPhi = *c->rhoPhi;
        const volScalarField& gh = *c->gh;
        fv::options& fvOptions = *c->fvOptions;

        // --- UEqn.H (porosity: eps_f*rho in the time derivative and in the stress; rhoPhi
        //     carries eps_f through the superficial flux; eps_f multiplies the forces)
        fvVectorMatrix UEqn
        (
            fvm::ddt(rhoEps, U) + fvm::div(rhoPhi, U)
          + c->turbulence->divDevRhoReff(rhoEps, U)
         ==
            fvOptions(rhoEps, U)
        );
        if (c->Ksl && c->couplingActive)
        {
            // Momentum exchange with the particles: -R_pf = Ksl (Us - U) + fExplicit
            UEqn += fvm::Sp(*c->Ksl, U);
            UEqn -= (*c->Ksl)*(*c->Us) + *c->fExplicit;
        }
        UEqn.relax();
        fvOptions.constrain(UEqn);

        if (pimple.momentumPredictor())
        {
            solve
            (
                UEqn
             ==
                eps*fvc::reconstruct
                (
                    (
                        interfaceAndBuoyancy(*c)
                      - fvc::snGrad(p_rgh)
                    ) * mesh.magSf()
                )
            );
            fvOptions.correct(U);
        }

        // --- Pressure corrector loop (pEqn.H)
        while (pimple.correct())
        {
            volScalarField rAU(1.0/UEqn.A());
            surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
            volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p_rgh));
            const surfaceScalarField epsf("voidfractionf", fvc::interpolate(eps));
            // ddtCorr compares the old face flux with the old velocity interpolated to the
            // faces: both must be interstitial, phi.oldTime()/eps_f,old and U (phi itself is
            // superficial), with the weight of the ddt term in HbyA, rho*eps_f,old*rAU
            // (docs/coupling.md, "ddtCorr with eps_f"). With eps_f = 1: interFoam's term.
            const volScalarField& eps0 = eps.oldTime();
            const surfaceScalarField phiByEps0
            (
                "phiByVoidfraction", phi.oldTime()/fvc::interpolate(eps0)
            );
            surfaceScalarField phiHbyA
            (
                "phiHbyA",
                epsf*
                (
                    fvc::flux(HbyA)
                  + fvc::interpolate(rho*eps0*rAU)*fvc::ddtCorr(U, phiByEps0)
                )
            );

            if (p_rgh.needReference())
            {
                adjustPhi(phiHbyA, U, p_rgh);
            }

            surfaceScalarField phig
            (
                interfaceAndBuoyancy(*c)*rAUf*mesh.magSf()
            );

            phiHbyA += epsf*epsf*phig;

            // The pressure Laplacian carries eps_f^2/a_P; boundary fluxes are eps_f*U.
            const surfaceScalarField rAUfEps("rAUf", epsf*epsf*rAUf);
            const volVectorField epsU("U", eps*U);
            constrainPressure(p_rgh, epsU, phiHbyA, rAUfEps);

            while (pimple.correctNonOrthogonal())
            {
                fvScalarMatrix p_rghEqn
                (
                    fvm::laplacian(rAUfEps, p_rgh)
                 == fvc::div(phiHbyA)
                  + scalar(c->useDDTvoidfraction ? 1 : 0)*fvc::ddt(eps)
                );

                p_rghEqn.setReference(c->pRefCell, getRefCellValue(p_rgh, c->pRefCell));

                p_rghEqn.solve(mesh.solver(p_rgh.select(pimple.finalInnerIter())));

                if (pimple.finalNonOrthogonalIter())
                {
                    phi = phiHbyA - p_rghEqn.flux();

                    p_rgh.relax();

                    U = HbyA
                      + rAU*eps*fvc::reconstruct((epsf*epsf*phig - p_rghEqn.flux())/rAUfEps);
                    U.correctBoundaryConditions();
                    fvOptions.correct(U);
                }
            }

            printContinuityErrors(*c, fvc::div(phi) + fvc::ddt(eps));

            p == p_rgh + rho*gh;

            if (p_rgh.needReference())
            {
                p += dimensionedScalar
                (
                    "p", p.dimensions(), c->pRefValue - getRefCellValue(p, c->pRefCell)
                );
                p_rgh = p - rho*gh;
            }
        }

        if (pimple.turbCorr())
        {
            c->turbulence->correct();
        }
    });
}

} // extern "C"
