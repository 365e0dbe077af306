/*
 * alphaEqn.C -- the alpha1 side of interFoam's alphaEqn.H and mixture.correct(): the
 * Rust VOF assembles the alpha1 matrix on the arrays this shim hands out; the shim solves
 * it with OpenFOAM's solver, keeps alphaPhi10 and the copy of alpha1 of the sub-cycles,
 * and updates the mixture, rho and eps_f*rho.
 */

#include "foam_internal.H"

using namespace Foam;

extern "C" {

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
        // interFoam's `volScalarField alpha10("alpha10", alpha1)`: a copy of the values,
        // internal and boundary. The copy is kept from one corrector to the next, so it is
        // refreshed by forced assignment (==): a plain `=` goes through the patches'
        // operator=, and inletOutlet's blends the new values with the copy's own refValue
        // by the copy's valueFraction, which would be the one of the corrector that created
        // the copy (a restart creates it at another time step, and the copy's patch values
        // then differ: the pure-VOF restart from 0.5 s left the run by 2.5e-20 on one face
        // of damBreak's atmosphere, docs/reliability.md).
        const volScalarField& alpha1 = c->mixture->alpha1();
        if (!c->alpha1Copy)
        {
            c->alpha1Copy = new volScalarField("alpha10", alpha1);
        }
        else
        {
            *c->alpha1Copy == alpha1;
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
        // The coupling sets eps_f's internal field only (foam_voidfraction): evaluate its
        // boundary conditions (zeroGradient, ...) for the momentum and pressure equations,
        // as CFDEM's void fraction models do. Left alone, the patch values stayed those of
        // the start of the run, and a restart (which evaluates them from the field read)
        // left the coupled run in the first step (docs/reliability.md).
        c->voidfraction->correctBoundaryConditions();
        *c->rhoEps == (*c->voidfraction)*(*c->rho);
    });
}

} // extern "C"
